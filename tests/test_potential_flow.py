"""The potential-flow theory of a floating box (taichi_mps.potential_flow) against REFERENCE.md section 4
(Capytaine) and against the identities every linear radiation solution must satisfy."""
import math

import numpy as np
import pytest

from taichi_mps.config import load_scene
from taichi_mps.potential_flow import FloatingBox, evanescent_wavenumbers
from taichi_mps.roll_analysis import box_theory, potential_flow_response
from taichi_mps.wavemaker import group_velocity, wavenumber

#: REFERENCE.md section 4: omega (rad/s), a44 (kg m^2), b44 (N m s), wave moment per unit amplitude (N m / m)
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


def test_box_theory_follows_the_scene_and_refuses_a_box_that_does_not_pierce_the_surface():
    def scene(center_y, free=("roll",), g_y=None):
        return load_scene({"name": "b", "discretisation": {"spacing": 0.01}, "time": {"dt": 1e-3, "end": 1.0},
                           "tank": {"length": 3.0, "height": 1.5}, "water": {"depth": 0.9},
                           "bodies": [{"name": "box", "size": [0.3, 0.1], "center": [1.0, center_y],
                                       "center_of_gravity": [1.0, g_y or center_y], "density": 500.0, "free": list(free)}]})
    s = scene(0.9)
    box = box_theory(s.bodies[0], s)
    assert (box.b, box.d, box.h, box.z_g) == pytest.approx((0.15, 0.05, 0.9, 0.0))
    s = scene(0.9, g_y=0.87)                                             # G below the waterline
    assert box_theory(s.bodies[0], s).z_g == pytest.approx(-0.03)
    s = scene(0.93, free=("heave", "roll"))                              # floats at its 0.05 m draft
    box = box_theory(s.bodies[0], s)
    assert (box.d, box.z_g) == pytest.approx((0.05, 0.0))
    s = scene(1.2)                                                       # in the air
    assert box_theory(s.bodies[0], s) is None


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
