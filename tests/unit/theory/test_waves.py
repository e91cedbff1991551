"""Wave-maker theory against docs/validation/references.md#wave-maker, and the wave analyses on synthetic signals."""
import math

import numpy as np
import pytest

from taichi_mps.analysis.waves import phase_lag, reflection_two_gauges, wave_statistics
from taichi_mps.theory.waves import FlapMotion, PistonMotion, biesel_ratio, flap_ratio, group_velocity, wavenumber

# docs/validation/references.md#wave-maker: depth 0.9 m, g = 9.81
TABLE = [  # T, k, L, kh, H/S, S (mm) for H = 0.029, group speed
    (0.7, 8.213, 0.765, 7.39, 2.0000, 14.50, 0.547),
    (0.8, 6.288, 0.999, 5.66, 1.9994, 14.50, 0.625),
    (0.9, 4.970, 1.264, 4.47, 1.9948, 14.54, 0.704),
    (1.0, 4.030, 1.559, 3.63, 1.9769, 14.67, 0.788),
    (1.2, 2.829, 2.221, 2.55, 1.8593, 15.60, 0.983),
]


@pytest.mark.parametrize("T,k,L,kh,ratio,stroke_mm,cg", TABLE)
def test_dispersion_and_biesel_match_the_reference_table(T, k, L, kh, ratio, stroke_mm, cg):
    got = wavenumber(T, 0.9)
    assert got == pytest.approx(k, abs=6e-4)
    assert 2 * math.pi / got == pytest.approx(L, abs=6e-4)
    assert got * 0.9 == pytest.approx(kh, abs=6e-3)
    assert biesel_ratio(got * 0.9) == pytest.approx(ratio, abs=6e-5)
    assert PistonMotion(T, 0.029, 0.9).stroke * 1000 == pytest.approx(stroke_mm, abs=6e-3)
    assert group_velocity(T, 0.9) == pytest.approx(cg, abs=6e-4)


@pytest.mark.parametrize("T,h", [(0.3, 5.0), (1.0, 0.05), (5.0, 0.5), (20.0, 10.0), (0.6, 0.9), (1.5, 0.4)])
def test_dispersion_solver_is_robust_from_shallow_to_deep_water(T, h):
    k = wavenumber(T, h)
    omega = 2 * math.pi / T
    assert 9.81 * k * math.tanh(k * h) == pytest.approx(omega**2, rel=1e-12)


def test_paddle_ramp_starts_at_rest_and_reaches_the_stroke():
    p = PistonMotion(0.8, 0.029, 0.9, ramp_periods=2.0)
    assert p.displacement(0.0) == 0.0 and p.velocity(0.0) == 0.0
    t = np.linspace(2 * 0.8, 6 * 0.8, 4001)
    x = np.array([p.displacement(s) for s in t])
    assert x.max() == pytest.approx(p.stroke / 2, rel=1e-4)
    # velocity is the derivative of the displacement (ramp included)
    for s in (0.13, 0.77, 1.31, 2.5):
        h = 1e-6
        assert p.velocity(s) == pytest.approx((p.displacement(s + h) - p.displacement(s - h)) / (2 * h), rel=1e-6)


def _profile_ratio(k, h, profile, start=0.0, points=100):
    """General linear wave-maker H/S for a stroke profile S s(z), zero below ``start``:
    4 k sinh(kh) int s cosh(kz) dz / (sinh 2kh + 2kh) (Gauss-Legendre on [start, h])."""
    z, w = np.polynomial.legendre.leggauss(points)
    z = start + 0.5 * (h - start) * (z + 1)
    integral = 0.5 * (h - start) * np.sum(w * profile(z) * np.cosh(k * z))
    return 4 * k * math.sinh(k * h) * integral / (math.sinh(2 * k * h) + 2 * k * h)


@pytest.mark.parametrize("kh", [0.2, 0.8, 1.37, 3.0, 6.0])
@pytest.mark.parametrize("lift", [0.0, 0.3])
def test_flap_transfer_function_is_the_integral_of_its_stroke_profile(kh, lift):
    h = 0.5
    k, hinge = kh / h, lift * h
    profile = lambda z: (z - hinge) / (h - hinge)                           # noqa: E731
    assert flap_ratio(k, h, hinge) == pytest.approx(_profile_ratio(k, h, profile, hinge), rel=1e-6)
    assert biesel_ratio(kh) == pytest.approx(_profile_ratio(k, h, lambda z: np.ones_like(z)), rel=1e-6)


