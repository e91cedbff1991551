"""The numerical wave tank at coarse resolution: piston, sponge, beach, waves against linear theory.

Condition (not the paper's): T = 1.0 s, h = 0.3 m (kh = 1.37, intermediate depth), H = 0.04 m,
dp = 0.01 (H/dp = 4), tank 1.6 m with a 0.4 slope from 1.1 m and a 0.4 m sponge, 5 s (3.5 s until
2026-12-23: that record's one or two waves after the ramp read the period 2-3 % short under
``free_surface: half_row``, 0.979 s at 0.5 m; 5 s holds two at both gauges).
Tolerances: the period within 2 % (one to two zero-up-crossing intervals sampled at 0.01 s); the
height within 15 % (the surface is read from particle centres, about dp/4 = 2.5 mm on crest and
trough each at this spacing: 12.5 % of H).  Measured when written (Jacobi PCG): T = 1.003 / 1.006 s,
H = 0.0383 / 0.0403 m, phase -0.000 / -0.013 T against linear theory at 0.5 / 0.8 m, reflection 0.070;
with the multigrid preconditioner used here since: T = 0.998 / 1.002 s, H = 0.0381 / 0.0399 m; after
the sponge fix (the carried velocity damped, not gravity's increment): T = 0.989 / 0.990 s,
H = 0.0369 / 0.0399 m, phase +0.003 / -0.011 T, reflection 0.069.  With ``free_surface: half_row``
and the 5-s record: T = 1.005 / 1.000 s, H = 0.0385 / 0.0403 m, phase +0.010 / -0.004 T, reflection 0.045.
Since 2026-12-24 with dt = 2 ms (half the steps, for the suite's ten minutes; the long-wave Courant
number 0.34): T = 1.007 / 0.999 s, H = 0.0394 / 0.0411 m, phase +0.008 / +0.004 T, reflection 0.018.
"""
import numpy as np
import pytest

from taichi_mps.analysis.waves import wave_statistics
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.geometry.lattice import FLUID, PISTON
from taichi_mps.run.simulation import Simulation

SCENE = {"name": "coarse_tank", "discretisation": {"spacing": 0.01}, "time": {"dt": 0.002, "end": 5.0},
         "solver": {"preconditioner": "multigrid"},
         "tank": {"length": 1.6, "height": 0.45}, "water": {"depth": 0.3},
         "wavemaker": {"period": 1.0, "height": 0.04, "ramp_periods": 1},
         "beach": {"start": 1.1, "slope": 0.4}, "sponges": [{"side": "right", "length": 0.4, "strength": 10}],
         "gauges": [{"name": "g05", "type": "elevation", "x": 0.5}, {"name": "g08", "type": "elevation", "x": 0.8}]}


@pytest.fixture(scope="module")
def tank_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("tank") / "run"
    sim = Simulation(load_scene(SCENE), out_dir=out, frames=False)
    n_fluid = sim.particles.count["fluid"]
    status = sim.run()
    sim.close()
    sim.run_dir = out
    return sim, status, n_fluid


def test_analyze_writes_wave_quality_against_theory(tank_run):
    import json
    import subprocess
    import sys

    sim, status, _ = tank_run
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "analyze", str(sim.run_dir), "--start", "1.5"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    result = json.loads((sim.run_dir / "analysis.json").read_text())
    for name in ("g05", "g08"):
        g = result["gauges"][name]
        assert abs(g["period_error"]) < 0.02 and abs(g["height_error"]) < 0.15
        assert abs(g["phase_lag_periods"]) < 0.1           # within 10 % of a period of linear theory
    assert "reflection_coefficient" in result["reflection"]
    assert (sim.run_dir / "gauges_theory.png").exists()


def test_waves_have_the_target_period_and_height(tank_run):
    sim, status, n_fluid = tank_run
    assert status == "completed"
    h = sim.histories()
    for name in ("g05", "g08"):
        s = wave_statistics(h["t"], h[name], t0=1.5)
        assert s["waves"] >= 1
        assert s["period"] == pytest.approx(1.0, rel=0.02)
        assert s["height"] == pytest.approx(0.04, rel=0.15)


def test_paddle_follows_its_prescribed_motion(tank_run):
    sim, status, _ = tank_run
    m = sim.model
    piston = sim.particles.boundary == PISTON
    x = m.fields.position.to_numpy()[piston, 0] - sim.particles.position[piston, 0]
    u = m.fields.velocity.to_numpy()[piston, 0]
    assert np.allclose(x, m.piston.displacement(m.time), atol=1e-12)
    assert np.allclose(u, m.piston.velocity(m.time), atol=1e-12)
    kh = m.piston.kh
    assert m.piston.stroke == pytest.approx(0.04 * (np.sinh(2 * kh) + 2 * kh) / (2 * (np.cosh(2 * kh) - 1)), rel=1e-12)


