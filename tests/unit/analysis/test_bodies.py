"""Roll analyses on synthetic records with known answers, and the potential-flow numbers of docs/validation/references.md#potential-flow."""
import math

import numpy as np
import pytest

from taichi_mps.theory.potential_flow import FloatingBox
from taichi_mps.analysis.signals import decay_analysis, translation_decay_analysis
from taichi_mps.analysis.bodies import forced_motion_coefficients, potential_flow_decay, potential_flow_roll_amplitude, response_in_waves


def test_decay_analysis_recovers_period_and_damping_of_a_damped_cosine():
    zeta, period = 0.03, 1.03
    wd = 2 * math.pi / period
    wn = wd / math.sqrt(1 - zeta ** 2)
    t = np.arange(0, 6, 0.01)
    theta = 15 * np.exp(-zeta * wn * t) * np.cos(wd * t)
    r = decay_analysis(t, theta)
    assert r["period"] == pytest.approx(period, rel=0.01)
    assert np.allclose(r["damping_ratios"], zeta, rtol=0.05)
    assert r["amplitude_ratio_per_cycle"] == pytest.approx(math.exp(-zeta * wn * period), rel=0.01)
    assert r["extrema_deg"][0] == 15


def test_a_decay_about_a_heel_is_measured_about_that_heel():
    """A body whose G is off its centreline settles to a heel, here -8 deg, released from +15: about
    upright the record never swings to the positive side after its start, and the amplitudes taken
    about 0 are wrong (the ratio off by 10 %); about the heel the period and the ratio come back."""
    zeta, period = 0.03, 1.03
    wd = 2 * math.pi / period
    wn = wd / math.sqrt(1 - zeta ** 2)
    t = np.arange(0, 6, 0.01)
    theta = -8 + 23 * np.exp(-zeta * wn * t) * np.cos(wd * t)
    ratio = math.exp(-zeta * wn * period)
    upright = decay_analysis(t, theta)
    assert abs(upright["amplitude_ratio_per_cycle"] / ratio - 1) > 0.05
    # the model's heel 0.5 deg off the one the record settles to: refined from the extrema
    r = decay_analysis(t, theta, equilibrium_deg=-7.5)
    assert r["equilibrium_deg"] == pytest.approx(-8.0, abs=0.02) and r["equilibrium_given_deg"] == -7.5
    assert r["period"] == pytest.approx(period, rel=0.01)
    assert r["amplitude_ratio_per_cycle"] == pytest.approx(ratio, rel=0.01)
    assert r["extrema_deg"][0] == 15


@pytest.mark.parametrize("start", [1, -1])
def test_heave_decay_needs_no_reference_level(start):
    """A heave record about a level 3 mm off the one expected, heavily damped as a box's heave is, with a
    little noise: the period, the amplitude ratio and the level come back from the turning points'
    swings, released above (+1) or below (-1) the level.  The body first falls a little (in MPS the
    pressure starts at zero), so released below the level its first turning point is that dip."""
    zeta, period = 0.15, 0.8
    wd = 2 * math.pi / period
    wn = wd / math.sqrt(1 - zeta ** 2)
    t = np.arange(0, 4, 0.005)
    t_dip = 0.035 if start < 0 else 0.0            # released below: it falls for 35 ms, then oscillates
    s = np.maximum(t - t_dip, 0.0)
    y = 0.903 + start * 0.02 * np.exp(-zeta * wn * s) * np.cos(wd * s) + 2e-4 * np.sin(37 * t)
    y[t < t_dip] += 1e-3 * ((t_dip - t[t < t_dip]) / t_dip) ** 2
    r = translation_decay_analysis(t, y, 0.002, start=start)
    assert r["period"] == pytest.approx(period, rel=0.015)
    assert r["amplitude_ratio_per_cycle"] == pytest.approx(math.exp(-zeta * wn * period), abs=0.03)
    assert r["equilibrium"] == pytest.approx(0.903, abs=5e-4)
    if start < 0:
        assert r["extrema_t"][0] > 0 and r["extrema"][0] < y[0]
    else:
        assert r["extrema_t"][0] == 0


def test_heave_natural_period_of_the_paper_box_satisfies_its_own_equation():
    """omega^2 (m + a22(omega)) = rho g B at the returned frequency, and the damping ratio from b22."""
    box = FloatingBox(0.3, 0.05, 0.9, gravity=9.81)
    m, c33 = 15.0, 1000 * 9.81 * 0.3
    d = potential_flow_decay(box, c33, m, dof="heave")
    c = box.coefficients(d["omega"])
    assert d["omega"] ** 2 * (m + c.added_mass[1, 1]) == pytest.approx(c33, rel=1e-6)
    assert d["radiation_damping_ratio"] == pytest.approx(
        c.damping[1, 1] / (2 * math.sqrt(c33 * (m + c.added_mass[1, 1]))), rel=1e-12)
    assert 0.75 < d["period"] < 0.85 and d["radiation_amplitude_ratio_per_cycle"] < 0.35   # a wide box: heavily damped
    assert "a44" not in d