def test_flap_transfer_limits_and_motion():
    """Shallow water: H/S -> kh / 2 (half the piston's kh); deep water: -> 2 like the piston's."""
    assert flap_ratio(0.01 / 0.5, 0.5) == pytest.approx(0.005, rel=0.01)
    assert flap_ratio(40.0 / 0.5, 0.5) == pytest.approx(2.0, rel=0.03)
    assert flap_ratio(1e4, 0.5) == pytest.approx(2.0, rel=1e-3)             # the overflow branch
    with pytest.raises(ValueError):
        flap_ratio(3.0, 0.5, 0.5)
    f = FlapMotion(1.0, 0.04, 0.3, ramp_periods=1.0, hinge_height=0.05)
    assert f.stroke == pytest.approx(0.04 / flap_ratio(f.k, 0.3, 0.05))
    for s in (0.3, 1.7):
        assert math.tan(f.angle(s)) * 0.25 == pytest.approx(f.displacement(s), rel=1e-12)
        d = 1e-6
        assert f.angular_velocity(s) == pytest.approx((f.angle(s + d) - f.angle(s - d)) / (2 * d), rel=1e-6)


def test_analysis_recovers_height_period_and_phase_from_synthetic_signals():
    rng = np.random.default_rng(1)
    T, H = 0.8, 0.029
    omega = 2 * math.pi / T
    t = np.arange(0, 20, 0.01)
    eta = 0.5 * H * np.cos(omega * t - 0.7) + 0.05 * 0.5 * H * np.cos(2 * omega * t) + rng.normal(0, 2e-5, t.size)
    s = wave_statistics(t, eta, t0=2.0)
    assert s["period"] == pytest.approx(T, rel=0.01)
    assert s["height"] == pytest.approx(H, rel=0.01)
    ref = 0.5 * H * np.cos(omega * t)
    assert phase_lag(t, eta, ref, omega, t0=2.0) == pytest.approx(0.7 / (2 * math.pi), abs=0.01)


@pytest.mark.parametrize("kr", [0.0, 0.08, 0.3])
def test_goda_suzuki_recovers_the_reflection_coefficient(kr):
    T, h, a = 1.0, 0.9, 0.015
    omega, k = 2 * math.pi / T, wavenumber(T, h)
    t = np.arange(0, 30, 0.01)
    x1, x2 = 2.0, 2.0 + 0.2 * 2 * math.pi / k

    def eta(x):
        return a * np.cos(omega * t - k * x) + kr * a * np.cos(omega * t + k * x + 0.4)

    r = reflection_two_gauges(t, eta(x1), eta(x2), x1, x2, k, omega, t0=2.0)
    assert r["reflection_coefficient"] == pytest.approx(kr, abs=0.01 * max(kr, 0.1))
    assert r["incident_amplitude"] == pytest.approx(a, rel=0.01)


@pytest.mark.parametrize("spacing", [0.02, 0.5, 0.52, 1.0])
def test_goda_suzuki_refuses_gauges_near_a_multiple_of_half_a_wavelength(spacing):
    """There the two gauges see the same wave twice (|det| = 2 |sin(k dx)|); a 0.4-m pair in a 0.7-s
    deep-water wave (0.52 L apart) returned a coefficient of 1.79 before this check."""
    T, h, a = 0.7, 0.6, 0.015
    omega, k = 2 * math.pi / T, wavenumber(T, h)
    t = np.arange(0, 20, 0.01)
    x1, x2 = 1.0, 1.0 + spacing * 2 * math.pi / k
    eta = [a * np.cos(omega * t - k * x) + 0.1 * a * np.cos(omega * t + k * x) for x in (x1, x2)]
    with pytest.raises(ValueError, match="wavelengths apart"):
        reflection_two_gauges(t, eta[0], eta[1], x1, x2, k, omega, t0=2.0)


def test_wave_period_is_not_shortened_by_a_rising_mean_level():
    """The paper case's 1.05 m gauge: a 14.3 mm wave of T = 0.8 s on a mean level rising 0.9 mm/s (the
    water's expansion).  Zero up-crossings about the plain mean read the period 0.9 % short there
    (0.793 s); about the running mean over one period, within 0.1 %."""
    from taichi_mps.analysis.waves import upcrossings

    T, a = 0.8, 0.0143
    t = np.arange(3.3, 10.0, 0.01)
    eta = a * np.sin(2 * math.pi / T * t) + 0.0009 * (t - 3.3)
    plain = np.mean(np.diff(upcrossings(t, eta)))
    assert plain < 0.995 * T                                  # the bias this guards against
    s = wave_statistics(t, eta)
    assert s["period"] == pytest.approx(T, rel=0.001)
    assert s["height"] == pytest.approx(2 * a, rel=0.01)


