"""The potential-flow theory of a floating box (taichi_mps.theory.potential_flow) against docs/validation/references.md#potential-flow
(Capytaine) and against the identities every linear radiation solution must satisfy."""
import math

import numpy as np
import pytest

from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.theory.potential_flow import FloatingBox, FloatingSection, evanescent_wavenumbers
from taichi_mps.expectations.bodies import body_theory
from taichi_mps.analysis.bodies import potential_flow_decay, potential_flow_response
from taichi_mps.theory.waves import group_velocity, wavenumber

#: docs/validation/references.md#potential-flow: omega (rad/s), a44 (kg m^2), b44 (N m s), wave moment per unit amplitude (N m / m)
CAPYTAINE = np.array([
    [5.0, 0.1383, 0.0788, 42.23],
    [6.0, 0.1324, 0.1409, 49.59],
    [6.5, 0.1277, 0.1671, 51.36],
    [7.0, 0.1227, 0.1842, 51.68],
    [7.854, 0.1152, 0.1913, 49.45],
    [9.0, 0.1089, 0.1667, 42.97],
])
G, H = 9.81, 0.9


@pytest.fixture(scope="module")
def paper_box():
    box = FloatingBox(0.3, 0.05, H, gravity=G)
    return box, {w: box.coefficients(w) for w in CAPYTAINE[:, 0]}


def test_roll_added_inertia_and_wave_moment_match_the_boundary_element_values(paper_box):
    _, coeffs = paper_box
    for w, a44, _, moment in CAPYTAINE:
        c = coeffs[w]
        assert c.added_mass[2, 2] == pytest.approx(a44, rel=0.015)
        assert abs(c.exciting[2]) == pytest.approx(moment, rel=0.01)


def test_damping_is_the_radiated_energy_flux_and_obeys_haskind(paper_box):
    """In 2-D a body's damping is tied to its wave load: b_kk = |X_k|^2 / (2 rho g c_g) (symmetric body).
    Ours holds to 1e-3.  The table's b44 sits 5-10 % below its own wave moment's value (Capytaine's
    long 3-D box radiates from its ends too), so the damping is checked by the identity, and against the
    table only loosely."""
    _, coeffs = paper_box
    for w, _, b44, moment in CAPYTAINE:
        c = coeffs[w]
        cg = group_velocity(2 * math.pi / w, H, G)
        for k in range(3):
            assert c.damping[k, k] == pytest.approx(abs(c.exciting[k]) ** 2 / (2 * 1000 * G * cg), rel=1e-3)
        table_identity = moment ** 2 / (2 * 1000 * G * cg)
        assert 0.0 < table_identity / b44 - 1 < 0.12
        assert c.damping[2, 2] == pytest.approx(b44, rel=0.13)


def test_coefficient_matrices_are_symmetric_and_heave_decouples_from_sway_and_roll(paper_box):
    _, coeffs = paper_box
    for c in coeffs.values():
        for m in (c.added_mass, c.damping):
            assert np.allclose(m, m.T, rtol=5e-3, atol=1e-6 * np.abs(m).max())     # 0.3 % at 40 modes
            assert abs(m[0, 1]) < 1e-6 * np.abs(m).max() and abs(m[1, 2]) < 1e-6 * np.abs(m).max()


def test_the_expansions_converge_with_the_number_of_modes():
    ref = FloatingBox(0.3, 0.05, H, gravity=G, modes=120).coefficients(7.0)
    coarse = FloatingBox(0.3, 0.05, H, gravity=G).coefficients(7.0)
    assert coarse.added_mass[2, 2] == pytest.approx(ref.added_mass[2, 2], rel=0.003)
    assert coarse.damping[2, 2] == pytest.approx(ref.damping[2, 2], rel=0.01)
    assert abs(coarse.exciting[1]) == pytest.approx(abs(ref.exciting[1]), rel=0.003)


def test_long_waves_heave_the_box_hydrostatically():
    """omega -> 0: the heave load tends to rho g B per unit wave amplitude (the wave's hydrostatic lift)."""
    B = 0.4
    box = FloatingBox(B, 0.1, 0.5, gravity=G)
    c = box.coefficients(0.3)
    assert abs(c.exciting[1]) == pytest.approx(1000 * G * B, rel=0.01)


