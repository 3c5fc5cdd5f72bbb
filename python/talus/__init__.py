"""Talus: 3D discrete element analysis of fractured rock masses, from Python.

    import talus
    case = talus.load_case("cases/default.toml", {"mechanics.max_steps": 500})
    run = talus.Run(case, out="out/default")
    summary = run.run()                      # the stages of `talus run`, in this process
    run.model[0].vertices                    # numpy view of block 0's vertices [m]
    run.world.displacements                  # (B, 3) [m]
    talus.flow(talus.load_case("cases/flow/snow_three_sets.toml")).tensor.principal   # [m^2]

Reference: docs/python.md. The C++ core is the extension talus._talus; this package re-exports it and
adds what is easier in Python (key-block tables, loading from a path or a dict).
"""

from __future__ import annotations

import os
from typing import Any, Mapping, Optional, Sequence, Union

from ._talus import (  # noqa: F401  (re-exported)
    BOX_FACES,
    CONTACT_TYPES,
    Body,
    Case,
    FlowNetwork,
    FlowResults,
    InputError,
    Model,
    NumericalError,
    PermeabilityTensor,
    Polyhedron,
    Run,
    SubContacts,
    TalusError,
    TalusWarning,
    World,
    __version__,
    cut,
    flow,
)
from ._keyblock import KeyblockResults

Overrides = Union[None, Sequence[str], Mapping[str, Any]]

__all__ = [
    "BOX_FACES", "CONTACT_TYPES", "Body", "Case", "FlowNetwork", "FlowResults", "InputError", "KeyblockResults",
    "Model", "NumericalError", "PermeabilityTensor", "Polyhedron", "Run", "SubContacts", "TalusError",
    "TalusWarning", "World", "__version__", "cut", "flow", "keyblock_results", "load_case", "run",
]


def load_case(source: Union[str, "os.PathLike[str]", Mapping[str, Any]], overrides: Overrides = None) -> Case:
    """Loads a case from a TOML file (a path) or from a dict with the same keys, then applies
    `overrides` ('key.path=value' strings as the CLI's --set, or a dict {'key.path': value}).
    Raises InputError with .file, .line and .key on a bad case."""
    if isinstance(source, Mapping):
        return Case.from_dict(dict(source), overrides)
    return Case.load(os.fspath(source), overrides)


def run(source: Union[Case, str, "os.PathLike[str]", Mapping[str, Any]], overrides: Overrides = None,
        **options: Any) -> Run:
    """Loads the case (unless given a Case; then `overrides` are applied to it), runs all its stages
    like `talus run` and returns the finished Run. `options` go to Run (out, threads, progress, ...)."""
    if isinstance(source, Case):
        case = source.with_overrides(overrides) if overrides else source
    else:
        case = load_case(source, overrides)
    r = Run(case, **options)
    r.run()
    return r


def keyblock_results(summary: Mapping[str, Any]) -> KeyblockResults:
    """The key-block results of a summary dict (Run.summary, or summary.json loaded with json.load) as
    arrays. Raises KeyError when the summary has no 'keyblock' key."""
    return KeyblockResults(summary["keyblock"])


def _run_keyblock(self: Run) -> Optional[KeyblockResults]:
    """The key-block results as arrays after the 'keyblock' stage, else None."""
    s = self.summary
    return KeyblockResults(s["keyblock"]) if "keyblock" in s else None


Run.keyblock = property(_run_keyblock, doc=_run_keyblock.__doc__)  # type: ignore[attr-defined]
