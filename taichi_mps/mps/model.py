"""The modified-MPS model of one scene: its components, built once, and one time step (paper eqs. 11-16, 20).

The step (docs/method/mps-step.md), as :meth:`MPSModel.step` runs it:

1. prescribed boundaries to ``t + dt`` (:class:`~taichi_mps.mps.boundaries.Paddle`);
2. explicit stage, eqs. 13-14 and the sponges' eq. 21 (:mod:`taichi_mps.mps.explicit`);
3. cell list, neighbours and number density at ``r*``, eq. 6 (:mod:`taichi_mps.mps.cell_list`); free
   surface, eqs. 17-19 (:mod:`taichi_mps.mps.free_surface`);
4. the pressure equation, eq. 12 (:mod:`taichi_mps.mps.pressure_equation`), solved by preconditioned CG
   (:mod:`taichi_mps.mps.pcg`, Jacobi or :mod:`taichi_mps.mps.multigrid`);
5. correction, eqs. 15-16 (:mod:`taichi_mps.mps.correction`), collisions (:mod:`taichi_mps.mps.collisions`);
6. bodies, eq. 20 (:mod:`taichi_mps.mps.body_coupling`); the divergence guard (:mod:`taichi_mps.mps.guard`).

A kernel launch costs ~0.2 ms here, more than most of a small model's loops, so a step runs as a handful
of kernels (:meth:`MPSModel.predict`, the pressure system, :meth:`MPSModel.finish`), each a sequence of
the components' passes; every top-level loop keeps its own parallel or serial setting, so the arithmetic
is that of the passes launched one by one.
"""
import math
from typing import Optional

import numpy as np
import taichi as ti

from taichi_mps.geometry.lattice import PISTON, WALL, boundary_layers, material
from taichi_mps.mps.absorption import AbsorbingPaddle, front_of
from taichi_mps.mps.body_coupling import BodyCoupling
from taichi_mps.mps.boundaries import Gravity, MovingTankFrame, Paddle, Sponges, no_paddle_frame
from taichi_mps.mps.cell_list import CellList
from taichi_mps.mps.collisions import Collisions
from taichi_mps.mps.correction import PressureCorrection
from taichi_mps.mps.explicit import ExplicitStage
from taichi_mps.mps.fields import ParticleFields
from taichi_mps.mps.free_surface import FreeSurface
from taichi_mps.mps.grounding import grounding_for
from taichi_mps.mps.guard import DivergenceGuard
from taichi_mps.mps.loops import LoopPolicy
from taichi_mps.mps.multigrid import CellMultigrid
from taichi_mps.mps.operator_access import ModelOperators
from taichi_mps.mps.operators import DIM, LatticeConstants
from taichi_mps.mps.pcg import PCG
from taichi_mps.mps.pressure_equation import CsrMatrix, PressureEquation
from taichi_mps.mps.pressure_sensors import PressureSensors
from taichi_mps.mps.rigid_body import make_bodies
from taichi_mps.scene.schema import Scene
from taichi_mps.setup.particles import ParticleSet, lattice_geometry, piston_reach
from taichi_mps.theory.sloshing import TankMotionHistory
from taichi_mps.theory.waves import paddle_motion

#: neighbour-list slots a particle, and packed PPE matrix entries a particle on average (not per row: the
#: paper-size tank has 20.9 a row); both scaled by :func:`list_capacities` for lattices with more neighbours
MAX_NEIGHBOURS = 48
MATRIX_ENTRIES_PER_PARTICLE = 32
#: the square lattice's neighbours within re = 2.3 dp, for which the two capacities above are sized
REFERENCE_LATTICE_NEIGHBOURS = 20


def list_capacities(lattice_neighbours: int = REFERENCE_LATTICE_NEIGHBOURS) -> tuple[int, int]:
    """(neighbour-list slots, packed PPE entries a particle) for a lattice with ``lattice_neighbours``
    neighbours within re: MAX_NEIGHBOURS and MATRIX_ENTRIES_PER_PARTICLE, scaled by
    ``lattice_neighbours / REFERENCE_LATTICE_NEIGHBOURS`` where that exceeds 1."""
    scale = max(1.0, lattice_neighbours / REFERENCE_LATTICE_NEIGHBOURS)
    return math.ceil(MAX_NEIGHBOURS * scale), math.ceil(MATRIX_ENTRIES_PER_PARTICLE * scale)


