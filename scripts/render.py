#!/usr/bin/env pvpython
"""Renders a Talus results file (results.xdmf) to a PNG with ParaView, for a person who just wants to look.

    pvbatch scripts/render.py out/default/results.xdmf -o default.png --color joint_set
    scripts/with-display.sh pvbatch scripts/render.py out/slope_planar/results.xdmf --color displacement
    scripts/with-display.sh pvbatch scripts/render.py out/flow_dfn_heads/results.xdmf --color head

Block results (the cut, mechanics snapshots): --color block | joint_set | fracture | origin | block_volume |
displacement | velocity (or any other cell array of the file). Flow results (results.xdmf of a flow-only
case, flow.xdmf after a cut; docs/io.md, "Flow results"): the fractures' mesh or graph, --color head |
pressure | head_gradient_x (node arrays) or flux | velocity | aperture | transmissivity | fracture (cell
arrays). Vectors are coloured by magnitude. --camera iso | top | north | south | east | west (the side the
camera looks from; iso: from the south-east, above), --time (default: the last snapshot), --size WxH,
--log (a logarithmic colour scale, for fluxes spanning decades), --fractures (block results: draw the
fracture outlines too), --outer (coloured by joint_set or fracture only the fracture faces of the blocks
are drawn, so that the joints inside are seen; this draws the outer faces too). pvbatch needs a display:
on a machine without a screen scripts/with-display.sh (or xvfb-run) gives it a virtual one. An array the
file does not have gets an error naming the arrays it has. docs/io.md, "ParaView".
"""

import argparse
import sys

from paraview import simple as pv

