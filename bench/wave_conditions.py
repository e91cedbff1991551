"""The piston wave-maker away from the paper's condition: deep water and a long period at coarse spacing.

Issue 3 asks that the wave maker hold its accuracy from T = 0.6 to 1.5 s, in intermediate and deep
water.  The test suite checks one condition (T = 1.0 s, h = 0.3 m, kh = 1.37: tests/validation/test_wave_tank.py);
this script runs the two ends of the range, each in its own tank sized to its wavelength (gauges about
one wavelength from the paddle, a pair a quarter wavelength apart for the reflection, a beach under a
sponge about a wavelength long), and prints period, height, phase against linear theory and reflection:

    python bench/wave_conditions.py [--only deep|long|long_sponge] [--threads N] [--out DIR]

Every condition keeps H/dp = 4 (as the test's) and the long-wave Courant number
``sqrt(g h) dt / dp`` near 0.2.
"""
import argparse
import json
import math
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from taichi_mps.analysis.run import analyze_run  # noqa: E402
from taichi_mps.scene_checks.problems import load_scene  # noqa: E402
from taichi_mps.run.simulation import Simulation  # noqa: E402
from taichi_mps.theory.waves import group_velocity, wavenumber  # noqa: E402

G = 9.81


def condition(name, period, depth, height, spacing, dt, end, tank_length, beach_start, beach_slope,
              sponge_length, gauges):
    return name, {
        "name": f"waves_{name}", "physics": {"gravity": G},
        "discretisation": {"spacing": spacing}, "time": {"dt": dt, "end": end},
        "solver": {"preconditioner": "multigrid"},
        "tank": {"length": tank_length, "height": depth + 0.15}, "water": {"depth": depth},
        "wavemaker": {"period": period, "height": height, "ramp_periods": 1},
        "beach": {"start": beach_start, "slope": beach_slope},
        "sponges": [{"side": "right", "length": sponge_length, "strength": 10.0}],
        "gauges": [{"name": f"g{i}", "type": "elevation", "x": x} for i, x in enumerate(gauges)],
        "output": {"interval": 0.01}}


CONDITIONS = dict([
    # deep water: L = 0.561 m, kh = 3.36 (> pi), H/L = 0.043; gauges 0.45 / 0.59 m (a quarter L apart)
    condition("deep", period=0.6, depth=0.3, height=0.024, spacing=0.006, dt=6e-4, end=8.0,
              tank_length=1.8, beach_start=1.2, beach_slope=0.5, sponge_length=0.6, gauges=[0.45, 0.59]),
    # long period: L = 2.34 m, kh = 0.80 (towards shallow water), H/L = 0.017; gauges 1.0 / 1.585 m
    condition("long", period=1.5, depth=0.3, height=0.04, spacing=0.01, dt=1e-3, end=12.0,
              tank_length=4.6, beach_start=3.4, beach_slope=0.3, sponge_length=1.6, gauges=[1.0, 1.585]),
    # the same long wave with a sponge of about one wavelength (2.4 m, from 3.0 m as above) over the beach
    condition("long_sponge", period=1.5, depth=0.3, height=0.04, spacing=0.01, dt=1e-3, end=12.0,
              tank_length=5.4, beach_start=4.2, beach_slope=0.3, sponge_length=2.4, gauges=[1.0, 1.585]),
])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", choices=sorted(CONDITIONS))
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default="renders/bench_wave_conditions")
    args = ap.parse_args()
    rows = []
    for name, spec in CONDITIONS.items():
        if args.only and name != args.only:
            continue
        scene = load_scene(spec)
        w = scene.wavemaker
        k = wavenumber(w.period, scene.water.depth, G)
        out = os.path.join(args.out, name)
        sim = Simulation(scene, out_dir=out, frames=False, threads=args.threads)
        n = sim.particles.count
        t_start = time.perf_counter()
        status = sim.run()
        wall = time.perf_counter() - t_start
        sim.close()
        result = analyze_run(out, scene)
        print(f"\n{name}: T = {w.period} s, h = {scene.water.depth} m, H = {w.height} m, L = {2 * math.pi / k:.3f} m, "
              f"kh = {k * scene.water.depth:.2f}, H/L = {w.height * k / (2 * math.pi):.3f}, dp = {scene.discretisation.spacing}, "
              f"{n['fluid']} fluid / {n['total']} particles, {status}, {wall:.0f} s wall, "
              f"group velocity {group_velocity(w.period, scene.water.depth, G):.3f} m/s")
        for g, e in result["gauges"].items():
            if not e["waves"]:
                print(f"  {g} x = {e['x']}: no waves in the window {e['window']}")
                continue
            print(f"  {g} x = {e['x']} m, window {e['window'][0]:.2f}-{e['window'][1]:.2f} s, {e['waves']} waves: "
                  f"T = {e['period']:.4f} s ({100 * e['period_error']:+.1f} %), H = {e['height']:.4f} m "
                  f"({100 * e['height_error']:+.1f} %), phase {e['phase_lag_periods']:+.3f} T")
        refl = result.get("reflection", {})
        if "reflection_coefficient" in refl:
            print(f"  reflection {refl['reflection_coefficient']:.3f} (gauges {refl['gauges']}, window "
                  f"{refl['window'][0]:.2f}-{refl['window'][1]:.2f} s)")
        rows.append({"condition": name, "status": status, "wall_s": wall, **result})
    with open(os.path.join(args.out, "wave_conditions.json"), "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
