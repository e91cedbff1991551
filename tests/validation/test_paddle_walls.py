"""Fluid against the wave-maker's walls: the wall collisions at the piston's bottom corner and the escape
check in the paddle's own frame (docs/journal/floating-bodies.md: the piston-corner leak)."""
import numpy as np
import pytest

from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.geometry.lattice import FLUID, PISTON
from taichi_mps.run.simulation import Simulation

from test_wave_tank import SCENE

# The piston's bottom corner at a spacing and step (dt/dp = 0.2 s/m) where, before the wall collisions,
# the fluid particle in the corner walked into the wall layers: 0.17 dp from a boundary particle at 0.96 s
# (the paper's case at dp = 0.004 with dt = 0.0008 s leaked through the piston at 1.59 s, and at
# dp = 0.006, dt = 0.0006 s at 9.34 s).
CORNER = {"name": "piston_corner", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.004, "end": 2.0},
          "tank": {"length": 2.25, "height": 1.26}, "water": {"depth": 0.9},
          "wavemaker": {"period": 0.8, "height": 0.0435, "ramp_periods": 1},
          "sponges": [{"side": "right", "length": 1.08, "strength": 10}], "output": {"interval": 0.05}}


def _closest_approach_at_the_piston(wall_collision_distance, end=2.0):
    """(The smallest distance, in spacings, from a fluid particle within four spacings of the piston to
    any boundary particle, sampled every 0.02 s of a run to ``end``; the run's status; its diagnosis)."""
    data = {**CORNER, "discretisation": {**CORNER["discretisation"],
                                         "wall_collision_distance": wall_collision_distance},
            "time": {**CORNER["time"], "end": end}}
    sim = Simulation(load_scene(data))
    kind = sim.particles.kind
    fluid, boundary = np.flatnonzero(kind == FLUID), np.flatnonzero(kind != FLUID)
    piston = sim.particles.boundary == PISTON
    dp = CORNER["discretisation"]["spacing"]
    closest = []

    def measure(s):
        p = s.model.fields.position.to_numpy()
        face = p[piston, 0].max()
        near = fluid[p[fluid, 0] < face + 4 * dp]
        walls = boundary[p[boundary, 0] < face + 5 * dp]
        d = np.linalg.norm(p[near, None, :] - p[None, walls, :], axis=2)
        closest.append(d.min() / dp)

    sim.add_callback(measure, interval=0.02)
    status = sim.run()
    return min(closest), status, sim.diagnosis


def test_fluid_stays_out_of_the_piston_bottom_corner():
    """The wall collisions (``discretisation.wall_collision_distance`` 0.9) hold every fluid particle
    at the piston outside 0.85 spacings of the boundary particles (measured 0.879), so this test can fail.
    With them off the corner particle is pushed into the wall layers: to 0.170 spacings by 0.96 s
    (measured before the PPE's row product was split into two sums), or, since that change rounds
    differently, through the piston's layer: the corner particle (#0) at 0.045 spacings, and the escape
    check stopped the run at 0.98 s as that particle leaving the tank; 2026-12-24, under ``free_surface:
    half_row``, it comes within 0.5 spacings at 0.90 s and to 0.143 at 0.98 s, so that run stops at 1.2 s."""
    closest, status, _ = _closest_approach_at_the_piston(0.9)
    assert status == "completed" and closest > 0.85
    closest, status, diagnosis = _closest_approach_at_the_piston(0.0, end=1.2)
    if status == "diverged":
        assert "left the tank" in diagnosis
    else:
        assert status == "completed" and closest < 0.5


@pytest.mark.parametrize("paddle", [{"type": "piston"}, {"type": "flap", "hinge_height": 0.1}])
def test_fluid_behind_the_paddles_wall_layer_stops_the_run_at_once(paddle):
    """A fluid particle put a tenth of a spacing behind the paddle's wall layer, at the paddle's furthest
    advance (t = 1.25 T), is caught at once, where the paddle is then: the fixed bound at the furthest
    retreat alone caught the dp = 0.006 run's leak 0.3 s after it entered."""
    from taichi_mps.geometry.lattice import WALL
    from taichi_mps.errors import DivergenceError

    data = {**SCENE, "discretisation": {"spacing": 0.02}, "time": {"dt": 0.004, "end": 2.0},
            "wavemaker": {**SCENE["wavemaker"], **paddle}}
    sim = Simulation(load_scene(data))
    assert sim.run(until=1.25) == "completed"
    model = sim.model
    dp = 0.02
    pos = model.fields.position.to_numpy()
    layer = np.flatnonzero((sim.particles.boundary == PISTON) & (sim.particles.kind == WALL))
    anchor = layer[np.argmin(np.abs(pos[layer, 1] - 0.15))]
    angle = model.piston.angle(model.time) if paddle["type"] == "flap" else 0.0
    normal = np.array([np.cos(angle), -np.sin(angle)])
    fluid = np.flatnonzero(sim.particles.kind == FLUID)
    intruder = fluid[np.argmin(np.linalg.norm(pos[fluid] - pos[anchor], axis=1))]
    pos[intruder] = pos[anchor] - 0.1 * dp * normal
    assert pos[intruder, 0] > model.guard.left + dp          # the fixed bound alone would not see it
    model.fields.position.from_numpy(pos)
    model.fields.position_n.from_numpy(pos)
    with pytest.raises(DivergenceError, match=f"left the tank; particles #{intruder} "):
        model.step(data["time"]["dt"])