CAMERAS = {  # direction from the focal point to the camera, view-up
    "iso": ((1.0, -1.0, 0.8), (0.0, 0.0, 1.0)),
    "top": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),
    "north": ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
    "south": ((0.0, -1.0, 0.0), (0.0, 0.0, 1.0)),
    "east": ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    "west": ((-1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
}
CATEGORICAL = {"block", "joint_set", "fracture", "origin"}  # integer tags: one colour per value


def open_results(path):
    """The reader of results.xdmf (ParaView's XDMF reader), its information updated."""
    reader = pv.XDMFReader(FileNames=[path])
    reader.UpdatePipelineInformation()
    return reader


def snapshot_times(reader):
    """Times of the file's snapshots [s] (empty for a file of the cut only)."""
    return [float(t) for t in reader.TimestepValues]


UNITS = {"displacement": "m", "velocity": "m/s", "head": "m", "pressure": "Pa", "flux": "m^2/s",
         "aperture": "m", "transmissivity": "m^2/s", "block_volume": "m^3"}


def grid(reader, name):
    """The block of the reader's output named `name` ("blocks" or "fractures"), as a filter."""
    return pv.ExtractBlock(Input=reader, Selectors=["/Root/" + name])


def is_flow(reader):
    """A flow results file: one grid (the fractures' mesh or graph), read as one dataset, not blocks."""
    return list(reader.GetProperty("GridStatus"))[::2] in (["fracture_mesh"], ["fracture_graph"])


def cell_arrays(source):
    """Names of the cell arrays of a filter's output."""
    return [source.CellData[i].Name for i in range(len(source.CellData))]


def point_arrays(source):
    """Names of the point (node) arrays of a filter's output."""
    return [source.PointData[i].Name for i in range(len(source.PointData))]


def show_source(reader, color, t, outer):
    """What is drawn and where `color` lives: (source, "CELLS" or "POINTS", data of the array). The blocks
    of a block file (coloured by joint_set or fracture, unless `outer`, only their fracture faces), or the
    mesh or graph of a flow file. Raises ValueError for an array the file does not have."""
    flow = is_flow(reader)
    source = reader if flow else grid(reader, "blocks")
    source.UpdatePipeline(t)
    cells, points = cell_arrays(source), point_arrays(source) if flow else []
    if color not in cells + points:
        raise ValueError(f"{reader.FileNames[0]} has no {'node or cell' if flow else 'cell'} array '{color}' at "
                         f"t = {t:g} s; it has: {', '.join(cells + points)}")
    where = "CELLS" if color in cells else "POINTS"
    data = (source.CellData if where == "CELLS" else source.PointData)[color]
    if color in ("joint_set", "fracture") and not outer and not flow:
        # The outer faces carry no joint set (-1) and would hide the joints: show the fracture faces only.
        blocks = source
        source = pv.Threshold(Input=blocks)
        # Set after creation: given to the constructor, ParaView's defaults for an input that already has
        # data (the first array, its range) replace them.
        source.Scalars = ["CELLS", color]
        source.LowerThreshold, source.UpperThreshold = 0, 1e9
        source.UpdatePipeline(t)
    return source, where, data


def render(path, png, color="joint_set", camera="iso", time=None, size=(1200, 900), fractures=False, outer=False,
           log=False):
    """Renders results file `path` coloured by array `color` from camera preset `camera` at `time` [s]
    (None: the last snapshot) into `png`: the blocks of a block file (coloured by joint_set or fracture,
    only the fracture faces unless `outer`), the fracture mesh or graph of a flow file. `log`: logarithmic
    colour scale. Raises ValueError for an unknown camera or an array the file does not have. Returns the
    time drawn [s]."""
    if camera not in CAMERAS:
        raise ValueError(f"unknown camera '{camera}'; expected one of {', '.join(CAMERAS)}")
    reader = open_results(path)
    times = snapshot_times(reader)
    t = time if time is not None else (times[-1] if times else 0.0)
    source, where, data = show_source(reader, color, t, outer)
    view = pv.CreateView("RenderView")
    view.ViewSize = list(size)
    view.ViewTime = t
    view.OrientationAxesVisibility = 1
    view.Background = [1.0, 1.0, 1.0]
    try:  # ParaView >= 5.10 uses a palette unless told not to
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    shown = pv.Show(source, view)
    if is_flow(reader):  # many small elements: their edges would hide the colours; the box for orientation
        shown.Representation = "Surface"
        shown.LineWidth = 3.0  # the pipes of a graph
        shown.Ambient, shown.Diffuse = 0.35, 0.75  # fractures seen edge-on stay readable
        box = pv.Show(pv.Outline(Input=source), view)
        box.AmbientColor = box.DiffuseColor = [0.3, 0.3, 0.3]
    else:
        shown.Representation = "Surface With Edges"
        shown.EdgeColor = [0.15, 0.15, 0.15]
    pv.ColorBy(shown, (where, color, "Magnitude") if data.GetNumberOfComponents() == 3 else (where, color))
    lut = pv.GetColorTransferFunction(color)
    if color in CATEGORICAL:  # one colour per integer value
        lo, hi = data.GetRange()
        lut.ApplyPreset("Rainbow Uniform", True)
        lut.Discretize = 1
        lut.NumberOfTableValues = int(hi - lo) + 1
        lut.RescaleTransferFunction(lo - 0.5, hi + 0.5)
    else:
        lut.ApplyPreset("Viridis (matplotlib)", True)
        shown.RescaleTransferFunctionToDataRange(True, False)
        if log:
            lo, hi = data.GetRange(-1)
            lut.UseLogScale = 1
            lut.RescaleTransferFunction(max(lo, hi * 1e-8, 1e-300), max(hi, 1e-300))
    bar = pv.GetScalarBar(lut, view)
    graph = is_flow(reader) and list(reader.GetProperty("GridStatus"))[0] == "fracture_graph"
    unit = "m^3/s" if graph and color == "flux" else UNITS.get(color)  # a pipe carries a flow rate
    bar.Title = color + (f" [{unit}]" if unit else "")
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    shown.SetScalarBarVisibility(view, True)
    if fractures and not is_flow(reader):
        outline = pv.Show(grid(reader, "fractures"), view)
        outline.Representation = "Wireframe"
        outline.AmbientColor = outline.DiffuseColor = [0.6, 0.1, 0.1]
    direction, up = CAMERAS[camera]
    view.ResetCamera()
    cam = view.GetActiveCamera()
    focal = cam.GetFocalPoint()
    cam.SetPosition(*[f + d for f, d in zip(focal, direction)])
    cam.SetViewUp(*up)
    view.ResetCamera()
    cam.Dolly(1.15)
    pv.Render(view)
    pv.SaveScreenshot(png, view, ImageResolution=list(size))
    pv.Delete(view)
    return t


def main(argv=None):
    """Command line: see the module doc."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("results", help="results.xdmf of a run")
    p.add_argument("-o", "--output", default="results.png", help="PNG to write (default results.png)")
    p.add_argument("--color", default="joint_set", help="array to colour by (default joint_set)")
    p.add_argument("--camera", default="iso", choices=sorted(CAMERAS), help="camera preset (default iso)")
    p.add_argument("--time", type=float, default=None, help="snapshot time [s] (default: the last)")
    p.add_argument("--size", default="1200x900", help="image size WxH in pixels (default 1200x900)")
    p.add_argument("--fractures", action="store_true", help="draw the fracture outlines too")
    p.add_argument("--outer", action="store_true", help="with --color joint_set or fracture: draw the outer faces too")
    p.add_argument("--log", action="store_true", help="logarithmic colour scale")
    a = p.parse_args(argv)
    try:
        w, h = (int(x) for x in a.size.lower().split("x"))
        t = render(a.results, a.output, a.color, a.camera, a.time, (w, h), a.fractures, a.outer, a.log)
    except ValueError as e:
        print(f"render.py: {e}", file=sys.stderr)
        return 2
    print(f"{a.output}: {a.results} at t = {t:g} s, coloured by {a.color}, camera {a.camera}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
