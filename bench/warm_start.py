"""CG's warm start, ``solver.warm_start: projection`` (the default) against ``previous``, in one process.

Two models of the same scene, one with each start, stepped alternately from rest (so both see the same
machine state); prints the CG iterations a step over the first and the second half of the steps, the
time a step and the largest position difference at the end (the runs part at round-off: a particle
run is chaotic).

Usage: python bench/warm_start.py [--spacing 0.004] [--steps 30] [--threads 2]          # still water
       python bench/warm_start.py --scene scenes/box_in_waves.yaml --spacing 0.01 --dt 0.001 --steps 600
"""
import argparse
import time

from common import paper_tank

ap = argparse.ArgumentParser()
ap.add_argument("--scene", help="a scene file instead of the paper-size still-water tank")
ap.add_argument("--spacing", type=float, default=0.004)
ap.add_argument("--dt", type=float, help="the step (default: the scene's)")
ap.add_argument("--steps", type=int, default=30)
ap.add_argument("--threads", type=int, default=2)
args = ap.parse_args()

import numpy as np  # noqa: E402
import taichi as ti  # noqa: E402

from taichi_mps.scene_checks.problems import load_scene  # noqa: E402
from taichi_mps.setup.particles import build_particles  # noqa: E402
from taichi_mps.run.simulation import init_taichi  # noqa: E402
from taichi_mps.mps.model import MPSModel  # noqa: E402

STARTS = ("previous", "projection")
init_taichi("cpu", args.threads)
if args.scene:
    overrides = {"discretisation.spacing": args.spacing}
    if args.dt:
        overrides["time.dt"] = args.dt
    scenes = {s: load_scene(args.scene, overrides={**overrides, "solver.warm_start": s}) for s in STARTS}
else:
    base = paper_tank(args.spacing, preconditioner="multigrid")
    scenes = {s: base.model_copy(update={"solver": base.solver.model_copy(update={"warm_start": s})})
              for s in STARTS}
    if args.dt:
        scenes = {s: sc.model_copy(update={"time": sc.time.model_copy(update={"dt": args.dt})})
                  for s, sc in scenes.items()}
models = {s: MPSModel(sc, build_particles(sc)) for s, sc in scenes.items()}
dt = scenes["previous"].time.dt
iterations = {s: [] for s in STARTS}
seconds = dict.fromkeys(STARTS, 0.0)
for step in range(args.steps):
    for s, model in models.items():
        t = time.perf_counter()
        model.step(dt)
        ti.sync()
        if step > 0:                      # the first step compiles
            seconds[s] += time.perf_counter() - t
        iterations[s].append(model.last_cg_iterations)
half = args.steps // 2
print(f"{next(iter(models.values())).n} particles, dt {dt:g} s, {args.steps} steps, {args.threads} threads")
print(f"{'warm start':12s} {'its, steps 1-' + str(half):>16s} {'its, the rest':>14s} {'ms a step':>10s}")
for s in STARTS:
    its = iterations[s]
    print(f"{s:12s} {np.mean(its[:half]):16.2f} {np.mean(its[half:]):14.2f} "
          f"{seconds[s] / max(1, args.steps - 1) * 1e3:10.1f}")
a, b = (m.position.to_numpy() for m in models.values())
print(f"largest position difference at the end: {np.abs(a - b).max():.3g} m")
