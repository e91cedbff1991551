"""A moving tank (tank.motion): the frame, the fluid's load on the tank, and linear sloshing theory."""
import math
from pathlib import Path

import numpy as np
import pytest

from taichi_mps.errors import ConfigError
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.run.simulation import Simulation
from taichi_mps.theory.sloshing import TankMotionHistory, natural_frequencies, quasi_static_roll_moment, roll_response, sway_response
from taichi_mps.analysis.tank import fit_harmonic

ROOT = Path(__file__).resolve().parents[2]
LENGTH, DEPTH = 0.6, 0.2


def _tank(spacing, dt, end, motion, interval=0.01, depth=DEPTH, **output):
    return load_scene({
        "name": "tank", "discretisation": {"spacing": spacing}, "time": {"dt": dt, "end": end},
        "solver": {"preconditioner": "multigrid"},
        "tank": {"length": LENGTH, "height": depth + 0.2, "motion": motion}, "water": {"depth": depth},
        "gauges": [{"name": "eta_left", "type": "elevation", "x": spacing},
                   {"name": "eta_right", "type": "elevation", "x": LENGTH - spacing}],
        "output": {"interval": interval, **output}})


def _run(scene, out_dir=None):
    sim = Simulation(scene, out_dir=out_dir, frames=False)
    assert sim.run() == "completed", sim.diagnosis
    sim.close()
    gauges = sim.histories()
    tank = {k: np.asarray(v, dtype=float) for k, v in sim.tank_history.items()}
    return sim, gauges, tank


def test_linear_theory_has_the_static_limits():
    """A slow sway tilts the surface by a / g and moves the water as a rigid mass (rho L h a); the first
    natural period is the dispersion relation's for a wave of length 2 L."""
    A, T = 0.01, 200.0
    a = A * (2 * math.pi / T) ** 2
    r = sway_response(LENGTH, DEPTH, A, T)
    dynamic = 2 * (r["first_period"] / T) ** 2                      # the sloshing's share, 5e-5 here
    assert r["wall_elevation"] == pytest.approx(a / 9.81 * LENGTH / 2, rel=dynamic)
    assert r["force"] == pytest.approx(1000 * LENGTH * DEPTH * a, rel=dynamic)
    k = math.pi / LENGTH
    assert r["first_period"] == pytest.approx(2 * math.pi / math.sqrt(9.81 * k * math.tanh(k * DEPTH)), rel=1e-12)
    assert natural_frequencies(LENGTH, DEPTH, 3)[0] == pytest.approx(2 * math.pi / r["first_period"], rel=1e-12)
    # past the first resonance the wall's water moves against the tank's displacement
    assert sway_response(LENGTH, DEPTH, A, 0.9 * r["first_period"])["wall_elevation"] < 0
    # a shallower tank turned about its floor's centre: the free surface's L^3/12 against h L (h/2)
    assert quasi_static_roll_moment(1.0, 0.1, 0.0, 0.01) == pytest.approx(1000 * 9.81 * 0.01 * (0.005 + 1 / 12))


def test_the_motion_and_its_derivatives_agree():
    """The ramped motion's closed-form velocity and acceleration against central differences."""
    scene = _tank(0.02, 0.002, 1.0, {"type": "roll", "amplitude": 3.0, "period": 0.8, "ramp_periods": 1.5})
    h = TankMotionHistory(scene)
    for t in (0.0, 0.3, 1.1, 1.2, 2.5):
        e = 1e-6
        f0, f1, f2 = h.motion(t)
        fp, fm = h.motion(t + e)[0], h.motion(t - e)[0] if t > e else h.motion(0.0)[0]
        if t > e:
            assert f1 == pytest.approx((fp - fm) / (2 * e), abs=1e-7)
            assert f2 == pytest.approx((h.motion(t + e)[1] - h.motion(t - e)[1]) / (2 * e), abs=1e-5)
    assert h.motion(0.0) == (0.0, 0.0, 0.0)
    assert h.motion(5.0)[0] == pytest.approx(math.radians(3.0) * math.sin(2 * math.pi * 5.0 / 0.8))
    assert h.origin == (LENGTH / 2, 0.0)