def test_no_fluid_lost_and_none_below_the_beach(tank_run):
    sim, _, n_fluid = tank_run
    st = sim.state()
    fl = st["kind"] == FLUID
    assert fl.sum() == n_fluid
    p = st["position"][fl]
    beach = SCENE["beach"]
    assert np.all(p[:, 1] > beach["slope"] * (p[:, 0] - beach["start"]) - 0.5 * SCENE["discretisation"]["spacing"])


def test_sponge_damps_velocity_at_its_rate():
    """One explicit stage in a sponge: u* = u / (1 + dt phi) + dt a, phi = strength |x - x0| / length:
    the carried velocity is damped, gravity's increment is not."""
    from taichi_mps.run.simulation import init_taichi
    from taichi_mps.setup.particles import build_particles
    from taichi_mps.mps.model import MPSModel

    scene = load_scene({"name": "s", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.001, "end": 1},
                        "tank": {"length": 1.0, "height": 0.5}, "water": {"depth": 0.3}, "physics": {"viscosity": 0.0},
                        "sponges": [{"side": "right", "length": 0.4, "strength": 20.0}]})
    init_taichi("cpu")
    ps = build_particles(scene)
    m = MPSModel(scene, ps)
    fl = ps.kind == FLUID
    v = np.zeros_like(ps.position)
    v[fl, 0] = 1.0
    m.fields.velocity.from_numpy(v)
    m.sponges.update_rates()
    m.explicit.forces()
    m.explicit.advance_by(scene.time.dt)
    got = m.fields.velocity.to_numpy()[fl, 0]
    x = ps.position[fl, 0]
    phi = 20.0 * np.clip(x - 0.6, 0, None) / 0.4
    assert np.allclose(got, 1.0 / (1.0 + 0.001 * phi), rtol=1e-12)
    assert np.allclose(m.fields.velocity.to_numpy()[fl, 1], -9.81 * 0.001, rtol=1e-12)
    # energy removed per unit time where phi = 20/s: 1 - 1/(1+0.02)^2 = 3.9 % per step of 1 ms
    assert got[np.argmax(x)] < 0.985


def test_still_water_in_sponges_stays_in_hydrostatic_balance(tmp_path):
    """Still water with strong sponges at both ends (20 1/s over 0.5 m, dt = 2 ms: dt phi up to 0.04).

    A sponge that damped gravity's increment with the velocity (``(u + dt a) / (1 + dt phi)``) made the
    water inside it up to 4 % lighter while the pressure correction still took all of gravity away:
    measured when found, the level in the sponge stood 3.3-3.9 mm (0.2 dp) above the middle's over
    0.5-1.0 s and the kinetic energy was 7e-3 J/m at 1 s; with the carried velocity damped alone,
    0.1-0.7 mm and 2.9e-4 J/m.  Bound: 1 mm (a twentieth of a spacing, against gauges read from
    particle centres) and 2e-3 J/m."""
    scene = load_scene({"name": "still_sponge", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.002, "end": 1.0},
                        "tank": {"length": 1.6, "height": 0.6}, "water": {"depth": 0.4},
                        "sponges": [{"side": "left", "length": 0.5, "strength": 20.0},
                                    {"side": "right", "length": 0.5, "strength": 20.0}],
                        "gauges": [{"name": "in_sponge", "type": "elevation", "x": 0.15},
                                   {"name": "middle", "type": "elevation", "x": 0.8}],
                        "solver": {"preconditioner": "multigrid"}, "output": {"interval": 0.02}})
    sim = Simulation(scene, out_dir=tmp_path / "run", frames=False)
    assert sim.run() == "completed"
    sim.close()
    g = np.genfromtxt(tmp_path / "run" / "gauges.csv", delimiter=",", names=True)
    d = np.genfromtxt(tmp_path / "run" / "diagnostics.csv", delimiter=",", names=True)
    late = g["t"] > 0.5
    assert abs(g["in_sponge"][late].mean() - g["middle"][late].mean()) < 1e-3
    assert d["kinetic_energy"][-1] < 2e-3


