"""Time of each phase of a step for the paper-size still-water tank, or for any scene.

Usage: python bench/step.py [--threads N] [--spacing DP] [--steps N] [--preconditioner jacobi|multigrid]
                            [--scene SCENE.yaml [--set key=value ...] [--skip N]]
                            [--arch cpu|cuda|vulkan] [--loops serial|cpu|gpu]

With ``--scene`` the scene's own spacing, preconditioner, wave-maker, sponges and bodies are used (``--set``
overrides as on the CLI; ``--skip`` steps are run untimed first, e.g. to get the waves to a body).
``--arch`` picks the backend (a missing GPU falls back to the CPU: the first line says which ran) and
``--loops`` forces a loop policy (taichi_mps/mps/loops.py; default: the backend's own), e.g. ``--loops gpu``
on a CPU to time the GPU path's loops there.
"""
import argparse
import collections
import statistics
import time

from common import paper_tank

ap = argparse.ArgumentParser()
ap.add_argument("--threads", type=int, default=2)
ap.add_argument("--spacing", type=float, default=0.004)
ap.add_argument("--steps", type=int, default=20)
ap.add_argument("--preconditioner", choices=["jacobi", "multigrid"], default="jacobi")
ap.add_argument("--scene", help="a scene file instead of the still-water tank")
ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="scene overrides (with --scene)")
ap.add_argument("--skip", type=int, default=0, help="untimed steps before the timed ones (with --scene)")
ap.add_argument("--arch", choices=["cpu", "cuda", "vulkan"], default="cpu")
ap.add_argument("--loops", choices=["serial", "cpu", "gpu"], help="force a loop policy (default: the backend's)")
args = ap.parse_args()

import taichi as ti  # noqa: E402

from taichi_mps.setup.particles import build_particles  # noqa: E402
from taichi_mps.run.simulation import init_taichi  # noqa: E402
from taichi_mps.mps.loops import LoopPolicy  # noqa: E402
from taichi_mps.mps.model import MPSModel  # noqa: E402

if args.scene:
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.scene.overrides import parse_set_arguments
    scene = load_scene(args.scene, parse_set_arguments(args.set))
else:
    scene = paper_tank(args.spacing, preconditioner=args.preconditioner)
arch = init_taichi(args.arch, args.threads)
t = time.perf_counter()
particles = build_particles(scene)
t_build = time.perf_counter() - t
t = time.perf_counter()
model = MPSModel(scene, particles, loops=LoopPolicy.named(args.loops) if args.loops else None)
dt = scene.time.dt
model.step(dt)
ti.sync()
t_first = time.perf_counter() - t
for _ in range(args.skip):
    model.step(dt)
print(f"arch {arch} (asked {args.arch}), loops {model.loops.name}, {args.threads} threads")
print(f"particles: {particles.count}; scene build {t_build:.2f} s; model + first step (compile) {t_first:.2f} s")

phases = collections.OrderedDict((k, 0.0) for k in
                                 ["explicit", "neighbours+density", "surface", "assembly", "groups", "cg", "correction",
                                  "collisions"])
iterations = 0


def timed(name, fn):
    t0 = time.perf_counter()
    out = fn()
    ti.sync()
    phases[name] += time.perf_counter() - t0
    return out


def staged_step():
    """One step through the stage kernels (model.step runs fused ones), each phase timed."""
    global iterations
    timed("explicit", lambda: (model.explicit.forces(), model.explicit.advance_by(dt)))
    timed("neighbours+density", model.cells.update)
    timed("surface", model.surface.update)
    timed("assembly", lambda: model.operators.assemble(None, dt))
    timed("groups", model.grounding.pin)
    its, _ = timed("cg", model.operators.solve)
    iterations += its
    timed("correction", lambda: (model.correction.dummies(), model.correction.gradient(), model.correction.correct_by(dt)))
    timed("collisions", lambda: model.collisions.resolve_alone(dt, model.collisions.restitution,
                                                                  model.collisions.share_of_step(dt)))


# The stage kernels are not the ones model.step launches: one untimed staged step compiles them.
staged_step()
for k in phases:
    phases[k] = 0.0
iterations = 0
for _ in range(args.steps):
    staged_step()
total = sum(phases.values())
print(f"{'phase':18s} {'ms/step':>9s} {'share':>6s}")
for k, v in phases.items():
    print(f"{k:18s} {v / args.steps * 1e3:9.2f} {v / total * 100:5.1f}%")
print(f"{'total':18s} {total / args.steps * 1e3:9.2f}   ({iterations / args.steps:.0f} CG iterations per step, warm start)")
t = time.perf_counter()
for _ in range(args.steps):
    model.step(dt)
ti.sync()
print(f"model.step (the fused kernels a run launches): {(time.perf_counter() - t) / args.steps * 1e3:.2f} ms/step")
if hasattr(model.grounding, "rounds"):
    print(f"grounding: {model.grounding.rounds} rounds of label propagation (the last step)")

# The same fused step, each of its launches timed alone (wrapped in syncs).  This host's timings are noisy
# (a launch's median is 1.3-1.5x its fastest call), so each launch reports its fastest and median call.
fused = collections.OrderedDict()


def timing(name, fn):
    def wrapped(*a, **k):
        ti.sync()
        t0 = time.perf_counter()
        out = fn(*a, **k)
        ti.sync()
        fused.setdefault(name, []).append(time.perf_counter() - t0)
        return out
    return wrapped


launches = [(model, "predict", "predict (sponges, explicit, neighbours, density, surface, row sizes)"),
            (model.equation, "fill_rows", "PPE fill"), (model.grounding, "pin", "singular groups"),
            (model.pcg, "start_alone", "CG start"),
            (model, "finish", "finish (gradient, correction, collisions, checks)")]
if model.paddle is not None:
    launches += [(model.paddle, "move_piston", "wave-maker"), (model.paddle, "move_flap", "wave-maker")]
if model.coupling is not None:
    launches.append((model.coupling, "advance", "bodies (loads, integration, moving the particles)"))
if model.mg is not None:
    launches += [(model.mg, "build", "multigrid setup"), (model.pcg, "precondition_step", "CG: V-cycle half"),
                 (model.pcg, "matrix_step", "CG: matrix half")]
else:
    launches.append((model.pcg, "pointwise_iterations", "CG"))
for owner, attr, name in launches:
    setattr(owner, attr, timing(name, getattr(owner, attr)))
t = time.perf_counter()
for _ in range(args.steps):
    model.step(dt)
ti.sync()
total = time.perf_counter() - t
print(f"{'fused launch':52s} {'fastest':>8s} {'median':>8s} {'a step':>7s}")
sum_fast = sum_median = 0.0
for k, v in fused.items():
    calls = len(v) / args.steps
    fastest, median = min(v) * 1e3, statistics.median(v) * 1e3
    sum_fast += fastest * calls
    sum_median += median * calls
    print(f"{k:52s} {fastest:8.2f} {median:8.2f} {calls:6.1f}x")
print(f"{'a step from the fastest calls / the medians':52s} {sum_fast:8.1f} {sum_median:8.1f}")
print(f"{'a step by the wall clock (syncs between launches)':52s} {total / args.steps * 1e3:8.1f}")
