"""DFN permeability seed sweep: the permeability of a stochastic fracture network against its intensity P32,
over seeds, with the percolation threshold and two bounds.

A DFN study repeats the same statistical network with many seeds and reports the spread of what it
measures. Here: power-law discs (r = 1-5 m, uniform orientations, aperture 1e-4 m) in a 10 m cube, drawn
in a region one largest radius wider than the cube so that the cube carries the requested P32 on average.
Per P32 and seed the flow stage alone (talus.flow: no blocks are cut, no files written) runs twice on the
conforming mesh:

- a face solve, head 1 m on x- and 0 on x+, the other faces no-flow: the directional permeability
  k_x = Q mu L / (rho g A dh), exactly 0 when no cluster joins x- and x+ (the percolation threshold);
- the tensor solves (linear head on all six faces): k [m^2], positive even below the threshold, since
  fractures cut by the box faces carry flow between faces of different head.

Both are checked against the minimum-dissipation principle: the tensor's head field is admissible for
the face solve, so k_x <= k_xx; the head -G.x is admissible for the tensor solve, so G.k.G <= G.k_Snow.G
with k_Snow = sum_f b^3 / 12 A_f / V (I - n n^T) over the network's pieces (Snow 1969), and k / k_Snow
<= 1 measures how well the network is connected. FlowResults.resolve then re-solves the tensor on the
same network and mesh (no network, mesh or symbolic factorisation again): twice the aperture must give
8 k, and apertures correlated with disc size, b ~ sqrt(r) at the same mean aperture, are recorded.

    PYTHONPATH=build/python python3 examples/python/dfn_seed_sweep.py --seeds 20 --out out/dfn_sweep
    PYTHONPATH=build/python python3 examples/python/dfn_seed_sweep.py --quick    # 4 seeds (CTest runs this)

Writes sweep.csv and dfn_seed_sweep.png into --out. The example doubles as a test: it asserts the two
bounds, the b^3 scaling of a re-solve, mass balance, percolation decided alike on both networks and the
growth of k with P32.
"""

import argparse
import os
import time
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import talus  # noqa: E402

SIZE = 10.0  # [m] edge of the cubic domain
R_MIN, R_MAX = 1.0, 5.0  # [m] disc radii (power law, exponent 2.5)
APERTURE = 1e-4  # [m] of every disc
P32S = [0.05, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.0, 1.5]  # [m^2/m^3] requested intensities
ELEMENT = 0.5  # [m] mesh element size


def dfn_case(p32: float, seed: int, tensor: bool):
    """The case of one realisation: [dfn] and [flow], the tensor solves or the face solve along x."""
    flow = {"discretisation": "mesh", "element_size": ELEMENT, "tensor": tensor}
    if not tensor:
        flow["boundary"] = [{"face": "x-", "head": 1.0}, {"face": "x+", "head": 0.0}]
    return talus.load_case({
        "seed": seed,
        "case": {"name": "dfn_sweep", "stages": ["flow"]},
        "domain": {"type": "box", "min": [0.0] * 3, "max": [SIZE] * 3},
        "dfn": {"p32": p32, "radius_distribution": "power_law", "radius_min": R_MIN, "radius_max": R_MAX,
                "exponent": 2.5, "fisher_k": 0.0, "aperture": APERTURE,
                "region_min": [-R_MAX] * 3, "region_max": [SIZE + R_MAX] * 3},
        "flow": flow,
    })


def snow_bound(f: talus.FlowResults) -> np.ndarray:
    """sum_f b^3 / 12 A_f / V (I - n n^T) over the network pieces [m^2]."""
    fr = f.network.fractures
    n = fr["normal"]
    weight = f.hydraulic_aperture**3 / 12 * fr["area"] / SIZE**3
    return np.einsum("f,fij->ij", weight, np.eye(3) - n[:, :, None] * n[:, None, :])


def directional_k(p32: float, seed: int) -> tuple:
    """k_x [m^2] from the face solve (dh = 1 m over L = SIZE), and whether it percolates."""
    with warnings.catch_warnings():  # below the threshold "no flow" is the expected answer
        warnings.filterwarnings("ignore", "flow: no flow", talus.TalusWarning)
        f = talus.flow(dfn_case(p32, seed, tensor=False))
    assert f.balance_error < 1e-10, (p32, seed, f.balance_error)
    mu, rho_g = f.fluid["viscosity"], f.fluid["density"] * f.fluid["gravity"]
    return f.inflow * mu * SIZE / (rho_g * SIZE**2 * 1.0), f.percolates


def realisation(p32: float, seed: int) -> dict:
    """One network: directional k, tensor, percolation, Snow's bound and the re-solves."""
    f = talus.flow(dfn_case(p32, seed, tensor=True))
    k = f.tensor.symmetric
    bound = snow_bound(f)
    scale = max(np.abs(bound).max(), 1e-300)
    assert np.linalg.eigvalsh(bound - k).min() >= -1e-10 * scale, (p32, seed)  # k <= k_Snow
    assert f.tensor.balance_error < 1e-10 and f.tensor.asymmetry < 1e-8, (p32, seed)
    kx, percolates = directional_k(p32, seed)
    assert kx <= k[0, 0] * (1 + 1e-10) + 1e-30, (p32, seed, kx, k[0, 0])  # k_x <= k_xx
    spans_x = any((faces & 0b11) == 0b11 for faces in f.network.cluster_faces)
    assert percolates == spans_x and (kx > 0) == spans_x, (p32, seed)
    # Re-solves on the same mesh: twice the aperture is 8 times k (cubic law); b ~ sqrt(r), same mean.
    doubled = f.resolve(2 * f.hydraulic_aperture)
    np.testing.assert_allclose(doubled.tensor.symmetric, 8 * k, rtol=0, atol=1e-10 * 8 * scale)
    r = f.network.fractures["radius"]
    correlated = f.resolve(APERTURE * np.sqrt(r) / np.sqrt(r).mean()) if len(r) else f
    return {"p32": p32, "seed": seed, "pieces": len(f.network),
            "p32_connected": f.network.fractures["area"].sum() / SIZE**3, "percolates": percolates, "kx": kx,
            "kxx": k[0, 0], "k": f.tensor.principal, "k_snow": np.trace(bound) / 3,
            "k_correlated": correlated.tensor.principal.mean()}


