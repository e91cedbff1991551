"""Active wave absorption at the paddle: the elevation measured ahead of it corrects its velocity each step.

The paddle's velocity at the still water level over the step from ``t_n`` to ``t_n+1`` is
(docs/method/wave-maker.md, "Active absorption")

    U_n+1 = U_t(t_n+1) - omega / (2 B cos k x) [eta_m(t_n) - P U_n + (Q / omega^2) a_n+1] - X_c(t_n) / T_d,

``U_t`` the target motion's velocity; ``eta_m`` the surface measured ``x`` ahead of the paddle's face;
``U`` and ``a = (U_n+1 - U_n) / dt`` the paddle's own velocity and acceleration; ``B``, ``P`` and ``Q`` the
transfers of :mod:`taichi_mps.theory.wavemaker` at the target's (peak) frequency, with which the paddle's own
motion radiates ``P U + Q X`` at the probe; ``X_c = X - X_t`` the correction's displacement, returned to
zero over ``T_d`` so that the paddle does not drift; and the bracket's running mean over ``T_d / 2`` is
taken from it (a mean level the still reading missed, a set-down, must not move the paddle).  The bracket is what the paddle's motion does not
explain: a wave arriving from the tank with its reflection from a held paddle, ``2 cos k x`` times the
arriving wave at the face; the paddle then moves as the water of that wave would, and radiates no
reflection.  The ``Q X`` of a motion at ``omega`` is written ``-(Q / omega^2) a``, which matches it at ``omega``
and vanishes for a slow drift (with ``Q X`` itself a drift feeds itself), and the acceleration is the
step's own, so that the law is solved for ``U_n+1`` (taken at the step before, the velocity difference's
gain of order ``Q / (omega^2 dt)`` makes the loop unstable).  In shallow water (``P = h / c``, ``Q = 0`` at
the face) the law is the classic ``U = 2 U_t - (c / h) eta_m`` once the two ``U`` agree (Schaffer &
Klopman 2000).
"""

import math

import taichi as ti

from taichi_mps.geometry.lattice import FLUID, PISTON
from taichi_mps.mps.boundaries import Paddle
from taichi_mps.setup.particles import piston_reach
from taichi_mps.theory.wavemaker import paddle_transfer, shallow_water_transfer


@ti.data_oriented
class SurfaceProbe:
    """The free surface over a band of x: the mean height of the fluid particles within a spacing of the
    band's highest, weighted by a hat of half-width ``half_width`` about its centre, plus half a spacing."""

    def __init__(self, fields, dp: float):
        self.n = fields.n
        self.kind = fields.kind
        self.position = fields.position
        self.dp = dp

    @ti.kernel
    def _top(self, x0: ti.f64, half: ti.f64) -> ti.f64:
        top = -1e30
        for i in range(self.n):
            if self.kind[i] == FLUID and ti.abs(self.position[i][0] - x0) < half:
                ti.atomic_max(top, self.position[i][1])
        return top

    @ti.kernel
    def _weighted_top_layer(self, x0: ti.f64, half: ti.f64, top: ti.f64) -> ti.types.vector(2, ti.f64):
        s = ti.Vector([0.0, 0.0])
        for i in range(self.n):
            d = ti.abs(self.position[i][0] - x0)
            if self.kind[i] == FLUID and d < half and self.position[i][1] > top - self.dp:
                w = 1.0 - d / half
                s += ti.Vector([w * self.position[i][1], w])
        return s

    def height(self, x0: float, half_width: float) -> float:
        top = self._top(x0, half_width)
        if top < -1e29:
            return math.nan
        s = self._weighted_top_layer(x0, half_width, top)
        return s[0] / s[1] + 0.5 * self.dp if s[1] > 0 else math.nan