def test_check_warns_when_no_gauge_pair_can_separate_the_reflection():
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.scene_checks.warnings import scene_warnings

    over = {"wavemaker.period": 0.7, "water.depth": 0.6,
            "gauges": [{"name": "g1", "type": "elevation", "x": 0.8}, {"name": "g2", "type": "elevation", "x": 1.2}]}
    assert any("reflection coefficient" in w for w in scene_warnings(load_scene("scenes/wave_making.yaml", over)))
    assert not any("reflection coefficient" in w for w in scene_warnings(load_scene("scenes/wave_making.yaml")))


def test_check_warns_of_a_shallow_water_wave_beyond_linear_theory():
    """Ursell number H L^2 / h^3 above 26: a 3-s, 8-cm wave in 0.2 m of water (U = 171)."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.scene_checks.warnings import scene_warnings

    steep = load_scene("scenes/wave_making.yaml", {"wavemaker.period": 3.0, "water.depth": 0.2,
                                                   "wavemaker.height": 0.08, "discretisation.spacing": 0.01})
    assert any("Ursell number" in w and "171" in w for w in scene_warnings(steep))
    assert not any("Ursell" in w for w in scene_warnings(load_scene("scenes/wave_making.yaml")))


def test_runup_theory_is_keller_and_kellers_standing_wave_on_a_plane_beach():
    """R/a = 2 / sqrt(J0^2 + J1^2) at chi = 2 omega (h / slope) / sqrt(g h): 2 at a vertical wall, the
    value of scipy's Bessel functions in between, and sqrt(2 pi chi) for a long beach."""
    import math

    from scipy.special import j0, j1

    from taichi_mps.theory.waves import bessel_j, runup_amplification

    for x in (0.0, 0.7, 3.3, 12.0, 55.0):
        assert bessel_j(0, x) == pytest.approx(j0(x), abs=1e-13) and bessel_j(1, x) == pytest.approx(j1(x), abs=1e-13)
    g, h = 9.81, 0.25
    assert runup_amplification(2.0, h, 1e9, g) == pytest.approx(2.0, abs=1e-9)
    omega, slope = 3.1416, 0.3
    chi = 2 * omega * (h / slope) / math.sqrt(g * h)
    assert runup_amplification(omega, h, slope, g) == pytest.approx(2 / math.hypot(j0(chi), j1(chi)), rel=1e-12)
    chi = 2 * 30.0 * (h / 0.01) / math.sqrt(g * h)
    assert runup_amplification(30.0, h, 0.01, g) == pytest.approx(math.sqrt(2 * math.pi * chi), rel=1e-3)


def test_runup_statistics_of_a_swash_are_its_crests_and_troughs():
    """An edge ``m + A sin(omega t)`` with a slow rise: runup m + A, rundown m - A, amplitude A."""
    import math

    from taichi_mps.analysis.waves import runup_statistics

    t = np.arange(0.0, 12.0, 0.005)
    T, A, m = 1.5, 0.03, 0.004
    edge = m + A * np.sin(2 * math.pi * t / T) + 1e-4 * t
    r = runup_statistics(t, edge, 2.0, 12.0)
    assert r["waves"] == 5 and r["period"] == pytest.approx(T, rel=1e-3)   # the running mean takes a period
    assert r["amplitude"] == pytest.approx(A, rel=3e-3)          # sampling and the rise over half a wave
    rise = 1e-4 * 7.0                                   # the slow rise at mid-window
    assert r["runup"] == pytest.approx(m + A + rise, abs=3e-4) and r["rundown"] == pytest.approx(m - A + rise, abs=3e-4)


