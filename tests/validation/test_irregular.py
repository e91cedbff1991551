"""Irregular waves: the JONSWAP sea's paddle motion (wavemaker.IrregularMotion), its analysis on synthetic
records (analysis.irregular_statistics, welch_spectrum), the scene keys, and a coarse MPS sea against
linear theory."""
import math

import numpy as np
import pytest

from taichi_mps.theory.waves import irregular_arrival
from taichi_mps.analysis.waves import irregular_statistics, spectral_peak_period, welch_spectrum, zero_down_crossing_heights
from taichi_mps.errors import ConfigError
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.scene_checks.warnings import scene_warnings
from taichi_mps.theory.waves import IrregularMotion, PistonMotion, biesel_ratio, flap_ratio, jonswap, wavenumber


def test_jonswap_peaks_at_the_peak_frequency_and_gamma_scales_the_peak():
    f = np.linspace(0.2, 3.0, 28001)
    for gamma in (1.0, 3.3, 7.0):
        s = jonswap(f, 0.8, gamma)
        assert f[np.argmax(s)] == pytest.approx(0.8, rel=2e-3)
    # at the peak the enhancement is gamma itself; far from it (sigma's Gaussian gone) the shapes agree
    assert jonswap([0.8], 0.8, 3.3)[0] / jonswap([0.8], 0.8, 1.0)[0] == pytest.approx(3.3, rel=1e-12)
    assert jonswap([2.4], 0.8, 3.3)[0] / jonswap([2.4], 0.8, 1.0)[0] == pytest.approx(1.0, rel=1e-9)
    assert jonswap([0.0, -1.0], 0.8)[0] == 0.0


def test_the_components_carry_the_target_variance_and_their_own_regular_strokes():
    m = IrregularMotion(0.05, 1.2, 0.5, gamma=3.3, components=64, band=(0.5, 2.5), seed=3)
    assert np.sum(m.amplitudes ** 2 / 2) == pytest.approx((0.05 / 4) ** 2, rel=1e-12)
    # multiples of df, so the motion repeats every 1 / df; the band as asked
    assert np.allclose(m.frequencies / m.df, np.round(m.frequencies / m.df), atol=1e-9)
    assert m.frequencies[0] >= 0.5 / 1.2 - 1e-12 and m.frequencies[-1] <= 2.5 / 1.2 + m.df
    t = 37.3
    assert m.displacement(t + m.repeat_period) == pytest.approx(m.displacement(t), abs=1e-12)
    # each component is the regular wave of its own height: stroke/2 = a / (H/S)
    for i in (0, 20, 63):
        regular = PistonMotion(1.0 / m.frequencies[i], 2 * m.amplitudes[i], 0.5)
        assert m.stroke_amplitudes[i] == pytest.approx(0.5 * regular.stroke, rel=1e-9)
    flap = IrregularMotion(0.05, 1.2, 0.5, components=64, seed=3, kind="flap", hinge_height=0.1)
    k = flap.wavenumbers[10]
    assert flap.stroke_amplitudes[10] == pytest.approx(flap.amplitudes[10] / flap_ratio(k, 0.5, 0.1), rel=1e-12)
    assert m.stroke_amplitudes[10] == pytest.approx(m.amplitudes[10] / biesel_ratio(k * 0.5), rel=1e-12)
    # a new seed is a new sea with the same spectrum
    other = IrregularMotion(0.05, 1.2, 0.5, gamma=3.3, components=64, band=(0.5, 2.5), seed=4)
    assert np.array_equal(other.amplitudes, m.amplitudes) and not np.array_equal(other.phases, m.phases)


