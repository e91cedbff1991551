"""The beach's two surfaces (``beach.surface``): the lattice's staircase and layers parallel to the slope."""
import math

import numpy as np
import pytest

from taichi_mps.errors import ConfigError
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.geometry.lattice import BEACH, DUMMY, FLUID, TANK, WALL, boundary_layers
from taichi_mps.setup.particles import build_particles


def _scene(surface, lattice="square", dp=0.01, slope=0.3, **over):
    data = {"name": "beach", "discretisation": {"spacing": dp, "lattice": lattice},
            "time": {"dt": 0.001, "end": 0.1}, "tank": {"length": 2.0, "height": 0.5},
            "water": {"depth": 0.25}, "beach": {"start": 1.0, "slope": slope, "surface": surface}, **over}
    return load_scene(data)


@pytest.mark.parametrize("lattice", ["square", "hexagonal"])
@pytest.mark.parametrize("slope", [0.3, 1.0])
def test_a_plane_beach_is_layers_parallel_to_its_slope(lattice, slope):
    """Layer k lies (k + 1/2) dp below the line, its particles dp apart along it, layer 0 WALL and the
    rest DUMMY; none inside or within 0.75 dp of the tank's bottom and right wall; the fluid is the
    staircase beach's, so the still level is the same."""
    dp = 0.01
    plane, steps = _scene("plane", lattice, dp, slope), _scene("steps", lattice, dp, slope)
    p, q = build_particles(plane), build_particles(steps)
    beach = p.boundary == BEACH
    pos, kind = p.position[beach], p.kind[beach]
    n = np.array([-slope, 1.0]) / math.hypot(1.0, slope)
    t = np.array([1.0, slope]) / math.hypot(1.0, slope)
    depth = -((pos - [1.0, 0.0]) @ n) / dp - 0.5                   # the layer index
    layer = np.round(depth)
    assert np.allclose(depth, layer, atol=1e-9)
    assert set(layer.astype(int)) == set(range(boundary_layers(plane.discretisation.re_ratio)))
    assert np.all((kind == WALL) == (layer == 0)) and np.all((kind == WALL) | (kind == DUMMY))
    for k in np.unique(layer):
        s = np.sort(pos[layer == k] @ t)
        assert np.allclose(np.diff(s), dp, atol=1e-9)                 # no gaps along the slope
    tank = p.position[p.boundary == TANK]
    assert pos[:, 1].min() > 0.0 and pos[:, 0].max() < plane.tank.length
    near = ((pos[:, None, :] - tank[None, :, :]) ** 2).sum(axis=2).min(axis=1)
    assert near.min() >= (0.75 * dp) ** 2 - 1e-15
    # the wall layer runs the whole slope, from the bottom's wall layer at the toe to the right wall or
    # the tank's top
    wall = pos[kind == WALL]
    end = min(plane.tank.length, 1.0 + plane.tank.height / slope)
    assert wall[:, 0].min() < 1.0 + 4 * dp and wall[:, 0].max() > end - 2 * dp
    assert np.array_equal(p.position[p.kind == FLUID], q.position[q.kind == FLUID])


def test_a_misspelt_beach_surface_names_the_key():
    with pytest.raises(ConfigError) as err:
        _scene("smooth")
    assert any(k == "beach.surface" for k, _, _ in err.value.problems)


def test_a_plane_beach_reflects_a_long_wave():
    """A piston wave (T = 2 s, H = 40 mm, kh = 0.46) in 0.2 m of water on a 1:2 plane beach, dp = 0.02,
    8 s: the slope does not break it (breaking parameter 0.24), so linear theory reflects it whole.  The
    two-gauge reflection over ``analyze``'s window (5.1-8 s, the piston's re-reflection inside it),
    measured 2026-12-21 with the CG tolerance at 1e-8 / 5e-9 / 2e-8 (round-off moves a particle run):
    0.590 / 0.582 / 0.570, and 0.717 for the same tank ending in a vertical wall at the still
    shoreline; bound 0.5.  The staircase (``surface: steps``) gave 0.454 / 0.516 / 0.503 here, too near
    to test against: a 1:2 staircase of 0.02-m rows is a mild one.  At dp = 0.012 on the 1:3.3 beach of
    ``scenes/beach_runup.yaml`` the gap is wide (plane 0.652, staircase 0.196, vertical wall 0.665;
    docs/journal/wave-tank.md, "Runup on the beach"), but a run there takes minutes."""
    import tempfile

    from taichi_mps.analysis.run import analyze_run
    from taichi_mps.run.simulation import Simulation

    scene = load_scene({"name": "reflect", "discretisation": {"spacing": 0.02},
                        "solver": {"preconditioner": "multigrid"}, "time": {"dt": 0.002, "end": 8.0},
                        "tank": {"length": 2.6, "height": 0.5}, "water": {"depth": 0.2},
                        "wavemaker": {"type": "piston", "period": 2.0, "height": 0.04, "ramp_periods": 1.0},
                        "beach": {"start": 2.0, "slope": 0.5, "surface": "plane"},
                        "gauges": [{"name": "g080", "type": "elevation", "x": 0.8},
                                   {"name": "g140", "type": "elevation", "x": 1.4}],
                        "output": {"interval": 0.02}})
    with tempfile.TemporaryDirectory() as tmp:
        sim = Simulation(scene, out_dir=tmp, frames=False)
        assert sim.run() == "completed", sim.diagnosis
        sim.close()
        reflection = analyze_run(tmp, scene)["reflection"]["reflection_coefficient"]
    assert reflection > 0.5


def test_check_warns_of_a_staircase_beach_under_a_runup_gauge():
    gauge = {"gauges": [{"name": "edge", "type": "runup"}]}
    from taichi_mps.scene_checks.warnings import scene_warnings

    assert any(w.startswith("beach.surface = steps") for w in scene_warnings(_scene("steps", **gauge)))
    assert not any(w.startswith("beach.surface") for w in scene_warnings(_scene("plane", **gauge)))
    assert not any(w.startswith("beach.surface") for w in scene_warnings(_scene("steps")))
