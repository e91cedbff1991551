"""Catenary mooring lines (``bodies[i].moorings[j].type: catenary``, :mod:`taichi_mps.catenary`).

The solver against closed forms it does not use: Faltinsen's inextensible line on the seabed (*Sea
Loads on Ships and Offshore Structures*, 1990, ch. 8: suspended length ``h sqrt(1 + 2a/h)``, its span
``a acosh(1 + h/a)``, ``a = H/w``, and the horizontal stiffness ``w / (acosh(1 + h/a) - 2 /
sqrt(1 + 2a/h))``), the symmetric suspended chain, a taut vertical line's stretch; the hanging shape
drawn in frames ends at the fairlead; a body on two lines swings without water at ``2 pi sqrt(m / K)``;
bad keys are named.
"""
import math

import numpy as np
import pytest

from taichi_mps.mps.rigid_body import make_bodies, mooring_matrices
from taichi_mps.theory.catenary import fairlead_tension, profile, suspended_spans, touchdown_spans
from taichi_mps.errors import ConfigError
from taichi_mps.scene_checks.problems import load_scene

W, L = 2.0, 2.0          # N/m of line, m


def _faltinsen(a, h, length=L):
    """(x of the fairlead, V, horizontal stiffness dH/dx) of an inextensible line on the seabed."""
    suspended = h * math.sqrt(1 + 2 * a / h)
    x = length - suspended + a * math.acosh(1 + h / a)
    stiffness = W / (math.acosh(1 + h / a) - 2 / math.sqrt(1 + 2 * a / h))
    return x, W * suspended, stiffness


@pytest.mark.parametrize("a", [0.02, 0.2, 1.0])
def test_a_line_on_the_seabed_matches_faltinsens_closed_form(a):
    h = 0.8
    x, V, _ = _faltinsen(a, h)
    H, v = fairlead_tension(x, h, L, W, 1.0e12, on_seabed=True)
    assert H == pytest.approx(W * a, rel=1e-8) and v == pytest.approx(V, rel=1e-9)
    assert 0 < v < W * L                                   # part of it on the seabed


@pytest.mark.parametrize("a", [0.3, 1.0, 10.0])
def test_a_chain_between_two_points_at_one_height_carries_half_its_weight_at_each(a):
    x = 2 * a * math.asinh(L / (2 * a))                   # the span of a symmetric chain of length L
    H, V = fairlead_tension(x, 0.0, L, W, 1.0e12, on_seabed=False)
    assert H == pytest.approx(W * a, rel=1e-7) and V == pytest.approx(0.5 * W * L, rel=1e-9)


def test_slack_vertical_and_taut_lines():
    # slack on the seabed: H = 0, V the weight of the hanging length s, s + w s^2 / (2 EA) = z
    ea, z = 10.0, 1.5
    s = (-1 + math.sqrt(1 + 2 * W * z / ea)) * ea / W
    assert fairlead_tension(0.2, z, L, W, ea, on_seabed=True) == pytest.approx((0.0, W * s), rel=1e-12)
    # straight above the anchor and stretched: V = EA (z - L) / L + wL / 2 (the mean tension stretches it)
    ea = 1.0e4
    H, V = fairlead_tension(0.0, 2.05, L, W, ea, on_seabed=False)
    assert H == 0.0 and V == pytest.approx(ea * 0.05 / L + 0.5 * W * L, rel=1e-12)
    # a fairlead below a mid-water anchor: the same line turned over, the lower end's V = wL - the upper's
    assert fairlead_tension(0.0, -0.5, L, W, 1.0e8, on_seabed=False)[1] == pytest.approx(0.5 * W * (L - 0.5))
    for x, z in ((0.9, -0.6), (1.7, -0.8), (2.2, -0.5)):
        H, V = fairlead_tension(x, z, L, W, 1.0e3, on_seabed=False)
        H_up, V_up = fairlead_tension(x, -z, L, W, 1.0e3, on_seabed=False)
        assert H == pytest.approx(H_up, rel=1e-8) and V == pytest.approx(W * L - V_up, rel=1e-8, abs=1e-9)
    # taut on a slope: the spans of the solution are the fairlead's, on either side of the anchor
    for x in (2.1, -2.1):
        H, V = fairlead_tension(x, 0.5, L, W, 100.0, on_seabed=True)
        assert V >= W * L and suspended_spans(H, V, L, W, 100.0) == pytest.approx((abs(x), 0.5), abs=1e-10)
    # the touchdown equations at the solution of a line half on the seabed
    H, V = fairlead_tension(1.6, 0.6, L, W, 500.0, on_seabed=True)
    assert H > 0 and V < W * L and touchdown_spans(H, V, L, W, 500.0) == pytest.approx((1.6, 0.6), abs=1e-10)


