"""Forced roll of the paper's box at several amplitudes: added inertia and damping against the BEM values.

The scene of tests/test_bodies.py::test_forced_roll_added_inertia_and_damping_against_potential_flow
(T = 0.8 s, 0.9 m of water, 2.1 m tank with 0.5 m sponges, multigrid), 6 s, analysed from 1.6 s
(the README's figures; a 20-period record: --end 16).
Usage: python bench/forced_roll.py [--spacing 0.02] [--dt 0.002] [--period 0.8] 1 2.5 5 10
"""
import argparse
import tempfile
from pathlib import Path

import common  # noqa: F401  (pins numpy's BLAS threads)

ap = argparse.ArgumentParser()
ap.add_argument("amplitudes", type=float, nargs="+", help="roll amplitudes in degrees")
ap.add_argument("--spacing", type=float, default=0.02)
ap.add_argument("--dt", type=float, default=0.002)
ap.add_argument("--period", type=float, default=0.8)
ap.add_argument("--end", type=float, default=6.0)
args = ap.parse_args()

from taichi_mps.config import load_scene  # noqa: E402
from taichi_mps.roll_analysis import analyze_bodies  # noqa: E402
from taichi_mps.simulation import Simulation  # noqa: E402

for amp in args.amplitudes:
    scene = load_scene({"name": "forced", "discretisation": {"spacing": args.spacing},
                        "time": {"dt": args.dt, "end": args.end},
                        "tank": {"length": 2.1, "height": 1.2}, "water": {"depth": 0.9},
                        "sponges": [{"side": "left", "length": 0.5, "strength": 10},
                                    {"side": "right", "length": 0.5, "strength": 10}],
                        "bodies": [{"name": "box", "size": [0.3, 0.1], "center": [1.05, 0.9], "density": 500,
                                    "inertia": 0.36, "motion": {"dof": "roll", "amplitude": amp,
                                                                "period": args.period, "ramp_periods": 1}}],
                        "solver": {"preconditioner": "multigrid"}, "output": {"interval": 0.004}})
    with tempfile.TemporaryDirectory() as tmp:
        sim = Simulation(scene, out_dir=tmp, frames=False)
        sim.run()
        sim.close()
        r = analyze_bodies(Path(tmp), scene, start=2 * args.period)["box"]["forced"]
    pf = r["potential_flow"]
    print(f"amplitude {amp:5.2f} deg: a44 {r['added_inertia']:.4f} kg m^2 ({r['added_inertia_error']:+.1%} "
          f"against {pf['added_inertia']:.4f}), b44 {r['damping']:.3f} N m s (radiation {pf['damping']:.3f})", flush=True)
