"""Wall pressure sensors against the hydrostatic pressure of the water column above them, and their
step-to-step oscillation.

Cases: ``dam_break`` (``scenes/dam_break.yaml``'s column, dt = 0.1 dp / sqrt(2 g a)... as
bench/martin_moyce.py: the water piles against the far wall, sloshes and settles about 0.05 m deep;
sensors on the far wall's face); ``still`` (0.8 m x 0.4 m of still water; sensors on the left wall and
the floor). Each run writes a row every step, so a row is one step's reading; the rows of an output
interval (``--interval``) averaged are what the sensor reports at that interval. The reference is
``rho g (h(t) - y)``, ``h`` the column height at the wall (a ``column_height`` gauge half a spacing
inside it), averaged over the same window. Per window, relative to the reference's mean: the sensor's
time mean, the RMS step-to-step change of the raw readings, the RMS row-to-row change of the averaged
rows, and the raw readings' range.

    python bench/wall_pressure.py --case dam_break --spacing 0.005 --end 5
    python bench/wall_pressure.py --case still --spacing 0.01 --end 2
"""
import argparse
import math
from pathlib import Path

import numpy as np
import yaml

import common  # noqa: F401  (pins numpy's BLAS threads)

from taichi_mps.run.simulation import Simulation  # noqa: E402
from taichi_mps.scene_checks.problems import load_scene  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]

ap = argparse.ArgumentParser()
ap.add_argument("--case", choices=["dam_break", "still"], default="dam_break")
ap.add_argument("--spacing", type=float, default=0.005)
ap.add_argument("--end", type=float, default=5.0)
ap.add_argument("--from", dest="start", type=float, default=None, help="first window's start, s")
ap.add_argument("--window", type=float, default=1.0, help="s")
ap.add_argument("--interval", type=float, default=0.01, help="the output interval the averaged rows take, s")
ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
args = ap.parse_args()
overrides = dict(item.split("=", 1) for item in args.set)
dp = args.spacing

if args.case == "dam_break":
    data = yaml.safe_load((ROOT / "scenes" / "dam_break.yaml").read_text())
    dt = round(0.1 * dp / math.sqrt(9.81 * 0.2), 8)
    wall, heights = data["tank"]["length"], (0.01, 0.025)
    sensors = [{"name": f"p{y * 1000:g}mm", "type": "pressure", "point": [wall, y]} for y in heights]
    start = 2.0 if args.start is None else args.start
else:
    data = {"name": "still", "tank": {"length": 0.8, "height": 0.6}, "water": {"depth": 0.4}}
    dt = 0.001
    wall, heights = 0.0, (0.1, 0.2, 0.3)
    sensors = [{"name": f"p{y * 1000:g}mm", "type": "pressure", "point": [wall, y]} for y in heights]
    sensors.append({"name": "p_floor", "type": "pressure", "point": [0.4, 0.0]})
    start = 0.5 if args.start is None else args.start
inside = wall - 0.5 * dp if wall > 0 else 0.5 * dp
data.update(discretisation={"spacing": dp}, time={"dt": dt, "end": args.end}, output={"interval": dt},
            gauges=sensors + [{"name": "h_wall", "type": "column_height", "x": inside}])
scene = load_scene(data, overrides=overrides or None)
sim = Simulation(scene, frames=False)
assert sim.run() == "completed", sim.diagnosis
h = {k: np.asarray(v) for k, v in sim.histories().items()}
t = h["t"]
rho, g = scene.physics.density, scene.physics.gravity
per_row = max(1, int(round(args.interval / dt)))
print(f"{args.case}: dp = {dp}, dt = {dt:g} s, rows averaged over {per_row} steps ({args.interval} s)")
for s, y in zip(sensors, list(heights) + ([0.0] if args.case == "still" else [])):
    column = h["h_wall"] if s["name"] != "p_floor" else np.full_like(t, scene.water.depth)
    print(f"  {s['name']} at {s['point']}:")
    for lo in np.arange(start, args.end - args.window + 1e-9, args.window):
        m = (t > lo) & (t <= lo + args.window)
        p = h[s["name"]][m]
        ref = rho * g * (column[m] - y)
        k = len(p) // per_row * per_row
        rows = p[:k].reshape(-1, per_row).mean(axis=1)
        scale = ref.mean()
        print(f"    {lo:4.1f}-{lo + args.window:4.1f} s: column {column[m].mean():.4f} m, reference {scale:7.1f} Pa; "
              f"mean {p.mean() / scale:.3f}, step-to-step {np.sqrt(np.mean(np.diff(p) ** 2)) / scale:.3f}, "
              f"row-to-row {np.sqrt(np.mean(np.diff(rows) ** 2)) / scale:.3f}, "
              f"range {p.min() / scale:.2f} to {p.max() / scale:.2f}")