def test_a_swayed_tank_sloshes_as_linear_theory_says(tmp_path):
    """A 10 mm sway at 1.25 times the first natural period, dp = 0.01, 7.5 s: the elevation at both walls
    and the fluid's horizontal force on the tank (from its momentum) against the modal solution (19.4 mm,
    64.2 N/m, twice the rigid water's 30.8 N/m).  The ramp starts the free first mode; it is fitted beside
    the forced one.  Measured over 4-7.5 s: -0.2 / +1.3 % at the right / left wall, +2.3 % in force (a
    12 s run over 5-12 s: -3.4 / -2.4 % and -2.2 %); the wall gauges in antiphase; the vertical force the
    fluid's weight."""
    T, A = 1.24, 0.01
    scene = _tank(0.01, 0.001, 7.5, {"type": "sway", "amplitude": A, "period": T})
    sim, g, tank = _run(scene, tmp_path)
    theory = sway_response(LENGTH, DEPTH, A, T)
    T1 = theory["first_period"]
    window = g["t"] > 4.0
    right, phase_right = fit_harmonic(g["t"][window], g["eta_right"][window], T, [T1])
    left, phase_left = fit_harmonic(g["t"][window], g["eta_left"][window], T, [T1])
    for amplitude in (right, left):
        assert amplitude == pytest.approx(theory["wall_elevation"], rel=0.10)
    assert abs(phase_right) < 0.2 and abs(abs(phase_left) - math.pi) < 0.2
    window = (tank["t"] > 4.0) & np.isfinite(tank["Fx"])
    mid = tank["t"][window] - 0.5 * scene.output.interval            # the rows are interval means
    force, phase = fit_harmonic(mid, tank["Fx"][window], T, [T1])
    assert force == pytest.approx(theory["force"], rel=0.06)
    assert abs(phase) < 0.1
    weight = 1000 * scene.spacing ** 2 * sim.particles.count["fluid"] * 9.81
    assert tank["Fy"][window].mean() == pytest.approx(-weight, rel=1e-3)
    assert np.array_equal(tank["x"], [sim.model.tank_motion.pose(t)[0] for t in tank["t"]])
    # analyze: the same fits from the run directory, against the theory at each gauge
    from taichi_mps.analysis.run import analyze_run

    result = analyze_run(tmp_path, scene)["tank"]
    assert result["load"]["column"] == "Fx" and abs(result["load"]["error"]) < 0.06
    at_gauge = sway_response(LENGTH, DEPTH, A, T, at=LENGTH - scene.spacing)["wall_elevation"]
    assert result["gauges"]["eta_right"]["theory"] == pytest.approx(at_gauge, rel=1e-12)
    assert abs(result["gauges"]["eta_right"]["error"]) < 0.10


