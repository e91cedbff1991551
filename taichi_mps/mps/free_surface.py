"""Free-surface detection (eqs. 17-19) and the half-row rule: which particles are unknowns of the pressure
equation, and which boundary particles are dry.

A particle with ``n < beta_low n0`` is on the surface, one with ``n > beta n0`` inside; in between it is
on the surface when ``|F| > alpha |F|_0`` (eq. 18). Surface fluid particles dense enough
(``n >= HALF_ROW_SURFACE_MIN_DENSITY n0``) still solve the pressure equation, with ``P = 0`` half a row
beyond them (docs/method/mps-step.md); sparser ones (spray, a lone particle) keep ``P = 0`` themselves.
"""
import taichi as ti

from taichi_mps.geometry.lattice import DUMMY, FLUID
from taichi_mps.mps.operators import DIM, kernel_weight_from, pair_reciprocals

#: surface particles with at least this number density (over n0) solve the PPE with P = 0 half a row beyond
#: them; a flat surface's top row has 0.67 n0 on the square lattice at re = 2.3 dp, a convex corner ~0.45
HALF_ROW_SURFACE_MIN_DENSITY = 0.4


@ti.data_oriented
class FreeSurface:
    """Eqs. 17-19 with the thresholds ``low = beta_low n0``, ``high = beta n0`` and ``f_limit = alpha |F|_0``."""

    def __init__(self, fields, cells, n0: float, re: float, low: float, high: float, f_limit: float):
        self.n = fields.n
        self.serial = fields.serial
        self.position = fields.position
        self.kind = fields.kind
        self.dummy_wall = fields.dummy_wall
        self.number_density = fields.number_density
        self.is_surface = fields.is_surface
        self.is_unknown = fields.is_unknown
        self.neighbour = cells.neighbour
        self.neighbour_count = cells.neighbour_count
        self.n0, self.re = n0, re
        self.surface_low, self.surface_high, self.surface_f_limit = low, high, f_limit
        self.half_row_surface_floor = HALF_ROW_SURFACE_MIN_DENSITY * n0

    @ti.func
    def detect(self):
        """Eqs. 17-19: n < beta_low n0 surface; n > beta n0 interior; between, surface if |F| > alpha |F|0.
        Unknowns: every non-dummy particle off the surface, and the surface fluid particles dense enough
        for the half-row rule."""
        low = self.surface_low
        high = self.surface_high
        f_limit = self.surface_f_limit
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            surface = 0
            if self.kind[i] != DUMMY:
                n = self.number_density[i]
                if n < low:
                    surface = 1
                elif n <= high:
                    F = self.support_asymmetry(i, False)
                    F *= DIM / self.n0
                    if F.norm() > f_limit:
                        surface = 1
            self.is_surface[i] = surface
            unknown = 1 if surface == 0 else 0
            if self.kind[i] == FLUID and self.number_density[i] >= self.half_row_surface_floor:
                unknown = 1
            self.is_unknown[i] = 1 if (self.kind[i] != DUMMY and unknown == 1) else 0
        self.detect_beside_dry_boundary(low, f_limit)

    @ti.func
    def detect_beside_dry_boundary(self, low, f_limit):
        """A fluid particle with a dry boundary neighbour (:meth:`dry_boundary`, from the pass above) is at
        the surface where its wet support, the dry particles counted as empty, is lopsided (eq. 19's
        test, whatever its number density).  Beside a wall's dry part the number density alone calls the
        top-row particle interior: its PPE row then asks for suction (-450 Pa at dp = 0.02) and the
        corner bursts into the wall (4.2 % of sqrt(gh) at 9.7 s of still water)."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == FLUID and self.number_density[i] >= low:
                beside_dry = False
                for k in range(self.neighbour_count[i]):
                    if self.dry_boundary(self.neighbour[i, k]):
                        beside_dry = True
                if beside_dry:
                    F = self.support_asymmetry(i, True)
                    self.is_surface[i] = 1 if F.norm() * DIM / self.n0 > f_limit else 0

    @ti.func
    def support_asymmetry(self, i, wet_only: ti.template()):
        """Eq. 18's ``sum_j (r_i - r_j) W_ij / r_ij`` before its ``DIM / n0``; ``wet_only`` leaves the dry
        boundary neighbours (:meth:`dry_boundary`) out."""
        F = ti.Vector([0.0, 0.0])
        for k in range(self.neighbour_count[i]):
            j = self.neighbour[i, k]
            take = True
            if ti.static(wet_only):
                take = not self.dry_boundary(j)
            if take:
                dx = self.position[i] - self.position[j]
                r = dx.norm()
                if r < self.re:
                    inv_r, inv_s = pair_reciprocals(r, self.re)
                    F += dx * inv_r * kernel_weight_from(inv_s, self.re)
        return F

    @ti.func
    def dry_boundary(self, j) -> ti.i32:
        """A wall, dummy or body particle outside the PPE (a Dirichlet wall particle above the water, or a
        dummy behind one): a surface particle counts it as empty support."""
        dry = False
        if self.kind[j] == DUMMY:
            dry = self.is_unknown[self.dummy_wall[j]] == 0
        elif self.kind[j] != FLUID:
            dry = self.is_unknown[j] == 0
        return dry

    @ti.kernel
    def update(self):
        """:meth:`detect` in a launch of its own."""
        self.detect()