def test_the_solver_finds_every_line_that_has_an_equilibrium():
    """A grid of fairleads from straight above the anchor to far beyond the line's length, lines from
    soft (EA 10 N: 40 % stretch under their own weight) to stiff, on a seabed and in mid-water."""
    for x in (0.0, 1e-4, 0.01, 0.3, 1.2, 1.8, 2.0, 2.1, 2.6, -1.0):
        for z in (0.0, 0.3, 1.5, 1.99, 2.01, 2.2, -0.5):
            for ea in (1e1, 1e3, 1e5, 1e8):
                for seabed in (True, False):
                    if seabed and z < 0:
                        continue
                    H, V = fairlead_tension(x, z, L, W, ea, on_seabed=seabed)
                    assert H >= 0 and math.isfinite(H) and math.isfinite(V)
    with pytest.raises(ArithmeticError, match="below the seabed"):
        fairlead_tension(1.0, -0.1, L, W, 1e5, on_seabed=True)


def test_the_drawn_shape_runs_from_the_anchor_along_the_seabed_to_the_fairlead():
    for x, z, seabed in ((1.6, 0.6, True), (-1.6, 0.6, True), (1.5, 0.2, False), (2.1, 0.5, True), (1.0, 0.6, True),
                         (0.0, 1.0, False)):
        H, V = fairlead_tension(x, z, L, W, 500.0, on_seabed=seabed)
        points = profile(x, z, L, W, 500.0, seabed, H, V)
        assert points[0] == pytest.approx((0.0, 0.0), abs=1e-12)
        assert points[-1] == pytest.approx((x, z), abs=1e-9)
        heights = [p[1] for p in points]
        if seabed:
            assert min(heights) >= -1e-12
        elif x != 0.0:
            assert min(heights) < 0                       # a slack mid-water line sags below its anchor
        # the stretched length of the drawn shape: the line's own, longer by its mean strain at most
        drawn = sum(math.dist(p, q) for p, q in zip(points, points[1:]))
        shortest = L * (1 - 1e-3) if H > 0 else abs(x) + z     # a slack line's rest lies piled on the seabed
        assert shortest - 1e-9 <= drawn < L * (1 + math.hypot(H, V) / 500.0) + 1e-3


def _moored(free=("surge",), ea=1.0e9, length=1.6, mass=15.0):
    lines = [{"type": "catenary", "anchor": [0.8, 0.0], "fairlead": [1.85, 0.85], "length": length, "weight": W,
              "axial_stiffness": ea},
             {"type": "catenary", "anchor": [3.2, 0.0], "fairlead": [2.15, 0.85], "length": length, "weight": W,
              "axial_stiffness": ea}]
    return load_scene({"name": "catenary", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.002, "end": 1.0},
                       "tank": {"length": 4.0, "height": 1.2}, "water": {"depth": 0.9},
                       "solver": {"preconditioner": "multigrid"},
                       "bodies": [{"name": "box", "size": [0.3, 0.1], "center": [2.0, 0.9], "mass": mass,
                                   "inertia": 0.36, "free": list(free), "added_mass": [0, 0, 0],
                                   "moorings": lines}]})


