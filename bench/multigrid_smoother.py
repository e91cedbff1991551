"""The multigrid preconditioner's cell smoother, Gauss-Seidel (now) against damped Jacobi (the previous
release's V-cycle), on the paper-size still-water tank, the models interleaved in one process.

Absolute times on a shared machine drift by up to 1.5x between runs, so the models take turns: ``rounds``
times ``per`` steps each, then each model's V-cycle, CG matrix half and setup timed alone (best of 3).

Usage: python bench/multigrid_smoother.py [--spacing 0.004] [--rounds 4] [--per 5] [--threads 2]
"""
import argparse
import time

from common import paper_tank

ap = argparse.ArgumentParser()
ap.add_argument("--spacing", type=float, default=0.004)
ap.add_argument("--rounds", type=int, default=4)
ap.add_argument("--per", type=int, default=5)
ap.add_argument("--threads", type=int, default=2)
args = ap.parse_args()

import taichi as ti  # noqa: E402

from taichi_mps.multigrid import CellMultigrid  # noqa: E402
from taichi_mps.scene import build_particles  # noqa: E402
from taichi_mps.simulation import init_taichi  # noqa: E402
from taichi_mps.solver import MPSModel  # noqa: E402

SMOOTHERS = ("jacobi", "gauss-seidel")
scene = paper_tank(args.spacing, preconditioner="multigrid")
dt = scene.time.dt
init_taichi("cpu", args.threads)
models = {}
for smoother in SMOOTHERS:
    model = MPSModel(scene, build_particles(scene))
    model.mg = CellMultigrid(model, smoother=smoother)
    t = time.perf_counter()
    model.step(dt)
    ti.sync()
    print(f"{smoother}: {model.n} particles, {model.mg.levels} levels; model's first step (compile) "
          f"{time.perf_counter() - t:.1f} s", flush=True)
    for _ in range(2):
        model.step(dt)
    models[smoother] = model

seconds = dict.fromkeys(SMOOTHERS, 0.0)
iterations = dict.fromkeys(SMOOTHERS, 0)
for _ in range(args.rounds):
    for smoother, model in models.items():
        ti.sync()
        t = time.perf_counter()
        for _ in range(args.per):
            model.step(dt)
            iterations[smoother] += model.last_cg_iterations
        ti.sync()
        seconds[smoother] += time.perf_counter() - t


def best_ms(fn, calls=20, repeats=3):
    best = float("inf")
    for _ in range(repeats):
        fn()
        ti.sync()
        t = time.perf_counter()
        for _ in range(calls):
            fn()
        ti.sync()
        best = min(best, (time.perf_counter() - t) / calls * 1e3)
    return best


steps = args.rounds * args.per
print(f"{'smoother':14s} {'ms/step':>8s} {'CG its':>7s} {'V-cycle ms':>11s} {'matrix half':>12s} {'setup ms':>9s}")
for smoother, model in models.items():
    # the V-cycle and the matrix half re-run on the last step's vectors: their cost, not a solve
    vcycle = best_ms(model.mg_step_precondition)
    matrix = best_ms(model.mg_step_matrix)
    setup = best_ms(model.mg.build, calls=5)
    print(f"{smoother:14s} {seconds[smoother] / steps * 1e3:8.1f} {iterations[smoother] / steps:7.2f} "
          f"{vcycle:11.2f} {matrix:12.2f} {setup:9.2f}")