@pytest.mark.parametrize("axis", [[0.3, 0.15], [0.1, 0.15]], ids=["centroid", "off_centre"])
def test_a_rolled_tank_sloshes_as_linear_theory_says(axis):
    """0.3 m of water rolled 2 deg with a period of 1.6 s (1.75 times the first sloshing period), dp =
    0.01, 7.5 s, about the water's centroid (0.3, 0.15) m or 0.2 m off the centreline at (0.1, 0.15) m: the
    fluid's moment on the tank about the axis (from its angular momentum) and the wall elevations in the
    tank against linear theory (roll_response: 8.15 N m/m about the centroid, where the weight's arm is
    zero and the frozen surface's inertia is a fifth of the rigid water's, and 12.03 N m/m off the centre,
    where the water rides up and down with the tank; 12.5 mm both).  Measured over 4-7.5 s: 8.10 N m/m
    (-0.7 %), 13.07 / 12.47 mm (+4.2 / -0.6 %) at the left / right wall; off the centre 11.97 N m/m (-0.5 %),
    12.58 / 12.38 mm (+0.3 / -1.3 %); in phase (9 s runs over 6.4-9 s: -2.3 % and -1.7 % in moment).  About
    the centroid with the Euler force left out the moment comes out 40 % high (11.4 N m/m, 9 s) and the
    elevations 10-15 %; the Coriolis force is of second order in the amplitude (without it: 8.01 N m/m)."""
    T, A, depth = 1.6, 2.0, 0.3
    scene = _tank(0.01, 0.001, 7.5, {"type": "roll", "amplitude": A, "period": T, "axis": axis}, depth=depth)
    sim, g, tank = _run(scene)
    theory = roll_response(LENGTH, depth, axis[1], math.radians(A), T, at=LENGTH - scene.spacing, axis_x=axis[0])
    T1 = theory["first_period"]
    window = (tank["t"] > 4.0) & np.isfinite(tank["M"])
    moment, phase = fit_harmonic(tank["t"][window] - 0.5 * scene.output.interval, tank["M"][window], T, [T1])
    assert moment == pytest.approx(theory["moment"], rel=0.06)
    assert abs(phase) < 0.1
    window = g["t"] > 4.0
    for name, sign in (("eta_right", -1), ("eta_left", 1)):
        elevation, phase = fit_harmonic(g["t"][window], g[name][window], T, [T1])
        assert elevation == pytest.approx(abs(theory["wall_elevation"]), rel=0.10)
        assert abs(phase - (math.pi if sign < 0 else 0.0)) % (2 * math.pi) < 0.15 or \
            abs(phase - (math.pi if sign < 0 else 0.0)) % (2 * math.pi) > 2 * math.pi - 0.15
    np.testing.assert_allclose(np.radians(tank["theta_deg"]), [sim.model.tank_motion.pose(t)[1] for t in tank["t"]],
                               rtol=1e-12, atol=0)


def test_the_roll_theory_has_its_static_limit_and_its_inertia_is_the_energy_of_psi():
    """roll_response: a slow roll gives the quasi-static moment and the tilted surface's -(s - L/2) theta
    in the tank; the frozen-surface inertia J (from the walls' integral of Psi Psi_n) equals the water's
    integral of |grad Psi|^2 taken from the series' gradient, which holds only where the series meets the
    walls' conditions; an axis higher up lowers the static moment by rho g L h dz."""
    theta = math.radians(1.0)
    slow = roll_response(LENGTH, DEPTH, 0.05, theta, 400.0)
    static = quasi_static_roll_moment(LENGTH, DEPTH, 0.05, theta)
    assert slow["static_moment"] == pytest.approx(static, rel=1e-12)
    assert slow["moment"] == pytest.approx(static, rel=2e-5)
    assert slow["wall_elevation"] == pytest.approx(-LENGTH / 2 * theta, rel=2e-5)
    assert (quasi_static_roll_moment(LENGTH, DEPTH, 0.0, theta) - static
            == pytest.approx(1000 * 9.81 * theta * LENGTH * DEPTH * 0.05))
    # |grad Psi|^2 over the water, Psi = -(s - L/2)(z - zO) + sum cos(k s)[b (h - zO) C(z) - B S(z)]
    h, zO, L = DEPTH, 0.05, LENGTH
    n = np.arange(1, 400, 2, dtype=float)
    k = n * math.pi / L
    b = -4 * L / (n * math.pi) ** 2
    B = 2 * b / k
    s_nodes, s_weights = np.polynomial.legendre.leggauss(300)
    s, z = 0.5 * L * (s_nodes + 1), 0.5 * h * (s_nodes + 1)
    S, Z = np.meshgrid(s, z, indexing="ij")
    W = np.outer(0.5 * L * s_weights, 0.5 * h * s_weights)
    ch = np.cosh(k * h)
    cos, sin = np.cos(np.multiply.outer(S, k)), np.sin(np.multiply.outer(S, k))
    zc = np.cosh(np.multiply.outer(Z, k)) / ch
    zs = np.sinh(np.multiply.outer(Z, k)) / ch
    sh, chh = np.sinh(np.multiply.outer(h - Z, k)) / ch, np.cosh(np.multiply.outer(h - Z, k)) / ch
    radial = b * (h - zO) * zc - B * sh
    psi_s = -(Z - zO) + np.sum(-k * sin * radial, axis=-1)
    psi_z = -(S - L / 2) + np.sum(cos * k * (b * (h - zO) * zs + B * chh), axis=-1)
    energy = np.sum(W * (psi_s ** 2 + psi_z ** 2))
    assert slow["inertia"] / 1000 == pytest.approx(energy, rel=1e-3)
    # an axis off the centreline: the water's mass times the offset squared more inertia, the rest unchanged
    off = roll_response(LENGTH, DEPTH, 0.05, theta, 1.6, axis_x=0.1)
    centred = roll_response(LENGTH, DEPTH, 0.05, theta, 1.6)
    assert off["inertia"] - centred["inertia"] == pytest.approx(1000 * 0.2 ** 2 * LENGTH * DEPTH, rel=1e-12)
    assert off["wall_elevation"] == centred["wall_elevation"]
    assert off["static_moment"] == centred["static_moment"]
    w = 2 * math.pi / 1.6
    assert off["moment"] - centred["moment"] == pytest.approx(theta * w ** 2 * 1000 * 0.04 * LENGTH * DEPTH, rel=1e-9)