def test_runup_without_a_wavemaker_reports_the_highest_edge(tmp_path):
    """No waves to compare with (a body dropped near a beach, say): the highest edge and its time."""
    from taichi_mps.analysis.run import analyze_run
    from taichi_mps.scene_checks.problems import load_scene

    scene = load_scene({"name": "r", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.001, "end": 1.0},
                        "tank": {"length": 2.0, "height": 0.6}, "water": {"depth": 0.3},
                        "beach": {"start": 1.0, "slope": 0.5}, "gauges": [{"name": "edge", "type": "runup"}]})
    t = np.arange(0.0, 1.0001, 0.01)
    edge = 0.02 * np.exp(-((t - 0.42) / 0.1) ** 2)
    edge[3] = np.nan
    (tmp_path / "gauges.csv").write_text("t,edge\n" + "\n".join(f"{a},{b}" for a, b in zip(t, edge)) + "\n")
    r = analyze_run(tmp_path, scene)["runup"]["edge"]
    assert r["highest"] == pytest.approx(0.02, rel=1e-9) and r["time_of_highest"] == pytest.approx(0.42)
    r = analyze_run(tmp_path, scene, start=0.6)["runup"]["edge"]
    assert r["time_of_highest"] == pytest.approx(0.6)


def test_analyze_a_wave_tank_without_a_beach(tmp_path):
    """A piston tank ending in a sponge (no beach, so no runup gauge): the gauges' waves and the
    two-gauge reflection, from a record of the linear theory's own progressive wave (it crashed on the
    missing beach until 2026-12-21)."""
    from taichi_mps.analysis.run import analyze_run
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.theory.waves import paddle_motion

    scene = load_scene({"name": "s", "discretisation": {"spacing": 0.01}, "time": {"dt": 0.001, "end": 8.0},
                        "tank": {"length": 4.0, "height": 0.6}, "water": {"depth": 0.3},
                        "wavemaker": {"type": "piston", "period": 1.2, "height": 0.03, "ramp_periods": 1.0},
                        "sponges": [{"side": "right", "length": 1.0, "strength": 10}],
                        "gauges": [{"name": "a", "type": "elevation", "x": 1.0},
                                   {"name": "b", "type": "elevation", "x": 1.5}]})
    piston = paddle_motion(scene)
    t = np.arange(0.0, 8.0001, 0.01)
    rows = [f"{s},{piston.linear_elevation(1.0, s)},{piston.linear_elevation(1.5, s)}" for s in t]
    (tmp_path / "gauges.csv").write_text("t,a,b\n" + "\n".join(rows) + "\n")
    r = analyze_run(tmp_path, scene)
    assert "runup" not in r
    for name in ("a", "b"):
        assert abs(r["gauges"][name]["height_error"]) < 0.01 and abs(r["gauges"][name]["phase_lag_periods"]) < 0.01
    assert r["reflection"]["reflection_coefficient"] < 0.01
    assert r["reflection"]["incident_amplitude"] == pytest.approx(0.015, rel=0.01)


def test_analysis_json_is_strict_json_when_a_record_has_no_waves(tmp_path):
    """A record too short for the analysis window gives NaN heights and periods in Python; the file
    must still be JSON that strict parsers read (JavaScript's, Go's, Rust's refuse NaN), with null
    where there is no number."""
    import json

    from taichi_mps.analysis.run import analyze_run
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.io.files import write_json_atomic

    scene = load_scene({"name": "s", "discretisation": {"spacing": 0.01}, "time": {"dt": 0.001, "end": 1.0},
                        "tank": {"length": 4.0, "height": 0.6}, "water": {"depth": 0.3},
                        "wavemaker": {"type": "piston", "period": 1.2, "height": 0.03},
                        "gauges": [{"name": "a", "type": "elevation", "x": 1.0}]})
    t = np.arange(0.0, 1.0001, 0.01)
    (tmp_path / "gauges.csv").write_text("t,a\n" + "\n".join(f"{s},0.0" for s in t) + "\n")
    r = analyze_run(tmp_path, scene)
    assert math.isnan(r["gauges"]["a"]["height"])

    def refuse(name):
        raise ValueError(f"{name} in analysis.json")

    on_disk = json.loads((tmp_path / "analysis.json").read_text(), parse_constant=refuse)
    assert on_disk["gauges"]["a"]["height"] is None and on_disk["gauges"]["a"]["waves"] == 0

    write_json_atomic(tmp_path / "x.json", {"a": np.float64("inf"), "b": [np.nan, np.int64(3), np.bool_(True)],
                                            "c": np.arange(2.0), "d": (1.5, None)})
    assert json.loads((tmp_path / "x.json").read_text(), parse_constant=refuse) == \
        {"a": None, "b": [None, 3, True], "c": [0.0, 1.0], "d": [1.5, None]}