def test_the_paddle_starts_at_rest_its_velocity_is_its_displacements_rate_and_its_reach_is_sampled():
    m = IrregularMotion(0.04, 1.0, 0.4, components=96, ramp_periods=2.0)
    assert m.displacement(0.0) == 0.0 and m.velocity(0.0) == 0.0
    for t in (0.7, 1.9, 5.3, 40.1):
        h = 1e-6
        assert m.velocity(t) == pytest.approx((m.displacement(t + h) - m.displacement(t - h)) / (2 * h), rel=1e-6,
                                              abs=1e-9)
    ts = np.arange(m.ramp_time, m.ramp_time + m.repeat_period, 0.002)
    x = np.array([m.displacement(t) for t in ts])
    assert m.advance == pytest.approx(x.max(), rel=0.01) and m.retreat == pytest.approx(-x.min(), rel=0.01)
    assert m.advance >= x.max() - 1e-12 or m.advance == pytest.approx(x.max(), rel=1e-3)


def test_linear_theory_travels_each_component_at_its_own_wavenumber():
    m = IrregularMotion(0.04, 1.0, 0.4, components=32, seed=7)
    t = np.linspace(10.0, 20.0, 7)
    x = 1.3
    expected = [sum(a * math.cos(k * x - w * s - p) for a, k, w, p in
                    zip(m.amplitudes, m.wavenumbers, m.omegas, m.phases)) for s in t]
    assert np.allclose(m.linear_elevation(x, t), expected, rtol=0, atol=1e-12)
    assert m.linear_elevation(x, 12.0) == pytest.approx(
        sum(a * math.cos(k * x - w * 12.0 - p) for a, k, w, p in zip(m.amplitudes, m.wavenumbers, m.omegas, m.phases)))
    assert m.wavenumbers[5] == pytest.approx(wavenumber(1 / m.frequencies[5], 0.4))


def test_welch_keeps_the_variance_and_finds_a_sines_frequency():
    t = np.arange(0.0, 200.0, 0.01)
    eta = 0.02 * np.sin(2 * math.pi * 0.8 * t) + 0.005 * np.random.default_rng(0).standard_normal(t.size)
    f, s = welch_spectrum(t, eta, 10.0)
    assert np.sum(s) * (f[1] - f[0]) == pytest.approx(np.var(eta), rel=0.05)
    assert 1.0 / spectral_peak_period(f, s) == pytest.approx(0.8, abs=0.01)
    heights = zero_down_crossing_heights(t, 0.02 * np.sin(2 * math.pi * 0.8 * t))
    assert heights.size == pytest.approx(0.8 * 200, abs=2) and np.allclose(heights, 0.04, rtol=0.01)


def test_irregular_statistics_compare_a_record_with_linear_theory_wave_by_wave():
    """Theory itself reads Hm0 error 0, correlation 1, and over the whole repeat period the target H_m0 and a
    peak period within the Welch resolution; a record 10 % low reads -10 %; one shifted by a quarter of a
    peak period loses its correlation but not its H_m0."""
    m = IrregularMotion(0.05, 1.2, 0.5)
    t = np.arange(0.0, m.repeat_period, 0.02)
    theory = m.linear_elevation(2.0, t)
    same = irregular_statistics(t, theory, theory, m)
    assert same["Hm0_error"] == pytest.approx(0.0, abs=1e-12) and same["correlation"] == pytest.approx(1.0)
    assert same["Hm0"] == pytest.approx(0.05, rel=0.01)
    tm01 = float(np.sum(m.amplitudes ** 2) / np.sum(m.frequencies * m.amplitudes ** 2))     # m0 / m1
    assert same["Tp"] == pytest.approx(1.2, rel=0.07) and same["Tm01"] == pytest.approx(tm01, rel=0.02)
    low = irregular_statistics(t, 0.9 * theory, theory, m)
    assert low["Hm0_error"] == pytest.approx(-0.1, abs=1e-9) and low["correlation"] == pytest.approx(1.0)
    late = irregular_statistics(t, m.linear_elevation(2.0, t - 0.3), theory, m)
    assert abs(late["Hm0_error"]) < 0.02 and late["correlation"] < 0.3
    assert 1.2 < same["H_max"] / same["Hm0"] < 2.2 and same["H_one_third"] == pytest.approx(same["Hm0"], rel=0.15)


