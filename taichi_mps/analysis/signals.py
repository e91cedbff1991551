"""Signal tools for records: the harmonic fit, turning points and extrema, decay of a free motion.

One harmonic fit (:func:`harmonic_coefficients`, least squares with a mean) and one phase convention
(:func:`amplitude_phase`): a record is ``A cos(omega t - phi) + c``, ``phi`` its phase lag in radians; a
lag behind a reference ``sin(omega t)`` (a paddle's or a tank's motion) is ``phi - pi / 2``
(:func:`lag_behind_sine`).
"""
from __future__ import annotations

import math

import numpy as np


def turning_points(t, y, min_swing: float, start: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Alternating maxima and minima of ``y``, each at least ``min_swing`` from the one before, with
    no reference level (a heave record oscillates about an equilibrium that the discretisation shifts
    a little).  ``start``: -1 if the record starts near a minimum (a body released below its
    equilibrium), +1 near a maximum, 0 unknown (then the start itself is the first turning point).  The
    last candidate, which the record may not have turned from, is dropped."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    idx = [0]
    direction = start                              # the way the current candidate moves: -1 a minimum
    for k in range(1, y.size):
        rise = y[k] - y[idx[-1]]
        if direction == 0:
            if abs(rise) >= min_swing:
                direction = 1 if rise > 0 else -1
                idx.append(k)
        elif direction * rise > 0:                 # further the same way: move the candidate
            idx[-1] = k
        elif -direction * rise >= min_swing:       # turned by a swing: the candidate is an extremum
            direction = -direction
            idx.append(k)
    if len(idx) > 1:
        idx.pop()
    refined = [_refined_extremum(t, y, i) if 0 < i < y.size - 1 else (t[i], y[i]) for i in idx]
    return np.array([r[0] for r in refined]), np.array([r[1] for r in refined])


def translation_decay_analysis(t, y, min_swing: float, start: int = 0) -> dict:
    """Damped period and decay of a free oscillation without a known equilibrium (heave): the
    turning points' swings ``s_k = |y_{k+1} - y_k|`` shrink by the amplitude ratio per half cycle, so
    ``ln(s_k / s_{k+2})`` is the logarithmic decrement per cycle whatever the level it oscillates about;
    periods from turning points two apart (``start`` as in ``turning_points``); the equilibrium, the
    mean over the record's last period."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    te, ve = turning_points(t, y, min_swing, start)
    out = {"extrema_t": te.tolist(), "extrema": ve.tolist()}
    swings = np.abs(np.diff(ve))
    if te.size < 3:
        out.update(period=math.nan, periods=[], decrements=[], damping_ratios=[],
                   amplitude_ratio_per_cycle=math.nan, equilibrium=math.nan)
        return out
    periods = te[2:] - te[:-2]
    decrements = np.log(swings[:-2] / swings[2:])          # three turning points give no swing ratio yet
    zeta = decrements / np.sqrt(4 * math.pi ** 2 + decrements ** 2)
    ratio = float(np.mean(swings[2:] / swings[:-2])) if swings.size > 2 else math.nan
    out.update(period=float(np.mean(periods)), periods=periods.tolist(), decrements=decrements.tolist(),
               damping_ratios=zeta.tolist(), amplitude_ratio_per_cycle=ratio,
               equilibrium=float(np.mean(y[t >= t[-1] - np.mean(periods)])))
    return out


def _refined_extremum(t, y, i) -> tuple[float, float]:
    """Time and value of the parabola through samples ``i - 1, i, i + 1`` at its vertex (kept within
    one sample of ``i``)."""
    y0, y1, y2 = y[i - 1], y[i], y[i + 1]
    denom = y0 - 2 * y1 + y2
    s = max(-1.0, min(1.0, 0.5 * (y0 - y2) / denom)) if denom != 0 else 0.0
    return t[i] + s * (t[i + 1] - t[i]), y1 - 0.25 * (y0 - y2) * s


def extrema(t, theta) -> tuple[np.ndarray, np.ndarray]:
    """Times and values of the local extrema of a sampled signal (parabolic refinement)."""
    t = np.asarray(t, float)
    y = np.asarray(theta, float)
    d = np.diff(y)
    idx = np.flatnonzero((d[:-1] * d[1:] < 0) | ((d[:-1] != 0) & (d[1:] == 0))) + 1
    times, values = [], []
    for i in idx:
        if i < 1 or i + 1 >= y.size:
            continue
        ti, yi = _refined_extremum(t, y, i)
        times.append(ti)
        values.append(yi)
    # a record that starts at rest from a heel (a decay) starts at an extremum
    if y.size > 2 and abs(y[1]) < abs(y[0]) and abs(y[0]) > 0 and (not values or np.sign(values[0]) != np.sign(y[0])):
        times.insert(0, t[0])
        values.insert(0, y[0])
    times, values = np.array(times), np.array(values)
    # keep alternating signs only (a wiggle near zero is not an extremum of the decay)
    keep = []
    for k in range(values.size):
        if keep and np.sign(values[k]) == np.sign(values[keep[-1]]):
            if abs(values[k]) > abs(values[keep[-1]]):
                keep[-1] = k
            continue
        keep.append(k)
    return times[keep], values[keep]


def decay_analysis(t, theta_deg, min_amplitude_deg: float = 0.5, equilibrium_deg: float = 0.0) -> dict:
    """Damped period, logarithmic decrements and damping ratios of a free-decay record (degrees), the
    amplitudes taken about ``equilibrium_deg`` (the heel the body settles to: 0 upright, other where G
    is not over the centre of buoyancy, :func:`bodies.equilibrium_heel`); ``extrema_deg`` are the roll
    angles themselves.

    A heel given (not 0) is a model's (G in place, the still level); the discretised body settles a
    little off it, which biases the small amplitudes at the record's end.  So the extrema are found
    about the given heel, then the level is refined from them: three successive extrema of a decay
    ``c + A r^k (-1)^k`` give ``c = (e0 e2 - e1^2) / (e0 + e2 - 2 e1)`` (Aitken), the median over the
    triples is ``equilibrium_deg`` (the given one kept as ``equilibrium_given_deg``), and the amplitudes
    are taken about it.  Upright (0) is taken as it is, the symmetric case."""
    y = np.asarray(theta_deg, float)
    te, ve = extrema(t, y - equilibrium_deg)
    level, given = equilibrium_deg, equilibrium_deg
    if equilibrium_deg != 0.0 and te.size >= 3:
        e = ve + equilibrium_deg
        den = e[:-2] + e[2:] - 2 * e[1:-1]
        ok = np.abs(den) > 1e-9
        if ok.any():
            level = float(np.median((e[:-2] * e[2:] - e[1:-1] ** 2)[ok] / den[ok]))
            te, ve = extrema(t, y - level)
    sel = np.abs(ve) >= min_amplitude_deg
    te, ve = te[sel], ve[sel]
    out = {"extrema_t": te.tolist(), "extrema_deg": (ve + level).tolist(), "equilibrium_deg": level}
    if given != 0.0:
        out["equilibrium_given_deg"] = given
    if te.size < 3:
        out.update(period=math.nan, decrements=[], damping_ratios=[], amplitude_ratio_per_cycle=math.nan)
        return out
    periods = te[2:] - te[:-2]
    decrements = np.log(np.abs(ve[:-2]) / np.abs(ve[2:]))
    zeta = decrements / np.sqrt(4 * math.pi ** 2 + decrements ** 2)
    out.update(period=float(np.mean(periods)), periods=periods.tolist(), decrements=decrements.tolist(),
               damping_ratios=zeta.tolist(), amplitude_ratio_per_cycle=float(np.mean(np.abs(ve[2:]) / np.abs(ve[:-2]))))
    return out


def amplitude_phase(t, y, omega, extra_omegas=()) -> tuple[float, float]:
    """(A, phi) of ``y ~ A cos(omega t - phi) + c`` by :func:`harmonic_coefficients` (``p sin + q cos``:
    ``A = hypot(p, q)``, ``phi = atan2(p, q)``, in (-pi, pi])."""
    p, q, _ = harmonic_coefficients(t, y, omega, extra_omegas)
    return math.hypot(p, q), math.atan2(p, q)


def lag_behind_sine(phi: float) -> float:
    """The lag, in (-pi, pi], of ``A cos(omega t - phi)`` behind ``sin(omega t)`` (``= cos(omega t - pi/2)``)."""
    lag = math.remainder(phi - 0.5 * math.pi, 2.0 * math.pi)
    return math.pi if lag == -math.pi else lag


def harmonic_coefficients(t, y, omega, extra_omegas=()) -> tuple[float, float, float]:
    """Least-squares ``y ~ p sin(omega t) + q cos(omega t) + c`` (plus a sine and a cosine at each of
    ``extra_omegas``, fitted beside and not returned): (p, q, c)."""
    t = np.asarray(t, float)
    M = np.column_stack([np.sin(omega * t), np.cos(omega * t), np.ones_like(t)]
                        + [f(w * t) for w in extra_omegas for f in (np.sin, np.cos)])
    (p, q, c, *_), *_ = np.linalg.lstsq(M, np.asarray(y, float), rcond=None)
    return float(p), float(q), float(c)
