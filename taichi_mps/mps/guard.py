"""The divergence guard: a step stops with a diagnosis on a non-finite state, a Courant number above 1,
a full neighbour list, or a fluid particle through a wall.

Through a wall means past a tank wall's layer, or behind the wave-maker's wall layer where the paddle is
at that step (a piston shifted, a flap turned about its hinge). The diagnosis names the step, the time
and up to five particles.
"""
import math

import numpy as np
import taichi as ti

from taichi_mps.errors import DivergenceError
from taichi_mps.geometry.lattice import FLUID


@ti.data_oriented
class DivergenceGuard:
    """Bounds of the escape check: fluid particles left of ``left`` (the paddle's furthest retreat),
    right of ``right``, below ``bottom``, or behind the paddle's wall layer (:meth:`behind_paddle`)."""

    def __init__(self, fields, kinds: np.ndarray, dp: float, left: float, right: float, bottom: float,
                 tank_height: float, max_neighbours: int):
        self.n = fields.n
        self.serial = fields.serial
        self.fields = fields
        self.position = fields.position
        self.kind = fields.kind
        self.kinds = kinds
        self.dp = dp
        self.left, self.right, self.bottom = left, right, bottom
        self.tank_height = tank_height
        self.max_neighbours = max_neighbours

    @ti.func
    def count_escaped(self, left, right, bottom, paddle):
        """Fluid particles through a wall layer (``paddle``: the five numbers of the paddle's frame)."""
        count = 0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] == FLUID and self.escaped(self.position[i], left, right, bottom, paddle):
                count += 1
        return count

    @ti.kernel
    def _mark_escaped(self, mask: ti.types.ndarray(), left: ti.f64, right: ti.f64, bottom: ti.f64,
                      shift: ti.f64, angle: ti.f64, hinge: ti.f64, wall_x: ti.f64, top: ti.f64):
        """``mask[i]`` = 1 for the fluid particles :meth:`count_escaped` counts (for the diagnosis)."""
        paddle = ti.Vector([shift, angle, hinge, wall_x, top])
        for i in range(self.n):
            mask[i] = 0
            if self.kind[i] == FLUID and self.escaped(self.position[i], left, right, bottom, paddle):
                mask[i] = 1

    @ti.func
    def escaped(self, p, left, right, bottom, paddle):
        return p[0] < left or p[0] > right or p[1] < bottom or self.behind_paddle(p, paddle)

    @ti.func
    def behind_paddle(self, p, paddle):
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

    def check(self, step: int, time: float, dt: float, speed: float, residual: float, overflow: int,
              out_of_grid: int, escaped: int, bounds) -> float:
        """Raise :class:`DivergenceError` on a bad step (``bounds()``: the escape check's bounds now, for the
        diagnosis); returns its Courant number ``|u|max dt / dp``."""
        courant = speed * dt / self.dp
        if not math.isfinite(speed) or not math.isfinite(residual):
            raise DivergenceError(self.locate(step, time, "non-finite velocity or pressure", bounds))
        if courant > 1.0:
            raise DivergenceError(self.locate(step, time, f"Courant number {courant:.3g} > 1 (max speed "
                                              f"{speed:.3g} m/s)", bounds))
        if overflow > 0:
            raise DivergenceError(f"step {step}, t = {time:.5g} s: {overflow} neighbours beyond the list capacity "
                                  f"{self.max_neighbours}: particles are clustering")
        if escaped > 0 or out_of_grid > 0:
            raise DivergenceError(self.locate(step, time, f"{max(escaped, out_of_grid)} fluid particle(s) left "
                                              "the tank", bounds))
        return courant

    def locate(self, step: int, time: float, what: str, bounds) -> str:
        """The diagnosis: ``what``, and the first five bad, escaped or fastest fluid particles."""
        pos = self.fields.position.to_numpy()
        vel = self.fields.velocity.to_numpy()
        fl = np.flatnonzero(self.kinds == FLUID)
        speed = np.linalg.norm(vel[fl], axis=1)
        bad = ~np.isfinite(speed) | ~np.all(np.isfinite(pos[fl]), axis=1)
        mask = np.zeros(self.n, dtype=np.int32)
        self._mark_escaped(mask, *bounds())
        out = mask[fl] == 1
        if bad.any():
            idx = fl[bad][:5]
        elif out.any():
            idx = fl[out][:5]
        else:
            idx = fl[np.argsort(-np.nan_to_num(speed, nan=np.inf))[:5]]
        where = ", ".join(f"#{i} at ({pos[i, 0]:.4g}, {pos[i, 1]:.4g}) speed {np.linalg.norm(vel[i]):.3g}" for i in idx)
        hint = ""
        if out.any() and not bad.any() and np.any(pos[idx, 1] > self.tank_height):
            hint = (f" (over the top of a wall: tank.height = {self.tank_height:g} m is too low for this "
                    "splash; a taller tank keeps it in)")
        return f"step {step}, t = {time:.5g} s: {what}; particles {where}{hint}"
