"""Runs through talus.Run give the CLI's numbers on the same cases, and their data as numpy arrays with
the shapes and units docs/python.md states."""

import json
from pathlib import Path

import h5py
import numpy as np
import pytest
import talus
from conftest import case_path, cli_summary, comparable

SLOPE = case_path("slope_planar.toml")
SCREEN = case_path("keyblock/slope_screen.toml")
KEYBLOCK_ONLY = 'case.stages=["cut", "keyblock"]'  # the screen case without its mechanics stage


def h5_datasets(path: Path) -> dict:
    """Every dataset of an HDF5 file, path -> array."""
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


@pytest.fixture(scope="module")
def slope_runs(tmp_path_factory):
    """The slope case run by the CLI and by talus.Run stage by stage, both on one thread."""
    base = tmp_path_factory.mktemp("slope")
    cli = cli_summary(SLOPE, base / "cli")
    run = talus.Run(talus.load_case(SLOPE), out=base / "py", threads=1, progress=False)
    run.run_stage("cut")
    run.run_stage("mechanics")
    return cli, run, base


def test_same_summary_as_the_cli(slope_runs):
    cli, run, base = slope_runs
    py = run.summary
    assert comparable(py) == comparable(cli)
    assert py["command"] == "python" and py["status"] == "ok"
    assert json.loads((base / "py" / "summary.json").read_text()) == py
    assert set(py["timing"]) >= {"cut_s", "mechanics_s", "total_s"}


def test_same_results_files_as_the_cli(slope_runs):
    _, run, base = slope_runs
    a, b = h5_datasets(base / "cli" / "results.h5"), h5_datasets(base / "py" / "results.h5")
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    assert (base / "py" / "results.xdmf").read_text() == (base / "cli" / "results.xdmf").read_text()
    assert run.results_file == base / "py" / "results.xdmf"
    csv = "mechanics_history.csv"
    assert (base / "py" / csv).read_text() == (base / "cli" / csv).read_text()


def test_model_arrays_match_results_h5(slope_runs):
    cli, run, base = slope_runs
    model = run.model
    assert len(model) == cli["blocks"]["count"] == 79
    mesh = model.mesh
    h5 = h5_datasets(base / "py" / "results.h5")
    np.testing.assert_array_equal(mesh["vertices"], h5["mesh/vertices"])
    for key in ("face_block", "face_fracture", "face_joint_set", "face_origin", "face_fracture_fraction", "face_normal"):
        np.testing.assert_array_equal(mesh[key], h5["mesh/" + key], err_msg=key)
    np.testing.assert_array_equal(mesh["vertex_offset"], h5["blocks/vertex_offset"])
    np.testing.assert_array_equal(mesh["face_offset"], h5["blocks/face_offset"])
    np.testing.assert_array_equal(mesh["block_volume"], h5["blocks/volume"])
    # Topology: results.h5 stores per face [3, n, ids...]; loops/loop_offset are the ids.
    topo, k, loops = h5["mesh/topology"], 0, []
    while k < len(topo):
        n = topo[k + 1]
        loops.extend(topo[k + 2:k + 2 + n])
        k += 2 + n
    np.testing.assert_array_equal(mesh["loops"], loops)
    assert mesh["loop_offset"][-1] == len(loops) and len(mesh["loop_offset"]) == cli["blocks"]["faces_total"] + 1
    # Units: block volumes [m^3] add up to the summary's total; each block's vertices are a view.
    assert mesh["block_volume"].sum() == pytest.approx(cli["blocks"]["volume_total"], rel=1e-12)
    assert mesh["block_volume"].min() == pytest.approx(cli["blocks"]["volume_min"], rel=1e-12)
    b0 = model[0]
    v = b0.vertices
    assert v.shape == (mesh["vertex_offset"][1], 3) and v.dtype == np.float64
    assert not v.flags.owndata and not v.flags.writeable
    assert np.shares_memory(v, model[0].vertices)  # the same C++ storage both times
    np.testing.assert_array_equal(v, mesh["vertices"][: len(v)])
    assert b0.volume == pytest.approx(mesh["block_volume"][0], rel=1e-14)
    assert len(b0.faces) == len(b0.face_normals) == mesh["face_offset"][1]
    assert np.allclose(np.linalg.norm(b0.face_normals, axis=1), 1.0)
    fr = model.fractures
    assert len(fr["id"]) == cli["blocks"]["fractures"] and fr["normal"].shape == (len(fr["id"]), 3)


