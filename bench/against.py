"""Run a benchmark script at a git commit and at the working tree in one run, and print the two side by side.

    python bench/against.py REF bench/step.py --preconditioner multigrid --steps 20
    python bench/against.py HEAD~1 bench/step.py --rounds 3 --steps 10
    python bench/against.py c71cca8 --new HEAD bench/step.py     # two commits (the tree may change meanwhile)

The commit's tree is checked out in a temporary ``git worktree``; the script then runs there and here
alternately (``--rounds`` times each, old first), so that a host whose speed drifts over minutes (2x
within an hour has been seen here) affects both alike. Every line of the script's output that ends in
numbers is matched by its label, and the fastest value of each number over the rounds is printed for
the commit and for the working tree, with their ratio.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e-?\d+)?%?x?")


def rows(text: str) -> dict[str, list[float]]:
    """``label -> numbers`` for each output line of the form ``label  n1  n2 ...``."""
    out = {}
    for line in text.splitlines():
        parts = line.split()
        nums = []
        while parts and NUMBER.fullmatch(parts[-1]):
            nums.insert(0, float(parts.pop().rstrip("%x")))
        if nums and parts:
            out[" ".join(parts)] = nums
    return out


def run(root: Path, script: str, args: list[str]) -> str:
    env = dict(os.environ, PYTHONPATH=str(root))
    r = subprocess.run([sys.executable, str(root / script), *args], cwd=root / Path(script).parent, env=env,
                       capture_output=True, text=True)
    if r.returncode:
        sys.stderr.write(r.stdout + r.stderr)
        raise SystemExit(f"{script} failed in {root}")
    return r.stdout


def main() -> int:
    argv = sys.argv[1:]
    rounds, new_ref = 2, None
    if "--rounds" in argv:
        k = argv.index("--rounds")
        rounds = int(argv[k + 1])
        del argv[k:k + 2]
    if "--new" in argv:
        k = argv.index("--new")
        new_ref = argv[k + 1]
        del argv[k:k + 2]
    if len(argv) < 2:
        print(__doc__)
        return 2
    ref, script, args = argv[0], argv[1], argv[2:]
    best: dict[str, dict[str, list[float]]] = {"old": {}, "new": {}}
    with tempfile.TemporaryDirectory() as tmp:
        base, new = Path(tmp) / "base", ROOT
        subprocess.run(["git", "worktree", "add", "--detach", "-q", str(base), ref], cwd=ROOT, check=True)
        if new_ref is not None:
            new = Path(tmp) / "new"
            subprocess.run(["git", "worktree", "add", "--detach", "-q", str(new), new_ref], cwd=ROOT, check=True)
        try:
            for k in range(rounds):
                for side, root in (("old", base), ("new", new)):
                    for label, nums in rows(run(root, script, args)).items():
                        have = best[side].setdefault(label, nums)
                        best[side][label] = [min(a, b) for a, b in zip(have, nums)]
                    print(f"round {k + 1}: {side} done", file=sys.stderr, flush=True)
        finally:
            for tree in {base, new} - {ROOT}:
                subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT)
    commit = subprocess.run(["git", "rev-parse", "--short", ref], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    other = "the working tree" if new_ref is None else subprocess.run(
        ["git", "rev-parse", "--short", new_ref], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    print(f"{script} {' '.join(args)}: fastest of {rounds} rounds, {commit} (old) against {other} (new)")
    print(f"{'line':60s} {'old':>24s} {'new':>24s} {'new/old':>8s}")
    for label, old in best["old"].items():
        new = best["new"].get(label)
        if new is None:
            print(f"{label[:60]:60s} {' '.join(f'{x:g}' for x in old):>24s} {'(absent)':>24s}")
            continue
        ratio = new[0] / old[0] if old[0] else float("nan")
        print(f"{label[:60]:60s} {' '.join(f'{x:g}' for x in old):>24s} {' '.join(f'{x:g}' for x in new):>24s} "
              f"{ratio:8.3f}")
    for label in best["new"]:
        if label not in best["old"]:
            print(f"{label[:60]:60s} {'(absent)':>24s} {' '.join(f'{x:g}' for x in best['new'][label]):>24s}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
