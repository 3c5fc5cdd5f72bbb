"""Opens a results.xdmf in ParaView (pvbatch, on a virtual display), checks the cell and point counts and every
array against the run's summary.json, and renders a PNG of it with scripts/render.py.

    scripts/with-display.sh pvbatch tests/paraview/check_results.py OUT_DIR PNG [--color ARRAY] [--camera PRESET]

OUT_DIR holds results.xdmf, results.h5 and summary.json of one `talus run`. Every cell array of the file
must have a check here (an array without one fails the test), so a new field (the flow results of issue
24: head, flux, ...) is checked once it is added to CHECKS. Exit code 0 when every check holds, 1 and the
failed checks on stderr otherwise.
"""

import json
import math
import os
import sys

import numpy as np
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import render  # noqa: E402  (scripts/render.py)

FAILURES = []


def check(ok, what):
    """Records a failed check."""
    if not ok:
        FAILURES.append(what)


def close(a, b, rel=1e-12):
    """Equal within `rel` of the larger magnitude (doubles written and read back exactly; sums of
    volumes in another order differ by rounding)."""
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


def cell_array(grid, name):
    return vtk_to_numpy(grid.GetCellData().GetArray(name))


def first_cell_of_each_block(block_of_cell):
    _, first = np.unique(block_of_cell, return_index=True)
    return first


# Checks of the cell arrays of the "blocks" grid, each against the summary (s) and the case (s["case"]).
def check_block(g, a, s):
    b = s["blocks"]["count"]
    check(a.min() == 0 and a.max() == b - 1 and len(np.unique(a)) == b, "block: ids 0..count-1, each present")
    check(np.all(np.diff(a) >= 0), "block: faces in block order")


def check_joint_set(g, a, s):
    sets = len(s["case"].get("joint_set", []))
    check(a.min() >= -1 and a.max() <= sets - 1, f"joint_set in [-1, {sets - 1}]")
    fr = cell_array(g, "fracture")
    check(np.all((a == -1) | (fr >= 0)), "joint_set: a face of a joint set lies on a fracture")


def check_fracture(g, a, s):
    n = s["blocks"]["fractures"]
    check(a.min() >= -1 and a.max() <= n - 1, f"fracture in [-1, {n - 1}]")
    origin = cell_array(g, "origin")
    check(np.all((a >= 0) == (origin == 2)), "fracture: set exactly on the faces of origin 2 (fracture)")


def check_origin(g, a, s):
    check(set(np.unique(a)) <= {0, 1, 2, 3}, "origin in {0, 1, 2, 3}")
    check(bool(np.any(a == 0)), "origin: the domain's outer faces are there")


def check_fracture_fraction(g, a, s):
    check(a.min() >= 0.0 and a.max() <= 1.0, "fracture_fraction in [0, 1]")


def check_block_volume(g, a, s):
    per_block = a[first_cell_of_each_block(cell_array(g, "block"))]
    bl = s["blocks"]
    check(close(per_block.sum(), bl["volume_total"], 1e-12), f"block_volume: sum {per_block.sum()} = volume_total")
    check(close(per_block.min(), bl["volume_min"]) and close(per_block.max(), bl["volume_max"]),
          "block_volume: min, max = volume_min, volume_max")


def per_block_vectors(g, name):
    return cell_array(g, name)[first_cell_of_each_block(cell_array(g, "block"))]


def check_body_vectors(g, name, s):
    """A per-block vector field of the last snapshot against the summary's bodies (listed up to 100)."""
    m = s["mechanics"]
    got = per_block_vectors(g, name)
    check(got.shape == (s["blocks"]["count"], 3), f"{name}: one 3-vector per block")
    if "bodies" in m:
        check(np.array_equal(got, np.array([b[name] for b in m["bodies"]])), f"{name} = summary bodies[].{name}")
    return got


def check_velocity(g, a, s):
    check_body_vectors(g, "velocity", s)


def check_displacement(g, a, s):
    got = check_body_vectors(g, "displacement", s)
    check(np.linalg.norm(got, axis=1).max() == s["mechanics"]["max_displacement"],
          "displacement: largest = mechanics.max_displacement")


BLOCK_CHECKS = {
    "block": check_block, "joint_set": check_joint_set, "fracture": check_fracture, "origin": check_origin,
    "fracture_fraction": check_fracture_fraction, "block_volume": check_block_volume,
    "velocity": check_velocity, "displacement": check_displacement,
}


def check_outline_fracture(g, a, s):
    check(len(np.unique(a)) == len(a) and a.min() >= 0 and a.max() < s["blocks"]["fractures"],
          "fractures grid: distinct fracture ids")


def check_outline_joint_set(g, a, s):
    sets = s["case"].get("joint_set", [])
    check(a.min() >= -1 and a.max() <= len(sets) - 1, "fractures grid: joint_set in range")


