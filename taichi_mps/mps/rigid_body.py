"""Rigid bodies: box and circle geometry in particles, the rigid-body equations of eq. 20 and their coupling.

Choices (docs/method/bodies.md), stated here and tested in ``tests/validation/test_bodies.py``:

* **Geometry.**  A box is a lattice of spacing ``dp`` aligned with its own outline: particle centres at
  ``(i + 1/2) dp`` from the corner, the outer ring ``WALL`` (PPE unknowns like the tank's wall layer),
  everything inside ``DUMMY`` (pressure extrapolated from the nearest ring particle).  The outline is
  represented exactly: each ring particle owns one face segment of length ``dp`` (two at a corner), so the
  segments add up to the perimeter.  Fluid lattice sites closer than ``dp/4`` to the outline, or inside
  it, are removed (``scene.BODY_CLEARANCE``).  On the hexagonal lattice (``discretisation.lattice``) a
  box is instead the lattice's own sites inside its outline and only the sites inside are removed
  (:func:`hexagonal_box_particles`).  A circular cylinder is concentric rings on either lattice, each
  ring particle owning an arc of the circumference (:func:`circle_particles`).
* **Fluid force: the pressure on the outline.**  ``F = -sum_faces P_face n dp`` and its moment about G.
  The pairwise reaction of the default gradient (``P_j - P_hat_i``) cannot serve: it carries pressure
  *differences* only, so the buoyancy it gives is of order ``rho g dp`` per wetted particle instead of
  ``rho g d`` (measured in ``tests/validation/test_bodies.py``).  ``P_face`` is the ring particle's pressure carried
  to the face point (``dp/2`` outwards) with the normal gradient ``-rho (g n_y + a_n)`` the fluid has at
  a wall whose point accelerates by ``a_n`` along ``n``, plus the half-spacing offset of the discrete free
  surface: MPS sets ``P = 0`` on the centres of the top particles, ``dp/2`` below the water's true
  surface, so every pressure in the water is ``rho g dp/2`` short of the physical one.  Together:
  ``P_face = P_j + rho (dp/2) (g (1 - n_y) - a_n)`` on a wetted face (``P_j > 0`` or a fluid particle
  within 1.1 dp), 0 on a dry one.  Momentum is therefore not exchanged pair by pair: the fluid feels the body
  through the ring and dummy pressures in its own gradient, the body feels the integrated face pressure.
  The viscous force is the exact pairwise reaction of the fluid's viscous term.
* **Coupling: staggered with an added-mass stabiliser.**  The body is known at step ``n`` while the fluid
  step runs; the fluid load then integrates it (symplectic Euler).  A staggered scheme is unstable when
  the added mass ``m_a`` exceeds the body's mass, because the load reacts to the body's previous
  acceleration, ``F ~ -m_a a^n``.  Each free degree of freedom is therefore advanced with
  ``(M + m~) a^{n+1} = Q^{n+1} + m~ a^n``: identical at steady state, with amplification
  ``(m~ - m_a) / (M + m~)`` instead of ``-m_a / M``, so any estimate ``m~`` above ``(m_a - M)/2`` is stable.
  The default estimates are the flat-plate values of a box of half-width ``b`` and draft ``d`` at a free
  surface (heave ``rho pi b^2 / 2``, surge ``rho pi d^2 / 2``, roll ``rho pi b^4 / 16``); ``added_mass:
  [0, 0, 0]`` gives the plain staggered scheme.  (We chose this over the passively-moving-solid model and
  over sub-iterations: it costs nothing per step and needs no second pressure solve.)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from taichi_mps.errors import DivergenceError
from taichi_mps.expectations.hydrostatics import DOFS, default_added_mass
from taichi_mps.scene.schema import Body, Scene
from taichi_mps.theory.catenary import MOORING_STEP_LIMIT, fairlead_tension, is_taut, mooring_step_number


@dataclass
class RigidBody:
    """State and equations of motion (eq. 20) of one body; ``x``, ``y`` is G, ``theta`` the roll (rad)."""
    spec: Body
    index: int
    start: int                     # its particles: start <= i < end
    end: int
    mass: float
    inertia: float
    gravity: float
    added_mass: tuple[float, float, float]
    state: np.ndarray = field(default_factory=lambda: np.zeros(6))      # x, y, theta, u, v, omega
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(3))
    load: np.ndarray = field(default_factory=lambda: np.zeros(3))        # Fx, Fy, M_B (fluid only)
    #: the load integrated over the steps since the last row (N s, N m s) and their duration (s)
    load_impulse: np.ndarray = field(default_factory=lambda: np.zeros(3))
    load_time: float = 0.0
    rest: np.ndarray = field(default_factory=lambda: np.zeros(3))        # x, y, theta at t = 0
    #: each mooring line's fairlead relative to G in the upright body frame, and its unstretched length
    fairlead_offsets: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    mooring_rest_lengths: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: the moorings' load on the body (Fx, Fy, moment about G) in the last step, taken at its start
    mooring_load: np.ndarray = field(default_factory=lambda: np.zeros(3))
    #: per mooring line, a catenary whose taut stiffness EA / L the scene's step cannot carry
    taut_too_stiff: list = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.spec.name

    def is_free(self, dof: int) -> bool:
        return DOFS[dof] in self.spec.free

    def prescribed(self, dof: int, t: float) -> Optional[tuple[float, float]]:
        """(displacement, velocity) of a prescribed dof at ``t`` (rad and rad/s for roll), else None."""
        m = self.spec.motion
        if m is None or m.dof != DOFS[dof]:
            return None
        amp = math.radians(m.amplitude) if dof == 2 else m.amplitude
        w = 2 * math.pi / m.period
        ramp_t = m.ramp_periods * m.period
        if ramp_t > 0 and t < ramp_t:
            r = 0.5 * (1 - math.cos(math.pi * t / ramp_t))
            dr = 0.5 * math.pi / ramp_t * math.sin(math.pi * t / ramp_t)
        else:
            r, dr = 1.0, 0.0
        return amp * r * math.sin(w * t), amp * (dr * math.sin(w * t) + r * w * math.cos(w * t))

    def mooring_lines(self, state: Optional[np.ndarray] = None) -> list[dict]:
        """Each mooring line in ``state`` (default the body's own): its fairlead, length, tension and
        the force it puts on the body.  A line is a linear spring between the anchor and the fairlead
        (which turns with the body about G): ``T = k (l - l0) + c dl/dt`` while stretched and not
        negative (a line cannot push; ``compression: true``, a spring, may), none when slack; the force
        on the body is ``T`` along the line towards the anchor."""
        x, y, th, u, v, om = self.state if state is None else state
        c, s = math.cos(th), math.sin(th)
        out = []
        for line, (ox, oy), rest in zip(self.spec.moorings, self.fairlead_offsets, self.mooring_rest_lengths):
            rx, ry = c * ox - s * oy, s * ox + c * oy              # fairlead - G in the tank's frame
            px, py = x + rx, y + ry
            dx, dy = px - line.anchor[0], py - line.anchor[1]
            length = math.hypot(dx, dy)
            if line.type == "catenary":
                fx, fy, tension = self._catenary_force(
                    line, dx, dy, bool(self.taut_too_stiff) and self.taut_too_stiff[len(out)])
            else:
                ex, ey = (dx / length, dy / length) if length > 0 else (0.0, 0.0)
                rate = (u - om * ry) * ex + (v + om * rx) * ey     # dl/dt: the fairlead's speed along the line
                tension = line.stiffness * (length - rest) + line.damping * rate
                if not line.compression and (length <= rest or tension < 0.0):
                    tension = 0.0
                fx, fy = -tension * ex, -tension * ey
            out.append({"fairlead": (px, py), "length": length, "tension": tension, "force": (fx, fy),
                        "moment": rx * fy - ry * fx})
        return out

    def _catenary_force(self, line, dx: float, dy: float, taut_too_stiff: bool) -> tuple[float, float, float]:
        """(Fx, Fy, tension) of a catenary line on the body, its fairlead ``(dx, dy)`` from the anchor:
        ``(-H sign(dx), -V)`` and ``sqrt(H^2 + V^2)`` (:func:`taichi_mps.catenary.fairlead_tension`,
        solved from Peyrot and Goulois's start every time, so that a resumed run repeats the whole one
        to the bit).  A line pulled taut whose ``EA / L`` the explicit update cannot carry at the scene's
        step (``taut_too_stiff``) stops the run with that diagnosis."""

        if taut_too_stiff and is_taut(dx, dy, line.length):
            raise DivergenceError(
                f"body {self.name!r}: the catenary from ({line.anchor[0]:g}, {line.anchor[1]:g}) was pulled taut "
                f"(chord {math.hypot(dx, dy):.4g} m, length {line.length:g} m); taut, its stiffness EA / L = "
                f"{line.taut_stiffness:.4g} N/m is too stiff for the explicit update at this time step on a body of "
                f"{self.mass:.4g} kg/m: a smaller time.dt, a softer axial_stiffness or a longer line")
        try:
            H, V = fairlead_tension(dx, dy, line.length, line.weight, line.axial_stiffness, line.seabed)
        except ArithmeticError as e:
            raise DivergenceError(f"body {self.name!r}: the mooring line from ({line.anchor[0]:g}, "
                                  f"{line.anchor[1]:g}): {e}") from None
        return (-H if dx >= 0.0 else H), -V, math.hypot(H, V)

    def mooring_force(self, state: Optional[np.ndarray] = None) -> np.ndarray:
        """The moorings' (Fx, Fy, moment about G) on the body in ``state`` (default now)."""
        total = np.zeros(3)
        for line in self.mooring_lines(state):
            total += (line["force"][0], line["force"][1], line["moment"])
        return total

    def advance(self, load: np.ndarray, t1: float, dt: float):
        """One step to ``t1`` under the fluid load (Fx, Fy, M about G) of this step and the moorings'
        load at the step's start (explicit: ``check`` keeps ``dt sqrt(k / m)`` small)."""
        self.load = np.asarray(load, dtype=float)
        self.load_impulse += dt * self.load
        self.load_time += dt
        inertia = (self.mass, self.mass, self.inertia)
        self.mooring_load = self.mooring_force() if self.spec.moorings else np.zeros(3)
        q = (self.load[0] + self.mooring_load[0], self.load[1] - self.mass * self.gravity + self.mooring_load[1],
             self.load[2] + self.mooring_load[2])
        for dof in range(3):
            p = self.prescribed(dof, t1)
            if p is not None:
                disp, vel = p
                self.acceleration[dof] = (vel - self.state[3 + dof]) / dt
                self.state[dof] = self.rest[dof] + disp
                self.state[3 + dof] = vel
            elif self.is_free(dof):
                m_tilde = self.added_mass[dof]
                a = (q[dof] + m_tilde * self.acceleration[dof]) / (inertia[dof] + m_tilde)
                self.acceleration[dof] = a
                self.state[3 + dof] += dt * a
                self.state[dof] += dt * self.state[3 + dof]
            else:
                self.acceleration[dof] = 0.0
                self.state[3 + dof] = 0.0

    def interval_load(self) -> np.ndarray:
        """The fluid load averaged over the steps since the last call (weighted by their durations), or
        the last step's where none was taken; the average restarts.

        ``bodies.csv`` writes this mean over each output interval, not the last step's load: a load that
        swings from step to step (the pressure's period-2 mode under a body, docs/journal/floating-bodies.md)
        would otherwise be sampled in one phase whenever the interval holds an even number of steps.
        The mean over ``(t_prev, t]`` is centred half an interval before the row's ``t``;
        :func:`roll_analysis.loads_at_row_times` puts it back at the row times."""
        if self.load_time > 0.0:
            mean = self.load_impulse / self.load_time
        else:
            mean = self.load.copy()
        self.load_impulse[:] = 0.0
        self.load_time = 0.0
        return mean

    def row(self, t: float) -> dict:
        """One ``bodies.csv`` row: the state at ``t`` and the fluid load over the interval ending at ``t``."""
        x, y, th, u, v, om = (float(q) for q in self.state)
        fx, fy, mb = (float(q) for q in self.interval_load())
        return {"t": t, "body": self.name, "x": x, "y": y, "theta_deg": math.degrees(th), "u": u, "v": v,
                "omega": om, "Fx": fx, "Fy": fy, "M_B": mb}

    def mooring_rows(self, t: float) -> list[dict]:
        """The ``moorings.csv`` rows at ``t``: each line's tension, length and force on the body."""
        return [{"t": t, "body": self.name, "line": j, "tension": line["tension"], "length": line["length"],
                 "Fx": line["force"][0], "Fy": line["force"][1], "M": line["moment"]}
                for j, line in enumerate(self.mooring_lines())]


def _central_difference(body: RigidBody, value, k: int, step: float) -> np.ndarray:
    """d value(state) / d state[k] at the body's present state, by central differences."""
    plus, minus = body.state.copy(), body.state.copy()
    plus[k] += step
    minus[k] -= step
    return (np.asarray(value(plus)) - np.asarray(value(minus))) / (2 * step)


def mooring_matrices(body: RigidBody, step: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """The moorings' linearised stiffness ``K`` and damping ``B`` (3 x 3 in surge, heave, roll about G)
    about the body's present state: ``F = F0 - K dq - B dq'`` for small changes of the pose and its
    rate, by central differences of :meth:`RigidBody.mooring_lines` (a pretension's geometric stiffness
    included).  A slack line adds nothing."""
    K = np.zeros((3, 3))
    B = np.zeros((3, 3))
    for j in range(3):
        for matrix, k in ((K, j), (B, 3 + j)):
            matrix[:, j] = -_central_difference(body, body.mooring_force, k, step)
    return K, B


def tension_gradients(body: RigidBody, step: float = 1e-6) -> np.ndarray:
    """d(tension of each line)/d(surge, heave, roll) at the body's present state (lines x 3), by central
    differences: for a catenary, whose tension is smooth in the pose (a spring's has a kink at its rest
    length)."""
    def tensions(state):
        return [line["tension"] for line in body.mooring_lines(state)]

    return np.column_stack([_central_difference(body, tensions, k, step) for k in range(3)])


def start_body(spec: Body, scene: Scene) -> RigidBody:
    """The :class:`RigidBody` of one of a scene's bodies in its start pose (no particles)."""
    [body] = make_bodies(scene.model_copy(update={"bodies": [spec]}), [(0, 0)])
    return body


def spec_mooring_matrices(spec: Body, scene: Scene) -> Optional[tuple[np.ndarray, np.ndarray]]:
    """:func:`mooring_matrices` of a scene's body in its start pose, or None where it has no moorings."""
    return mooring_matrices(start_body(spec, scene)) if spec.moorings else None


def make_bodies(scene: Scene, ranges: list[tuple[int, int]]) -> list[RigidBody]:
    out = []
    for k, (spec, (start, end)) in enumerate(zip(scene.bodies, ranges)):
        gx, gy = spec.gravity_centre
        th = math.radians(spec.initial_roll_deg)
        added = spec.added_mass if spec.added_mass is not None else default_added_mass(spec, scene)
        body = RigidBody(spec=spec, index=k, start=start, end=end, mass=spec.body_mass, inertia=spec.body_inertia,
                         gravity=scene.physics.gravity, added_mass=tuple(float(a) for a in added))
        body.state[:] = (gx, gy, th, 0.0, 0.0, 0.0)
        body.rest[:] = (gx, gy, th)
        p = [body.prescribed(d, 0.0) for d in range(3)]
        for d in range(3):
            if p[d] is not None:
                body.state[d] += p[d][0]
                body.state[3 + d] = p[d][1]
        if spec.moorings:
            body.taut_too_stiff = [m.taut_stiffness is not None and mooring_step_number(
                scene.time.dt, m.taut_stiffness, spec.body_mass) > MOORING_STEP_LIMIT for m in spec.moorings]
            body.fairlead_offsets = np.array([(m.fairlead[0] - gx, m.fairlead[1] - gy) for m in spec.moorings])
            body.mooring_rest_lengths = np.zeros(len(spec.moorings))
            lengths = [line["length"] for line in body.mooring_lines()]      # at the start pose
            body.mooring_rest_lengths = np.array([m.unstretched if m.type == "catenary" or m.rest_length is not None
                                                  else l for m, l in zip(spec.moorings, lengths)])
        out.append(body)
    return out
