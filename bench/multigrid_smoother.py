"""The multigrid preconditioner's cell smoother, Gauss-Seidel (now) against damped Jacobi (the previous
release's V-cycle), on the paper-size still-water tank, the models interleaved in one process.

Absolute times on a shared machine drift by up to 1.5x between runs, so the models take turns: ``rounds``
times ``per`` steps each, then each model's V-cycle, CG matrix half and setup timed alone (best of 3).

``--waves``: instead, scenes/box_in_waves.yaml at ``--spacing`` (0.01 for the README's figure, dt 1e-3),
both models stepped alternately from rest; steps ``--spin`` to ``--spin`` + ``--window`` compared.

Usage: python bench/multigrid_smoother.py [--spacing 0.004] [--rounds 4] [--per 5] [--threads 2]
       python bench/multigrid_smoother.py --waves --spacing 0.01 [--spin 1500] [--window 300]
"""
import argparse
import time

from common import paper_tank

ap = argparse.ArgumentParser()
ap.add_argument("--spacing", type=float, default=0.004)
ap.add_argument("--rounds", type=int, default=4)
ap.add_argument("--per", type=int, default=5)
ap.add_argument("--threads", type=int, default=2)
ap.add_argument("--waves", action="store_true")
ap.add_argument("--spin", type=int, default=1500)
ap.add_argument("--window", type=int, default=300)
args = ap.parse_args()

import taichi as ti  # noqa: E402

from taichi_mps.scene_checks.problems import load_scene  # noqa: E402
from taichi_mps.mps.multigrid import CellMultigrid  # noqa: E402
from taichi_mps.setup.particles import build_particles  # noqa: E402
from taichi_mps.run.simulation import init_taichi  # noqa: E402
from taichi_mps.mps.model import MPSModel  # noqa: E402

SMOOTHERS = ("jacobi", "gauss-seidel")
init_taichi("cpu", args.threads)
if args.waves:
    from pathlib import Path

    dt = 0.1 * args.spacing
    scene = load_scene(str(Path(__file__).resolve().parent.parent / "scenes" / "box_in_waves.yaml"),
                       overrides={"discretisation.spacing": args.spacing, "time.dt": dt})
    models = {}
    for smoother in SMOOTHERS:
        model = MPSModel(scene, build_particles(scene))
        model.mg = CellMultigrid(model, smoother=smoother)
        models[smoother] = model
    seconds = dict.fromkeys(SMOOTHERS, 0.0)
    iterations = dict.fromkeys(SMOOTHERS, 0)
    for step in range(args.spin + args.window):
        for smoother, model in models.items():
            t = time.perf_counter()
            model.step(dt)
            ti.sync()
            if step >= args.spin:
                seconds[smoother] += time.perf_counter() - t
                iterations[smoother] += model.last_cg_iterations
    print(f"box in waves, dp = {args.spacing}, {next(iter(models.values())).n} particles, steps {args.spin} to "
          f"{args.spin + args.window} (t = {args.spin * dt:.2f} to {(args.spin + args.window) * dt:.2f} s)")
    for smoother in SMOOTHERS:
        print(f"{smoother:14s} {seconds[smoother] / args.window * 1e3:8.1f} ms/step "
              f"{iterations[smoother] / args.window:7.2f} CG its")
    raise SystemExit(0)
scene = paper_tank(args.spacing, preconditioner="multigrid")
dt = scene.time.dt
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