def test_forced_motion_coefficients_recover_added_inertia_and_damping():
    omega, amp, a44, b44, c44 = 6.0, math.radians(5), 0.1324, 0.1409, 18.394
    t = np.arange(0, 5, 0.002)
    th = amp * np.sin(omega * t + 0.3)
    thd = amp * omega * np.cos(omega * t + 0.3)
    thdd = -amp * omega ** 2 * np.sin(omega * t + 0.3)
    rng = np.random.default_rng(1)
    moment = -(a44 * thdd + b44 * thd + c44 * th) + 0.05 * rng.standard_normal(t.size)
    r = forced_motion_coefficients(t, th, moment, omega, c44, t0=1.0)
    assert r["amplitude"] == pytest.approx(amp, rel=1e-6)
    assert r["added_inertia"] == pytest.approx(a44, rel=0.01)
    assert r["damping"] == pytest.approx(b44, rel=0.03)


def test_response_in_waves_amplitude_phase_and_rao():
    omega, k, a = 7.854, 6.29, 0.0145
    t = np.arange(0, 10, 0.01)
    eta = a * np.cos(omega * t)
    theta = 3.7 * np.cos(omega * t - 0.25 * 2 * math.pi)
    r = response_in_waves(t, theta, omega, k, a, t0=2.0, reference=eta)
    assert r["amplitude_deg"] == pytest.approx(3.7, rel=1e-3)
    assert r["phase_periods"] == pytest.approx(-0.25, abs=1e-3)
    assert r["rao"] == pytest.approx(math.radians(3.7) / (k * a), rel=1e-3)


@pytest.mark.parametrize("t0, t1", [(4.1, 10.0), (3.3, 6.5)])
@pytest.mark.parametrize("zeta", [0.0, 0.08])
def test_free_transient_is_separated_from_the_steady_roll(t0, t1, zeta):
    """A steady 3.7 deg at T = 0.8 s plus a free roll of 2.5 deg at T_d = 1.03 s (decaying at zeta) and
    noise: the plain harmonic fit is off by up to 14 % over these windows (under two beats of 3.6 s); the
    two-part fit gets the steady amplitude within 1 %, the free period within 1 % and zeta within 0.01,
    from a natural-period guess 3 % off."""
    from taichi_mps.analysis.bodies import free_transient_model, response_with_free_transient

    omega = 2 * math.pi / 0.8
    t = np.arange(0, 10, 0.01)
    T_d = 1.03
    omega_n = 2 * math.pi / T_d / math.sqrt(1 - zeta ** 2)
    steady = 3.7 * np.cos(omega * t - 1.6)
    theta = (steady + 2.5 * np.exp(-zeta * omega_n * (t - 3.0)) * np.sin(2 * math.pi / T_d * (t - 3.0) + 0.4)
             + 0.05 * np.random.default_rng(3).standard_normal(t.size))
    eta = 0.0145 * np.cos(omega * t)
    r = response_with_free_transient(t, theta, omega, 1.0, t0, t1, reference=eta)
    assert r["amplitude_deg"] == pytest.approx(3.7, rel=0.01)
    assert r["phase_periods"] == pytest.approx(-1.6 / (2 * math.pi), abs=0.005)
    assert r["transient_period"] == pytest.approx(T_d, rel=0.01)
    assert r["transient_damping_ratio"] == pytest.approx(zeta, abs=0.01)
    assert r["rms_residual"] < 0.06 < r["rms_residual_plain"]
    assert r["beats_in_window"] == pytest.approx((t1 - t0) * (1 / T_d - 1 / 0.8) * -1, rel=0.02)
    sel = (t >= t0) & (t <= t1)
    part, model = free_transient_model(r, t[sel])
    assert np.sqrt(np.mean((part - steady[sel]) ** 2)) < 0.05
    assert np.sqrt(np.mean((model - theta[sel]) ** 2)) < 0.06
    plain = response_in_waves(t, theta, omega, 1.0, 1.0, t0, t1)
    assert abs(plain["amplitude_deg"] / 3.7 - 1) > 0.01          # the case the two-part fit is for


def test_free_transient_refuses_a_window_too_short_to_tell_the_two_apart():
    """Over 1.5 s, with the wave period and the guess both 1 s, no period of 0.8-1.25 times the guess is
    half a beat (1/3 Hz) away from the wave's; under 1.25 natural periods the window is refused first."""
    from taichi_mps.analysis.bodies import response_with_free_transient

    t = np.arange(0, 1.51, 0.01)
    with pytest.raises(ValueError, match="separable"):
        response_with_free_transient(t, np.sin(2 * np.pi * t), 2 * np.pi, 1.0, max_damping_ratio=0.1)
    with pytest.raises(ValueError, match="not well within"):
        response_with_free_transient(t[:30], np.sin(2 * np.pi * t[:30]), 2 * np.pi, 1.0, max_damping_ratio=0.1)


