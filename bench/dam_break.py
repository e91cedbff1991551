"""Issue 7 target 3: wall time per simulated second of a 20,000-particle 2D dam break.

The geometry of scenes/dam_break.yaml scaled up (a column a = 0.5 m wide and 2a high in a tank 4a long,
dp = 0.005: 100 x 200 = 20,000 fluid particles), dt = 2e-4 s (Courant number below 0.2 at the front's
sqrt(2 g 2a) = 4.4 m/s), 0.5 s of flow, no output beyond the gauges, compile time excluded (one warm-up
step first). The peer figures (SPlisHSPlasH's DFSPH about 50 s per simulated second on 2 cores) come
from the issue; `pysplishsplash` 2.19.0 segfaults on import on this machine, so it is not run here.

Usage: python bench/dam_break.py [--threads 2] [--preconditioner jacobi|multigrid] [--end 0.5]
"""
import argparse
import time

import common  # noqa: F401  (pins numpy's BLAS threads)

ap = argparse.ArgumentParser()
ap.add_argument("--threads", type=int, default=2)
ap.add_argument("--preconditioner", choices=["jacobi", "multigrid"], default="multigrid")
ap.add_argument("--end", type=float, default=0.5)
ap.add_argument("--dt", type=float, default=2e-4)
args = ap.parse_args()

from taichi_mps.config import load_scene  # noqa: E402
from taichi_mps.simulation import Simulation  # noqa: E402

a = 0.5
scene = load_scene({"name": "bench_dam_break", "discretisation": {"spacing": 0.005},
                    "time": {"dt": args.dt, "end": args.end}, "tank": {"length": 4 * a, "height": 3 * a},
                    "water": {"blocks": [{"x": [0.0, a], "y": [0.0, 2 * a]}]},
                    "solver": {"preconditioner": args.preconditioner},
                    "gauges": [{"name": "front", "type": "front"}], "output": {"interval": 0.01}})
sim = Simulation(scene, threads=args.threads, frames=False)
t = time.perf_counter()
sim.run(steps=1)
compile_s = time.perf_counter() - t
t = time.perf_counter()
status = sim.run()
wall = time.perf_counter() - t
simulated = sim.time - args.dt
front = sim.histories()["front"][-1]
print(f"particles: {sim.particles.count}; {args.preconditioner}, {args.threads} threads; status {status}")
print(f"first step (compile) {compile_s:.1f} s; {simulated:.3f} s of flow in {wall:.1f} s: "
      f"{wall / simulated:.0f} s of wall time per simulated second ({wall / (sim.model.step_count - 1) * 1e3:.1f} "
      f"ms a step); front at x/a = {front / a:.2f}")