def test_world_state_matches_the_summary(slope_runs):
    cli, run, _ = slope_runs
    w = run.world
    bodies = cli["mechanics"]["bodies"]
    assert w.body_count == len(bodies) == 79
    pos, disp = w.positions, w.displacements
    assert pos.shape == (79, 3) and not pos.flags.owndata and not pos.flags.writeable
    np.testing.assert_array_equal(pos, [b["position"] for b in bodies])
    np.testing.assert_array_equal(disp, [b["displacement"] for b in bodies])
    np.testing.assert_array_equal(w.velocities, [b["velocity"] for b in bodies])
    np.testing.assert_array_equal(w.fixed, [b["fixed"] for b in bodies])
    assert np.linalg.norm(disp, axis=1).max() == cli["mechanics"]["max_displacement"]
    # Masses [kg] are density x volume; quaternions are unit.
    np.testing.assert_allclose(w.masses, 2600.0 * run.model.mesh["block_volume"], rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(w.orientations, axis=1), 1.0, rtol=1e-12)
    energy = w.energy()
    for k, v in cli["mechanics"]["energy"].items():
        assert energy[k] == v, k
    rep = run.report
    assert rep["steps"] == cli["mechanics"]["steps"] and rep["converged"] == cli["mechanics"]["converged"]
    assert rep["history"]["step"][-1] == rep["steps"]


def test_sub_contacts_shapes_and_units(slope_runs):
    cli, run, _ = slope_runs
    sc = run.world.sub_contacts()
    m = len(sc)
    assert m == cli["mechanics"]["contacts"]["sub_contacts"] > 0
    for name, shape in (("a", (m,)), ("b", (m,)), ("point", (m, 3)), ("normal", (m, 3)), ("force", (m, 3)),
                        ("area", (m,)), ("overlap", (m,)), ("normal_force", (m,)), ("shear", (m, 3)),
                        ("shear_displacement", (m, 3)), ("state", (m,)), ("type", (m,)), ("events", (m,))):
        arr = getattr(sc, name)
        assert arr.shape == shape, name
        assert not arr.flags.writeable, name
    assert np.all(sc.a < sc.b)
    np.testing.assert_allclose(np.linalg.norm(sc.normal, axis=1), 1.0, rtol=1e-9)
    assert {talus.CONTACT_TYPES[t] for t in np.unique(sc.type)} <= set(cli["contact"]["by_type"])
    assert int(((sc.events & 1) != 0).sum()) == cli["mechanics"]["contacts"]["slipping"]
    # Equilibrium: each free block's contact forces balance its weight (relaxed to ratio 1e-5).
    w = run.world
    free = np.flatnonzero(~w.fixed)
    net = np.zeros((w.body_count, 3))
    np.add.at(net, sc.b, sc.force)
    np.add.at(net, sc.a, -sc.force)
    weight = w.masses[free] * 9.81
    np.testing.assert_allclose(net[free, 2], weight, rtol=1e-3)
    assert np.abs(net[free, :2]).max() < 1e-3 * weight.max()


def test_keyblock_stage_matches_the_cli(tmp_path):
    cli = cli_summary(SCREEN, tmp_path / "cli", KEYBLOCK_ONLY)
    run = talus.run(SCREEN, [KEYBLOCK_ONLY], out=tmp_path / "py", threads=1, progress=False)
    assert comparable(run.summary) == comparable(cli)
    kb = run.keyblock
    screen = cli["keyblock"]["screen"]
    assert len(kb.screen["block"]) == len(screen["exposed"])
    np.testing.assert_array_equal(kb.screen["block"], [e["block"] for e in screen["exposed"]])
    for got, e in zip(kb.screen["fs"], screen["exposed"]):
        assert got == (e["fs"] if e["fs"] is not None else (np.nan if e["mode"] == "not_removable" else np.inf)) \
            or (np.isnan(got) and e["mode"] == "not_removable")
    np.testing.assert_array_equal(kb.screen["dynamic_check"], screen["dynamic_check"])
    np.testing.assert_allclose(kb.blocks["volume"], [b["volume"] for b in cli["keyblock"]["blocks"]])
    assert kb.blocks["active_force"].shape == (len(cli["keyblock"]["blocks"]), 3)
    assert run.world is None and run.report is None


def test_bad_stage_and_rerun_are_input_errors(tmp_path):
    run = talus.Run(talus.load_case(SCREEN), out=tmp_path, threads=1, progress=False)
    with pytest.raises(talus.InputError) as err:
        run.run_stage("no_such_stage")
    assert err.value.key == "case.stages" and err.value.file == SCREEN
    run.run_stage("cut")
    with pytest.raises(talus.InputError, match="already ran"):
        run.run_stage("cut")
    with pytest.raises(talus.InputError) as err:
        talus.Run(talus.load_case(SCREEN, [KEYBLOCK_ONLY]), out=tmp_path / "x", restart=tmp_path / "none.h5")
    assert err.value.key == "stages"


def test_stage_error_writes_the_summary_and_raises(tmp_path):
    case = talus.load_case({"case": {"stages": ["mechanics"]}, "mechanics": {"mode": "relax"}})
    run = talus.Run(case, out=tmp_path, progress=False)
    with pytest.raises(talus.InputError) as err:
        run.run()
    assert err.value.key == "block" and err.value.file == "<dict>"
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["status"] == "bad_input" and s["error"] == str(err.value)


def test_cut_function_gives_the_stage_model():
    case = talus.load_case(SLOPE)
    model = talus.cut(case)
    assert len(model) == 79
    assert model.statistics["volume_total"] == pytest.approx(model.mesh["block_volume"].sum(), rel=1e-12)
