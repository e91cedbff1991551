"""The pressure Poisson equation (eq. 12) as a packed CSR matrix (its ungrounded unknowns: :mod:`taichi_mps.mps.grounding`).

``-lap(P) = -[(1 - gamma) rho / dt div(u*) - gamma rho / dt^2 (n* - n0) / n0]`` for each unknown, with
eq. 9's Laplacian normalised on the lattice (docs/method/mps-step.md). The matrix is symmetric; its rows
hold the unknown neighbours only, and Dirichlet neighbours add to the diagonal alone.
"""
import numpy as np
import taichi as ti

from taichi_mps.errors import DivergenceError
from taichi_mps.geometry.lattice import DUMMY, FIRST_BODY, FLUID
from taichi_mps.mps.counting_sort import counting_for
from taichi_mps.mps.operators import DIM, kernel_weight_from, laplacian_weight_from, pair_reciprocals


@ti.data_oriented
class CsrMatrix:
    """``A = diag - offdiag`` in packed rows: row ``i``'s entries at ``row_start[i] .. row_start[i + 1]``
    (rows of ~21 entries stored back to back stream through the cache), the right-hand side ``rhs`` and
    each row's Dirichlet weight (its diagonal less its entries)."""

    def __init__(self, fields, capacity: int):
        self.n = n = fields.n
        self.serial = fields.serial
        self.is_unknown = fields.is_unknown
        self.capacity = capacity
        self.matrix_len = ti.field(ti.i32, n)
        self.row_start = ti.field(ti.i32, n + 1)
        self.col = ti.field(ti.i32, capacity)
        self.val = ti.field(ti.f64, capacity)
        self.diag = ti.field(ti.f64, n)
        self.rhs = ti.field(ti.f64, n)
        self.dirichlet_weight = ti.field(ti.f64, n)

    @ti.func
    def row_times(self, x: ti.template(), i):
        """(A x)_i = diag_i x_i - sum over the row's entries of value x_column.  The entries go alternately
        into two running sums, added at the end: one sum makes each multiply-add wait for the one before
        (no reassociation without fast-math), and at ~20 entries a row that wait, not memory, is what a
        product that fits in the caches costs."""
        start = self.row_start[i]
        end = self.row_start[i + 1]
        y = self.diag[i] * x[i]
        odd = 0.0
        m = start
        while m + 1 < end:
            y -= self.val[m] * x[self.col[m]]
            odd -= self.val[m + 1] * x[self.col[m + 1]]
            m += 2
        if m < end:
            y -= self.val[m] * x[self.col[m]]
        y += odd
        return y

    def check_capacity(self, entries: int, when: str):
        if entries > self.capacity:
            raise DivergenceError(
                f"{when}: the pressure equation has {entries} off-diagonal entries, more than its capacity "
                f"{self.capacity} ({self.capacity // self.n} a particle): particles are clustering")

    def to_scipy(self):
        """(scipy.sparse.csr_matrix A over the unknowns, b, index of each unknown)."""
        import scipy.sparse as sp  # noqa: PLC0415  (scipy: an optional, heavy dependency)

        unknown = np.flatnonzero(self.is_unknown.to_numpy() == 1)
        pos = np.full(self.n, -1)
        pos[unknown] = np.arange(unknown.size)
        lengths = self.matrix_len.to_numpy()[unknown]
        # rows are packed in particle order and only unknowns have entries: the first row_start[n]
        # entries are the unknowns' rows back to back
        total = int(self.row_start.to_numpy()[-1])
        cols = self.col.to_numpy()[:total]
        vals = self.val.to_numpy()[:total]
        rows = np.repeat(np.arange(unknown.size), lengths)
        A = sp.csr_matrix((-vals, (rows, pos[cols])), shape=(unknown.size, unknown.size))
        A = A + sp.diags(self.diag.to_numpy()[unknown])
        return A.tocsr(), self.rhs.to_numpy()[unknown], unknown