def test_irregular_keys_are_checked_and_warned_about():
    base = {"name": "sea", "discretisation": {"spacing": 0.01}, "time": {"dt": 0.001, "end": 30.0},
            "tank": {"length": 6.0, "height": 1.0}, "water": {"depth": 0.5},
            "wavemaker": {"wave": "irregular", "period": 1.2, "height": 0.05},
            "gauges": [{"name": "g2", "type": "elevation", "x": 2.0}]}
    scene = load_scene(base)
    assert scene.wavemaker.gamma == 3.3 and tuple(scene.wavemaker.band) == (0.5, 2.5)
    with pytest.raises(ConfigError) as e:
        load_scene({**base, "wavemaker": {"period": 1.2, "height": 0.05, "gamma": 2.0}})
    assert "wavemaker.gamma" in str(e.value) and "only irregular waves" in str(e.value)
    with pytest.raises(ConfigError) as e:
        load_scene({**base, "wavemaker": {**base["wavemaker"], "band": [1.2, 2.0]}})
    assert "wavemaker.band" in str(e.value)
    with pytest.raises(ConfigError) as e:
        load_scene({**base, "wavemaker": {"wave": "irregular", "height": 0.05}})
    assert "wavemaker.period" in str(e.value) and "peak period" in str(e.value)
    assert not [w for w in scene_warnings(scene) if "peak periods" in w or "spacings long" in w]
    short = load_scene({**base, "time": {"dt": 0.001, "end": 12.0}})
    assert any("peak periods" in w for w in scene_warnings(short))
    coarse = load_scene({**base, "discretisation": {"spacing": 0.04}, "wavemaker": {**base["wavemaker"],
                                                                                  "height": 0.1}})
    assert any("spacings long" in w for w in scene_warnings(coarse))
    m = IrregularMotion(0.05, 1.2, 0.5)
    assert irregular_arrival(m, 2.0) > m.ramp_time + 2.0 / math.sqrt(9.81 * 0.5) + m.period


def _reflected(m, x, t, coefficient, wall):
    """The sea ``m`` reflected whole by a wall at ``wall`` with ``coefficient``, seen at ``x``."""
    arg = np.multiply.outer(t, m.omegas) + m.wavenumbers * (x - 2 * wall) + m.phases
    return coefficient * (np.cos(arg) @ m.amplitudes)


