"""Linear sloshing theory of a tank swayed or rolled harmonically, and the tank's prescribed motion.

Modes ``omega_n^2 = g k_n tanh(k_n h)``, ``k_n = n pi / L``; sway by the modal solution, roll through a
Stokes-Joukowski potential (docs/method/moving-tank.md).  :class:`TankMotionHistory` gives the motion and the
frame forces the solver takes (gravity turned, the translation's inertia, Euler and centrifugal).
"""
from __future__ import annotations

import math
from typing import Optional

import numpy as np


def reference_point(scene) -> tuple[float, float]:
    """The point a moving tank turns about and its loads' moments are taken about, in the tank's
    coordinates: a roll's ``axis`` (default the floor's centre), a sway's floor centre."""
    m = scene.tank.motion
    if m.type == "roll" and m.axis is not None:
        return tuple(m.axis)
    return 0.5 * scene.tank.length, 0.0


class TankMotionHistory:
    """``tank.motion`` as functions of time: ``f(t) = r(t) A sin(omega t)`` with the half-cosine ramp
    ``r = (1 - cos(pi t / t_ramp)) / 2`` over ``ramp_periods`` periods (the wave-maker's), and its two
    derivatives in closed form.  ``A`` is metres for a sway and radians for a roll.  With ``cycles`` the
    motion stops at ``t_stop = cycles T``: ``r`` is then the ramp up times the same ramp run backwards from
    ``t_stop``, and zero after it."""

    def __init__(self, scene):
        m = scene.tank.motion
        self.kind = m.type
        self.period = m.period
        self.omega = 2.0 * math.pi / m.period
        self.amplitude = m.amplitude if m.type == "sway" else math.radians(m.amplitude)
        self.ramp_time = m.ramp_periods * m.period
        self.gravity = scene.physics.gravity
        #: when the motion stops (inf: never)
        self.stop_time = m.cycles * m.period if m.cycles is not None else math.inf
        self.origin = reference_point(scene)

    def _ramp_up(self, t: float) -> tuple[float, float, float]:
        if self.ramp_time <= 0 or t >= self.ramp_time:
            return 1.0, 0.0, 0.0
        if t <= 0:
            return 0.0, 0.0, 0.0
        a = math.pi / self.ramp_time
        return 0.5 * (1 - math.cos(a * t)), 0.5 * a * math.sin(a * t), 0.5 * a * a * math.cos(a * t)

    def _ramp(self, t: float) -> tuple[float, float, float]:
        if t >= self.stop_time:
            return 0.0, 0.0, 0.0
        u, du, ddu = self._ramp_up(t)
        if not math.isfinite(self.stop_time):
            return u, du, ddu
        d, dd, ddd = self._ramp_up(self.stop_time - t)         # the ramp backwards: d' = -u'(t_stop - t)
        dd = -dd
        return u * d, du * d + u * dd, ddu * d + 2 * du * dd + u * ddd

    def motion(self, t: float) -> tuple[float, float, float]:
        """(f, f', f''): the sway's x or the roll's theta (m or rad) and its two time derivatives."""
        r, dr, ddr = self._ramp(t)
        w, A = self.omega, self.amplitude
        s, c = math.sin(w * t), math.cos(w * t)
        return r * A * s, A * (dr * s + r * w * c), A * (ddr * s + 2 * dr * w * c - r * w * w * s)

    def pose(self, t: float) -> tuple[float, float]:
        """(x in m, theta in rad) of the tank at ``t``."""
        f = self.motion(t)[0]
        return (f, 0.0) if self.kind == "sway" else (0.0, f)

    def frame(self, t: float) -> tuple[float, float, float, float]:
        """(g_x, g_y, omega, alpha): gravity less the translation's acceleration, in the tank's axes,
        and the tank's angular velocity and acceleration (the solver's frame terms, module docstring)."""
        f, df, ddf = self.motion(t)
        if self.kind == "sway":
            return -ddf, -self.gravity, 0.0, 0.0
        return -self.gravity * math.sin(f), -self.gravity * math.cos(f), df, ddf


# ---------------------------------------------------------------------------------------------- theory
def natural_frequencies(length: float, depth: float, modes: int = 5, gravity: float = 9.81) -> np.ndarray:
    """Linear sloshing's natural angular frequencies of a rectangular tank, ``omega_n^2 = g k_n
    tanh(k_n h)`` with ``k_n = n pi / L``, for n = 1 .. ``modes`` (Faltinsen and Timokha 2009, eq. 4.9)."""
    k = np.arange(1, modes + 1) * math.pi / length
    return np.sqrt(gravity * k * np.tanh(k * depth))


