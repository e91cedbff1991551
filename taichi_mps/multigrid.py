"""Cell-aggregation multigrid preconditioner for the PPE (``solver.preconditioner: multigrid``).

The unknowns are aggregated by the cells of a background grid: level 1 has cells of 2 dp (a 2 x 2 block
of the initial lattice), each further level merges 2 x 2 cells, down to a grid of a few cells.  The
prolongation is piecewise constant (unsmoothed aggregation) and every coarse operator is the Galerkin
product ``A_{l+1} = P^T A_l P``, assembled each step from the fine matrix by summing entries into the
cells of their two ends.  Because the aggregates are cells, a coarse operator is a dense stencil on a
structured grid of 3 x 3 entries.  A fine pair in cells two apart (possible once particles move off the
lattice: on it, pairs in 2-dp cells two apart are at least 3 dp apart) is lumped into the diagonals of its
two cells (row sums and symmetry kept), so level 1 needs no 5 x 5 stencil.

One application ``z = M r`` is a symmetric V-cycle: ``nu`` damped-Jacobi sweeps (weight ``omega``) before
and after the coarse correction on every level, the correction scaled by ``overcorrection`` (unsmoothed
aggregation under-corrects smooth errors; a factor 1.8 restores the convergence rate), and ``nu``
times more sweeps on the coarsest level.  Jacobi sweeps from a zero guess and the symmetric pre/post
pairing make ``M`` symmetric, so it preconditions CG.  Empty cells (no unknowns) have a zero diagonal
and are skipped.
"""
import math

import taichi as ti

#: tuned on the paper-size still-water tank (bench/step.py, dp = 0.004, tolerance 1e-8): CG iterations per
#: step 26.4 at (omega 0.7, 1 sweep, overcorrection 1.5), 19.1 at (0.8, 2, 1.5), 14.9 at (0.8, 2, 1.8),
#: 16.8 at (0.8, 2, 2.0); a coarse correction scaled by 2 or more no longer reduces the error in the A-norm
OMEGA = 0.8
SWEEPS = 2
COARSEST_SWEEPS = 30
OVERCORRECTION = 1.8
MIN_CELLS = 16
#: levels with fewer cells run their loops serially (a parallel dispatch costs more than the work)
SERIAL_CELLS = 8192