def test_the_incident_and_reflected_seas_are_split_frequency_by_frequency():
    """Linear theory's sea plus its reflection from a wall 6 m away (K_r 0.3, then none), at two gauges a
    quarter of the peak wavelength apart, 64 peak periods: the bulk K_r within 0.01 of the records' own
    ratio under the same Hann weighting (over a short window the two seas' variances differ by their
    groups: 0.213 for 0.3 over 25 peak periods, 0.307 over 50) and under 0.03 with no reflection, the
    incident H_m0 within 1 % of theory's over the same frequencies (measured: 0.290 against 0.291,
    0.016, -0.07 %); gauges half a peak wavelength apart leave out the peak (a smaller share separated),
    and ``check`` says so.  A sign slip in the waves' phases (a_I e^{+ikx}) swaps incident and
    reflected, K_r above 1."""
    from taichi_mps.analysis.waves import reflection_irregular
    from taichi_mps.theory.waves import resolved_variance_fraction

    m = IrregularMotion(0.05, 1.2, 0.5, components=128, seed=5)
    lp = 2 * math.pi / m.k
    t = np.arange(0.0, 64 * 1.2, 0.02)
    x1, x2 = 1.0, 1.0 + 0.25 * lp
    for coefficient in (0.3, 0.0):
        eta1 = m.linear_elevation(x1, t) + _reflected(m, x1, t, coefficient, 6.0)
        eta2 = m.linear_elevation(x2, t) + _reflected(m, x2, t, coefficient, 6.0)
        r = reflection_irregular(t, eta1, eta2, x1, x2, m, m.linear_elevation(x1, t))
        weight = np.hanning(t.size) ** 2
        reflected, incident = _reflected(m, x1, t, coefficient, 6.0), m.linear_elevation(x1, t)
        own = math.sqrt(np.sum(weight * (reflected - reflected.mean()) ** 2)
                        / np.sum(weight * (incident - incident.mean()) ** 2))
        assert r["reflection_coefficient"] == pytest.approx(own, abs=0.03 if coefficient == 0 else 0.01)
        assert coefficient == 0 or own == pytest.approx(coefficient, abs=0.02)
        assert abs(r["incident_Hm0_error"]) < 0.01, r
        assert r["resolved_variance_fraction"] > 0.9
        keep = np.isfinite(r["spectrum"]["incident"])
        assert keep.sum() > 5 and np.all(r["spectrum"]["reflected"][keep] >= 0)
    half = resolved_variance_fraction(0.5 * lp, m)
    assert half < resolved_variance_fraction(0.25 * lp, m) - 0.2
    base = {"name": "sea", "discretisation": {"spacing": 0.01}, "time": {"dt": 0.001, "end": 60.0},
            "tank": {"length": 6.0, "height": 1.0}, "water": {"depth": 0.5},
            "wavemaker": {"wave": "irregular", "period": 1.2, "height": 0.05}, "sponges": [{"side": "right", "length": 2.0, "strength": 10.0}]}
    gauges = lambda dx: [{"name": "a", "type": "elevation", "x": 1.0}, {"name": "b", "type": "elevation", "x": 1.0 + dx}]
    assert not any("best pair for the reflection" in w for w in scene_warnings(load_scene({**base, "gauges": gauges(0.25 * lp)})))
    [warning] = [w for w in scene_warnings(load_scene({**base, "gauges": gauges(0.5 * lp)})) if "best pair" in w]
    assert f"separates only {half:.0%}" in warning


def test_a_bodys_transfer_function_in_an_irregular_sea_is_read_from_its_record():
    """A synthetic roll record, 8 deg per m of the incident wave at G a tenth of a second late, reads
    8 deg/m with a coherence of 1 in every bin; potential flow's open-water and tank gains come beside it
    for the box, and its significant roll is that of the same incident wave."""
    from taichi_mps.expectations.hydrostatics import hydrostatics
    from taichi_mps.analysis.bodies import irregular_response
    from taichi_mps.theory.waves import paddle_motion

    scene = load_scene("scenes/box_in_waves.yaml", {"wavemaker.wave": "irregular", "wavemaker.period": 1.0,
                                                    "wavemaker.height": 0.03, "time.end": 40.0})
    spec = scene.bodies[0]
    motion = paddle_motion(scene)
    t = np.arange(0.0, 40.0, 0.01)
    x = spec.gravity_centre[0]
    rec = {"t": t, "theta_deg": 8.0 * motion.linear_elevation(x, t - 0.1), "x": np.full_like(t, x),
           "y": np.full_like(t, 0.9)}
    r = irregular_response(spec, scene, rec, None, 40.0, hydrostatics(spec, scene), spec.body_inertia, curve_points=3)
    roll = r["roll"]
    assert len(r["frequencies"]) >= 8
    assert np.allclose(roll["transfer"], 8.0, rtol=0.03) and min(roll["coherence"]) > 0.99
    assert roll["significant_amplitude"] == pytest.approx(0.5 * 8.0 * r["significant_height_incident"], rel=0.03)
    for key in ("potential_flow", "potential_flow_tank"):
        pf = roll[key]
        assert len(pf["transfer"]) == len(r["frequencies"]) and pf["significant_amplitude"] > 0
        assert len(pf["curve"]["f"]) == 3 and pf["curve"]["transfer"][0] == pytest.approx(pf["transfer"][0])
    short = irregular_response(spec, scene, rec, None, 6.0, hydrostatics(spec, scene), spec.body_inertia)
    assert "note" in short and "roll" not in short
    # held: the loads' transfer functions, against potential flow's exciting loads
    held = load_scene("scenes/box_in_waves.yaml", {"wavemaker.wave": "irregular", "wavemaker.period": 1.0,
                                                   "wavemaker.height": 0.03, "time.end": 40.0, "bodies[0].free": []})
    spec = held.bodies[0]
    eta = motion.linear_elevation(x, t)
    rec.update(Fx=300.0 * eta, Fy=147.0 + 900.0 * eta, M_B=20.0 * eta)
    r = irregular_response(spec, held, rec, None, 40.0, hydrostatics(spec, held), spec.body_inertia, curve_points=0)
    assert "roll" not in r and np.allclose(r["Fy"]["transfer"], 900.0, rtol=0.03)
    assert np.allclose(r["M_B"]["transfer"], 20.0, rtol=0.03) and r["M_B"]["transfer_unit"] == "N m/m per m"
    assert len(r["Fx"]["potential_flow"]["transfer"]) == len(r["frequencies"])


