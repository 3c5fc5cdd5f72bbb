"""Opens a results.xdmf in ParaView (pvbatch, on a virtual display), checks the cell and point counts and every
array against the run's summary.json, and renders a PNG of it with scripts/render.py.

    scripts/with-display.sh pvbatch tests/paraview/check_results.py OUT_DIR PNG [--color ARRAY] [--camera PRESET]

OUT_DIR holds summary.json of one `talus run` and its results: results.xdmf of the blocks (a cut, mechanics
snapshots) and, after a flow stage, the flow file the summary names (flow.results: results.xdmf of a
flow-only case, flow.xdmf after a cut), its fracture mesh or graph. Every array of a file must have a check
here (an array without one fails the test), so a new field is checked once it is added to the CHECKS
tables. The PNG shows the blocks, or the flow grid when there are no blocks. Exit code 0 when every check
holds, 1 and the failed checks on stderr otherwise.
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


# ---- flow results (docs/io.md, "Flow results") ----
def flow_fluid(s):
    """rho g [Pa/m] and mu [Pa s] of the case (the defaults of docs/cases/flow.md where not given)."""
    f = s["case"].get("flow", {})
    return f.get("density", 1000.0) * f.get("gravity", 9.81), f.get("viscosity", 1e-3)


def flow_points(g):
    return vtk_to_numpy(g.GetPoints().GetData())


def flow_elements(g):
    """Node ids of every cell (M, k): triangles or two-node pipes."""
    k = g.GetCell(0).GetNumberOfPoints() if g.GetNumberOfCells() else 3
    return np.array([[g.GetCell(i).GetPointId(j) for j in range(k)] for i in range(g.GetNumberOfCells())])


def triangle_flux(g, head):
    """-T grad h per triangle (M, 3) [m^2/s] from a nodal head and the file's transmissivity, and the
    triangle areas (M,) [m^2]."""
    x = flow_points(g)[flow_elements(g)]
    n = np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0])
    area2 = np.linalg.norm(n, axis=1)
    unit = n / area2[:, None]
    h = head[flow_elements(g)]
    grad = sum(h[:, k, None] * np.cross(unit, x[:, (k + 2) % 3] - x[:, (k + 1) % 3]) for k in range(3)) / area2[:, None]
    return -cell_array(g, "transmissivity")[:, None] * grad, 0.5 * area2


def first_moment(g, flux):
    """sum_e A_e q_e (mesh) or sum_e Q_e (x_1 - x_0) (graph) [m^4/s]: equal to -sum_i x_i r_i over the
    fixed nodes for the discrete system (docs/flow.md, "Flows, balance, tensor")."""
    x = flow_points(g)[flow_elements(g)]
    if flux.ndim == 1:
        return (flux[:, None] * (x[:, 1] - x[:, 0])).sum(axis=0)
    n = np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0])
    return (0.5 * np.linalg.norm(n, axis=1)[:, None] * flux).sum(axis=0)


def flow_box(s):
    return np.array(s["case"]["domain"]["min"], float), np.array(s["case"]["domain"]["max"], float)


def check_flow_fracture(g, a, s):
    n = s["flow"]["network"]
    check(a.min() >= 0 and a.max() < n["input_fractures"], f"fracture: source ids in [0, {n['input_fractures']})")
    check(len(np.unique(a)) <= n["fractures"], "fracture: at most flow.network.fractures pieces carry elements")


def check_flow_aperture(g, a, s):
    ap = s["flow"]["aperture"]
    check(a.min() == ap["min"] and a.max() == ap["max"], f"aperture: range [{a.min()}, {a.max()}] = flow.aperture")


def check_flow_transmissivity(g, a, s):
    rho_g, mu = flow_fluid(s)
    want = rho_g * cell_array(g, "aperture") ** 3 / (12 * mu)
    check(np.allclose(a, want, rtol=1e-12, atol=0), "transmissivity = rho g b^3 / (12 mu)")


def face_axis(s):
    """The axis of the face conditions when they lie on the two faces of one axis, else None."""
    faces = [b["face"] for b in s["case"]["flow"].get("boundary", [])]
    axes = {"xyz".index(f[0]) for f in faces}
    return axes.pop() if len(axes) == 1 else None


def check_flow_flux(g, a, s):
    f = s["flow"]
    mesh = f["discretisation"] == "mesh"
    check(a.shape == ((f["elements"], 3) if mesh else (f["elements"],)), f"flux: shape {a.shape}")
    lo, hi = flow_box(s)
    moment = first_moment(g, a)
    if "tensor" in f and "inflow" not in f:  # the x-gradient solve: its moment is V K[:, 0]
        want = np.prod(hi - lo) * np.array(f["tensor"]["conductivity"])[:, 0]
        check(np.allclose(moment, want, rtol=0, atol=1e-9 * np.abs(want).max()),
              f"flux: first moment / V {moment / np.prod(hi - lo)} = flow.tensor.conductivity[:, 0]")
    axis = face_axis(s)
    if "inflow" in f and axis is not None:  # conditions on the two faces of one axis: moment = L Q
        name = "xyz"[axis]
        q = f["face_inflow"]
        want = -(lo[axis] * q[name + "-"] + hi[axis] * q[name + "+"])
        check(abs(moment[axis] - want) <= 1e-9 * abs(want) and abs(want / (hi - lo)[axis] - f["inflow"]) <= 1e-9 * f["inflow"],
              f"flux: first moment along {name} {moment[axis]} = L x inflow {want}")
    if mesh and "head" in point_names(g):
        q, _ = triangle_flux(g, vtk_to_numpy(g.GetPointData().GetArray("head")))
        check(np.allclose(a, q, rtol=0, atol=1e-9 * np.abs(a).max()), "flux = -T grad(head) per triangle")


def check_flow_velocity(g, a, s):
    b, q = cell_array(g, "aperture"), cell_array(g, "flux")
    if q.ndim == 2:
        check(np.allclose(a * b[:, None], q, rtol=1e-12, atol=0), "velocity = flux / aperture")
    else:  # pipes: Q / (b w), w the pipe width, at most the box diagonal
        lo, hi = flow_box(s)
        moving = q != 0
        width = q[moving] / (a[moving] * b[moving])
        check(np.all(width > 0) and np.all(width <= np.linalg.norm(hi - lo) * (1 + 1e-12)),
              "velocity = flow rate / (aperture x pipe width), 0 < width <= box diagonal")


def check_flow_head(g, a, s):
    pts, tol = flow_points(g), 1e-9 * np.linalg.norm(np.subtract(*flow_box(s)))
    lo, hi = flow_box(s)
    taken = np.zeros(len(a), bool)
    values = []
    for c in s["case"]["flow"].get("boundary", []):
        axis, side = "xyz".index(c["face"][0]), c["face"][1]
        on = np.abs(pts[:, axis] - (lo if side == "-" else hi)[axis]) <= tol
        if "head" in c:
            values.append(c["head"])
            check(np.all(a[on & ~taken] == c["head"]), f"head = {c['head']} on face {c['face']}")
        taken |= on
    if values:
        span = max(values) - min(values)
        inside = (a >= min(values) - 1e-9 * span) & (a <= max(values) + 1e-9 * span)
        check(np.all(inside | (a == 0)), "head within the range of the face heads (0: inactive clusters)")


def check_flow_pressure(g, a, s):
    rho_g, _ = flow_fluid(s)
    want = rho_g * (vtk_to_numpy(g.GetPointData().GetArray("head")) - flow_points(g)[:, 2])
    check(np.allclose(a, want, rtol=0, atol=1e-12 * np.abs(want).max()), "pressure = rho g (head - z)")


def check_flow_gradient_head(axis):
    def check_gradient(g, a, s):
        lo, hi = flow_box(s)
        pts = flow_points(g)
        tol = 1e-9 * np.linalg.norm(hi - lo)
        on_face = np.any((np.abs(pts - lo) <= tol) | (np.abs(pts - hi) <= tol), axis=1)
        want = -(pts[:, axis] - 0.5 * (lo + hi)[axis])
        name = "head_gradient_" + "xyz"[axis]
        check(np.allclose(a[on_face], want[on_face], rtol=0, atol=1e-12 * np.abs(want).max()),
              f"{name} = -(x - centre) on the box faces")
        if s["flow"]["discretisation"] == "mesh":  # the flux of this head field gives column axis of K
            q, area = triangle_flux(g, a)
            k = (area[:, None] * q).sum(axis=0) / np.prod(hi - lo)
            want_k = np.array(s["flow"]["tensor"]["conductivity"])[:, axis]
            check(np.allclose(k, want_k, rtol=0, atol=1e-9 * np.abs(np.array(s["flow"]["tensor"]["conductivity"])).max()),
                  f"{name}: sum A q / V = flow.tensor.conductivity[:, {axis}] ({k} vs {want_k})")
    return check_gradient


FLOW_CELL_CHECKS = {"fracture": check_flow_fracture, "aperture": check_flow_aperture,
                    "transmissivity": check_flow_transmissivity, "flux": check_flow_flux,
                    "velocity": check_flow_velocity}
FLOW_POINT_CHECKS = {"head": check_flow_head, "pressure": check_flow_pressure,
                     **{"head_gradient_" + "xyz"[a]: check_flow_gradient_head(a) for a in range(3)}}


def point_names(g):
    return [g.GetPointData().GetArrayName(k) for k in range(g.GetPointData().GetNumberOfArrays())]


def check_flow_grid(g, s):
    f = s["flow"]
    check(g.GetNumberOfPoints() == f["nodes"], f"flow: {g.GetNumberOfPoints()} points = flow.nodes {f['nodes']}")
    check(g.GetNumberOfCells() == f["elements"], f"flow: {g.GetNumberOfCells()} cells = flow.elements {f['elements']}")
    k = 3 if f["discretisation"] == "mesh" else 2
    check(all(g.GetCell(i).GetNumberOfPoints() == k for i in range(g.GetNumberOfCells())),
          f"flow: every cell has {k} nodes ({f['discretisation']})")
    lo, hi = flow_box(s)
    tol = 1e-9 * np.linalg.norm(hi - lo)
    pts = flow_points(g)
    check(np.all(pts >= lo - tol) and np.all(pts <= hi + tol), "flow: every node inside the domain box")
    for k in range(g.GetCellData().GetNumberOfArrays()):
        name = g.GetCellData().GetArrayName(k)
        if name not in FLOW_CELL_CHECKS:
            FAILURES.append(f"flow: cell array '{name}' has no check in {os.path.basename(__file__)}")
            continue
        FLOW_CELL_CHECKS[name](g, cell_array(g, name), s)
    for name in point_names(g):
        if name not in FLOW_POINT_CHECKS:
            FAILURES.append(f"flow: point array '{name}' has no check in {os.path.basename(__file__)}")
            continue
        FLOW_POINT_CHECKS[name](g, vtk_to_numpy(g.GetPointData().GetArray(name)), s)
    want = ({"head", "pressure"} if "inflow" in f else set()) | (
        {"head_gradient_x", "head_gradient_y", "head_gradient_z"} if "tensor" in f else set())
    check(set(point_names(g)) == want, f"flow: node arrays {point_names(g)} = {sorted(want)}")


def check_block_file(xdmf, s):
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


def check_flow_file(xdmf, s):
    reader = render.open_results(xdmf)
    check(render.is_flow(reader), f"{os.path.basename(xdmf)}: one grid, fracture_mesh or fracture_graph")
    check(render.snapshot_times(reader) == [], "a flow file has no snapshots")
    reader.UpdatePipeline(0.0)
    check_flow_grid(sm.Fetch(reader), s)


def main(argv):
    out, png = argv[0], argv[1]
    color = argv[argv.index("--color") + 1] if "--color" in argv else "joint_set"
    camera = argv[argv.index("--camera") + 1] if "--camera" in argv else "iso"
    s = json.load(open(os.path.join(out, "summary.json")))
    check(s["status"] == "ok", "the run succeeded")
    files = []
    if "blocks" in s:
        files.append(os.path.join(out, "results.xdmf"))
        check_block_file(files[-1], s)
    if "flow" in s:
        check("results" in s["flow"], "the flow stage wrote results (flow.results)")
        files.append(os.path.join(out, s["flow"].get("results", "results.xdmf")))
        check_flow_file(files[-1], s)
    size = (800, 600)
    render.render(files[0], png, color=color, camera=camera, size=size)
    check_png(png, size)
    for f in FAILURES:
        print("check_results.py: FAILED: " + f, file=sys.stderr)
    print(f"{', '.join(files)}: {len(FAILURES)} failed checks; {png} rendered coloured by {color}")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
