"""A third body shape: any convex section (``shape: polygon``), its particles, hydrostatics, loads and theory.

The fluid runs put a hard-chine barge section (0.3 m wide, 0.12 m deep, its bilges cut at 45 deg... a
hexagon with 135 deg corners) and a 90 deg V-section in the 0.9 m tank of ``test_bodies.py``, 0.2 m deep,
at dp = 0.01, held or free, for under 1.5 s.  The tolerances are the box's (issue 4: buoyancy 2 %,
moments 5 %, draft one spacing), against the polygon's exact hydrostatics (``bodies.hydrostatics``,
``bodies.restoring_moment``: the immersed part of the outline rolled about G, clipped at the still level).
"""
import math

import numpy as np
import pytest

from taichi_mps.geometry import polygon as pg
from taichi_mps.setup.bodies import body_particles, box_particles
from taichi_mps.expectations.hydrostatics import equilibrium_draft, hydrostatics, restoring_moment, wall_sided_moment, wetted_hull
from taichi_mps.errors import ConfigError
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.theory.potential_flow import FloatingSection
from taichi_mps.expectations.bodies import body_theory
from taichi_mps.geometry.lattice import FIRST_BODY, FLUID
from taichi_mps.setup.particles import build_particles

from helpers import body_load_rows

#: a barge with chines: 0.3 m wide, 0.12 m deep, the bilges cut 0.08 m in and 0.05 m up
CHINE = [[-0.15, 0.06], [-0.15, -0.01], [-0.07, -0.06], [0.07, -0.06], [0.15, -0.01], [0.15, 0.06]]
#: a V-section: 90 deg at the keel, 0.24 m wide at the top
VEE = [[0.0, -0.06], [0.12, 0.06], [-0.12, 0.06]]
RECT = [[-0.15, -0.05], [0.15, -0.05], [0.15, 0.05], [-0.15, 0.05]]


def _scene(vertices=CHINE, center=(0.45, 0.2), roll=0.0, free=(), spacing=0.01, end=0.8, lattice="square", **body):
    b = {"name": "hull", "shape": "polygon", "vertices": vertices, "center": list(center), "density": 500.0,
         "initial_roll_deg": roll, "free": list(free), **body}
    return load_scene({"name": "polygon", "discretisation": {"spacing": spacing, "lattice": lattice},
                       "time": {"dt": 1e-3, "end": end},
                       "tank": {"length": 0.9, "height": 0.4}, "water": {"depth": 0.2}, "bodies": [b]})


def _floating(vertices):
    """The section placed at its floating draft (density 500) in the 0.2 m of water."""
    s = _scene(vertices)
    b = s.bodies[0]
    bottom = min(y for _, y in vertices)
    return 0.2 - equilibrium_draft(b, s) - bottom


@pytest.mark.parametrize("vertices", [CHINE, VEE, RECT])
def test_polygon_layers_tile_the_outline_and_fill_the_section(vertices):
    dp = 0.01
    scene = _scene(vertices)
    body = scene.bodies[0]
    bp = body_particles(body, dp)
    lengths = bp.face_geometry[:, 0] + bp.face_geometry[:, 3]
    assert lengths.sum() == pytest.approx(pg.perimeter(body.polygon()), rel=1e-12)
    assert np.all((lengths > 0) == bp.ring)
    # a uniform pressure: no net force and no moment (the segments close round the outline)
    force = bp.face_a * bp.face_geometry[:, 0:1] + bp.face_b * bp.face_geometry[:, 3:4]
    assert np.allclose(force.sum(axis=0), 0.0, atol=1e-14)
    d2 = ((bp.local[:, None, :] - bp.local[None, :, :]) ** 2).sum(axis=2)
    np.fill_diagonal(d2, np.inf)
    nearest = np.sqrt(d2.min(axis=1))
    assert nearest.min() > 0.5 * dp and nearest.max() < 1.1 * dp
    assert len(bp.local) == pytest.approx(body.area / dp ** 2, rel=0.02)
    # the fluid is cleared from inside and from a quarter spacing round the outline
    p = build_particles(scene)
    fluid = p.position[p.kind == FLUID]
    assert pg.signed_distance(fluid, body.polygon()).min() >= 0.25 * dp - 1e-9
    assert np.sum(p.boundary == FIRST_BODY) == len(bp.local)