def test_a_flap_hinged_above_the_bottom_makes_the_target_wave(tmp_path):
    """The same tank with a flap hinged 0.1 m above the bottom (stroke 74.7 mm at the still water level,
    Biesel's flap ratio), at dp = 0.0125 to save time: period within 2 %, height within 15 % at both
    gauges (measured when written, over 3.5 s: H = 0.0373 / 0.0397 m, T = 0.992 / 0.995 s, phase +0.005 /
    -0.014 T; at dp = 0.01 0.0373 / 0.0418 m, 0.982 / 0.993 s; bottom-hinged at 0.01: 0.0377 / 0.0389 m,
    0.997 / 0.996 s; with ``free_surface: half_row`` over the 5 s of the tank above: 0.0390 / 0.0393 m,
    0.992 / 0.996 s, phase +0.012 / -0.001 T, where 3.5 s read 0.971 / 0.980 s; with dt = 2.5 ms instead of
    1.25 ms, half the steps, since 2026-12-24: 0.0383 / 0.0408 m, 0.993 / 0.997 s, phase +0.017 / +0.013 T).
    The paddle turns rigidly about its hinge and the wall below stays put."""
    import copy

    from taichi_mps.analysis.run import analyze_run
    from taichi_mps.geometry.lattice import TANK

    scene_data = copy.deepcopy(SCENE)
    scene_data["wavemaker"].update(type="flap", hinge_height=0.1)
    scene_data["discretisation"]["spacing"] = 0.0125
    scene_data["time"]["dt"] = 0.0025
    scene = load_scene(scene_data)
    sim = Simulation(scene, out_dir=tmp_path / "run", frames=False)
    rest = sim.state()["position"]
    boundary = sim.particles.boundary
    assert sim.run() == "completed"
    sim.close()
    moved = sim.state()["position"]
    paddle = boundary == PISTON
    assert paddle.any() and rest[paddle, 1].min() > 0.1
    below = (boundary == TANK) & (rest[:, 0] < 0) & (rest[:, 1] > 0)
    assert below.any() and np.array_equal(moved[below], rest[below])
    r0, r1 = rest[paddle] - [0.0, 0.1], moved[paddle] - [0.0, 0.1]
    assert np.allclose(np.linalg.norm(r1, axis=1), np.linalg.norm(r0, axis=1), atol=1e-12)
    angle = sim.model.piston.angle(sim.model.time)
    turned = np.column_stack([np.cos(angle) * r0[:, 0] + np.sin(angle) * r0[:, 1],
                              -np.sin(angle) * r0[:, 0] + np.cos(angle) * r0[:, 1]])
    assert np.allclose(turned, r1, atol=1e-12)
    result = analyze_run(tmp_path / "run", scene, start=1.5)
    for name in ("g05", "g08"):
        g = result["gauges"][name]
        assert abs(g["period_error"]) < 0.02 and abs(g["height_error"]) < 0.15
        assert abs(g["phase_lag_periods"]) < 0.1



def test_a_solitary_wave_from_gorings_piston_keeps_its_height_and_speed(tmp_path):
    """One solitary wave, H = 0.03 m in h = 0.1 m, from Goring's piston at dp = 0.01 (H/dp = 3): at 0.8
    and 1.6 m the crest within 15 % of H and 0.12 s of Boussinesq's arrival, and the celerity between
    them within 8 % of sqrt(g (h + H)) = 1.129 m/s (measured when written: +9.4 / -5.9 %, +40 / +73 ms,
    -4.5 %).  The wave's speed over the linear sqrt(g h) is 14 % here, so a wave travelling at the
    linear speed, a linear piston's stroke or a wave that lost its form fails it."""
    from taichi_mps.analysis.run import analyze_run

    scene = load_scene({"name": "solitary", "discretisation": {"spacing": 0.01}, "time": {"dt": 0.001, "end": 2.4},
                        "solver": {"preconditioner": "multigrid"}, "tank": {"length": 3.0, "height": 0.4},
                        "water": {"depth": 0.1}, "wavemaker": {"wave": "solitary", "height": 0.03},
                        "gauges": [{"name": "g080", "type": "elevation", "x": 0.8},
                                   {"name": "g160", "type": "elevation", "x": 1.6}]})
    sim = Simulation(scene, out_dir=tmp_path / "run", frames=False)
    assert sim.run() == "completed"
    sim.close()
    assert sim.model.piston.displacement(sim.model.time) == sim.model.piston.stroke
    result = analyze_run(tmp_path / "run", scene)
    for name in ("g080", "g160"):
        g = result["gauges"][name]
        assert abs(g["height_error"]) < 0.15 and abs(g["arrival_error"]) < 0.12 and "reflection_note" not in g, g
    assert abs(result["celerity"]["error"]) < 0.08, result["celerity"]
    assert (tmp_path / "run" / "gauges_theory.png").exists()