def by_p32(rows, key):
    """Mean of `key(row)` over the seeds of each P32."""
    return np.array([np.mean([key(r) for r in rows if r["p32"] == p]) for p in P32S])


def write_csv(rows, path: Path):
    with open(path, "w") as out:
        out.write("p32,seed,pieces,p32_connected,percolates_x,kx_m2,kxx_m2,k1_m2,k2_m2,k3_m2,k_snow_mean_m2,"
                  "k_correlated_mean_m2\n")
        for r in rows:
            out.write(f"{r['p32']},{r['seed']},{r['pieces']},{r['p32_connected']},{int(r['percolates'])},{r['kx']},"
                      f"{r['kxx']},{r['k'][0]},{r['k'][1]},{r['k'][2]},{r['k_snow']},{r['k_correlated']}\n")


def chart(rows, seeds: int, path: Path):
    p32 = np.array([r["p32"] for r in rows])
    kx = np.array([r["kx"] for r in rows])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    flowing = kx > 0  # a log axis shows no point where nothing percolates
    ax1.scatter(p32[flowing], kx[flowing], s=14, color="tab:blue", alpha=0.5, label="k$_x$ (face solve), one per seed")
    mean_kx = by_p32(rows, lambda r: r["kx"])
    ax1.plot(np.array(P32S)[mean_kx > 0], mean_kx[mean_kx > 0], "o-", color="tab:blue",
             label=f"k$_x$, mean of {seeds} seeds")
    ax1.plot(P32S, by_p32(rows, lambda r: r["kxx"]), "s-", color="tab:orange", ms=4,
             label="k$_{xx}$ of the tensor (linear head on all faces)")
    line = np.linspace(0.02, max(P32S), 50)
    ax1.plot(line, 2 / 3 * APERTURE**3 / 12 * line, "k:", label="Snow: (2/3) b$^3$ P32 / 12 (fully connected)")
    ax1.set_yscale("log")
    ax1.set_xlabel("P32 [m$^2$/m$^3$]")
    ax1.set_ylabel("permeability [m$^2$]")
    ax1.legend(fontsize=7, loc="lower right")
    ax2.plot(P32S, by_p32(rows, lambda r: float(r["percolates"])), "o-", color="tab:red",
             label="share of seeds percolating x- to x+")
    ax2.plot(P32S, by_p32(rows, lambda r: r["k"].mean() / r["k_snow"] if r["k_snow"] > 0 else 0.0), "s-",
             color="tab:purple", label="tensor k / k$_{Snow}$ of the network")
    ax2.set_ylim(-0.05, 1.05)
    ax2.set_xlabel("P32 [m$^2$/m$^3$]")
    ax2.set_ylabel("[-]")
    ax2.legend(fontsize=7, loc="lower right")
    fig.suptitle(f"DFN permeability over seeds: {SIZE:g} m cube, power-law discs r = {R_MIN:g}-{R_MAX:g} m, "
                 f"b = {APERTURE:g} m, conforming mesh")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=10, help="seeds per P32 (1, 2, ...)")
    p.add_argument("--out", default="out/dfn_sweep", help="results folder")
    p.add_argument("--quick", action="store_true", help="4 seeds (the CTest run)")
    a = p.parse_args()
    seeds = 4 if a.quick else a.seeds
    out = Path(a.out)
    os.makedirs(out, exist_ok=True)
    start = time.perf_counter()
    rows = [realisation(p32, s) for p32 in P32S for s in range(1, seeds + 1)]
    seconds = time.perf_counter() - start
    print("  P32   k_x mean   k_x sd    k_xx mean  k/k_Snow  percolating  b~sqrt(r) / b const")
    for p32 in P32S:
        sel = [r for r in rows if r["p32"] == p32]
        kx = np.array([r["kx"] for r in sel])
        kmean = np.mean([r["k"].mean() for r in sel])
        print(f"  {p32:4.2f}  {kx.mean():.3e}  {kx.std(ddof=1) if len(kx) > 1 else 0:.2e}  "
              f"{np.mean([r['kxx'] for r in sel]):.3e}  "
              f"{np.mean([r['k'].mean() / r['k_snow'] for r in sel if r['k_snow'] > 0] or [0]):8.2f}  "
              f"{np.mean([r['percolates'] for r in sel]):11.2f}  "
              f"{np.mean([r['k_correlated'] for r in sel]) / max(kmean, 1e-300):8.2f}")
    write_csv(rows, out / "sweep.csv")
    chart(rows, seeds, out / "dfn_seed_sweep.png")
    print(f"{len(rows)} realisations in {seconds:.1f} s; {out / 'sweep.csv'}, {out / 'dfn_seed_sweep.png'}")
    # k grows with P32 (means over seeds), the seeds differ, and the densest networks percolate.
    kx = by_p32(rows, lambda r: r["kx"])
    assert kx[-1] > 10 * kx[0] and kx[-1] > kx[len(kx) // 2] > kx[0], kx
    assert len({r["kx"] for r in rows if r["p32"] == P32S[-1]}) == seeds
    assert all(r["percolates"] for r in rows if r["p32"] == P32S[-1])


if __name__ == "__main__":
    main()
