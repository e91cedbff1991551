"""The adaptive, Courant-limited time step (``time.adaptive``; issue 7)."""
import math

import numpy as np
import pytest

from taichi_mps.errors import ConfigError
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.run.simulation import Schedule, Simulation

DAM_BREAK = {"name": "db", "discretisation": {"spacing": 0.01}, "time": {"dt": 0.0005, "end": 0.3},
             "tank": {"length": 0.4, "height": 0.6}, "water": {"blocks": [{"x": [0.0, 0.1], "y": [0.0, 0.2]}]},
             "gauges": [{"name": "front", "type": "front"}], "output": {"interval": 0.01}}


def _dam_break(**time):
    data = {**DAM_BREAK, "time": {**DAM_BREAK["time"], **time}}
    return load_scene(data)


def test_schedule_counts_steps_with_a_fixed_step_and_hits_interval_times_with_an_adaptive_one():
    fixed = Schedule(0.01, 0.0004, adaptive=False)
    assert fixed.every == 25 and fixed.due(50, 0.02) and not fixed.due(51, 0.0204)
    adaptive = Schedule(0.01, 0.002, adaptive=True, now=0.0)
    assert adaptive.next_time == pytest.approx(0.01)
    assert not adaptive.due(3, 0.0099)
    assert adaptive.due(4, 0.01 - 1e-15)                     # a landing within round-off counts
    assert adaptive.next_time == pytest.approx(0.02)
    assert Schedule(0.01, 0.002, adaptive=True, now=0.0342).next_time == pytest.approx(0.04)
    every_step = Schedule(None, 0.002, adaptive=True)
    assert every_step.due(1, 0.001) and math.isinf(every_step.next_time)


@pytest.fixture(scope="module")
def fixed_and_adaptive():
    fixed = Simulation(_dam_break(dt=0.001))
    assert fixed.run() == "completed"
    adaptive = Simulation(_dam_break(dt=0.004, adaptive=True, courant=0.2))
    seen, courant = [], []
    adaptive.add_callback(lambda s: seen.append(s.time), interval=0.05)
    adaptive.add_callback(lambda s: courant.append(s.model.last_courant))
    assert adaptive.run() == "completed"
    return fixed, adaptive, seen, np.array(courant)


def test_adaptive_step_obeys_its_courant_number_and_lands_on_every_output(fixed_and_adaptive):
    fixed, adaptive, seen, courant = fixed_and_adaptive
    dts = np.array(adaptive._dt_taken)
    assert dts.max() == pytest.approx(0.004, rel=1e-12)      # time.dt is the largest step, taken at rest
    assert dts.max() > 4 * dts.min()                         # it did adapt: large at rest, small at the front
    t = adaptive.histories()["t"]
    np.testing.assert_allclose(t, 0.01 * np.arange(len(t)), rtol=0, atol=1e-12)
    assert adaptive.time == pytest.approx(0.3, abs=1e-12)
    np.testing.assert_allclose(seen, [0.05 * k for k in range(1, 7)], rtol=0, atol=1e-12)
    # the Courant number after each step is the target times the growth of the fastest speed in one step;
    # only the impact on the far wall (t ~ 0.22 s) pushes it past 1.5 x the target
    assert len(courant) == adaptive.steps
    assert np.median(courant) == pytest.approx(0.2, rel=0.05)
    assert courant.max() < 0.3
    summary = adaptive.summary()["adaptive_dt"]
    assert summary["courant"] == 0.2 and summary["min"] == pytest.approx(dts.min())


def test_adaptive_step_gives_the_fixed_step_dam_break(fixed_and_adaptive):
    """Before the impact (t <= 0.2 s) the front agrees within one spacing with a fixed step of the same
    Courant number at the front (1 ms: about 0.2 at 2 m/s).  The comparison has to be at equal steps: at
    this spacing the front is not converged in dt (x = 0.364 / 0.341 / 0.319 m at t = 0.2 s with
    dt = 1 / 0.5 / 0.25 ms; the collision model removes approach velocity once a step)."""
    fixed, adaptive, _, _ = fixed_and_adaptive
    f, a = fixed.histories(), adaptive.histories()
    n = int(round(0.2 / 0.01)) + 1
    np.testing.assert_allclose(a["t"][:n], f["t"][:n], atol=1e-9)
    assert np.abs(a["front"][:n] - f["front"][:n]).max() <= 0.01
    assert a["front"][-1] > 0.4 - 0.01                        # it reached the far wall
    assert np.all(np.diff(a["front"]) > -0.01)