def test_evanescent_roots_solve_their_dispersion_relation():
    k = evanescent_wavenumbers(7.0, H, G, 50)
    assert np.allclose(k * np.tan(k * H), -49.0 / G, rtol=1e-9)
    assert np.all(np.diff(k) > 0)


def test_body_theory_follows_the_scene_and_refuses_a_box_that_does_not_pierce_the_surface():
    def scene(center_y, free=("roll",), g_y=None):
        return load_scene({"name": "b", "discretisation": {"spacing": 0.01}, "time": {"dt": 1e-3, "end": 1.0},
                           "tank": {"length": 3.0, "height": 1.5}, "water": {"depth": 0.9},
                           "bodies": [{"name": "box", "size": [0.3, 0.1], "center": [1.0, center_y],
                                       "center_of_gravity": [1.0, g_y or center_y], "density": 500.0, "free": list(free)}]})
    s = scene(0.9)
    box = body_theory(s.bodies[0], s)
    assert (box.b, box.d, box.h, box.z_g) == pytest.approx((0.15, 0.05, 0.9, 0.0))
    s = scene(0.9, g_y=0.87)                                             # G below the waterline
    assert body_theory(s.bodies[0], s).z_g == pytest.approx(-0.03)
    s = scene(0.93, free=("heave", "roll"))                              # floats at its 0.05 m draft
    box = body_theory(s.bodies[0], s)
    assert (box.d, box.z_g) == pytest.approx((0.05, 0.0))
    s = scene(1.2)                                                       # in the air
    assert body_theory(s.bodies[0], s) is None


def test_free_sway_changes_the_roll_response_and_held_dofs_stay_out():
    box = FloatingBox(0.3, 0.05, H, gravity=G)
    w = 2 * math.pi / 0.8
    roll = potential_flow_response(box, w, ["roll"], 15.0, 0.36, 18.394, 0.0145)
    both = potential_flow_response(box, w, ["surge", "roll"], 15.0, 0.36, 18.394, 0.0145)
    assert set(roll) == {"roll"} and set(both) == {"surge", "roll"}
    assert abs(abs(both["roll"]) / abs(roll["roll"]) - 1) > 0.02


def test_roll_about_another_centre_is_the_rigid_transform_of_the_modes():
    """n_3 about G = n_3 about the origin + z_G n_1 - x_G n_2, so the roll coefficients about G follow
    from those about the waterline centre: a33' = a33 + 2 z_G a13 - 2 x_G a23 + z_G^2 a11 + x_G^2 a22
    (a12 = 0), the same for the damping and X3' = X3 + z_G X1 - x_G X2."""
    w, xg, zg = 7.0, 0.04, -0.03
    o = FloatingBox(0.3, 0.05, H, gravity=G).coefficients(w)
    s = FloatingBox(0.3, 0.05, H, x_g=xg, z_g=zg, gravity=G).coefficients(w)
    for m, m_g in ((o.added_mass, s.added_mass), (o.damping, s.damping)):
        expect = m[2, 2] + 2 * zg * m[0, 2] - 2 * xg * m[1, 2] + zg ** 2 * m[0, 0] + xg ** 2 * m[1, 1]
        assert m_g[2, 2] == pytest.approx(expect, rel=2e-3)
        assert m_g[0, 2] == pytest.approx(m[0, 2] + zg * m[0, 0], rel=2e-3)
        assert m_g[1, 2] == pytest.approx(m[1, 2] - xg * m[1, 1], rel=2e-3)
    assert s.exciting[2] == pytest.approx(o.exciting[2] + zg * o.exciting[0] - xg * o.exciting[1], rel=2e-3)


# ------------------------------------------------------------------ the box in a tank with a paddle
@pytest.mark.parametrize("distance, hinge", [(1.05, None), (0.6, 0.0), (1.25, 0.3)])
def test_paddle_problem_obeys_reciprocity_and_energy(distance, hinge):
    """The box held, the paddle (piston, or a flap hinged at 0 or 0.3 m) moving: the load on the body equals
    the load its radiation potential puts on the paddle (Green's theorem between the two problems), and the
    paddle's mean power equals the flux of the wave that leaves past the box; both independent of how the
    loads themselves are integrated."""
    om = 2 * math.pi / 0.8
    c = FloatingBox(0.3, 0.05, H, gravity=G, modes=40, paddle_distance=distance, paddle_hinge=hinge).coefficients(om)
    rel = np.abs(c.paddle_loads - c.reciprocal_paddle_loads) / np.abs(c.paddle_loads)
    assert rel[:2].max() < 1e-9 and rel[2] < 1e-3         # roll: the corner singularity at 40 modes
    assert c.paddle_power == pytest.approx(c.transmitted_flux, rel=1e-6)


