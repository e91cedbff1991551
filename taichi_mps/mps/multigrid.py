"""Cell-aggregation multigrid preconditioner for the PPE (``solver.preconditioner: multigrid``).

The unknowns are aggregated by the cells of a background grid: level 1 has cells of 2 dp (a 2 x 2 block
of the initial lattice), each further level merges 2 x 2 cells, down to a grid of a few cells.  The
prolongation is piecewise constant (unsmoothed aggregation) and every coarse operator is the Galerkin
product ``A_{l+1} = P^T A_l P``, assembled each step from the fine matrix by summing entries into the
cells of their two ends.  Because the aggregates are cells, a coarse operator is a dense stencil on a
structured grid of 3 x 3 entries.  A fine pair in cells two apart (possible once particles move off the
lattice: on it, pairs in 2-dp cells two apart are at least 3 dp apart) is lumped into the diagonals of its
two cells (row sums and symmetry kept), so level 1 needs no 5 x 5 stencil.

One application ``z = M r`` is a symmetric V-cycle.  On the particles: one damped-Jacobi sweep (weight
``FINE_OMEGA``, 0.9) from zero before the coarse correction and one after.  On every cell level: ``SWEEPS``
Gauss-Seidel sweeps before the coarse correction and as many after, in the opposite order (lexicographic
forward down the V, backward up it), the correction scaled by ``overcorrection`` (unsmoothed aggregation
under-corrects smooth errors; a factor 1.8 restores the convergence rate), and ``COARSEST_GS_PAIRS``
forward + backward pairs on the coarsest level.  A backward sweep is the adjoint of a forward one, so
the V-cycle is symmetric and preconditions CG.  The second sweep's residual is not a second product
with A: each particle's row of A P (nine cell sums, stored by :meth:`CellMultigrid.build`) gives the
coarse correction's share of it (:meth:`CellMultigrid.apply`).  Empty cells (no unknowns) have a zero
diagonal and are skipped.

Why Gauss-Seidel on the cells rather than damped Jacobi (measured with the Jacobi cell smoother, since
deleted, in docs/performance.md): fewer CG iterations a step and a cheaper step.  A sweep updates in place, so it needs no second pass to copy the new values, and each
update already sees its neighbours' new ones; the serial sweeps visit, column by column, only the rows
that can hold unknowns (``column_rows``: on the 20,000-particle dam break at 0.12 s, 5,162 cells of level 1
instead of the occupied box's 19,190, the serial hierarchy 1.0 -> 0.6 ms a V-cycle and a step 11-14 %
faster with the same answers to the bit).  Where cell levels run in parallel (a GPU's large levels, below), the
sweep visits the four colours of a 2 x 2 colouring in turn (no two cells of a colour are stencil
neighbours, so each colour is one parallel loop): a valid Gauss-Seidel, but in another order, and 1.6
iterations a step weaker than the lexicographic one on a CPU.

Layout: all cell levels live in flat fields (level ``l`` at ``offset[l]``), their shapes in small fields
too, so one piece of code serves every level.  The flat fields have a zero margin of more than a cell
column at both ends, so the 3 x 3 stencil reads its nine values with no bounds checks: a neighbour off
the grid (past the level's first or last column, or the wrap-around past a column's end) is a cell of
the margin or of the level beside it, always finite, and its stencil entry is zero.

On a CPU every cell level runs serially, and the V-cycle's cell hierarchy is one serial task with a
run-time loop over the levels: its code no longer grows with the number of levels, which took the
V-cycle kernel's cold compile from 16.9 s to ~2 s for a 0.8 m tank (5 levels).  Where cell levels run
in parallel (a GPU, levels of 8,192 cells or more), each such level is statically unrolled into its own
top-level loops, as a parallel loop must be, and the smaller levels below them run as the same serial
task (from ``first_serial_level``): each unrolled level costs ~3 s of compile on a CPU's LLVM (all six
of the dam-break tank's: 27 s), and the paper-size tank has two large levels of eight.
"""

import math

import taichi as ti

