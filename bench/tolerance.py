"""CG tolerance against the stored roll histories: iterations a step and the distance from the stored
(1e-8) histories of tests/data at looser tolerances.

Usage: python bench/tolerance.py
"""
import os
import sys

import numpy as np

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "data"))
from regenerate import CASES, ROOT, read_case  # noqa: E402

from taichi_mps.run.simulation import Simulation  # noqa: E402

for case in sorted(CASES):
    stored = read_case(case)
    for tol in (1e-8, 1e-7, 1e-6, 1e-5):
        scene, ov = CASES[case]
        sim = Simulation.from_file(ROOT / scene, overrides={**ov, "solver.tolerance": tol}, deterministic=True, threads=1)
        assert sim.run() == "completed"
        h = sim.body_histories()["box"]
        d = np.abs(h["theta_deg"] - stored[:, 1]).max()
        m = np.sqrt(np.mean((h["M_B"] - stored[:, 2]) ** 2))
        print(f"{case:13s} tol {tol:.0e}: CG its mean {sim.summary()['cg_iterations_mean']:.2f}, max roll diff {d:.2e} deg, "
              f"moment rms diff {m:.2e} N m", flush=True)