@pytest.mark.parametrize("hinge", [None, 0.0, 0.45])
def test_paddle_wave_of_the_tank_theory_is_biesels(hinge):
    """The open-water wave the theory normalises by (a unit paddle velocity's progressive mode) has the
    height-to-stroke ratio of wavemaker.biesel_ratio / flap_ratio (closed forms)."""
    from taichi_mps.theory.waves import biesel_ratio, flap_ratio

    T = 1.1
    om = 2 * math.pi / T
    k = wavenumber(T, H, G)
    c = FloatingBox(0.3, 0.05, H, gravity=G, modes=20, paddle_distance=1.0, paddle_hinge=hinge).coefficients(om)
    # stroke S at the still water level moving as (S/2) sin(omega t): velocity amplitude omega S / 2, H = 2 |eta|
    ratio = 2 * abs(c.wave_per_paddle_velocity) * om / 2
    expected = biesel_ratio(k * H) if hinge is None else flap_ratio(k, H, hinge)
    assert ratio == pytest.approx(expected, rel=1e-5)          # the raised hinge's kink in the quadrature: 1e-6


def test_the_paper_tank_reflects_the_box_waves_back():
    """The paper's box 1.05 m from the piston: the roll in the tank's waves is 2.36 deg, not open water's
    3.73 (the held box reflects 91 % of the wave energy at T = 0.8 s and the paddle sends it back), and the
    free roll radiates almost nothing at its natural frequency (the paddle's echo cancels it).  Far from
    such a cavity resonance, a body that hardly reflects (0.02 m x 5 mm) feels the open-water loads within
    the few per cent its weak reflection, bounced between paddle and body, makes."""
    from taichi_mps.analysis.bodies import potential_flow_decay

    scene = load_scene("scenes/box_in_waves.yaml")
    spec = scene.bodies[0]
    tank = body_theory(spec, scene, tank=True)
    assert tank.paddle_distance == pytest.approx(1.05) and tank.paddle_hinge is None
    om = 2 * math.pi / scene.wavemaker.period
    xi = potential_flow_response(tank, om, ["roll"], spec.body_mass, spec.body_inertia, 18.375, 0.0145)["roll"]
    assert math.degrees(abs(xi)) == pytest.approx(2.36, abs=0.01)
    assert tank.coefficients(om).transmission == pytest.approx(0.307, abs=0.002)
    from taichi_mps.analysis.bodies import _theory_in_waves
    from taichi_mps.theory.waves import paddle_motion

    theory = _theory_in_waves(tank, paddle_motion(scene), spec, spec.body_inertia, 18.375, 0.0145)
    assert theory["amplitude_deg"] == pytest.approx(2.36, abs=0.01)
    assert theory["transmission"] == pytest.approx(0.38, abs=0.01)      # rolling, it passes more
    d = potential_flow_decay(tank, 18.375, spec.body_inertia)
    assert d["period"] == pytest.approx(1.055, abs=0.002)
    assert d["radiation_amplitude_ratio_per_cycle"] > 0.999
    small_open = FloatingBox(0.02, 0.005, H, gravity=9.8, modes=40).coefficients(om)
    small_tank = FloatingBox(0.02, 0.005, H, gravity=9.8, modes=40, paddle_distance=1.25).coefficients(om)
    assert abs(small_tank.exciting[1] / small_open.exciting[1] - 1) < 0.15
    assert small_tank.transmission == pytest.approx(1.0, abs=0.01)


