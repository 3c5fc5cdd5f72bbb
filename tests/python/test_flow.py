"""Flow results in Python (talus.Run.flow, talus.flow, FlowResults.resolve): the numbers of `talus flow` on
the cases of cases/flow/, the arrays' shapes, dtypes, units and views, and the closed forms: the cubic law
Q = b^3 W dp / (12 mu L) through one fracture and Snow's tensor of persistent sets."""

import json
import threading
from pathlib import Path

import h5py
import numpy as np
import pytest
import talus
from conftest import case_path, cli_summary, comparable, run_cli

SINGLE = case_path("flow/single_fracture.toml")
SNOW = case_path("flow/snow_three_sets.toml")
DFN = case_path("flow/dfn_heads.toml")
STUDY = case_path("flow/dfn_p32_study.toml")
STUDY_SMALL = ["flow.study.p32=[0.2, 0.6]", "flow.study.seeds=2"]

# single_fracture.toml: b = 2e-4 m, W = 3 m (box height), L = 10 m, heads 3 and 1 m, water.
B, W, L, DH, RHO_G, MU = 2e-4, 3.0, 10.0, 2.0, 1000.0 * 9.81, 1e-3
# snow_three_sets.toml: k_ii = sum over the other two sets of b^3 / (12 s) [m^2].
SNOW_K = np.diag([8e-12 / 24 + 3.375e-12 / 18, 1e-12 / 12 + 3.375e-12 / 18, 1e-12 / 12 + 8e-12 / 24])


def cubic_law(b, dh=DH, rho_g=RHO_G, mu=MU, width=W, length=L):
    """Q = b^3 W dp / (12 mu L), dp = rho g dh [m^3/s]."""
    return b**3 * width * rho_g * dh / (12 * mu * length)


def h5_datasets(path: Path) -> dict:
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


def without_times(summary: dict) -> dict:
    s = comparable(summary)
    s.get("flow", {}).pop("timing", None)
    return s


def py_run(case, out, *sets):
    run = talus.Run(talus.load_case(case, list(sets)), out=out, threads=1, progress=False)
    run.run()
    return run


# ---- the CLI's numbers ----
@pytest.mark.parametrize("case,sets", [(SINGLE, []), (SINGLE, ["flow.discretisation='graph'"]), (SNOW, []),
                                       (DFN, []), (STUDY, STUDY_SMALL)],
                         ids=["single", "single_graph", "snow", "dfn", "study"])
def test_summary_and_files_equal_talus_flow(case, sets, tmp_path):
    args = ["flow", case, "--quiet", "--threads", "1", "--out", str(tmp_path / "cli")]
    for s in sets:
        args += ["--set", s]
    r = run_cli(*args)
    assert r.returncode == 0, r.stderr
    cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    run = py_run(case, tmp_path / "py", *sets)
    assert without_times(run.summary) == without_times(cli)
    if "study" in cli["flow"]:
        assert run.flow is None
        assert (tmp_path / "py" / "flow_study.csv").read_text() == (tmp_path / "cli" / "flow_study.csv").read_text()
        return
    a, b = h5_datasets(tmp_path / "cli" / "results.h5"), h5_datasets(tmp_path / "py" / "results.h5")
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    assert (tmp_path / "py" / "results.xdmf").read_text() == (tmp_path / "cli" / "results.xdmf").read_text()


@pytest.fixture(scope="module")
def dfn_run(tmp_path_factory):
    """cases/flow/dfn_heads.toml through talus.Run, with the tensor too."""
    return py_run(DFN, tmp_path_factory.mktemp("dfn"), "flow.tensor=true")


@pytest.fixture(scope="module")
def snow_run(tmp_path_factory):
    return py_run(SNOW, tmp_path_factory.mktemp("snow"))


