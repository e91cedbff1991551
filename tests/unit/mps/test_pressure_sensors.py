"""The pressure sensors: the linear fit at the sensor's point, the average over the steps, no particle."""
import math

import numpy as np
import pytest

from helpers import box_scene, model_for
from taichi_mps.geometry.lattice import DUMMY


def _sensing(points, radius=None, spacing=0.02):
    gauges = [{"name": f"p{i}", "type": "pressure", "point": list(p), **({"radius": radius} if radius else {})}
              for i, p in enumerate(points)]
    scene = box_scene(spacing, length=0.4, height=0.4, depth=0.2, gauges=gauges)
    model, particles = model_for(scene)
    return model, particles, scene


def _set_pressure(model, particles, field):
    p = field(particles.position[:, 0], particles.position[:, 1])
    p[particles.kind == DUMMY] = -1e6          # dummies are not read: a value that would show
    model.fields.pressure.from_numpy(p)


def test_a_linear_field_is_read_exactly_at_the_point_on_a_floor_a_wall_and_in_the_water():
    """``P = 2000 - 9810 y + 300 x`` read at a floor point, a wall point and an interior point within 1e-9 Pa;
    the plain mean of the same discs is off by the centroid's offset (rho g times a fraction of a spacing)."""
    points = [(0.2, 0.0), (0.0, 0.1), (0.21, 0.11)]
    model, particles, scene = _sensing(points)
    field = lambda x, y: 2000.0 - 9810.0 * y + 300.0 * x
    _set_pressure(model, particles, field)
    model.sensors.sample()
    got = model.sensors.read()
    want = np.array([field(*p) for p in points])
    assert np.abs(got - want).max() < 1e-9
    pos, kind = particles.position, particles.kind
    d = np.hypot(pos[:, 0] - 0.2, pos[:, 1])
    disc = (d < 2 * scene.spacing) & (kind != DUMMY)
    assert abs(field(pos[disc, 0], pos[disc, 1]).mean() - want[0]) > 0.05 * 9810 * scene.spacing


def test_the_row_is_the_mean_of_the_steps_since_the_last_and_the_first_row_the_present_step():
    model, particles, _ = _sensing([(0.2, 0.05)])
    read = model.sensors.read
    _set_pressure(model, particles, lambda x, y: np.full_like(x, 100.0))
    assert read()[0] == pytest.approx(100.0)           # nothing accumulated: the present step
    for value in (100.0, 200.0, 600.0):
        _set_pressure(model, particles, lambda x, y, v=value: np.full_like(x, v))
        model.sensors.sample()
    assert read()[0] == pytest.approx(300.0)
    model.sensors.sample()                          # sums cleared by the read: only this step
    assert read()[0] == pytest.approx(600.0)
    swing = model.sensors.oscillation()[0]          # the run's steps: 100, 200, 600, 600 (not the first row's)
    assert swing["step_to_step_rms"] == pytest.approx(math.sqrt((100.0**2 + 400.0**2 + 0.0) / 3))
    assert swing["relative"] == pytest.approx(swing["step_to_step_rms"] / math.sqrt((1e4 + 4e4 + 2 * 36e4) / 4))


def test_a_disc_with_no_particle_reads_nan_and_one_with_too_few_for_the_fit_their_mean():
    model, particles, scene = _sensing([(0.2, 0.35), (0.2, 0.2 - 0.5 * 0.02)], radius=0.011)
    _set_pressure(model, particles, lambda x, y: 50.0 + 1000.0 * x)
    model.sensors.sample()
    empty, row = model.sensors.read()
    assert math.isnan(empty)
    pos = particles.position
    near = np.hypot(pos[:, 0] - 0.2, pos[:, 1] - 0.19) < 0.011         # the top row: two particles, one line
    assert near.sum() == 2
    assert row == pytest.approx((50.0 + 1000.0 * pos[near, 0]).mean())


def test_a_checkpoint_between_rows_keeps_the_running_mean():
    model, particles, _ = _sensing([(0.2, 0.05)])
    for value in (100.0, 300.0):
        _set_pressure(model, particles, lambda x, y, v=value: np.full_like(x, v))
        model.sensors.sample()
    saved = model.sensors.state_dict()
    model.sensors.read()
    model.sensors.load_state_dict(saved)
    assert model.sensors.read()[0] == pytest.approx(200.0)
