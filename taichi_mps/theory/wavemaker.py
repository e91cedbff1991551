"""Linear wave-maker theory of a piston or flap: its progressive and near-field elevations at a frequency.

A paddle whose face moves with velocity ``U(t) p(z)`` (``p = 1`` for a piston; ``p = (z + h - l)/(h - l)``
above the hinge of a flap hinged ``l`` above the bottom, 0 below) radiates, at the frequency ``omega``,
the progressive wave and the evanescent modes of the expansion of ``p`` on ``cosh k (h + z)`` and
``cos k_n (h + z)`` (Dean & Dalrymple 1991, sec. 6.2; docs/method/wave-maker.md):

    a_0 = int p cosh k(h+z) dz / N_0,    N_0 = (2 k h + sinh 2 k h) / (4 k),
    a_n = int p cos k_n(h+z) dz / N_n,   N_n = (2 k_n h + sin 2 k_n h) / (4 k_n),
    omega^2 = g k tanh k h = -g k_n tan k_n h.

At the paddle's mean face (``x = 0``) and ahead of it the surface elevation is

    eta(x, t) = (B / omega) U(t - x / c) + E(x) X(t),   B = a_0 sinh k h,   E(x) = sum_n a_n sin(k_n h) e^{-k_n x},

the progressive part in phase with the velocity (``B`` is Biesel's H/S) and the near field in phase with
the displacement ``X`` (water piles up ahead of an advancing paddle).  At one frequency,
``U(t - x/c) = cos(k x) U(t) + omega sin(k x) X(t)``, so ``eta(x) = P U + Q X`` with ``P = (B / omega) cos k x``
and ``Q = E(x) + B sin k x``.  These are the gains of the active
absorption (:mod:`taichi_mps.mps.absorption`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from taichi_mps.theory.waves import wavenumber

#: evanescent modes summed (the n-th falls as 1/n^3 at the face)
MODES = 200
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(400)


def evanescent_wavenumbers(omega: float, depth: float, gravity: float = 9.81, modes: int = MODES) -> np.ndarray:
    """The roots ``k_n`` of ``omega^2 = -g k_n tan(k_n h)``, ``k_n h`` in ``((n - 1/2) pi, n pi)``, n = 1..modes
    (bisection: ``tan`` runs from -inf to 0 over each interval)."""
    n = np.arange(1, modes + 1)
    lo, hi = (n - 0.5) * math.pi + 1e-12, n * math.pi - 1e-15 * n
    nu = omega * omega * depth / gravity                   # omega^2 h / g
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        f = mid * np.tan(mid) + nu                         # increasing from -inf to nu over the interval
        lo, hi = np.where(f < 0, mid, lo), np.where(f < 0, hi, mid)
    return 0.5 * (lo + hi) / depth


def _profile(z: np.ndarray, depth: float, hinge_height) -> np.ndarray:
    if hinge_height is None:
        return np.ones_like(z)
    arm = depth - hinge_height
    return np.clip((z + arm) / arm, 0.0, None)


@dataclass(frozen=True)
class PaddleTransfer:
    """``B`` and ``E(x)`` of one paddle at one frequency (the module's formulas)."""

    omega: float
    k: float
    progressive: float          # B = a_0 sinh k h (Biesel's H/S)
    near_field: float           # E(x) at the distance it was evaluated at
    distance: float

    @property
    def velocity_gain(self) -> float:
        """``omega / B``: the paddle velocity that radiates a unit elevation at its face."""
        return self.omega / self.progressive

    @property
    def velocity_coefficient(self) -> float:
        """``P = (B / omega) cos k x``: the elevation at ``distance`` in phase with the paddle's velocity."""
        return self.progressive / self.omega * math.cos(self.k * self.distance)

    @property
    def displacement_coefficient(self) -> float:
        """``Q = E(x) + B sin k x``: the elevation at ``distance`` in phase with the paddle's displacement (the
        near field, and the progressive wave's delay ``x / c`` on its way there)."""
        return self.near_field + self.progressive * math.sin(self.k * self.distance)

    @property
    def standing_factor(self) -> float:
        """``cos k x``: a wave arriving at a held paddle and its reflection, at ``distance``, over their sum at
        the face."""
        return math.cos(self.k * self.distance)


@dataclass(frozen=True)
class PaddleModes:
    """The expansion of a paddle's velocity profile: ``k``, ``a_0``; ``k_n``, ``a_n`` (the module's formulas)."""

    k: float
    a0: float
    kn: np.ndarray
    an: np.ndarray

    def profile(self, z, depth: float) -> np.ndarray:
        """The expansion summed at heights ``z`` (for its test: it returns the profile)."""
        z = np.asarray(z, float)
        return self.a0 * np.cosh(self.k * (depth + z)) + np.cos(np.multiply.outer(z + depth, self.kn)) @ self.an


def paddle_modes(omega: float, depth: float, gravity: float = 9.81, hinge_height=None,
                 modes: int = MODES) -> PaddleModes:
    """:class:`PaddleModes` of a piston (``hinge_height`` None) or a flap; the integrals are Gauss-Legendre
    sums over the wetted face (``a_0`` is left out, 0, where ``k h`` > 300 would overflow ``cosh``)."""
    h = depth
    k = wavenumber(2 * math.pi / omega, h, gravity)
    lower = -h if hinge_height is None else hinge_height - h
    z = 0.5 * lower * (1.0 - _NODES)                        # nodes on [lower, 0]
    w = 0.5 * (0.0 - lower) * _WEIGHTS
    p = _profile(z, h, hinge_height)
    kh = k * h
    a0 = (float(np.sum(w * p * np.cosh(k * (h + z)))) / ((2 * kh + math.sinh(2 * kh)) / (4 * k))
          if kh <= 300 else 0.0)
    kn = evanescent_wavenumbers(omega, h, gravity, modes)
    integrals = (np.cos(np.outer(kn, h + z)) * (w * p)).sum(axis=1)
    an = integrals / ((2 * kn * h + np.sin(2 * kn * h)) / (4 * kn))
    return PaddleModes(k=k, a0=a0, kn=kn, an=an)


def paddle_transfer(omega: float, depth: float, gravity: float = 9.81, hinge_height=None,
                    distance: float = 0.0, modes: int = MODES) -> PaddleTransfer:
    """:class:`PaddleTransfer` of a piston (``hinge_height`` None) or a flap, the near field at ``distance``
    ahead of the face (:func:`paddle_modes`)."""
    m = paddle_modes(omega, depth, gravity, hinge_height, modes)
    h, k = depth, m.k
    if k * h > 300:                                         # a_0 sinh k h in its deep-water form
        lower = -h if hinge_height is None else hinge_height - h
        z = 0.5 * lower * (1.0 - _NODES)
        b = 4.0 * k * float(np.sum(0.5 * -lower * _WEIGHTS * _profile(z, h, hinge_height) * np.exp(k * z)))
    else:
        b = m.a0 * math.sinh(k * h)
    e = float(np.sum(m.an * np.sin(m.kn * h) * np.exp(-m.kn * distance)))
    return PaddleTransfer(omega=omega, k=k, progressive=b, near_field=e, distance=distance)


def shallow_water_transfer(depth: float, gravity: float = 9.81, distance: float = 0.0) -> PaddleTransfer:
    """The long-wave limit of a piston (a solitary wave): ``B / omega = h / c``, no near field, the wave at
    ``distance`` delayed by ``distance / c``."""
    c = math.sqrt(gravity * depth)
    return PaddleTransfer(omega=c / depth, k=1.0 / depth, progressive=1.0, near_field=0.0, distance=distance)
