"""One PPE of the paper-size still-water tank: the project's Taichi Jacobi-PCG against scipy's CG.

Same matrix, right-hand side, Jacobi preconditioner and tolerance (relative to ||b||), cold start,
in the same process.  Usage: python bench/ppe.py [--threads N] [--spacing DP]
"""
import argparse
import time

import numpy as np

from common import paper_tank

ap = argparse.ArgumentParser()
ap.add_argument("--threads", type=int, default=2)
ap.add_argument("--spacing", type=float, default=0.004)
ap.add_argument("--preconditioner", choices=["jacobi", "multigrid"], default="jacobi")
args = ap.parse_args()

import scipy.sparse.linalg as spla  # noqa: E402
import taichi as ti  # noqa: E402

from taichi_mps.setup.particles import build_particles  # noqa: E402
from taichi_mps.run.simulation import init_taichi  # noqa: E402
from taichi_mps.mps.model import MPSModel  # noqa: E402

scene = paper_tank(args.spacing, preconditioner=args.preconditioner)
init_taichi("cpu", args.threads)
particles = build_particles(scene)
model = MPSModel(scene, particles)
print(f"particles: {particles.count}, serial loops: {model.serial}, threads: {args.threads}")
dt = scene.time.dt
model.step(dt)                        # one real step so the system is a real one
model.explicit.forces()
model.explicit.advance_by(dt)
model.cells.update()
model.surface.update()
model.operators.assemble(None, dt)
A, b, unknown = model.operators.export_matrix()
rhs = model.matrix.rhs.to_numpy()
tol = scene.solver.tolerance
print(f"unknowns: {A.shape[0]}, nonzeros: {A.nnz}, tolerance {tol} of ||b||")

model.operators.solve_with_rhs(rhs)             # compile and warm caches
t = time.perf_counter()
p, its, res = model.operators.solve_with_rhs(rhs)
ti.sync()
t_taichi = time.perf_counter() - t

inv_diag = 1.0 / A.diagonal()
M = spla.LinearOperator(A.shape, matvec=lambda v: inv_diag * v)
count = [0]
t = time.perf_counter()
x, info = spla.cg(A, b, rtol=tol, atol=0.0, M=M, maxiter=20000, callback=lambda _: count.__setitem__(0, count[0] + 1))
t_scipy = time.perf_counter() - t
diff = np.linalg.norm(p[unknown] - x) / np.linalg.norm(x)
print(f"taichi PCG ({args.preconditioner}): {t_taichi:8.3f} s  {its:5d} iterations  residual {res:.2e}")
print(f"scipy CG   : {t_scipy:8.3f} s  {count[0]:5d} iterations  info {info}")
print(f"ratio scipy/taichi: {t_scipy / t_taichi:.2f}   solution difference {diff:.1e}")
print(f"scipy per iteration {t_scipy / max(count[0], 1) * 1e3:.2f} ms, taichi {t_taichi / max(its, 1) * 1e3:.2f} ms")