def sway_response(length: float, depth: float, amplitude: float, period: float, gravity: float = 9.81,
                  density: float = 1000.0, modes: int = 2000, at: Optional[float] = None) -> dict:
    """Steady linear response of a rectangular tank swayed as ``x = A sin(omega t)``: the elevation at
    the right wall ``eta = E sin(omega t)`` and the fluid's horizontal force on the tank ``F = Q sin(omega
    t)``, from the modal solution (the odd modes, which the sway excites; Faltinsen and Timokha 2009,
    ch. 5):

        E = (4 A omega^2 L / (g pi^2)) sum_odd omega_n^2 / (n^2 (omega_n^2 - omega^2))
        Q = A omega^2 [rho L h + rho omega^2 L / (2 g) sum_odd a_n^2 omega_n^2 / (omega_n^2 - omega^2)],
            a_n = -4 L / (n pi)^2

    (the tank's acceleration ``x''`` felt as a body force, the free surface's ``phi_t + g eta + x'' x = 0``;
    the force from the fluid's momentum ``rho L h x' + rho d/dt int x eta dx``).  E and Q are signed:
    both positive below the first resonance.  With ``at`` (metres from the left wall) E is the elevation
    there, ``(A omega^2 / g) [s - L/2 + sum_odd a_n omega^2 cos(k_n s) / (omega_n^2 - omega^2)]``.  Returns E,
    Q, and the first natural period."""
    w = 2.0 * math.pi / period
    n = np.arange(1, 2 * modes, 2, dtype=float)
    wn = np.sqrt(gravity * n * math.pi / length * np.tanh(n * math.pi / length * depth))
    # omega_n^2 / (omega_n^2 - omega^2) = 1 + omega^2 / (omega_n^2 - omega^2): the sums of the 1s in closed
    # form (sum_odd 1/n^2 = pi^2/8, sum_odd a_n^2 = L^2/6), the rest converging as n^-3 and n^-5
    dynamic = w ** 2 / (wn ** 2 - w ** 2)
    E = 4.0 * amplitude * w ** 2 * length / (gravity * math.pi ** 2) * (math.pi ** 2 / 8 + np.sum(dynamic / n ** 2))
    a_n = -4.0 * length / (n * math.pi) ** 2
    if at is not None:
        E = amplitude * w ** 2 / gravity * (at - 0.5 * length + np.sum(a_n * dynamic * np.cos(n * math.pi * at / length)))
    Q = amplitude * w ** 2 * density * (length * depth + w ** 2 * length / (2 * gravity)
                                        * (length ** 2 / 6 + np.sum(a_n ** 2 * dynamic)))
    return {"wall_elevation": float(E), "force": float(Q), "first_period": float(2 * math.pi / wn[0])}


def quasi_static_roll_moment(length: float, depth: float, axis_height: float, theta: float,
                             gravity: float = 9.81, density: float = 1000.0) -> float:
    """The moment of the fluid on a rectangular tank turned slowly to ``theta`` (rad, small) about an
    axis ``axis_height`` above its floor, its surface level: ``rho g theta (L h (h/2 - a) + L^3/12)``
    (the weight's arm from the tank's centroid above the axis, and the free surface's ``i/V = L^2/(12 h)``
    shift of the centroid to the low side).  Anticlockwise positive: it heels the tank further."""
    return density * gravity * theta * (length * depth * (0.5 * depth - axis_height) + length ** 3 / 12.0)


