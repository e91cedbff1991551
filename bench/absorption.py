"""How much of a wave arriving from the tank the paddle sends back: active absorption against the rigid paddle.

For each period, three runs of one tank (regular waves from a piston or flap, a reflecting far wall):

  (a) a sponge at the far end, the absorbing paddle: the wave the paddle makes on its own;
  (b) no sponge, the absorbing paddle;
  (c) no sponge, the rigid paddle (the paper's).

The Goda-Suzuki split of two gauges near the paddle (the first 0.6 h or 0.3 L from it, clear of its
near field; ``analysis.waves.goda_suzuki_split``) over the last ``--window`` periods gives
complex incident and reflected amplitudes at x = 0; the wave the paddle re-reflects is what (b) and (c)
send towards the far wall beyond what (a) sends, over what comes back:

    |R_paddle| = |a_I(b or c) - a_I(a)| / |a_R(b or c)|

(the gauges near the paddle keep the damping and the delay between the two small; the rigid paddle's
value, which should be 1, is the check on the method).

Also the first gauge's wave height against the target in (b). Usage:

    python bench/absorption.py                          # T = 0.7, 1.0, 1.6 s at h = 0.9 m, dp = 0.02
    python bench/absorption.py --periods 0.8 --depth 0.5 --length 4 --spacing 0.0125 --paddle flap
"""
import argparse
import csv
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_mps.analysis.waves import goda_suzuki_split, wave_statistics  # noqa: E402
from taichi_mps.theory.waves import group_velocity, wavenumber  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--periods", type=float, nargs="+", default=[0.7, 1.0, 1.6])
ap.add_argument("--depth", type=float, default=0.9)
ap.add_argument("--spacing", type=float, default=0.02)
ap.add_argument("--steepness", type=float, default=0.02, help="H / L of the target wave (at least 2.5 spacings)")
ap.add_argument("--lengths", type=float, default=2.5, help="tank length in wavelengths (at least 3 m)")
ap.add_argument("--length", type=float, default=None, help="tank length, m (instead of --lengths)")
ap.add_argument("--paddle", choices=["piston", "flap"], default="piston")
ap.add_argument("--record", type=float, default=None, help="periods of record (default: long enough for the far "
                "wall's reflection to come back from the paddle past the gauges twice, the window after)")
ap.add_argument("--window", type=float, default=6.0, help="periods analysed at the record's end")
ap.add_argument("--threads", type=int, default=2)
args = ap.parse_args()


def run(scene: dict, out: Path) -> dict:
    path = out.parent / (out.name + ".yaml")
    path.write_text(yaml.safe_dump(scene))
    subprocess.run([sys.executable, "-m", "taichi_mps.cli", "run", str(path), "--out", str(out), "--no-frames",
                    "--quiet", "--threads", str(args.threads)], check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    with open(out / "gauges.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


print(f"{args.paddle}, h = {args.depth} m, dp = {args.spacing} m, H/L = {args.steepness}; "
      f"window: the last {args.window:g} periods")
print(f"{'T s':>5} {'kh':>5} {'L m':>5} {'tank m':>6} {'end s':>6} {'H_I(a)/H':>9} {'R absorbing':>12} {'R rigid':>8} "
      f"{'H_I(b)/H':>9} {'H_I(c)/H':>9}")
with tempfile.TemporaryDirectory() as tmp:
    for T in args.periods:
        g = 9.81
        k = wavenumber(T, args.depth, g)
        wavelength = 2 * math.pi / k
        omega = 2 * math.pi / T
        height = max(args.steepness * wavelength, 2.5 * args.spacing)      # the scene check: two spacings
        length = args.length or max(3.0, args.lengths * wavelength)
        x1 = round(max(0.6 * args.depth, 0.3 * wavelength), 3)   # near the paddle, clear of its near field
        x2 = round(x1 + 0.22 * wavelength, 3)
        cg = group_velocity(T, args.depth, g)
        record = args.record or (2.0 + (x2 + 4 * length) / cg / T + args.window + 2.0)     # in periods
        base = {"name": "absorption", "physics": {"gravity": g, "density": 1000.0, "viscosity": 1.0e-6},
                "discretisation": {"spacing": args.spacing},
                "solver": {"preconditioner": "multigrid", "tolerance": 1.0e-8},
                "time": {"dt": round(min(0.002, 0.1 * args.spacing), 6),
                         "end": round(record * T, 3)},
                "tank": {"length": round(length, 3), "height": round(args.depth * 1.6, 3)},
                "water": {"depth": args.depth},
                "wavemaker": {"type": args.paddle, "period": T, "height": round(height, 4), "ramp_periods": 2.0},
                "gauges": [{"name": "g1", "type": "elevation", "x": x1}, {"name": "g2", "type": "elevation", "x": x2}],
                "output": {"interval": 0.01, "checkpoint_interval": 1000.0}}
        cases = {}
        for name, absorb, sponge in (("a", True, True), ("b", True, False), ("c", False, False)):
            s = yaml.safe_load(yaml.safe_dump(base))
            s["wavemaker"]["absorption"] = absorb
            if sponge:
                s["sponges"] = [{"side": "right", "length": round(min(wavelength, 0.3 * length), 3), "strength": 10.0}]
            r = run(s, Path(tmp) / f"T{T}_{name}")
            sel = r["t"] >= r["t"][-1] - args.window * T
            a_i, a_r = goda_suzuki_split(r["t"][sel], r["g1"][sel], r["g2"][sel], x1, x2, k, omega)
            cases[name] = (a_i, a_r, wave_statistics(r["t"], r["g1"], r["t"][-1] - args.window * T, r["t"][-1]))
        ai_a = cases["a"][0]
        rb = abs(cases["b"][0] - ai_a) / abs(cases["b"][1])
        rc = abs(cases["c"][0] - ai_a) / abs(cases["c"][1])
        print(f"{T:5.2f} {k * args.depth:5.2f} {wavelength:5.2f} {length:6.2f} {record * T:6.1f} {2 * abs(ai_a) / height:9.3f} "
              f"{rb:12.3f} {rc:8.3f} {2 * abs(cases['b'][0]) / height:9.3f} {2 * abs(cases['c'][0]) / height:9.3f}",
              flush=True)
