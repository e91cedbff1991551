"""Linear wave-maker theory (DESIGN 3.6; REFERENCE.md section 2).

* dispersion relation ``omega^2 = g k tanh(k h)``, solved for ``k`` at any depth and period;
* Biesel transfer function of a piston, ``H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)``;
* paddle motion ``X(t) = r(t) S/2 sin(omega t)`` with a smooth ramp ``r`` over ``ramp_periods`` periods
  (``r = (1 - cos(pi t / t_ramp)) / 2``, so displacement, velocity and acceleration start from zero).
"""
from __future__ import annotations

import math


def wavenumber(period: float, depth: float, gravity: float = 9.81) -> float:
    """k from the dispersion relation, by Newton's method from Eckart's approximation (converges in
    a few iterations from shallow to deep water)."""
    if period <= 0 or depth <= 0 or gravity <= 0:
        raise ValueError("period, depth and gravity must be positive")
    omega = 2.0 * math.pi / period
    k0 = omega * omega / gravity                       # deep-water wavenumber
    k = k0 / math.sqrt(math.tanh(k0 * depth))          # Eckart (1952): within 5 % everywhere
    for _ in range(50):
        t = math.tanh(k * depth)
        f = gravity * k * t - omega * omega
        df = gravity * t + gravity * k * depth * (1.0 - t * t)
        step = f / df
        k -= step
        if abs(step) < 1e-15 * k:
            break
    return k


def biesel_ratio(kh: float) -> float:
    """Wave height over piston stroke, H/S (Biesel & Suquet 1951)."""
    if kh > 350:                                     # cosh/sinh overflow; the ratio tends to 2
        return 2.0
    return 2.0 * (math.cosh(2 * kh) - 1.0) / (math.sinh(2 * kh) + 2 * kh)


def group_velocity(period: float, depth: float, gravity: float = 9.81) -> float:
    k = wavenumber(period, depth, gravity)
    omega = 2 * math.pi / period
    kh = k * depth
    n = 0.5 * (1.0 + (2 * kh / math.sinh(2 * kh) if kh < 350 else 0.0))
    return n * omega / k


class PistonMotion:
    """Prescribed paddle displacement and velocity for a target regular wave."""

    def __init__(self, period: float, height: float, depth: float, ramp_periods: float = 2.0,
                 gravity: float = 9.81):
        self.period = period
        self.height = height
        self.omega = 2.0 * math.pi / period
        self.k = wavenumber(period, depth, gravity)
        self.kh = self.k * depth
        self.stroke = height / biesel_ratio(self.kh)
        self.ramp_time = ramp_periods * period

    def _ramp(self, t: float) -> tuple[float, float]:
        if self.ramp_time <= 0 or t >= self.ramp_time:
            return 1.0, 0.0
        if t <= 0:
            return 0.0, 0.0
        a = math.pi / self.ramp_time
        return 0.5 * (1.0 - math.cos(a * t)), 0.5 * a * math.sin(a * t)

    def displacement(self, t: float) -> float:
        r, _ = self._ramp(t)
        return r * 0.5 * self.stroke * math.sin(self.omega * t)

    def velocity(self, t: float) -> float:
        r, dr = self._ramp(t)
        a = 0.5 * self.stroke
        return dr * a * math.sin(self.omega * t) + r * a * self.omega * math.cos(self.omega * t)

    def linear_elevation(self, x: float, t: float) -> float:
        """Progressive linear wave ``(H/2) cos(k x - omega t)`` for the paddle's ``(S/2) sin(omega t)``
        (REFERENCE.md 2): the crest leaves the paddle when its forward velocity ``(S/2) omega cos(omega t)``
        peaks (in shallow water ``u = (c/h) eta``, in phase).  No ramp, no evanescent modes."""
        return 0.5 * self.height * math.cos(self.k * x - self.omega * t)