def test_a_rectangular_polygon_is_the_box():
    """The same particles, hydrostatics, restoring moments and default inertia as ``size: [0.3, 0.1]``."""
    poly = _scene(RECT)
    box = load_scene({**poly.model_dump(mode="json"), "bodies": [{"name": "box", "size": [0.3, 0.1],
                                                                  "center": [0.45, 0.2], "density": 500.0}]})
    p, b = poly.bodies[0], box.bodies[0]
    a, c = body_particles(p, 0.01), box_particles(b, 0.01)
    assert {tuple(x) for x in np.round(a.local, 9)} == {tuple(x) for x in np.round(c.local, 9)}
    hp, hb = hydrostatics(p, poly), hydrostatics(b, box)
    for key in ("draft", "area", "KB", "BM", "GM", "C44", "waterline", "KG"):
        assert hp[key] == pytest.approx(hb[key], rel=1e-12, abs=1e-15), key
    assert p.body_inertia == pytest.approx(b.body_inertia) and p.gravity_centre == pytest.approx(b.gravity_centre)
    for deg in (5, 10, 15):
        assert restoring_moment(p, poly, math.radians(deg)) == pytest.approx(wall_sided_moment(b, box, math.radians(deg)))
    assert equilibrium_draft(p, poly) == pytest.approx(0.05)


def test_v_section_hydrostatics_are_exact():
    """A 90 deg V at draft d: A = d^2, KB = 2 d / 3, waterline 2 d, BM = (2 d)^3 / (12 d^2) = 2 d / 3; it
    floats (density 500) where d^2 is half its area, d = 0.12 / sqrt(2); G is the centroid, 2/3 up."""
    scene = _scene(VEE, center=(0.45, _floating(VEE)))
    body = scene.bodies[0]
    d = 0.12 / math.sqrt(2)
    assert equilibrium_draft(body, scene) == pytest.approx(d, rel=1e-9)
    h = hydrostatics(body, scene)
    assert (h["draft"], h["area"], h["KB"], h["waterline"], h["BM"]) == pytest.approx(
        (d, d * d, 2 * d / 3, 2 * d, 2 * d / 3))
    assert h["KG"] == pytest.approx(0.08)                                  # the triangle's centroid
    assert h["GM"] == pytest.approx(4 * d / 3 - 0.08)
    assert restoring_moment(body, scene, 1e-4) == pytest.approx(h["C44"] * 1e-4, rel=1e-5)


def _loads(scene, t_from=0.3):
    return body_load_rows(scene, t_from)[1]


@pytest.mark.parametrize("vertices,lattice", [
    (CHINE, "square"), (VEE, "hexagonal"),
    # measured +2.5 %: the hexagonal lattice's rows lie a fraction of a row off the chine section's flat
    # bottom (a box on that lattice is built from the lattice's own sites instead; a polygon is not yet)
    pytest.param(CHINE, "hexagonal", marks=pytest.mark.xfail(strict=True, reason="flat faces on the hexagonal lattice: +2.5 %")),
])
def test_held_polygon_feels_rho_g_A(vertices, lattice):
    """Measured (mean over 0.3-0.8 s): chine +0.004 %, V -0.7 % on the square lattice; V -0.6 %, chine
    +2.5 % on the hexagonal one."""
    scene = _scene(vertices, center=(0.45, _floating(vertices)), lattice=lattice)
    rows = _loads(scene)
    buoyancy = hydrostatics(scene.bodies[0], scene)["buoyancy"]
    assert abs(rows[:, 2].mean() / buoyancy - 1) < 0.02
    assert abs(rows[:, 1].mean()) < 0.01 * buoyancy