class AbsorbingPaddle(Paddle):
    """The paddle of :class:`~taichi_mps.mps.boundaries.Paddle` moved by the module's absorbing law
    instead of its target motion alone; ``state_dict`` keeps its displacement and velocity for restarts."""

    def __init__(self, fields, motion, rest_face, front_x: float, dp: float, scene, time: float = 0.0):
        super().__init__(fields, motion, rest_face)
        self.retreat_limit = self.retreat = (piston_reach(scene) - 0.5) * dp
        w = scene.wavemaker
        self.depth = scene.water.depth
        self.gravity = scene.physics.gravity
        self.arm = self.depth - (w.hinge_height if w.type == "flap" else 0.0)
        self.front_x = front_x
        self.distance = 3.0 * dp
        self.half_width = 1.5 * dp
        self.probe = SurfaceProbe(fields, dp)
        self.set_motion(motion, w)
        #: the paddle's displacement and velocity at the still water level, and the still reading
        self.x, self.u, self.rest_reading = motion.displacement(time), motion.velocity(time), None
        #: the running mean (over ``mean_time``) of what the paddle's motion does not explain
        self.mean_unexplained = 0.0
        self.time = time

    def set_motion(self, motion, wavemaker=None):
        """The target motion and the gains at its frequency (the peak of an irregular sea; a solitary
        wave's long-wave limit)."""
        self.motion = motion
        w = wavemaker if wavemaker is not None else self.wavemaker
        self.wavemaker = w
        if w.wave == "solitary":
            self.transfer = shallow_water_transfer(self.depth, self.gravity, self.distance)
            period = 2 * math.pi * self.depth / math.sqrt(self.gravity * self.depth) * 20.0
        else:
            period = w.period
            self.transfer = paddle_transfer(2 * math.pi / period, self.depth, self.gravity,
                                            w.hinge_height if w.type == "flap" else None, self.distance)
        self.drift_time = w.absorption_drift_periods * period
        self.mean_time = 0.5 * self.drift_time
        self.start_time = motion.ramp_time

    def measured_elevation(self) -> float:
        """The surface ``distance`` ahead of the face now, above the still reading (the first one)."""
        reading = self.probe.height(self.front_x + self.x + self.distance, self.half_width)
        if self.rest_reading is None:
            self.rest_reading = reading
        return reading - self.rest_reading

    def own_elevation(self) -> float:
        """What the paddle's own motion raises at the probe: ``P U``; for a solitary wave, whose height is not
        small beside the depth, the target wave's own elevation there (Goring's ``eta = h U / (c - U)``, not
        ``h U / c``) plus ``P`` times the correction's velocity."""
        tr, m = self.transfer, self.motion
        if m.wave == "solitary":
            return (m.elevation(self.x + self.distance, self.time)
                    + tr.velocity_coefficient * (self.u - m.velocity(self.time)))
        return tr.velocity_coefficient * self.u

    def absorbing_velocity(self, gain: float, bracket: float) -> float:
        """The velocity that absorbs the arriving wave the bracket holds twice: ``gain * bracket`` (the law);
        for a solitary wave the long wave's own, ``2 (sqrt(g (h + eta)) - sqrt(g h))`` with ``eta`` half the
        bracket (the simple wave's Riemann invariant; ``(c / h) eta`` is its small-amplitude form)."""
        if self.motion.wave == "solitary":
            eta = max(0.5 * bracket / self.transfer.standing_factor, -0.9 * self.depth)
            return 2.0 * (math.sqrt(self.gravity * (self.depth + eta)) - math.sqrt(self.gravity * self.depth))
        return gain * bracket

    def velocity_for(self, t1: float, eta: float) -> float:
        """The module's law: the velocity at the still water level over the step to ``t1``."""
        tr, m = self.transfer, self.motion
        gain = 0.5 * tr.velocity_gain / tr.standing_factor
        dt = t1 - self.time
        inertia = gain * tr.displacement_coefficient / (tr.omega ** 2 * dt)   # the a_n+1 term's weight
        unexplained = eta - self.own_elevation()
        self.mean_unexplained += min(1.0, dt / self.mean_time) * (unexplained - self.mean_unexplained)
        on = min(1.0, t1 / self.start_time) if self.start_time > 0 else 1.0     # absorbing from rest, gently
        explicit = (m.velocity(t1) - on * self.absorbing_velocity(gain, unexplained - self.mean_unexplained)
                    - (self.x - m.displacement(self.time)) / self.drift_time)
        return (explicit + inertia * self.u) / (1.0 + inertia)

    def move_to(self, t1: float):
        eta = self.measured_elevation()
        if not math.isfinite(eta):
            eta = 0.0
        u = self.velocity_for(t1, eta)
        x = self.x + u * (t1 - self.time)
        if x < -self.retreat_limit:                 # the bottom ends there: the paddle stops at its stroke limit
            x, u = -self.retreat_limit, 0.0
        self.x = x
        self.u, self.time = u, t1
        if self.motion.kind == "flap":
            q = self.x / self.arm
            self.move_flap(math.atan(q), u / self.arm / (1.0 + q * q), self.motion.hinge_height)
        else:
            self.move_piston(self.x, u)

    def frame(self, t: float) -> tuple[float, float, float, float, float]:
        wall_x, top = self.rest_face
        if self.motion.kind == "flap":
            return 0.0, math.atan(self.x / self.arm), self.motion.hinge_height, wall_x, top
        return self.x, 0.0, 0.0, wall_x, top

    def state_dict(self) -> dict:
        return {"paddle_x": self.x, "paddle_u": self.u, "paddle_time": self.time,
                "paddle_mean_unexplained": self.mean_unexplained,
                "paddle_rest_reading": math.nan if self.rest_reading is None else self.rest_reading}

    def load_state_dict(self, state: dict):
        if "paddle_x" in state:                      # a checkpoint written without absorption has none
            self.x, self.u, self.time = float(state["paddle_x"]), float(state["paddle_u"]), float(state["paddle_time"])
            self.mean_unexplained = float(state["paddle_mean_unexplained"])
            r = float(state["paddle_rest_reading"])
            self.rest_reading = r if math.isfinite(r) else None


def front_of(particles) -> float:
    """The x of the paddle's front layer at rest (the face the water touches)."""
    return float(particles.position[particles.boundary == PISTON, 0].max())
