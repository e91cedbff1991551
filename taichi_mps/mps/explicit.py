"""The explicit stage (eqs. 13-14): viscosity and the body force, then the temporary velocities and positions.

``a_i = nu lap(u)_i + f`` with the standard Laplacian of eqs. 7-8, ``f`` gravity or a moving tank's frame
force (:mod:`taichi_mps.mps.boundaries`); ``u* = u / (1 + dt phi) + dt a``, ``r* = r + dt u*`` for fluid
particles, ``phi`` the sponge rate of eq. 21.
"""
import taichi as ti

from taichi_mps.geometry.lattice import FIRST_BODY, FLUID
from taichi_mps.mps.operators import DIM, kernel_weight


@ti.data_oriented
class ExplicitStage:
    """Eqs. 13-14 on the shared fields; ``body_force`` a :class:`~taichi_mps.mps.boundaries.Gravity` or
    :class:`~taichi_mps.mps.boundaries.MovingTankFrame`; ``bodies`` the body coupling (or None), whose
    loads take the reversed viscous force of each fluid-body pair."""

    def __init__(self, fields, cells, body_force, bodies, n0: float, lam: float, re: float, rho: float,
                 nu: float, particle_mass: float):
        self.n = fields.n
        self.serial = fields.serial
        self.position = fields.position
        self.position_n = fields.position_n
        self.velocity = fields.velocity
        self.acceleration = fields.acceleration
        self.kind = fields.kind
        self.boundary = fields.boundary
        self.sponge_rate = fields.sponge_rate
        self.neighbour = cells.neighbour
        self.neighbour_count = cells.neighbour_count
        self.body_force = body_force
        self.bodies = bodies
        self.has_bodies = bodies is not None
        self.n0, self.lam, self.re, self.rho, self.nu = n0, lam, re, rho, nu
        self.particle_mass = particle_mass

    @ti.func
    def viscous_and_body_forces(self):
        """a_i = nu lap(u)_i + f, with the standard Laplacian of eqs. 7-8.  With bodies, each fluid-body
        pair's viscous force is added, reversed, to that body's load (Fx, Fy, M about G)."""
        coeff = 2.0 * DIM / (self.n0 * self.lam)
        mass = self.particle_mass
        if ti.static(self.has_bodies):
            self.bodies.zero_viscous()
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == FLUID:
                lap = ti.Vector([0.0, 0.0])
                for k in range(self.neighbour_count[i]):
                    j = self.neighbour[i, k]
                    r = (self.position[j] - self.position[i]).norm()
                    pair = (self.velocity[j] - self.velocity[i]) * kernel_weight(r, self.re)
                    lap += pair
                    if ti.static(self.has_bodies):
                        b = self.boundary[j] - FIRST_BODY
                        if b >= 0:
                            f = -mass * self.nu * coeff * pair
                            arm = self.position[j] - self.bodies.centre(b)
                            self.bodies.add_viscous_reaction(b, f, arm)
                body_force = self.body_force.at(self.position[i])
                if ti.static(self.body_force.moving):
                    body_force = body_force + self.body_force.coriolis(self.velocity[i])
                self.acceleration[i] = self.nu * coeff * lap + body_force

    @ti.func
    def advance(self, dt):
        """u* = u / (1 + dt phi) + dt a;  r* = r + dt u*  (fluid only).

        The sponge term of eq. 21, written with the damping sign ``du/dt = ... - phi u`` (the paper's
        ``-phi V`` on the left-hand side would amplify), is taken implicitly on the velocity the particle
        carries into the step: for ``phi dt`` small it is ``u* = u + dt (a - phi u)`` and it can never
        overshoot.  Only ``u`` is damped, not the step's acceleration: damping ``u + dt a`` as a whole
        would take the fraction ``dt phi / (1 + dt phi)`` of gravity's increment away inside the layer
        while the pressure correction still returns all of it, so water at rest in a sponge would drift
        out of hydrostatic balance (``tests/validation/test_wave_tank.py`` holds still water in a sponge still)."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            self.position_n[i] = self.position[i]
            if self.kind[i] == FLUID:
                self.velocity[i] = self.velocity[i] / (1.0 + dt * self.sponge_rate[i]) + dt * self.acceleration[i]
                self.position[i] += dt * self.velocity[i]

    @ti.kernel
    def forces(self):
        """:meth:`viscous_and_body_forces` in a launch of its own."""
        self.viscous_and_body_forces()

    @ti.kernel
    def advance_by(self, dt: ti.f64):
        """:meth:`advance` in a launch of its own."""
        self.advance(dt)