@pytest.mark.parametrize("degrees", [5.0, 15.0])
def test_heeled_chine_section_feels_its_restoring_moment(degrees):
    """Measured, mean over 0.3-1.0 s: +4.5 % at 5 deg (+5.8 % over 0.3-0.7 s, +4.4 % over 0.5-1.5 s), and
    over 0.3-0.7 s +1.1 % at 10 and 15 deg; the rectangle as a polygon -1.9 / -0.9 / +1.0 % (the box's own
    test: -0.6 / -1.0 / +0.5 %)."""
    scene = _scene(CHINE, center=(0.45, _floating(CHINE)), roll=degrees, end=1.0)
    rows = _loads(scene)
    reference = -restoring_moment(scene.bodies[0], scene, math.radians(degrees))
    assert rows[:, 3].mean() == pytest.approx(reference, rel=0.05)


def test_free_floating_v_section_settles_at_its_draft_and_stays_upright():
    """Density 500, surge, heave and roll free, 1.5 s from its floating draft: within one spacing."""
    y0 = _floating(VEE)
    scene = _scene(VEE, center=(0.45, y0), free=("surge", "heave", "roll"), end=1.5)
    rows = _loads(scene, t_from=0.0)
    g0 = scene.bodies[0].gravity_centre[1]
    assert np.all(np.abs(rows[:, 5] - g0) < scene.spacing)                # G's height, so the draft
    assert np.all(np.abs(rows[:, 4] - 0.45) < scene.spacing)
    assert np.all(np.abs(np.degrees(rows[:, 6])) < 2.0)


def test_polygon_theory_is_the_boundary_elements_of_its_wetted_contour():
    rect = _scene(RECT)
    hull = wetted_hull(rect.bodies[0], rect)
    assert np.allclose(hull, [[0.15, 0.0], [0.15, -0.05], [-0.15, -0.05], [-0.15, 0.0]])
    section = body_theory(rect.bodies[0], rect)
    ref = FloatingSection.box(0.3, 0.05, 0.2, gravity=9.81)
    c, r = section.coefficients(7.0), ref.coefficients(7.0)
    assert np.allclose(c.added_mass, r.added_mass, rtol=1e-6, atol=1e-9)
    chine = _scene(CHINE, center=(0.45, _floating(CHINE)))
    section = body_theory(chine.bodies[0], chine)
    assert isinstance(section, FloatingSection)
    assert 2 * section.b == pytest.approx(0.3) and section.d == pytest.approx(equilibrium_draft(chine.bodies[0], chine))


@pytest.mark.parametrize("change,key,words", [
    ({"vertices": [[0, 0], [0.1, 0]]}, "vertices", "at least three"),
    ({"vertices": [[-0.1, -0.05], [0.1, -0.05], [0.0, 0.0], [0.1, 0.05], [-0.1, 0.05]]}, "vertices", "convex"),
    ({"vertices": [[-0.1, -0.05], [0.1, -0.05], [0.1, 0.045], [0.095, 0.05], [-0.1, 0.05]]}, "vertices", "two spacings"),
    ({"size": [0.3, 0.1]}, "size", "vertices, not a size"),
    ({"vertices": [[-0.1, 0], [0.1, 0], [0.0, 0.0]]}, "vertices", "no area"),
])
def test_polygon_input_errors_name_the_key(change, key, words):
    base = _scene().model_dump(mode="json")
    base["bodies"][0].update(change)
    with pytest.raises(ConfigError) as err:
        load_scene(base)
    assert any(k == f"bodies[0].{key}" and words in why for k, _, why in err.value.problems), err.value.problems


def test_box_with_vertices_is_refused():
    base = _scene().model_dump(mode="json")
    base["bodies"][0].update({"shape": "box", "size": [0.3, 0.1]})
    with pytest.raises(ConfigError) as err:
        load_scene(base)
    assert any(k == "bodies[0].vertices" for k, _, _ in err.value.problems)