@ti.data_oriented
class PressureEquation:
    """Fills :class:`CsrMatrix` with eq. 12 at the temporary positions."""

    def __init__(self, fields, cells, surface, matrix: CsrMatrix, n0: float, re: float, rho: float, gamma: float,
                 laplacian_scale: float, half_row: float, surface_high: float):
        self.n = fields.n
        self.serial = fields.serial
        self.position = fields.position
        self.velocity = fields.velocity
        self.kind = fields.kind
        self.boundary = fields.boundary
        self.number_density = fields.number_density
        self.is_surface = fields.is_surface
        self.is_unknown = fields.is_unknown
        self.pressure = fields.pressure
        self.neighbour = cells.neighbour
        self.neighbour_count = cells.neighbour_count
        self.surface = surface
        self.A = matrix
        self.n0, self.re, self.rho, self.gamma = n0, re, rho, gamma
        self.laplacian_scale = laplacian_scale
        self.half_row = half_row
        self.surface_high = surface_high
        self.counting = counting_for(fields.loops, self.n)

    @ti.func
    def count_entries(self):
        """Off-diagonal entries of each unknown's row (its unknown neighbours), then their prefix sum."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            m = 0
            if self.is_unknown[i] == 1:
                for k in range(self.neighbour_count[i]):
                    if self.is_unknown[self.neighbour[i, k]] == 1:
                        m += 1
            self.A.matrix_len[i] = m
        self.counting.exclusive_sum(self.A.matrix_len, self.A.row_start)

    @ti.func
    def in_divergence(self, i, j, kind_j) -> ti.i32:
        """Whether neighbour ``j`` (not a dummy) enters row ``i``'s ``div(u*)``: a fluid neighbour always (a
        wall row sums its fluid neighbours' motion relative to the wall), a body particle in a fluid row
        too (the body's Neumann condition counted in both rows of a fluid-body pair), a tank wall's or the
        paddle's only in the wall's own row."""
        seen = kind_j == FLUID
        if self.kind[i] == FLUID:
            if self.boundary[j] >= FIRST_BODY:
                seen = True
        return seen

    @ti.func
    def laplacian_coefficient(self, r):
        """The PPE row's pair coefficient ``c(r)`` (eq. 9's weight times the Laplacian's scale), 0 beyond re."""
        c = 0.0
        if r < self.re:
            inv_r, inv_s = pair_reciprocals(r, self.re)
            c = self.laplacian_scale * laplacian_weight_from(inv_r, inv_s, self.re)
        return c

    @ti.func
    def fill(self, dt):
        """Rows of -lap(P) = -[(1-gamma) rho/dt div(u*) - gamma rho/dt^2 (n*-n0)/n0] for each unknown.

        Off-diagonal entries are stored only for unknown neighbours (compact rows); Dirichlet (surface)
        neighbours contribute to the diagonal alone; dummies are left out.

        A surface fluid particle is an unknown too, and P = 0 holds half a row ``h`` beyond it.  Its
        empty support (the lattice sites it lacks, the dry wall and dummy particles counted among them)
        is filled with virtual particles carrying ``P_v = P_i (1 - d_v / h)``, the linear field through
        ``P_i`` that vanishes at ``h`` along the normal ``n = m / |m|``, ``d_v = o_v . n``.  Their pairs sum
        to ``sum_v c_v (P_v - P_i) = -(|m| / h) P_i``, with ``m = -sum_j c_ij (r_j - r_i)`` over the
        particles present (the full lattice's sum is zero): a Dirichlet weight ``|m| / h`` on the
        diagonal, exact for the hydrostatic field of a flat surface.  The row's density term counts
        compression only (the empty support is not expansion), and so does a wall row short of support
        beside its boundary's dry part (n <= beta n0 with a dry neighbour: at the waterline it otherwise
        asks for suction, -260 Pa at dp = 0.02, which drives the wall column of still water; a body's
        submerged ring, short of support too, keeps its row as it is).  The gradient
        (:mod:`taichi_mps.mps.correction`) fills the same support the same way, so the projection's two
        operators agree.

        An unknown whose row gets nothing (every neighbour a dummy or dry boundary, so no entry and no
        Dirichlet weight: a fluid particle on a dry deck has n = 0.44 n0, above the half row's floor)
        takes P = 0 (a unit diagonal, no source): CG breaks down on a row 0 = 0.
        """
        scale = self.laplacian_scale
        div_coeff = DIM / self.n0
        re = self.re
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            m = self.A.row_start[i]
            diag = 0.0
            offsum = 0.0
            b = 0.0
            if self.is_unknown[i] == 1:
                div = 0.0
                missing_moment = ti.Vector([0.0, 0.0])
                pi = self.position[i]
                vi = self.velocity[i]
                beside_dry = False
                half_row_row = self.is_surface[i] == 1
                boundary_row = self.kind[i] != FLUID
                for k in range(self.neighbour_count[i]):
                    j = self.neighbour[i, k]
                    kind = self.kind[j]
                    # (Taichi's ``and`` evaluates both sides: nested ifs keep interior rows cheap)
                    if half_row_row or boundary_row:
                        if self.surface.dry_boundary(j):
                            beside_dry = boundary_row
                            if half_row_row:
                                continue
                    if half_row_row:
                        if kind == DUMMY:     # outside the row, but part of the support
                            dx = self.position[j] - pi
                            missing_moment -= self.laplacian_coefficient(dx.norm()) * dx
                    if kind != DUMMY:
                        dx = self.position[j] - pi
                        r = dx.norm()
                        c = 0.0
                        w = 0.0
                        if r < re:      # (every listed pair is, at these positions)
                            inv_r, inv_s = pair_reciprocals(r, re)
                            c = scale * laplacian_weight_from(inv_r, inv_s, re)
                            w = kernel_weight_from(inv_s, re) * inv_r * inv_r
                        diag += c
                        if half_row_row:
                            missing_moment -= c * dx
                        if self.is_unknown[j] == 1:
                            self.A.col[m] = j
                            self.A.val[m] = c
                            offsum += c
                            m += 1
                        if self.in_divergence(i, j, kind):
                            div += (self.velocity[j] - vi).dot(dx) * w
                div *= div_coeff
                compression = (self.number_density[i] - self.n0) / self.n0
                if beside_dry and self.number_density[i] <= self.surface_high:
                    # a wall row short of support beside its boundary's dry part (at the waterline)
                    # asks for no suction
                    compression = ti.max(compression, 0.0)
                if half_row_row:
                    # P = 0 half a row out along the empty support's moment, extrapolated linearly
                    # into it: sum_v c_v (P_v - P_i) = -(|m| / h) P_i
                    diag += missing_moment.norm() / self.half_row
                    compression = ti.max(compression, 0.0)
                source = (1.0 - self.gamma) * self.rho / dt * div - self.gamma * self.rho / (dt * dt) * compression
                b = -source
                if diag == 0.0:
                    # coupled to nothing (a fluid particle whose whole support is dry boundary, e.g. one
                    # resting on a heeled body's dry deck): the row would be 0 = 0, which no pinning mends
                    # and CG breaks down on; it takes P = 0, and no other row refers to it
                    diag = 1.0
                    b = 0.0
            self.A.diag[i] = diag
            self.A.dirichlet_weight[i] = diag - offsum
            self.A.rhs[i] = b
            if self.is_unknown[i] == 0 and self.kind[i] != DUMMY:
                self.pressure[i] = 0.0

    @ti.kernel
    def count(self) -> ti.i32:
        """:meth:`count_entries` in a launch of its own; returns the off-diagonal entries."""
        self.count_entries()
        return self.A.row_start[self.n]

    @ti.kernel
    def fill_rows(self, dt: ti.f64):
        """:meth:`fill` in a launch of its own."""
        self.fill(dt)

