"""Building blocks and running the engine directly: analytical checks and the CLI's numbers."""

import json
import math

import numpy as np
import pytest
import talus
from conftest import case_path, cli_summary

INCLINED = case_path("verification/inclined_block.toml")


def test_world_from_case_gives_the_cli_numbers(tmp_path):
    cli = cli_summary(INCLINED, tmp_path)
    case = talus.load_case(INCLINED)
    world = talus.World.from_case(case)
    report = world.run(case)
    m = cli["mechanics"]
    assert report["steps"] == m["steps"] and report["dt"] == m["dt"] and report["stop_reason"] == m["stop_reason"]
    for b in m["bodies"]:
        np.testing.assert_array_equal(world.positions[b["id"]], b["position"])
        np.testing.assert_array_equal(world.velocities[b["id"]], b["velocity"])
    assert world.names == ["plate", "cube"]
    assert len(world.sub_contacts()) == m["contacts"]["sub_contacts"]


def test_block_on_incline_slides_as_coulomb_friction_says():
    """A 1 m cube released on a fixed plate at 30 deg with joint friction 20 deg slides with
    a = g (sin 30 - cos 30 tan 20) = 1.813 m/s^2: 0.9067 m in 1 s. Tolerance 0.5 %, the C++
    verification test's (the start-up transient of the seated contact)."""
    psi, phi, g = math.radians(30), math.radians(20), 9.81
    rot = np.array([[math.cos(psi), 0, math.sin(psi)], [0, 1, 0], [-math.sin(psi), 0, math.cos(psi)]])
    plate = talus.Polyhedron.box([-4, -1.5, -1], [4, 1.5, 0]).transformed(rot, [0, 0, 0])
    seat = 2600 * g * math.cos(psi) / 1e9  # overlap of the seated cube [m]
    cube = talus.Polyhedron.box([-2.5, -0.5, -seat], [-1.5, 0.5, 1 - seat]).transformed(rot, [0, 0, 0])
    world = talus.World([talus.Body(plate, fixed=True, name="plate"), talus.Body(cube, name="cube")])
    case = talus.load_case({"case": {"stages": ["mechanics"]},
                            "joint": {"normal_stiffness": 1e9, "shear_stiffness": 1e9, "friction_angle": 20},
                            "mechanics": {"mode": "dynamic", "time": 1.0, "damping": "none", "contact_damping": 0.2}})
    world.install_contacts(case)
    start = world.positions[1].copy()
    report = world.run(case)
    assert report["stop_reason"] == "time reached"
    travelled = np.linalg.norm(world.positions[1] - start)
    expected = 0.5 * g * (math.sin(psi) - math.cos(psi) * math.tan(phi)) * 1.0**2
    assert travelled == pytest.approx(expected, rel=0.005)
    np.testing.assert_array_equal(world.displacements[1], world.positions[1] - start)
    assert world.positions[1][1] == pytest.approx(0.0, abs=1e-9)  # no drift across the slope


def test_free_fall_and_views_follow_the_state():
    """A free block falls x = g t^2 / 2 (leapfrog with a half first step is exact for constant force),
    and the positions view follows the world without being fetched again."""
    world = talus.World([talus.Body(talus.Polyhedron.box([0, 0, 0], [1, 1, 1]))])
    pos = world.positions
    dt, n = 1e-3, 500
    world.step(dt, n)
    t = n * dt
    assert world.time == pytest.approx(t, rel=1e-12)
    assert pos[0, 2] == pytest.approx(0.5 - 0.5 * 9.81 * t * t, rel=1e-9)
    assert world.velocities[0, 2] == pytest.approx(-9.81 * (t - dt / 2), rel=1e-9)  # the last half step


def test_polyhedron_construction_and_units():
    box = talus.Polyhedron.box([0, 0, 0], [1, 2, 3])
    assert box.volume == pytest.approx(6.0) and len(box) == 6
    mp = box.mass_properties()
    np.testing.assert_allclose(mp["centroid"], [0.5, 1, 1.5])
    # Unit-density inertia of a box about its centroid: V (b^2 + c^2) / 12 on x.
    assert mp["inertia"][0, 0] == pytest.approx(6.0 * (4 + 9) / 12)
    hull = talus.Polyhedron.from_points(np.vstack([box.vertices, [[0.5, 1, 1.5]]]))
    assert hull.volume == pytest.approx(6.0) and len(hull.vertices) == 8
    cube = talus.Polyhedron.from_halfspaces(np.vstack([np.eye(3), -np.eye(3)]), np.ones(6))
    assert cube.volume == pytest.approx(8.0)
    assert cube.validate() == ""
    np.testing.assert_allclose(sorted(cube.face_areas), [4.0] * 6)
    with pytest.raises(talus.InputError):
        talus.Polyhedron.from_points([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])  # flat
    with pytest.raises(talus.InputError):
        talus.World([talus.Body(box, density=-1.0)])


def test_unstable_step_raises_numerical_error():
    """A step far above the critical one blows up; the engine detects it and names a block."""
    plate = talus.Polyhedron.box([-2, -2, -1], [2, 2, 0])
    cube = talus.Polyhedron.box([-0.5, -0.5, -0.01], [0.5, 0.5, 0.99])  # 1 cm overlap: a large force
    world = talus.World([talus.Body(plate, fixed=True), talus.Body(cube)])
    world.install_contacts(talus.load_case({"case": {"stages": ["mechanics"]}, "joint": {"normal_stiffness": 1e12}}))
    dt = world.critical_step()["dt"]
    with pytest.raises(talus.NumericalError):
        world.step(50 * dt, 2000)
