"""The modified-MPS fluid model: Taichi fields and one time step (paper eqs. 11-16; docs/method/mps-step.md).

Choices the paper leaves open, stated once here and tested in ``tests/``:

* **Boundary particles** (docs/method/mps-step.md).  Wall particles are unknowns of the PPE and go through surface
  detection like fluid; dummies are not unknowns and take part neither in the PPE Laplacian nor in the
  divergence; their pressure is extrapolated hydrostatically from their nearest wall particle,
  ``P_d = max(0, P_w + rho g (y_w - y_d))``, for the pressure gradient.
* **Wall Neumann condition counted once.**  The divergence ``div(u*)`` of a *fluid* row sums fluid
  neighbours only; a *wall* row sums its fluid neighbours' motion relative to the wall.  So fluid moving
  into a wall raises the wall particle's pressure, not both ends of the pair.  Next to a body
  the fluid rows sum the body particles' velocities too (``discretisation.fluid_rows_see_boundary_velocity:
  bodies``, the default; ``none`` is the wall-rows-only rule everywhere, ``all`` extends it to the tank's
  walls and the wave-maker): counted in the fluid rows as well, the body's motion no longer feeds the
  period-2 swing of its load, and the forced roll's added inertia comes to within a few per cent of
  potential flow (docs/journal/floating-bodies.md).
* **Free surface** (``discretisation.free_surface``).  The paper fixes ``P = 0`` at the surface
  particles (eqs. 17-19 pick them); by default (``half_row``) they solve the PPE too, with ``P = 0`` half a
  row beyond them extrapolated linearly into their empty support, in the PPE row and the gradient alike
  (:meth:`MPSModel._fill_pressure_equation`).  Still water then stays within 1 % of ``sqrt(g h)``,
  against 2.2-3.0 % under ``particles``, the paper's (docs/journal/stability.md).
* **Number density in eq. 12.**  The paper's text says ``n^k`` in eq. 12 and ``n*`` in eq. 11; we use
  ``n*`` (the density at the temporary positions, the ones the PPE is solved on).
* **Pressure gradient.**  Eq. 5's momentum-conservative form ``(P_i + P_j)`` is kept selectable
  (``discretisation.pressure_gradient: conservative``); the default subtracts the neighbourhood minimum
  ``P_hat_i`` (Koshizuka's form, ``P_j - P_hat_i``), which is exact for a uniform field next to a free
  surface and measured the calmer of the two; its pair weight is ``W/r`` rather than eq. 5's ``W/r^2``
  (see :meth:`MPSModel.pressure_acceleration` for the shear-stiffness argument), and it is corrected by
  each particle's moment matrix so that it is exact for linear fields next to the surface.  Negative pressures are
  clipped to zero in the gradient (water does not pull).
* **Collision model** (Lee et al. 2011) on pairs closer than ``collision_distance`` dp, after the
  correction: the only thing that keeps fluid out of a dry (zero-pressure) wall; then the wall
  collisions (:meth:`MPSModel._wall_collisions`, ``wall_collision_distance`` dp) against tank
  boundaries alone, so the pair impulses' sum cannot leave a particle approaching a wall.
* **Neighbour lists** are built once per step at the temporary positions ``r*``; the viscous term of the
  next step reuses them with current distances (particles move a small fraction of ``dp`` per step).
"""

import math
from typing import Optional

import numpy as np
import taichi as ti

from taichi_mps.errors import DivergenceError
from taichi_mps.geometry.lattice import DUMMY, FIRST_BODY, FLUID, PISTON, WALL, boundary_layers, material
from taichi_mps.mps.multigrid import CellMultigrid
from taichi_mps.mps.operators import (
    DIM,
    LatticeConstants,
    kernel_weight,
    kernel_weight_from,
    laplacian_weight_from,
    pair_reciprocals,
)
from taichi_mps.mps.rigid_body import make_bodies
from taichi_mps.scene.schema import Scene
from taichi_mps.setup.particles import ParticleSet, lattice_geometry, piston_reach
from taichi_mps.theory.sloshing import TankMotionHistory
from taichi_mps.theory.waves import paddle_motion

#: neighbour-list slots a particle (scaled by :func:`list_capacities` for lattices with more neighbours)
MAX_NEIGHBOURS = 48


#: capacity of the packed PPE matrix, in off-diagonal entries per particle on average (not per row):
#: the paper-size tank has 20.9 a row (2,779,268 for 133,202 unknowns), 28 is the lattice's most
#: (re = 3.1 dp); 48 per particle cost 192 B a particle more for room never used
MATRIX_ENTRIES_PER_PARTICLE = 32


#: the square lattice's neighbours within re = 2.3 dp (the default), for which the two capacities above are
#: sized; a lattice with more (a larger ``re_ratio``: 44 at 4.0 dp, 68 at 4.5) gets both in proportion
REFERENCE_LATTICE_NEIGHBOURS = 20


#: running sums a PPE matrix row's product is split into (1 or 2; see MPSModel.matvec_row)
MATVEC_PARTIAL_SUMS = 2


#: CG iterations per kernel launch (Taichi's launch overhead is ~0.1 ms on CPU)
CG_BLOCK = 8


#: (r.r, state, iterations) of the CG, returned as a tuple of scalars (see :meth:`MPSModel.cg_status`)
CG_STATUS = (ti.f64, ti.f64, ti.f64)


#: particle count from which kernels run their loops in parallel on a CPU (on a GPU they always do)
PARALLEL_THRESHOLD = 30000


#: on a CPU, run the CG's streaming loops (axpy, dot products, restriction, prolongation) serially even
#: above PARALLEL_THRESHOLD: measured on the 2-core machine here (Taichi 1.7.4), one pass over 137,000
#: doubles takes ~60 us in a serial loop and ~200 us as a parallel loop (thread-pool dispatch ~150 us);
#: loops with neighbour sums (matrix-vector products, assembly) stay parallel
SERIAL_STREAMING_LOOPS_ON_CPU = True


#: sweeps of the wall collisions over a particle's boundary neighbours: in the piston's bottom corner the
#: floor's and the piston's constraints meet at about 120 deg, so each sweep leaves ~0.3 of the approach
WALL_COLLISION_SWEEPS = 6


def list_capacities(lattice_neighbours: int = REFERENCE_LATTICE_NEIGHBOURS) -> tuple[int, int]:
    """(neighbour-list slots a particle, packed PPE matrix entries a particle on average) for a lattice
    whose particles have ``lattice_neighbours`` neighbours within re: MAX_NEIGHBOURS and
    MATRIX_ENTRIES_PER_PARTICLE, scaled by ``lattice_neighbours / REFERENCE_LATTICE_NEIGHBOURS`` where
    that exceeds 1.  With the fixed 48 slots, ``re_ratio`` 4.2-4.5 (allowed) overflowed the lists at the
    first step, in still water, and the run stopped with "particles are clustering"."""
    scale = max(1.0, lattice_neighbours / REFERENCE_LATTICE_NEIGHBOURS)
    return math.ceil(MAX_NEIGHBOURS * scale), math.ceil(MATRIX_ENTRIES_PER_PARTICLE * scale)


def field_bytes_per_particle(lattice_neighbours: int = REFERENCE_LATTICE_NEIGHBOURS) -> int:
    """Bytes of Taichi fields allocated per particle by :class:`MPSModel` (its layout, counted) for a
    lattice with ``lattice_neighbours`` neighbours within re (:func:`list_capacities`)."""
    slots, entries = list_capacities(lattice_neighbours)
    neighbour_slot = 4                        # neighbour index
    matrix_slot = 4 + 8                       # matrix column, matrix value
    vectors = 5 * 2 * 8                       # position, position_n, velocity, acceleration, rest position
    scalars_f64 = 10 * 8                      # density, pressure, rhs, diag, dirichlet weight, sponge, 4 CG vectors
    scalars_i32 = 11 * 4                      # kind, boundary, dummy_wall, flags, cells, counts, rows, grounded
    return slots * neighbour_slot + entries * matrix_slot + vectors + scalars_f64 + scalars_i32


#: ``free_surface: half_row``: surface particles with at least this number density (over n0) solve the PPE
#: with P = 0 half a row beyond them; sparser ones (spray, a lone particle) keep P = 0 themselves.  A flat
#: surface's top row has 0.67 n0 on the square lattice at re = 2.3 dp, a convex right-angled corner ~0.45.
HALF_ROW_SURFACE_MIN_DENSITY = 0.4