def test_tank_theory_needs_a_reflecting_paddle_and_an_absorbing_far_end():
    base = "scenes/box_in_waves.yaml"
    assert body_theory(load_scene(base).bodies[0], load_scene(base), tank=True) is not None
    both = load_scene(base, {"sponges": [{"side": "right", "length": 1.0, "strength": 10.0},
                                         {"side": "left", "length": 0.5, "strength": 10.0}]})
    assert body_theory(both.bodies[0], both, tank=True) is None
    closed = load_scene(base, {"sponges": [], "beach": None})
    assert body_theory(closed.bodies[0], closed, tank=True) is None
    # a second body scatters waves the model leaves out: no tank form for either, open water for both
    box = load_scene(base).bodies[0].model_dump()
    two = load_scene(base, {"bodies": [box, {**box, "name": "second", "center": [2.5, 0.9],
                                            "center_of_gravity": [2.5, 0.9]}]})
    assert all(body_theory(b, two, tank=True) is None and body_theory(b, two) is not None for b in two.bodies)
    with pytest.raises(ValueError, match="paddle_distance"):
        FloatingBox(0.3, 0.05, H, paddle_distance=0.1)


def test_tank_elevation_far_field_and_paddle_side():
    """tank_elevation: far past the box it is the transmitted wave (the flux's amplitude); between paddle
    and box a partial standing wave, right-going A+ and left-going A-, whose envelope's extremes
    |A+| +- |A-| multiply to |A+|^2 - |A-|^2, the net flux through the cavity, which is the transmitted
    flux (no losses); points on the box are refused."""
    om = 2 * math.pi / 0.8
    box = FloatingBox(0.3, 0.05, H, gravity=G, modes=40, paddle_distance=5.0)
    c = box.coefficients(om)
    far = box.tank_elevation(c, 10.0, [0, 0, 0], 1.0)         # past the evanescent modes
    assert abs(far) == pytest.approx(c.transmission, rel=1e-9)
    # the first evanescent mode decays over ~0.5 m here, so the cavity is 5 m long and sampled over the
    # 1.5 m that are 1.5 m or more from the paddle and 1.85 m from the box (measured: 0.2 % off)
    xs = np.linspace(-3.5, -2.0, 600)
    env = np.array([abs(box.tank_elevation(c, x, [0, 0, 0], 1.0)) for x in xs])
    assert env.max() * env.min() == pytest.approx(c.transmission ** 2, rel=0.01)
    assert env.max() / env.min() > 10            # the held box reflects most of the wave
    with pytest.raises(ValueError, match="outside the box"):
        box.tank_elevation(c, 0.0, [0, 0, 0], 1.0)


# ------------------------------------------------------------------ any section: the boundary elements
#: (beam, draft, depth, omega): the paper's box in its deep tank, and a deep box in shallow water, where the
#: bottom (the Green's function's image) matters
BOX_CASES = [(0.3, 0.05, H, 5.0), (0.3, 0.05, H, 7.0), (0.3, 0.05, H, 9.0), (0.3, 0.1, 0.2, 4.0), (0.3, 0.1, 0.2, 8.0)]


@pytest.fixture(scope="module")
def box_both_ways():
    """Boxes by eigenfunction matching and by the hybrid boundary elements, each refined past the test's
    tolerance (the shallow box's roll moment: 8.084 / 8.093 N m at 120 / 200 modes, 8.115 / 8.104 at 320 /
    1280 panels)."""
    out = {}
    for B, d, h, w in BOX_CASES:
        eig = FloatingBox(B, d, h, gravity=G, modes=120).coefficients(w)
        bem = FloatingSection.box(B, d, h, gravity=G, panels=320).coefficients(w)
        out[(B, d, h, w)] = (eig, bem)
    return out


def test_boundary_elements_reproduce_the_eigenfunction_solution_of_a_box(box_both_ways):
    """Two independent methods on the same box: the radiation impedance ``a + i b / omega`` within 1 % (each
    entry relative to the geometric mean of its two diagonal entries' magnitudes), the exciting loads
    within 1 % and 0.01 rad.  Measured: the added masses' diagonals within 0.1-0.4 %, damping within
    0.7 % where it is not negligible against the added mass."""
    for case, (eig, bem) in box_both_ways.items():
        w = case[3]
        z_eig = eig.added_mass + 1j * eig.damping / w
        z_bem = bem.added_mass + 1j * bem.damping / w
        scale = np.sqrt(np.outer(np.abs(np.diag(z_eig)), np.abs(np.diag(z_eig))))
        assert np.all(np.abs(z_bem - z_eig) <= 0.01 * scale), (case, z_eig, z_bem)
        assert np.abs(bem.exciting) == pytest.approx(np.abs(eig.exciting), rel=0.01), case
        assert np.angle(bem.exciting / eig.exciting) == pytest.approx(np.zeros(3), abs=0.01), case


