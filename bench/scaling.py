"""Cost per step and peak memory against particle count (issue 7 targets 4 and 5).

Each spacing runs in its own process (so peak RSS is its own): the paper-size still-water tank,
one warm-up step (compile), then N timed steps.  Prints a table and the fitted slopes:
time per step ~ N^a, and peak RSS per additional particle between the two largest sizes.
Usage: python bench/scaling.py [--spacings 0.01 0.005 0.004 0.002] [--steps 5] [--threads 2] [--arch cpu|cuda]
       [--preconditioner jacobi|multigrid]
"""
import argparse
import json
import math
import subprocess
import sys

CHILD = r"""
import json, resource, sys, time
sys.path.insert(0, {bench!r}); sys.path.insert(0, {root!r})
from common import paper_tank
import taichi as ti
from taichi_mps.setup.particles import build_particles
from taichi_mps.run.simulation import init_taichi
from taichi_mps.mps.model import MPSModel
scene = paper_tank({dp}, preconditioner={pre!r})
print("ARCH", init_taichi("{arch}", {threads}))
m = MPSModel(scene, build_particles(scene))
m.step(scene.time.dt); ti.sync()
its = 0
t = time.perf_counter()
for _ in range({steps}):
    m.step(scene.time.dt); its += m.last_cg_iterations
ti.sync()
dt = (time.perf_counter() - t) / {steps}
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
print("RESULT " + json.dumps({{"n": m.n, "s_per_step": dt, "cg": its / {steps}, "rss_mb": rss, "serial": m.serial}}))
"""


def main():
    import os

    ap = argparse.ArgumentParser()
    ap.add_argument("--spacings", type=float, nargs="+", default=[0.01, 0.005, 0.004, 0.002])
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--arch", choices=["cpu", "cuda", "vulkan"], default="cpu")
    ap.add_argument("--preconditioner", choices=["jacobi", "multigrid"], default="jacobi")
    args = ap.parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    rows = []
    for dp in args.spacings:
        code = CHILD.format(bench=here, root=os.path.dirname(here), dp=dp, threads=args.threads, arch=args.arch, steps=args.steps,
                           pre=args.preconditioner)
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        line = [ln for ln in out.stdout.splitlines() if ln.startswith("RESULT ")]
        if not line:
            print(f"dp = {dp}: failed\n{out.stderr[-2000:]}")
            continue
        r = json.loads(line[0][7:])
        r["dp"] = dp
        rows.append(r)
        print(f"dp = {dp:6.4f}  particles {r['n']:8d}  {r['s_per_step'] * 1e3:9.1f} ms/step  "
              f"{r['cg']:6.0f} CG it/step  {r['s_per_step'] / r['n'] * 1e6:6.2f} us/particle  "
              f"peak RSS {r['rss_mb']:7.0f} MB  {'serial' if r['serial'] else 'parallel'}", flush=True)
    par = [r for r in rows if not r["serial"]]
    if len(par) >= 2:
        a, b = par[0], par[-1]
        slope = math.log(b["s_per_step"] / a["s_per_step"]) / math.log(b["n"] / a["n"])
        cg = math.log(b["cg"] / a["cg"]) / math.log(b["n"] / a["n"])
        print(f"time per step ~ N^{slope:.2f} from {a['n']} to {b['n']} particles (parallel path); "
              f"CG iterations ~ N^{cg:.2f}")
        big = sorted(par, key=lambda r: r["n"])[-2:]
        per = (big[1]["rss_mb"] - big[0]["rss_mb"]) * 1024 / (big[1]["n"] - big[0]["n"])
        print(f"peak RSS per additional particle: {per:.2f} kB (between {big[0]['n']} and {big[1]['n']})")


if __name__ == "__main__":
    main()
