"""Linear wave-maker theory (DESIGN 3.6; REFERENCE.md section 2).

* dispersion relation ``omega^2 = g k tanh(k h)``, solved for ``k`` at any depth and period;
* Biesel transfer function of a piston, ``H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)``, and of a flap
  hinged ``l`` above the bottom, ``H/S = 4 sinh(kh) [k(h - l) sinh kh - cosh kh + cosh kl] /
  [k (h - l) (sinh 2kh + 2kh)]`` with ``S`` the stroke at the still water level (both from the general
  ``H/S = 4 k sinh(kh) int_0^h s(z) cosh(kz) dz / (sinh 2kh + 2kh)`` for a stroke profile ``S s(z)``;
  Dean & Dalrymple 1991, section 6.2);
* paddle motion ``X(t) = r(t) S/2 sin(omega t)`` at the still water level with a smooth ramp ``r`` over
  ``ramp_periods`` periods (``r = (1 - cos(pi t / t_ramp)) / 2``, so displacement, velocity and
  acceleration start from zero); a flap turns about its hinge by ``atan(X / (h - l))``.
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


def flap_ratio(k: float, depth: float, hinge_height: float = 0.0) -> float:
    """Wave height over the stroke at the still water level, H/S, of a flap hinged ``hinge_height`` above
    the bottom (0: a bottom-hinged flap; it tends to the piston's 2 in deep water and to kh/2 in shallow)."""
    h, l = depth, hinge_height
    if not 0.0 <= l < h:
        raise ValueError(f"hinge_height = {l:g} m must lie in [0, depth = {h:g} m)")
    kh = k * h
    arm = k * (h - l)
    if kh > 300:                                     # e^{kh} overflow: the ratio's deep-water form
        return 2.0 * (arm - 1.0) / arm
    return 4.0 * math.sinh(kh) * (arm * math.sinh(kh) - math.cosh(kh) + math.cosh(k * l)) / (
        arm * (math.sinh(2 * kh) + 2 * kh))


def group_velocity(period: float, depth: float, gravity: float = 9.81) -> float:
    k = wavenumber(period, depth, gravity)
    omega = 2 * math.pi / period
    kh = k * depth
    n = 0.5 * (1.0 + (2 * kh / math.sinh(2 * kh) if kh < 350 else 0.0))
    return n * omega / k


class PistonMotion:
    """Prescribed paddle displacement and velocity for a target regular wave."""

    kind = "piston"

    def __init__(self, period: float, height: float, depth: float, ramp_periods: float = 2.0,
                 gravity: float = 9.81):
        self.period = period
        self.height = height
        self.depth = depth
        self.omega = 2.0 * math.pi / period
        self.k = wavenumber(period, depth, gravity)
        self.kh = self.k * depth
        self.stroke = height / self.transfer()
        self.ramp_time = ramp_periods * period

    def transfer(self) -> float:
        """H/S."""
        return biesel_ratio(self.kh)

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


class FlapMotion(PistonMotion):
    """A flap hinged ``hinge_height`` above the bottom at x = 0: ``displacement``/``velocity`` are those of
    its face at the still water level, and the paddle turns by ``angle(t) = atan(X(t) / (h - l))``
    (positive: the top moves towards +x)."""

    kind = "flap"

    def __init__(self, period: float, height: float, depth: float, ramp_periods: float = 2.0,
                 gravity: float = 9.81, hinge_height: float = 0.0):
        self.hinge_height = hinge_height
        super().__init__(period, height, depth, ramp_periods, gravity)

    def transfer(self) -> float:
        return flap_ratio(self.k, self.depth, self.hinge_height)

    def angle(self, t: float) -> float:
        return math.atan(self.displacement(t) / (self.depth - self.hinge_height))

    def angular_velocity(self, t: float) -> float:
        arm = self.depth - self.hinge_height
        x = self.displacement(t) / arm
        return self.velocity(t) / arm / (1.0 + x * x)


def paddle_motion(scene) -> PistonMotion:
    """The wave-maker motion of a scene (``wavemaker.type``: piston or flap)."""
    w = scene.wavemaker
    if w.type == "flap":
        return FlapMotion(w.period, w.height, scene.water.depth, w.ramp_periods, scene.physics.gravity,
                          w.hinge_height)
    return PistonMotion(w.period, w.height, scene.water.depth, w.ramp_periods, scene.physics.gravity)