def test_a_resumed_moving_tank_writes_the_same_tank_csv(tmp_path):
    """The loads are interval means from the previous row's momentum, which the checkpoint keeps: a run
    interrupted off an output time and resumed writes tank.csv as the whole run does."""
    motion = {"type": "sway", "amplitude": 0.01, "period": 0.6, "ramp_periods": 1}

    def run(out, end, resume=False):
        scene = _tank(0.02, 0.002, end, motion, checkpoint_interval=0.105)
        sim = Simulation(scene, out_dir=out, deterministic=True, resume=resume, frames=False)
        try:
            assert sim.run() == "completed", sim.diagnosis
        finally:
            sim.close()

    full, part = tmp_path / "full", tmp_path / "part"
    run(full, 0.3)
    run(part, 0.11)
    run(part, 0.3, resume=True)
    text = (full / "tank.csv").read_text()
    assert text == (part / "tank.csv").read_text()
    assert text.splitlines()[0] == "t,x,theta_deg,Fx,Fy,M"


@pytest.mark.parametrize("extra, key", [
    ({"bodies": [{"name": "box", "shape": "box", "size": [0.1, 0.1], "center": [0.3, 0.2], "density": 500}]},
     "bodies"),
    ({"sponges": [{"side": "right", "length": 0.2, "strength": 5.0}]}, "sponges"),
    ({"tank": {"length": 0.6, "height": 0.4, "motion": {"type": "sway", "amplitude": 0.01, "period": 1.0,
                                                         "axis": [0.3, 0.0]}}}, "tank.motion.axis"),
    ({"tank": {"length": 0.6, "height": 0.4, "motion": {"type": "sway", "amplitude": 0.4, "period": 1.0}}},
     "tank.motion.amplitude"),
    ({"tank": {"length": 0.6, "height": 0.4, "motion": {"type": "roll", "amplitude": 45, "period": 1.0}}},
     "tank.motion.amplitude"),
    ({"tank": {"length": 0.6, "height": 0.4, "motion": {"type": "heave", "amplitude": 0.01, "period": 1.0}}},
     "tank.motion.type"),
    ({"tank": {"length": 0.6, "height": 0.4, "motion": {"type": "sway", "amplitude": 0.01, "period": 1.0,
                                                         "cycles": 3}}}, "tank.motion.cycles"),
    ({"tank": {"length": 0.6, "height": 0.4, "motion": {"type": "sway", "amplitude": 0.01, "period": 0.01}}},
     "tank.motion.period"),
])
def test_a_moving_tank_refuses_what_it_cannot_carry(extra, key):
    data = {"name": "t", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.002, "end": 1.0},
            "tank": {"length": 0.6, "height": 0.4, "motion": {"type": "sway", "amplitude": 0.01, "period": 1.0}},
            "water": {"depth": 0.2}, **extra}
    with pytest.raises(ConfigError) as err:
        load_scene(data)
    assert key in [k for k, _, _ in err.value.problems]