def test_numbers_equal_the_summary(dfn_run):
    f, s = dfn_run.flow, dfn_run.summary["flow"]
    assert f.inflow == s["inflow"] and f.outflow == s["outflow"] and f.balance_error == s["balance_error"]
    assert f.face_inflow == s["face_inflow"] and f.percolates == s["percolates"]
    assert f.unknowns == s["unknowns"] and f.inactive_nodes == s["inactive_nodes"]
    assert f.memory_bytes == s["memory_bytes"]
    assert f.solver["solver"] == s["solver"] == "cholmod"
    assert f.solver["iterations"] == s["iterations"] and f.solver["residual"] == s["residual"]
    assert f.network.counts == s["network"]
    assert len(f.network) == s["network"]["fractures"] and f.network.intersections == s["network"]["intersections"]
    assert len(f.network.clusters) == s["network"]["clusters"]
    assert len(f.nodes) == s["nodes"] and len(f.elements) == s["elements"]
    assert len(f.couplings["g"]) == s["couplings"]
    assert f.mesh_quality["min_angle_deg"] == s["mesh"]["min_angle_deg"]
    assert f.mesh_quality["element_size"] == s["element_size"]
    assert f.hydraulic_aperture.min() == s["aperture"]["min"] and f.hydraulic_aperture.max() == s["aperture"]["max"]
    t, st = f.tensor, s["tensor"]
    np.testing.assert_array_equal(t.permeability, st["permeability"])
    np.testing.assert_array_equal(t.symmetric, st["symmetric"])
    np.testing.assert_array_equal(t.conductivity, st["conductivity"])
    np.testing.assert_array_equal(t.principal, st["principal"])
    np.testing.assert_array_equal(t.directions, st["directions"])
    assert t.asymmetry == st["asymmetry"] and t.balance_error == st["balance_error"]
    assert t.unknowns == st["unknowns"]
    np.testing.assert_array_equal(t.face_outflow, [[row[face] for face in talus.BOX_FACES] for row in st["face_outflow"]])
    assert [r["iterations"] for r in t.reports] == st["iterations"]
    assert f.timing["solve_s"] == s["timing"]["solve_s"]


def test_arrays_equal_results_h5(dfn_run):
    f = dfn_run.flow
    h5 = h5_datasets(dfn_run.out / "results.h5")
    np.testing.assert_array_equal(f.nodes, h5["flow/nodes"])
    np.testing.assert_array_equal(f.elements, h5["flow/elements"])
    np.testing.assert_array_equal(f.element_fracture, h5["flow/element/network_fracture"])
    np.testing.assert_array_equal(f.element_source, h5["flow/element/fracture"])
    np.testing.assert_array_equal(f.network.fractures["source"][f.element_fracture], f.element_source)
    for name in ("head", "pressure"):
        np.testing.assert_array_equal(getattr(f, name), h5["flow/node/" + name], err_msg=name)
    for name in ("flux", "velocity", "aperture", "transmissivity"):
        np.testing.assert_array_equal(getattr(f, name), h5["flow/element/" + name], err_msg=name)
    for g, axis in enumerate("xyz"):
        np.testing.assert_array_equal(f.tensor.heads[g], h5["flow/node/head_gradient_" + axis])
    with h5py.File(dfn_run.out / "results.h5", "r") as h:  # the units docs/python.md states
        units = {k: h[k].attrs["unit"] for k in ("flow/node/head", "flow/node/pressure", "flow/element/flux",
                                                  "flow/element/velocity", "flow/element/transmissivity")}
    assert units == {"flow/node/head": b"m", "flow/node/pressure": b"Pa", "flow/element/flux": b"m^2/s",
                     "flow/element/velocity": b"m/s", "flow/element/transmissivity": b"m^2/s"}


