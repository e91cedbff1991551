"""Boundary passes the step runs when the scene has them: the paddle, the sponge layers, and the body
force of the frame the fluid is solved in (gravity, or a moving tank's frame forces).

Each is a small component built once from the scene's numbers; the model holds ``None`` (or
:class:`Gravity`) where the scene has no such boundary, and its kernels leave the pass out.
"""
import math

import numpy as np
import taichi as ti

from taichi_mps.geometry.lattice import FLUID, PISTON


@ti.data_oriented
class Paddle:
    """The wave-maker's particles moved to their prescribed place and velocity at ``t + dt`` (step 1 of
    docs/method/mps-step.md): a piston translated by ``X(t)``, a flap turned about its hinge by
    ``atan(X / (h - l))`` (``motion``: :func:`taichi_mps.theory.waves.paddle_motion`)."""

    def __init__(self, fields, motion, rest_face: tuple[float, float] | None):
        self.n = fields.n
        self.serial = fields.serial
        self.position = fields.position
        self.velocity = fields.velocity
        self.rest_position = fields.rest_position
        self.boundary = fields.boundary
        self.motion = motion
        #: (x of the most recessed paddle wall particle at rest, the paddle's top), for the escape check
        self.rest_face = rest_face
        #: the paddle's furthest retreat behind its rest position, m (the escape check's left bound; a plain
        #: attribute: a subclass's property of this name read as this class's through ``ti.data_oriented``)
        self.retreat = motion.retreat

    def set_motion(self, motion, wavemaker=None):
        """A new target motion (a changed wave height or period between runs)."""
        self.motion = motion

    def state_dict(self) -> dict:
        """What a restart needs: nothing, the motion is a function of time."""
        return {}

    def load_state_dict(self, state: dict):
        pass

    def move_to(self, t: float):
        m = self.motion
        if m.kind == "flap":
            self.move_flap(m.angle(t), m.angular_velocity(t), m.hinge_height)
        else:
            self.move_piston(m.displacement(t), m.velocity(t))

    @ti.kernel
    def move_piston(self, displacement: ti.f64, speed: ti.f64):
        """Piston particles at rest position + X(t), velocity X'(t)."""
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

    def frame(self, t: float) -> tuple[float, float, float, float, float]:
        """(shift, angle, hinge height, rest x of the wall layer, top) at ``t``, for the escape check."""
        wall_x, top = self.rest_face
        if self.motion.kind == "flap":
            return 0.0, self.motion.angle(t), self.motion.hinge_height, wall_x, top
        return self.motion.displacement(t), 0.0, 0.0, wall_x, top


@ti.data_oriented
class Sponges:
    """Eq. 21's damping rate ``phi(x)`` at each fluid particle: the sum over the layers (in the scene's
    order) of ``strength * depth / length`` inside each, ``depth`` the distance in from the layer's inner
    edge; zero elsewhere and on boundary particles. The strengths may change between runs
    (:meth:`set_layers`); the explicit stage applies the rate (:mod:`taichi_mps.mps.explicit`)."""

    def __init__(self, fields, tank_length: float, layers: list[tuple[str, float, float]]):
        self.n = fields.n
        self.serial = fields.serial
        self.kind = fields.kind
        self.position = fields.position
        self.sponge_rate = fields.sponge_rate
        self.tank_length = tank_length
        self.count = len(layers)
        #: (side: 0 left / 1 right, length, strength) of each layer, as the kernel reads them
        self.layer = ti.Vector.field(3, ti.f64, max(1, self.count))
        self.set_layers(layers)

    def set_layers(self, layers: list[tuple[str, float, float]]):
        self.layers = list(layers)
        self.active = any(strength > 0 for _, _, strength in self.layers)
        table = np.zeros((max(1, len(self.layers)), 3))
        for k, (side, length, strength) in enumerate(self.layers):
            table[k] = (0.0 if side == "left" else 1.0, length, strength)
        self.layer.from_numpy(table)

    @ti.func
    def compute_rates(self):
        tank_length = self.tank_length
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            rate = 0.0
            if self.kind[i] == FLUID:
                x = self.position[i][0]
                for k in ti.static(range(self.count)):
                    side, length, strength = self.layer[k][0], self.layer[k][1], self.layer[k][2]
                    depth_in = length - x
                    if side != 0.0:
                        depth_in = x - (tank_length - length)
                    if strength > 0.0 and depth_in > 0.0:
                        rate += strength * ti.min(depth_in, length) / length
            self.sponge_rate[i] = rate

    @ti.kernel
    def update_rates(self):
        """:meth:`compute_rates` at the current positions, in a launch of its own."""
        self.compute_rates()


@ti.data_oriented
class Gravity:
    """The body force of a tank at rest: ``(0, -g)`` per unit mass, everywhere."""

    moving = False

    def __init__(self, gravity: float):
        self.gravity_y = -gravity

    def terms(self, t: float) -> tuple[float, float, float, float]:
        return 0.0, self.gravity_y, 0.0, 0.0

    @ti.func
    def at(self, x):
        return ti.Vector([0.0, self.gravity_y])


@ti.data_oriented
class MovingTankFrame:
    """A moving tank's frame (docs/method/moving-tank.md): at ``x`` from the origin ``O`` the body force per
    unit mass less Coriolis, ``f = R(-theta) (g - a_O) + alpha (r_y, -r_x) + omega^2 r``, and Coriolis
    ``2 omega (v_y, -v_x)``. ``frame`` holds the step's ``(g_x, g_y, omega, alpha)`` at its start time
    (:class:`taichi_mps.theory.sloshing.TankMotionHistory`)."""

    moving = True

    def __init__(self, history):
        self.history = history
        self.origin = history.origin
        self.frame = ti.field(ti.f64, 4)
        self.frame.from_numpy(np.array(history.frame(0.0)))

    def terms(self, t: float) -> tuple[float, float, float, float]:
        return self.history.frame(t)

    @ti.func
    def set_terms(self, gx, gy, omega, alpha):
        self.frame[0] = gx
        self.frame[1] = gy
        self.frame[2] = omega
        self.frame[3] = alpha

    @ti.func
    def at(self, x):
        r = x - ti.Vector([self.origin[0], self.origin[1]])
        omega, alpha = self.frame[2], self.frame[3]
        return ti.Vector([self.frame[0] + alpha * r[1] + omega * omega * r[0],
                          self.frame[1] - alpha * r[0] + omega * omega * r[1]])

    @ti.func
    def coriolis(self, v):
        return 2.0 * self.frame[2] * ti.Vector([v[1], -v[0]])


def no_paddle_frame() -> tuple[float, float, float, float, float]:
    """The escape check's paddle frame without a wave-maker: its wall layer at -inf."""
    return 0.0, 0.0, 0.0, -math.inf, -math.inf