def test_the_reflection_pair_has_open_water_between_its_gauges():
    """The two-gauge method assumes one wave each way between the gauges: a body between them (the
    cylinder scene's gauges at 0.5 m and 1.6 m, the cylinder at 1.0 m) gave a coefficient of 1.10."""
    from types import SimpleNamespace

    from taichi_mps.theory.waves import reflection_gauge_pairs
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.scene_checks.warnings import scene_warnings

    biw = load_scene("scenes/box_in_waves.yaml")
    names = [(a.name, b.name) for a, b in reflection_gauge_pairs(biw.gauges, biw.bodies)]
    assert names == [("g200", "g225")]                      # the box, 0.9-1.2 m, lies between g060 and the rest
    assert len(reflection_gauge_pairs(biw.gauges)) == 3
    # a body reaches as far as half its diagonal at any roll: a gauge 0.15 m from a 0.3 x 0.1 box's
    # centre, beyond its upright side but inside the diagonal's 0.158 m, is not open water
    g = [SimpleNamespace(name=n, x=x) for n, x in (("a", 0.5), ("b", 0.85), ("d", 1.205), ("e", 1.5))]
    assert [(a.name, b.name) for a, b in reflection_gauge_pairs(g, biw.bodies)] == [("a", "b")]
    cylinder = load_scene("scenes/cylinder_in_waves.yaml")
    assert reflection_gauge_pairs(cylinder.gauges, cylinder.bodies) == []
    assert any("a body lies between every two elevation gauges" in w for w in scene_warnings(cylinder))
    assert not any("reflection coefficient" in w for w in scene_warnings(biw))


def test_goring_piston_moves_with_the_solitary_wave_at_its_face():
    """Goring's piston: its speed is the target wave's depth-averaged velocity c eta / (h + eta) at its
    own face, the integrated displacement has that derivative, it starts and ends at 0.2 % of its peak
    speed, and its stroke is within 1 % of 4 sqrt(H h / 3) (the small-amplitude limit; the exact integral
    is smaller by the h + eta in the denominator)."""
    from taichi_mps.theory.waves import SolitaryMotion

    m = SolitaryMotion(0.04, 0.2, 9.81)
    assert m.celerity == pytest.approx(math.sqrt(9.81 * 0.24)) and m.kappa == pytest.approx(math.sqrt(3 * 0.04 / (4 * 0.008)))
    for t in (0.5, 1.0, m.crest_time, 1.8):
        x = m.displacement(t)
        eta = 0.04 / math.cosh(m.kappa * (m.celerity * (t - m.crest_time) - x)) ** 2
        assert m.velocity(t) == pytest.approx(m.celerity * eta / (0.2 + eta), rel=1e-12)
        assert (m.displacement(t + 1e-4) - m.displacement(t - 1e-4)) / 2e-4 == pytest.approx(m.velocity(t), rel=1e-5)
    peak = m.velocity(m.crest_time)
    assert m.velocity(1e-9) < 0.003 * peak and m.velocity(m.duration - 1e-9) < 0.003 * peak
    assert m.velocity(m.duration + 1.0) == 0.0 and m.displacement(m.duration + 1.0) == m.stroke
    assert 0.99 < m.stroke / (4 * math.sqrt(0.04 * 0.2 / 3)) < 1.0
    assert m.retreat == 0.0 and m.advance == m.stroke
    assert m.arrival(1.53) == pytest.approx(m.crest_time + 1.53 / m.celerity)


def test_synolakis_runup_law_and_breaking_criterion():
    """R / h = 2.831 sqrt(cot b) (H / h)^(5/4): on a 1:3 beach, H/h = 0.2 runs up 0.6558 h; the criterion
    0.818 (cot b)^(-10/9) is 0.2413 there, and on Synolakis's 1:19.85 beach 0.0296."""
    from taichi_mps.theory.waves import synolakis_runup

    law = synolakis_runup(0.04, 0.2, 1 / 3)
    assert law["runup"] == pytest.approx(0.2 * 2.831 * math.sqrt(3) * 0.2 ** 1.25, rel=1e-12)
    assert law["runup"] / 0.2 == pytest.approx(0.6558, abs=1e-4)
    assert law["breaking_limit_height_ratio"] == pytest.approx(0.2413, abs=1e-4) and not law["breaks"]
    assert synolakis_runup(0.05, 0.2, 1 / 3)["breaks"]
    assert synolakis_runup(0.01, 1.0, 1 / 19.85)["breaking_limit_height_ratio"] == pytest.approx(0.0296, abs=1e-4)


