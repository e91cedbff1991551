"""The dry dam break of ``scenes/dam_break.yaml`` against Martin & Moyce (1952), at several spacings.

Prints, per spacing (dt = 0.1 dp), the surge front's relative error at each T = t sqrt(2g/a) of the table
(T = 1.19-3.11, before the front reaches the far wall at Z = 4) and the residual column's departure in
units of 2a at each tau = t sqrt(g/a).  ``--gravity`` runs it with another g (the table's scales keep the
real one), to show what a broken coefficient does.

    python bench/martin_moyce.py --spacings 0.005 0.0025
"""
import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_mps import Simulation  # noqa: E402
from taichi_mps.scene_checks.problems import load_scene  # noqa: E402
from taichi_mps.theory.dam_break import COLUMN_HEIGHT, COLUMN_TAU, FRONT_T, FRONT_Z  # noqa: E402

A, G = 0.1, 9.81

ap = argparse.ArgumentParser()
ap.add_argument("--spacings", type=float, nargs="+", default=[0.005, 0.0025])
ap.add_argument("--gravity", type=float, default=G)
args = ap.parse_args()

for dp in args.spacings:
    scene = load_scene(ROOT / "scenes" / "dam_break.yaml",
                       {"discretisation.spacing": dp, "time.dt": round(0.1 * dp, 8), "time.end": 0.55,
                        "physics.gravity": args.gravity, "output.interval": 0.0025})
    sim = Simulation(scene, frames=False)
    sim.run()
    h = sim.histories()
    t = np.asarray(h["t"])
    front = np.interp(FRONT_T, t * math.sqrt(2 * G / A), np.asarray(h["front"]) / A)
    error = front / np.array(FRONT_Z) - 1
    column = np.interp(COLUMN_TAU, t * math.sqrt(G / A), np.asarray(h["h_wall"]) / (2 * A)) - np.array(COLUMN_HEIGHT)
    print(f"dp = {dp:g} m, g = {args.gravity:g}: front mean {np.mean(error):+.3f}, largest {np.max(np.abs(error)):.3f}; "
          f"column mean {np.mean(column):+.3f}, largest {np.max(np.abs(column)):.3f} (of 2a)")
    print("  front by T:    " + " ".join(f"{T:.2f}:{e:+.2f}" for T, e in zip(FRONT_T, error)))
    print("  column by tau: " + " ".join(f"{T:.2f}:{e:+.2f}" for T, e in zip(COLUMN_TAU, column)))