def check_outline_aperture(g, a, s):
    sets = s["case"].get("joint_set", [])
    js = cell_array(g, "joint_set")
    want = np.array([sets[j].get("aperture", 1e-4) if j >= 0 else np.nan for j in js])
    check(np.all(a > 0) and np.array_equal(a[js >= 0], want[js >= 0]), "fractures grid: aperture of each joint set")


OUTLINE_CHECKS = {"fracture": check_outline_fracture, "joint_set": check_outline_joint_set,
                  "aperture": check_outline_aperture}


def connectivity_length(g):
    """Sum over the cells of their vertex counts."""
    return sum(g.GetCell(i).GetNumberOfPoints() for i in range(g.GetNumberOfCells()))


def check_grid_arrays(name, g, checks, s):
    for k in range(g.GetCellData().GetNumberOfArrays()):
        array = g.GetCellData().GetArrayName(k)
        if array not in checks:
            FAILURES.append(f"{name}: cell array '{array}' has no check in {os.path.basename(__file__)}")
            continue
        checks[array](g, cell_array(g, array), s)
    check(g.GetPointData().GetNumberOfArrays() == 0, f"{name}: no point arrays")


def check_blocks_grid(g, s, moved):
    b, f = s["blocks"]["count"], s["blocks"]["faces_total"]
    check(g.GetNumberOfCells() == f, f"blocks: {g.GetNumberOfCells()} cells = blocks.faces_total {f}")
    # Every block has its own vertices and is a convex polyhedron (genus 0): V - E + F = 2 per block, with
    # 2 E the connectivity length, so V = 2 B - F + L / 2 over the model.
    length = connectivity_length(g)
    euler = 2 * b - f + length // 2
    check(length % 2 == 0 and g.GetNumberOfPoints() == euler,
          f"blocks: {g.GetNumberOfPoints()} points = 2 B - F + E = {euler} (Euler, one vertex set per block)")
    lo, hi = np.array(s["case"]["domain"]["min"]), np.array(s["case"]["domain"]["max"])
    pts = vtk_to_numpy(g.GetPoints().GetData())
    tol = 1e-9 * np.linalg.norm(hi - lo)
    if not moved:
        check(np.all(pts >= lo - tol) and np.all(pts <= hi + tol), "blocks: every vertex inside the domain box")
    check_grid_arrays("blocks", g, BLOCK_CHECKS, s)


def check_png(png, size):
    r = vtkPNGReader()
    r.SetFileName(png)
    r.Update()
    img = r.GetOutput()
    dims = img.GetDimensions()
    check((dims[0], dims[1]) == size, f"PNG size {dims[:2]} = {size}")
    rgb = vtk_to_numpy(img.GetPointData().GetScalars())[:, :3]
    background = np.all(rgb == 255, axis=1).mean()
    colours = len(np.unique(rgb[:, 0] * 65536 + rgb[:, 1] * 256 + rgb[:, 2]))
    check(0.2 < background < 0.95 and colours > 20,
          f"PNG shows the model: {100 * (1 - background):.0f} % covered, {colours} colours")


def main(argv):
    out, png = argv[0], argv[1]
    color = argv[argv.index("--color") + 1] if "--color" in argv else "joint_set"
    camera = argv[argv.index("--camera") + 1] if "--camera" in argv else "iso"
    s = json.load(open(os.path.join(out, "summary.json")))
    check(s["status"] == "ok", "the run succeeded")
    xdmf = os.path.join(out, "results.xdmf")
    reader = render.open_results(xdmf)
    times = render.snapshot_times(reader)
    mechanics = "mechanics" in s
    if mechanics:
        check(len(times) >= 2 and times[0] == 0.0 and close(times[-1], s["mechanics"]["time"], 1e-12),
              f"snapshots from 0 to mechanics.time: {times}")
    else:
        check(times == [], "a cut-only file has no snapshots")
    reader.UpdatePipeline(times[-1] if times else 0.0)
    data = sm.Fetch(reader)
    names = [data.GetMetaData(i).Get(data.NAME()) for i in range(data.GetNumberOfBlocks())]
    check(names[0] == "blocks", f"grids {names}: 'blocks' first")
    check_blocks_grid(data.GetBlock(0), s, moved=mechanics)
    if "fractures" in names:
        g = data.GetBlock(names.index("fractures"))
        check(0 < g.GetNumberOfCells() <= s["blocks"]["fractures"], "fractures grid: at most one outline per fracture")
        check_grid_arrays("fractures", g, OUTLINE_CHECKS, s)
    size = (800, 600)
    render.render(xdmf, png, color=color, camera=camera, size=size)
    check_png(png, size)
    for f in FAILURES:
        print("check_results.py: FAILED: " + f, file=sys.stderr)
    print(f"{xdmf}: {len(FAILURES)} failed checks; {png} rendered coloured by {color}")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
