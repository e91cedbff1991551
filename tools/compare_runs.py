"""Run the shipped scenes for a few steps at a git commit and at the working tree, and compare their outputs.

A refactor must keep the numbers: this runs each scene of ``scenes/`` (short, without frames, with
``--deterministic`` so that both runs sum in the same order) once with the package of ``REF`` (a
temporary ``git worktree``) and once with the working tree's, then prints, for ``gauges.csv``,
``bodies.csv`` and ``tank.csv``, the largest difference of each file relative to the column's range.

    python tools/compare_runs.py HEAD~3                       # every scene, 100 steps each
    python tools/compare_runs.py HEAD~3 --steps 50 --scenes still_water dam_break
    python tools/compare_runs.py HEAD~3 --set solver.preconditioner=jacobi

Exit 1 when a difference exceeds ``--tolerance`` (relative, default 1e-6: the CG tolerance is 1e-8 of
``||b||``, and a pure refactor gives 0).
"""
from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
#: coarser settings for the paper-size scenes, so that the comparison takes minutes
COARSE = {"box_in_waves": ["discretisation.spacing=0.01", "time.dt=0.001"],
          "wave_making": ["discretisation.spacing=0.01", "time.dt=0.001"],
          "roll_decay": ["discretisation.spacing=0.01", "time.dt=0.001"]}
FILES = ("gauges.csv", "bodies.csv", "tank.csv")


def dt_of(scene: Path, overrides: list[str]) -> float:
    for o in overrides:
        if o.startswith("time.dt="):
            return float(o.split("=", 1)[1])
    return float(yaml.safe_load(scene.read_text())["time"]["dt"])


def run(package_root: Path, scene: Path, overrides: list[str], out: Path) -> int:
    cmd = [sys.executable, "-m", "taichi_mps", "run", str(scene), "--out", str(out), "--no-frames", "--quiet",
           "--deterministic", "--threads", "1"]
    for o in overrides:
        cmd += ["--set", o]
    env = dict(os.environ, PYTHONPATH=str(package_root))
    return subprocess.run(cmd, cwd=package_root, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                          text=True).returncode


def read(path: Path) -> tuple[list[str], list[list[float]]]:
    with open(path) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    values = []
    for r in body:
        values.append([float(v) if _is_number(v) else float("nan") for v in r])
    return header, values


def _is_number(v: str) -> bool:
    try:
        float(v)
        return True
    except ValueError:
        return False


def difference(a: Path, b: Path) -> float:
    """Largest |a - b| over the columns both files have, each relative to its range in ``a`` (0 for
    identical files; a column only one side has, such as a new gauge, is named on stderr and left out)."""
    ha, va = read(a)
    hb, vb = read(b)
    if len(va) != len(vb) or not set(ha) & set(hb):
        return float("inf")
    for name in sorted(set(ha) ^ set(hb)):
        print(f"{b.parent.name}/{b.name}: column {name!r} in only one run, not compared", file=sys.stderr)
    worst = 0.0
    for name in (h for h in ha if h in hb):
        ja, jb = ha.index(name), hb.index(name)
        col_a = [r[ja] for r in va]
        col_b = [r[jb] for r in vb]
        finite = [x for x in col_a if x == x]
        scale = (max(finite) - min(finite)) if finite else 0.0
        scale = scale or max((abs(x) for x in finite), default=0.0) or 1.0
        for x, y in zip(col_a, col_b):
            if (x == x) != (y == y):
                return float("inf")
            if x == x:
                worst = max(worst, abs(x - y) / scale)
    return worst


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ref", help="the git commit to compare against (e.g. HEAD~1)")
    ap.add_argument("--steps", type=int, default=100, help="steps a scene (default 100)")
    ap.add_argument("--scenes", nargs="*", help="scene names (default: every scenes/*.yaml)")
    ap.add_argument("--tolerance", type=float, default=1e-6)
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                    help="an override for every scene, on both sides (e.g. solver.preconditioner=jacobi)")
    args = ap.parse_args()
    scenes = sorted((ROOT / "scenes").glob("*.yaml"))
    if args.scenes:
        scenes = [s for s in scenes if s.stem in args.scenes]
    worst_all = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        base = tmp / "base"
        subprocess.run(["git", "worktree", "add", "--detach", "-q", str(base), args.ref], cwd=ROOT, check=True)
        try:
            print(f"{'scene':24s} " + " ".join(f"{f:>12s}" for f in FILES))
            for scene in scenes:
                if not (base / "scenes" / scene.name).exists():
                    print(f"{scene.stem:24s} (not at {args.ref})", flush=True)
                    continue
                overrides = list(COARSE.get(scene.stem, [])) + list(args.overrides)
                end = args.steps * dt_of(scene, overrides)
                overrides += [f"time.end={end:.6g}", "output.interval=" + f"{5 * dt_of(scene, overrides):.6g}"]
                rc = [run(base, base / "scenes" / scene.name, overrides, tmp / "old" / scene.stem),
                      run(ROOT, scene, overrides, tmp / "new" / scene.stem)]
                cells = []
                for name in FILES:
                    a, b = tmp / "old" / scene.stem / name, tmp / "new" / scene.stem / name
                    if not a.exists() and not b.exists():
                        cells.append("-")
                        continue
                    d = difference(a, b) if a.exists() and b.exists() else float("inf")
                    worst_all = max(worst_all, d)
                    cells.append(f"{d:.1e}")
                note = "" if rc == [0, 0] else f"  exit codes {rc}"
                print(f"{scene.stem:24s} " + " ".join(f"{c:>12s}" for c in cells) + note, flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(base)], cwd=ROOT)
    print(f"largest relative difference: {worst_all:.2e} (tolerance {args.tolerance:g})")
    return 0 if worst_all <= args.tolerance else 1


if __name__ == "__main__":
    sys.exit(main())