def test_shapes_dtypes_and_views(dfn_run):
    f = dfn_run.flow
    n, m, nf = len(f.nodes), len(f.elements), len(f.network)
    shapes = {"nodes": ((n, 3), np.float64), "node_faces": ((n,), np.uint8), "elements": ((m, 3), np.int32),
              "element_fracture": ((m,), np.int32), "element_source": ((m,), np.int32),
              "element_size": ((m,), np.float64), "head": ((n,), np.float64), "pressure": ((n,), np.float64),
              "reaction": ((n,), np.float64), "fixed": ((n,), np.bool_), "boundary_face": ((n,), np.int32),
              "flux": ((m, 3), np.float64), "velocity": ((m, 3), np.float64), "aperture": ((m,), np.float64),
              "transmissivity": ((m,), np.float64), "hydraulic_aperture": ((nf,), np.float64),
              "mechanical_aperture": ((nf,), np.float64),
              "coupling_flux": ((len(f.couplings["i"]),), np.float64)}
    for name, (shape, dtype) in shapes.items():
        a = getattr(f, name)
        assert a.shape == shape and a.dtype == dtype, name
    views = ["nodes", "node_faces", "elements", "element_fracture", "element_size", "head", "reaction",
             "coupling_flux", "transmissivity", "hydraulic_aperture", "mechanical_aperture", "boundary_face"]
    for name in views:  # a view of the C++ array: the same memory at every access, read-only
        a, b = getattr(f, name), getattr(f, name)
        assert np.shares_memory(a, b) and not a.flags.writeable, name
    for name in ("pressure", "flux", "velocity", "aperture", "element_source"):  # computed: copies
        assert not np.shares_memory(getattr(f, name), getattr(f, name)), name
    net = f.network
    fr, tr = net.fractures, net.traces
    assert fr["normal"].shape == (nf, 3) and fr["area"].shape == (nf,) and len(fr["polygon"]) == nf
    assert np.shares_memory(fr["normal"], net.fractures["normal"]) and not fr["normal"].flags.writeable
    assert tr["p"].shape == (len(tr["a"]), 3) and np.shares_memory(tr["p"], net.traces["p"])
    np.testing.assert_allclose(np.linalg.norm(fr["normal"], axis=1), 1.0, rtol=1e-14)
    np.testing.assert_allclose(tr["length"], np.linalg.norm(tr["q"] - tr["p"], axis=1), rtol=1e-14)
    assert np.all((tr["b"] >= 0) == (tr["face"] == -1))
    assert sorted(np.concatenate(net.clusters).tolist()) == list(range(nf))
    for c, members in enumerate(net.clusters):
        assert np.all(fr["cluster"][members] == c)
    # Units: triangle areas [m^2] add up to the pieces' areas; element apertures are their fracture's [m].
    area = np.bincount(f.element_fracture, weights=f.element_size, minlength=nf)
    np.testing.assert_allclose(area, fr["area"], rtol=1e-9)
    np.testing.assert_array_equal(f.aperture, f.hydraulic_aperture[f.element_fracture])
    # pressure = rho g (h - z) [Pa]; velocity = flux / b [m/s]; T = rho g b^3 / (12 mu) [m^2/s].
    np.testing.assert_allclose(f.pressure, RHO_G * (f.head - f.nodes[:, 2]), rtol=1e-14, atol=1e-9)
    np.testing.assert_allclose(f.velocity, f.flux / f.aperture[:, None], rtol=1e-14)
    np.testing.assert_allclose(f.transmissivity, RHO_G * f.aperture**3 / (12 * MU), rtol=1e-14)
    assert f.fluid == {"viscosity": 1e-3, "density": 1000.0, "gravity": 9.81}
    assert f.tensor.heads[0].shape == (n,) and np.shares_memory(f.tensor.heads[0], f.tensor.heads[0])


def test_arrays_outlive_the_run(tmp_path):
    run = py_run(SINGLE, tmp_path)
    head, f = run.flow.head, run.flow
    del run
    import gc
    gc.collect()
    np.testing.assert_array_equal(head, f.head)
    assert head.min() == 1.0 and head.max() == 3.0


