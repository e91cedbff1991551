"""A bare CSR matrix-vector product in a Taichi loop against scipy's, same matrix, same process.

133,000 rows of 21 entries with columns within +-600 of the diagonal (the size and bandwidth of the
paper-size PPE), float64 values, int32 columns; 100 products each.  It separates the host's memory
system from the solver's code when bench/ppe.py's ratio moves between machines.

Usage: python bench/matvec.py [--threads N]
"""
import argparse
import time

import common  # noqa: F401  (pins numpy's BLAS threads)
import numpy as np
import scipy.sparse as sp
import taichi as ti

ap = argparse.ArgumentParser()
ap.add_argument("--threads", type=int, default=1)
args = ap.parse_args()
ti.init(arch=ti.cpu, cpu_max_num_threads=args.threads, default_fp=ti.f64, offline_cache=True, log_level=ti.WARN)

n, k = 133_000, 21
rng = np.random.default_rng(0)
cols = np.sort((np.arange(n)[:, None] + rng.integers(-600, 600, (n, k))) % n, axis=1)
A = sp.csr_matrix((rng.random(n * k), cols.ravel(), np.arange(0, n * k + 1, k)), shape=(n, n))
x = rng.random(n)
values, columns, row_start = ti.field(ti.f64, n * k), ti.field(ti.i32, n * k), ti.field(ti.i32, n + 1)
xf, yf = ti.field(ti.f64, n), ti.field(ti.f64, n)
values.from_numpy(A.data)
columns.from_numpy(A.indices.astype(np.int32))
row_start.from_numpy(A.indptr.astype(np.int32))
xf.from_numpy(x)


@ti.kernel
def matvec():
    for i in range(n):
        s = 0.0
        for m in range(row_start[i], row_start[i + 1]):
            s += values[m] * xf[columns[m]]
        yf[i] = s


matvec()
ti.sync()
t = time.perf_counter()
for _ in range(100):
    matvec()
ti.sync()
t_taichi = (time.perf_counter() - t) / 100
t = time.perf_counter()
for _ in range(100):
    y = A @ x
t_scipy = (time.perf_counter() - t) / 100
assert np.abs(yf.to_numpy() - y).max() < 1e-10
print(f"Taichi ({args.threads} thread{'s' if args.threads > 1 else ''}) {t_taichi * 1e3:.2f} ms, "
      f"scipy {t_scipy * 1e3:.2f} ms a product; ratio scipy/Taichi {t_scipy / t_taichi:.2f}")