def field_bytes_per_particle(lattice_neighbours: int = REFERENCE_LATTICE_NEIGHBOURS) -> int:
    """Bytes of Taichi fields a particle (the components' layouts, counted)."""
    slots, entries = list_capacities(lattice_neighbours)
    vectors = 5 * 2 * 8                       # position, position_n, velocity, acceleration, rest position
    scalars_f64 = 10 * 8                      # density, pressure (2), rhs, diag, dirichlet weight, sponge, CG r z p Ap
    scalars_i32 = 11 * 4                      # kind, boundary, dummy_wall, surface, unknown, cells (2), counts, rows (2), grounded
    return slots * 4 + entries * (4 + 8) + vectors + scalars_f64 + scalars_i32


@ti.data_oriented
class MPSModel:
    """The components of one scene's step, allocated once, and the step that runs them."""

    def __init__(self, scene: Scene, particles: ParticleSet, loops: Optional[LoopPolicy] = None):
        """``loops``: how the loops run (default :meth:`LoopPolicy.for_backend` of the running backend)."""
        self.scene, self.particles = scene, particles
        d, dp = scene.discretisation, scene.spacing
        self.dp, self.re = dp, scene.cutoff_radius
        cell = lattice_geometry(scene)
        self.constants = c = LatticeConstants.compute(dp, d.re_ratio, cell=cell)
        self.n0 = c.n0
        #: the water one particle stands for, m^2 (dp^2 on the square lattice)
        self.particle_area = dp * dp * (1.0 if cell is None else cell[0] * cell[1])
        #: half a row: the top particles' centres sit this far below the water's surface
        half_row = 0.5 * dp * (1.0 if cell is None else cell[1])
        rho, g = scene.physics.density, scene.physics.gravity
        self.n = n = particles.kind.size
        if loops is None:
            on_cpu = ti.lang.impl.current_cfg().arch in (ti.x64, ti.arm64)
            loops = LoopPolicy.for_backend("cpu" if on_cpu else "gpu", n)
        self.loops = loops
        self.serial = loops.serial
        self.fields = f = ParticleFields(particles, loops)

        nl, reach = boundary_layers(d.re_ratio), piston_reach(scene)
        x0, y0 = -(nl + reach + 1) * dp, -(nl + 1) * dp
        ncx = int(math.ceil((scene.tank.length + (nl + 1) * dp - x0) / self.re))
        ncy = int(math.ceil((1.5 * scene.tank.height + (nl + 1) * dp - y0) / self.re))
        self.max_neighbours, entries = list_capacities(c.neighbours)
        self.cells = CellList(f, x0, y0, ncx, ncy, self.re, self.re, self.max_neighbours)

        self.tank_motion = TankMotionHistory(scene) if scene.tank.motion is not None else None
        self.body_force = MovingTankFrame(self.tank_motion) if self.tank_motion else Gravity(g)
        self.piston = paddle_motion(scene) if scene.wavemaker is not None else None
        paddle_wall = (particles.boundary == PISTON) & (particles.kind == WALL)
        rest_face = ((float(particles.position[paddle_wall, 0].min()),
                      float(particles.position[particles.boundary == PISTON, 1].max())) if paddle_wall.any() else None)
        if self.piston is None:
            self.paddle = None
        elif scene.wavemaker.absorption:
            self.paddle = AbsorbingPaddle(f, self.piston, rest_face, front_of(particles), dp, scene)
        else:
            self.paddle = Paddle(f, self.piston, rest_face)
        layers = [(sp.side, sp.length, sp.strength) for sp in scene.sponges]
        self.sponges = Sponges(f, scene.tank.length, layers) if layers else None
        self.has_sponges = self.sponges is not None
        self.bodies = make_bodies(scene, particles.body_ranges)
        self.has_bodies = bool(self.bodies)
        self.coupling = (BodyCoupling(f, self.cells, particles, self.bodies, rho, g,
                                      1.1 * dp * (1.0 if cell is None else max(1.0, cell[0])))
                         if self.has_bodies else None)

        self.explicit = ExplicitStage(f, self.cells, self.body_force, self.coupling, c.n0, c.lam, self.re, rho,
                                      scene.physics.viscosity, rho * dp ** DIM)
        self.surface = FreeSurface(f, self.cells, c.n0, self.re, d.surface_beta_low * c.n0, d.surface_beta * c.n0,
                                   d.surface_alpha * c.surface_asymmetry0)
        self.matrix = CsrMatrix(f, n * entries)
        self.equation = PressureEquation(f, self.cells, self.surface, self.matrix, c.n0, self.re, rho, d.gamma,
                                         c.laplacian_scale, half_row, d.surface_beta * c.n0)
        self.grounding = grounding_for(loops, f, self.matrix)
        self.pcg = PCG(f, self.matrix, scene.solver.max_iterations)
        self.mg = None
        if scene.solver.preconditioner == "multigrid":
            self.mg = self.pcg.preconditioner = CellMultigrid(f, self.cells, self.matrix, self.pcg.Ap, dp)
        self.correction = PressureCorrection(f, self.cells, self.surface, self.body_force, self.re, rho,
                                             c.gradient_norm_inverse_distance, half_row)
        self.collisions = Collisions(f, self.cells, dp, d.collision_distance, d.collision_restitution,
                                     d.wall_collision_distance, scene.collision_time, self.coupling,
                                     rho * self.particle_area)
        #: the ``pressure`` gauges, read at every step (None without one)
        self.sensors = PressureSensors.for_scene(f, scene)
        retreat = self.paddle.retreat if self.paddle is not None else 0.0
        self.guard = DivergenceGuard(f, particles.kind, dp, -0.5 * dp - retreat, scene.tank.length + 0.5 * dp,
                                     -0.5 * dp, scene.tank.height, self.max_neighbours)

        self._material = material(particles.kind, particles.boundary)
        self.time, self.step_count = 0.0, 0
        self.max_speed, self.last_courant = 0.0, 0.0
        self.last_cg_iterations, self.last_cg_residual, self.last_floating_groups = 0, 0.0, 0
        #: the step the run sizes its steps to (set by Simulation.next_dt; written to diagnostics.csv)
        self.dt_limit = scene.time.dt
        self.cells.update()
        self.surface.update()

    # ------------------------------------------------------------------ the step
    @ti.kernel
    def predict(self, dt: ti.f64, gx: ti.f64, gy: ti.f64, omega: ti.f64, alpha: ti.f64) -> ti.i32:
        """Steps 2-3 and the PPE's row sizes; returns the off-diagonal entries. ``gx .. alpha``: a moving
        tank's frame at the step's start."""
        self.fields.flags[0] = 0
        self.fields.flags[1] = 0
        if ti.static(self.body_force.moving):
            self.body_force.set_terms(gx, gy, omega, alpha)
        if ti.static(self.has_sponges):
            self.sponges.compute_rates()
        self.explicit.viscous_and_body_forces()
        self.explicit.advance(dt)
        self.cells.rebuild()
        self.surface.detect()
        self.equation.count_entries()
        return self.matrix.row_start[self.n]

    @ti.kernel
    def pressure_system_serial(self, dt: ti.f64, tolerance: ti.f64) -> (ti.f64, ti.f64, ti.f64, ti.f64, ti.f64):
        """Serial models: fill the PPE, pin ungrounded unknowns, start CG; returns (||b||, pinned, then the
        CG status) from one launch; a parallel model launches the three in turn."""
        self.equation.fill(dt)
        pinned = self.grounding.pin_ungrounded()
        bnorm = self.pcg.start(tolerance)
        return bnorm, ti.cast(pinned, ti.f64), self.pcg.scalar[1], self.pcg.scalar[4], self.pcg.scalar[5]

    @ti.kernel
    def finish(self, dt: ti.f64, restitution: ti.f64, rate: ti.f64, left: ti.f64, right: ti.f64, bottom: ti.f64, shift: ti.f64,
               angle: ti.f64, hinge: ti.f64, wall_x: ti.f64, top: ti.f64) -> (ti.f64, ti.f64, ti.f64, ti.f64):
        """Step 5 and the checks' counts: (max fluid speed after the correction, neighbour overflows,
        particles off the grid, fluid particles through a wall). The paddle's frame comes as five scalars
        (a vector argument costs ~0.1 ms more a launch)."""
        self.correction.extrapolate_dummy_pressure()
        self.correction.pressure_acceleration()
        speed = self.correction.correct(dt)
        self.collisions.resolve(dt, restitution, rate)
        escaped = self.guard.count_escaped(left, right, bottom, ti.Vector([shift, angle, hinge, wall_x, top]))
        return (speed, ti.cast(self.fields.flags[0], ti.f64), ti.cast(self.fields.flags[1], ti.f64),
                ti.cast(escaped, ti.f64))

    def step(self, dt: float):
        """Advance by ``dt`` (docs/method/mps-step.md); raises :class:`~taichi_mps.errors.DivergenceError`."""
        t1 = self.time + dt
        if self.paddle is not None:
            self.paddle.move_to(t1)                                       # step 1
        entries = self.predict(dt, *self.body_force.terms(self.time))    # steps 2-3
        self.matrix.check_capacity(entries, f"step {self.step_count}, t = {self.time:.5g} s")
        tolerance = self.scene.solver.tolerance                          # step 4
        started = None
        if self.serial:
            bnorm, pinned, *started = self.pressure_system_serial(dt, tolerance)
            self.last_floating_groups = int(pinned)
        else:
            self.equation.fill_rows(dt)
            self.last_floating_groups = self.grounding.pin()
            bnorm = self.pcg.start_alone(tolerance)
        self.last_cg_iterations, self.last_cg_residual = self.pcg.solve(bnorm, tolerance, started)
        speed, overflow, off_grid, escaped = self.finish(dt, self.collisions.restitution,
                                                         self.collisions.share_of_step(dt),
                                                         *self.escape_bounds(t1))   # step 5
        self.max_speed = speed
        if self.coupling is not None:
            self.coupling.advance(t1, dt)                                 # step 6
        if self.sensors is not None:
            self.sensors.sample()
        self.time, self.step_count = t1, self.step_count + 1
        self.last_courant = speed * dt / self.dp
        self.guard.check(self.step_count, self.time, dt, speed, self.last_cg_residual, int(overflow), int(off_grid),
                         int(escaped), self.escape_bounds)

    def escape_bounds(self, time: Optional[float] = None) -> tuple:
        """(left, right, bottom, then the paddle's five) of the escape check at ``time`` (default now)."""
        t = self.time if time is None else time
        paddle = (self.paddle.frame(t) if self.paddle is not None and self.paddle.rest_face is not None
                  else no_paddle_frame())
        return (self.guard.left, self.guard.right, self.guard.bottom, *paddle)

    # ------------------------------------------------------------------ between runs
    def apply_scene(self, scene: Scene):
        """Take the run-time changes of ``scene`` (Simulation.set_parameter): the solver's tolerance and
        iteration limit, the wave-maker's height and period, the sponges' strengths, the bodies' specs."""
        self.scene = scene
        self.pcg.max_iterations = scene.solver.max_iterations
        if self.paddle is not None:
            self.piston = paddle_motion(scene)
            self.paddle.set_motion(self.piston, scene.wavemaker)
        if self.sponges is not None:
            self.sponges.set_layers([(sp.side, sp.length, sp.strength) for sp in scene.sponges])
            self.sponges.update_rates()
        for body, spec in zip(self.bodies, scene.bodies):
            body.spec, body.mass, body.inertia = spec, spec.body_mass, spec.body_inertia

    def place_body(self, body):
        self.coupling.place(body)

    @property
    def operators(self):
        """The assembled operators as numpy functions, for tests and tools (:mod:`taichi_mps.mps.operator_access`)."""
        if getattr(self, "_operators", None) is None:
            self._operators = ModelOperators(self)
        return self._operators

    # ------------------------------------------------------------------ state (numpy copies)
    def state(self) -> dict:
        return {**self.fields.state(), "kind": self.particles.kind, "material": self._material,
                "bodies": np.array([b.state[:3] for b in self.bodies]).reshape(-1, 3)}

    def state_dict(self) -> dict:
        """What a restart needs beyond :meth:`state`: the warm start's older pressure and the last step's
        neighbour lists."""
        paddle = self.paddle.state_dict() if self.paddle is not None else {}
        sensors = self.sensors.state_dict() if self.sensors is not None else {}
        return {"pressure_previous": self.fields.pressure_previous.to_numpy(), **self.cells.state_dict(), **paddle,
                **sensors}

    def load_state_dict(self, state: dict):
        """Positions (also as the step's start), velocities, pressures and neighbour lists from a state
        (an older state without the older pressure starts the warm start from the pressure itself)."""
        f = self.fields
        f.position.from_numpy(state["position"])
        f.position_n.from_numpy(state["position"])
        f.velocity.from_numpy(state["velocity"])
        f.pressure.from_numpy(state["pressure"])
        f.pressure_previous.from_numpy(state.get("pressure_previous", state["pressure"]))
        self.cells.load_state_dict(state)
        if self.paddle is not None:
            self.paddle.load_state_dict(state)
        if self.sensors is not None:
            self.sensors.load_state_dict(state)