def roll_response(length: float, depth: float, axis_height: float, amplitude: float, period: float,
                  gravity: float = 9.81, density: float = 1000.0, modes: int = 2000,
                  at: Optional[float] = None, axis_x: Optional[float] = None) -> dict:
    """Steady linear response of a rectangular tank rolled as ``theta = A sin(omega t)`` (rad) about an
    axis ``axis_height`` above the floor and ``axis_x`` from the left wall (default the centreline): the
    fluid's moment on the tank about the axis ``M = Q sin(omega t)`` (its first harmonic; an axis off the
    centreline adds the weight's constant moment ``-rho g L h (L/2 - x_O)``) and the elevation in the tank's
    axes ``E sin(omega t)`` at ``at`` metres from the left wall (default the right wall).

    The earth-frame potential ``phi = theta' Psi + sum_n c_n(t) cos(k_n s) cosh(k_n z) / cosh(k_n h)``
    (``s`` from the left wall, ``z`` from the floor; odd n), where ``Psi`` (a Stokes-Joukowski potential)
    meets the walls' normal velocity ``(z x r).n`` and is zero on the still surface: ``Psi = -(s - L/2)(z -
    z_O) + G``, ``G`` the cosine series that corrects the floor's condition.  The free surface gives
    ``c_n'' + omega_n^2 c_n = -g d_n theta'`` with ``d_n`` the coefficients of ``Psi_z`` on the surface, and
    Green's identity on the walls' pressure gives

        Q = A [rho g (L h (h/2 - z_O) + L^3/12) + rho omega^2 J + rho g omega^2 (L/2) sum d_n^2 / (omega_n^2 - omega^2)]
        E = -A [omega^2 sum d_n cos(k_n s) / (omega_n^2 - omega^2) + s - L/2]

    with ``J = int |grad Psi|^2`` over the water (the frozen surface's inertia).  Its static limit is
    :func:`quasi_static_roll_moment`.  An axis ``delta = L/2 - x_O`` off the centreline moves the water up
    and down with the tank as well: ``Psi`` gains ``delta (z - h)`` (a uniform vertical flow, zero on the
    surface), which adds ``delta^2 L h`` to J (the water's mass times delta^2) and a uniform rise of the
    surface with the tank, so E is unchanged and the static moment too (the uniform pressure of that rise
    takes back the floor's ``rho g theta L delta^2``).  Returns Q, E, J, the static moment and the first
    natural period."""
    w = 2.0 * math.pi / period
    h, zO, L = depth, axis_height, length
    n = np.arange(1, 2 * modes, 2, dtype=float)
    k = n * math.pi / L
    wn2 = gravity * k * np.tanh(k * h)
    b = -4.0 * L / (n * math.pi) ** 2                      # s - L/2 = sum_odd b_n cos(k_n s)
    B = 2.0 * b / k
    with np.errstate(over="ignore"):
        sech = 1.0 / np.cosh(np.minimum(k * h, 700.0))
    d = b * (-1.0 + k * (h - zO) * np.tanh(k * h) + 2.0 * sech)
    # J = the walls' integral of Psi Psi_n (Psi = 0 on the surface): both side walls alike, and the floor
    xg, wg = np.polynomial.legendre.leggauss(400)
    z = 0.5 * h * (xg + 1.0)
    wz = 0.5 * h * wg
    kz = np.outer(z, k)
    ratio_c = np.exp(-k * h + kz) * (1 + np.exp(-2 * kz)) / (1 + np.exp(-2 * k * h))      # cosh(kz)/cosh(kh)
    ratio_s = np.exp(-kz) * (1 - np.exp(-2 * (k * h - kz))) / (1 + np.exp(-2 * k * h))     # sinh(k(h-z))/cosh(kh)
    psi_left = 0.5 * L * (z - zO) + (ratio_c * (b * (h - zO)) - ratio_s * B).sum(axis=1)
    side = np.sum(wz * psi_left * (z - zO))
    sg = 0.5 * L * (xg + 1.0)
    ws = 0.5 * L * wg
    floor_c = 2.0 * np.exp(-k * h) / (1 + np.exp(-2 * k * h))                           # 1/cosh(kh)
    floor_s = np.tanh(k * h)                                                               # sinh(kh)/cosh(kh)
    psi_floor = -(sg - 0.5 * L) * (0.0 - zO) + (np.cos(np.outer(sg, k)) * (b * (h - zO) * floor_c - B * floor_s)).sum(axis=1)
    floor = np.sum(ws * psi_floor * -(sg - 0.5 * L))
    delta = 0.0 if axis_x is None else 0.5 * L - axis_x
    J = 2.0 * side + floor + delta ** 2 * L * h
    static = density * gravity * (L * h * (0.5 * h - zO) + L ** 3 / 12.0)
    Q = amplitude * (static + density * w ** 2 * J + density * gravity * w ** 2 * 0.5 * L * np.sum(d ** 2 / (wn2 - w ** 2)))
    s_at = L if at is None else at
    E = -amplitude * (w ** 2 * np.sum(d * np.cos(k * s_at) / (wn2 - w ** 2)) + s_at - 0.5 * L)
    return {"moment": float(Q), "wall_elevation": float(E), "inertia": float(density * J),
            "static_moment": float(amplitude * static), "first_period": float(2 * math.pi / math.sqrt(wn2[0]))}