def test_boundary_elements_converge_with_the_panels():
    fine = FloatingSection.box(0.3, 0.05, H, gravity=G, panels=640).coefficients(7.0)
    for panels, tol in ((160, 0.004), (320, 0.0015)):
        c = FloatingSection.box(0.3, 0.05, H, gravity=G, panels=panels).coefficients(7.0)
        assert np.diag(c.added_mass) == pytest.approx(np.diag(fine.added_mass), rel=tol)
        assert np.diag(c.damping) == pytest.approx(np.diag(fine.damping), rel=2 * tol)


@pytest.fixture(scope="module")
def half_immersed_circle():
    """R = 0.1 m, centre on the still water, G 0.05 m below it, in 0.9 m of water."""
    section = FloatingSection.circle(0.1, 0.0, H, z_g=-0.05, gravity=G)
    return section, {w: section.coefficients(w) for w in (3.0, 8.0, 15.0)}


def test_a_circle_rolls_about_its_centre_without_load_and_about_G_as_it_sways(half_immersed_circle):
    """Every normal of a circle passes through its centre, so roll about G is sway times the lever
    s = z_G - z_centre: n_3 = s n_1.  Hence a33 = s^2 a11, a13 = s a11 (the same for damping) and X3 = s X1,
    to round-off, and about the centre nothing at all."""
    _, coeffs = half_immersed_circle
    s = -0.05
    for c in coeffs.values():
        for m in (c.added_mass, c.damping):
            assert m[2, 2] == pytest.approx(s * s * m[0, 0], rel=1e-9)
            assert m[0, 2] == pytest.approx(s * m[0, 0], rel=1e-9)
            assert abs(m[1, 2]) < 1e-9 * m[1, 1]
        assert c.exciting[2] == pytest.approx(s * c.exciting[0], rel=1e-9)
    about_centre = FloatingSection.circle(0.1, 0.0, H, gravity=G).coefficients(8.0)
    assert abs(about_centre.added_mass[2, 2]) < 1e-12 and abs(about_centre.exciting[2]) < 1e-9


def test_circle_damping_is_its_radiated_energy_flux(half_immersed_circle):
    _, coeffs = half_immersed_circle
    for w, c in coeffs.items():
        cg = group_velocity(2 * math.pi / w, H, G)
        for k in (0, 1):
            assert c.damping[k, k] == pytest.approx(abs(c.exciting[k]) ** 2 / (2 * 1000 * G * cg), rel=0.01)
        for m in (c.added_mass, c.damping):
            assert np.allclose(m, m.T, rtol=0.01, atol=1e-9)


def test_slow_sway_of_a_half_immersed_circle_carries_half_a_cylinders_added_mass():
    """omega -> 0 in deep water: the free surface acts as a rigid lid, the mirror image makes a whole circle
    translating in unbounded fluid (added mass rho pi R^2), and the half below carries half of it.  At
    h = 40 R and K R = 0.003 the boundary elements give +0.4 %."""
    c = FloatingSection.circle(0.1, 0.0, 4.0, gravity=G).coefficients(0.5)
    assert c.added_mass[0, 0] == pytest.approx(1000 * math.pi * 0.01 / 2, rel=0.01)


def test_body_theory_of_a_circle_is_the_boundary_element_section_at_its_draft():
    scene = load_scene("scenes/cylinder_heave.yaml")
    spec = scene.bodies[0]
    section = body_theory(spec, scene)
    assert isinstance(section, FloatingSection)
    assert (section.b, section.d, section.h) == pytest.approx((0.1, 0.1, 0.4))     # floats half immersed
    assert section.z_g == pytest.approx(0.0)
    tank = body_theory(spec, scene, tank=True)                                     # sponges at both ends
    assert tank is None
    heave = potential_flow_decay(section, 1000 * 9.81 * 0.2, spec.body_mass, dof="heave")
    c = section.coefficients(heave["omega"])
    assert heave["omega"] ** 2 * (spec.body_mass + c.added_mass[1, 1]) == pytest.approx(1000 * 9.81 * 0.2, rel=1e-6)


