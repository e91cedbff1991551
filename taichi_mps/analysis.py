"""Wave analyses of gauge records (numpy only): height, period, phase, reflection.

* period: mean interval between zero up-crossings (linear interpolation of the crossing times);
* height: mean crest-to-trough height over the up-crossing waves;
* phase: least-squares fit of ``a cos(omega t) + b sin(omega t) + c`` at the known frequency; the
  phase lag against a reference signal is returned as a fraction of a period in (-1/2, 1/2];
* reflection: Goda & Suzuki (1976) two-gauge method at the wave frequency: the incident and reflected
  complex amplitudes from the two gauges' Fourier coefficients, ``K_r = |a_R| / |a_I|``.
"""
from __future__ import annotations

import math

import numpy as np


def _window(t, eta, t0=None, t1=None):
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    sel = np.isfinite(eta)
    if t0 is not None:
        sel &= t >= t0
    if t1 is not None:
        sel &= t <= t1
    return t[sel], eta[sel]


def upcrossings(t, eta) -> np.ndarray:
    """Times where ``eta - mean`` crosses zero upward (linear interpolation)."""
    e = eta - eta.mean()
    idx = np.flatnonzero((e[:-1] < 0) & (e[1:] >= 0))
    frac = -e[idx] / (e[idx + 1] - e[idx])
    return t[idx] + frac * (t[idx + 1] - t[idx])


def wave_statistics(t, eta, t0=None, t1=None) -> dict:
    """Mean zero-up-crossing period and mean crest-to-trough height in a window."""
    t, eta = _window(t, eta, t0, t1)
    ups = upcrossings(t, eta)
    if ups.size < 2:
        return {"waves": 0, "period": math.nan, "height": math.nan}
    heights = []
    for a, b in zip(ups[:-1], ups[1:]):
        seg = eta[(t >= a) & (t <= b)]
        if seg.size:
            heights.append(seg.max() - seg.min())
    return {"waves": int(ups.size - 1), "period": float(np.mean(np.diff(ups))), "height": float(np.mean(heights))}


def harmonic_fit(t, eta, omega) -> tuple[float, float]:
    """Amplitude and phase ``phi`` of ``A cos(omega t - phi)`` fitted by least squares (with a mean)."""
    M = np.column_stack([np.cos(omega * t), np.sin(omega * t), np.ones_like(t)])
    (a, b, _), *_ = np.linalg.lstsq(M, eta, rcond=None)
    return float(math.hypot(a, b)), float(math.atan2(b, a))


def phase_lag(t, eta, reference, omega, t0=None, t1=None) -> float:
    """Phase of ``eta`` behind ``reference`` (arrays on the same times), in periods, in (-1/2, 1/2]."""
    t = np.asarray(t, float)
    sel = np.isfinite(eta) & np.isfinite(reference)
    if t0 is not None:
        sel &= t >= t0
    if t1 is not None:
        sel &= t <= t1
    _, p = harmonic_fit(t[sel], np.asarray(eta)[sel], omega)
    _, q = harmonic_fit(t[sel], np.asarray(reference)[sel], omega)
    d = (p - q) / (2 * math.pi)
    return float(d - math.floor(d + 0.5)) if d - math.floor(d + 0.5) != -0.5 else 0.5


def reflection_two_gauges(t, eta1, eta2, x1, x2, k, omega, t0=None, t1=None) -> dict:
    """Goda-Suzuki separation at one frequency.  ``eta = Re[a_I e^{i(omega t - k x)} + a_R e^{i(omega t + k x)}]``."""
    t = np.asarray(t, float)
    sel = np.isfinite(eta1) & np.isfinite(eta2)
    if t0 is not None:
        sel &= t >= t0
    if t1 is not None:
        sel &= t <= t1

    def complex_amplitude(e):
        amp, phi = harmonic_fit(t[sel], np.asarray(e)[sel], omega)
        return amp * np.exp(-1j * phi)               # A cos(wt - phi) = Re[A e^{-i phi} e^{iwt}]

    c1, c2 = complex_amplitude(eta1), complex_amplitude(eta2)
    # c_j = a_I e^{-i k x_j} + a_R e^{+i k x_j}
    M = np.array([[np.exp(-1j * k * x1), np.exp(1j * k * x1)], [np.exp(-1j * k * x2), np.exp(1j * k * x2)]])
    if abs(np.linalg.det(M)) < 1e-3:
        raise ValueError("gauge spacing is too close to a multiple of half a wavelength for Goda-Suzuki")
    a_i, a_r = np.linalg.solve(M, np.array([c1, c2]))
    return {"incident_amplitude": float(abs(a_i)), "reflected_amplitude": float(abs(a_r)),
            "reflection_coefficient": float(abs(a_r) / abs(a_i))}
