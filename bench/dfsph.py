"""The peer of issue 7 target 3: SPlisHSPlasH's DFSPH on the dam break of bench/dam_break.py.

Runs under a Python that has the `pysplishsplash` package (not the project's .venv: `make bench-peer` makes
`.venv-peer` for it), so it imports nothing from taichi_mps. The geometry is bench/dam_break.py's: a
column a wide and 2a high against the left wall of a tank 4a long and 3a high, particles `spacing` apart
(particle radius spacing/2; a = 0.5 m, spacing 0.005 m: 100 x 200 = 20,000 fluid particles; the first row
and column 1.5 spacings from the walls, where SPlisHSPlasH's example puts them, against our half spacing:
the column is shifted by one spacing, 0.01 a). The solver
settings are those of SPlisHSPlasH's own 2D dam break (data/Scenes/DamBreakModel_2D.json: DFSPH, density
and divergence errors 0.1 %, CFL factor 1, steps up to 5 ms, volume-map walls of Bender et al. 2019,
its "standard" viscosity 0.01) without its surface tension and vorticity, which our model does not have.
The front is our `front` probe's rule (the fluid on the floor, walked from the left up to a gap).
The wall time is taken from the first step to the last (the volume map's construction, a setup cost, is
reported apart), with the time spent reading positions for the front subtracted.

The wheels bundle their own libGLdispatch, which segfaults on import where the system's libGLX loads
(this machine); the script then re-executes itself with the system's libGLdispatch preloaded.

Usage: python bench/dfsph.py [--threads 2] [--end 0.5] [--spacing 0.005] [--a 0.5] [--height 3] [--json]
       [--max-iterations 100] [--dt-max 0.005]
"""
import argparse
import json
import os
import sys
import tempfile
import time
from importlib import metadata

SYSTEM_GLDISPATCH = "/lib/x86_64-linux-gnu/libGLdispatch.so.0"

ap = argparse.ArgumentParser()
ap.add_argument("--threads", type=int, default=2)
ap.add_argument("--end", type=float, default=0.5, help="simulated seconds")
ap.add_argument("--spacing", type=float, default=0.005, help="particle spacing (twice SPlisHSPlasH's radius)")
ap.add_argument("--a", type=float, default=0.5, help="column width (m)")
ap.add_argument("--height", type=float, default=3.0, help="the tank's height in column widths")
ap.add_argument("--max-iterations", type=int, default=100, help="DFSPH's density and divergence solves")
ap.add_argument("--dt-max", type=float, default=0.005, help="the CFL step's largest value (s)")
ap.add_argument("--json", action="store_true", help="print one JSON line of results last")
args = ap.parse_args()

if os.path.exists(SYSTEM_GLDISPATCH) and SYSTEM_GLDISPATCH not in os.environ.get("LD_PRELOAD", ""):
    env = dict(os.environ, LD_PRELOAD=":".join(filter(None, [SYSTEM_GLDISPATCH, os.environ.get("LD_PRELOAD")])))
    os.execve(sys.executable, [sys.executable] + sys.argv, env)
os.environ["OMP_NUM_THREADS"] = str(args.threads)

import numpy as np  # noqa: E402
import pysplishsplash as sph  # noqa: E402

a, r = args.a, 0.5 * args.spacing
length, height = 4 * a, args.height * a
unit_box = os.path.join(os.path.dirname(sys.executable), "data", "models", "UnitBox.obj")
if not os.path.exists(unit_box):
    sys.exit(f"dfsph: no {unit_box} (the pysplishsplash package installs it beside its Python)")