@ti.data_oriented
class MPSModel:
    """Owns every Taichi field of one scene (allocated once) and advances it by one step."""

    def __init__(self, scene: Scene, particles: ParticleSet, serial=None):
        self.scene = scene
        self.particles = particles
        dp = scene.spacing
        self.dp = dp
        self.re = scene.cutoff_radius
        d = scene.discretisation
        cell = lattice_geometry(scene)
        self.constants = LatticeConstants.compute(dp, d.re_ratio, d.laplacian, cell=cell)
        #: the water one particle stands for, m^2 (dp^2 on the square lattice)
        self.particle_area = dp * dp * (1.0 if cell is None else cell[0] * cell[1])
        #: half a row: the top particles' centres sit this far below the water's surface
        self.half_row = 0.5 * dp * (1.0 if cell is None else cell[1])
        #: a ring particle with a fluid particle this close is wetted (face_pressure)
        self.wet_distance = 1.1 * dp * (1.0 if cell is None else max(1.0, cell[0]))
        self.n0 = self.constants.n0
        self.rho = scene.physics.density
        self.nu = scene.physics.viscosity
        self.gravity_y = -scene.physics.gravity
        #: ``tank.motion``: the frame's terms (sloshing.py) enter the body force; ``frame`` holds the step's
        #: (g_x, g_y, omega, alpha), ``frame_origin`` the point they turn about
        self.tank_moves = scene.tank.motion is not None
        self.tank_motion = None
        self.frame_origin = (0.0, 0.0)
        if self.tank_moves:

            self.tank_motion = TankMotionHistory(scene)
            self.frame_origin = self.tank_motion.origin
        self.gamma = d.gamma
        self.paper_laplacian = d.laplacian == "paper"
        self.conservative_gradient = d.pressure_gradient == "conservative"
        self.local_gradient_density = d.gradient_density == "local"
        self.inverse_distance_gradient = d.gradient_weight == "inverse_distance"
        self.gradient_correction = bool(d.gradient_correction)
        self.skip_dry_boundary = not d.gradient_dry_boundary and not self.conservative_gradient
        self.collision_distance = d.collision_distance
        self.collision_restitution = d.collision_restitution
        self.collision_load = d.collision_load
        self.fluid_rows_see_bodies = d.fluid_rows_see_boundary_velocity in ("bodies", "all")
        self.fluid_rows_see_walls = d.fluid_rows_see_boundary_velocity == "all"
        self.wall_collision_distance = d.wall_collision_distance
        self.n = n = particles.kind.size
        #: serial loops below this size: Taichi's parallel dispatch costs ~50 us a loop on CPU
        on_cpu = ti.lang.impl.current_cfg().arch in (ti.x64, ti.arm64)
        self.serial = bool(serial) if serial is not None else (on_cpu and n < PARALLEL_THRESHOLD)
        self.streaming_serial = self.serial or (SERIAL_STREAMING_LOOPS_ON_CPU and on_cpu)

        # background grid of cells of size re for the neighbour search
        nl = boundary_layers(d.re_ratio)
        reach = piston_reach(scene)
        self.grid_x0 = -(nl + reach + 1) * dp
        self.grid_y0 = -(nl + 1) * dp
        hi_x = scene.tank.length + (nl + 1) * dp
        hi_y = 1.5 * scene.tank.height + (nl + 1) * dp
        self.cell_size = self.re
        self.ncx = int(math.ceil((hi_x - self.grid_x0) / self.cell_size))
        self.ncy = int(math.ceil((hi_y - self.grid_y0) / self.cell_size))
        self.lam = self.constants.lam
        self.gradient_norm = self.constants.gradient_norm_inverse_distance if self.inverse_distance_gradient else self.n0
        self.laplacian_scale = self.constants.laplacian_scale
        self.surface_low = d.surface_beta_low * self.n0
        self.surface_high = d.surface_beta * self.n0
        self.surface_f_limit = d.surface_alpha * self.constants.surface_asymmetry0
        self.half_row_surface = d.free_surface == "half_row"
        self.half_row_surface_floor = HALF_ROW_SURFACE_MIN_DENSITY * self.n0
        ncell = self.ncx * self.ncy

        self.position = ti.Vector.field(2, ti.f64, n)
        self.position_n = ti.Vector.field(2, ti.f64, n)
        self.velocity = ti.Vector.field(2, ti.f64, n)
        self.rest_position = ti.Vector.field(2, ti.f64, n)
        self.sponge_rate = ti.field(ti.f64, n)       # phi(x) of eq. 21 at the particle, 1/s
        self.acceleration = ti.Vector.field(2, ti.f64, n)
        self.kind = ti.field(ti.i32, n)
        self.boundary = ti.field(ti.i32, n)
        self.dummy_wall = ti.field(ti.i32, n)
        self.number_density = ti.field(ti.f64, n)
        self.is_surface = ti.field(ti.i32, n)
        self.is_unknown = ti.field(ti.i32, n)
        self.pressure = ti.field(ti.f64, n)
        #: the pressure of the step before the last (the projected warm start's second vector)
        self.pressure_previous = ti.field(ti.f64, n)
        self.rhs = ti.field(ti.f64, n)
        self.diag = ti.field(ti.f64, n)
        self.dirichlet_weight = ti.field(ti.f64, n)

        self.cell_count = ti.field(ti.i32, ncell)
        self.cell_start = ti.field(ti.i32, ncell + 1)
        self.cell_of = ti.field(ti.i32, n)
        self.cell_sorted = ti.field(ti.i32, n)
        #: neighbour-list slots and packed matrix entries a particle, from the lattice's neighbour count
        self.max_neighbours, self.matrix_entries_per_particle = list_capacities(self.constants.neighbours)
        self.neighbour = ti.field(ti.i32, (n, self.max_neighbours))
        self.neighbour_count = ti.field(ti.i32, n)
        # the PPE matrix in packed CSR rows (row_start from a prefix sum of matrix_len): rows of ~21
        # entries stored back to back stream through the cache, unlike (n, MAX_NEIGHBOURS) slots
        self.matrix_len = ti.field(ti.i32, n)
        self.row_start = ti.field(ti.i32, n + 1)
        self.matrix_capacity = n * self.matrix_entries_per_particle
        self.matrix_col = ti.field(ti.i32, self.matrix_capacity)
        self.matrix_val = ti.field(ti.f64, self.matrix_capacity)

        self.cg_r = ti.field(ti.f64, n)
        self.cg_z = ti.field(ti.f64, n)
        self.cg_p = ti.field(ti.f64, n)
        self.cg_Ap = ti.field(ti.f64, n)
        self.cg_scalar = ti.field(ti.f64, 8)
        self.grounded = ti.field(ti.i32, n)
        self.frame = ti.field(ti.f64, 4)
        self.frame.from_numpy(np.array(self.frame_terms(0.0)))
        self.flags = ti.field(ti.i32, 2)    # 0: neighbour overflow, 1: particles outside the grid
        self.max_speed = 0.0
        #: the step the run sizes its steps to (set by Simulation.next_dt; written to diagnostics.csv)
        self.dt_limit = scene.time.dt

        self.position.from_numpy(particles.position)
        self.rest_position.from_numpy(particles.position)
        self.position_n.from_numpy(particles.position)
        self.velocity.from_numpy(particles.velocity)
        self.kind.from_numpy(particles.kind)
        self.boundary.from_numpy(particles.boundary)
        self.dummy_wall.from_numpy(particles.dummy_wall)
        self.pressure.fill(0.0)
        self.pressure_previous.fill(0.0)
        self.projected_warm_start = scene.solver.warm_start == "projection"
        self._init_bodies(scene, particles)

        self._material = material(particles.kind, particles.boundary)
        self.piston = None
        if scene.wavemaker is not None:

            self.piston = paddle_motion(scene)
        self.sponges = [(sp.side, sp.length, sp.strength) for sp in scene.sponges]
        self.has_sponges = any(strength > 0 for _, _, strength in self.sponges)
        #: (side: 0 left / 1 right, length, strength) of each sponge layer, as the kernels read them (the
        #: strengths may change between runs: ``Simulation.set_parameter``)
        self.sponge_layer = ti.Vector.field(3, ti.f64, max(1, len(self.sponges)))
        self._write_sponge_layers()
        self.escape_left = -0.5 * dp - (self.piston.retreat if self.piston else 0.0)
        paddle_wall = (particles.boundary == PISTON) & (particles.kind == WALL)
        self.paddle_rest = ((float(particles.position[paddle_wall, 0].min()),
                             float(particles.position[particles.boundary == PISTON, 1].max()))
                            if paddle_wall.any() else None)
        self.time = 0.0
        self.step_count = 0
        self.last_cg_iterations = 0
        self.last_cg_residual = 0.0
        self.last_floating_groups = 0
        self.mg = None
        if scene.solver.preconditioner == "multigrid":

            self.mg = CellMultigrid(self)
        self.update_neighbours()
        self.detect_surface()

    def _init_bodies(self, scene: Scene, particles: ParticleSet):
        """Body fields, sized to the body particles only (they sit at the end of the particle arrays)."""

        self.bodies = make_bodies(scene, particles.body_ranges)
        self.has_bodies = bool(self.bodies)
        self.n_bodies = len(self.bodies)
        self.body_offset = particles.body_ranges[0][0] if self.has_bodies else 0
        m = max(1, self.n - self.body_offset) if self.has_bodies else 1
        self.body_local = ti.Vector.field(2, ti.f64, m)
        self.body_face_a = ti.Vector.field(2, ti.f64, m)
        self.body_face_b = ti.Vector.field(2, ti.f64, m)
        self.body_face_geometry = ti.Vector.field(6, ti.f64, m)   # length, depth, shift of face a; of b
        self.body_viscous = ti.field(ti.f64, (max(1, len(self.bodies)), 3))
        #: the impulse (Jx, Jy, moment about G) the pair collisions of the last step gave each body
        #: (summed with ``discretisation.collision_load`` only)
        self.body_collision = ti.field(ti.f64, (max(1, len(self.bodies)), 3))
        self.body_centre = ti.Vector.field(2, ti.f64, max(1, len(self.bodies)))
        if self.has_bodies:
            self.body_local.from_numpy(particles.body_local)
            self.body_face_a.from_numpy(particles.face_a)
            self.body_face_b.from_numpy(particles.face_b)
            self.body_face_geometry.from_numpy(np.ascontiguousarray(particles.face_geometry, dtype=np.float64))
            for body in self.bodies:
                self.place_body(body)

    # ------------------------------------------------------------------ rigid bodies (bodies.py)
    def place_body(self, body):
        x, y, th, u, v, om = body.state
        self.move_body(body.index, body.start, body.end, x, y, th, u, v, om)

    @ti.kernel
    def move_body(self, k: ti.i32, start: ti.i32, end: ti.i32, cx: ti.f64, cy: ti.f64, theta: ti.f64,
                  u: ti.f64, v: ti.f64, omega: ti.f64):
        """Body particles at G + R(theta) local, velocity V + omega x (r - G)."""
        self.body_centre[k] = ti.Vector([cx, cy])
        c = ti.cos(theta)
        s = ti.sin(theta)
        ti.loop_config(serialize=self.serial)
        for i in range(start, end):
            q = self.body_local[i - self.body_offset]
            d = ti.Vector([c * q[0] - s * q[1], s * q[0] + c * q[1]])
            self.position[i] = ti.Vector([cx, cy]) + d
            self.position_n[i] = self.position[i]
            self.velocity[i] = ti.Vector([u - omega * d[1], v + omega * d[0]])

    @ti.func
    def face_pressure(self, i, normal, normal_acceleration, depth, shift):
        """Pressure on the face segment of ring particle ``i`` with outward ``normal`` (bodies.py):
        ``P_i + rho (g (r - d n_y - s t_y) - d a_n)`` when wetted, else 0, ``d`` the particle's depth
        below the face, ``s`` the segment centre's shift along the tangent ``t = (-n_y, n_x)`` (carried
        hydrostatically) and ``r`` half a row of the fluid lattice (on the square lattice ``d = r =
        dp/2``, ``s = 0``: ``P_i + rho (dp/2) (g (1 - n_y) - a_n)``).

        The ring particle sits ``d`` inside the face; its pressure is carried out to the face with
        the normal gradient the fluid has there, ``dP/dn = -rho (g n_y + a_n)``, ``a_n`` the face's own
        acceleration along ``n`` (the fluid's normal acceleration at a wall is the wall's), plus the
        ``rho g r`` offset of the discrete free surface.  Without ``a_n`` the carried pressure
        overstates the pressure a face's acceleration makes, by ``rho a_n dp/2``: for the paper's box in
        roll that is an added inertia of ``rho (dp/2) B^3/12``, +20 % of the potential-flow value at
        dp = 0.02 and +10 % at 0.01 (docs/journal/floating-bodies.md)."""
        p = ti.max(self.pressure[i], 0.0)
        wetted = p > 0.0
        if not wetted:
            limit = self.wet_distance
            for k in range(self.neighbour_count[i]):
                j = self.neighbour[i, k]
                if self.kind[j] == FLUID and (self.position[j] - self.position[i]).norm() < limit:
                    wetted = True
        out = 0.0
        # with ``free_surface: half_row`` the pressures already carry the half row above the top particles
        surface_offset = 0.0 if ti.static(self.half_row_surface) else self.half_row
        if wetted:
            out = ti.max(0.0, p - self.rho * (self.gravity_y * (surface_offset - depth * normal[1] - shift * normal[0])
                                              + depth * normal_acceleration))
        return out

    @ti.kernel
    def body_fluid_load(self, k: ti.i32, start: ti.i32, end: ti.i32, cx: ti.f64, cy: ti.f64, theta: ti.f64,
                        omega: ti.f64, ax: ti.f64, ay: ti.f64, alpha: ti.f64,
                        dt: ti.f64) -> (ti.f64, ti.f64, ti.f64):
        """:meth:`body_load` in one launch: the face pressures' (Fx, Fy, M), plus body ``k``'s viscous
        reaction and, with ``discretisation.collision_load`` and ``dt`` > 0, its collision impulse / dt,
        summed in that order (as three launches did)."""
        load = self._body_pressure_load(start, end, cx, cy, theta, omega, ax, ay, alpha)
        for c in ti.static(range(3)):
            load[c] += self.body_viscous[k, c]
        if ti.static(self.collision_load):
            if dt > 0.0:
                for c in ti.static(range(3)):
                    load[c] += self.body_collision[k, c] / dt
        return load[0], load[1], load[2]

    @ti.func
    def _body_pressure_load(self, start, end, cx, cy, theta, omega, ax, ay, alpha):
        """(Fx, Fy, M about G) of the face pressures, ``-sum P n l`` over the ring's face segments of
        length ``l`` (``dp`` on the square lattice);
        ``(ax, ay, alpha)`` the body's acceleration, ``omega`` its roll rate (for the faces' own
        accelerations, see :meth:`face_pressure`)."""
        c = ti.cos(theta)
        s = ti.sin(theta)
        force = ti.Vector([0.0, 0.0])
        moment = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(start, end):
            if self.kind[i] == WALL:
                for f in ti.static(range(2)):
                    nl = self.body_face_a[i - self.body_offset] if ti.static(f == 0) else self.body_face_b[i - self.body_offset]
                    shape = self.body_face_geometry[i - self.body_offset]
                    length = shape[3 * f]
                    depth = shape[3 * f + 1]
                    shift = shape[3 * f + 2]
                    if nl.norm() > 0.5:
                        n = ti.Vector([c * nl[0] - s * nl[1], s * nl[0] + c * nl[1]])
                        tangent = ti.Vector([-n[1], n[0]])
                        arm = self.position[i] + depth * n + shift * tangent - ti.Vector([cx, cy])
                        a_face = ti.Vector([ax - alpha * arm[1] - omega * omega * arm[0],
                                            ay + alpha * arm[0] - omega * omega * arm[1]])
                        fseg = -self.face_pressure(i, n, a_face.dot(n), depth, shift) * length * n
                        force += fseg
                        moment += arm[0] * fseg[1] - arm[1] * fseg[0]
        return ti.Vector([force[0], force[1], moment])

    @ti.func
    def _zero_body_sums(self, sums: ti.template()):
        for k in range(self.n_bodies):
            for c in ti.static(range(3)):
                sums[k, c] = 0.0

    @ti.func
    def _add_body_reaction(self, sums: ti.template(), b, f, arm):
        """Add the force (or impulse) ``f`` acting at ``arm`` from G to body ``b``'s (x, y, moment) sums."""
        ti.atomic_add(sums[b, 0], f[0])
        ti.atomic_add(sums[b, 1], f[1])
        ti.atomic_add(sums[b, 2], arm[0] * f[1] - arm[1] * f[0])

    @ti.kernel
    def read_body_sums(self, sums: ti.template(), k: ti.i32) -> ti.types.vector(3, ti.f64):
        return ti.Vector([sums[k, 0], sums[k, 1], sums[k, 2]])

    def read_body_collision(self, k: int) -> np.ndarray:
        """The impulse (Jx, Jy, moment about G) of the last step's pair collisions on body ``k``
        (accumulated with ``discretisation.collision_load`` only)."""
        return np.array(self.read_body_sums(self.body_collision, k), dtype=float)

    def body_load(self, body, dt: Optional[float] = None) -> np.ndarray:
        """Fluid force and moment about G on ``body``: face pressures of this step plus the viscous
        reaction accumulated in this step's explicit stage, and with ``discretisation.collision_load``
        and a step ``dt`` the reaction of this step's pair collisions on its particles, impulse / dt."""
        x, y, th = body.state[:3]
        ax, ay, alpha = body.acceleration
        return np.array(self.body_fluid_load(body.index, body.start, body.end, x, y, th, body.state[5],
                                             ax, ay, alpha, dt if dt else 0.0), dtype=float)

    def advance_bodies(self, dt: float):
        t1 = self.time + dt
        for body in self.bodies:
            body.advance(self.body_load(body, dt), t1, dt)
            self.place_body(body)

    # ------------------------------------------------------------------ neighbour search (cell list)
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

    @ti.kernel
    def count_cells(self):
        self._count_cells()

    @ti.func
    def _count_cells(self):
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

    @ti.kernel
    def sort_into_cells(self):
        self._sort_into_cells()

    @ti.func
    def _sort_into_cells(self):
        """Counting sort: serial prefix sum and serial scatter, so the order within a cell is the
        particle order (deterministic neighbour lists)."""
        ti.loop_config(serialize=True)
        for c in range(self.ncx * self.ncy):
            if c == 0:
                self.cell_start[0] = 0
            self.cell_start[c + 1] = self.cell_start[c] + self.cell_count[c]
            self.cell_count[c] = 0
        ti.loop_config(serialize=True)
        for i in range(self.n):
            c = self.cell_of[i]
            self.cell_sorted[self.cell_start[c] + self.cell_count[c]] = i
            self.cell_count[c] += 1

    @ti.kernel
    def build_neighbour_lists(self):
        self._build_neighbour_lists()

    @ti.func
    def _build_neighbour_lists(self):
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

    def update_neighbours(self):
        """Cell lists, neighbour lists and number densities at the current positions."""
        self.count_cells()
        self.sort_into_cells()
        self.build_neighbour_lists()

    # ------------------------------------------------------------------ prescribed boundaries
    @ti.kernel
    def move_piston(self, displacement: ti.f64, speed: ti.f64):
        """Piston particles at rest position + X(t), velocity X'(t) (step 1 of docs/method/mps-step.md)."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.boundary[i] == PISTON:
                self.position[i] = self.rest_position[i] + ti.Vector([displacement, 0.0])
                self.velocity[i] = ti.Vector([speed, 0.0])

    @ti.kernel
    def move_flap(self, angle: ti.f64, rate: ti.f64, hinge: ti.f64):
        """Flap particles turned about the hinge (0, ``hinge``) by ``angle`` (clockwise: the top towards +x),
        velocity ``rate x (r - hinge)`` = ``rate (y - hinge, -x)``."""
        c, s = ti.cos(angle), ti.sin(angle)
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.boundary[i] == PISTON:
                r0 = self.rest_position[i] - ti.Vector([0.0, hinge])
                r = ti.Vector([c * r0[0] + s * r0[1], -s * r0[0] + c * r0[1]])
                self.position[i] = r + ti.Vector([0.0, hinge])
                self.velocity[i] = rate * ti.Vector([r[1], -r[0]])

    def _write_sponge_layers(self):
        layers = np.zeros((max(1, len(self.sponges)), 3))
        for k, (side, length, strength) in enumerate(self.sponges):
            layers[k] = (0.0 if side == "left" else 1.0, length, strength)
        self.sponge_layer.from_numpy(layers)

    @ti.func
    def _sponge_rates(self):
        """phi(x) of eq. 21 at each fluid particle, the sum over the sponge layers (in the scene's order)
        of ``strength * depth / length`` inside each, ``depth`` the distance in from the layer's inner
        edge; zero elsewhere and on boundary particles."""
        tank_length = self.scene.tank.length
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            rate = 0.0
            if self.kind[i] == FLUID:
                x = self.position[i][0]
                for k in ti.static(range(len(self.sponges))):
                    side, length, strength = self.sponge_layer[k][0], self.sponge_layer[k][1], self.sponge_layer[k][2]
                    depth_in = length - x
                    if side != 0.0:
                        depth_in = x - (tank_length - length)
                    if strength > 0.0 and depth_in > 0.0:
                        rate += strength * ti.min(depth_in, length) / length
            self.sponge_rate[i] = rate

    @ti.kernel
    def sponge_rates(self):
        self._sponge_rates()

    # ------------------------------------------------------------------ explicit stage (eqs. 13-14)
    @ti.kernel
    def viscous_and_body_forces(self):
        self._viscous_and_body_forces()

    @ti.func
    def _viscous_and_body_forces(self):
        """a_i = nu lap(u)_i + g, with the standard Laplacian of eqs. 7-8.  With bodies, each fluid-body
        pair's viscous force is added, reversed, to that body's load (Fx, Fy, M about G)."""
        coeff = 2.0 * DIM / (self.n0 * self.lam)
        mass = self.rho * self.dp ** DIM
        if ti.static(self.has_bodies):
            self._zero_body_sums(self.body_viscous)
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
                            g = self.body_centre[b]
                            arm = self.position[j] - g
                            self._add_body_reaction(self.body_viscous, b, f, arm)
                body_force = ti.Vector([0.0, self.gravity_y])
                if ti.static(self.tank_moves):
                    body_force = self._frame_force(self.position[i]) + self._coriolis(self.velocity[i])
                self.acceleration[i] = self.nu * coeff * lap + body_force

    @ti.func
    def _frame_force(self, x):
        """A moving tank's body force per unit mass at ``x`` but Coriolis: gravity less the translation's
        acceleration, in the tank's axes, plus the Euler and centrifugal forces (sloshing.py)."""
        r = x - ti.Vector([self.frame_origin[0], self.frame_origin[1]])
        omega, alpha = self.frame[2], self.frame[3]
        return ti.Vector([self.frame[0] + alpha * r[1] + omega * omega * r[0],
                          self.frame[1] - alpha * r[0] + omega * omega * r[1]])

    @ti.func
    def _coriolis(self, v):
        return 2.0 * self.frame[2] * ti.Vector([v[1], -v[0]])

    @ti.kernel
    def advance_explicit(self, dt: ti.f64):
        self._advance_explicit(dt)

    @ti.func
    def _advance_explicit(self, dt):
        """u* = u / (1 + dt phi) + dt a;  r* = r + dt u*  (fluid only).

        The sponge term of eq. 21, written with the damping sign ``du/dt = ... - phi u`` (the paper's
        ``-phi V`` on the left-hand side would amplify), is taken implicitly on the velocity the particle
        carries into the step: for ``phi dt`` small it is ``u* = u + dt (a - phi u)`` and it can never
        overshoot.  Only ``u`` is damped, not the step's acceleration: damping ``u + dt a`` as a whole
        would take the fraction ``dt phi / (1 + dt phi)`` of gravity's increment away inside the layer
        while the pressure correction still returns all of it, so water at rest in a sponge would feel
        gravity reduced by that fraction (2 % at phi = 10 1/s and dt = 2 ms) and drift out of
        hydrostatic balance (``tests/test_wave_tank.py`` holds still water in a sponge still)."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            self.position_n[i] = self.position[i]
            if self.kind[i] == FLUID:
                self.velocity[i] = self.velocity[i] / (1.0 + dt * self.sponge_rate[i]) + dt * self.acceleration[i]
                self.position[i] += dt * self.velocity[i]

    # ------------------------------------------------------------------ number density and free surface
    @ti.kernel
    def detect_surface(self):
        self._detect_surface()

    @ti.func
    def _detect_surface(self):
        """Eqs. 17-19: n < beta_low n0 surface; n > beta n0 interior; between, surface if |F| > alpha |F|0."""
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
                    F = self._support_asymmetry(i, False)
                    F *= DIM / self.n0
                    if F.norm() > f_limit:
                        surface = 1
            self.is_surface[i] = surface
            unknown = 1 if surface == 0 else 0
            if ti.static(self.half_row_surface):
                if self.kind[i] == FLUID and self.number_density[i] >= self.half_row_surface_floor:
                    unknown = 1
            self.is_unknown[i] = 1 if (self.kind[i] != DUMMY and unknown == 1) else 0
        if ti.static(self.half_row_surface):
            self._detect_surface_beside_dry_boundary(low, f_limit)

    @ti.func
    def _detect_surface_beside_dry_boundary(self, low, f_limit):
        """``free_surface: half_row``: a fluid particle with a dry boundary neighbour (:meth:`_dry_boundary`,
        from the pass above) is at the surface where its wet support, the dry particles counted as empty,
        is lopsided (eq. 19's test, whatever its number density).  Beside a wall's dry part the number
        density alone calls the top-row particle interior: its PPE row then asks for suction (-450 Pa at
        dp = 0.02) and the corner bursts into the wall (4.2 % of sqrt(gh) at 9.7 s of still water)."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == FLUID and self.number_density[i] >= low:
                beside_dry = False
                for k in range(self.neighbour_count[i]):
                    if self._dry_boundary(self.neighbour[i, k]):
                        beside_dry = True
                if beside_dry:
                    F = self._support_asymmetry(i, True)
                    self.is_surface[i] = 1 if F.norm() * DIM / self.n0 > f_limit else 0

    @ti.func
    def _support_asymmetry(self, i, wet_only: ti.template()):
        """Eq. 18's ``sum_j (r_i - r_j) W_ij / r_ij`` before its ``DIM / n0``; ``wet_only`` leaves the dry
        boundary neighbours (:meth:`_dry_boundary`) out."""
        F = ti.Vector([0.0, 0.0])
        for k in range(self.neighbour_count[i]):
            j = self.neighbour[i, k]
            take = True
            if ti.static(wet_only):
                take = not self._dry_boundary(j)
            if take:
                dx = self.position[i] - self.position[j]
                r = dx.norm()
                if r < self.re:
                    inv_r, inv_s = pair_reciprocals(r, self.re)
                    F += dx * inv_r * kernel_weight_from(inv_s, self.re)
        return F

    # ------------------------------------------------------------------ pressure Poisson equation (eq. 12)
    @ti.kernel
    def count_matrix_entries(self):
        self._count_matrix_entries()

    @ti.func
    def _count_matrix_entries(self):
        """Off-diagonal entries of each unknown's row (its unknown neighbours), then their prefix sum."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            m = 0
            if self.is_unknown[i] == 1:
                for k in range(self.neighbour_count[i]):
                    if self.is_unknown[self.neighbour[i, k]] == 1:
                        m += 1
            self.matrix_len[i] = m
        ti.loop_config(serialize=True)
        for i in range(self.n):
            if i == 0:
                self.row_start[0] = 0
            self.row_start[i + 1] = self.row_start[i] + self.matrix_len[i]

    def assemble_pressure_equation(self, dt: float):
        self.count_matrix_entries()
        self._check_matrix_capacity(int(self.row_start[self.n]))
        self.fill_pressure_equation(dt)

    def _check_matrix_capacity(self, entries: int):
        if entries > self.matrix_capacity:
            raise DivergenceError(
                f"step {self.step_count}, t = {self.time:.5g} s: the pressure equation has {entries} off-diagonal "
                f"entries, more than its capacity {self.matrix_capacity} ({self.matrix_entries_per_particle} a particle): "
                "particles are clustering")

    @ti.kernel
    def fill_pressure_equation(self, dt: ti.f64):
        self._fill_pressure_equation(dt)

    @ti.func
    def _in_fluid_row_divergence(self, i, j, kind_j) -> ti.i32:
        """Whether neighbour ``j`` (not a dummy) enters row ``i``'s ``div(u*)``: a fluid neighbour always (a
        wall row sums its fluid neighbours' motion relative to the wall), a boundary one only in a fluid
        row and where ``discretisation.fluid_rows_see_boundary_velocity`` names its kind."""
        seen = kind_j == FLUID
        if ti.static(self.fluid_rows_see_walls or self.fluid_rows_see_bodies):
            if self.kind[i] == FLUID:
                if ti.static(self.fluid_rows_see_walls):
                    seen = True
                elif self.boundary[j] >= FIRST_BODY:
                    seen = True
        return seen

    @ti.func
    def _laplacian_coefficient(self, r):
        """The PPE row's pair coefficient ``c(r)`` (eq. 9's weight times the Laplacian's scale), 0 beyond re."""
        c = 0.0
        if r < self.re:
            inv_r, inv_s = pair_reciprocals(r, self.re)
            c = self.laplacian_scale * laplacian_weight_from(inv_r, inv_s, self.re, ti.static(self.paper_laplacian))
        return c

    @ti.func
    def _dry_boundary(self, j) -> ti.i32:
        """``free_surface: half_row``: a wall, dummy or body particle outside the PPE (a Dirichlet wall
        particle above the water, or a dummy behind one): a surface particle counts it as empty support."""
        dry = False
        if self.kind[j] == DUMMY:
            dry = self.is_unknown[self.dummy_wall[j]] == 0
        elif self.kind[j] != FLUID:
            dry = self.is_unknown[j] == 0
        return dry

    @ti.func
    def _fill_pressure_equation(self, dt):
        """Rows of -lap(P) = -[(1-gamma) rho/dt div(u*) - gamma rho/dt^2 (n*-n0)/n0] for each unknown.

        Off-diagonal entries are stored only for unknown neighbours (compact rows); Dirichlet (surface)
        neighbours contribute to the diagonal alone; dummies are left out.

        ``free_surface: half_row`` (the default; ``particles`` is the paper's P = 0 at the surface
        particles): a surface fluid particle is an unknown too, and P = 0 holds half a row ``h`` beyond
        it.  Its empty support (the lattice sites it lacks, the dry wall and dummy particles counted
        among them) is filled with virtual particles carrying ``P_v = P_i (1 - d_v / h)``, the linear
        field through ``P_i`` that vanishes at ``h`` along the normal ``n = m / |m|``, ``d_v = o_v . n``.
        Their pairs sum to ``sum_v c_v (P_v - P_i) = -(P_i / h) sum_v c_v o_v . n = -(|m| / h) P_i``,
        with ``m = -sum_j c_ij (r_j - r_i)`` over the particles present (the full lattice's sum is zero):
        a Dirichlet weight ``|m| / h`` on the diagonal, exact for the hydrostatic field of a flat surface.
        The row's density term counts compression only (the empty support is not expansion), and so does
        a wall row short of support beside its boundary's dry part (n <= beta n0 with a dry neighbour: at
        the waterline it otherwise asks for suction, -260 Pa at dp = 0.02, which drives the wall column
        of still water; a body's submerged ring, short of support too, keeps its row as it is: clipped,
        a held box felt 1.17 rho g A).  The gradient (:meth:`_pressure_acceleration`) fills the same
        support the same way, so the projection's two operators agree.

        An unknown whose row gets nothing (every neighbour a dummy or dry boundary, so no entry and no
        Dirichlet weight: a fluid particle on a dry deck has n = 0.44 n0, above the half row's floor)
        takes P = 0 (a unit diagonal, no source).  Its row was 0 = 0 before, and CG broke down on it: the
        box rolling 30 deg at its roll resonance diverged so at 7.8 s.
        """
        scale = self.laplacian_scale
        div_coeff = DIM / self.n0
        re = self.re
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            m = self.row_start[i]
            diag = 0.0
            offsum = 0.0
            b = 0.0
            if self.is_unknown[i] == 1:
                div = 0.0
                missing_moment = ti.Vector([0.0, 0.0])
                pi = self.position[i]
                vi = self.velocity[i]
                half_row_row = False
                boundary_row = False
                beside_dry = False
                if ti.static(self.half_row_surface):
                    half_row_row = self.is_surface[i] == 1
                    boundary_row = self.kind[i] != FLUID
                for k in range(self.neighbour_count[i]):
                    j = self.neighbour[i, k]
                    kind = self.kind[j]
                    if ti.static(self.half_row_surface):
                        # (Taichi's ``and`` evaluates both sides: nested ifs keep interior rows cheap)
                        if half_row_row or boundary_row:
                            if self._dry_boundary(j):
                                beside_dry = boundary_row
                                if half_row_row:
                                    continue
                        if half_row_row:
                            if kind == DUMMY:     # outside the row, but part of the support
                                dx = self.position[j] - pi
                                missing_moment -= self._laplacian_coefficient(dx.norm()) * dx
                    if kind != DUMMY:
                        dx = self.position[j] - pi
                        r = dx.norm()
                        c = 0.0
                        w = 0.0
                        if r < re:      # (every listed pair is, at these positions)
                            inv_r, inv_s = pair_reciprocals(r, re)
                            c = scale * laplacian_weight_from(inv_r, inv_s, re, ti.static(self.paper_laplacian))
                            w = kernel_weight_from(inv_s, re) * inv_r * inv_r
                        diag += c
                        if ti.static(self.half_row_surface):
                            if half_row_row:
                                missing_moment -= c * dx
                        if self.is_unknown[j] == 1:
                            self.matrix_col[m] = j
                            self.matrix_val[m] = c
                            offsum += c
                            m += 1
                        if self._in_fluid_row_divergence(i, j, kind):
                            div += (self.velocity[j] - vi).dot(dx) * w
                div *= div_coeff
                compression = (self.number_density[i] - self.n0) / self.n0
                if ti.static(self.half_row_surface):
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
            self.diag[i] = diag
            self.dirichlet_weight[i] = diag - offsum
            self.rhs[i] = b
            if self.is_unknown[i] == 0 and self.kind[i] != DUMMY:
                self.pressure[i] = 0.0

    # --- groups of unknowns with no Dirichlet neighbour (the matrix would be singular there)
    @ti.kernel
    def pin_floating_groups(self) -> ti.i32:
        return self._pin_floating_groups()

    @ti.func
    def _pin_floating_groups(self):
        """Makes the PPE definite where a group of unknowns has no Dirichlet neighbour (fluid sealed
        from the surface): their diagonal grows by 1e-3, which pins the group's pressure near 0 offset.
        Returns the number of unknowns pinned.

        An unknown is *grounded* when its row has a Dirichlet weight or a grounded column.  Serial sweeps
        over the rows, alternately forward and backward in memory order, mark a row grounded as soon as
        one of its columns is, so one sweep carries the mark along every chain of increasing (or
        decreasing) index at once, and rows already marked are skipped.  A tank's fluid, grounded at its
        surface, is marked in one or two sweeps, and a last sweep that marks nothing ends the loop.  (It
        replaced a min-label propagation of group numbers, the same set of pinned unknowns: 0.6 against
        6.3 ms on the paper-count box in waves.)"""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            self.grounded[i] = 0
            if self.is_unknown[i] == 1 and self.dirichlet_weight[i] > 1e-12 * self.diag[i]:
                self.grounded[i] = 1
        marked = 1
        sweep = 0
        while marked > 0:                  # the loops nested in a while run serially
            marked = 0
            for k in range(self.n):
                i = k if sweep % 2 == 0 else self.n - 1 - k
                if self.is_unknown[i] == 1 and self.grounded[i] == 0:
                    for m in range(self.row_start[i], self.row_start[i + 1]):
                        if self.grounded[self.matrix_col[m]] == 1:
                            self.grounded[i] = 1
                            marked += 1
                            break
            sweep += 1
        pinned = 0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1 and self.grounded[i] == 0:
                self.diag[i] *= 1.0 + 1e-3
                pinned += 1
        return pinned

    # --- Jacobi-preconditioned conjugate gradients
    @ti.func
    def matvec_row(self, x: ti.template(), i):
        """(A x)_i = diag_i x_i - sum over the row's entries of value x_column.  With
        ``MATVEC_PARTIAL_SUMS = 2`` the entries go alternately into two sums, added at the end: one running
        sum makes each multiply-add wait for the one before (no reassociation without fast-math), and at
        ~20 entries a row that wait, not memory, is what a product that fits in the caches costs."""
        start = self.row_start[i]
        end = self.row_start[i + 1]
        y = self.diag[i] * x[i]
        if ti.static(MATVEC_PARTIAL_SUMS == 2):
            odd = 0.0
            m = start
            while m + 1 < end:
                y -= self.matrix_val[m] * x[self.matrix_col[m]]
                odd -= self.matrix_val[m + 1] * x[self.matrix_col[m + 1]]
                m += 2
            if m < end:
                y -= self.matrix_val[m] * x[self.matrix_col[m]]
            y += odd
        else:
            for m in range(start, end):
                y -= self.matrix_val[m] * x[self.matrix_col[m]]
        return y

    # CG scalars live in ``self.cg_scalar``: 0 r.z, 1 r.r, 2 target r.r, 3 beta, 4 converged, 5 iterations
    @ti.kernel
    def cg_start(self, tolerance: ti.f64) -> ti.f64:
        return self._cg_start(tolerance)

    @ti.func
    def _cg_start(self, tolerance):
        """r = b - A x0, z = r / diag, p = 0; returns ||b||.  The warm start x0 is the previous pressure,
        or with ``solver.warm_start: projection`` the combination of the last two that is closest to
        the solution in the A-norm (:meth:`_projected_start`)."""
        if ti.static(self.projected_warm_start):
            return self._projected_start(tolerance)
        else:
            return self._previous_start(tolerance)

    @ti.func
    def _projected_start(self, tolerance):
        """x0 = a P^n + c P^(n-1), with (a, c) minimising ||x0 - x||_A over the two pressures' span
        (the Galerkin condition ``[p.Ap, p.Aq; q.Ap, q.Aq] (a, c) = (p.b, q.b)`` on this step's matrix).
        The span holds the previous pressure (the plain warm start), its linear extrapolation
        ``2 P^n - P^(n-1)`` and a pressure that alternates from step to step, so the start is never
        further from the solution in the A-norm than the plain one.  It costs one more matrix-vector
        product: the residual ``b - a Ap - c Aq`` needs no other.  Where the two are nearly parallel (a
        steady pressure) or the older is zero (the first step), x0 is the best multiple of P^n."""
        pu = 0.0
        pv = 0.0
        qv = 0.0
        pb = 0.0
        qb = 0.0
        bb = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                u = self.matvec_row(self.pressure, i)
                v = self.matvec_row(self.pressure_previous, i)
                self.cg_Ap[i] = u
                self.cg_z[i] = v
                p = self.pressure[i]
                q = self.pressure_previous[i]
                b = self.rhs[i]
                pu += p * u
                pv += p * v
                qv += q * v
                pb += p * b
                qb += q * b
                bb += b * b
        a = 1.0
        c = 0.0
        det = pu * qv - pv * pv
        if pu > 0.0 and qv > 0.0 and det > 1e-8 * pu * qv:
            a = (pb * qv - qb * pv) / det
            c = (pu * qb - pv * pb) / det
        elif pu > 0.0:
            a = pb / pu
        rz = 0.0
        rr = 0.0
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            self.cg_p[i] = 0.0
            p = self.pressure[i]
            if self.is_unknown[i] == 1:
                r = self.rhs[i] - a * self.cg_Ap[i] - c * self.cg_z[i]
                self.pressure[i] = a * p + c * self.pressure_previous[i]
                z = self._start_residual(i, r)
                rz += r * z
                rr += r * r
            self.pressure_previous[i] = p
        return self._cg_scalars(tolerance, rz, rr, bb)

    @ti.func
    def _start_residual(self, i, r):
        """Store unknown i's first residual and its Jacobi-preconditioned one; returns z = r / diag."""
        z = r / self.diag[i]
        self.cg_r[i] = r
        self.cg_z[i] = z
        return z

    @ti.func
    def _cg_scalars(self, tolerance, rz, rr, bb):
        target = tolerance * tolerance * bb
        self.cg_scalar[0] = rz
        self.cg_scalar[1] = rr
        self.cg_scalar[2] = target
        self.cg_scalar[3] = 0.0
        self.cg_scalar[4] = 1.0 if rr <= target else 0.0
        self.cg_scalar[5] = 0.0
        return ti.sqrt(bb)

    @ti.func
    def _previous_start(self, tolerance):
        rz = 0.0
        rr = 0.0
        bb = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            self.cg_p[i] = 0.0
            if self.is_unknown[i] == 1:
                r = self.rhs[i] - self.matvec_row(self.pressure, i)
                z = self._start_residual(i, r)
                rz += r * z
                rr += r * r
                bb += self.rhs[i] * self.rhs[i]
        return self._cg_scalars(tolerance, rz, rr, bb)

    @ti.func
    def cg_jacobi_iteration(self):
        """One Jacobi-PCG iteration on the fields (nothing after convergence or breakdown)."""
        active = self.cg_scalar[4] == 0.0
        beta = self.cg_scalar[3]
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            if active and self.is_unknown[i] == 1:
                self.cg_p[i] = self.cg_z[i] + beta * self.cg_p[i]
        pAp = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if active and self.is_unknown[i] == 1:
                ap = self.matvec_row(self.cg_p, i)
                self.cg_Ap[i] = ap
                pAp += self.cg_p[i] * ap
        if active and pAp <= 0.0:
            self.cg_scalar[4] = 2.0     # breakdown: the matrix is not definite
        update = self.cg_scalar[4] == 0.0
        alpha = 0.0
        if update:
            alpha = self.cg_scalar[0] / pAp
        rz = 0.0
        rr = 0.0
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            if update and self.is_unknown[i] == 1:
                self.pressure[i] += alpha * self.cg_p[i]
                r = self.cg_r[i] - alpha * self.cg_Ap[i]
                self.cg_r[i] = r
                z = r / self.diag[i]
                self.cg_z[i] = z
                rz += r * z
                rr += r * r
        if update:
            self.cg_scalar[3] = rz / self.cg_scalar[0]
            self.cg_scalar[0] = rz
            self.cg_scalar[1] = rr
            self.cg_scalar[5] += 1.0
            if rr <= self.cg_scalar[2]:
                self.cg_scalar[4] = 1.0

    @ti.kernel
    def cg_iterations(self, count: ti.template()):
        """``count`` Jacobi-PCG iterations in one launch (statically unrolled; each pass is a parallel
        loop).  Iterations after convergence do nothing."""
        for _ in ti.static(range(count)):
            self.cg_jacobi_iteration()

    @ti.kernel
    def cg_solve_serial(self, max_iterations: ti.i32) -> CG_STATUS:
        """The whole Jacobi-PCG loop in one launch, for serial models: loops nested in a ``while`` run
        serially, and a launch from Python costs more than a small model's iteration (~0.2 ms).
        Returns :meth:`cg_status`'s triple."""
        while self.cg_scalar[4] == 0.0 and self.cg_scalar[5] < max_iterations:
            self.cg_jacobi_iteration()
        return self.cg_scalar[1], self.cg_scalar[4], self.cg_scalar[5]

    @ti.kernel
    def cg_status(self) -> CG_STATUS:
        """(r.r, state: 0 running / 1 converged / 2 breakdown, iterations), as a tuple of scalars: a
        Taichi vector return costs ~0.1 ms more a launch from Python."""
        return self.cg_scalar[1], self.cg_scalar[4], self.cg_scalar[5]

    @ti.func
    def mg_matrix_half(self):
        """Multigrid-PCG, first half of an iteration: Ap, alpha, x += alpha p, r -= alpha Ap."""
        pAp = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                ap = self.matvec_row(self.cg_p, i)
                self.cg_Ap[i] = ap
                pAp += self.cg_p[i] * ap
        if pAp <= 0.0:
            self.cg_scalar[4] = 2.0
        alpha = 0.0
        if self.cg_scalar[4] == 0.0:
            alpha = self.cg_scalar[0] / pAp
        rr = 0.0
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                self.pressure[i] += alpha * self.cg_p[i]
                r = self.cg_r[i] - alpha * self.cg_Ap[i]
                self.cg_r[i] = r
                rr += r * r
        if self.cg_scalar[4] == 0.0:
            self.cg_scalar[1] = rr
            self.cg_scalar[5] += 1.0
            if rr <= self.cg_scalar[2]:
                self.cg_scalar[4] = 1.0

    @ti.func
    def mg_precondition_half(self):
        """Second half: z = M^-1 r (V-cycle), beta = r.z / r.z_old, p = z + beta p."""
        rz = self.mg.vcycle(self.cg_r, self.cg_z)
        beta = rz / self.cg_scalar[0]
        self.cg_scalar[0] = rz
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                self.cg_p[i] = self.cg_z[i] + beta * self.cg_p[i]

    @ti.kernel
    def mg_step_matrix(self):
        self.mg_matrix_half()

    @ti.kernel
    def mg_step_precondition(self):
        self.mg_precondition_half()

    @ti.kernel
    def mg_solve_serial(self, max_iterations: ti.i32) -> CG_STATUS:
        """The whole multigrid-PCG loop in one launch, for serial models (see :meth:`cg_solve_serial`);
        the same iterations as :meth:`solve_pressure_multigrid`'s host loop."""
        # precondition, matrix half, precondition, ...: the V-cycle written once (it is most of the code)
        go = 1
        while go == 1:
            self.mg_precondition_half()       # the first: p = z = M^-1 r0 (cg_start left p = 0)
            self.mg_matrix_half()
            go = 1 if self.cg_scalar[4] == 0.0 and self.cg_scalar[5] < max_iterations else 0
        return self.cg_scalar[1], self.cg_scalar[4], self.cg_scalar[5]

    def solve_pressure_multigrid(self, bnorm: float) -> tuple[int, float]:
        self.mg.build()
        max_it = self.scene.solver.max_iterations
        if self.serial:
            return self._cg_result(self.mg_solve_serial(max_it), bnorm)
        self.mg_step_precondition()       # p = z = M^-1 r0 (cg_start left p = 0)
        while True:
            self.mg_step_matrix()
            status = self.cg_status()
            if status[1] != 0.0 or status[2] >= max_it:
                return self._cg_result(status, bnorm)
            self.mg_step_precondition()

    @staticmethod
    def _cg_result(status, bnorm: float) -> tuple[int, float]:
        """(iterations, ||r|| / ||b||) from :meth:`cg_status`'s (r.r, state, iterations)."""
        rr, _, its = status
        return int(its), math.sqrt(max(rr, 0.0)) / bnorm

    def solve_pressure(self, bnorm: Optional[float] = None, start: Optional[tuple] = None) -> tuple[int, float]:
        """Preconditioned CG on A P = b, warm-started from the previous pressure, to
        ``||r|| <= tolerance ||b||`` (relative to the right-hand side, not to the first residual, which a
        warm start makes small).  Jacobi, or the multigrid V-cycle of :mod:`taichi_mps.multigrid`.
        ``bnorm``: ``||b||`` from a ``cg_start`` already made (the step's fused kernels); without it CG is
        started here; ``start``: :meth:`cg_status` right after that start, where the launch that made it
        returned it.  Returns (iterations, relative residual)."""
        if bnorm is None:
            bnorm = self.cg_start(self.scene.solver.tolerance)
        if bnorm == 0.0:
            return 0, 0.0
        if self.mg is not None:
            rr0, state0, _ = self.cg_status() if start is None else start
            if state0 != 0.0:
                return 0, math.sqrt(max(rr0, 0.0)) / bnorm
            return self.solve_pressure_multigrid(bnorm)
        max_it = self.scene.solver.max_iterations
        if self.serial:
            return self._cg_result(self.cg_solve_serial(max_it), bnorm)
        done = 0
        while True:
            self.cg_iterations(CG_BLOCK)
            done += CG_BLOCK
            status = self.cg_status()
            if status[1] != 0.0 or done >= max_it:
                return self._cg_result(status, bnorm)

    @ti.kernel
    def extrapolate_dummy_pressure(self):
        self._extrapolate_dummy_pressure()

    @ti.func
    def _extrapolate_dummy_pressure(self):
        """P_d = max(0, P_w - rho g.(r_w - r_d)) from the nearest wall particle w (docs/method/mps-step.md)."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == DUMMY:
                w = self.dummy_wall[i]
                g = ti.Vector([0.0, self.gravity_y])
                if ti.static(self.tank_moves):
                    g = self._frame_force(self.position[w])
                p = self.pressure[w] - self.rho * g.dot(self.position[w] - self.position[i])

                self.pressure[i] = ti.max(p, 0.0)

    # ------------------------------------------------------------------ correction (eqs. 15-16)
    @ti.kernel
    def pressure_acceleration(self):
        self._pressure_acceleration()

    @ti.func
    def _pressure_acceleration(self):
        """-grad(P)/rho: ``sum_j dP_ij (r_j - r_i) w(r_ij)`` normalised to be exact for linear fields on
        the lattice; ``dP_ij = P_j - P_hat_i`` (default) or ``P_i + P_j`` (eq. 5); pressures clipped at 0.

        Pair weight ``w``: eq. 5's ``W/r^2`` (``gradient_weight: inverse_square``, normaliser ``n0``) or
        ``W/r`` (``inverse_distance``, the default, normaliser ``N = sum_j W r_j``).  Why: sliding one
        column of a square lattice vertically by ``delta`` under a pair pressure ``C > 0`` changes its
        acceleration by ``(D C / n rho) sum_j [g + g' dy^2 / r] delta`` (``g = w / r``, sum over the other
        columns' bonds).  On the re = 2.3 dp lattice that sum is +0.063 for ``W/r^2``: a negative shear
        stiffness, the side-wall column-sliding mode that blew still water up; it is -0.479 for ``W/r``
        (restoring).

        ``gradient_correction`` (default on) replaces the scalar normaliser by the inverse of the
        particle's own moment matrix ``M_i = sum_j w (r_j - r_i)(r_j - r_i)^T``, which equals
        ``(N/2) I`` on the full lattice (so nothing changes in the interior) and makes the gradient of
        a linear field exact on any support: a surface particle then feels exactly ``rho g`` in still
        water instead of 75 % of it, the top row no longer sinks, and the surface waves that sinking
        excited at the walls never start.  Without it, ``gradient_density: local`` divides by the
        particle's own sum instead of the lattice's (docs/journal/stability.md).

        Dry boundary particles (wall, dummy or body particles with zero pressure: above the free surface,
        Dirichlet or clipped) can be left out of the sums and of ``M_i`` (``gradient_dry_boundary:
        false``; with the ``P_j - P_hat_i`` form only).  Their pair term is zero anyway (``P_hat_i`` is
        0 next to them), but as samples of a pressure of 0 above the surface they make the field the
        moment matrix fits kinked on the wall side only, and tilt the gradient of the top rows next to a
        wall away from it.  Left out, 10 s of still water at dp = 0.02 no longer grows a circulation in
        its surface corners (largest speed 2.28 % of sqrt(gh) instead of 2.90 %, median 0.46 % instead of
        0.81 %), but at dp = 0.01 it is worse (3.16 % / 1.34 % against 2.18 % / 0.97 %), so they stay in by
        default (docs/journal/stability.md).

        ``free_surface: half_row``: a surface particle solving the PPE (:meth:`_fill_pressure_equation`)
        leaves its dry boundary neighbours out and fills its empty support with the virtual particles
        ``P_v = P_i (1 - d_v / h)`` of its PPE row.  Their pairs add ``(P_i - P_hat_i) m_w - (P_i / h)
        M_v n`` to the sum, ``m_w = -sum_j g_ij (r_j - r_i)`` the empty support's first moment, ``M_v =
        (N/2) I - M_i`` its second and ``n = m_w / |m_w|``; the moment matrix is then the full lattice's
        ``(N/2) I``.  The gradient is exact for a linear field that vanishes half a row out, whatever
        ``P_hat_i`` (it cancels), and a top particle that rises or sinks against the row below feels
        the half-row condition push it back, which the paper's form does not: without it the top row of
        still water bounces (9 % of sqrt(gh) within 1.1 s at dp = 0.02, docs/journal/stability.md)."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == FLUID:
                pi = ti.max(self.pressure[i], 0.0)
                p_ref = pi
                if ti.static(not self.conservative_gradient):
                    for k in range(self.neighbour_count[i]):
                        j = self.neighbour[i, k]
                        p_ref = ti.min(p_ref, ti.max(self.pressure[j], 0.0))
                grad = ti.Vector([0.0, 0.0])
                moment = ti.Matrix([[0.0, 0.0], [0.0, 0.0]])
                first_moment = ti.Vector([0.0, 0.0])
                local_norm = 0.0
                half_row_row = False
                if ti.static(self.half_row_surface):
                    if self.is_surface[i] == 1:
                        half_row_row = self.is_unknown[i] == 1
                for k in range(self.neighbour_count[i]):
                    j = self.neighbour[i, k]
                    if self._gradient_skips(j):
                        continue
                    dx, r, g = self._gradient_pair_weight(i, j)
                    pj = ti.max(self.pressure[j], 0.0)
                    pair = pj + pi if ti.static(self.conservative_gradient) else pj - p_ref
                    grad += pair * g * dx
                    local_norm += g * r * r
                    if ti.static(self.gradient_correction):
                        moment += g * dx.outer_product(dx)
                if ti.static(self.half_row_surface):
                    if half_row_row:
                        # a second pass over the few surface rows, so that the interior's loop above stays
                        # the paper's: the dry boundary neighbours taken back out, the first moment summed
                        for k in range(self.neighbour_count[i]):
                            j = self.neighbour[i, k]
                            if self._gradient_skips(j):
                                continue
                            dx, r, g = self._gradient_pair_weight(i, j)
                            if self._dry_boundary(j):
                                grad -= (ti.max(self.pressure[j], 0.0) - p_ref) * g * dx
                                local_norm -= g * r * r
                                moment -= g * dx.outer_product(dx)
                            else:
                                first_moment += g * dx
                norm = self.gradient_norm
                if ti.static(self.local_gradient_density):
                    norm = ti.max(local_norm, 0.5 * self.gradient_norm)
                corrected = False
                if ti.static(self.half_row_surface):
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
                if ti.static(self.gradient_correction):
                    # a particle with too few or collinear neighbours keeps the scalar normalisation
                    if not corrected and moment.determinant() > 0.05 * (0.5 * self.gradient_norm) ** 2:
                        self.acceleration[i] = -(moment.inverse() @ grad) / self.rho
                        corrected = True
                if not corrected:
                    self.acceleration[i] = -DIM / norm * grad / self.rho

    @ti.func
    def _gradient_skips(self, j) -> ti.i32:
        """``gradient_dry_boundary: false``: a boundary particle at zero pressure is left out of the sums."""
        skip = False
        if ti.static(self.skip_dry_boundary):
            if self.kind[j] != FLUID and self.pressure[j] <= 0.0:
                skip = True
        return skip

    @ti.func
    def _gradient_pair_weight(self, i, j):
        """The gradient's pair: ``r_j - r_i``, its length and the weight ``w / r`` (or ``w / r^2``)."""
        dx = self.position[j] - self.position[i]
        r = dx.norm()
        inv_r, inv_s = pair_reciprocals(r, self.re)
        w = kernel_weight_from(inv_s, self.re) if r < self.re else 0.0
        g = w * inv_r if ti.static(self.inverse_distance_gradient) else w * inv_r * inv_r
        return dx, r, g

    @ti.kernel
    def collision_impulses(self, restitution: ti.f64):
        self._collision_impulses(restitution)

    @ti.func
    def _collision_impulses(self, restitution):
        """Collision model (Lee et al. 2011): a fluid pair closer than ``collision_distance`` dp that
        is still approaching loses (1 + e)/2 of its normal relative velocity each (a boundary
        particle counts as infinitely heavy, so the fluid one loses all of it).  It is what stops fluid
        entering a dry wall, where both pressures are zero and the pressure term exerts no force.

        Written without a branch or a square root per pair: the change ``share (1 + e) (du.e) e`` is
        ``share (1 + e) (du.dx / r^2) dx``, weighted by zero for a pair that is not close or not
        approaching.  About one pair in ten is close (within 0.98 dp, of ~14 neighbours), and the branch
        this replaced cost a dependent square root and two divisions at each: the kernel took 6.7 ms on
        bench/dam_break.py's 20,000 particles at 0.12 s, 5.5 ms without the branch."""
        limit2 = (self.collision_distance * self.dp) ** 2
        tiny = 1e-12 * self.dp * self.dp
        mass = self.rho * self.particle_area
        if ti.static(self.has_bodies and self.collision_load):
            self._zero_body_sums(self.body_collision)
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            du = ti.Vector([0.0, 0.0])
            if self.kind[i] == FLUID:
                xi = self.position[i]
                ui = self.velocity[i]
                for k in range(self.neighbour_count[i]):
                    j = self.neighbour[i, k]
                    dx = self.position[j] - xi
                    r2 = dx.dot(dx)
                    approach = (ui - self.velocity[j]).dot(dx)
                    share = ti.select(self.kind[j] == FLUID, 0.5, 1.0)
                    weight = ti.select(r2 < limit2 and approach > 0.0, share * (1.0 + restitution) * approach, 0.0)
                    change = (weight / ti.max(r2, tiny)) * dx
                    du -= change
                    if ti.static(self.has_bodies and self.collision_load):
                        b = self.boundary[j] - FIRST_BODY
                        if weight > 0.0 and b >= 0:
                            self._add_body_reaction(self.body_collision, b, mass * change,
                                                    self.position[j] - self.body_centre[b])
            self.acceleration[i] = du

    @ti.func
    def _wall_collisions(self, dt):
        """The collision model once more, against boundary particles alone: each fluid particle is
        resolved against its tank-wall, dummy, piston and beach neighbours in turn, in sweeps until none
        approaches (at most ``WALL_COLLISION_SWEEPS``), with its velocity after the pair impulses.  Body
        particles are left out (the body's load integrates face pressures and would not feel it).

        The pair impulses are summed at once, so a fluid particle pushed by the water behind it towards
        a wall still approached the wall after them (0.1 m/s at the piston's bottom corner, which walked
        particles into the wall layer); here the wall has the last word.  Distances are taken at the
        position the corrected velocity leads to (the position before the pass let a particle slide
        along one wall into the reach of another, up to ``dt |u|`` a step).  The approach is removed
        without rebound (the pair impulses had their restitution)."""
        limit = self.wall_collision_distance * self.dp
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == FLUID:
                v = self.velocity[i]
                hit = False
                for sweep in range(WALL_COLLISION_SWEEPS):
                    changed = False
                    for k in range(self.neighbour_count[i]):
                        j = self.neighbour[i, k]
                        if self.kind[j] != FLUID and self.boundary[j] < FIRST_BODY:
                            dx = self.position[j] - (self.position_n[i] + dt * v)
                            r = dx.norm()
                            if r < limit:
                                e = dx / r
                                approach = (v - self.velocity[j]).dot(e)
                                if approach > 0.0:
                                    v -= approach * e
                                    changed = True
                    hit = hit or changed
                    if not changed:
                        break
                if hit:
                    self.velocity[i] = v
                    self.position[i] = self.position_n[i] + dt * v

    @ti.kernel
    def apply_collisions(self, dt: ti.f64):
        self._apply_collisions(dt)

    @ti.func
    def _apply_collisions(self, dt):
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == FLUID:
                self.velocity[i] += self.acceleration[i]
                self.position[i] = self.position_n[i] + dt * self.velocity[i]

    @ti.kernel
    def correct(self, dt: ti.f64) -> ti.f64:
        return self._correct(dt)

    @ti.func
    def _correct(self, dt):
        """u = u* - dt/rho grad P;  r = r_n + dt u."""
        speed = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == FLUID:
                self.velocity[i] += dt * self.acceleration[i]
                self.position[i] = self.position_n[i] + dt * self.velocity[i]
                speed = ti.max(speed, self.velocity[i].norm())
        return speed

    @ti.func
    def _count_escaped(self, left, right, bottom, paddle):
        """Fluid particles through a wall layer: left of ``left``, right of ``right``, below ``bottom``,
        or behind the wave-maker's wall layer where it is now (``paddle``, from :meth:`paddle_frame`; a
        particle there is half a spacing through its face, where the fixed ``left`` is the furthest
        retreat's)."""
        count = 0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == FLUID and self._escaped(self.position[i], left, right, bottom, paddle):
                count += 1
        return count

    @ti.kernel
    def _mark_escaped(self, mask: ti.types.ndarray(), left: ti.f64, right: ti.f64, bottom: ti.f64,
                      shift: ti.f64, angle: ti.f64, hinge: ti.f64, wall_x: ti.f64, top: ti.f64):
        """``mask[i]`` = 1 for the fluid particles :meth:`_count_escaped` counts (for the diagnosis)."""
        paddle = ti.Vector([shift, angle, hinge, wall_x, top])
        for i in range(self.n):
            mask[i] = 0
            if self.kind[i] == FLUID and self._escaped(self.position[i], left, right, bottom, paddle):
                mask[i] = 1

    @ti.func
    def _escaped(self, p, left, right, bottom, paddle):
        return p[0] < left or p[0] > right or p[1] < bottom or self._behind_paddle(p, paddle)

    @ti.func
    def _behind_paddle(self, p, paddle):
        """``p`` behind the paddle's wall layer: ``paddle`` = (shift, angle, hinge height, rest x of the
        wall layer, top); in the paddle's rest frame (``p`` shifted back and turned back about the hinge)
        left of that layer and below the top (and above a raised hinge), or below the hinge left of the
        fixed wall's layer."""
        q = p - ti.Vector([paddle[0], paddle[2]])
        c, s = ti.cos(paddle[1]), ti.sin(paddle[1])
        x0 = c * q[0] - s * q[1]
        y0 = s * q[0] + c * q[1]
        return ((x0 < paddle[3] and y0 + paddle[2] < paddle[4] and (y0 >= 0.0 or paddle[2] <= 0.0))
                or (q[1] < 0.0 and p[0] < paddle[3]))

    # ------------------------------------------------------------------ one step
    def update_sponges(self):
        """Re-read the sponge layers (after a change of strength) and set phi at the current positions
        (a step does the latter itself, in :meth:`predict`)."""
        self._write_sponge_layers()
        self.sponge_rates()

    # ------------------------------------------------------------------ one step, in few launches
    # A launch from Python costs ~0.2 ms here, more than most of a small model's loops, so a step runs as
    # a handful of kernels, each a sequence of the named stages above (every top-level loop keeps its own
    # parallel or serial setting, so the arithmetic is that of the stages launched one by one).
    @ti.kernel
    def predict(self, dt: ti.f64, gx: ti.f64, gy: ti.f64, omega: ti.f64, alpha: ti.f64) -> ti.i32:
        """Sponge rates, explicit stage, neighbour lists at r*, number density, free surface and the PPE's
        row sizes (steps 2-4 of docs/method/mps-step.md); returns the number of off-diagonal matrix entries.  ``gx .. alpha``:
        a moving tank's frame at the step's start (:meth:`frame_terms`)."""
        self.flags[0] = 0
        self.flags[1] = 0
        self.frame[0] = gx
        self.frame[1] = gy
        self.frame[2] = omega
        self.frame[3] = alpha
        if ti.static(len(self.sponges) > 0):
            self._sponge_rates()
        self._viscous_and_body_forces()
        self._advance_explicit(dt)
        self._count_cells()
        self._sort_into_cells()
        self._build_neighbour_lists()      # and the number density
        self._detect_surface()
        self._count_matrix_entries()
        return self.row_start[self.n]

    @ti.kernel
    def pressure_system_serial(self, dt: ti.f64, tolerance: ti.f64) -> (ti.f64, ti.f64, ti.f64, ti.f64, ti.f64):
        """Serial models: fill the PPE, pin groups with no Dirichlet neighbour, start CG; returns
        (||b||, pinned unknowns, then :meth:`cg_status`'s triple) from one launch, which costs a small model
        more than its work; a parallel model launches the three in turn."""
        self._fill_pressure_equation(dt)
        pinned = self._pin_floating_groups()
        bnorm = self._cg_start(tolerance)
        return bnorm, ti.cast(pinned, ti.f64), self.cg_scalar[1], self.cg_scalar[4], self.cg_scalar[5]

    @ti.kernel
    def finish_step(self, dt: ti.f64, restitution: ti.f64, left: ti.f64, right: ti.f64, bottom: ti.f64,
                    shift: ti.f64, angle: ti.f64, hinge: ti.f64, wall_x: ti.f64,
                    top: ti.f64) -> (ti.f64, ti.f64, ti.f64, ti.f64):
        """Dummy pressures, the pressure gradient, the correction, collisions (step 5 of docs/method/mps-step.md) and
        the checks; returns (max fluid speed after the correction, neighbour overflows, particles off the
        grid, fluid particles through a wall).  The paddle frame (:meth:`paddle_frame`) comes as five
        scalars: a vector argument costs ~0.1 ms more a launch from Python."""
        self._extrapolate_dummy_pressure()
        self._pressure_acceleration()
        speed = self._correct(dt)
        if ti.static(self.collision_distance > 0.0):
            self._collision_impulses(restitution)
            self._apply_collisions(dt)
            if ti.static(self.wall_collision_distance > 0.0):
                self._wall_collisions(dt)
        escaped = self._count_escaped(left, right, bottom, ti.Vector([shift, angle, hinge, wall_x, top]))
        return speed, ti.cast(self.flags[0], ti.f64), ti.cast(self.flags[1], ti.f64), ti.cast(escaped, ti.f64)

    def step(self, dt: float):
        """Advance by ``dt`` in the order of docs/method/mps-step.md; raises :class:`DivergenceError`."""
        if self.piston is not None:
            t1 = self.time + dt
            if self.piston.kind == "flap":
                self.move_flap(self.piston.angle(t1), self.piston.angular_velocity(t1), self.piston.hinge_height)
            else:
                self.move_piston(self.piston.displacement(t1), self.piston.velocity(t1))
        entries = self.predict(dt, *self.frame_terms(self.time))
        self._check_matrix_capacity(entries)
        tolerance = self.scene.solver.tolerance
        start = None
        if self.serial:
            bnorm, pinned, *start = self.pressure_system_serial(dt, tolerance)
            self.last_floating_groups = int(pinned)
        else:
            self.fill_pressure_equation(dt)
            self.last_floating_groups = self.pin_floating_groups()
            bnorm = self.cg_start(tolerance)
        its, res = self.solve_pressure(bnorm, start)
        self.last_cg_iterations, self.last_cg_residual = its, res
        speed, overflow, out_of_grid, escaped = self.finish_step(
            dt, self.collision_restitution, *self.escape_bounds(self.time + dt))
        self.max_speed = speed
        if self.has_bodies:
            self.advance_bodies(dt)
        self.time += dt
        self.step_count += 1
        self.check_state(dt, int(overflow), int(out_of_grid), int(escaped))

    def frame_terms(self, t: float) -> tuple[float, float, float, float]:
        """(g_x, g_y, omega, alpha) of the tank's frame at ``t`` (sloshing.TankMotionHistory.frame); a
        tank at rest: (0, -g, 0, 0)."""
        if self.tank_motion is None:
            return 0.0, self.gravity_y, 0.0, 0.0
        return self.tank_motion.frame(t)

    def escape_bounds(self, time: Optional[float] = None):
        """(left, right, bottom, then the five of :meth:`paddle_frame`) of the escape check at ``time``
        (default now): the tank's wall layers (left at the piston's furthest retreat) and the paddle's."""
        return (self.escape_left, self.scene.tank.length + 0.5 * self.dp, -0.5 * self.dp,
                *self.paddle_frame(time))

    def paddle_frame(self, time: Optional[float] = None) -> tuple[float, float, float, float, float]:
        """(shift, angle, hinge height, rest x of the wall layer, top) of the wave-maker at ``time``
        (default now) for the escape check: a piston shifted by its displacement, a flap turned about its
        hinge; the wall layer's x is its most recessed wall particle's at rest.  Without a wave-maker the
        layer sits at -inf and only the fixed bounds count."""
        if self.piston is None or self.paddle_rest is None:
            return 0.0, 0.0, 0.0, -math.inf, -math.inf
        t = self.time if time is None else time
        wall_x, top = self.paddle_rest
        if self.piston.kind == "flap":
            return 0.0, self.piston.angle(t), self.piston.hinge_height, wall_x, top
        return self.piston.displacement(t), 0.0, 0.0, wall_x, top

    def check_state(self, dt: float, overflow: int, out_of_grid: int, escaped: int):
        """Stop on NaN, Courant > 1, neighbour-list overflow or fluid through a wall (counts from
        :meth:`finish_step`)."""
        speed = self.max_speed
        courant = speed * dt / self.dp
        self.last_courant = courant
        if not math.isfinite(speed) or not math.isfinite(self.last_cg_residual):
            raise DivergenceError(self._locate_bad("non-finite velocity or pressure"))
        if courant > 1.0:
            raise DivergenceError(self._locate_bad(f"Courant number {courant:.3g} > 1 (max speed {speed:.3g} m/s)"))
        if overflow > 0:
            raise DivergenceError(f"step {self.step_count}, t = {self.time:.5g} s: {overflow} neighbours beyond "
                                  f"the list capacity {self.max_neighbours}: particles are clustering")
        if escaped > 0 or out_of_grid > 0:
            raise DivergenceError(self._locate_bad(f"{max(escaped, out_of_grid)} fluid particle(s) left the tank"))

    def _locate_bad(self, what: str) -> str:
        pos = self.position.to_numpy()
        vel = self.velocity.to_numpy()
        kind = self.particles.kind
        fl = np.flatnonzero(kind == FLUID)
        speed = np.linalg.norm(vel[fl], axis=1)
        bad = ~np.isfinite(speed) | ~np.all(np.isfinite(pos[fl]), axis=1)
        mask = np.zeros(self.n, dtype=np.int32)
        self._mark_escaped(mask, *self.escape_bounds())
        out = mask[fl] == 1
        if bad.any():
            idx = fl[bad][:5]
        elif out.any():
            idx = fl[out][:5]
        else:
            idx = fl[np.argsort(-np.nan_to_num(speed, nan=np.inf))[:5]]
        where = ", ".join(f"#{i} at ({pos[i, 0]:.4g}, {pos[i, 1]:.4g}) speed {np.linalg.norm(vel[i]):.3g}" for i in idx)
        hint = ""
        if out.any() and not bad.any() and np.any(pos[idx, 1] > self.scene.tank.height):
            hint = (f" (over the top of a wall: tank.height = {self.scene.tank.height:g} m is too low for this "
                    "splash; a taller tank keeps it in)")
        return f"step {self.step_count}, t = {self.time:.5g} s: {what}; particles {where}{hint}"

    # ------------------------------------------------------------------ operator access (tests, tools)
    @ti.kernel
    def _set_unknowns(self, dirichlet: ti.types.ndarray()):
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            self.is_surface[i] = dirichlet[i]
            self.is_unknown[i] = 1 if (self.kind[i] != DUMMY and dirichlet[i] == 0) else 0

    @ti.kernel
    def _apply_matrix(self, x: ti.types.ndarray(), y: ti.types.ndarray()):
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            self.cg_p[i] = x[i]
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            y[i] = self.matvec_row(self.cg_p, i) if self.is_unknown[i] == 1 else 0.0

    def assemble(self, dirichlet: np.ndarray, dt: float = 1.0):
        """Assemble the PPE with the given Dirichlet mask (1 = P fixed at 0) at the current positions."""
        self._set_unknowns(np.ascontiguousarray(dirichlet, dtype=np.int32))
        self.assemble_pressure_equation(dt)

    def laplacian(self, phi: np.ndarray) -> np.ndarray:
        """The assembled PPE Laplacian applied to ``phi`` (``-A phi``; zero on non-unknowns).  With every
        non-dummy particle an unknown this is ``L0 sum_j c(r_ij) (phi_j - phi_i)`` over non-dummy ``j``."""
        y = np.zeros(self.n)
        self._apply_matrix(np.ascontiguousarray(phi, dtype=np.float64), y)
        return -y

    def pressure_gradient(self, p: np.ndarray) -> np.ndarray:
        """grad(P) at fluid particles from the solver's own gradient stencil (eq. 5 family)."""
        self.pressure.from_numpy(np.ascontiguousarray(p, dtype=np.float64))
        self.pressure_acceleration()
        return -self.rho * self.acceleration.to_numpy()

    def export_matrix(self):
        """(scipy.sparse.csr_matrix A over the unknowns, b, index of each unknown) of the assembled PPE."""
        import scipy.sparse as sp  # noqa: PLC0415

        unknown = np.flatnonzero(self.is_unknown.to_numpy() == 1)
        pos = np.full(self.n, -1)
        pos[unknown] = np.arange(unknown.size)
        lengths = self.matrix_len.to_numpy()[unknown]
        # rows are packed in particle order and only unknowns have entries: the first row_start[n]
        # entries are the unknowns' rows back to back
        total = int(self.row_start.to_numpy()[-1])
        cols = self.matrix_col.to_numpy()[:total]
        vals = self.matrix_val.to_numpy()[:total]
        rows = np.repeat(np.arange(unknown.size), lengths)
        A = sp.csr_matrix((-vals, (rows, pos[cols])), shape=(unknown.size, unknown.size))
        A = A + sp.diags(self.diag.to_numpy()[unknown])
        return A.tocsr(), self.rhs.to_numpy()[unknown], unknown

    def solve_with_rhs(self, rhs: np.ndarray, initial: Optional[np.ndarray] = None) -> tuple[np.ndarray, int, float]:
        """Solve the assembled matrix with a given right-hand side (``A P = rhs``) by the solver's CG, from
        ``initial`` (zero by default; with the projected warm start, from its best multiple)."""
        self.rhs.from_numpy(np.ascontiguousarray(rhs, dtype=np.float64))
        start = np.zeros(self.n) if initial is None else np.ascontiguousarray(initial, dtype=np.float64)
        self.pressure.from_numpy(start)
        self.pressure_previous.from_numpy(start)
        its, res = self.solve_pressure()
        return self.pressure.to_numpy(), its, res

    # ------------------------------------------------------------------ state access (numpy copies)
    # ``Field.to_numpy`` is a kernel launch per field (~0.3 ms each here, whatever the size of a small
    # model), so the copies an output or a checkpoint takes are made by one launch each.
    @ti.kernel
    def _copy_state_out(self, position: ti.types.ndarray(), velocity: ti.types.ndarray(),
                        pressure: ti.types.ndarray(), number_density: ti.types.ndarray(),
                        surface: ti.types.ndarray()):
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            for d in ti.static(range(2)):
                position[i, d] = self.position[i][d]
                velocity[i, d] = self.velocity[i][d]
            pressure[i] = self.pressure[i]
            number_density[i] = self.number_density[i]
            surface[i] = self.is_surface[i]

    @ti.kernel
    def _copy_restart_out(self, pressure_previous: ti.types.ndarray(), neighbour_count: ti.types.ndarray(),
                          neighbour: ti.types.ndarray()):
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            pressure_previous[i] = self.pressure_previous[i]
            count = self.neighbour_count[i]
            neighbour_count[i] = count
            for k in range(count):
                neighbour[i, k] = self.neighbour[i, k]

    def restart_arrays(self) -> dict:
        """Numpy copies of what a restart needs beyond :meth:`state`'s positions, velocities and pressure:
        the warm start's older pressure and the last step's neighbour lists (slots past a particle's
        count, which nothing reads, are zero)."""
        out = {"pressure_previous": np.empty(self.n), "neighbour_count": np.empty(self.n, dtype=np.int32),
               "neighbour": np.zeros((self.n, self.max_neighbours), dtype=np.int32)}
        self._copy_restart_out(out["pressure_previous"], out["neighbour_count"], out["neighbour"])
        return out

    def state(self) -> dict:
        copies = {"position": np.empty((self.n, 2)), "velocity": np.empty((self.n, 2)),
                  "pressure": np.empty(self.n), "number_density": np.empty(self.n),
                  "surface": np.empty(self.n, dtype=np.int32)}
        self._copy_state_out(copies["position"], copies["velocity"], copies["pressure"], copies["number_density"],
                             copies["surface"])
        return {
            **copies,
            "kind": self.particles.kind,
            "material": self._material,
            "bodies": np.array([b.state[:3] for b in self.bodies]).reshape(-1, 3),
        }
