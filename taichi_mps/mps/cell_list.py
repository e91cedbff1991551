"""The cell list: particles sorted into cells of size re, each particle's neighbours and its number density.

Neighbour lists are built once per step at the temporary positions ``r*``; the viscous term of the next
step reuses them with current distances (particles move a small fraction of ``dp`` per step). The
number density is eq. 6, ``n_i = sum_j W(r_ij)``, summed over the same list in the same order.
"""
import numpy as np
import taichi as ti

from taichi_mps.geometry.lattice import DUMMY
from taichi_mps.mps.counting_sort import counting_for
from taichi_mps.mps.operators import kernel_weight


@ti.data_oriented
class CellList:
    """A background grid of ``ncx x ncy`` cells of size ``cell_size`` from ``(x0, y0)``, a counting sort of
    the particles into it, and up to ``max_neighbours`` neighbours within ``re`` a particle."""

    def __init__(self, fields, x0: float, y0: float, ncx: int, ncy: int, cell_size: float, re: float,
                 max_neighbours: int):
        self.n = fields.n
        self.serial = fields.serial
        self.position = fields.position
        self.kind = fields.kind
        self.number_density = fields.number_density
        self.flags = fields.flags
        self.grid_x0, self.grid_y0 = x0, y0
        self.ncx, self.ncy = ncx, ncy
        self.cell_size = cell_size
        self.re = re
        self.max_neighbours = max_neighbours
        ncell = ncx * ncy
        self.cell_count = ti.field(ti.i32, ncell)
        self.cell_start = ti.field(ti.i32, ncell + 1)
        self.cell_of = ti.field(ti.i32, self.n)
        self.cell_sorted = ti.field(ti.i32, self.n)
        self.neighbour = ti.field(ti.i32, (self.n, max_neighbours))
        self.neighbour_count = ti.field(ti.i32, self.n)
        self.counting = counting_for(fields.loops, ncell)

    @ti.func
    def cell_index(self, p):
        cx = int(ti.floor((p[0] - self.grid_x0) / self.cell_size))
        cy = int(ti.floor((p[1] - self.grid_y0) / self.cell_size))
        inside = 1
        if cx < 0 or cx >= self.ncx or cy < 0:
            inside = 0          # above the grid is allowed: a droplet over an open tank, clamped to the top row
        cx = ti.max(0, ti.min(self.ncx - 1, cx))
        cy = ti.max(0, ti.min(self.ncy - 1, cy))
        return cx, cy, inside

    @ti.func
    def count_cells(self):
        ti.loop_config(serialize=self.serial)
        for c in range(self.ncx * self.ncy):
            self.cell_count[c] = 0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            cx, cy, inside = self.cell_index(self.position[i])
            if inside == 0:
                self.flags[1] += 1
            c = cx * self.ncy + cy
            self.cell_of[i] = c
            ti.atomic_add(self.cell_count[c], 1)

    @ti.func
    def sort_into_cells(self):
        """Counting sort of the particles by cell (:mod:`taichi_mps.mps.counting_sort`): within a cell in
        particle order, so the neighbour lists come out the same on every backend."""
        self.counting.sort(self.n, self.cell_of, self.cell_count, self.cell_start, self.cell_sorted)

    @ti.func
    def build_neighbour_lists(self):
        """Each particle's neighbours within re, in cell order, and (as the same sum over the same list,
        in the same order, as the list) its number density ``n_i = sum_j W(r_ij)``, eq. 6.  A candidate's
        distance is taken (a square root) only when its square is within a hair of re^2, so the test is
        ``|r_j - r_i| < re`` exactly as written, for a third of the candidates."""
        re = self.re
        re_sq_slack = re * re * (1.0 + 1e-9)
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            count = 0
            density = 0.0
            if self.kind[i] != DUMMY:
                pi = self.position[i]
                cx, cy, inside = self.cell_index(pi)
                for ox, oy in ti.static(ti.ndrange((-1, 2), (-1, 2))):
                    nx, ny = cx + ox, cy + oy
                    if 0 <= nx < self.ncx and 0 <= ny < self.ncy:
                        c = nx * self.ncy + ny
                        for s in range(self.cell_start[c], self.cell_start[c + 1]):
                            j = self.cell_sorted[s]
                            d = self.position[j] - pi
                            if j != i and d.norm_sqr() < re_sq_slack:
                                r = d.norm()
                                if r < re:
                                    if count < ti.static(self.max_neighbours):
                                        self.neighbour[i, count] = j
                                        count += 1
                                        density += kernel_weight(r, re)
                                    else:
                                        self.flags[0] += 1
            self.neighbour_count[i] = count
            self.number_density[i] = density

    @ti.func
    def rebuild(self):
        """Cells, neighbour lists and number densities (eq. 6) at the current positions."""
        self.count_cells()
        self.sort_into_cells()
        self.build_neighbour_lists()

    @ti.kernel
    def update(self):
        """:meth:`rebuild` in a launch of its own (the step fuses it into its prediction kernel)."""
        self.rebuild()

    @ti.kernel
    def _copy_out(self, neighbour_count: ti.types.ndarray(), neighbour: ti.types.ndarray()):
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            count = self.neighbour_count[i]
            neighbour_count[i] = count
            for k in range(count):
                neighbour[i, k] = self.neighbour[i, k]

    def state_dict(self) -> dict:
        """The neighbour lists as numpy arrays (slots past a particle's count, which nothing reads, are 0)."""
        out = {"neighbour_count": np.empty(self.n, dtype=np.int32),
               "neighbour": np.zeros((self.n, self.max_neighbours), dtype=np.int32)}
        self._copy_out(out["neighbour_count"], out["neighbour"])
        return out

    def load_state_dict(self, state: dict):
        lists = state["neighbour"]
        if lists.shape[1] != self.max_neighbours:   # written with another capacity (counts never exceed either)
            resized = np.zeros((self.n, self.max_neighbours), dtype=lists.dtype)
            resized[:, :min(self.max_neighbours, lists.shape[1])] = lists[:, :self.max_neighbours]
            lists = resized
        self.neighbour.from_numpy(lists)
        self.neighbour_count.from_numpy(state["neighbour_count"])
