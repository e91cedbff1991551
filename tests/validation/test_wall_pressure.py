"""Wall pressure sensors against the hydrostatic pressure of the water above them: still water, and the
water a dam break leaves piled against the far wall (docs/validation, "Wall pressure")."""
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from taichi_mps.run.simulation import Simulation
from taichi_mps.scene_checks.problems import load_scene

pytestmark = pytest.mark.slow
ROOT = Path(__file__).resolve().parents[2]
RHO, G = 1000.0, 9.81


def _sensors(points):
    return [{"name": f"s{i}", "type": "pressure", "point": list(p)} for i, p in enumerate(points)]


def test_still_water_wall_and_floor_sensors_read_hydrostatic():
    """Sensors on the left wall at y = 0.1-0.3 m and on the floor, dp = 0.02, 0.5-1.5 s: each time mean
    within 1 % of ``rho g (h - y)``, ``h`` the column at the wall (1.2 mm under the still 0.4 m: the surface
    row beside a wall sits lower) and the still depth at the floor's centre (measured 0.5 % at most:
    bench/wall_pressure.py --case still)."""
    points = [(0.0, 0.1), (0.0, 0.2), (0.0, 0.3), (0.4, 0.0)]
    scene = load_scene({"name": "still", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.001, "end": 1.5},
                        "tank": {"length": 0.8, "height": 0.6}, "water": {"depth": 0.4},
                        "gauges": _sensors(points) + [{"name": "h", "type": "column_height", "x": 0.01}],
                        "output": {"interval": 0.01}})
    sim = Simulation(scene)
    assert sim.run() == "completed"
    h = {k: np.asarray(v) for k, v in sim.histories().items()}
    late = h["t"] > 0.5
    for i, (x, y) in enumerate(points):
        column = h["h"][late] if x == 0.0 else 0.4
        assert h[f"s{i}"][late].mean() / np.mean(RHO * G * (column - y)) == pytest.approx(1.0, abs=0.01), y


def _settled_dam_break(gravity=G):
    """``scenes/dam_break.yaml``'s column at dp = 0.005 (dt as bench/martin_moyce.py), 5 s, sensors on the
    far wall's face at y = 0.01 and 0.025 m, a row every 0.01 s; with the sensors' step-to-step swing over
    4-5 s (from their running sums at 4 s and at 5 s: RMS change, per sensor)."""
    dp = 0.005
    dt = round(0.1 * dp / math.sqrt(G * 0.2), 8)
    data = yaml.safe_load((ROOT / "scenes" / "dam_break.yaml").read_text())
    wall = data["tank"]["length"]
    data.update(discretisation={"spacing": dp}, time={"dt": dt, "end": 5.0}, output={"interval": 0.01},
                physics={"gravity": gravity},
                gauges=_sensors([(wall, 0.01), (wall, 0.025)]) + [
                    {"name": "h", "type": "column_height", "x": wall - 0.5 * dp}])
    sim = Simulation(load_scene(data))
    assert sim.run(until=4.0) == "completed"
    before = sim.model.sensors.oscillation()
    assert sim.run() == "completed"
    after = sim.model.sensors.oscillation()
    swing = {}
    for k, (a, b) in enumerate(zip(before, after)):
        total = b["step_to_step_rms"] ** 2 * b["changes"] - a["step_to_step_rms"] ** 2 * a["changes"]
        swing[f"s{k}"] = math.sqrt(total / (b["changes"] - a["changes"]))
    assert sim.summary()["pressure_sensors"]["s0"] == after[0]
    return {k: np.asarray(v) for k, v in sim.histories().items()}, swing


@pytest.fixture(scope="module")
def settled():
    return _settled_dam_break()


def _window(h):
    return (h["t"] > 4.0) & (h["t"] <= 5.0)


@pytest.mark.parametrize("sensor, y", [("s0", 0.01), ("s1", 0.025)])
def test_the_water_piled_against_the_far_wall_after_a_dam_break_presses_hydrostatically(settled, sensor, y):
    """4-5 s after the release, where the sloshing has settled (the column at the wall 49 mm, 0.05 m the
    water's area over the tank's length): the sensor's time mean within 5 % of the time mean of
    ``rho g (h(t) - y)`` (measured 0.992 and 0.992 from these rows, 0.994 and 0.995 from a row every step; 0.973 and 0.958 over 3-4 s, 0.970 and 0.959 at dp =
    0.01 over 4-5 s, the spread the tolerance allows for)."""
    h, _ = settled
    m = _window(h)
    ratio = h[sensor][m].mean() / (RHO * G * (h["h"][m] - y)).mean()
    assert ratio == pytest.approx(1.0, abs=0.05)


@pytest.mark.parametrize("sensor, y", [("s0", 0.01), ("s1", 0.025)])
def test_the_sensor_row_averages_out_the_step_to_step_oscillation(settled, sensor, y):
    """The same window: the step readings change by 12-23 % of the reference from one step to the next
    (the MPS pressure's oscillation; measured 0.119 and 0.225 from a row every step), the rows of the
    0.01 s output interval (their means) by 1.3-2.3 % (row-to-row RMS under 5 %)."""
    h, swing = settled
    m = _window(h)
    scale = (RHO * G * (h["h"][m] - y)).mean()
    assert swing[sensor] / scale > 0.08
    assert np.sqrt(np.mean(np.diff(h[sensor][m]) ** 2)) / scale < 0.05
