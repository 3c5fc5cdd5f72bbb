"""Friction-angle sweep of a cut slope: the displacement of the blocks as the joints' friction angle drops.

A stand-in for a strength-reduction study (issue 27 builds the real one, which reduces c and tan(phi)
together by a factor and searches the factor of failure): here only the friction angle phi of the
cohesionless joints of cases/slope_planar.toml is swept. Its bedding dips 35 deg out of the face, so limit
equilibrium puts planar sliding at phi = 35 deg (FS = tan(phi) / tan(35 deg)). For each phi the slope is
cut and relaxed; the run reports the largest block displacement, whether it converged, and how many
blocks still move. The chart shows where the DEM finds failure next to that limit.

    PYTHONPATH=build/python python3 examples/python/friction_sweep.py --out out/friction_sweep
    PYTHONPATH=build/python python3 examples/python/friction_sweep.py --quick   # 3 angles (CTest runs this)

Writes sweep.csv and friction_sweep.png into --out.
"""

import argparse
import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import talus  # noqa: E402

HERE = Path(__file__).resolve().parent
CASE = HERE.parent.parent / "cases" / "slope_planar.toml"
BEDDING_DIP = 35.0  # [deg] the daylighting set of the case


def sweep(angles, out: Path, max_steps: int):
    """Runs the case at each friction angle [deg]; returns one dict of results per angle."""
    base = talus.load_case(CASE, {"mechanics.max_steps": max_steps, "mechanics.snapshot_interval": 0})
    rows = []
    for phi in angles:
        case = base.with_overrides({"joint.friction_angle": float(phi)})
        run = talus.Run(case, out=out / f"phi_{phi:g}", threads=1, progress=False)
        m = run.run()["mechanics"]
        rows.append({"phi": phi, "fs_limit_equilibrium": math.tan(math.radians(phi)) / math.tan(math.radians(BEDDING_DIP)),
                     "max_displacement": m["max_displacement"], "converged": m["converged"],
                     "blocks_moving": m["blocks_moving"], "steps": m["steps"]})
        r = rows[-1]
        print(f"phi {phi:5.1f} deg  FS(LE) {r['fs_limit_equilibrium']:.3f}  max displacement {r['max_displacement']:.3e} m"
              f"  {'converged' if r['converged'] else 'not converged'} after {r['steps']} steps,"
              f" {r['blocks_moving']} blocks moving")
    return rows


def chart(rows, png: Path):
    phi = np.array([r["phi"] for r in rows])
    d = np.array([r["max_displacement"] for r in rows])
    ok = np.array([r["converged"] for r in rows])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.semilogy(phi, d, "-", color="0.6")
    ax.semilogy(phi[ok], d[ok], "o", color="tab:blue", label="converged (stable)")
    ax.semilogy(phi[~ok], d[~ok], "s", color="tab:red", label="not converged: blocks moving")
    ax.axvline(BEDDING_DIP, color="k", ls="--", lw=1, label=f"limit equilibrium, planar sliding ({BEDDING_DIP:g} deg)")
    ax.set_xlabel("joint friction angle phi [deg]")
    ax.set_ylabel("largest block displacement [m]")
    ax.set_title("Cut slope, bedding daylighting at 35 deg: friction sweep")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="out/friction_sweep", help="results folder")
    p.add_argument("--quick", action="store_true", help="3 angles and 600 steps (the CTest run)")
    a = p.parse_args()
    out = Path(a.out)
    os.makedirs(out, exist_ok=True)
    angles = [25.0, 32.0, 40.0] if a.quick else list(np.arange(20.0, 47.5, 2.5))
    rows = sweep(angles, out, 600 if a.quick else 2000)
    with open(out / "sweep.csv", "w") as f:
        f.write("phi_deg,fs_limit_equilibrium,max_displacement_m,converged,blocks_moving,steps\n")
        for r in rows:
            f.write(f"{r['phi']},{r['fs_limit_equilibrium']},{r['max_displacement']},{int(r['converged'])},"
                    f"{r['blocks_moving']},{r['steps']}\n")
    chart(rows, out / "friction_sweep.png")
    print(f"{out / 'sweep.csv'}, {out / 'friction_sweep.png'}")
    # The example doubles as a test: stable well above the limit, sliding well below it.
    by_phi = {r["phi"]: r for r in rows}
    assert by_phi[40.0]["converged"] and by_phi[40.0]["blocks_moving"] == 0, by_phi[40.0]
    assert not by_phi[25.0]["converged"] and by_phi[25.0]["max_displacement"] > 100 * by_phi[40.0]["max_displacement"]


if __name__ == "__main__":
    main()