def test_two_catenaries_hold_a_body_with_faltinsens_stiffness_and_swing_it_at_their_period():
    """No water: each line's pull is (-+H, -V) with Faltinsen's V; the surge stiffness is the sum of the
    two lines' ``dH/dx``; released 2 mm off, the body swings with ``2 pi sqrt(m / K)`` (no water, no
    added mass) about its start."""
    scene = _moored()
    [body] = make_bodies(scene, [(0, 0)])
    left, right = body.mooring_lines()
    H = abs(left["force"][0])
    x_left = 1.05                                          # the fairlead 1.05 m along and 0.85 m above its anchor
    # the a whose closed-form span is 1.05 (bisection on Faltinsen's x(a), which rises with a)
    lo, hi = 1e-4, 10.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _faltinsen(mid, 0.85, 1.6)[0] < x_left else (lo, mid)
    a = 0.5 * (lo + hi)
    _, V, k = _faltinsen(a, 0.85, 1.6)
    assert H == pytest.approx(W * a, rel=1e-6) and -left["force"][1] == pytest.approx(V, rel=1e-6)
    assert right["force"] == pytest.approx((H, left["force"][1]), rel=1e-12)
    K, _ = mooring_matrices(body)
    assert K[0, 0] == pytest.approx(2 * k, rel=1e-4)
    body.state[0] += 0.002
    dt, x = 0.005, []
    for n in range(7000):                                  # 35 s: over three periods
        body.advance(np.zeros(3), (n + 1) * dt, dt)
        x.append(body.state[0])
    x = np.array(x) - 2.0
    t = dt * np.arange(1, x.size + 1)
    ups = t[1:][(x[:-1] < 0) & (x[1:] >= 0)]
    assert np.mean(np.diff(ups)) == pytest.approx(2 * math.pi * math.sqrt(15.0 / K[0, 0]), rel=5e-3)
    assert abs(x.mean()) < 1e-4


def test_a_stiff_catenary_pulled_taut_stops_the_run_with_a_diagnosis():
    """EA = 1e9 N is fine while the line hangs (its start stiffness is ~10 N/m), but pulled taut it is
    EA / L = 6e8 N/m, far beyond the explicit update at dt = 2 ms: the body's step says so."""
    from taichi_mps.errors import DivergenceError

    [body] = make_bodies(_moored(), [(0, 0)])
    assert body.taut_too_stiff == [True, True]
    body.state[0] += 0.5                                    # the left line's chord 1.6 m: its whole length
    with pytest.raises(DivergenceError, match="pulled taut"):
        body.advance(np.zeros(3), 0.002, 0.002)


def test_bad_catenaries_name_their_key():
    line = {"type": "catenary", "anchor": [0.8, 0.0], "fairlead": [1.85, 0.85], "length": 1.6, "weight": W,
            "axial_stiffness": 1.0e4}
    cases = [
        (dict(line, stiffness=100.0), "stiffness", "a key of spring lines"),
        (dict(line, rest_length=1.0), "rest_length", "a key of spring lines"),
        ({k: v for k, v in line.items() if k != "weight"}, "weight", "needs its length"),
        (dict(line, axial_stiffness=1.0e9, length=1.3), "axial_stiffness", "too stiff"),     # taut at the start
        (dict(line, anchor=[0.8, 0.95], on_seabed=True), "fairlead", "below the seabed"),
        ({"anchor": [0.8, 0.0], "fairlead": [1.85, 0.85], "length": 1.6}, "length", "a key of catenary lines"),
        ({"anchor": [0.8, 0.0], "fairlead": [1.85, 0.85]}, "stiffness", "needs its stiffness"),
    ]
    for spec, key, why in cases:
        with pytest.raises(ConfigError) as exc:
            load_scene({"name": "bad", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.002, "end": 1.0},
                        "tank": {"length": 4.0, "height": 1.2}, "water": {"depth": 0.9},
                        "bodies": [{"name": "box", "size": [0.3, 0.1], "center": [2.0, 0.9], "mass": 15.0,
                                    "free": ["surge"], "moorings": [spec]}]})
        assert f"bodies[0].moorings[0].{key}" in [k for k, _, _ in exc.value.problems], exc.value
        assert why in str(exc.value), exc.value


def test_frames_draw_a_catenary_as_it_hangs_from_the_turned_fairlead():
    from taichi_mps.viz.render import mooring_segments

    scene = _moored()
    left, right = mooring_segments(scene, np.array([[2.0, 0.9, 0.0]]))
    assert len(left) > 20 and left[0] == pytest.approx((0.8, 0.0)) and left[-1] == pytest.approx((1.85, 0.85))
    assert right[-1] == pytest.approx((2.15, 0.85)) and min(y for _, y in left + right) >= -1e-12
    on_floor = [x for x, y in left if y < 1e-9]
    assert max(on_floor) > 1.3                             # the touchdown point, 0.55 m along the floor
    [turned, _] = mooring_segments(scene, np.array([[2.0, 0.9, math.pi / 2]]))
    assert turned[-1] == pytest.approx((2.0 + 0.05, 0.9 - 0.15))   # the fairlead (-0.15, -0.05) off G turned