#: the damped-Jacobi weight of the sweeps on the particles; the cell levels' Gauss-Seidel sweeps a level
#: (down and up), the coarsest level's forward + backward pairs, and the coarse correction's scale.  Tuned
#: on the paper-size still-water tank (bench/step.py, dp = 0.004, tolerance 1e-8; the iterations of each
#: setting are in docs/performance.md): a correction scaled by 2 or more no longer reduces the A-norm error
FINE_OMEGA = 0.9
SWEEPS = 2
COARSEST_GS_PAIRS = 2
OVERCORRECTION = 1.8

MIN_CELLS = 16


#: the 3 x 3 stencil's centre entry
CENTRE = 4


@ti.data_oriented
class CellLevels:
    """The operations on the cell levels of the hierarchy, level by level: the 3 x 3 stencil, the
    transfers to and from a parent level, Gauss-Seidel sweeps (serial, lexicographic; or in four colours
    where a level runs in parallel), and the cell part of the V-cycle.  :class:`CellMultigrid` holds the
    fields they work on and builds them from the fine matrix."""

    # ------------------------------------------------------------------ level-generic cell operations
    @ti.func
    def stencil_apply(self, l, x: ti.template(), c):
        """(A_l x)_c for the cell with local index c of level l (x a flat field over all levels; no bounds
        checks: see the module docstring)."""
        g = self.level_offset[l] + c
        ny = self.level_ny[l]
        y = 0.0
        for ox, oy in ti.static(ti.ndrange((-1, 2), (-1, 2))):
            y += self.A[g, (ox + 1) * 3 + oy + 1] * x[g + ox * ny + oy]
        return y

    @ti.func
    def parent(self, l, c):
        """Flat index of cell c's parent on level l + 1."""
        ny = self.level_ny[l]
        cx, cy = c // ny, c % ny
        return self.level_offset[l + 1] + (cx // 2) * self.level_ny[l + 1] + cy // 2

    @ti.func
    def restrict_residual(self, l, c):
        g = self.level_offset[l] + c
        if self.A[g, CENTRE] > 0.0:
            ti.atomic_add(self.r[self.parent(l, c)], self.r[g] - self.stencil_apply(l, self.e, c))

    @ti.func
    def prolong_correction(self, l, c):
        g = self.level_offset[l] + c
        if self.A[g, CENTRE] > 0.0:
            self.e[g] += OVERCORRECTION * self.e[self.parent(l, c)]

    @ti.func
    def galerkin_restrict(self, l, c):
        """Add cell c's stencil row of A_l into its parent's row of A_{l+1} (A_{l+1} = P^T A_l P)."""
        g = self.level_offset[l] + c
        if self.A[g, CENTRE] != 0.0:
            ny = self.level_ny[l]
            cx, cy = c // ny, c % ny
            C = self.parent(l, c)
            for ox, oy in ti.static(ti.ndrange((-1, 2), (-1, 2))):
                a = self.A[g, (ox + 1) * 3 + oy + 1]
                if a != 0.0:
                    Ox = (cx + ox) // 2 - cx // 2
                    Oy = (cy + oy) // 2 - cy // 2
                    ti.atomic_add(self.A[C, (Ox + 1) * 3 + Oy + 1], a)

    @ti.func
    def gauss_seidel_update(self, l, c, fresh: ti.template()):
        """e_c = (r_c - sum_{j != c} a_cj e_j) / a_cc in place on cell c of level l.  An empty cell (its
        inverse diagonal is zero) is skipped, so it stays at zero: a dam break's box of occupied cells is
        up to two-thirds empty, and the skip cut its V-cycle by 14-38 % (bench/dam_break.py's tank).
        ``fresh``: the offset in y (-1 or +1) of the neighbour the previous update wrote, whose term is
        added last so that the chain from one update to the next is one multiply-add long; 0 where there
        is none (a colour of the parallel sweep)."""
        g = self.level_offset[l] + c
        inverse_diagonal = self.inverse_diagonal[g]
        if inverse_diagonal != 0.0:
            ny = self.level_ny[l]
            y = self.r[g]
            for ox, oy in ti.static(ti.ndrange((-1, 2), (-1, 2))):
                if ti.static((ox, oy) != (0, 0) and (ox, oy) != (0, fresh)):
                    y -= self.A[g, (ox + 1) * 3 + oy + 1] * self.e[g + ox * ny + oy]
            if ti.static(fresh != 0):
                y -= self.A[g, CENTRE + fresh] * self.e[g + fresh]
            self.e[g] = y * inverse_diagonal

    @ti.func
    def colour_cell(self, l, colour, j):
        """Local index of the j-th cell of a colour of level l's 2 x 2 colouring."""
        ny = self.level_ny[l]
        ax, ay = colour // 2, colour % 2
        per_column = (ny - ay + 1) // 2
        return (ax + 2 * (j // per_column)) * ny + ay + 2 * (j % per_column)

    @ti.func
    def colour_cells(self, l, colour):
        ax, ay = colour // 2, colour % 2
        return ((self.level_nx[l] - ax + 1) // 2) * ((self.level_ny[l] - ay + 1) // 2)

    @ti.func
    def zero_correction(self, l, c):
        self.e[self.level_offset[l] + c] = 0.0

    @ti.func
    def level_cells(self, l):
        return self.level_nx[l] * self.level_ny[l]

    @ti.func
    def occupied(self, l):
        """Columns x0..x1 and rows y0..y1 of level l that can hold unknowns (the finest level's box, halved
        per level).  Every cell outside has a zero row and zero couplings, so its stale values are
        multiplied by zero; within a column the serial hierarchy visits only rows
        :meth:`column_rows` (a dam break's box is three-quarters empty: the floor's wall layer spans the
        tank, the water column only part of it)."""
        return (self.box[0] >> l, self.box[1] >> l, self.box[2] >> l, self.box[3] >> l)

    @ti.func
    def column_rows(self, l, cx):
        """The first and last row of column cx of level l that can hold unknowns (first > last if none)."""
        k = self.level_column_offset[l] + cx
        return self.column_first[k], self.column_last[k]

    @ti.func
    def gauss_seidel_serial(self, l, sweeps, backward: ti.template()):
        """Lexicographic Gauss-Seidel sweeps on the occupied cells of level l, backward (the adjoint of
        forward) if ``backward``."""
        x0, x1, _, _ = self.occupied(l)
        ny = self.level_ny[l]
        for sweep in range(sweeps):
            for kx in range(x1 - x0 + 1):
                cx = x1 - kx if ti.static(backward) else x0 + kx
                y0, y1 = self.column_rows(l, cx)
                for ky in range(y1 - y0 + 1):
                    if ti.static(backward):
                        self.gauss_seidel_update(l, cx * ny + y1 - ky, 1)
                    else:
                        self.gauss_seidel_update(l, cx * ny + y0 + ky, -1)

    # the serial hierarchy: the body of one serial task, run-time loops over levels, sweeps and cells
    @ti.func
    def cell_hierarchy_serial(self, first):
        """Levels first .. L of the V-cycle on the restricted residual r_first, as 2 (L - first) + 1 stages
        over one body: down (from zero, SWEEPS forward sweeps, the residual restricted to the parent
        level), the coarsest level (from zero, COARSEST_GS_PAIRS forward + backward pairs), up (the
        parent's correction prolonged, SWEEPS backward sweeps)."""
        L = self.levels - 1 - first
        for stage in range(2 * L + 1):
            l = first + (stage if stage <= L else 2 * L - stage)
            x0, x1, _, _ = self.occupied(l)
            ny = self.level_ny[l]
            if stage <= L:
                for cx in range(x0, x1 + 1):
                    y0, y1 = self.column_rows(l, cx)
                    for cy in range(y0, y1 + 1):
                        self.zero_correction(l, cx * ny + cy)
                if stage < L:
                    self.gauss_seidel_serial(l, SWEEPS, False)
                    for cx in range(x0, x1 + 1):
                        y0, y1 = self.column_rows(l, cx)
                        for cy in range(y0, y1 + 1):
                            self.restrict_residual(l, cx * ny + cy)
                else:
                    for pair in range(COARSEST_GS_PAIRS):
                        self.gauss_seidel_serial(l, 1, False)
                        self.gauss_seidel_serial(l, 1, True)
            else:
                for cx in range(x0, x1 + 1):
                    y0, y1 = self.column_rows(l, cx)
                    for cy in range(y0, y1 + 1):
                        self.prolong_correction(l, cx * ny + cy)
                self.gauss_seidel_serial(l, SWEEPS, True)

    # the large levels where cell levels run in parallel (e.g. on a GPU): each one unrolled
    @ti.func
    def gauss_seidel_colours_static(self, l: ti.template(), backward: ti.template()):
        """One Gauss-Seidel sweep of an unrolled level: the four colours in turn, each a parallel loop."""
        for k in ti.static(range(4)):
            colour = ti.static(3 - k if backward else k)
            ti.loop_config(serialize=self.level_serial[l])
            for j in range(self.colour_cells(l, colour)):
                self.gauss_seidel_update(l, self.colour_cell(l, colour, j), 0)

    @ti.func
    def coarsest_colours_static(self):
        """The coarsest level where every level runs in parallel: from zero, COARSEST_GS_PAIRS forward +
        backward four-colour sweeps."""
        l = ti.static(self.levels - 1)
        ti.loop_config(serialize=self.level_serial[l])
        for c in range(ti.static(self.shape[l][0] * self.shape[l][1])):
            self.zero_correction(l, c)
        for _ in ti.static(range(COARSEST_GS_PAIRS)):
            self.gauss_seidel_colours_static(l, False)
            self.gauss_seidel_colours_static(l, True)

    @ti.func
    def cell_hierarchy(self):
        """The levels above ``first_serial_level`` unrolled into parallel loops (none on a CPU), the rest as
        one serial task."""
        first = ti.static(min(self.first_serial_level, self.levels - 1))
        for l in ti.static(range(first)):
            n = ti.static(self.shape[l][0] * self.shape[l][1])
            ti.loop_config(serialize=self.level_serial[l])
            for c in range(n):
                self.zero_correction(l, c)
            for _ in ti.static(range(SWEEPS)):
                self.gauss_seidel_colours_static(l, False)
            ti.loop_config(serialize=self.level_serial[l])
            for c in range(n):
                self.restrict_residual(l, c)
        if ti.static(self.first_serial_level < self.levels):
            ti.loop_config(serialize=True)
            for _ in range(1):
                self.cell_hierarchy_serial(first)
        else:
            self.coarsest_colours_static()
        for k in ti.static(range(first)):
            l = ti.static(first - 1 - k)
            n = ti.static(self.shape[l][0] * self.shape[l][1])
            ti.loop_config(serialize=self.level_serial[l])
            for c in range(n):
                self.prolong_correction(l, c)
            for _ in ti.static(range(SWEEPS)):
                self.gauss_seidel_colours_static(l, True)



@ti.data_oriented
class CellMultigrid(CellLevels):
    """A global preconditioner of :class:`taichi_mps.mps.pcg.PCG`: :meth:`prepare` builds the hierarchy from
    this step's ``matrix``, :meth:`apply` is one V-cycle.  ``cells``: the cell list whose grid the cells of
    level 1 (2 dp) tile; ``scratch``: a particle field free while the V-cycle runs (CG's ``A p``)."""

    pointwise = False

    def __init__(self, fields, cells, matrix, scratch, dp: float):
        self.n = fields.n
        self.position = fields.position
        self.is_unknown = fields.is_unknown
        self.matrix = matrix
        self.fine_omega = FINE_OMEGA
        width = cells.ncx * cells.cell_size
        height = cells.ncy * cells.cell_size
        self.x0, self.y0 = cells.grid_x0, cells.grid_y0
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
        if max(self.shape[0]) >= 32768:
            raise ValueError(f"multigrid: level 1 has {self.shape[0][0]} x {self.shape[0][1]} cells of 2 dp; at "
                             "most 32,767 a side (its cells' coordinates are packed in 16 bits each): use a "
                             "coarser spacing or solver.preconditioner: jacobi")
        #: the zero margin at each end of the flat fields (see the module docstring)
        self.margin = self.shape[0][1] + 2
        self.offsets = [self.margin]
        for nx, ny in self.shape:
            self.offsets.append(self.offsets[-1] + nx * ny)
        total = self.offsets[-1] + self.margin
        self.total = total
        self.A = ti.field(ti.f64, (total, 9))
        self.r = ti.field(ti.f64, total)
        self.e = ti.field(ti.f64, total)
        self.t = ti.field(ti.f64, total)
        self.inverse_diagonal = ti.field(ti.f64, total)
        #: the finest level's cells holding unknowns lie in columns box[0]..box[1], rows box[2]..box[3]
        self.box = ti.field(ti.i32, 4)
        #: per column of every level, the first and last row that can hold unknowns (column x of level l
        #: at ``column_offsets[l] + x``; an empty column has first > last)
        self.column_offsets = [0]
        for nx, _ in self.shape:
            self.column_offsets.append(self.column_offsets[-1] + nx)
        self.column_first = ti.field(ti.i32, self.column_offsets[-1])
        self.column_last = ti.field(ti.i32, self.column_offsets[-1])
        self.level_column_offset = ti.field(ti.i32, self.levels + 1)
        for l, off in enumerate(self.column_offsets):
            self.level_column_offset[l] = off
        self.level_offset = ti.field(ti.i32, self.levels + 1)
        self.level_nx = ti.field(ti.i32, self.levels)
        self.level_ny = ti.field(ti.i32, self.levels)
        for l, (nx, ny) in enumerate(self.shape):
            self.level_nx[l] = nx
            self.level_ny[l] = ny
        for l, off in enumerate(self.offsets):
            self.level_offset[l] = off
        self.fine_cell = ti.field(ti.i32, self.n)
        #: the V-cycle's fine scratch r - A z: CG's A p, free between a CG iteration's two halves (the
        #: matrix half computes and uses it before the V-cycle, and the next one overwrites it)
        self.fine_tmp = scratch
        #: each unknown's cell of level 1 as column * 65536 + row, for the Galerkin setup (one 32-bit
        #: integer: Taichi 1.7.4's SPIR-V backend refuses 8- and 16-bit fields, taichi-dev/taichi#8758)
        self.fine_cell_column_row = ti.field(ti.i32, self.n)
        #: each unknown's row of A P, its couplings summed per cell of level 1, 3 x 3 around its own (a
        #: pair farther apart lumped into its own cell, as in :meth:`build`): the V-cycle's second sweep
        #: takes its coarse term from it instead of a second product with A (see :meth:`vcycle`)
        self.coupling = ti.field(ti.f64, (self.n, 9))
        #: 1 where an unknown's row has a pair more than a cell apart (its coupling lumps that pair)
        self.has_far_pair = ti.field(ti.i32, self.n)
        self.serial = fields.serial
        self.streaming_serial = fields.streaming_serial
        #: a level runs serially where the streaming loops do (a CPU) or below the policy's serial_cells
        self.level_serial = [fields.streaming_serial or nx * ny < fields.loops.serial_cells for nx, ny in self.shape]
        #: levels from this one down run serially (levels only shrink), as one task with a run-time level
        #: loop; the levels above it (none on a CPU) are unrolled into parallel loops
        self.first_serial_level = self.level_serial.index(True) if True in self.level_serial else self.levels

    @property
    def hierarchy_serial(self) -> bool:
        """Every cell level serial (always on a CPU)."""
        return self.first_serial_level == 0

    def field_bytes(self) -> int:
        return self.total * (9 + 4) * 8 + self.n * (4 + 4 + 4 + 9 * 8) + self.column_offsets[-1] * 8

    # ------------------------------------------------------------------ setup: Galerkin operators
    @ti.kernel
    def build(self):
        nx1, ny1 = ti.static(self.shape[0])
        ti.loop_config(serialize=self.streaming_serial)
        for g in range(self.total):
            for k in ti.static(range(9)):
                self.A[g, k] = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                p = self.position[i]
                cx = ti.max(0, ti.min(nx1 - 1, int(ti.floor((p[0] - self.x0) / self.h1))))
                cy = ti.max(0, ti.min(ny1 - 1, int(ti.floor((p[1] - self.y0) / self.h1))))
                self.fine_cell[i] = self.offsets[0] + cx * ny1 + cy
                self.fine_cell_column_row[i] = (cx << 16) | cy
            else:
                self.fine_cell[i] = -1
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            c = self.fine_cell[i]
            if c >= 0:
                me = self.fine_cell_column_row[i]
                row = ti.Vector([0.0] * 9)
                row[CENTRE] = self.matrix.diag[i]
                far = 0
                for q in range(self.matrix.row_start[i], self.matrix.row_start[i + 1]):
                    other = self.fine_cell_column_row[self.matrix.col[q]]
                    ox = (other >> 16) - (me >> 16)
                    oy = (other & 0xFFFF) - (me & 0xFFFF)
                    k = CENTRE       # lumped into the diagonal unless a neighbour cell: see the module docstring
                    if -1 <= ox <= 1 and -1 <= oy <= 1:
                        k = (ox + 1) * 3 + oy + 1
                    else:
                        far = 1
                    row[k] -= self.matrix.val[q]
                self.has_far_pair[i] = far
                for k in ti.static(range(9)):
                    self.coupling[i, k] = row[k]
                    if row[k] != 0.0:
                        ti.atomic_add(self.A[c, k], row[k])
        first = ti.static(min(self.first_serial_level, self.levels - 1))
        for l in ti.static(range(first)):
            ti.loop_config(serialize=self.level_serial[l])
            for c in range(ti.static(self.shape[l][0] * self.shape[l][1])):
                self.galerkin_restrict(l, c)
        if ti.static(first < self.levels - 1):
            ti.loop_config(serialize=True)
            for _ in range(1):
                for l in range(first, self.levels - 1):
                    for c in range(self.level_cells(l)):
                        self.galerkin_restrict(l, c)
        # the inverse diagonals, and the box of the finest level's occupied cells (a loop of no atomic
        # contention where streaming loops are serial, as on a CPU)
        self.box[0] = nx1
        self.box[1] = -1
        self.box[2] = ny1
        self.box[3] = -1
        ti.loop_config(serialize=self.streaming_serial)
        for x in range(nx1):
            self.column_first[x] = ny1
            self.column_last[x] = -1
        ti.loop_config(serialize=self.streaming_serial)
        for g in range(self.offsets[0], self.offsets[-1]):
            d = self.A[g, CENTRE]
            self.inverse_diagonal[g] = 1.0 / d if d > 0.0 else 0.0
            if d > 0.0 and g < self.offsets[1]:
                c = g - self.offsets[0]
                ti.atomic_min(self.box[0], c // ny1)
                ti.atomic_max(self.box[1], c // ny1)
                ti.atomic_min(self.box[2], c % ny1)
                ti.atomic_max(self.box[3], c % ny1)
                ti.atomic_min(self.column_first[c // ny1], c % ny1)
                ti.atomic_max(self.column_last[c // ny1], c % ny1)
        # a coarse column's rows: those its two child columns' rows fall in (only the serial levels read them)
        if ti.static(self.first_serial_level < self.levels):
            self.coarse_column_rows()

    @ti.func
    def coarse_column_rows(self):
        ti.loop_config(serialize=True)
        for _ in range(1):
            for l in range(self.levels - 1):
                below = self.level_column_offset[l]
                above = self.level_column_offset[l + 1]
                for x in range(self.level_nx[l + 1]):
                    lo = self.column_first[below + 2 * x]
                    hi = self.column_last[below + 2 * x]
                    if 2 * x + 1 < self.level_nx[l]:
                        lo = ti.min(lo, self.column_first[below + 2 * x + 1])
                        hi = ti.max(hi, self.column_last[below + 2 * x + 1])
                    self.column_first[above + x] = lo >> 1
                    self.column_last[above + x] = hi >> 1

    # ------------------------------------------------------------------ the V-cycle
    @ti.func
    def cell_offset(self, k):
        """Flat offset on level 1 of the k-th cell of the 3 x 3 block around a cell (k = CENTRE: itself)."""
        return (k // 3 - 1) * self.shape[0][1] + k % 3 - 1

    @ti.func
    def zero_cell_residuals(self):
        """r = 0 on every level's cells that can hold unknowns (on a CPU, the rows of
        :meth:`column_rows` of the occupied columns: no other cell's r is read), or on every cell."""
        if ti.static(self.hierarchy_serial):
            ti.loop_config(serialize=True)
            for _ in range(1):
                for l in range(self.levels):
                    x0, x1, y0_, y1_ = self.occupied(l)
                    ny = self.level_ny[l]
                    for cx in range(x0, x1 + 1):
                        y0, y1 = self.column_rows(l, cx)
                        for cy in range(y0, y1 + 1):
                            self.r[self.level_offset[l] + cx * ny + cy] = 0.0
        else:
            ti.loop_config(serialize=self.streaming_serial)
            for g in range(self.offsets[0], self.offsets[-1]):
                self.r[g] = 0.0

    @ti.func
    def smooth_and_restrict(self, r: ti.template(), z: ti.template()):
        """With z = omega r / diag: fine_tmp = r - A z on the unknowns, and level 1's residual, those
        summed into their cells, in the same pass."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            c = self.fine_cell[i]
            if c >= 0:
                s = r[i] - self.matrix.row_times(z, i)
                self.fine_tmp[i] = s
                ti.atomic_add(self.r[c], s)

    @ti.func
    def prolonged_product(self, i, c):
        """(A P e)_i for unknown i in cell c of level 1: its nine cell sums times e, or, for a row with a
        pair more than a cell apart (which :attr:`coupling` lumps), the row itself."""
        y = 0.0
        if self.has_far_pair[i] == 0:
            for k in ti.static(range(9)):
                y += self.coupling[i, k] * self.e[c + self.cell_offset(k)]
        else:
            y = self.matrix.diag[i] * self.e[c]
            for m in range(self.matrix.row_start[i], self.matrix.row_start[i + 1]):
                y -= self.matrix.val[m] * self.e[self.fine_cell[self.matrix.col[m]]]
        return y

    @ti.func
    def vcycle(self, r: ti.template(), z: ti.template()):
        """z = M^{-1} r (r, z: fine fields over the particles); returns r.z (summed in the last pass).

        On the particles: z1 = omega D^-1 r, s = r - A z1, the cells' correction e from level 1's
        residual ``P^T s``, then ``z = z1 + g P e + omega D^-1 (s - g A P e)`` (g the overcorrection):
        the second sweep's residual ``r - A (z1 + g P e)`` without a second product with A, as ``A P e``
        is nine products a particle (:meth:`prolonged_product`).  So ``M^-1 = S + g R^T V R`` with the
        symmetric two-sweep Jacobi ``S = 2 omega D^-1 - omega^2 D^-1 A D^-1``,
        ``R = P^T (I - omega A D^-1)`` and V the cell hierarchy: symmetric, as CG needs."""
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                z[i] = self.fine_omega * r[i] / self.matrix.diag[i]
        self.zero_cell_residuals()
        self.smooth_and_restrict(r, z)
        self.cell_hierarchy()
        # back to the fine level: prolongation and post-smoothing, in one pass (no neighbour's z needed)
        rz = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            c = self.fine_cell[i]
            if c >= 0:
                coarse = self.prolonged_product(i, c)
                zi = z[i] + OVERCORRECTION * self.e[c] \
                    + self.fine_omega * (self.fine_tmp[i] - OVERCORRECTION * coarse) / self.matrix.diag[i]
                z[i] = zi
                rz += r[i] * zi
        return rz

    # ------------------------------------------------------------------ the preconditioner interface
    def prepare(self):
        """The hierarchy's Galerkin operators from this step's matrix (:meth:`build`)."""
        self.build()

    @ti.func
    def apply(self, r: ti.template(), z: ti.template()):
        """z = M^-1 r by one V-cycle (:meth:`vcycle`); returns r.z."""
        return self.vcycle(r, z)
