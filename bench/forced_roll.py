"""Forced motion of the paper's box at several amplitudes: added inertia and damping against potential
flow (taichi_mps.theory.potential_flow; for roll, docs/validation/references.md's BEM values agree within 1 % in a44).

The scene of tests/validation/test_bodies.py::test_forced_roll_added_inertia_and_damping_against_potential_flow
(T = 0.8 s, 0.9 m of water, 2.1 m tank with 0.5 m sponges, multigrid), 6 s, analysed from 1.6 s
(the README's figures; a 20-period record: --end 16).  ``--dof heave`` amplitudes are in metres;
``--tank 4.1 --sponge 1.0`` the longer tank; ``--windows`` adds fits over sub-windows of the record.
Usage: python bench/forced_roll.py [--dof roll|heave|surge] [--spacing 0.02] [--dt 0.002] [--period 0.8]
       [--tank 2.1] [--sponge 0.5] [--windows] 1 2.5 5 10
"""
import argparse
import tempfile
from pathlib import Path

import common  # noqa: F401  (pins numpy's BLAS threads)

ap = argparse.ArgumentParser()
ap.add_argument("amplitudes", type=float, nargs="+", help="amplitudes: degrees for roll, metres for heave and surge")
ap.add_argument("--dof", choices=["roll", "heave", "surge"], default="roll")
ap.add_argument("--spacing", type=float, default=0.02)
ap.add_argument("--dt", type=float, default=0.002)
ap.add_argument("--period", type=float, default=0.8)
ap.add_argument("--end", type=float, default=6.0)
ap.add_argument("--tank", type=float, default=2.1, help="tank length, m (the box at its middle)")
ap.add_argument("--sponge", type=float, default=0.5, help="length of each end sponge, m")
ap.add_argument("--lattice", choices=["square", "hexagonal"], default="square")
ap.add_argument("--windows", action="store_true", help="also fit 1.6-2.8, 1.6-3.4, 2.4-4.0 and 3.4-6.0 s")
args = ap.parse_args()

from taichi_mps.scene_checks.problems import load_scene  # noqa: E402
from taichi_mps.analysis.bodies import analyze_bodies  # noqa: E402
from taichi_mps.run.simulation import Simulation  # noqa: E402

unit = "deg" if args.dof == "roll" else "m"
for amp in args.amplitudes:
    scene = load_scene({"name": "forced", "discretisation": {"spacing": args.spacing, "lattice": args.lattice},
                        "time": {"dt": args.dt, "end": args.end},
                        "tank": {"length": args.tank, "height": 1.2}, "water": {"depth": 0.9},
                        "sponges": [{"side": "left", "length": args.sponge, "strength": 10},
                                    {"side": "right", "length": args.sponge, "strength": 10}],
                        "bodies": [{"name": "box", "size": [0.3, 0.1], "center": [0.5 * args.tank, 0.9],
                                    "density": 500, "inertia": 0.36,
                                    "motion": {"dof": args.dof, "amplitude": amp, "period": args.period,
                                               "ramp_periods": 1}}],
                        "solver": {"preconditioner": "multigrid"}, "output": {"interval": 0.004}})
    windows = [(2 * args.period, None)]
    if args.windows:
        windows += [(1.6, 2.8), (1.6, 3.4), (2.4, 4.0), (3.4, 6.0)]
    with tempfile.TemporaryDirectory() as tmp:
        sim = Simulation(scene, out_dir=tmp, frames=False)
        sim.run()
        sim.close()
        for start, end in windows:
            r = analyze_bodies(Path(tmp), scene, start=start, end=end)["box"]["forced"]
            pf = r["potential_flow"]
            print(f"{args.dof} amplitude {amp:g} {unit}, window {r['window'][0]:.2f}-{r['window'][1]:.2f} s: "
                  f"added {r['added_inertia']:.4g} ({r['added_inertia_error']:+.1%} against {pf['added_inertia']:.4g}), "
                  f"damping {r['damping']:.4g} ({r['damping'] / pf['damping']:.2f}x radiation {pf['damping']:.4g})",
                  flush=True)