def test_reference_potential_flow_numbers():
    """docs/validation/references.md#potential-flow: natural period 1.03 s, radiation-only ratio 0.857 per cycle, 3.7 deg and M_B about
    1.45 N m at T = 0.8 s, from our own potential-flow solution of the paper's box (depth 0.9 m)."""
    box = FloatingBox(0.3, 0.05, 0.9, gravity=9.81)
    d = potential_flow_decay(box, 18.394, 0.36)
    assert d["period"] == pytest.approx(1.03, abs=0.005)
    # 0.857 in docs/validation/references.md comes from the table's b44, which sits 5-12 % below the 2-D radiated energy
    # flux (test_potential_flow); the 2-D damping decays a little faster
    assert d["radiation_amplitude_ratio_per_cycle"] == pytest.approx(0.847, abs=0.003)
    amp = potential_flow_roll_amplitude(box, 2 * math.pi / 0.8, 0.36, 18.394, 0.0145)
    assert math.degrees(amp) == pytest.approx(3.7, abs=0.05)
    assert 0.36 * (2 * math.pi / 0.8) ** 2 * amp == pytest.approx(1.45, abs=0.02)


def test_analyze_bodies_reports_each_free_dof_in_waves_against_its_theory(tmp_path):
    """A synthetic record of a box free in heave and roll in the paper's waves: the fitted amplitudes come
    back, and the theory names the same degrees of freedom."""
    import csv

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.analysis.bodies import analyze_bodies
    from taichi_mps.theory.waves import PistonMotion

    scene = load_scene("scenes/box_in_waves.yaml", {"bodies[0].free": ["heave", "roll"],
                                                    "bodies[0].center": [1.05, 0.9]})
    w = scene.wavemaker
    piston = PistonMotion(w.period, w.height, scene.water.depth, w.ramp_periods, scene.physics.gravity)
    t = np.arange(0, 10, 0.01)
    eta = np.array([piston.linear_elevation(1.05, s) for s in t])
    heave = 0.9 + 1.2 * np.interp(t - 0.1, t, eta)                  # 1.2 a, a tenth of a second late
    roll = 3.0 * np.sin(piston.omega * t)
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for k in range(t.size):
            out.writerow([t[k], "box", 1.05, heave[k], roll[k], 0, 0, 0, 0, 0, 0.5 * roll[k]])
    entry = analyze_bodies(tmp_path, scene)["box"]
    h = entry["waves_translation"]["heave"]
    assert h["rao"] == pytest.approx(1.2, rel=0.01)
    assert h["phase_periods"] == pytest.approx(-0.1 / w.period, abs=0.01)
    assert entry["waves"]["amplitude_deg"] == pytest.approx(3.0, rel=0.01)
    assert entry["waves"]["free_transient"]["amplitude_deg"] == pytest.approx(3.0, rel=0.01)
    assert entry["waves"]["free_transient"]["transient_amplitude_deg"] < 0.05
    pf = entry["potential_flow"]
    assert pf["free"] == ["heave", "roll"] and pf["heave_amplitude"] > 0 and pf["amplitude_deg"] > 0
    assert "surge_amplitude" not in pf


