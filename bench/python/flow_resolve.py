"""Cost of FlowResults.resolve against a whole flow run, as an A/B ratio in one process (docs/python.md,
"Re-solving with new apertures").

    PYTHONPATH=build/python python3 bench/python/flow_resolve.py [--repeat 5]

Case: cases/flow/dfn_heads.toml (a DFN in a 10 m cube, face solve x- to x+ and the tensor) at several mesh
element sizes. Per size: the best of `repeat` wall times of talus.flow (network, mesh, apertures, the
systems' analysis and factorisation, the solves), of the first resolve (builds the two systems: pattern,
coupling slots, symbolic analysis) and of later resolves (refill, numeric factorisation, solves). Times
are process CPU seconds (time.process_time) on one thread: on a shared machine a fairer measure than
wall time. Prints a table (CSV with --csv).
"""

import argparse
import os
import time

import numpy as np
import talus

CASE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "cases", "flow", "dfn_heads.toml")


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.process_time()
        out = f()
        times.append(time.process_time() - t)
    return min(times), out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--sizes", default="0.4,0.2,0.1,0.05", help="mesh element sizes [m]")
    p.add_argument("--csv", action="store_true")
    a = p.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    rows = []
    for h in (float(x) for x in a.sizes.split(",")):
        case = talus.load_case(CASE, {"flow.element_size": h, "flow.tensor": True})
        full, f = best(lambda: talus.flow(case), a.repeat)
        b = f.hydraulic_aperture * 1.5
        first = []
        for _ in range(a.repeat):  # a fresh result each time: its first resolve builds the systems
            g = talus.flow(case)
            t = time.process_time()
            g.resolve(b)
            first.append(time.process_time() - t)
        later, r = best(lambda: f.resolve(b), a.repeat)
        faces_only, _ = best(lambda: f.resolve(b, tensor=False), a.repeat)
        assert abs(r.inflow / (f.inflow * 1.5**3) - 1) < 1e-10
        t = f.timing
        rows.append((h, len(f.nodes), f.unknowns, full, t["network_cpu_s"] + t["discretise_cpu_s"], t["solve_cpu_s"], min(first),
                     later, faces_only, r.solver["factorise_s"]))
    names = ("element_size_m", "nodes", "unknowns", "flow_s", "network_and_mesh_s", "solves_s", "first_resolve_s",
             "resolve_s", "resolve_faces_only_s", "face_factorise_s")
    if a.csv:
        print(",".join(names))
        for r in rows:
            print(",".join(str(x) for x in r))
        return
    print("process CPU seconds, one thread, best of", a.repeat)
    print(f"{'h [m]':>6} {'nodes':>7} {'flow [s]':>9} {'net+mesh':>9} {'solves':>7} {'1st res.':>9} {'resolve':>8} "
          f"{'faces':>7} {'flow/res':>9}")
    for h, n, _, full, mesh, solves, first, later, faces, _ in rows:
        print(f"{h:6.3f} {n:7d} {full:9.4f} {mesh:9.4f} {solves:7.4f} {first:9.4f} {later:8.4f} {faces:7.4f} "
              f"{full / later:9.1f}")


if __name__ == "__main__":
    main()
