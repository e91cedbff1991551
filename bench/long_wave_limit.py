"""Is the scene check's long-wave rule ``sqrt(g h) dt / dp <= 1`` a stability limit of this step, or an
accuracy habit? (issue 46, part 2). Runs past it with the check bypassed (the scene is validated at a
legal dt, then only its dt is replaced) and reports what each step does:

* still water, the paper-size tank at ``--spacing`` (default 0.01), ``--still-end`` s: the largest fluid
  speed at the end over ``sqrt(g h)``, and whether the run completed;
* the paper's wave (``scenes/wave_making.yaml``: T = 0.8 s, H = 0.029 m, h = 0.9 m) at ``--wave-spacing``
  (default 0.0125), ``--wave-end`` s: the wave height and period at x = 2 m against the target (analyze's
  zero-crossing statistics at x = 1.05 m, from the wave's arrival plus a period), the first step 0.1 dp s
  and then the factors of at least 1.

    python bench/long_wave_limit.py [--factors 0.3 1 1.5 2 3] [--spacing 0.01] [--wave-spacing 0.0125]

``--factors``: each dt as a multiple of the long-wave limit ``dp / sqrt(g h)``.
"""
import argparse
import math
import tempfile
import time
from pathlib import Path

import common  # noqa: F401  (pins numpy's BLAS threads, puts the package on the path)
import numpy as np

from common import paper_tank
from taichi_mps.analysis.run import analyze_run
from taichi_mps.geometry.lattice import FLUID
from taichi_mps.run.simulation import Simulation
from taichi_mps.scene_checks.problems import load_scene

ap = argparse.ArgumentParser()
ap.add_argument("--factors", type=float, nargs="+", default=[0.3, 1.0, 1.5, 2.0, 3.0])
ap.add_argument("--spacing", type=float, default=0.01)
ap.add_argument("--still-end", type=float, default=3.0)
ap.add_argument("--wave-spacing", type=float, default=0.0125)
ap.add_argument("--wave-end", type=float, default=6.0)
ap.add_argument("--cases", nargs="+", default=["still", "wave"])
args = ap.parse_args()
ROOT = Path(__file__).resolve().parents[1]


def with_dt(scene, dt):
    """The scene with only its step replaced (past the check's rule: nothing re-validates it)."""
    return scene.model_copy(update={"time": scene.time.model_copy(update={"dt": dt})})


def limit(scene):
    return scene.spacing / math.sqrt(scene.physics.gravity * scene.water.depth)


if "still" in args.cases:
    base = paper_tank(args.spacing)
    base = base.model_copy(update={"time": base.time.model_copy(update={"end": args.still_end})})
    c = math.sqrt(base.physics.gravity * base.water.depth)
    print(f"still water, dp = {base.spacing}, h = {base.water.depth} m, long-wave limit dt = {limit(base) * 1e3:.2f} ms")
    for f in args.factors:
        scene = with_dt(base, f * limit(base))
        sim = Simulation(scene, frames=False)
        t0 = time.perf_counter()
        status = sim.run()
        st = sim.state()
        fl = st["kind"] == FLUID
        vmax = float(np.linalg.norm(st["velocity"][fl], axis=1).max()) if status == "completed" else math.nan
        print(f"  dt = {f:.2f} x limit = {scene.time.dt * 1e3:6.2f} ms: {status:9s} max speed {vmax / c:.4f} sqrt(gh) "
              f"at t = {sim.time:.2f} s; {sim.steps} steps, {time.perf_counter() - t0:.0f} s"
              + (f"; {sim.diagnosis}" if sim.diagnosis else ""))

if "wave" in args.cases:
    base = load_scene(ROOT / "scenes" / "wave_making.yaml",
                      {"discretisation.spacing": args.wave_spacing, "time.dt": 0.1 * args.wave_spacing,
                       "time.end": args.wave_end, "output.interval": 0.01})
    print(f"the paper's wave, dp = {base.spacing}, T = {base.wavemaker.period} s, H = {base.wavemaker.height} m, "
          f"long-wave limit dt = {limit(base) * 1e3:.2f} ms; at x = 1.05 m, from the wave's arrival")
    for f in [0.1 * args.wave_spacing / limit(base)] + [f for f in args.factors if f >= 1.0]:
        scene = with_dt(base, f * limit(base))
        with tempfile.TemporaryDirectory() as tmp:
            sim = Simulation(scene, out_dir=tmp, frames=False)
            t0 = time.perf_counter()
            status = sim.run()
            wall = time.perf_counter() - t0
            g = analyze_run(tmp, scene).gauges.get("g105") if status == "completed" else None
        h = g.get("height") if g and g.get("waves") else math.nan
        T = g.get("period") if g and g.get("waves") else math.nan
        print(f"  dt = {f:.2f} x limit = {scene.time.dt * 1e3:6.2f} ms: {status:9s} H/H_target {h / base.wavemaker.height:.3f}, "
              f"T/T_target {T / base.wavemaker.period:.4f}; {sim.steps} steps, {wall:.0f} s"
              + (f"; {sim.diagnosis}" if sim.diagnosis else ""))
