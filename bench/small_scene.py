"""Small scenes: time a step takes and the cold compile of a model, where launch overhead and compile count.

A small model (below ``PARALLEL_THRESHOLD`` particles) runs serial loops; its step is short enough that
Taichi's launch overhead (~0.2 ms a kernel launch from Python here) and the first step's compile matter:
the test suite, previews and sweeps are made of such runs.  For each preconditioner this prints, from a
fresh process with an empty offline cache, the time of the model's construction plus its first step
(compile included), then the time a step takes over the next steps, the kernel launches a step makes,
and the CG iterations:

    python bench/small_scene.py [--spacing 0.02] [--steps 300]

The scene is the still-water tank of the test suite (0.8 m x 0.6 m, 0.4 m deep).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

CHILD = r"""
import cProfile, json, pstats, sys, time
sys.path.insert(0, {root!r})
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.run.simulation import Simulation
scene = load_scene({{"name": "small", "discretisation": {{"spacing": {spacing}}}, "time": {{"dt": 1e-3, "end": 10.0}},
                    "tank": {{"length": 0.8, "height": 0.6}}, "water": {{"depth": 0.4}},
                    "solver": {{"preconditioner": {pre!r}}}}})
t0 = time.perf_counter()
sim = Simulation(scene, frames=False)
sim.model.step(1e-3)
first = time.perf_counter() - t0
for _ in range(20):
    sim.model.step(1e-3)
t0 = time.perf_counter()
for _ in range({steps}):
    sim.model.step(1e-3)
per_step = (time.perf_counter() - t0) / {steps}
prof = cProfile.Profile()
prof.enable()
for _ in range(50):
    sim.model.step(1e-3)
prof.disable()
launches = sum(v[0] for k, v in pstats.Stats(prof).stats.items() if k[2] == "launch_kernel" and "kernel_impl" in k[0])
print(json.dumps({{"particles": sim.particles.count["total"], "first_step_s": first, "ms_per_step": 1e3 * per_step,
                  "launches_per_step": launches / 50, "cg_iterations": sim.model.last_cg_iterations}}))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--spacing", type=float, default=0.02)
    ap.add_argument("--steps", type=int, default=300)
    args = ap.parse_args()
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    print(f"{'preconditioner':15s} {'particles':>9s} {'model + first step, cold cache':>31s} "
          f"{'ms a step':>10s} {'launches a step':>16s} {'CG iterations':>14s}")
    for pre in ("jacobi", "multigrid"):
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, TI_OFFLINE_CACHE_FILE_PATH=cache)
            code = CHILD.format(root=root, spacing=args.spacing, pre=pre, steps=args.steps)
            out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
        r = json.loads(out.stdout.strip().splitlines()[-1])
        print(f"{pre:15s} {r['particles']:9d} {r['first_step_s']:29.1f} s {r['ms_per_step']:10.2f} "
              f"{r['launches_per_step']:16.1f} {r['cg_iterations']:14d}")


if __name__ == "__main__":
    main()