def test_analyze_says_when_a_record_ends_before_the_wave_has_reached_the_gauges_and_the_body(tmp_path, capsys):
    """A 2-s record of the box in waves (the wave reaches the box at about 3.4 s): every gauge, the
    reflection and the body say why there is nothing to report, and analyze still exits 0."""
    import csv
    import json

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.cli import main
    from taichi_mps.scene_checks.problems import load_scene

    scene = load_scene("scenes/box_in_waves.yaml")
    (tmp_path / "summary.json").write_text(json.dumps({"parameters": scene.model_dump(mode="json")}))
    t = np.arange(0, 2.0, 0.01)
    names = [g.name for g in scene.gauges]
    with open(tmp_path / "gauges.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["t", *names])
        for s in t:
            out.writerow([s, *[0.9 + 1e-3 * math.sin(7 * s)] * len(names)])
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for s in t:
            out.writerow([s, "box", 1.05, 0.9, 0.1 * math.sin(7 * s), 0, 0, 0, 0, 0, 0])
    assert main(["analyze", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert all(f"{g}: no whole wave" in text for g in names)
    assert "box: no steady response" in text and "no reflection coefficient" in text
    assert "nan" not in text


def test_a_body_released_at_its_floating_draft_reports_no_heave_decay(tmp_path):
    """Heave and roll free, released heeled at its floating draft: its heave (at twice the roll's
    frequency, from the heel) is not a free heave decay, so only the draft it floats at is reported."""
    import csv

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.analysis.bodies import analyze_bodies

    scene = load_scene("scenes/roll_decay.yaml", {"bodies[0].free": ["heave", "roll"]})
    t = np.arange(0, 3, 0.01)
    roll = 15 * np.exp(-0.3 * t) * np.cos(2 * math.pi * t / 1.03)
    heave = 0.4 + 1e-3 * np.exp(-0.6 * t) * np.cos(4 * math.pi * t / 1.03) - 2e-4
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for k in range(t.size):
            out.writerow([t[k], "box", 1.05, heave[k], roll[k], 0, 0, 0, 0, 0, 0])
    entry = analyze_bodies(tmp_path, scene)["box"]
    h = entry["heave_decay"]
    assert h["released_at_equilibrium"] and not math.isfinite(h["period"])
    assert h["equilibrium_draft_measured"] == pytest.approx(0.05 + 2e-4, abs=1e-4)
    assert entry["decay"]["period"] == pytest.approx(1.03, rel=0.01)


def test_analyze_gives_a_circle_heaving_in_waves_its_boundary_element_theory(tmp_path):
    """``scenes/cylinder_in_waves.yaml`` with a synthetic heave of 1.2 wave amplitudes: the fit comes back,
    and both theories (open water and this tank, by the boundary elements) report the heave and, in the
    tank, the gauges' wave heights."""
    import csv

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.analysis.bodies import analyze_bodies
    from taichi_mps.theory.waves import PistonMotion

    scene = load_scene("scenes/cylinder_in_waves.yaml")
    w = scene.wavemaker
    piston = PistonMotion(w.period, w.height, scene.water.depth, w.ramp_periods, scene.physics.gravity)
    t = np.arange(0, 10, 0.01)
    eta = np.array([piston.linear_elevation(1.0, s) for s in t])
    heave = 0.4 + 1.2 * eta
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for k in range(t.size):
            out.writerow([t[k], "cylinder", 1.0, heave[k], 0, 0, 0, 0, 0, 0, 0])
    entry = analyze_bodies(tmp_path, scene)["cylinder"]
    assert entry["waves_translation"]["heave"]["rao"] == pytest.approx(1.2, rel=0.01)
    assert entry["potential_flow"]["heave_amplitude"] == pytest.approx(0.0112, abs=2e-4)
    tank = entry["potential_flow_tank"]
    assert tank["heave_amplitude"] == pytest.approx(0.0123, abs=2e-4)
    assert set(tank["gauge_heights"]) == {"g050", "g160"}


@pytest.mark.parametrize("body", [
    {"shape": "circle", "radius": 0.1, "center": [1.0, 0.4]},
    {"shape": "polygon", "vertices": [[-0.15, 0.0], [0.0, -0.1], [0.15, 0.0], [0.0, 0.05]], "center": [1.0, 0.4]},
    {"size": [0.3, 0.1], "center": [1.0, 0.4]},
])
def test_the_measured_wave_rao_takes_the_nearest_gauge_upstream_of_any_section(body):
    """analyze's roll RAO on the measured wave: the gauge nearest the paddle side of the outline's
    leftmost point (0.9 m for the circle, 0.85 m for the others), for circles and polygons as for boxes."""
    from taichi_mps.analysis.run import _bodies_against_measured_waves
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.theory.waves import paddle_motion

    scene = load_scene({"name": "rao", "discretisation": {"spacing": 0.01}, "time": {"dt": 0.001, "end": 10.0},
                        "tank": {"length": 3.0, "height": 0.8}, "water": {"depth": 0.4},
                        "wavemaker": {"type": "piston", "period": 1.0, "height": 0.04},
                        "sponges": [{"side": "right", "length": 1.0, "strength": 10.0}],
                        "bodies": [{"name": "hull", "density": 500.0, "free": ["roll"], **body}]})
    heights = {"g050": 0.030, "g088": 0.035, "g160": 0.020}
    result = {"gauges": {name: {"x": float(name[1:]) / 100, "waves": 5, "height": 0.0, "window": [1.0, 10.0]}
                         for name in heights},
              "bodies": {"hull": {"waves": {"amplitude_deg": 2.0}, "potential_flow": {"amplitude_deg": 2.5}}}}
    piston = paddle_motion(scene)
    t = np.arange(0.0, 10.0, 0.01)
    series = {name: 0.5 * h * np.sin(piston.omega * t) for name, h in heights.items()}
    # a slow group velocity: the body's reflection is back at the gauges after 8 s
    _bodies_against_measured_waves(result, scene, piston, 0.1, t, series)
    waves = result["bodies"]["hull"]["waves"]
    left = scene.bodies[0].x_range[0]
    expected = "g088" if left > 0.88 else "g050"
    assert left == pytest.approx(0.9 if body.get("shape") == "circle" else 0.85)
    assert waves["incident_gauge"] == expected
    height = heights[expected]
    assert waves["incident_height_measured"] == pytest.approx(height, rel=0.01)
    assert waves["rao_measured_wave"] == pytest.approx(math.radians(2.0) / (piston.k * 0.5 * height), rel=0.01)
    assert result["bodies"]["hull"]["potential_flow"]["amplitude_deg_at_measured_wave"] == pytest.approx(
        2.5 * height / 0.04, rel=0.01)
    # the wave's real group velocity: the reflection is back before the wave is established there
    for entry in result["bodies"]["hull"]["waves"], result["bodies"]["hull"]["potential_flow"]:
        for k in ("incident_gauge", "incident_height_measured", "rao_measured_wave", "amplitude_deg_at_measured_wave"):
            entry.pop(k, None)
    _bodies_against_measured_waves(result, scene, piston, 0.8, t, series)
    waves = result["bodies"]["hull"]["waves"]
    assert "rao_measured_wave" not in waves and "reflection is back there" in waves["incident_note"]


def test_no_free_roll_is_fitted_where_the_natural_period_does_not_fit_the_window(tmp_path):
    """A cylinder with G 0.5 mm below its centre rolls with a natural period of several seconds: the
    two-part fit has no cycle of it to see in the window, so analyze says so instead of fitting one
    (with G at the centre, GM came out 2.8e-17 m and the fit printed a free roll of 1.6e5 deg)."""
    import csv

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.analysis.bodies import analyze_bodies, response_with_free_transient

    scene = load_scene("scenes/cylinder_in_waves.yaml", {"bodies[0].free": ["heave", "roll"],
                                                         "bodies[0].center_of_gravity": [1.0, 0.3995]})
    t = np.arange(0, 10, 0.01)
    roll = 0.5 * np.sin(2 * math.pi / scene.wavemaker.period * t)
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for k in range(t.size):
            out.writerow([t[k], "cylinder", 1.0, 0.4, roll[k], 0, 0, 0, 0, 0, 0.01 * roll[k]])
    waves = analyze_bodies(tmp_path, scene)["cylinder"]["waves"]
    assert waves["amplitude_deg"] == pytest.approx(0.5, rel=0.01)
    assert "free_transient" not in waves and "natural roll period" in waves["free_transient_note"]
    with pytest.raises(ValueError, match="not well within"):
        response_with_free_transient(t, roll, 2 * math.pi / scene.wavemaker.period, 8.0, 4.0, 10.0)
    with pytest.raises(ValueError, match="not well within"):
        response_with_free_transient(t, roll, 2 * math.pi / scene.wavemaker.period, math.inf, 4.0, 10.0)


def test_a_drifting_surge_is_fitted_with_its_drift():
    """Free surge has no restoring force, so the waves' mean drift force moves the body along: 20 mm at
    T = 1.4 s plus 3 mm/s over 2.3 periods.  The harmonic alone takes part of the drift for the
    oscillation (its amplitude off by over 5 %); with the drift fitted beside it, amplitude, phase and
    drift come back within 0.5 %."""
    omega = 2 * math.pi / 1.4
    t = np.arange(0, 12, 0.01)
    eta = 0.02 * np.cos(omega * t)
    y = 2.0 + 0.02 * np.cos(omega * t - 1.0) + 0.003 * (t - 6.0)
    t0, t1 = 6.0, 6.0 + 2.3 * 1.4
    plain = response_in_waves(t, y, omega, 1.0, 0.02, t0, t1, eta)
    assert abs(plain["amplitude_deg"] / 0.02 - 1) > 0.03
    r = response_in_waves(t, y, omega, 1.0, 0.02, t0, t1, eta, drift=True)
    assert r["amplitude_deg"] == pytest.approx(0.02, rel=0.005)
    assert r["phase_periods"] == pytest.approx(-1.0 / (2 * math.pi), abs=0.002)
    assert r["drift_per_s"] == pytest.approx(0.003, rel=0.005)
    assert r["mean_deg"] == pytest.approx(2.0 + 0.003 * (r["window_middle"] - 6.0), abs=1e-5)


def test_a_body_that_heaves_but_never_rolls_gets_a_motion_plot_not_a_roll_plot(tmp_path):
    """A cylinder free in heave alone, in waves: ``motion_<body>.png`` with its heave (a flat roll plot
    says nothing; one left from an earlier analysis is removed), and the heave's amplitude read back."""
    import csv

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.analysis.bodies import analyze_bodies

    scene = load_scene("scenes/cylinder_in_waves.yaml")
    omega = 2 * math.pi / scene.wavemaker.period
    t = np.arange(0, 10, 0.01)
    heave = 0.4 - 0.0167 + 0.012 * np.sin(omega * t)
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for k in range(t.size):
            out.writerow([t[k], "cylinder", 1.0, heave[k], 0, 0, 0, 0, 0, 221.9, 0])
    (tmp_path / "roll_cylinder.png").write_bytes(b"stale")
    entry = analyze_bodies(tmp_path, scene)["cylinder"]
    assert entry["waves_translation"]["heave"]["amplitude"] == pytest.approx(0.012, rel=0.01)
    assert "drift_per_s" not in entry["waves_translation"]["heave"]
    assert (tmp_path / "motion_cylinder.png").stat().st_size > 10_000
    assert not (tmp_path / "roll_cylinder.png").exists()


def test_no_roll_decay_is_read_from_a_body_in_water_given_as_blocks(tmp_path):
    """A box struck by a dam break rolls back and forth as the flow pushes it; that is not a free decay
    (a dam-break run of this box gave a "damped period" of 0.92 s), so analyze says why it gives none."""
    import csv

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.analysis.bodies import analyze_bodies

    scene = load_scene({"name": "dam_box", "discretisation": {"spacing": 0.01}, "time": {"dt": 5e-4, "end": 1.5},
                        "tank": {"length": 1.6, "height": 0.8},
                        "water": {"blocks": [{"x": [0.0, 0.4], "y": [0.0, 0.4]}, {"x": [0.4, 1.6], "y": [0.0, 0.1]}]},
                        "bodies": [{"name": "box", "size": [0.16, 0.06], "center": [1.0, 0.1], "density": 500.0,
                                    "free": ["surge", "heave", "roll"]}]})
    t = np.arange(0, 1.5, 0.01)
    roll = 30 * np.exp(-t) * np.sin(2 * math.pi * t / 0.9)
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for k in range(t.size):
            out.writerow([t[k], "box", 1.0 + 0.3 * t[k], 0.1, roll[k], 0.3, 0, 0, 0, 47.1, 0])
    entry = analyze_bodies(tmp_path, scene)["box"]
    assert "decay" not in entry and "water is given as blocks" in entry["roll_note"]


def test_a_forced_roll_in_waves_is_not_read_as_still_water_coefficients(tmp_path):
    """A roll forced in the box-in-waves tank: the moment holds the waves' exciting moment too, so the
    coefficients come with a note and no potential-flow comparison; `check` warns beforehand."""
    import csv

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.scene_checks.warnings import scene_warnings
    from taichi_mps.analysis.bodies import analyze_bodies

    forced = {"bodies[0].free": [], "bodies[0].motion": {"dof": "roll", "amplitude": 5.0, "period": 0.8}}
    scene = load_scene("scenes/box_in_waves.yaml", forced)
    assert any(w.startswith("bodies[0].motion: a prescribed roll in waves") for w in scene_warnings(scene))
    t = np.arange(0, 6, 0.01)
    roll = 5 * np.sin(2 * math.pi * t / 0.8)
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for k in range(t.size):
            out.writerow([t[k], "box", 1.05, 0.9, roll[k], 0, 0, 0, 0, 147.0, -0.3 * roll[k]])
    f = analyze_bodies(tmp_path, scene)["box"]["forced"]
    assert "exciting force" in f["note"] and "potential_flow" not in f
    still = load_scene("scenes/roll_decay.yaml", forced)
    assert not any("prescribed" in w for w in scene_warnings(still))
    assert "potential_flow" in analyze_bodies(tmp_path, still)["box"]["forced"]


def _drifting_box_run(tmp_path, speed, start=2.0):
    """A synthetic run of the paper's box free in surge, heave and roll, drifting down the tank at
    ``speed`` from ``start``: it heaves with the linear incident wave at its own position and rolls 5 deg
    at the frequency it meets the crests; the gauges read the linear wave.  Returns (scene, omega_e)."""
    import csv

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.theory.waves import PistonMotion

    scene = load_scene("scenes/box_in_waves.yaml", {"bodies[0].free": ["surge", "heave", "roll"],
                                                    "bodies[0].center": [1.05, 0.9]})
    w = scene.wavemaker
    piston = PistonMotion(w.period, w.height, scene.water.depth, w.ramp_periods, scene.physics.gravity)
    omega_e = piston.omega - piston.k * speed
    t = np.arange(0, 10, 0.01)
    x = 1.05 + speed * np.clip(t - start, 0.0, None)
    eta = np.array([piston.linear_elevation(xs, s) for xs, s in zip(x, t)])
    heave = 0.9 + eta
    roll = 5.0 * np.sin(omega_e * t + 0.7)
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for k in range(t.size):
            out.writerow([t[k], "box", x[k], heave[k], roll[k], 0, 0, 0, 0, 0, 0.2 * roll[k]])
    with open(tmp_path / "gauges.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["t"] + [g.name for g in scene.gauges])
        for s in t:
            out.writerow([s] + [piston.linear_elevation(g.x, s) for g in scene.gauges])
    return scene, omega_e


def test_a_drifting_body_is_fitted_at_the_frequency_it_meets_the_waves(tmp_path):
    """A light body in steep waves drifts (dp = 0.02, density 150, H = 0.08 m: 222 mm/s, and its heave,
    +-10 mm to the eye, was fitted at the wave period as +-2.3 mm).  Drifting at U it meets the crests at
    omega - k U: at 0.2 m/s the heave with the wave at its own position and the roll come back within
    1 % at that frequency, the heave in phase with that wave, and the tank theory (the body at its
    distance from the paddle) is not given."""
    from taichi_mps.analysis.bodies import analyze_bodies

    scene, omega_e = _drifting_box_run(tmp_path, 0.2)
    entry = analyze_bodies(tmp_path, scene)["box"]
    met = entry["encounter"]
    assert met["drift_speed"] == pytest.approx(0.2, rel=0.01)
    assert met["omega"] == pytest.approx(omega_e, rel=0.005)
    heave = entry["waves_translation"]["heave"]
    assert heave["rao"] == pytest.approx(1.0, rel=0.01)
    assert abs(heave["phase_periods"]) < 0.01
    assert entry["waves"]["amplitude_deg"] == pytest.approx(5.0, rel=0.01)
    assert "potential_flow" in entry and "potential_flow_tank" not in entry
    assert (tmp_path / "motion_box.png").stat().st_size > 10_000


def test_a_body_at_rest_on_average_keeps_the_wave_frequency(tmp_path):
    """A drift of 2 mm/s (the two-body scene's) slips the phase by under a tenth of a cycle over the
    window: no encounter frequency, the tank theory given."""
    from taichi_mps.analysis.bodies import analyze_bodies

    scene, _ = _drifting_box_run(tmp_path, 0.002)
    entry = analyze_bodies(tmp_path, scene)["box"]
    assert "encounter" not in entry and "potential_flow_tank" in entry
    assert entry["waves_translation"]["heave"]["rao"] == pytest.approx(1.0, rel=0.01)


def test_gauges_a_drifting_body_passed_over_are_flagged_and_left_out_of_the_reflection(tmp_path):
    """The box drifting at 0.2 m/s from 1.05 m crosses the gauges at 2.0 and 2.25 m: each is flagged with
    the times the body lay over it, the reflection pair (those two) is not formed, and the upstream gauge
    at 0.6 m stays open (the one the incident height is sought at).  Held in place, the same box flags none."""
    from taichi_mps.analysis.run import analyze_run

    scene, _ = _drifting_box_run(tmp_path, 0.2)
    result = analyze_run(tmp_path, scene)
    g = result["gauges"]
    assert "covered_by" not in g["g060"]
    first, last = g["g200"]["covered_by"]["box"]
    assert first == pytest.approx(2.0 + (2.0 - 0.15 - 1.05) / 0.2, abs=0.15)
    assert last == pytest.approx(2.0 + (2.0 + 0.15 - 1.05) / 0.2, abs=0.15)
    assert "box" in g["g225"]["covered_by"]
    assert result["reflection"]["gauges"] == []
    # the gauge the incident height would come from (in this tank the box's reflection is back there
    # before the wave is established, so it gives none and says so)
    assert "from g060:" in result["bodies"]["box"]["waves"]["incident_note"]

    still, _ = _drifting_box_run(tmp_path, 0.0)
    result = analyze_run(tmp_path, still)
    assert not any("covered_by" in v for v in result["gauges"].values())
    assert result["reflection"]["gauges"] == ["g200", "g225"]


def test_the_steady_window_ends_where_a_drifting_body_reaches_the_beach(tmp_path):
    """Drifting at 0.5 m/s from 2 s, the box's right side reaches the beach's toe at 4.0 m at 7.6 s: over
    the slope the depth changes and the waves shoal, so the window ends there (a run of the density-150
    box over 25 s drifted onto the beach and into the sponge)."""
    from taichi_mps.analysis.bodies import analyze_bodies

    scene, _ = _drifting_box_run(tmp_path, 0.5)
    entry = analyze_bodies(tmp_path, scene)["box"]
    assert entry["waves"]["window"][1] == pytest.approx(2.0 + (4.0 - 0.15 - 1.05) / 0.5, abs=0.02)
    assert "beach's toe" in entry["window_end_note"]
    assert entry["waves"]["amplitude_deg"] == pytest.approx(5.0, rel=0.01)
    assert entry["encounter"]["drift_speed"] == pytest.approx(0.5, rel=0.01)
    stays = analyze_bodies(tmp_path, _drifting_box_run(tmp_path, 0.2)[0])["box"]
    assert "window_end_note" not in stays and stays["waves"]["window"][1] == pytest.approx(9.99)


def test_a_body_struck_by_a_bore_gets_its_extremes_and_a_motion_plot(tmp_path):
    """Water given as blocks (a dam break onto a bed carrying a box; run at dp = 0.01 it was thrown
    519 mm along, 207 mm up and to +58 deg): no decay or wave analysis applies, so analyze gives each
    free motion's extremes (surge and heave from the start, the roll angle itself), with their times, and
    plots the track."""
    import csv

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.analysis.bodies import analyze_bodies

    scene = load_scene({"name": "dam_body", "discretisation": {"spacing": 0.01},
                        "time": {"dt": 0.001, "end": 3.0}, "tank": {"length": 1.6, "height": 1.2},
                        "water": {"blocks": [{"x": [0.0, 0.3], "y": [0.0, 0.4]}, {"x": [0.3, 1.6], "y": [0.0, 0.1]}]},
                        "bodies": [{"name": "box", "size": [0.2, 0.06], "center": [1.0, 0.1], "density": 500.0,
                                    "free": ["surge", "heave", "roll"]}]})
    t = np.arange(0, 3, 0.01)
    x = 1.0 + 0.5 * np.tanh(np.clip(t - 0.5, 0, None) * 4)
    y = 0.1 + 0.2 * np.exp(-((t - 1.05) / 0.3) ** 2)
    roll = 5.0 + 58.0 * np.exp(-((t - 1.06) / 0.2) ** 2) - 27.0 * np.exp(-((t - 0.62) / 0.1) ** 2)
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for k in range(t.size):
            out.writerow([t[k], "box", x[k], y[k], roll[k], 0, 0, 0, 0, 0, 0])
    entry = analyze_bodies(tmp_path, scene)["box"]
    e = entry["extremes"]
    assert e["surge"]["max"] == pytest.approx(0.5, abs=1e-3) and e["surge"]["min"] == pytest.approx(0.0, abs=1e-9)
    assert e["heave"]["max"] == pytest.approx(0.2, abs=2e-3) and e["heave"]["t_max"] == pytest.approx(1.05, abs=0.01)
    assert e["roll"]["max"] == pytest.approx(63.0, abs=0.5) and e["roll"]["t_min"] == pytest.approx(0.62, abs=0.01)
    assert e["roll"]["min"] == pytest.approx(-22.0, abs=0.5)
    assert "roll_note" in entry
    assert (tmp_path / "motion_box.png").stat().st_size > 10_000


def test_a_body_held_in_waves_gets_its_wave_loads_against_the_exciting_loads(tmp_path):
    """The paper's box held in its waves (``free: []``): Fx, Fy and M_B fitted at the wave frequency over
    the window (amplitudes and means back within 0.5 %, phase against the incident wave at G), potential
    flow's exciting loads beside them in open water and in the tank, and ``loads_box.png`` instead of a
    flat roll plot (one left from an earlier analysis is removed).  (A run at dp = 0.02, T = 1.2 s, H = 0.06 m gave Fx / Fy / M_B 12.5 /
    36.8 / 1.00 against the tank theory's 11.6 / 38.1 / 0.922, phases within 0.01 T.)"""
    import csv

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.analysis.bodies import analyze_bodies
    from taichi_mps.expectations.bodies import body_theory
    from taichi_mps.theory.waves import paddle_motion

    scene = load_scene("scenes/box_in_waves.yaml", {"bodies[0].free": []})
    piston = paddle_motion(scene)
    t = np.arange(0, 10, 0.01)
    fx = 3.0 * np.sin(piston.omega * t + 0.3)
    fy = 147.0 + 20.0 * np.sin(piston.omega * t - 1.1)
    mb = 0.5 + 1.2 * np.cos(piston.omega * t)
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for k in range(t.size):
            out.writerow([t[k], "box", 1.05, 0.9, 0.0, 0, 0, 0, fx[k], fy[k], mb[k]])
    (tmp_path / "roll_box.png").write_bytes(b"stale")
    entry = analyze_bodies(tmp_path, scene)["box"]
    loads = entry["wave_loads"]
    assert loads["Fx"]["amplitude"] == pytest.approx(3.0, rel=0.005)
    assert loads["Fy"]["amplitude"] == pytest.approx(20.0, rel=0.005) and loads["Fy"]["mean"] == pytest.approx(147.0, rel=1e-3)
    assert loads["M_B"]["amplitude"] == pytest.approx(1.2, rel=0.005) and loads["M_B"]["mean"] == pytest.approx(0.5, abs=0.01)
    box = body_theory(scene.bodies[0], scene)
    a = 0.5 * scene.wavemaker.height
    assert entry["potential_flow"]["exciting"]["M_B"]["amplitude"] == pytest.approx(
        abs(box.coefficients(piston.omega).exciting[2]) * a, rel=1e-9)
    assert set(entry["potential_flow_tank"]["exciting"]) == {"Fx", "Fy", "M_B"}
    assert (tmp_path / "loads_box.png").stat().st_size > 10_000
    assert not (tmp_path / "roll_box.png").exists()


def test_a_body_held_in_a_solitary_wave_gets_its_peak_loads(tmp_path):
    """A box held at 2.0 m as a solitary wave passes (a run at dp = 0.01 rose 13.6 N/m in Fx and 58.4 N/m
    in Fy from 61.2): each load's largest rise and fall from its level before the wave, and when."""
    import csv

    from taichi_mps.io.columns import BODY_COLUMNS
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.analysis.bodies import analyze_bodies

    scene = load_scene("scenes/solitary_runup.yaml", {"bodies": [{"name": "box", "size": [0.2, 0.06],
                                                                  "center": [2.0, 0.2], "density": 500.0}]})
    t = np.arange(0, 3.5, 0.01)
    bump = np.exp(-((t - 2.6) / 0.2) ** 2)
    fx = 13.0 * np.exp(-((t - 2.5) / 0.15) ** 2) - 10.0 * np.exp(-((t - 3.0) / 0.15) ** 2)
    fy = np.where(t > 0.05, 61.0 + 58.0 * bump, 0.0)                # the first output row carries no load
    with open(tmp_path / "bodies.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(BODY_COLUMNS)
        for k in range(t.size):
            out.writerow([t[k], "box", 2.0, 0.2, 0.0, 0, 0, 0, fx[k], fy[k], 0.0])
    peaks = analyze_bodies(tmp_path, scene)["box"]["peak_loads"]
    assert peaks["Fy"]["level"] == pytest.approx(61.0, abs=0.01)
    # bodies.csv holds each load as its mean over the output interval: read back at the rows' times, a
    # peak moves by up to one interval and loses a little of its top
    assert peaks["Fy"]["rise"] == pytest.approx(58.0, rel=0.005) and peaks["Fy"]["t_rise"] == pytest.approx(2.6, abs=0.011)
    assert peaks["Fy"]["fall"] == pytest.approx(0.0, abs=0.01)            # not the empty first row
    assert peaks["Fx"]["rise"] == pytest.approx(13.0, rel=0.005) and peaks["Fx"]["t_rise"] == pytest.approx(2.5, abs=0.011)
    assert peaks["Fx"]["fall"] == pytest.approx(-10.0, rel=0.005) and peaks["Fx"]["t_fall"] == pytest.approx(3.0, abs=0.011)
    assert "wave_loads" not in analyze_bodies(tmp_path, scene)["box"]
