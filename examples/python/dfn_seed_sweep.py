"""Seed sweep of a DFN study: the spread of a stochastic fracture network's measures over seeds.

A DFN study repeats the same statistical network with many seeds and reports the spread of what it
measures. The permeability tensor of each realisation needs the flow layer (issue 24, not in this build):
this example sweeps what the network already gives, per seed: the number of discs, the fracture area per
volume P32 that the cut blocks carry (half the open area of their disc faces, area x fracture_fraction:
each fracture face is shared by two blocks), its ratio to the P32 asked for (below 1, since discs reaching out of the box are cut off),
and the number of blocks the discs and one joint set make. Once talus.Run exposes the flow stage's
permeability (docs/python.md, "Flow results"), the sweep adds it as one more column.

    PYTHONPATH=build/python python3 examples/python/dfn_seed_sweep.py --seeds 20 --out out/dfn_sweep
    PYTHONPATH=build/python python3 examples/python/dfn_seed_sweep.py --quick    # 4 seeds (CTest runs this)

Writes sweep.csv and dfn_seed_sweep.png into --out.
"""

import argparse
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import talus  # noqa: E402

P32 = 0.3  # [m^2/m^3] requested fracture intensity
SIZE = 20.0  # [m] edge of the cubic domain

CASE = {
    "case": {"name": "dfn_sweep", "stages": ["cut"]},
    "domain": {"type": "box", "min": [0.0, 0.0, 0.0], "max": [SIZE, SIZE, SIZE]},
    "joint_set": [{"dip": 5.0, "dip_direction": 0.0, "spacing": 5.0, "origin": [10.0, 10.0, 10.0]}],
    "dfn": {"p32": P32, "radius_distribution": "power_law", "radius_min": 2.0, "radius_max": 12.0,
            "exponent": 2.5, "fisher_k": 0.0, "aperture": 2e-4},
}


def realisation(seed: int):
    """Cuts the network of `seed` (no files written); returns its measures."""
    case = talus.load_case(CASE, {"seed": seed})
    model = talus.cut(case)
    fr = model.fractures
    discs = int((fr["dfn"] >= 0).sum())
    # Open area of each face [m^2]: a block face on a disc's plane may reach past the disc's rim; its
    # fracture_fraction is the part inside.
    open_area, face_fracture = [], []
    for block in model.blocks:
        open_area.append(block.face_areas * block.face_fracture_fraction)
        face_fracture.append(block.face_fracture)
    area, fracture = np.concatenate(open_area), np.concatenate(face_fracture)
    on_disc = np.isin(fracture, fr["id"][fr["dfn"] >= 0])
    p32_cut = 0.5 * area[on_disc].sum() / SIZE**3
    return {"seed": seed, "discs": discs, "blocks": len(model), "p32_cut": p32_cut, "p32_ratio": p32_cut / P32}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=20, help="number of seeds (1, 2, ...)")
    p.add_argument("--out", default="out/dfn_sweep", help="results folder")
    p.add_argument("--quick", action="store_true", help="4 seeds (the CTest run)")
    a = p.parse_args()
    out = Path(a.out)
    os.makedirs(out, exist_ok=True)
    rows = [realisation(s) for s in range(1, (4 if a.quick else a.seeds) + 1)]
    for r in rows:
        print(f"seed {r['seed']:3d}: {r['discs']:3d} discs, {r['blocks']:4d} blocks, "
              f"P32 in the blocks {r['p32_cut']:.4f} m^2/m^3 ({r['p32_ratio']:.2f} of {P32})")
    with open(out / "sweep.csv", "w") as f:
        f.write("seed,discs,blocks,p32_cut_m2_per_m3,p32_ratio\n")
        for r in rows:
            f.write(f"{r['seed']},{r['discs']},{r['blocks']},{r['p32_cut']},{r['p32_ratio']}\n")
    ratio = np.array([r["p32_ratio"] for r in rows])
    print(f"P32 ratio over {len(rows)} seeds: mean {ratio.mean():.3f}, sd {ratio.std(ddof=1):.3f}")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.8))
    ax1.bar([r["seed"] for r in rows], [r["p32_cut"] for r in rows], color="tab:blue")
    ax1.axhline(P32, color="k", ls="--", lw=1, label=f"requested P32 = {P32}")
    ax1.set_xlabel("seed")
    ax1.set_ylabel("P32 carried by the blocks [m$^2$/m$^3$]")
    ax1.legend(fontsize=8)
    ax2.hist([r["blocks"] for r in rows], bins=min(10, len(rows)), color="tab:orange")
    ax2.set_xlabel("blocks per realisation")
    ax2.set_ylabel("realisations")
    fig.suptitle(f"DFN seed sweep: {SIZE:g} m cube, power-law discs r = 2-12 m")
    fig.tight_layout()
    fig.savefig(out / "dfn_seed_sweep.png", dpi=110)
    print(f"{out / 'sweep.csv'}, {out / 'dfn_seed_sweep.png'}")
    # The example doubles as a test: every realisation differs, and the cut keeps at most the requested area.
    assert len({(r["discs"], r["blocks"]) for r in rows}) > 1
    assert np.all((ratio > 0.2) & (ratio <= 1.0 + 1e-9)), ratio


if __name__ == "__main__":
    main()
