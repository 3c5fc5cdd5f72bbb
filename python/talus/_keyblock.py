"""Key-block results of a run as numpy arrays, read from the summary's ``keyblock`` key
(docs/summary/keyblock.md): one row per block, numbers in float or int arrays, names in lists."""

from __future__ import annotations

import math
from typing import Any, Dict, List, Optional

import numpy as np


def _fs(entry: Dict[str, Any]) -> float:
    """A factor of safety: the number; null is +inf when the block is stable (pressed into its socket)
    and nan when it is undefined (not removable)."""
    fs = entry.get("fs")
    if fs is not None:
        return float(fs)
    return math.nan if entry.get("mode") == "not_removable" else math.inf


def _vectors(rows: List[Dict[str, Any]], key: str) -> np.ndarray:
    """(n, 3) array of a vector key; a null vector is a row of nan."""
    out = np.full((len(rows), 3), np.nan)
    for i, r in enumerate(rows):
        if r.get(key) is not None:
            out[i] = r[key]
    return out


class KeyblockResults:
    """Key-block results (the 'keyblock' stage) as arrays; see docs/python.md, "Key blocks".

    Attributes: ``mode`` ("slope" or "tunnel"); ``planes`` (dict of arrays: joint_set, dip,
    dip_direction [deg], friction_angle [deg], cohesion [Pa]); ``blocks`` (the maximum key blocks: dict
    of arrays volume [m^3], weight [N], fs [-], crack_water_force [N], active_force (K, 3) [N],
    sliding_direction (K, 3), and lists free_surface, code, mode); ``pyramids`` (per free surface a dict
    of code, mode lists and empty, finite, removable bool arrays and fs); ``screen`` (the finite-block
    screen when the run had a cut model, else None: block, free_faces, contact_faces int arrays,
    volume [m^3], weight [N], fs, removable and needs_dynamic_check bool arrays, sliding_direction (E, 3),
    mode list, dynamic_check int array, fs_threshold). A factor of safety of a stable block is inf, of a
    block that is not removable nan.
    """

    def __init__(self, keyblock: Dict[str, Any]):
        """Reads the summary's ``keyblock`` dict."""
        self.mode: str = keyblock["mode"]
        planes = keyblock["planes"]
        self.planes: Dict[str, np.ndarray] = {
            "joint_set": np.array([p["joint_set"] for p in planes], dtype=np.int32),
            **{k: np.array([p[k] for p in planes], dtype=float)
               for k in ("dip", "dip_direction", "friction_angle", "cohesion")},
        }
        blocks = keyblock["blocks"]
        self.blocks: Dict[str, Any] = {
            **{k: np.array([b[k] for b in blocks], dtype=float)
               for k in ("volume", "weight", "crack_water_force")},
            "fs": np.array([_fs(b) for b in blocks], dtype=float),
            "active_force": _vectors(blocks, "active_force"),
            "sliding_direction": _vectors(blocks, "sliding_direction"),
            **{k: [b[k] for b in blocks] for k in ("free_surface", "code", "mode")},
        }
        self.pyramids: Dict[str, Dict[str, Any]] = {}
        for surface, rows in keyblock["pyramids"].items():
            self.pyramids[surface] = {
                "code": [r["code"] for r in rows],
                "mode": [r["mode"] for r in rows],
                **{k: np.array([r[k] for r in rows], dtype=bool) for k in ("empty", "finite", "removable")},
                "fs": np.array([_fs(r) for r in rows], dtype=float),
            }
        self.screen: Optional[Dict[str, Any]] = None
        if "screen" in keyblock:
            s = keyblock["screen"]
            ex = s["exposed"]
            self.screen = {
                **{k: np.array([e[k] for e in ex], dtype=np.int64)
                   for k in ("block", "free_faces", "contact_faces")},
                **{k: np.array([e[k] for e in ex], dtype=float) for k in ("volume", "weight")},
                "fs": np.array([_fs(e) for e in ex], dtype=float),
                **{k: np.array([e[k] for e in ex], dtype=bool) for k in ("removable", "needs_dynamic_check")},
                "sliding_direction": _vectors(ex, "sliding_direction"),
                "mode": [e["mode"] for e in ex],
                "dynamic_check": np.array(s["dynamic_check"], dtype=np.int64),
                "fs_threshold": float(s["fs_threshold"]),
                "blocks_total": int(s["blocks_total"]),
            }

    def __repr__(self) -> str:
        """A one-line description."""
        screen = "" if self.screen is None else f", {len(self.screen['block'])} exposed blocks screened"
        return f"<talus.KeyblockResults ({self.mode}): {len(self.blocks['volume'])} key blocks{screen}>"
