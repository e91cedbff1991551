"""The fluid's load on a moving tank, from the change of the fluid's momentum over each output interval.

The mean force the tank exerts on the fluid is the change of its momentum less its weight; the moment
likewise about the reference point (trapezoid rule).  The fluid's load on the tank is minus that.
"""
from __future__ import annotations

import math

import numpy as np

from taichi_mps.geometry.lattice import FLUID
from taichi_mps.theory.sloshing import TankMotionHistory


class TankLoad:
    """The fluid's load on the moving tank, as means over each output interval (module docstring):
    ``Fx, Fy`` in the earth's axes (N/m, the fluid's weight included) and ``M`` about the reference point
    (the roll axis, or the floor's centre for a sway; N m/m, positive anticlockwise)."""

    def __init__(self, scene, particles, history: TankMotionHistory, particle_area: float):
        self.history = history
        self.fluid = particles.kind == FLUID
        self.mass = scene.physics.density * particle_area
        self.origin = np.asarray(history.origin)
        self._last = None

    def _moments(self, state: dict, t: float):
        """(P (2,), H, the weight's moment, the relative momentum (2,), the origin's velocity (2,)) in the
        earth's axes about the reference point, at ``t``."""
        h = self.history
        f, df, _ = h.motion(t)
        x = state["position"][self.fluid] - self.origin
        v = state["velocity"][self.fluid]
        m = self.mass
        if h.kind == "sway":
            v_origin = np.array([df, 0.0])
            v_in = v + v_origin
            weight = -m * h.gravity * x[:, 0].sum()                     # r x (0, -m g)
            H = m * np.sum(x[:, 0] * v_in[:, 1] - x[:, 1] * v_in[:, 0])
            P = m * v_in.sum(axis=0)
            return P, H, weight, m * v.sum(axis=0), v_origin
        c, s = math.cos(f), math.sin(f)
        v_in_tank = v + df * np.stack([-x[:, 1], x[:, 0]], axis=1)      # v + omega z x r, tank axes
        H = m * np.sum(x[:, 0] * v_in_tank[:, 1] - x[:, 1] * v_in_tank[:, 0])   # a rotation keeps r x v
        Pt = m * v_in_tank.sum(axis=0)
        P = np.array([c * Pt[0] - s * Pt[1], s * Pt[0] + c * Pt[1]])
        gx, gy = -h.gravity * s, -h.gravity * c                          # gravity in the tank's axes
        weight = m * np.sum(x[:, 0] * gy - x[:, 1] * gx)
        return P, H, weight, np.zeros(2), np.zeros(2)

    def saved(self) -> np.ndarray:
        """The previous row's moments, flat (for checkpoints; empty before the first row)."""
        if self._last is None:
            return np.zeros(0)
        t, P, H, W, Q, V = self._last
        return np.array([t, *P, H, W, *Q, *V])

    def load(self, flat: np.ndarray):
        if len(flat) == 9:
            self._last = (flat[0], flat[1:3].copy(), flat[3], flat[4], flat[5:7].copy(), flat[7:9].copy())

    def reset(self, state: dict, t: float):
        self._last = (t, *self._moments(state, t))

    def row(self, state: dict, t: float) -> dict:
        """``tank.csv``'s row at ``t``: the pose and the loads' means since the previous row (NaN at the
        first)."""
        x, theta = self.history.pose(t)
        row = {"t": t, "x": x, "theta_deg": math.degrees(theta), "Fx": math.nan, "Fy": math.nan, "M": math.nan}
        now = (t, *self._moments(state, t))
        if self._last is not None and now[0] > self._last[0]:
            t0, P0, H0, W0, Q0, V0 = self._last
            t1, P1, H1, W1, Q1, V1 = now
            span = t1 - t0
            weight_force = np.array([0.0, -self.mass * self.fluid.sum() * self.history.gravity])
            force_on_fluid = (P1 - P0) / span - weight_force
            # dH_O/dt = M_O + external weight moment - v_O x P_rel for a moving reference point O
            drift = 0.5 * (_cross(V0, Q0) + _cross(V1, Q1))
            moment_on_fluid = (H1 - H0) / span - 0.5 * (W0 + W1) + drift
            row.update(Fx=-force_on_fluid[0], Fy=-force_on_fluid[1], M=-moment_on_fluid)
        self._last = now
        return row


def _cross(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])
