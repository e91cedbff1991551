"""The paper's box rolling freely 1.05 m from the wave-maker, the paddle rigid or absorbing (issue 47).

The box of ``scenes/box_in_waves.yaml`` (0.3 x 0.1 m, I = 0.36 kg m^2, h = 0.9 m) starts from a heel and
rolls freely; the paddle makes no wave. With the paper's rigid paddle the waves the roll radiates come
back from it and drive the box again; an absorbing paddle (``wavemaker.absorption``, its gains set at
``--period``, the roll's period) should take them out, so that the roll decays cycle after cycle as in open
water. The open-water reference is the same box with sponges at both ends, the paddle removed
(``open``). Prints each run's successive roll peaks (the largest |roll| between zero crossings), each
cycle's amplitude (two successive peaks' mean) and whether one grows after ``--from`` seconds.

    python bench/free_roll_absorption.py [--spacing 0.02] [--end 10] [--heel 5] [--period 1.05]
                                         [--cases rigid absorbing open]
"""
import argparse
import math
import tempfile
from pathlib import Path

import common  # noqa: F401  (pins numpy's BLAS threads, puts the package on the path)
import numpy as np

from taichi_mps.run.simulation import Simulation
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.theory.waves import PistonMotion

ap = argparse.ArgumentParser()
ap.add_argument("--spacing", type=float, default=0.02)
ap.add_argument("--end", type=float, default=10.0)
ap.add_argument("--heel", type=float, default=5.0)
ap.add_argument("--period", type=float, default=1.05, help="the absorbing paddle's design period (the roll's)")
ap.add_argument("--from", dest="t_from", type=float, default=4.0, help="regrowth looked for after this time")
ap.add_argument("--cases", nargs="+", default=["rigid", "absorbing", "open"])
args = ap.parse_args()

ROOT = Path(__file__).resolve().parents[1]
dp = args.spacing
BASE = {"discretisation.spacing": dp, "time.dt": 0.1 * dp, "time.end": args.end, "output.interval": 0.01,
        "bodies[0].initial_roll_deg": args.heel, "wavemaker.period": args.period,
        "wavemaker.height": max(0.029, 2 * dp)}


def roll_history(case: str):
    over = dict(BASE)
    if case == "absorbing":
        over["wavemaker.absorption"] = True
    scene = load_scene(ROOT / "scenes" / "box_in_waves.yaml", over)
    if case == "open":           # no paddle: sponges of 1.0 m at both ends, the box as far from each as before
        data = scene.model_dump(mode="json")
        data.pop("wavemaker")
        data["sponges"] = [{"side": "left", "length": 1.0, "strength": 10.0}] + data["sponges"]
        data["bodies"][0]["center"][0] += 1.0
        data["bodies"][0]["center_of_gravity"][0] += 1.0
        scene = load_scene(data)
    with tempfile.TemporaryDirectory() as tmp:
        sim = Simulation(scene, out_dir=tmp, frames=False)
        if sim.model.paddle is not None:           # the paddle makes no wave: only the rigid face or the absorber
            still = PistonMotion(args.period, 0.0, scene.water.depth, 0.0, scene.physics.gravity)
            sim.model.piston = still
            sim.model.paddle.set_motion(still, scene.wavemaker)
        status = sim.run()
        h = sim.body_histories()["box"]
    return status, np.asarray(h["t"]), np.asarray(h["theta_deg"])


def peaks(t, theta):
    """The largest |roll| of each half cycle (between zero crossings of the roll), at its time."""
    crossings = np.flatnonzero(np.sign(theta[1:]) != np.sign(theta[:-1])) + 1
    edges = [0, *crossings, len(theta)]
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        if b > a:
            i = a + int(np.argmax(np.abs(theta[a:b])))
            out.append((float(t[i]), float(abs(theta[i]))))
    return out


def cycles(p):
    """Each full cycle's amplitude: the mean of two successive half-cycle peaks (a port and a starboard
    one, so that a small mean heel cancels), at the mean of their times."""
    return [(0.5 * (p[k][0] + p[k + 1][0]), 0.5 * (p[k][1] + p[k + 1][1])) for k in range(0, len(p) - 1, 2)]


for case in args.cases:
    status, t, theta = roll_history(case)
    p = peaks(t, theta)
    c = cycles(p)
    late = [(tc, a) for tc, a in c if tc >= args.t_from]
    grows = [(c[k + 1][0], c[k][1], c[k + 1][1]) for k in range(len(c) - 1)
             if c[k][0] >= args.t_from and c[k + 1][1] > c[k][1]]
    ratios = [c[k + 1][1] / c[k][1] for k in range(len(c) - 1)]
    print(f"{case:10s} dp = {dp}: {status}; half-cycle peaks (t s:|roll| deg): "
          + " ".join(f"{ti:.2f}:{a:.3f}" for ti, a in p))
    print(f"{case:10s} cycle amplitudes: " + " ".join(f"{tc:.2f}:{a:.3f}" for tc, a in c)
          + "; ratios " + " ".join(f"{r:.3f}" for r in ratios))
    print(f"{case:10s} after {args.t_from} s: last cycle {late[-1][1] if late else math.nan:.3f} deg at "
          f"{late[-1][0] if late else math.nan:.2f} s; {len(grows)} cycles larger than the one before"
          + (f" (first at {grows[0][0]:.2f} s: {grows[0][1]:.3f} -> {grows[0][2]:.3f} deg)" if grows else ""))
