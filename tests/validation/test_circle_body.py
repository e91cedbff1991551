"""A second body shape: the circular cylinder (``shape: circle``), its particles, hydrostatics and loads.

The fluid runs are a cylinder of radius 0.1 m at dp = 0.01 (ten spacings) in the 0.9 m tank of
``test_bodies.py``, 0.2 m deep, its centre on the still waterline, held or free, for under 1.5 s.  The
tolerances are the box's (issue 4: buoyancy 2 %, moments 5 %, draft one spacing), with the circle's
exact hydrostatics (``bodies.hydrostatics``, ``bodies.restoring_moment``) as the reference: its
buoyancy passes through its centre at any heel, so its moment about G is the buoyancy times the
horizontal distance from G to the centre.
"""
import math

import numpy as np
import pytest

from taichi_mps.setup.bodies import body_particles
from taichi_mps.expectations.hydrostatics import circle_segment, equilibrium_draft, hydrostatics, restoring_moment
from taichi_mps.errors import ConfigError
from taichi_mps.geometry.outline import body_outline
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.geometry.lattice import FIRST_BODY, FLUID
from taichi_mps.setup.particles import build_particles

from helpers import body_load_rows

R = 0.1


def _trapezoid(y, x):
    return float(0.5 * ((y[1:] + y[:-1]) * np.diff(x)).sum())


def _scene(roll=0.0, free=(), spacing=0.01, end=0.8, lattice="square", **body):
    b = {"name": "cylinder", "shape": "circle", "radius": R, "center": [0.45, 0.2], "density": 500.0,
         "initial_roll_deg": roll, "free": list(free), **body}
    return load_scene({"name": "circle", "discretisation": {"spacing": spacing, "lattice": lattice},
                       "time": {"dt": 1e-3, "end": end},
                       "tank": {"length": 0.9, "height": 0.4}, "water": {"depth": 0.2}, "bodies": [b]})


def _loads(scene, t_from=0.3):
    return body_load_rows(scene, t_from)[1]


def test_circle_rings_own_the_circumference_and_push_through_the_centre():
    dp = 0.01
    bp = body_particles(_scene().bodies[0], dp)
    radius = np.hypot(bp.local[:, 0], bp.local[:, 1])
    assert np.allclose(radius[bp.ring], R - 0.5 * dp)
    assert radius.max() < R - 0.5 * dp + 1e-12
    lengths = bp.face_geometry[:, 0]
    assert lengths.sum() == pytest.approx(2 * math.pi * R)
    assert np.all((lengths > 0) == bp.ring)
    assert np.allclose(bp.face_geometry[bp.ring, 1], 0.5 * dp)                # the face dp/2 outside
    # a uniform pressure: no net force, and every segment's force passes through the centre
    assert np.allclose((bp.face_a * lengths[:, None]).sum(axis=0), 0.0, atol=1e-14)
    arm = bp.local + 0.5 * dp * bp.face_a
    assert np.allclose(arm[:, 0] * bp.face_a[:, 1] - arm[:, 1] * bp.face_a[:, 0], 0.0, atol=1e-15)
    # the rings fill the disc at about the fluid's spacing (no gaps a fluid particle could enter)
    d2 = ((bp.local[:, None, :] - bp.local[None, :, :]) ** 2).sum(axis=2)
    np.fill_diagonal(d2, np.inf)
    nearest = np.sqrt(d2.min(axis=1))
    assert nearest.min() > 0.8 * dp and nearest.max() < 1.1 * dp
    assert len(bp.local) == pytest.approx(math.pi * R * R / dp ** 2, rel=0.05)


def test_circle_fluid_is_removed_inside_and_next_to_the_outline():
    scene = _scene()
    p = build_particles(scene)
    fluid = p.position[p.kind == FLUID]
    gap = np.hypot(fluid[:, 0] - 0.45, fluid[:, 1] - 0.2) - R
    assert gap.min() >= 0.25 * scene.spacing - 1e-9
    assert np.sum(p.boundary == FIRST_BODY) == len(body_particles(scene.bodies[0], scene.spacing).local)


