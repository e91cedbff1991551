"""The absorbing paddle in the run loop: it restarts from a checkpoint exactly, and its stroke limit and
escape check cover the excursions it may make beyond its target's."""
import numpy as np
import pytest

from taichi_mps import Simulation
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.setup.particles import piston_reach

SCENE = {
    "name": "absorbing",
    "discretisation": {"spacing": 0.025},
    "time": {"dt": 0.002, "end": 0.4},
    "tank": {"length": 1.5, "height": 0.5},
    "water": {"depth": 0.3},
    "wavemaker": {"type": "piston", "period": 0.8, "height": 0.06, "ramp_periods": 0.5, "absorption": True},
    "gauges": [{"name": "g", "type": "elevation", "x": 0.5}],
    "output": {"interval": 0.02, "checkpoint_interval": 0.2},
}


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_an_absorbing_run_resumes_bit_identically(tmp_path):
    scene = load_scene(SCENE)
    whole = Simulation(scene, out_dir=tmp_path / "whole", deterministic=True, frames=False)
    assert whole.run() == "completed"
    expected, x = whole.state(), whole.model.paddle.x
    part = Simulation(scene, out_dir=tmp_path / "part", deterministic=True, frames=False)
    assert part.run(until=0.3) == "completed"
    part.close()
    resumed = Simulation(scene, out_dir=tmp_path / "part", deterministic=True, frames=False, resume=True)
    assert resumed.time == pytest.approx(0.2, abs=1e-12)
    assert resumed.run() == "completed"
    assert resumed.model.paddle.x == x
    for name in ("position", "velocity", "pressure"):
        assert np.array_equal(resumed.state()[name], expected[name]), name


def test_the_bottom_runs_on_under_the_absorbing_paddles_further_retreat():
    rigid = load_scene({**SCENE, "wavemaker": {**SCENE["wavemaker"], "absorption": False}})
    absorbing = load_scene(SCENE)
    assert piston_reach(absorbing) > piston_reach(rigid)
    sim = Simulation(absorbing, frames=False)
    p = sim.model.paddle
    assert p.retreat == p.retreat_limit > 2 * p.motion.retreat
    assert sim.model.guard.left == pytest.approx(-0.5 * 0.025 - p.retreat_limit)


def test_a_paddle_that_only_absorbs_leaves_a_free_rolls_decay_to_be_analysed(tmp_path):
    """scenes/absorbing_free_roll.yaml, coarse and short: the paddle makes no wave (height 0), the run's
    end-of-run analysis reads the roll as a free decay (not a response to waves) against potential flow."""
    scene = load_scene("scenes/absorbing_free_roll.yaml", {"discretisation.spacing": 0.02, "time.dt": 0.002,
                                                           "time.end": 1.2, "output.interval": 0.02})
    sim = Simulation(scene, out_dir=tmp_path / "run", frames=False)
    assert sim.run() == "completed"
    sim.finish()
    box = sim.analysis.bodies["box"]
    assert box.decay is not None and box.waves is None
    assert abs(box.decay["period"] / box.potential_flow["period"] - 1) < 0.1