@pytest.mark.parametrize("wavemaker, key, words", [
    ({"type": "piston", "wave": "solitary", "height": 0.04, "period": 1.0}, "wavemaker.period", "no period"),
    ({"type": "flap", "wave": "solitary", "height": 0.04}, "wavemaker.type", "piston"),
    ({"type": "piston", "wave": "solitary", "height": 0.16}, "wavemaker.height", "limit"),
    ({"type": "piston", "height": 0.04}, "wavemaker.period", "regular waves need a period"),
])
def test_a_solitary_wave_scene_is_checked(wavemaker, key, words):
    from taichi_mps.errors import ConfigError
    from taichi_mps.scene_checks.problems import load_scene

    with pytest.raises(ConfigError) as err:
        load_scene({"name": "s", "discretisation": {"spacing": 0.01}, "time": {"dt": 0.001, "end": 1.0},
                    "tank": {"length": 3.0, "height": 0.5}, "water": {"depth": 0.2}, "wavemaker": wavemaker})
    assert any(k == key and words in msg for k, _, msg in err.value.problems), err.value.problems


def test_check_warns_of_a_solitary_wave_that_breaks_on_the_beach_or_a_run_too_short():
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.scene_checks.warnings import scene_warnings

    base = {"name": "s", "discretisation": {"spacing": 0.005}, "time": {"dt": 0.0005, "end": 4.5},
            "tank": {"length": 4.3, "height": 0.6}, "water": {"depth": 0.2},
            "wavemaker": {"wave": "solitary", "height": 0.04}, "beach": {"start": 3.0, "slope": 1 / 3},
            "gauges": [{"name": "g", "type": "elevation", "x": 2.0}]}
    assert not scene_warnings(load_scene(base))
    steep = scene_warnings(load_scene({**base, "wavemaker": {"wave": "solitary", "height": 0.05}}))
    assert any("Synolakis's breaking criterion 0.241" in w for w in steep), steep
    short = scene_warnings(load_scene({**base, "time": {"dt": 0.0005, "end": 2.0}}))
    assert any(w.startswith("time.end = 2.0: the crest reaches x = 3 m only at about 3.3 s") for w in short), short


def test_analyze_a_solitary_wave_record_against_boussinesq_and_synolakis(tmp_path):
    """A record of Boussinesq's own wave at the three gauges of ``scenes/solitary_runup.yaml`` and an edge
    that peaks at 0.1 m: crests and arrivals come back (the crest's centroid is exact for a symmetric
    crest), the celerity from the open gauges is c within 0.5 %, the runup is 0.76 of Synolakis's; with
    a box held over the 2.0-m gauge that gauge is flagged and the celerity taken from the other two."""
    import csv

    from taichi_mps.analysis.run import analyze_run
    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.theory.waves import paddle_motion

    scene = load_scene("scenes/solitary_runup.yaml")
    motion = paddle_motion(scene)
    t = np.arange(0.0, 4.5, 0.01)
    edge = 0.1 * np.exp(-((t - 4.0) / 0.2) ** 2)
    names = [g.name for g in scene.gauges]
    with open(tmp_path / "gauges.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["t"] + names)
        for k, s in enumerate(t):
            out.writerow([s] + [motion.elevation(g.x, s) if g.type == "elevation" else edge[k] for g in scene.gauges])
    r = analyze_run(tmp_path, scene)
    for name in ("g100", "g200", "g280"):
        g = r["gauges"][name]
        assert abs(g["height_error"]) < 1e-3 and abs(g["arrival_error"]) < 2e-3, (name, g)
        assert "covered_by" not in g and "reflection_note" not in g
    assert r["celerity"]["between"] == [1.0, 2.8] and abs(r["celerity"]["error"]) < 0.005
    assert r["runup"]["edge"]["ratio"] == pytest.approx(0.1 / 0.13117, rel=1e-3)
    assert r["theory"]["wave"] == "solitary" and (tmp_path / "gauges_theory.png").exists()

    boxed = load_scene("scenes/solitary_runup.yaml", {"bodies": [{"name": "box", "size": [0.2, 0.06],
                                                                  "center": [2.0, 0.2], "density": 500.0,
                                                                  "free": ["heave"]}]})
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for s in t:
            out.writerow([s, "box", 2.0, 0.2, 0.0, 0, 0, 0, 0, 0, 0])
    r = analyze_run(tmp_path, boxed)
    assert "box" in r["gauges"]["g200"]["covered_by"] and "covered_by" not in r["gauges"]["g100"]
    assert r["celerity"]["between"] == [1.0, 2.8]
    assert "solitary wave passes" in r["bodies"]["box"]["waves_note"]
