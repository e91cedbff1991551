"""The open water's mean level (diagnostics.csv's mean_level, summary.json's volume): it reads the still depth,
follows the surface as the gauges do, leaves bodies out, and sees an expansion that fluid_volume cannot."""
import numpy as np
import pytest

from helpers import box_scene, model_for
from taichi_mps.geometry.lattice import FLUID
from taichi_mps.geometry.surface import surface_height, surface_profile
from taichi_mps.run.probes import diagnostics, level_columns, mean_level


def test_the_profile_is_the_gauges_surface_height_column_by_column():
    rng = np.random.default_rng(4)
    dp = 0.01
    x, y = np.meshgrid(np.arange(0.005, 1.0, dp), np.arange(0.005, 0.3, dp))
    pos = np.column_stack([x.ravel(), y.ravel()])
    pos[:, 1] *= 1.0 + 0.1 * np.sin(4 * pos[:, 0])                 # a wavy surface
    pos = np.vstack([pos, [[0.5, 0.6]]])                           # and a drop above it (the walk ignores it)
    xs = np.sort(rng.choice(np.arange(0.02, 0.98, 0.02), 20, replace=False))
    profile = surface_profile(pos, xs, dp)
    assert np.allclose(profile, [surface_height(pos, x0, dp) for x0 in xs], equal_nan=True)
    assert np.isnan(surface_profile(pos, np.array([1.5, 2.0]), dp)).all()


def test_still_water_reads_its_depth_and_an_expanded_one_reads_higher_where_fluid_volume_does_not():
    """Stretching still water upward by 1.5 % (the area a particle holds on the hexagonal packing a stirred
    square lattice takes at re = 2.3 dp) raises the mean level by 1.5 % of the depth; the number-density
    volume stays the same (a sparser particle counts one particle's area)."""
    scene = box_scene(0.02, length=0.8, height=0.6, depth=0.4)
    model, particles = model_for(scene)
    state = model.state()
    assert mean_level(scene, model, state) == pytest.approx(0.4, abs=1e-9)
    fluid = particles.kind == FLUID
    stretched = dict(state, position=state["position"].copy())
    stretched["position"][fluid, 1] *= 1.015
    model.fields.position.from_numpy(stretched["position"])
    model.cells.update()
    stretched = model.state()
    assert mean_level(scene, model, stretched) - 0.4 == pytest.approx(0.015 * (0.4 - 0.01), abs=0.002)
    before, after = diagnostics(scene, model, state), diagnostics(scene, model, stretched)
    assert after["fluid_volume"] == pytest.approx(before["fluid_volume"], rel=1e-3)
    assert after["mean_level"] > before["mean_level"] + 0.004


def test_the_columns_leave_out_the_paddle_the_beach_and_each_body():
    scene = box_scene(0.02, length=2.0, height=0.6, depth=0.4, **{"wavemaker.type": "piston",
                      "wavemaker.period": 1.0, "wavemaker.height": 0.1, "beach.start": 1.6, "beach.slope": 0.5})
    scene = scene.model_copy(update={"bodies": [scene.model_validate({**scene.model_dump(), "bodies": [
        {"name": "box", "size": [0.2, 0.1], "center": [0.8, 0.4], "density": 500.0}]}).bodies[0]]})
    model, _ = model_for(scene)
    xs = level_columns(scene, model, model.state())
    assert xs.min() > model.piston.advance and xs.max() < 1.6
    assert not np.any((xs > 0.7 - 0.06) & (xs < 0.9 + 0.06))
