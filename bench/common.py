"""The paper-size still-water tank shared by the benchmarks (dp = 0.004, water 2.36 m x 0.9 m)."""
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # numpy's BLAS threads fight Taichi's
os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from taichi_mps.scene_checks.problems import load_scene  # noqa: E402


def paper_tank(spacing=0.004, preconditioner="jacobi"):
    return load_scene({"name": "bench_still_water", "discretisation": {"spacing": spacing},
                       "time": {"dt": 0.0004, "end": 1.0}, "tank": {"length": 2.36, "height": 1.5},
                       "water": {"depth": 0.9}, "solver": {"preconditioner": preconditioner}})