def test_mass_balance_and_first_moment_on_the_dfn(dfn_run):
    """Inflow = outflow to 1e-10 of the inflow; the reactions sum to the face totals; sum_e A_e q_e equals
    L Q along x exactly for the discrete system (docs/flow.md), 1e-10."""
    f = dfn_run.flow
    assert f.balance_error < 1e-10 and abs(f.inflow - f.outflow) <= 1e-10 * f.inflow
    fixed = f.boundary_face >= 0
    for k, face in enumerate(talus.BOX_FACES):
        assert f.reaction[f.boundary_face == k].sum() == pytest.approx(f.face_inflow[face], rel=1e-12, abs=1e-25)
    assert np.all(f.reaction[~f.fixed] == 0) and np.all(f.fixed[fixed])
    inactive = f.fixed & ~fixed  # nodes of clusters touching neither x- nor x+: fixed at head 0, no flow
    assert inactive.sum() == f.inactive_nodes > 0 and np.all(f.head[inactive] == 0)
    assert np.all(f.reaction[inactive] == 0)
    moment = (f.element_size[:, None] * f.flux).sum(axis=0)
    assert moment[0] == pytest.approx(10.0 * f.inflow, rel=1e-10)


def test_tensor_is_below_snows_bound_of_the_network(dfn_run):
    """For the conforming mesh the head -G.x is admissible, so G.k.G <= G.k_Snow.G with k_Snow = sum_f
    b^3 / 12 A_f / V (I - n n^T) over the network's pieces (the minimum-dissipation principle); the
    tensor is symmetric to 1e-10."""
    f = dfn_run.flow
    fr = f.network.fractures
    n = fr["normal"]
    b = f.hydraulic_aperture
    snow = np.einsum("f,fij->ij", b**3 / 12 * fr["area"] / 1000.0, np.eye(3) - n[:, :, None] * n[:, None, :])
    k = f.tensor.symmetric
    assert np.linalg.eigvalsh(snow - k).min() >= -1e-12 * np.abs(snow).max()
    assert f.tensor.asymmetry < 1e-10
    assert np.all(f.tensor.principal > 0) and f.tensor.principal[0] < np.linalg.eigvalsh(snow).max()


# ---- closed forms ----
@pytest.mark.parametrize("method", ["mesh", "graph"])
def test_cubic_law_through_one_fracture(method):
    case = talus.load_case(SINGLE, {"flow.discretisation": method})
    f = talus.flow(case)
    assert f.discretisation == method
    assert f.inflow / cubic_law(B) - 1 == pytest.approx(0, abs=1e-10)
    assert f.outflow / cubic_law(B) - 1 == pytest.approx(0, abs=1e-10)
    assert f.face_inflow["x-"] == pytest.approx(cubic_law(B), rel=1e-10)
    assert f.face_inflow["x+"] == pytest.approx(-cubic_law(B), rel=1e-10)
    # The head falls linearly from 3 m to 1 m along x [m]; the pressure is rho g (h - z) [Pa].
    np.testing.assert_allclose(f.head, 3.0 - DH * f.nodes[:, 0] / L, rtol=0, atol=1e-12)
    np.testing.assert_allclose(f.pressure, RHO_G * (3.0 - DH * f.nodes[:, 0] / L - f.nodes[:, 2]), rtol=0, atol=1e-7)
    t = RHO_G * B**3 / (12 * MU)
    if method == "mesh":  # q = T dh / L along +x per unit width [m^2/s], v = q / b [m/s]
        np.testing.assert_allclose(f.flux, np.tile([t * DH / L, 0, 0], (len(f.elements), 1)), rtol=0, atol=1e-10 * t)
        np.testing.assert_allclose(f.velocity[:, 0], t * DH / (L * B), rtol=1e-10)
    else:  # one pipe between the x- and x+ traces carries Q [m^3/s]
        assert np.abs(f.flux).max() == pytest.approx(cubic_law(B), rel=1e-10)


