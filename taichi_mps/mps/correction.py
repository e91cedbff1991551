"""The pressure correction (eqs. 15-16): dummy pressures, the pressure gradient, and the corrected velocities.

``u = u* - dt / rho grad P``, ``r = r_n + dt u``; the dummies' pressure is extrapolated hydrostatically from
their nearest wall particle, ``P_d = max(0, P_w - rho f.(r_w - r_d))`` with ``f`` the body force.
"""
import taichi as ti

from taichi_mps.geometry.lattice import DUMMY, FLUID
from taichi_mps.mps.operators import DIM, kernel_weight_from, pair_reciprocals


@ti.data_oriented
class PressureCorrection:
    """Eqs. 15-16 on the shared fields; ``surface`` tells the dry boundary particles (the half-row rule),
    ``body_force`` the hydrostatic gradient the dummies are extrapolated with."""

    def __init__(self, fields, cells, surface, body_force, re: float, rho: float, gradient_norm: float,
                 half_row: float):
        self.n = fields.n
        self.serial = fields.serial
        self.position = fields.position
        self.position_n = fields.position_n
        self.velocity = fields.velocity
        self.acceleration = fields.acceleration
        self.kind = fields.kind
        self.dummy_wall = fields.dummy_wall
        self.pressure = fields.pressure
        self.is_surface = fields.is_surface
        self.is_unknown = fields.is_unknown
        self.neighbour = cells.neighbour
        self.neighbour_count = cells.neighbour_count
        self.surface = surface
        self.body_force = body_force
        self.re, self.rho = re, rho
        #: N = sum_j W(r_j) r_j on the lattice: the W/r gradient's normaliser
        self.gradient_norm = gradient_norm
        self.half_row = half_row

    @ti.func
    def extrapolate_dummy_pressure(self):
        """P_d = max(0, P_w - rho f.(r_w - r_d)) from the nearest wall particle w."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == DUMMY:
                w = self.dummy_wall[i]
                g = self.body_force.at(self.position[w])
                p = self.pressure[w] - self.rho * g.dot(self.position[w] - self.position[i])

                self.pressure[i] = ti.max(p, 0.0)

    @ti.func
    def pair_weight(self, i, j):
        """The gradient's pair: ``r_j - r_i``, its length and the weight ``w / r``."""
        dx = self.position[j] - self.position[i]
        r = dx.norm()
        inv_r, inv_s = pair_reciprocals(r, self.re)
        w = kernel_weight_from(inv_s, self.re) if r < self.re else 0.0
        g = w * inv_r
        return dx, r, g

    @ti.func
    def pressure_acceleration(self):
        """-grad(P)/rho (eq. 15): ``sum_j (P_j - P_hat_i) (r_j - r_i) w(r_ij)``, ``P_hat_i`` the neighbourhood's
        minimum, pair weight ``w = W/r``, corrected by the particle's moment matrix so that it is exact for
        linear fields; pressures clipped at 0.

        Why ``W/r`` rather than eq. 5's ``W/r^2``: sliding one column of a square lattice vertically by
        ``delta`` under a pair pressure ``C > 0`` changes its acceleration by ``(D C / n rho) sum_j [g + g'
        dy^2 / r] delta`` (``g = w / r``, sum over the other columns' bonds).  On the re = 2.3 dp lattice
        that sum is +0.063 for ``W/r^2``: a negative shear stiffness, the side-wall column-sliding mode
        that blew still water up; it is -0.479 for ``W/r`` (restoring).

        The correction replaces the scalar normaliser by the inverse of the particle's own moment matrix
        ``M_i = sum_j w (r_j - r_i)(r_j - r_i)^T``, which equals ``(N/2) I`` on the full lattice (so nothing
        changes in the interior) and makes the gradient of a linear field exact on any support: a surface
        particle then feels exactly ``rho g`` in still water instead of 75 % of it.  A particle with too few
        or collinear neighbours keeps the scalar normaliser, its own sum ``max(sum_j w r_j^2, N/2)``.

        A surface particle solving the PPE leaves its dry boundary neighbours out and fills its empty
        support with the virtual particles ``P_v = P_i (1 - d_v / h)`` of its PPE row.  Their pairs add
        ``(P_i - P_hat_i) m_w - (P_i / h) M_v n`` to the sum, ``m_w = -sum_j g_ij (r_j - r_i)`` the empty
        support's first moment, ``M_v = (N/2) I - M_i`` its second and ``n = m_w / |m_w|``; the moment
        matrix is then the full lattice's ``(N/2) I``.  The gradient is exact for a linear field that
        vanishes half a row out, whatever ``P_hat_i`` (it cancels), and a top particle that rises or sinks
        against the row below feels the half-row condition push it back (docs/journal/stability.md)."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == FLUID:
                pi = ti.max(self.pressure[i], 0.0)
                p_ref = pi
                for k in range(self.neighbour_count[i]):
                    j = self.neighbour[i, k]
                    p_ref = ti.min(p_ref, ti.max(self.pressure[j], 0.0))
                grad = ti.Vector([0.0, 0.0])
                moment = ti.Matrix([[0.0, 0.0], [0.0, 0.0]])
                first_moment = ti.Vector([0.0, 0.0])
                local_norm = 0.0
                half_row_row = False
                if self.is_surface[i] == 1:
                    half_row_row = self.is_unknown[i] == 1
                for k in range(self.neighbour_count[i]):
                    j = self.neighbour[i, k]
                    dx, r, g = self.pair_weight(i, j)
                    pj = ti.max(self.pressure[j], 0.0)
                    pair = pj - p_ref
                    grad += pair * g * dx
                    local_norm += g * r * r
                    moment += g * dx.outer_product(dx)
                if half_row_row:
                    # a second pass over the few surface rows, so that the interior's loop above stays
                    # the paper's: the dry boundary neighbours taken back out, the first moment summed
                    for k in range(self.neighbour_count[i]):
                        j = self.neighbour[i, k]
                        dx, r, g = self.pair_weight(i, j)
                        if self.surface.dry_boundary(j):
                            grad -= (ti.max(self.pressure[j], 0.0) - p_ref) * g * dx
                            local_norm -= g * r * r
                            moment -= g * dx.outer_product(dx)
                        else:
                            first_moment += g * dx
                norm = ti.max(local_norm, 0.5 * self.gradient_norm)
                corrected = False
                if half_row_row:
                    # the empty support filled with P_v = P_i (1 - d_v / h), as the PPE row has it: its
                    # pairs add (P_i - P_hat) m - (P_i / h) M_v n, the lattice's moment then complete
                    full = 0.5 * self.gradient_norm
                    empty_first = -first_moment
                    empty_second = ti.Matrix([[full, 0.0], [0.0, full]]) - moment
                    length = empty_first.norm()
                    if length > 0.0:
                        normal = empty_first / length
                        grad += (pi - p_ref) * empty_first - (pi / self.half_row) * (empty_second @ normal)
                        self.acceleration[i] = -grad / (full * self.rho)
                        corrected = True
                # a particle with too few or collinear neighbours keeps the scalar normalisation
                if not corrected and moment.determinant() > 0.05 * (0.5 * self.gradient_norm) ** 2:
                    self.acceleration[i] = -(moment.inverse() @ grad) / self.rho
                    corrected = True
                if not corrected:
                    self.acceleration[i] = -DIM / norm * grad / self.rho

    @ti.func
    def correct(self, dt):
        """u = u* - dt/rho grad P;  r = r_n + dt u (eq. 16); returns the largest fluid speed."""
        speed = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == FLUID:
                self.velocity[i] += dt * self.acceleration[i]
                self.position[i] = self.position_n[i] + dt * self.velocity[i]
                speed = ti.max(speed, self.velocity[i].norm())
        return speed

    @ti.kernel
    def dummies(self):
        """:meth:`extrapolate_dummy_pressure` in a launch of its own."""
        self.extrapolate_dummy_pressure()

    @ti.kernel
    def gradient(self):
        """:meth:`pressure_acceleration` in a launch of its own."""
        self.pressure_acceleration()

    @ti.kernel
    def correct_by(self, dt: ti.f64) -> ti.f64:
        """:meth:`correct` in a launch of its own."""
        return self.correct(dt)