@ti.data_oriented
class CellMultigrid:
    def __init__(self, model):
        self.model = model
        dp = model.dp
        width = model.ncx * model.cell_size
        height = model.ncy * model.cell_size
        self.x0, self.y0 = model.grid_x0, model.grid_y0
        self.h1 = 2.0 * dp
        nx = int(math.ceil(width / self.h1))
        ny = int(math.ceil(height / self.h1))
        self.shape = []
        while True:
            self.shape.append((nx, ny))
            if nx * ny <= MIN_CELLS or (nx <= 2 and ny <= 2):
                break
            nx, ny = (nx + 1) // 2, (ny + 1) // 2
        self.levels = len(self.shape)
        self.radius = [1] * self.levels
        self.A = []
        self.r = []
        self.e = []
        self.t = []
        for (nx, ny), R in zip(self.shape, self.radius):
            s = 2 * R + 1
            self.A.append(ti.field(ti.f64, (nx * ny, s * s)))
            self.r.append(ti.field(ti.f64, nx * ny))
            self.e.append(ti.field(ti.f64, nx * ny))
            self.t.append(ti.field(ti.f64, nx * ny))
        self.fine_cell = ti.field(ti.i32, model.n)
        self.fine_cell_xy = ti.Vector.field(2, ti.i32, model.n)
        self.fine_tmp = ti.field(ti.f64, model.n)
        self.serial = model.serial
        self.streaming_serial = model.streaming_serial
        self.level_serial = [model.streaming_serial or nx * ny < SERIAL_CELLS for nx, ny in self.shape]

    def field_bytes(self) -> int:
        total = 0
        for (nx, ny), R in zip(self.shape, self.radius):
            total += nx * ny * ((2 * R + 1) ** 2 + 3) * 8
        return total + self.model.n * 12

    # ------------------------------------------------------------------ setup: Galerkin operators
    @ti.func
    def cell_xy(self, l: ti.template(), c):
        ny = self.shape[l][1]
        return c // ny, c % ny

    @ti.kernel
    def build(self):
        nx1, ny1 = ti.static(self.shape[0])
        for l in ti.static(range(self.levels)):
            for c, k in self.A[l]:
                self.A[l][c, k] = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.model.n):
            if self.model.is_unknown[i] == 1:
                p = self.model.position[i]
                cx = ti.max(0, ti.min(nx1 - 1, int(ti.floor((p[0] - self.x0) / self.h1))))
                cy = ti.max(0, ti.min(ny1 - 1, int(ti.floor((p[1] - self.y0) / self.h1))))
                self.fine_cell[i] = cx * ny1 + cy
                self.fine_cell_xy[i] = ti.Vector([cx, cy])
            else:
                self.fine_cell[i] = -1
        ti.loop_config(serialize=self.serial)
        for i in range(self.model.n):
            c = self.fine_cell[i]
            if c >= 0:
                me = self.fine_cell_xy[i]
                row = ti.Vector([0.0] * 9)
                row[4] = self.model.diag[i]
                for q in range(self.model.row_start[i], self.model.row_start[i + 1]):
                    other = self.fine_cell_xy[self.model.matrix_col[q]]
                    ox = other[0] - me[0]
                    oy = other[1] - me[1]
                    k = 4            # lumped into the diagonal unless a neighbour cell: see the module docstring
                    if -1 <= ox <= 1 and -1 <= oy <= 1:
                        k = (ox + 1) * 3 + oy + 1
                    row[k] -= self.model.matrix_val[q]
                for k in ti.static(range(9)):
                    if row[k] != 0.0:
                        ti.atomic_add(self.A[0][c, k], row[k])
        for l in ti.static(range(self.levels - 1)):
            R = ti.static(self.radius[l])
            s = ti.static(2 * R + 1)
            nx, ny = ti.static(self.shape[l])
            NX, NY = ti.static(self.shape[l + 1])
            ti.loop_config(serialize=self.level_serial[l])
            for c in range(nx * ny):
                if self.A[l][c, R * s + R] != 0.0:
                    cx, cy = c // ny, c % ny
                    C = (cx // 2) * NY + cy // 2
                    for ox, oy in ti.ndrange((-R, R + 1), (-R, R + 1)):
                        a = self.A[l][c, (ox + R) * s + oy + R]
                        if a != 0.0:
                            Ox = (cx + ox) // 2 - cx // 2
                            Oy = (cy + oy) // 2 - cy // 2
                            ti.atomic_add(self.A[l + 1][C, (Ox + 1) * 3 + Oy + 1], a)

    # ------------------------------------------------------------------ the V-cycle
    @ti.func
    def stencil_apply(self, l: ti.template(), x: ti.template(), c):
        R = ti.static(self.radius[l])
        s = ti.static(2 * R + 1)
        nx, ny = ti.static(self.shape[l])
        cx, cy = c // ny, c % ny
        y = 0.0
        for ox, oy in ti.static(ti.ndrange((-R, R + 1), (-R, R + 1))):
            nxx, nyy = cx + ox, cy + oy
            if 0 <= nxx < nx and 0 <= nyy < ny:
                y += self.A[l][c, (ox + R) * s + oy + R] * x[nxx * ny + nyy]
        return y

    @ti.func
    def jacobi_update(self, l: ti.template(), c):
        """t = e + omega (r - A e) / diag on cell c of level l (empty cells skipped)."""
        d = self.A[l][c, ti.static(self.radius[l] * (2 * self.radius[l] + 1) + self.radius[l])]
        if d > 0.0:
            self.t[l][c] = self.e[l][c] + OMEGA * (self.r[l][c] - self.stencil_apply(l, self.e[l], c)) / d

    @ti.func
    def accept_update(self, l: ti.template(), c):
        if self.A[l][c, ti.static(self.radius[l] * (2 * self.radius[l] + 1) + self.radius[l])] > 0.0:
            self.e[l][c] = self.t[l][c]

    @ti.func
    def smooth(self, l: ti.template(), sweeps: ti.template()):
        """``sweeps`` damped-Jacobi sweeps on A_l e = r_l (from the current e)."""
        nx, ny = ti.static(self.shape[l])
        if ti.static(self.level_serial[l]):
            # one serial task with a run-time sweep loop: unrolled, each sweep is more code for LLVM
            # (two sweeps unrolled on every level doubled the cold compile, 7.0 -> 15.7 s)
            ti.loop_config(serialize=True)
            for _ in range(1):
                for sweep in range(sweeps):
                    for c in range(nx * ny):
                        self.jacobi_update(l, c)
                    for c in range(nx * ny):
                        self.accept_update(l, c)
        else:
            for _ in ti.static(range(sweeps)):
                ti.loop_config(serialize=False)
                for c in range(nx * ny):
                    self.jacobi_update(l, c)
                ti.loop_config(serialize=False)
                for c in range(nx * ny):
                    self.accept_update(l, c)

    @ti.func
    def coarsest_solve(self):
        """COARSEST_SWEEPS damped-Jacobi sweeps from zero on the coarsest grid, in one serial task (a
        statically unrolled sweep loop would make the kernel slow to compile)."""
        L = ti.static(self.levels - 1)
        nx, ny = ti.static(self.shape[L])
        ti.loop_config(serialize=True)
        for _ in range(1):
            for c in range(nx * ny):
                self.e[L][c] = 0.0
            for sweep in range(COARSEST_SWEEPS):
                for c in range(nx * ny):
                    self.jacobi_update(L, c)
                for c in range(nx * ny):
                    self.accept_update(L, c)

    @ti.func
    def fine_residual(self, r: ti.template(), z: ti.template()):
        """fine_tmp = r - A z on the unknowns."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.model.n):
            if self.model.is_unknown[i] == 1:
                self.fine_tmp[i] = r[i] - self.model.matvec_row(z, i)

    @ti.func
    def vcycle(self, r: ti.template(), z: ti.template()):
        """z = M^{-1} r (r, z: fine fields over the particles)."""
        # fine pre-smoothing from zero, residual, restriction to level 1
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.model.n):
            if self.model.is_unknown[i] == 1:
                z[i] = OMEGA * r[i] / self.model.diag[i]
        for l in ti.static(range(self.levels)):
            nx, ny = ti.static(self.shape[l])
            ti.loop_config(serialize=self.level_serial[l])
            for c in range(nx * ny):
                self.r[l][c] = 0.0
        self.fine_residual(r, z)
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.model.n):
            c = self.fine_cell[i]
            if c >= 0:
                ti.atomic_add(self.r[0][c], self.fine_tmp[i])
        # down
        for l in ti.static(range(self.levels - 1)):
            R = ti.static(self.radius[l])
            centre = ti.static(R * (2 * R + 1) + R)
            nx, ny = ti.static(self.shape[l])
            NY = ti.static(self.shape[l + 1][1])
            ti.loop_config(serialize=self.level_serial[l])
            for c in range(nx * ny):          # the first sweep from zero
                d = self.A[l][c, centre]
                self.e[l][c] = OMEGA * self.r[l][c] / d if d > 0.0 else 0.0
            if ti.static(SWEEPS > 1):
                self.smooth(l, SWEEPS - 1)
            ti.loop_config(serialize=self.level_serial[l])
            for c in range(nx * ny):
                if self.A[l][c, centre] > 0.0:
                    res = self.r[l][c] - self.stencil_apply(l, self.e[l], c)
                    cx, cy = c // ny, c % ny
                    ti.atomic_add(self.r[l + 1][(cx // 2) * NY + cy // 2], res)
        self.coarsest_solve()
        # up
        for k in ti.static(range(self.levels - 1)):
            l = ti.static(self.levels - 2 - k)
            R = ti.static(self.radius[l])
            centre = ti.static(R * (2 * R + 1) + R)
            nx, ny = ti.static(self.shape[l])
            NY = ti.static(self.shape[l + 1][1])
            ti.loop_config(serialize=self.level_serial[l])
            for c in range(nx * ny):
                if self.A[l][c, centre] > 0.0:
                    cx, cy = c // ny, c % ny
                    self.e[l][c] += OVERCORRECTION * self.e[l + 1][(cx // 2) * NY + cy // 2]
            self.smooth(l, SWEEPS)
        # back to the fine level: prolongation and post-smoothing
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.model.n):
            c = self.fine_cell[i]
            if c >= 0:
                z[i] += OVERCORRECTION * self.e[0][c]
        self.fine_residual(r, z)
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.model.n):
            if self.model.is_unknown[i] == 1:
                z[i] += OMEGA * self.fine_tmp[i] / self.model.diag[i]