@pytest.mark.parametrize("method", ["mesh", "graph"])
def test_cubic_law_after_resolve_with_other_apertures(method):
    """Q scales as b^3: re-solving on the same network gives the closed form for each aperture, 1e-10."""
    f = talus.flow(talus.load_case(SINGLE, {"flow.discretisation": method}))
    for b in (5e-5, 1e-4, 4e-4, 1e-3):
        g = f.resolve(b)
        assert g.inflow == pytest.approx(cubic_law(b), rel=1e-10)
        assert g.balance_error < 1e-10
        np.testing.assert_array_equal(g.hydraulic_aperture, b)
        np.testing.assert_array_equal(g.mechanical_aperture, f.mechanical_aperture)
        assert np.shares_memory(g.nodes, f.nodes) and np.shares_memory(g.elements, f.elements)
    assert f.inflow == pytest.approx(cubic_law(B), rel=1e-10)  # the original is untouched


def test_cubic_law_with_other_fluid_and_pressure_faces():
    case = talus.load_case(SINGLE, {"flow.viscosity": 2e-3, "flow.density": 1030.0,
                                    "flow.boundary[0].head": 5.0})
    f = talus.flow(case)
    assert f.inflow == pytest.approx(cubic_law(B, dh=4.0, rho_g=1030 * 9.81, mu=2e-3), rel=1e-10)
    assert f.fluid["viscosity"] == 2e-3


def test_snow_tensor_closed_form(snow_run):
    t = snow_run.flow.tensor
    np.testing.assert_allclose(t.permeability, SNOW_K, rtol=0, atol=1e-10 * SNOW_K.max())
    np.testing.assert_allclose(t.principal, np.sort(np.diag(SNOW_K))[::-1], rtol=1e-10)
    # Principal directions: the axes x, z, y in the order of the principal values.
    np.testing.assert_allclose(np.abs(t.directions), np.eye(3)[:, [0, 2, 1]], atol=1e-10)
    np.testing.assert_allclose(t.conductivity, SNOW_K * RHO_G / MU, rtol=0, atol=1e-10 * SNOW_K.max() * RHO_G / MU)
    assert t.asymmetry < 1e-12 and t.balance_error < 1e-10
    assert snow_run.flow.head is None and snow_run.flow.inflow is None and snow_run.flow.flux is None
    # The tensor heads are views; the flux of the x-gradient is what results.h5 stores.
    f = snow_run.flow
    np.testing.assert_array_equal(f.flux_for(t.heads[0]), h5_datasets(snow_run.out / "results.h5")["flow/element/flux"])


def test_snow_tensor_scales_as_b_cubed_on_resolve(snow_run):
    """One aperture b for all three sets: k_ii = 2 b^3 / 12 x (1 / s_j + 1 / s_k), against a fresh run."""
    f = snow_run.flow
    g = f.resolve(3e-4)
    fresh = talus.flow(talus.load_case(SNOW, {"flow.aperture.model": "constant", "flow.aperture.value": 3e-4}))
    np.testing.assert_allclose(g.tensor.permeability, fresh.tensor.permeability, rtol=0,
                               atol=1e-12 * fresh.tensor.permeability.max())
    want = 2.7e-11 / 12 * np.array([1 / 2 + 1 / 1.5, 1 / 1 + 1 / 1.5, 1 / 1 + 1 / 2])
    np.testing.assert_allclose(np.diag(g.tensor.permeability), want, rtol=1e-10)
    assert f.resolve(3e-4, tensor=False).tensor is None


def test_resolve_equals_a_fresh_run_with_those_apertures():
    """Size-dependent apertures b = a r^m: a fresh run with other a and m, and the base run re-solved with
    that run's apertures, give the same heads, inflow and tensor to 1e-12."""
    fresh = talus.flow(talus.load_case(DFN, {"flow.aperture.coefficient": 2e-5, "flow.aperture.exponent": 1.2,
                                             "flow.tensor": True}))
    base = talus.flow(talus.load_case(DFN, {"flow.tensor": True}))
    assert not np.array_equal(base.hydraulic_aperture, fresh.hydraulic_aperture)
    g = base.resolve(fresh.hydraulic_aperture)
    assert g.inflow == pytest.approx(fresh.inflow, rel=1e-12)
    np.testing.assert_allclose(g.head, fresh.head, rtol=0, atol=1e-12 * 10)
    np.testing.assert_allclose(g.tensor.permeability, fresh.tensor.permeability, rtol=0,
                               atol=1e-12 * np.abs(fresh.tensor.permeability).max())
    np.testing.assert_array_equal(g.transmissivity, fresh.transmissivity)
    # A second re-solve reuses the systems and gives the same numbers again.
    h = base.resolve(fresh.hydraulic_aperture)
    assert h.inflow == pytest.approx(g.inflow, rel=1e-14)
    # A re-solve builds no network or mesh: those times are exactly 0. How long its solve takes depends on
    # the machine, so only that it is a time is checked.
    assert h.timing["network_s"] == 0 and h.timing["discretise_s"] == 0
    assert np.isfinite(h.timing["solve_s"]) and h.timing["solve_s"] >= 0


