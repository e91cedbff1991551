"""CG iterations of variants of the multigrid V-cycle, on a PPE taken from a running scene.

The scene (by default the paper-count box in waves: scenes/box_in_waves.yaml shortened to 2.8 m, 141,607
particles) is stepped ``--skip`` times by the solver; the next step's PPE is exported (matrix, right-hand
side, the unknowns' positions, the two previous pressures), and a scipy model of the V-cycle of
``taichi_mps/multigrid.py`` (the same cells of 2 dp, far pairs lumped, Galerkin levels, damped Jacobi on
the particles, lexicographic Gauss-Seidel on the cells, the correction scaled) preconditions a plain CG on
it, from zero and from the solver's projected warm start, to the scene's tolerance.  The first line
compares the model's iterations with the solver's own on that step; the rest vary one thing each:

- ``cycle``: V (the solver's) or W (two coarse corrections on every level);
- ``fine``: the particles' smoother, damped Jacobi (the solver's) or symmetric Gauss-Seidel (forward
  before the coarse correction, backward after, in particle order);
- ``G``: the correction's scale (1.8); ``sweeps``: cell sweeps each way (2); ``omega``: the particles'
  Jacobi weight (0.9);
- ``smoothed``: level 1's prolongation smoothed once, ``(I - 2/3 D^-1 A) P`` (smoothed aggregation on
  the finest level; its coarse operator then has ~44 entries a row instead of ~9).

It counts iterations only (the model is scipy, not the solver's kernels).  Usage:

    python bench/vcycle_variants.py [--scene SCENE.yaml --set KEY=VALUE ...] [--skip 100]
"""
import argparse

from common import paper_tank  # noqa: F401  (sets the BLAS threads and the import path)

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve_triangular

ap = argparse.ArgumentParser()
ap.add_argument("--scene", default="scenes/box_in_waves.yaml")
ap.add_argument("--set", action="append", default=None, metavar="KEY=VALUE")
ap.add_argument("--skip", type=int, default=100)
ap.add_argument("--threads", type=int, default=2)
args = ap.parse_args()
sets = args.set if args.set is not None else ["tank.length=2.8", "beach.start=1.6"]