def test_a_coarse_mps_sea_follows_linear_theory_wave_by_wave(tmp_path):
    """A JONSWAP sea (H_m0 = 0.05 m, T_p = 1.2 s, h = 0.3 m, 64 components over 0.5-2 f_p) at dp = 0.02
    (H_m0/dp = 2.5), dt = 4 ms, in a 2.4 m tank with a beach and a sponge: at 0.5 and 0.9 m, over the
    4-4.5 peak periods from the sea's arrival to 8.5 s, the record's correlation with linear theory's
    superposition of the same components is above 0.9 and its H_m0 within 20 % of theory's on the same
    window (measured when written: correlation 0.991 / 0.965, H_m0 -6.1 / +3.2 %; 13.8 s of wall time).
    A paddle whose phases or amplitudes were wrong (a sign, a factor 2) fails one or the other."""
    from taichi_mps.analysis.run import analyze_run
    from taichi_mps.run.simulation import Simulation

    scene = load_scene({"name": "sea", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.004, "end": 8.5},
                        "solver": {"preconditioner": "multigrid"}, "tank": {"length": 2.4, "height": 0.5},
                        "water": {"depth": 0.3},
                        "wavemaker": {"wave": "irregular", "period": 1.2, "height": 0.05, "ramp_periods": 1.0,
                                      "band": [0.5, 2.0], "components": 64},
                        "beach": {"start": 1.8, "slope": 0.5}, "sponges": [{"side": "right", "length": 0.9,
                                                                              "strength": 10.0}],
                        "gauges": [{"name": "g05", "type": "elevation", "x": 0.5},
                                   {"name": "g09", "type": "elevation", "x": 0.9}]})
    sim = Simulation(scene, out_dir=tmp_path / "run", frames=False)
    assert sim.run() == "completed"
    sim.close()
    result = analyze_run(tmp_path / "run", scene)
    for name in ("g05", "g09"):
        g = result["gauges"][name]
        assert g["correlation"] > 0.9 and abs(g["Hm0_error"]) < 0.2, g
    assert (tmp_path / "run" / "spectra.csv").exists() and (tmp_path / "run" / "spectra.png").exists()
    header = (tmp_path / "run" / "spectra.csv").read_text().splitlines()[0]
    assert header == "f,target,g05_measured,g05_theory,g09_measured,g09_theory,incident,reflected"
    r = result["reflection"]          # 4 peak periods of record: the split is rough (test above), so no bound on K_r
    assert r["gauges"] == ["g05", "g09"] and 0 <= r["reflection_coefficient"] < 1 and abs(r["incident_Hm0_error"]) < 0.2
    assert 0 <= r["theory_reflection_coefficient"] < 1
    lines = result.report_lines()                  # what ``taichi-mps analyze`` prints for it
    assert lines[0].startswith("g05: H_m0 = ") and lines[1].startswith("g09: H_m0 = ")
    assert lines[2].startswith(f"reflection coefficient {r['reflection_coefficient']:.3f} (gauges g05, g09, 0.4 m apart")