def test_adaptive_step_below_dt_min_stops_as_diverged():
    sim = Simulation(_dam_break(dt=0.004, adaptive=True, courant=0.01, dt_min=0.002))
    assert sim.run() == "diverged"
    assert "time.dt_min" in sim.diagnosis and "adaptive step" in sim.diagnosis


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_adaptive_resume_is_bit_identical(tmp_path):
    scene = load_scene({**DAM_BREAK, "time": {"dt": 0.004, "end": 0.2, "adaptive": True},
                        "output": {"interval": 0.01, "checkpoint_interval": 0.05}})
    whole = Simulation(scene, out_dir=tmp_path / "whole", deterministic=True, frames=False)
    assert whole.run() == "completed"
    expected, expected_dt = whole.state(), list(whole._dt_taken)      # fields die with the next ti.init
    assert whole.summary()["steps_run"] == whole.steps == len(expected_dt)
    part = Simulation(scene, out_dir=tmp_path / "part", deterministic=True, frames=False)
    assert part.run(until=0.12) == "completed"
    part.close()
    resumed = Simulation(scene, out_dir=tmp_path / "part", deterministic=True, frames=False, resume=True)
    assert resumed.time == pytest.approx(0.1, abs=1e-12)          # the last checkpoint
    assert resumed.run() == "completed"
    for name in ("position", "velocity", "pressure"):
        assert np.array_equal(resumed.state()[name], expected[name]), name
    assert resumed._dt_taken == expected_dt
    # the resumed process's wall time and step count cover the steps after the checkpoint only
    after_checkpoint = int(np.sum(np.cumsum(expected_dt) > 0.1 + 1e-9))
    assert resumed.summary()["steps_run"] == after_checkpoint < resumed.steps


@pytest.mark.parametrize("key, value", [("time.courant", 0.8), ("time.courant", 0.0), ("time.dt_min", 0.01)])
def test_bad_adaptive_settings_name_the_key(key, value):
    with pytest.raises(ConfigError) as err:
        load_scene({**DAM_BREAK, "time": {**DAM_BREAK["time"], "adaptive": True, key.split(".")[1]: value}})
    assert key in str(err.value)


def test_cli_run_with_an_adaptive_step_writes_its_steps(tmp_path):
    import csv
    import json
    import subprocess
    import sys

    import yaml

    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump({**DAM_BREAK, "time": {"dt": 0.004, "end": 0.1, "adaptive": True}}))
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", str(path)], capture_output=True, text=True)
    assert r.returncode == 0 and "adaptive step" in r.stdout and "Courant 0.2" in r.stdout
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "run", str(path), "--out", str(out), "--quiet",
                        "--no-frames"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    steps = summary["adaptive_dt"]
    assert steps["max"] == pytest.approx(0.004) and 0 < steps["min"] < steps["mean"] < steps["max"]
    assert summary["t_end"] == pytest.approx(0.1, abs=1e-12)
    rows = list(csv.DictReader(open(out / "diagnostics.csv")))
    assert len(rows) == 11
    limits = [float(row["dt"]) for row in rows]
    assert all(0 < v <= 0.004 for v in limits) and min(limits) < 0.004      # the Courant limit took over
    assert (out / "diagnostics.png").is_file()


def test_switching_the_step_between_runs_keeps_outputs_on_the_interval():
    sim = Simulation(_dam_break(dt=0.001))
    sim.run(until=0.05)
    sim.set_parameter("time.dt", 0.004)
    sim.set_parameter("time.adaptive", True)
    sim.run(until=0.12)
    assert max(sim._dt_taken[50:]) > 0.001                   # it took longer steps than the fixed 1 ms
    sim.set_parameter("time.adaptive", False)
    sim.set_parameter("time.dt", 0.001)
    sim.run(until=0.15)
    t = sim.histories()["t"]
    np.testing.assert_allclose(t, 0.01 * np.arange(16), rtol=0, atol=1e-9)


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_adaptive_step_carries_a_light_free_body_through_a_dam_break():
    """A density-500 box free in surge, heave and roll, hit by a dam break (the added-mass stabiliser
    with a step that changes every step): it completes, and through 0.3 s the box's centre stays within
    one spacing of the fixed 1 ms run's (measured: 2 mm in x, 2.4 mm in y at 0.3 s)."""
    def scene(**time):
        return load_scene({"name": "fb", "discretisation": {"spacing": 0.01}, "time": {"end": 0.3, **time},
                           "tank": {"length": 0.8, "height": 0.5},
                           "water": {"blocks": [{"x": [0.0, 0.2], "y": [0.0, 0.3]}, {"x": [0.2, 0.8], "y": [0.0, 0.1]}]},
                           "bodies": [{"name": "b", "size": [0.1, 0.05], "center": [0.5, 0.1], "density": 500,
                                       "free": ["surge", "heave", "roll"]}]})
    fixed = Simulation(scene(dt=0.001))
    assert fixed.run() == "completed"
    f = fixed.body_histories()["b"]
    adaptive = Simulation(scene(dt=0.004, adaptive=True))
    assert adaptive.run() == "completed", adaptive.diagnosis
    a = adaptive.body_histories()["b"]
    assert min(adaptive._dt_taken) < 0.001 < max(adaptive._dt_taken)
    np.testing.assert_allclose(a["t"], f["t"], atol=1e-9)
    assert np.abs(a["x"] - f["x"]).max() < 0.01 and np.abs(a["y"] - f["y"]).max() < 0.01