def test_circle_hydrostatics_are_exact():
    scene = _scene()
    body = scene.bodies[0]
    h = hydrostatics(body, scene)
    assert h["draft"] == pytest.approx(R) and h["area"] == pytest.approx(0.5 * math.pi * R * R)
    assert h["KB"] == pytest.approx(R - 4 * R / (3 * math.pi))                 # a half disc's centroid
    # exactly neutral (as R - KG it was 2.8e-17 m, which analyze read as a 3.4e7-s roll period)
    assert h["GM"] == 0.0 and h["C44"] == 0.0 and h["waterline"] == pytest.approx(2 * R)
    in_waves = load_scene("scenes/cylinder_in_waves.yaml")
    assert hydrostatics(in_waves.bodies[0], in_waves)["GM"] == 0.0
    for draft in (0.02, 0.07, 0.13, 0.19):
        area, kb, half = circle_segment(R, draft)
        ys = np.linspace(-R, -R + draft, 20001)                              # the segment by strips
        widths = 2 * np.sqrt(np.maximum(R * R - ys ** 2, 0.0))
        assert area == pytest.approx(_trapezoid(widths, ys), rel=1e-6)
        assert kb == pytest.approx(_trapezoid(widths * (ys + R), ys) / _trapezoid(widths, ys), rel=1e-5)
        assert kb + (2 * half) ** 3 / (12 * area) == pytest.approx(R)         # the metacentre is the centre
    # density 500: floats half immersed; 250: by bisection, where the segment holds half the disc's mass
    assert equilibrium_draft(body, scene) == pytest.approx(R, rel=1e-9)
    light = _scene(density=250.0).bodies[0]
    assert circle_segment(R, equilibrium_draft(light, scene))[0] == pytest.approx(0.25 * math.pi * R * R)
    # G 0.05 m below the centre: GM = 0.05, and the restoring moment is rho g A(d) GM sin(theta), the
    # draft growing as the roll about G lowers the centre
    low = _scene(center_of_gravity=[0.45, 0.15]).bodies[0]
    c44 = hydrostatics(low, scene)["C44"]
    assert c44 == pytest.approx(1000 * 9.81 * 0.5 * math.pi * R * R * 0.05)
    assert restoring_moment(low, scene, 1e-4) == pytest.approx(c44 * 1e-4, rel=1e-6)
    theta = math.radians(15)
    dropped = 0.05 * (1 - math.cos(theta))
    area = circle_segment(R, R + dropped)[0]
    assert restoring_moment(low, scene, theta) == pytest.approx(1000 * 9.81 * area * 0.05 * math.sin(theta))


@pytest.mark.parametrize("lattice", ["square", "hexagonal"])
def test_held_circle_feels_rho_g_A_and_no_moment_about_its_centre(lattice):
    scene = _scene(lattice=lattice)
    rows = _loads(scene)
    buoyancy = hydrostatics(scene.bodies[0], scene)["buoyancy"]
    assert abs(rows[:, 2].mean() / buoyancy - 1) < 0.02
    assert abs(rows[:, 1].mean()) < 0.01 * buoyancy
    assert abs(rows[:, 3].mean()) < 1e-3                # N m: pressure passes through the centre


@pytest.mark.parametrize("degrees", [5.0, 15.0])
def test_heeled_circle_with_low_centre_of_gravity_feels_its_restoring_moment(degrees):
    scene = _scene(roll=degrees, end=0.7, center_of_gravity=[0.45, 0.15])
    rows = _loads(scene)
    reference = -restoring_moment(scene.bodies[0], scene, math.radians(degrees))
    assert rows[:, 3].mean() == pytest.approx(reference, rel=0.05)


def test_free_floating_circle_settles_half_immersed_and_stays_upright():
    """Density 500, surge, heave and roll free, 1.5 s: the draft stays within one spacing of R."""
    scene = _scene(free=("surge", "heave", "roll"), end=1.5)
    rows = _loads(scene, t_from=0.0)
    draft = scene.water.depth - (rows[:, 5] - R)
    assert np.all(np.abs(draft - R) < scene.spacing)
    assert np.all(np.abs(rows[:, 4] - 0.45) < scene.spacing)
    assert np.all(np.abs(np.degrees(rows[:, 6])) < 1.0)


def test_circle_input_errors_name_the_key():
    base = _scene().model_dump(mode="json")
    body = {k: v for k, v in base["bodies"][0].items() if k not in ("size",)}
    cases = [
        ({"radius": None}, "bodies[0].radius"),                         # a circle needs its radius
        ({"size": [0.2, 0.2]}, "bodies[0].size"),                       # a circle has no size
        ({"radius": 0.02}, "bodies[0].radius"),                         # under three spacings
        ({"radius": -0.1}, "bodies[0].radius"),
        ({"center": [0.05, 0.2]}, "bodies[0].center"),                  # leaves the tank
        ({"shape": "box"}, "bodies[0].size"),                           # a box needs its size
        ({"shape": "box", "size": [0.2, 0.2]}, "bodies[0].radius"),     # and has no radius
        ({"shape": "ellipse"}, "bodies[0].shape"),
    ]
    for change, key in cases:
        data = {**base, "bodies": [{**body, **change}]}
        with pytest.raises(ConfigError) as err:
            load_scene(data)
        assert any(k.startswith(key) for k, _, _ in err.value.problems), (change, err.value.problems)


def test_circle_outline_for_frames_follows_the_body():
    spec = _scene(center_of_gravity=[0.45, 0.15]).bodies[0]
    pts = np.array(body_outline(spec, 0.5, 0.1, math.radians(90)))
    centre = np.array([0.5 - 0.05, 0.1])                # G at (0.5, 0.1), the centre 0.05 above it, rolled 90 deg
    assert np.allclose(np.hypot(*(pts - centre).T), R)