def export(scene_file, overrides, skip, threads):
    """(A, b, positions of the unknowns, P^n, P^(n-1), level-1 grid, tolerance, solver's iterations)."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.scene.overrides import parse_set_arguments
    from taichi_mps.setup.particles import build_particles
    from taichi_mps.run.simulation import init_taichi
    from taichi_mps.mps.model import MPSModel

    scene = load_scene(scene_file, parse_set_arguments(overrides))
    if scene.solver.preconditioner != "multigrid":
        raise SystemExit(f"{scene_file}: solver.preconditioner is {scene.solver.preconditioner!r}; this tool "
                         "models the multigrid V-cycle")
    init_taichi("cpu", threads)
    model = MPSModel(scene, build_particles(scene))
    for _ in range(skip):
        model.step(scene.time.dt)
    last, before = model.fields.pressure.to_numpy(), model.fields.pressure_previous.to_numpy()
    model.step(scene.time.dt)
    A, b, unknown = model.operators.export_matrix()
    mg = model.mg
    grid = (mg.x0, mg.y0, mg.h1, mg.shape[0][0], mg.shape[0][1])
    return (A, b, model.fields.position.to_numpy()[unknown], last[unknown], before[unknown], grid,
            scene.solver.tolerance, model.last_cg_iterations, model.n)


A, b, position, last, before, (x0, y0, h1, nx, ny), tolerance, solver_iterations, n_particles = \
    export(args.scene, sets, args.skip, args.threads)
n = A.shape[0]
diag = A.diagonal()


def hierarchy_operators(smoothed):
    """Level 1 (cells of 2 dp, pairs more than a cell apart lumped into the diagonal) and the Galerkin
    levels below it (2 x 2 cells each), each with its lexicographic lower and upper triangles."""
    cx = np.clip(np.floor((position[:, 0] - x0) / h1).astype(int), 0, nx - 1)
    cy = np.clip(np.floor((position[:, 1] - y0) / h1).astype(int), 0, ny - 1)
    cells, cell_of = np.unique(cx * ny + cy, return_inverse=True)
    P = sp.csr_matrix((np.ones(n), (np.arange(n), cell_of)), shape=(n, cells.size))
    if smoothed:
        P = (P - 2.0 / 3.0 * (sp.diags(1.0 / diag) @ (A @ P))).tocsr()
        levels = [(P.T @ A @ P).tocsr()]
    else:
        coo = A.tocoo()
        far = (np.abs(cx[coo.row] - cx[coo.col]) > 1) | (np.abs(cy[coo.row] - cy[coo.col]) > 1)
        near = sp.csr_matrix((coo.data[~far], (coo.row[~far], coo.col[~far])), shape=A.shape)
        far_part = sp.csr_matrix((coo.data[far], (coo.row[far], coo.col[far])), shape=A.shape)
        levels = [(P.T @ near @ P + sp.diags(P.T @ (far_part @ np.ones(n)))).tocsr()]
    restrictions = []
    lnx, lny = nx, ny
    while not (lnx * lny <= 16 or (lnx <= 2 and lny <= 2)):
        pnx, pny = (lnx + 1) // 2, (lny + 1) // 2
        parents, parent_of = np.unique((cells // lny // 2) * pny + (cells % lny) // 2, return_inverse=True)
        Q = sp.csr_matrix((np.ones(cells.size), (np.arange(cells.size), parent_of)),
                          shape=(cells.size, parents.size))
        restrictions.append(Q)
        levels.append((Q.T @ levels[-1] @ Q).tocsr())
        cells, lnx, lny = parents, pnx, pny
    triangles = [(sp.tril(M, format="csr"), sp.triu(M, format="csr")) for M in levels]
    return P, restrictions, levels, triangles


def gauss_seidel(M, triangle, r, e, backward):
    return e + spsolve_triangular(triangle[1 if backward else 0], r - M @ e, lower=not backward)


def cells_cycle(l, r, H, o):
    _, restrictions, levels, triangles = H
    M, tri = levels[l], triangles[l]
    e = np.zeros_like(r)
    if l == len(levels) - 1:
        for _ in range(2):
            e = gauss_seidel(M, tri, r, gauss_seidel(M, tri, r, e, False), True)
        return e
    for _ in range(o["sweeps"]):
        e = gauss_seidel(M, tri, r, e, False)
    Q = restrictions[l]
    for _ in range(2 if o["cycle"] == "W" else 1):
        e = e + o["G"] * (Q @ cells_cycle(l + 1, Q.T @ (r - M @ e), H, o))
    for _ in range(o["sweeps"]):
        e = gauss_seidel(M, tri, r, e, True)
    return e


FINE_TRIANGLES = (sp.tril(A, format="csr"), sp.triu(A, format="csr"))


def vcycle(r, H, o):
    P = H[0]
    if o["fine"] == "jacobi":
        z1 = o["omega"] * r / diag
        s = r - A @ z1
        Pe = P @ cells_cycle(0, P.T @ s, H, o)
        return z1 + o["G"] * Pe + o["omega"] * (s - o["G"] * (A @ Pe)) / diag
    z1 = spsolve_triangular(FINE_TRIANGLES[0], r, lower=True)
    z = z1 + o["G"] * (P @ cells_cycle(0, P.T @ (r - A @ z1), H, o))
    return z + spsolve_triangular(FINE_TRIANGLES[1], r - A @ z, lower=False)


def cg_iterations(x, H, o, limit=80):
    r = b - A @ x
    target = tolerance * np.linalg.norm(b)
    if np.linalg.norm(r) <= target:
        return 0
    z = vcycle(r, H, o)
    p, rz = z.copy(), r @ z
    for k in range(1, limit + 1):
        Ap = A @ p
        alpha = rz / (p @ Ap)
        x, r = x + alpha * p, r - alpha * Ap
        if np.linalg.norm(r) <= target:
            return k
        z = vcycle(r, H, o)
        rz, rz_old = r @ z, rz
        p = z + rz / rz_old * p
    return limit


def projected_start():
    """The solver's default start: the combination of the last two pressures closest in the A-norm."""
    Au, Av = A @ last, A @ before
    a, c = np.linalg.solve([[last @ Au, last @ Av], [before @ Au, before @ Av]], [last @ b, before @ b])
    return a * last + c * before


start = projected_start()
print(f"{args.scene} {' '.join(sets)}: {n_particles} particles, {n} unknowns, step {args.skip + 1}; "
      f"tolerance {tolerance:g} of ||b||; the projected start's residual {np.linalg.norm(b - A @ start) / np.linalg.norm(b):.3g} of ||b||")
plain = hierarchy_operators(False)
print(f"{len(plain[2])} cell levels, {plain[2][0].shape[0]} cells hold unknowns on level 1; the solver took "
      f"{solver_iterations} CG iterations on this step")
BASE = {"cycle": "V", "fine": "jacobi", "G": 1.8, "sweeps": 2, "omega": 0.9}
VARIANTS = [{}, {"cycle": "W"}, {"fine": "gauss-seidel"}, {"G": 1.6}, {"G": 2.0}, {"sweeps": 1}, {"sweeps": 3},
            {"omega": 0.7}, {"omega": 1.0}, {"smoothed": True, "G": 1.0}, {"smoothed": True, "G": 1.4}]
smoothed = None
print(f"{'variant':34s} {'from zero':>9s} {'warm':>5s}")
for change in VARIANTS:
    o = {**BASE, **change}
    if o.get("smoothed"):
        smoothed = smoothed or hierarchy_operators(True)
    H = smoothed if o.get("smoothed") else plain
    label = ", ".join(f"{k} {v}" for k, v in change.items()) or "the solver's V-cycle"
    print(f"{label:34s} {cg_iterations(np.zeros(n), H, o):9d} {cg_iterations(start.copy(), H, o):5d}", flush=True)