def test_section_input_errors_say_what_is_wrong():
    with pytest.raises(ValueError, match="waterline"):
        FloatingSection([(0.1, -0.01), (-0.1, 0.0)], H)
    with pytest.raises(ValueError, match="bottom"):
        FloatingSection([(0.1, 0.0), (0.1, -1.0), (-0.1, -1.0), (-0.1, 0.0)], H)
    with pytest.raises(ValueError, match="pierce"):
        FloatingSection.circle(0.1, 0.15, H)


@pytest.mark.parametrize("hinge", [None, 0.3])
def test_boundary_elements_in_the_tank_reproduce_the_eigenfunction_tank(hinge):
    """The paper's box 1.05 m from a piston (or a flap hinged 0.3 m up), T = 0.8 s: the two methods' tank
    forms agree on the radiation impedance and the paddle-driven loads within 1 %, on the transmission
    and the elevations outside the box within 1 %, and so on the roll in the tank (2.36 deg)."""
    w = 2 * math.pi / 0.8
    kw = {"gravity": G, "paddle_distance": 1.05, "paddle_hinge": hinge}
    eig_box = FloatingBox(0.3, 0.05, H, modes=120, **kw)
    bem_box = FloatingSection.box(0.3, 0.05, H, panels=320, **kw)
    eig, bem = eig_box.coefficients(w), bem_box.coefficients(w)
    z_eig = eig.added_mass + 1j * eig.damping / w
    z_bem = bem.added_mass + 1j * bem.damping / w
    scale = np.sqrt(np.outer(np.abs(np.diag(z_eig)), np.abs(np.diag(z_eig))))
    assert np.all(np.abs(z_bem - z_eig) <= 0.01 * scale)
    assert np.abs(bem.exciting) == pytest.approx(np.abs(eig.exciting), rel=0.01)
    assert np.angle(bem.exciting / eig.exciting) == pytest.approx(np.zeros(3), abs=0.01)
    assert bem.transmission == pytest.approx(eig.transmission, rel=0.01)
    assert np.abs(bem.outgoing_right) == pytest.approx(np.abs(eig.outgoing_right), rel=0.01)
    velocities, a = [0.01, 0.02j, 0.3], 0.0145
    for x in (-0.9, -0.5, -0.2, 0.3, 0.8, 1.2):          # between paddle and box, and beyond the right line
        e, b = eig_box.tank_elevation(eig, x, velocities, a), bem_box.tank_elevation(bem, x, velocities, a)
        assert abs(b - e) < 0.01 * a, x
    roll = [abs(potential_flow_response(m, w, ["roll"], 15.0, 0.36, 18.394, a)["roll"]) for m in (eig_box, bem_box)]
    assert roll[1] == pytest.approx(roll[0], rel=0.01)
    if hinge is None:
        assert math.degrees(roll[0]) == pytest.approx(2.36, abs=0.01)


def test_a_circle_in_the_wave_tank_gets_the_tank_form():
    """A piston and a right sponge make the cylinder's scene a wave tank: the circle gets the boundary
    elements' tank form, whose held-body problem conserves the paddle's energy."""
    scene = load_scene("scenes/cylinder_heave.yaml", {"sponges": [{"side": "right", "length": 0.6, "strength": 10.0}],
                                                       "wavemaker": {"type": "piston", "period": 0.8, "height": 0.02}})
    spec = scene.bodies[0]
    tank = body_theory(spec, scene, tank=True)
    assert isinstance(tank, FloatingSection) and tank.paddle_distance == pytest.approx(1.05)
    for hinge in (None, 0.2):
        tank.paddle_hinge = hinge
        c = tank.coefficients(2 * math.pi / 0.8)
        # what the paddle puts in leaves past the held circle (the far end absorbs): within 1 %
        assert c.transmitted_flux == pytest.approx(c.paddle_power, rel=0.01)
        assert 0.3 < c.transmission < 0.6                 # 0.43: a held half-immersed circle at K R = 0.63 reflects most