def test_resolves_from_four_threads_agree():
    f = talus.flow(talus.load_case(DFN))
    apertures = [f.hydraulic_aperture * s for s in (0.5, 1.0, 2.0, 3.0)]
    results = {}

    def work(k):
        results[k] = f.resolve(apertures[k]).inflow

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k, s in enumerate((0.5, 1.0, 2.0, 3.0)):
        assert results[k] == pytest.approx(f.inflow * s**3, rel=1e-10)


# ---- stages, errors, warnings ----
def test_flow_after_cut(tmp_path):
    """'flow' after 'cut' works on the cut model's fractures and writes flow.xdmf; the persistent planes
    are the same as without blocks, so the tensor is too."""
    run = talus.Run(talus.load_case(SNOW, {"case.stages": ["cut", "flow"]}), out=tmp_path, threads=1, progress=False)
    run.run_stage("cut")
    assert run.flow is None
    run.run_stage("flow")
    assert run.summary["flow"]["results"] == "flow.xdmf" and (tmp_path / "flow.xdmf").exists()
    np.testing.assert_allclose(run.flow.tensor.permeability, SNOW_K, rtol=0, atol=1e-10 * SNOW_K.max())
    assert run.flow is run.flow  # one FlowResults per Run: its re-solves share the systems
    direct = talus.flow(run.case, run.model)
    np.testing.assert_array_equal(direct.tensor.permeability, run.flow.tensor.permeability)
    assert set(run.flow.network.fractures["source"]) <= set(run.model.fractures["id"])


def test_bad_apertures_and_heads_raise():
    f = talus.flow(talus.load_case(DFN))
    nf = len(f.network)
    with pytest.raises(talus.InputError, match="one hydraulic aperture") as e:
        f.resolve(np.ones(nf + 1) * 1e-4)
    assert e.value.key == "aperture"
    with pytest.raises(talus.InputError) as e:
        f.resolve(np.r_[1e-4 * np.ones(nf - 1), -1e-4])
    assert e.value.key == f"aperture[{nf - 1}]"
    with pytest.raises(talus.InputError):
        f.resolve(np.r_[np.nan, 1e-4 * np.ones(nf - 1)])
    with pytest.raises(talus.InputError):
        f.resolve("wide")
    with pytest.raises(talus.NumericalError, match="singular"):
        f.resolve(0.0)
    assert f.resolve(f.hydraulic_aperture).inflow == pytest.approx(f.inflow, rel=1e-12)  # usable after the error
    with pytest.raises(talus.InputError) as e:
        f.flux_for(np.zeros(3))
    assert e.value.key == "head"
    with pytest.raises(talus.InputError) as e:
        talus.flow(talus.load_case(case_path("default.toml")))
    assert e.value.key == "flow"


def test_no_flow_is_exact_and_warned():
    case = talus.load_case(SINGLE, {"flow.boundary[1].head": 3.0})  # equal heads: nothing drives flow
    with pytest.warns(talus.TalusWarning, match="no flow"):
        f = talus.flow(case)
    assert not f.percolates and f.inflow == 0.0 and f.balance_error == 0.0
    assert np.all(f.coupling_flux == 0) and any("no flow" in w for w in f.warnings)
