"""Step a run on from its checkpoint and print every step's body load and CG iterations.

``bodies.csv`` writes the loads as means over each output interval, which hides a load that alternates
from step to step (the pressure's period-2 swing under a body, README "Floating bodies"). This prints
the steps themselves, and the mean and the even-odd half-difference of each load column, so a swing
shows as a half-difference comparable to the mean.

Usage: python bench/step_loads.py RUN_DIR [--steps 16] [--dt DT] [--threads 2] [--set key=value ...]

RUN_DIR is a run directory with ``checkpoints/latest.npz`` (which holds the scene it ran); ``--set``
changes that scene as on the CLI (e.g. ``discretisation.gamma=0`` to compare a variant from the
same state). Nothing is written.
"""
import argparse
import json
import sys
from pathlib import Path

import common  # noqa: F401  (pins numpy's BLAS threads)

ap = argparse.ArgumentParser()
ap.add_argument("run_dir", type=Path)
ap.add_argument("--steps", type=int, default=16)
ap.add_argument("--dt", type=float, help="the step (default: the scene's time.dt)")
ap.add_argument("--threads", type=int, default=2)
ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
args = ap.parse_args()

import numpy as np  # noqa: E402

from taichi_mps.run import checkpoint  # noqa: E402
from taichi_mps.scene_checks.problems import load_scene  # noqa: E402
from taichi_mps.scene.overrides import parse_set_arguments  # noqa: E402
from taichi_mps.run.simulation import Simulation  # noqa: E402

state = checkpoint.read(args.run_dir)
scene = load_scene(json.loads(str(state["parameters"])), parse_set_arguments(args.set) or None)
sim = Simulation(scene, threads=args.threads, frames=False)
checkpoint.restore(sim, state)
model = sim.model
if not model.bodies:
    sys.exit("the scene has no bodies")
dt = args.dt or scene.time.dt
print(f"t = {model.time:.4f} s, {model.n} particles, dt {dt:g} s")
print(f"{'step':>5s} {'CG':>4s} " + " ".join(f"{b.name + ' ' + c:>14s}" for b in model.bodies
                                              for c in ("Fx", "Fy", "M_B")))
loads = []
for k in range(args.steps):
    model.step(dt)
    row = np.concatenate([b.load for b in model.bodies])
    loads.append(row)
    print(f"{k + 1:5d} {model.last_cg_iterations:4d} " + " ".join(f"{v:14.4f}" for v in row))
loads = np.array(loads)
pairs = len(loads) // 2 * 2
if pairs >= 2:
    half = 0.5 * (loads[0:pairs:2] - loads[1:pairs:2]).mean(axis=0)
    print("mean             " + " ".join(f"{v:14.4f}" for v in loads.mean(axis=0)))
    print("even-odd half    " + " ".join(f"{v:14.4f}" for v in half))