def test_a_waterline_through_two_corners_gives_a_clean_wetted_contour():
    """Clipping at a level that passes through vertices adds no duplicate points (the hull for potential
    flow must run below the still water between its two ends)."""
    hexagon = [[-0.15, 0.05], [-0.15, 0.0], [-0.1, -0.05], [0.1, -0.05], [0.15, 0.0], [0.15, 0.05]]
    part, labels = pg.below(pg.counter_clockwise(hexagon), 0.0)
    assert len(part) == 4 and list(labels).count(-1) == 1
    scene = _scene(hexagon, center=(0.45, 0.2))
    hull = wetted_hull(scene.bodies[0], scene)
    assert np.allclose(hull, [[0.15, 0.0], [0.1, -0.05], [-0.1, -0.05], [-0.15, 0.0]])
    assert body_theory(scene.bodies[0], scene) is not None


def test_vertices_need_not_be_centred_on_the_reference_point():
    """The same V given from its keel (center at the keel) and from its middle: the same hydrostatics."""
    keel_first = [[0.0, 0.0], [0.12, 0.12], [-0.12, 0.12]]
    a = _scene(VEE, center=(0.45, 0.2))
    b = _scene(keel_first, center=(0.45, 0.14))
    ha, hb = hydrostatics(a.bodies[0], a), hydrostatics(b.bodies[0], b)
    for key in ("draft", "area", "KB", "BM", "GM", "KG", "waterline"):
        assert ha[key] == pytest.approx(hb[key], abs=1e-12), key
    assert a.bodies[0].keel == pytest.approx(b.bodies[0].keel) == pytest.approx(0.14)
    assert np.allclose(wetted_hull(a.bodies[0], a)[:, 1], wetted_hull(b.bodies[0], b)[:, 1])


def test_an_unbalanced_section_released_upright_is_warned_of():
    """A right-angled triangle, G at its centroid, roll free: upright, its buoyancy acts 11 mm off G's
    line, and it balances at 22.4 deg (``bodies.equilibrium_heel``).  Its GM is 0 (KB + BM = KG; rounding
    gave -1.4e-17 m, which warned of an unstable body)."""
    from taichi_mps.scene_checks.warnings import scene_warnings

    lopsided = [[-0.1, -0.05], [0.1, -0.05], [-0.1, 0.05]]
    scene = _scene(lopsided, center=(0.45, 0.2), free=("roll",))
    warnings = scene_warnings(scene)
    assert any("heels as soon as it is released" in w and "balance at 22.4 deg" in w for w in warnings)
    assert hydrostatics(scene.bodies[0], scene)["GM"] == 0.0 and not any("unstable" in w for w in warnings)
    balanced = _scene(VEE, center=(0.45, 0.2), free=("roll",))
    assert not any("heels" in w for w in scene_warnings(balanced))


def test_a_body_unstable_or_neutral_upright_is_warned_of():
    """Free to roll with G above the metacentre (GM < 0) a body capsizes, and with GM = 0 (a circle with G
    at its centre) it has no natural roll period: check says so; the paper's box (GM = 0.125 m) is quiet."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.scene_checks.warnings import scene_warnings

    tall_g = load_scene("scenes/roll_decay.yaml", {"bodies[0].size": [0.15, 0.1],
                                                   "bodies[0].center_of_gravity": [1.05, 0.49]})
    assert any("GM = -0.0775 m" in w and "unstable upright" in w for w in scene_warnings(tall_g))
    circle = load_scene("scenes/cylinder_in_waves.yaml", {"bodies[0].free": ["roll"]})
    assert any("GM = 0, neutral in roll" in w for w in scene_warnings(circle))
    for quiet in (load_scene("scenes/roll_decay.yaml"), load_scene("scenes/cylinder_in_waves.yaml")):
        assert not any("GM =" in w for w in scene_warnings(quiet))
