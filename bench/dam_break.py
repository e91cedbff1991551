"""Issue 7 target 3: wall time per simulated second of a 20,000-particle 2D dam break.

The geometry of scenes/dam_break.yaml scaled up (a column a = 0.5 m wide and 2a high in a tank 4a long,
dp = 0.005: 100 x 200 = 20,000 fluid particles), dt = 2e-4 s (Courant number below 0.2 at the front's
sqrt(2 g 2a) = 4.4 m/s), 0.5 s of flow, no output beyond the gauges, compile time excluded (one warm-up
step first). The peer figures of the issue (SPlisHSPlasH's DFSPH about 50 s per simulated second on 2 cores)
are measured in the same run with --peer PYTHON, a Python that has the `pysplishsplash` package
(`make bench-peer` makes `.venv-peer` and passes it): bench/dfsph.py runs the same geometry with DFSPH on
the same threads after our runs, and the ratios are printed last. DFSPH's step is
`cflFactor * 0.4 * diameter / |v + a dt|` with cflFactor 1 (its example's), a Courant number of 0.4 in our
units (its diameter is our dp), so `--courant 0.4` is the like-for-like adaptive run (`make bench-peer`).

The tank is 3a high (--height): the run-up on the far wall leaves it over the top at about t = 0.75 s,
so a run with --end past that stops there as diverging, with that diagnosis (printed), unless the tank
is taller.  --tolerance sets the PPE's CG
tolerance (the scenes' 1e-8 of ||b|| by default).

With --step both (the default) the run is made twice in the same process: with the fixed step, then
with the adaptive, Courant-limited step (time.adaptive, Courant number 0.2, --dt-max the largest step),
so the two are compared on the same machine state.

Usage: python bench/dam_break.py [--threads 2] [--arch cpu|cuda] [--preconditioner jacobi|multigrid] [--end 0.5]
       [--step fixed|adaptive|both] [--dt 2e-4] [--dt-max 2e-3] [--courant 0.2] [--spacing 0.005]
       [--height 3] [--tolerance 1e-8] [--peer PYTHON]
"""
import argparse
import json
import os
import subprocess
import sys
import time

import common  # noqa: F401  (pins numpy's BLAS threads)
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("--threads", type=int, default=2)
ap.add_argument("--arch", choices=["cpu", "cuda", "vulkan"], default="cpu", help="our runs' backend (DFSPH: CPU)")
ap.add_argument("--preconditioner", choices=["jacobi", "multigrid"], default="multigrid")
ap.add_argument("--end", type=float, default=0.5)
ap.add_argument("--dt", type=float, default=2e-4, help="the fixed step")
ap.add_argument("--dt-max", type=float, default=2e-3, help="the adaptive step's largest value")
ap.add_argument("--step", choices=["fixed", "adaptive", "both"], default="both")
ap.add_argument("--courant", type=float, default=0.2, help="the adaptive step's Courant number")
ap.add_argument("--spacing", type=float, default=0.005, help="particle spacing (0.005: 20,000 fluid particles)")
ap.add_argument("--height", type=float, default=3.0, help="the tank's height in column widths a (3: 1.5 m)")
ap.add_argument("--tolerance", type=float, default=None,
                help="the PPE's CG tolerance (relative to ||b||; default the scenes' 1e-8)")
ap.add_argument("--peer", metavar="PYTHON", help="a Python with pysplishsplash: run bench/dfsph.py with it too")
args = ap.parse_args()

from taichi_mps.scene_checks.problems import load_scene  # noqa: E402
from taichi_mps.run.simulation import Simulation  # noqa: E402

a = 0.5
spacing = args.spacing