cell = 16 / 3 * r                                   # the example's volume-map cell
scene = {
    "Configuration": {"pause": False, "stopAt": args.end, "sim2D": True, "particleRadius": r, "density0": 1000,
                      "simulationMethod": 4, "gravitation": [0, -9.81, 0], "cflMethod": 1, "cflFactor": 1,
                      "cflMaxTimeStepSize": args.dt_max, "maxIterations": args.max_iterations, "maxError": 0.1,
                      "maxIterationsV": args.max_iterations, "maxErrorV": 0.1, "enableDivergenceSolver": True,
                      "boundaryHandlingMethod": 2, "enablePartioExport": False, "enableVTKExport": False},
    "Materials": [{"id": "Fluid", "viscosityMethod": 1, "viscosity": 0.01}],
    "RigidBodies": [{"geometryFile": unit_box, "translation": [length / 2, height / 2, 0],
                     "rotationAxis": [1, 0, 0], "rotationAngle": 0, "scale": [length, height, 1],
                     "isDynamic": False, "isWall": True, "mapInvert": True, "mapThickness": 0.0,
                     "mapResolution": [round(length / cell), round(height / cell), 20]}],
    # the block's samples sit 2r apart from start + 2r: the first row and column 3r from the walls, where
    # SPlisHSPlasH's example puts them (at r, half a spacing as in our lattice, the walls' volume overlaps
    # them: the corner particles start at several m/s within the first millisecond and the run explodes)
    "FluidBlocks": [{"denseMode": 0, "start": [r, r, -1], "end": [a + 3 * r, 2 * a + 3 * r, 1],
                     "translation": [0, 0, 0], "scale": [1, 1, 1]}],
}

work = tempfile.mkdtemp(prefix="dfsph_")
scene_file = os.path.join(work, "dam_break_2d.json")
with open(scene_file, "w") as f:
    json.dump(scene, f)

marks, fronts, spent = [], {}, [0.0]


def front_on_floor(p, dp, gap=2.5):
    """taichi_mps.probes.front_position's rule, restated (this script runs without taichi_mps): the particles
    within 2 dp of the floor sorted by x and walked from the left up to the first gap over 2.5 dp, plus dp/2."""
    x = np.sort(p[p[:, 1] < 2 * dp, 0])
    gaps = np.flatnonzero(np.diff(x) > gap * dp)
    return float(x[gaps[0]] if gaps.size else x[-1]) + 0.5 * dp


def on_step():
    w = time.perf_counter()
    t = sph.TimeManager.getCurrent().getTime()
    marks.append((w, t))
    target = round(0.1 * (len(fronts) + 1), 3)
    if t >= target - 1e-9:
        fluid = sph.Simulation.getCurrent().getFluidModel(0)
        p = np.array([fluid.getPosition(i) for i in range(fluid.numActiveParticles())])
        outside = int(np.sum((p[:, 0] < 0) | (p[:, 0] > length) | (p[:, 1] < 0)))
        fronts[target] = {"t": t, "front_over_a": front_on_floor(p, args.spacing) / a,
                          "rightmost_over_a": float(p[:, 0].max()) / a, "outside": outside,
                          "fluid": int(fluid.numActiveParticles())}
    spent[0] += time.perf_counter() - w


base = sph.Exec.SimulatorBase()
base.init(["dfsph", "--no-gui", "--no-initial-pause", "--no-cache", "--output-dir", work, scene_file],
          "taichi_mps bench")
base.setTimeStepCB(on_step)
start = time.perf_counter()
base.run()
(w0, t0), (w1, t1) = marks[0], marks[-1]
wall = w1 - w0 - spent[0]
steps = len(marks) - 1
last = fronts[max(fronts)] if fronts else {}
result = {"peer": "SPlisHSPlasH DFSPH", "version": metadata.version("pysplishsplash"), "threads": args.threads,
          "fluid": last.get("fluid"), "simulated_s": t1 - t0, "wall_s": wall, "steps": steps,
          "wall_per_simulated_s": wall / (t1 - t0), "ms_per_step": wall / steps * 1e3, "setup_s": w0 - start,
          "fronts": fronts}
print(f"DFSPH: {result['fluid']} fluid particles, {args.threads} threads; {t1 - t0:.3f} s of flow in {wall:.1f} s: "
      f"{result['wall_per_simulated_s']:.0f} s of wall time per simulated second; {steps} steps, "
      f"{result['ms_per_step']:.1f} ms a step; setup (volume map) {result['setup_s']:.1f} s")
print("DFSPH: front x/a at t = " + ", ".join(f"{k:g}" for k in fronts) + " s: "
      + ", ".join(f"{v['front_over_a']:.3f}" for v in fronts.values())
      + "; the rightmost particle's x/a: " + ", ".join(f"{v['rightmost_over_a']:.3f}" for v in fronts.values())
      + f"; particles outside the tank at the end: {last.get('outside')}")
if args.json:
    print(json.dumps(result))