def test_check_previews_the_sloshing_and_a_body_in_a_moving_tank_exits_2(tmp_path):
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", "scenes/sloshing_sway.yaml"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    line = next(x for x in r.stdout.splitlines() if "natural periods" in x)
    assert float(line.split("periods")[1].split(",")[0]) == pytest.approx(0.9922, abs=1e-4)
    line = next(x for x in r.stdout.splitlines() if "linear theory: wall elevation" in x)
    assert float(line.split("elevation")[1].split()[0]) == pytest.approx(19.37, abs=0.01)
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", "scenes/sloshing_sway.yaml", "--set",
                        "sponges=[{side: right, length: 0.1, strength: 5}]"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "sponges" in r.stderr and "moving tank" in r.stderr


def test_a_tank_forced_at_a_natural_period_is_warned_of():
    from taichi_mps.scene_checks.warnings import scene_warnings

    T1 = float(2 * math.pi / natural_frequencies(LENGTH, DEPTH, 1)[0])
    resonant = _tank(0.02, 0.002, 1.0, {"type": "sway", "amplitude": 0.005, "period": 1.02 * T1})
    assert any("first natural sloshing period" in w for w in scene_warnings(resonant))
    away = _tank(0.02, 0.002, 1.0, {"type": "sway", "amplitude": 0.005, "period": 1.25 * T1})
    assert not any("natural sloshing period" in w for w in scene_warnings(away))


def test_frames_of_a_moving_tank_say_its_pose():
    from taichi_mps.viz.render import tank_caption

    roll = _tank(0.02, 0.002, 1.0, {"type": "roll", "amplitude": 3.0, "period": 1.0, "ramp_periods": 0})
    assert tank_caption(roll, 0.25) == "tank roll  +3.00 deg (drawn in the tank's frame)"
    sway = _tank(0.02, 0.002, 1.0, {"type": "sway", "amplitude": 0.01, "period": 1.0, "ramp_periods": 0})
    assert tank_caption(sway, 0.75) == "tank sway  -10.00 mm (drawn in the tank's frame)"


def test_the_water_sloshes_freely_at_the_first_natural_period_once_the_motion_stops(tmp_path):
    """``cycles: 3``: three periods of sway (10 mm, T = 1.24 s, ramped up and down over one), then the tank
    at rest to 8 s, dp = 0.01.  The walls' free sloshing after the stop (analyze) has the first natural
    period of linear theory, 0.992 s; measured (to 9 s) 0.9965 and 1.001 s (+0.4 / +0.9 %), damping
    ratios 0.017 and 0.011.  The motion is at rest from the stop on, and continuous through the ramp down."""
    from taichi_mps.analysis.run import analyze_run

    scene = _tank(0.01, 0.001, 8.0, {"type": "sway", "amplitude": 0.01, "period": 1.24, "ramp_periods": 1,
                                     "cycles": 3})
    sim, g, tank = _run(scene, tmp_path)
    h = sim.model.tank_motion
    assert h.stop_time == pytest.approx(3.72)
    assert h.motion(3.72 + 1e-9) == (0.0, 0.0, 0.0) and max(abs(v) for v in h.motion(3.72 - 1e-9)) < 1e-6
    free = analyze_run(tmp_path, scene)["tank"]["free"]
    assert free["theory_period"] == pytest.approx(0.9922, abs=1e-4)
    for name in ("eta_left", "eta_right"):
        entry = free["gauges"][name]
        assert abs(entry["period_error"]) < 0.02
        assert 0 < entry["damping_ratio"] < 0.05
    stopped = tank["t"] > 3.72
    assert np.all(tank["x"][stopped] == 0.0)