def run(adaptive: bool):
    dt = args.dt_max if adaptive else args.dt
    scene = load_scene({"name": "bench_dam_break", "discretisation": {"spacing": spacing},
                        "time": {"dt": dt, "end": args.end, "adaptive": adaptive, "courant": args.courant},
                        "tank": {"length": 4 * a, "height": args.height * a},
                        "water": {"blocks": [{"x": [0.0, a], "y": [0.0, 2 * a]}]},
                        "solver": {"preconditioner": args.preconditioner,
                                   **({} if args.tolerance is None else {"tolerance": args.tolerance})},
                        "gauges": [{"name": "front", "type": "front"}], "output": {"interval": 0.01}})
    sim = Simulation(scene, arch=args.arch, threads=args.threads, frames=False)
    courant = []
    sim.add_callback(lambda s: courant.append(s.model.last_courant))
    t = time.perf_counter()
    sim.run(steps=1)
    compile_s = time.perf_counter() - t
    first = sim.time
    t = time.perf_counter()
    status = sim.run()
    wall = time.perf_counter() - t
    simulated = sim.time - first
    h = sim.histories()
    steps = sim.model.step_count - 1
    its = sim._cg_iterations[1:]
    label = f"adaptive {args.courant}" if adaptive else "fixed"
    print(f"{label:12s}: particles {sim.particles.count['fluid']} fluid; {args.preconditioner}, "
          f"tolerance {scene.solver.tolerance:.0e}, {args.threads} threads; "
          f"status {status}; first step (compile) {compile_s:.1f} s")
    print(f"{label:12s}: {simulated:.3f} s of flow in {wall:.1f} s: {wall / simulated:.0f} s of wall time per simulated "
          f"second; {steps} steps, {wall / steps * 1e3:.1f} ms a step, {sum(its) / len(its):.1f} CG iterations; "
          f"front at x/a = {h['front'][-1] / a:.2f}; Courant number after a step: median {np.median(courant):.3f}, "
          f"largest {max(courant):.3f}"
          + (f"; dt {min(sim._dt_taken):.3g}-{max(sim._dt_taken):.3g} s" if adaptive else ""))
    if status != "completed":
        print(f"{label:12s}: {status}: {sim.diagnosis}")
    fronts = {round(t_, 3): f / a for t_, f in zip(h["t"], h["front"])}
    print(f"{label:12s}: front x/a at t = 0.1, 0.2, 0.3, 0.4, 0.5 s: "
          + ", ".join(f"{fronts.get(t_, float('nan')):.3f}" for t_ in (0.1, 0.2, 0.3, 0.4, 0.5)))
    return wall / simulated


def run_peer(python: str) -> float:
    """bench/dfsph.py under ``python``, same geometry, threads and end time; its wall time per simulated second."""
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "dfsph.py")
    cmd = [python, script, "--threads", str(args.threads), "--end", str(args.end), "--spacing", str(spacing),
           "--a", str(a), "--height", str(args.height), "--json"]
    out = subprocess.run(cmd, capture_output=True, text=True)
    lines = out.stdout.strip().splitlines()
    if out.returncode != 0 or not lines or not lines[-1].startswith("{"):
        sys.exit(f"peer run failed (exit {out.returncode}): {' '.join(cmd)}\n{out.stderr[-2000:]}")
    for line in lines:
        if line.startswith("DFSPH:"):
            print(line)
    return json.loads(lines[-1])["wall_per_simulated_s"]


modes = {"fixed": [False], "adaptive": [True], "both": [False, True]}[args.step]
rates = [run(m) for m in modes]
if len(rates) == 2:
    print(f"adaptive step: {rates[0] / rates[1]:.2f}x less wall time per simulated second than the fixed step")
if args.peer:
    peer = run_peer(args.peer)
    for m, rate in zip(modes, rates):
        label = f"adaptive {args.courant}" if m else "fixed"
        print(f"{label:12s}: {rate:.0f} s per simulated second against DFSPH's {peer:.0f}: "
              + (f"{peer / rate:.2f}x faster" if rate < peer else f"{rate / peer:.2f}x slower")
              + " (issue 7 target: 2x faster)")
