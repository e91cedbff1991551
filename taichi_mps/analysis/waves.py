"""Wave analyses of gauge records (numpy only): height, period, phase, reflection.

* period: mean interval between zero up-crossings (linear interpolation of the crossing times) of the
  signal minus its running mean over one period (the period of a first pass about the plain mean), so
  that a slow rise of the mean level (a setup, or the water's expansion: README) does not shift the
  crossings: at the paper case's 1.05 m gauge a rise of 0.9 mm/s had shortened the period by 0.9 %;
* height: mean crest-to-trough height over the up-crossing waves of the same signal;
* phase: least-squares fit of ``a cos(omega t) + b sin(omega t) + c`` at the known frequency; the
  phase lag against a reference signal is returned as a fraction of a period in (-1/2, 1/2];
* reflection: Goda & Suzuki (1976) two-gauge method at the wave frequency: the incident and reflected
  complex amplitudes from the two gauges' Fourier coefficients, ``K_r = |a_R| / |a_I|``;
* runup (a ``runup`` gauge on a beach): the mean of each wave's highest and lowest edge (runup and
  rundown, from the still level) and half their range, against the linear shallow-water runup of a
  plane beach joined to constant depth (Keller & Keller 1964), :func:`runup_amplification`.
"""
from __future__ import annotations

import csv
import math
import os

import numpy as np

from taichi_mps.analysis.signals import amplitude_phase
from taichi_mps.geometry.outline import body_x_extent, body_x_span
from taichi_mps.theory.waves import (
    GODA_SUZUKI_RANGE,
    goda_suzuki_resolved,
    irregular_arrival,
    paddle_motion,
    reflection_gauge_pairs,
    resolved_variance_fraction,
    runup_amplification,
    synolakis_runup,
    wavenumber,
)


def _column(rows, name) -> np.ndarray:
    """One gauge's column of ``gauges.csv`` rows, NaN where it read nothing."""
    return np.array([float(r[name]) if r[name] not in ("", "nan") else np.nan for r in rows])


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


def without_running_mean(t, eta) -> tuple[np.ndarray, np.ndarray]:
    """``eta`` minus its centred running mean over one wave period (from a first pass of zero
    up-crossings about the plain mean), on the times where the full average exists; the plain
    mean is removed instead where the record is shorter than three periods or unevenly sampled."""
    ups = upcrossings(t, eta)
    if ups.size < 2 or t.size < 3:
        return t, eta - eta.mean()
    step = np.diff(t)
    width = np.mean(np.diff(ups)) / np.median(step)         # one period, in samples (not whole)
    if width < 3 or 3 * width > t.size or np.ptp(step) > 1e-6 * np.median(step) + 1e-12:
        return t, eta - eta.mean()
    # a centred box exactly one period wide, its end samples weighted by the fraction inside it (the
    # trapezoidal rule, exact for a sinusoid of that period)
    half = int(math.ceil(0.5 * width))
    offsets = np.arange(-half, half + 1)
    weights = np.clip(0.5 * width + 0.5 - np.abs(offsets), 0.0, 1.0)
    mean = np.convolve(eta, weights / weights.sum(), mode="valid")
    return t[half:half + mean.size], eta[half:half + mean.size] - mean


def wave_statistics(t, eta, t0=None, t1=None) -> dict:
    """Mean zero-up-crossing period and mean crest-to-trough height in a window (of the signal
    without its running mean, :func:`without_running_mean`)."""
    t, eta = _window(t, eta, t0, t1)
    if t.size < 3:
        return {"waves": 0, "period": math.nan, "height": math.nan}
    t, eta = without_running_mean(t, eta)
    ups = upcrossings(t, eta)
    if ups.size < 2:
        return {"waves": 0, "period": math.nan, "height": math.nan}
    heights = []
    for a, b in zip(ups[:-1], ups[1:]):
        seg = eta[(t >= a) & (t <= b)]
        if seg.size:
            heights.append(seg.max() - seg.min())
    return {"waves": int(ups.size - 1), "period": float(np.mean(np.diff(ups))), "height": float(np.mean(heights))}


def phase_lag(t, eta, reference, omega, t0=None, t1=None) -> float:
    """Phase of ``eta`` behind ``reference`` (arrays on the same times), in periods, in (-1/2, 1/2]."""
    t = np.asarray(t, float)
    sel = np.isfinite(eta) & np.isfinite(reference)
    if t0 is not None:
        sel &= t >= t0
    if t1 is not None:
        sel &= t <= t1
    _, p = amplitude_phase(t[sel], np.asarray(eta)[sel], omega)
    _, q = amplitude_phase(t[sel], np.asarray(reference)[sel], omega)
    d = (p - q) / (2 * math.pi)
    return float(d - math.floor(d + 0.5)) if d - math.floor(d + 0.5) != -0.5 else 0.5


def goda_suzuki_split(t, eta1, eta2, x1, x2, k, omega) -> tuple[complex, complex]:
    """The complex amplitudes ``(a_I, a_R)`` at x = 0 of ``eta = Re[a_I e^{i(omega t - k x)} + a_R e^{i(omega t + k x)}]``
    from the first harmonics of two gauges over the samples given (Goda & Suzuki 1976)."""
    c = []
    for e in (eta1, eta2):
        amp, phi = amplitude_phase(t, e, omega)
        c.append(amp * np.exp(-1j * phi))           # A cos(wt - phi) = Re[A e^{-i phi} e^{iwt}]
    # c_j = a_I e^{-i k x_j} + a_R e^{+i k x_j}
    M = np.array([[np.exp(-1j * k * x1), np.exp(1j * k * x1)], [np.exp(-1j * k * x2), np.exp(1j * k * x2)]])
    a_i, a_r = np.linalg.solve(M, np.array(c))
    return complex(a_i), complex(a_r)


def reflection_two_gauges(t, eta1, eta2, x1, x2, k, omega, t0=None, t1=None) -> dict:
    """Goda-Suzuki separation at one frequency (:func:`goda_suzuki_split`) over [t0, t1]; ValueError where the
    gauges' spacing is outside ``GODA_SUZUKI_RANGE`` (modulo half a wavelength)."""
    t = np.asarray(t, float)
    sel = np.isfinite(eta1) & np.isfinite(eta2)
    if t0 is not None:
        sel &= t >= t0
    if t1 is not None:
        sel &= t <= t1
    if not sel.any() or t[sel][-1] - t[sel][0] < 2 * math.pi / omega:
        raise ValueError("less than one wave period of record in the window")
    spacing = abs(x2 - x1) * k / (2 * math.pi)      # in wavelengths; |det M| = 2 |sin(k dx)|
    if not GODA_SUZUKI_RANGE[0] <= spacing % 0.5 <= GODA_SUZUKI_RANGE[1]:
        raise ValueError(f"the gauges are {spacing:.3f} wavelengths apart: the two-gauge separation needs "
                         f"{GODA_SUZUKI_RANGE[0]}-{GODA_SUZUKI_RANGE[1]} of a wavelength (modulo a half), "
                         "outside which it is near-singular")
    a_i, a_r = goda_suzuki_split(t[sel], np.asarray(eta1)[sel], np.asarray(eta2)[sel], x1, x2, k, omega)
    return {"incident_amplitude": float(abs(a_i)), "reflected_amplitude": float(abs(a_r)),
            "reflection_coefficient": float(abs(a_r) / abs(a_i))}


def runup_statistics(t, edge, t0=None, t1=None) -> dict:
    """Per wave (between zero up-crossings of the edge less its running mean): the highest and the lowest
    edge, from the still level; their means (``runup``, ``rundown``), half the mean range
    (``amplitude``), the mean period and the highest edge of all."""
    t, edge = _window(t, edge, t0, t1)
    if t.size < 3:
        return {"waves": 0}
    tc, centred = without_running_mean(t, edge)
    ups = upcrossings(tc, centred)
    tops, bottoms = [], []
    for a, b in zip(ups[:-1], ups[1:]):
        seg = edge[(t >= a) & (t <= b)]
        if seg.size:
            tops.append(seg.max())
            bottoms.append(seg.min())
    if not tops:
        return {"waves": 0}
    return {"waves": len(tops), "period": float(np.mean(np.diff(ups))), "runup": float(np.mean(tops)),
            "rundown": float(np.mean(bottoms)), "amplitude": float(0.5 * np.mean(np.subtract(tops, bottoms))),
            "highest": float(np.max(tops))}


def _analyze_runup(result, scene, t, rows, piston, cg, start, t_end):
    """The runup gauges' statistics after the wave's arrival at the still shoreline plus a period, and
    Keller & Keller's amplitude for the incident wave: the one the two-gauge separation measured where
    there is one, else the wave-maker's target.  Called only where there is a runup gauge (and so a beach)."""
    b, w, h = scene.beach, scene.wavemaker, scene.water.depth
    shore = b.start + h / b.slope
    ratio = runup_amplification(piston.omega, h, b.slope, scene.physics.gravity)
    measured = result.get("reflection", {}).get("incident_amplitude")
    a, source = (measured, "two-gauge separation") if measured else (0.5 * w.height, "wave-maker target")
    out = {}
    for g in (g for g in scene.gauges if g.type == "runup"):
        edge = _column(rows, g.name)
        t0 = start if start is not None else piston.ramp_time + shore / cg + w.period
        entry = {"shoreline_x": shore, "window": [t0, t_end], **runup_statistics(t, edge, t0, t_end)}
        entry["theory"] = {"amplitude_ratio": ratio, "incident_amplitude": a, "incident_from": source,
                           "amplitude": ratio * a, "kh": piston.kh,
                           "note": "linear shallow-water theory (Keller & Keller 1964): long, non-breaking waves"}
        if entry["waves"]:
            entry["amplitude_ratio"] = entry["amplitude"] / a
        else:
            entry["note"] = (f"no whole swash cycle between {t0:.3g} s (the wave's arrival at the shoreline, "
                             f"x = {shore:.4g} m, plus a period) and {t_end:.3g} s")
        out[g.name] = entry
    if out:
        result["runup"] = out


def solitary_window(motion, x, far_end) -> tuple[float, float]:
    """The times at which a gauge at ``x`` sees the solitary wave pass: from 3.8 / kappa before its crest's
    arrival (sech^2 = 0.002) to halfway between that arrival and the return of its reflection from
    ``far_end`` (the still shoreline on a beach, or the right wall)."""
    c = motion.celerity
    arrive = motion.arrival(x)
    back = motion.crest_time + (2.0 * far_end - x) / c
    return motion.front_arrival(x), 0.5 * (arrive + back)


def crest_centroid(t, eta, i, level: float = 0.8) -> float:
    """When a single crest passed: the centroid in time of ``eta`` above ``level`` of its peak ``eta[i]``,
    over the samples around ``i`` that stay above it (a flat or noisy top moves the peak sample by
    several outputs, the centroid of a symmetric crest not at all; the top fifth of a solitary wave
    lasts 0.96 / (kappa c), clear of the flanks where a reflection from the beach first adds on)."""
    half = level * eta[i]
    lo, hi = i, i
    while lo > 0 and eta[lo - 1] > half:
        lo -= 1
    while hi < eta.size - 1 and eta[hi + 1] > half:
        hi += 1
    w = eta[lo:hi + 1] - half
    return float(np.sum(t[lo:hi + 1] * w) / np.sum(w)) if np.sum(w) > 0 else float(t[i])


def _analyze_solitary(result, scene, t, rows, start, end, records=None):
    """A solitary wave's crest at each elevation gauge: its height, and its arrival by
    :func:`crest_centroid`, against Boussinesq's wave of the target height and ``c = sqrt(g (h + H))``,
    within :func:`solitary_window`; over the beach only as measured, since the wave shoals there; a note
    where the reflected front is already back as the crest passes (the mirrored wave ``sech^2(2 kappa
    (x_far - x))`` over 2 % of H, ``x_far`` the far end or the nearer upstream face of a body beyond the
    gauge), and the bodies that lay over a gauge (``covered_by``).  The celerity
    from the first and last gauges over the constant depth with neither, and each runup gauge's highest
    edge against Synolakis's law."""

    motion = paddle_motion(scene)
    w, h = scene.wavemaker, scene.water.depth
    # where the wave turns back: the still shoreline on a beach (a non-breaking solitary wave runs up and
    # returns nearly whole), else the right wall
    far = scene.beach.start + h / scene.beach.slope if scene.beach is not None else scene.tank.length
    crests = []
    for g in (g for g in scene.gauges if g.type == "elevation"):
        eta = _column(rows, g.name)
        # the nearest reflector down the tank: the far end, or the upstream face of a body beyond the gauge
        ahead = min([far] + [b.x_range[0] for b in scene.bodies if b.x_range[0] > g.x])
        t0, t1 = solitary_window(motion, g.x, ahead)
        t0, t1 = (start if start is not None else t0), (end if end is not None else t1)
        tw, ew = _window(t, eta, t0, t1)
        entry = {"x": g.x, "window": [t0, t1], "arrival_theory": motion.arrival(g.x), "height_theory": w.height}
        share = 1.0 / math.cosh(2.0 * motion.kappa * max(ahead - g.x, 0.0)) ** 2
        if share > 0.02 and not (scene.beach is not None and g.x > scene.beach.start):
            entry["reflection_note"] = (f"the wave's front, reflected from x = {ahead:.4g} m, is back here as its "
                                        f"crest passes: Boussinesq's wave gives it {share:.0%} of H at that time")
        if tw.size < 3 or t[-1] < motion.arrival(g.x):
            entry["note"] = (f"the crest reaches x = {g.x:g} m at about {motion.arrival(g.x):.3g} s, and the record "
                             f"ends at {t[-1]:.3g} s")
        else:
            i = int(np.argmax(ew))
            when = crest_centroid(tw, ew, i)
            entry.update(crest=float(ew[i]), crest_time=when, arrival_error=when - motion.arrival(g.x))
            if scene.beach is not None and g.x > scene.beach.start:
                entry["over_beach"] = True
            else:
                entry["height_error"] = entry["crest"] / w.height - 1.0
            _flag_covered(entry, scene, records or {}, g.x, t0, t1)
            if "height_error" in entry and not {"reflection_note", "covered_by"} & set(entry):
                crests.append((g.x, entry["crest_time"]))
        result["gauges"][g.name] = entry
    if len(crests) >= 2:
        (x0, c0), (x1, c1) = min(crests), max(crests)
        if x1 > x0 and c1 > c0:
            speed = (x1 - x0) / (c1 - c0)
            result["celerity"] = {"measured": speed, "theory": motion.celerity, "error": speed / motion.celerity - 1.0,
                                  "between": [x0, x1]}
    out = {}
    for g in (g for g in scene.gauges if g.type == "runup"):
        edge = _column(rows, g.name)
        tw, ew = _window(t, edge, start, end)
        law = synolakis_runup(w.height, h, scene.beach.slope)
        entry = {"theory": {**law, "note": "Synolakis (1987): a non-breaking solitary wave on a plane beach"}}
        if ew.size:
            i = int(np.argmax(ew))
            entry.update(highest=float(ew[i]), time_of_highest=float(tw[i]), ratio=float(ew[i]) / law["runup"])
        out[g.name] = entry
    if out:
        result["runup"] = out
    result["theory"] = {"wave": "solitary", "height": w.height, "celerity": motion.celerity, "kappa": motion.kappa,
                        "stroke": motion.stroke, "crest_time": motion.crest_time}


#: an irregular sea's spectra: Welch segments of this many peak periods (a resolution of an eighth of the
#: peak frequency), half overlapping, Hann-windowed
WELCH_PEAK_PERIODS = 8


def _segment_samples(size: int, segment: float, dt: float) -> int:
    """Samples in a Welch segment of ``segment`` seconds of a record of ``size`` samples ``dt`` apart."""
    return max(8, min(size, int(round(segment / dt))))


def _welch_transforms(t, records, segment: float):
    """Welch's segments of records on the same uniform times: segments of ``segment`` seconds (or the
    record, if shorter), half overlapping, each without its mean and Hann-windowed.  Returns the
    frequencies, the factor that turns ``conj(A) B`` into a one-sided density (per Hz, the average over
    segments still to take) and the transforms, shaped (segments, records, frequencies)."""
    t = np.asarray(t, dtype=float)
    records = [np.asarray(r, dtype=float) for r in records]
    size = records[0].size
    dt = float(np.median(np.diff(t)))
    n = _segment_samples(size, segment, dt)
    step = max(1, n // 2)
    window = np.hanning(n)
    scale = np.full(n // 2 + 1, dt / np.sum(window ** 2))
    scale[1:-1 if n % 2 == 0 else None] *= 2.0
    starts = list(range(0, size - n + 1, step)) or [0]
    transforms = np.array([[np.fft.rfft((r[s:s + n] - r[s:s + n].mean()) * window) for r in records]
                           for s in starts])
    return np.fft.rfftfreq(n, dt), scale, transforms


def welch_cross_spectrum(t, a, b, segment: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided cross-spectral density ``S_ab`` (units of a times b per Hz) of two records on the same
    uniform times by Welch's method (:func:`_welch_transforms`), ``conj(A) B`` averaged over the segments.
    ``S_aa`` is real, and its integral is the record's variance."""
    f, scale, tr = _welch_transforms(t, [a, b], segment)
    return f, scale * np.mean(np.conj(tr[:, 0]) * tr[:, 1], axis=0)


def welch_spectrum(t, eta, segment: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided spectral density (m^2/Hz) of a uniformly sampled record by Welch's method
    (:func:`welch_cross_spectrum` of the record with itself).  Its integral is the record's variance."""
    f, s = welch_cross_spectrum(t, eta, eta, segment)
    return f, s.real


def spectral_peak_period(f, psd) -> float:
    """1 / the peak frequency, refined by a parabola through the largest value and its neighbours."""
    i = int(np.argmax(psd))
    fp = f[i]
    if 0 < i < f.size - 1:
        a, b, c = psd[i - 1], psd[i], psd[i + 1]
        den = a - 2 * b + c
        if den < 0:
            fp = f[i] + 0.5 * (a - c) / den * (f[1] - f[0])
    return 1.0 / fp if fp > 0 else math.nan


def zero_down_crossing_heights(t, eta) -> np.ndarray:
    """The heights (crest minus trough) of the zero-down-crossing waves of a record without its mean."""
    eta = np.asarray(eta, dtype=float) - np.mean(eta)
    downs = np.flatnonzero((eta[:-1] >= 0) & (eta[1:] < 0))
    return np.array([eta[a:b + 1].max() - eta[a:b + 1].min() for a, b in zip(downs[:-1], downs[1:])])


def irregular_statistics(t, eta, theory, motion) -> dict:
    """A gauge's record of an irregular sea against linear theory's on the same times: the significant
    height ``H_m0 = 4 sqrt(m0)`` (m0 the record's variance) of both, the peak period and mean period
    ``T_m01 = m0 / m1`` of their Welch spectra, the zero-down-crossing H_1/3 and H_max, and the
    correlation of the two records (1 where each wave arrives when and as high as theory says)."""
    f, psd = welch_spectrum(t, eta, WELCH_PEAK_PERIODS * motion.period)
    _, psd_theory = welch_spectrum(t, theory, WELCH_PEAK_PERIODS * motion.period)
    band = (f >= motion.frequencies[0] - motion.df) & (f <= motion.frequencies[-1] + motion.df)
    df = f[1] - f[0]

    def mean_period(p):
        m0, m1 = np.sum(p[band]) * df, np.sum(f[band] * p[band]) * df
        return float(m0 / m1) if m1 > 0 else math.nan

    heights = np.sort(zero_down_crossing_heights(t, eta))[::-1]
    third = heights[:max(1, heights.size // 3)] if heights.size else heights
    hm0 = 4.0 * float(np.std(eta))
    hm0_theory = 4.0 * float(np.std(theory))
    corr = float(np.corrcoef(eta - np.mean(eta), theory - np.mean(theory))[0, 1]) if np.std(theory) > 0 else math.nan
    return {"Hm0": hm0, "Hm0_theory": hm0_theory, "Hm0_error": hm0 / hm0_theory - 1.0 if hm0_theory > 0 else None,
            "Tp": spectral_peak_period(f[band], psd[band]), "Tp_theory": spectral_peak_period(f[band], psd_theory[band]),
            "Tm01": mean_period(psd), "Tm01_theory": mean_period(psd_theory),
            "H_one_third": float(np.mean(third)) if heights.size else math.nan,
            "H_max": float(heights[0]) if heights.size else math.nan, "waves": int(heights.size),
            "correlation": corr, "spectrum": {"f": f, "measured": psd, "theory": psd_theory}}


def reflection_irregular(t, eta1, eta2, x1, x2, motion, theory=None) -> dict:
    """Goda & Suzuki's (1976) two-gauge separation of an irregular sea, frequency by frequency: the two
    records' transforms over the whole window (one Hann-windowed segment, the finest resolution the
    record gives), ``c_j = a_I e^{-i k x_j} + a_R e^{+i k x_j}``, are solved bin by bin for the incident
    and reflected ``a_I``, ``a_R`` with k from the dispersion relation at the bin's frequency.  The whole
    window, not Welch's segments: the waves within a bin's leakage (two bins either side under Hann's
    window) travel with other wavenumbers, and over the gauges' spacing that mismatch leaks incident
    waves into the reflected ones (synthetic K_r = 0.3 read as 0.338 from 8-peak-period segments).  Bins
    outside the sea's band, or where the gauges are not ``GODA_SUZUKI_RANGE`` of a wavelength apart
    (modulo a half; the system is singular at half-wavelength multiples), are left out.  The variances
    are Hann-weighted, so the window's middle counts most: over a short window the incident and
    reflected seas hold different wave groups, and K_r is theirs under that weighting (synthetic, K_r =
    0.3 from a wall: 0.212 against the records' own weighted 0.213 over 25 peak periods, 0.310 / 0.307
    over 50).  With no reflection the split still reads a floor that grows with the spacing and falls
    with the record: 0.022 / 0.036 / 0.090 / 0.173 for 0.3 / 0.5 / 1 / 2 m apart over 25 peak periods,
    0.007 / 0.012 / 0.038 / 0.067 over 100 (T_p = 1.2 s, h = 0.5 m, L_p = 2.05 m).  Returns the
    incident and reflected ``H_m0`` over the bins kept, the bulk reflection coefficient
    ``sqrt(m0_R / m0_I)``, the share of the target's variance those frequencies hold, given linear
    theory's record at ``x1`` on the same times (``theory``) its ``H_m0`` over the same bins, so the
    incident sea compares with what the paddle should have made, and the two spectra averaged onto the
    gauges' Welch bins (NaN where no bin was kept)."""

    t = np.asarray(t, dtype=float)
    dt = float(np.median(np.diff(t)))
    records = [eta1, eta2] + ([theory] if theory is not None else [])
    f, scale, tr = _welch_transforms(t, records, t.size * dt)            # one segment: the whole window
    band = (f >= motion.frequencies[0] - motion.df) & (f <= motion.frequencies[-1] + motion.df)
    k = np.array([wavenumber(1.0 / fi, motion.depth, motion.gravity) if b else 0.0 for fi, b in zip(f, band)])
    keep = band & goda_suzuki_resolved(x2 - x1, k)
    if not keep.any():
        raise ValueError(f"the gauges are {abs(x2 - x1):g} m apart: no frequency of the sea's band lies "
                         f"{GODA_SUZUKI_RANGE[0]}-{GODA_SUZUKI_RANGE[1]} of its wavelength apart (modulo a half)")
    e1, e2 = np.exp(-1j * k[keep] * x1), np.exp(-1j * k[keep] * x2)
    c1, c2 = tr[0, 0, keep], tr[0, 1, keep]
    det = e1 * np.conj(e2) - np.conj(e1) * e2
    s_i = scale[keep] * np.abs((c1 * np.conj(e2) - np.conj(e1) * c2) / det) ** 2
    s_r = scale[keep] * np.abs((e1 * c2 - e2 * c1) / det) ** 2
    df = f[1] - f[0]
    m0_i, m0_r = float(np.sum(s_i) * df), float(np.sum(s_r) * df)
    out = {"incident_Hm0": 4.0 * math.sqrt(m0_i), "reflected_Hm0": 4.0 * math.sqrt(m0_r),
           "reflection_coefficient": math.sqrt(m0_r / m0_i) if m0_i > 0 else math.nan,
           "resolved_variance_fraction": resolved_variance_fraction(x2 - x1, motion),
           "spacing_m": abs(x2 - x1), "resolution_hz": float(df)}
    if theory is not None:
        hm0_theory = 4.0 * math.sqrt(float(np.sum(scale[keep] * np.abs(tr[0, 2, keep]) ** 2) * df))
        out.update(incident_Hm0_theory=hm0_theory,
                   incident_Hm0_error=out["incident_Hm0"] / hm0_theory - 1.0 if hm0_theory > 0 else None)
    coarse = np.fft.rfftfreq(_segment_samples(t.size, WELCH_PEAK_PERIODS * motion.period, dt), dt)
    width = coarse[1] - coarse[0]
    fk = f[keep]
    banded = {"incident": np.full(coarse.size, np.nan), "reflected": np.full(coarse.size, np.nan)}
    for i, fc in enumerate(coarse):
        sel = np.abs(fk - fc) <= 0.5 * width
        if sel.any():
            banded["incident"][i], banded["reflected"][i] = s_i[sel].mean(), s_r[sel].mean()
    out["spectrum"] = {"f": coarse, **banded}
    return out


def _analyze_irregular(result, scene, t, rows, gauges, start, end, records=None):
    """Each elevation gauge's record of an irregular sea, from when the sea is established there
    (:func:`irregular_arrival`) to the end, against linear theory's superposition at the gauge on the
    same times (the same components and phases, so the comparison is wave by wave, not only
    statistical) and the target spectrum; with two gauges or more, the incident and reflected seas
    (:func:`_irregular_reflection`).  Returns the motion, the spectra (for ``spectra.csv``: per gauge, and
    the separation's under ``"reflection"``) and the gauges' records."""

    motion = paddle_motion(scene)
    t_end = end if end is not None else float(t[-1])
    spectra = {}
    series = {g.name: _column(rows, g.name) for g in gauges}
    for g in gauges:
        t0 = start if start is not None else irregular_arrival(motion, g.x)
        tw, eta = _window(t, series[g.name], t0, t_end)
        entry = {"x": g.x, "window": [t0, t_end]}
        if tw.size < 16 or tw[-1] - tw[0] < 2 * motion.period:
            entry["note"] = (f"no record of the established sea: it reaches x = {g.x:g} m at about {t0:.3g} s and "
                             f"the window ends at {t_end:.3g} s")
        else:
            stats = irregular_statistics(tw, eta, motion.linear_elevation(g.x, tw), motion)
            spectra[g.name] = stats.pop("spectrum")
            entry.update(stats, Hm0_target=motion.height, Tp_target=motion.period,
                         record_peak_periods=float((tw[-1] - tw[0]) / motion.period))
        _flag_covered(entry, scene, records, g.x, t0, t_end)
        result["gauges"][g.name] = entry
    if len(gauges) >= 2:
        reflection = _irregular_reflection(result, scene, t, series, gauges, motion, start, t_end, records)
        if reflection is not None:
            spectra["reflection"] = reflection
    fs = np.asarray(motion.frequencies)
    m0 = float(np.sum(motion.amplitudes ** 2) / 2)
    result["theory"] = {"wave": "irregular", "spectrum": "JONSWAP", "Hm0": motion.height, "Tp": motion.period,
                        "gamma": motion.gamma, "components": int(fs.size), "band_hz": [float(fs[0]), float(fs[-1])],
                        "seed": motion.seed, "repeat_period": motion.repeat_period, "m0": m0,
                        "Tm01": float(m0 / (np.sum(fs * motion.amplitudes ** 2) / 2)),
                        "advance": motion.advance, "retreat": motion.retreat, "k_peak": motion.k, "kh_peak": motion.kh}
    return motion, spectra, series


def _no_open_pair(open_gauges, gauges) -> str:
    return ("a body lies between every two elevation gauges, and the two-gauge method needs a stretch of open "
            "water between them" + (" (gauges a body passed over are left out)" if len(open_gauges) < len(gauges)
                                    else ""))


def _irregular_reflection(result, scene, t, series, gauges, motion, start, t_end, records):
    """``result["reflection"]`` for an irregular sea: of the pairs of open gauges with no body between
    them, the one whose spacing separates the largest share of the target's variance (the nearer pair on
    a tie), from when the sea is established at its further gauge (:func:`reflection_irregular`).
    ``theory_reflection_coefficient`` is what the same separation reads on linear theory's sea at the two
    gauges on the same times, which holds no reflection: the method's own floor for this window,
    spacing and spectrum (the waves within a bin's leakage travel with other wavenumbers).  Returns the
    separated spectra, or None with the reason in ``result["reflection"]["error"]``."""
    open_gauges = [g for g in gauges if "covered_by" not in result["gauges"][g.name]]
    t0 = start if start is not None else irregular_arrival(motion, min(g.x for g in gauges))
    pairs = reflection_gauge_pairs(open_gauges, scene.bodies, swept_x_spans(scene, records, t0, t_end).values())
    if not pairs:
        result["reflection"] = {"gauges": [], "error": _no_open_pair(open_gauges, gauges)}
        return None
    a, b = max(pairs, key=lambda p: (resolved_variance_fraction(p[1].x - p[0].x, motion), -abs(p[1].x - p[0].x)))
    t0 = start if start is not None else irregular_arrival(motion, max(a.x, b.x))
    entry = {"gauges": [a.name, b.name], "window": [t0, t_end]}
    result["reflection"] = entry
    t = np.asarray(t, dtype=float)
    sel = np.isfinite(series[a.name]) & np.isfinite(series[b.name]) & (t >= t0) & (t <= t_end)
    tw = t[sel]
    if tw.size < 16 or tw[-1] - tw[0] < 2 * motion.period:
        entry["error"] = (f"no record of the established sea at both gauges: it reaches x = {max(a.x, b.x):g} m at "
                          f"about {t0:.3g} s and the window ends at {t_end:.3g} s")
        return None
    theory_a = motion.linear_elevation(a.x, tw)
    try:
        r = reflection_irregular(tw, series[a.name][sel], series[b.name][sel], a.x, b.x, motion, theory_a)
        floor = reflection_irregular(tw, theory_a, motion.linear_elevation(b.x, tw), a.x, b.x, motion)
    except ValueError as exc:
        entry["error"] = str(exc)
        return None
    spectrum = r.pop("spectrum")
    entry.update(method="Goda-Suzuki, frequency by frequency (the whole window's transform)", **r,
                 theory_reflection_coefficient=floor["reflection_coefficient"])
    return spectrum


def _write_spectra(run_dir, motion, spectra, pair=None):
    """``spectra.csv`` (frequency, the target density, then each gauge's measured and linear-theory Welch
    densities, m^2/Hz, on the first gauge's frequencies: a gauge whose window differs is interpolated onto
    them; with a separation of the incident and reflected seas, ``incident`` and ``reflected``, empty
    where the gauges do not separate them) and ``spectra.png`` (a panel a gauge, and one for the
    separation, ``pair`` naming its gauges)."""

    names = [n for n in spectra if n != "reflection"]
    if not names:
        return
    f = spectra[names[0]]["f"]
    heads = ["f", "target"] + [f"{n}_{kind}" for n in names for kind in ("measured", "theory")]
    columns = [motion.spectrum(f)] + [np.interp(f, spectra[n]["f"], spectra[n][kind])
                                      for n in names for kind in ("measured", "theory")]
    separated = spectra.get("reflection")
    if separated is not None:
        heads += ["incident", "reflected"]
        columns += [np.interp(f, separated["f"], separated[kind]) for kind in ("incident", "reflected")]
    path = run_dir / "spectra.csv"
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(heads)
        for i in range(f.size):
            w.writerow([repr(float(f[i]))] + ["" if np.isnan(c[i]) else repr(float(c[i])) for c in columns])
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    panels = len(names) + (separated is not None)
    fig, axes = plt.subplots(panels, 1, figsize=(8, 2.4 * panels + 0.6), sharex=True, squeeze=False)
    fine = np.linspace(0.0, motion.frequencies[-1] * 1.2, 600)
    for ax, n in zip(axes[:, 0], names):
        s = spectra[n]
        ax.plot(s["f"], s["measured"] * 1e6, lw=1.3, label=f"{n}: measured")
        ax.plot(s["f"], s["theory"] * 1e6, "k--", lw=0.9, label="linear theory, same window")
    if separated is not None:
        ax = axes[-1, 0]
        ax.plot(separated["f"], separated["incident"] * 1e6, lw=1.3, label="incident")
        ax.plot(separated["f"], separated["reflected"] * 1e6, lw=1.3, color="C3", label="reflected")
        ax.set_title(f"incident and reflected seas, gauges {' and '.join(pair or [])} (gaps: the gauges near a "
                     "multiple of half a wavelength apart)", fontsize=8)
        top = np.nanmax(separated["incident"]) * 1e6
        ax.set_yscale("log")
        ax.set_ylim(top * 1e-4, top * 3)
    for ax in axes[:, 0]:
        ax.plot(fine, motion.spectrum(fine) * 1e6, color="0.5", lw=0.9, label="target JONSWAP")
        ax.set_ylabel("S (mm$^2$/Hz)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlim(0.0, motion.frequencies[-1] * 1.2)
    axes[-1, 0].set_xlabel("f (Hz)")
    fig.suptitle(f"spectra: JONSWAP H_m0 = {motion.height} m, T_p = {motion.period} s, gamma = {motion.gamma:g}")
    fig.tight_layout()
    fig.savefig(run_dir / "spectra.png", dpi=110)
    plt.close(fig)


def _plot_solitary(run_dir, t, rows, gauges, motion):
    """``gauges_theory.png`` for a solitary wave: each elevation gauge against Boussinesq's wave."""
    _plot_gauges(run_dir, t, {g.name: _column(rows, g.name) for g in gauges}, gauges,
                 lambda x: [motion.elevation(x, s) for s in t], "Boussinesq's solitary wave (target)",
                 f"solitary wave: H = {motion.height} m in h = {motion.depth} m, c = {motion.celerity:.3g} m/s")


def _plot_gauges(run_dir, t, series, gauges, theory, theory_label, title, covered=None):
    """``gauges_theory.png``: each elevation gauge's record (``series``, by name) against ``theory(x)``
    (the theory's elevation at the gauge on the times ``t``), the times a body lay over it (``covered``:
    gauge name to {body: [first, last]}) shaded."""
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    fig, axes = plt.subplots(len(gauges), 1, figsize=(9, 2.3 * len(gauges) + 0.6), sharex=True, squeeze=False)
    for ax, g in zip(axes[:, 0], gauges):
        ax.plot(t, np.asarray(series[g.name]) * 1000, lw=1.2, label=f"{g.name} (x = {g.x} m)")
        ax.plot(t, np.asarray(theory(g.x)) * 1000, "k--", lw=0.9, label=theory_label)
        for body, (first, last) in (covered or {}).get(g.name, {}).items():
            ax.axvspan(first, last, color="0.85", label=f"{body} over the gauge")
        ax.set_ylabel("elevation (mm)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(run_dir / "gauges_theory.png", dpi=110)
    plt.close(fig)


def swept_x_spans(scene, records, t0=None, t1=None) -> dict:
    """Per body, the x-interval it can cover while it moves over ``[t0, t1]``: :func:`body_x_span` (any
    roll about its place) joined with the extent it had at each time of its record (``records``: from
    ``roll_analysis.read_bodies_csv``), so a body that drifts claims the water it crossed."""
    out = {}
    for b in scene.bodies:
        lo, hi = body_x_span(b)
        rec = (records or {}).get(b.name)
        if rec is not None and rec["t"].size:
            sel = np.ones(rec["t"].size, bool)
            if t0 is not None:
                sel &= rec["t"] >= t0
            if t1 is not None:
                sel &= rec["t"] <= t1
            if sel.any():
                l, h = body_x_extent(b, rec["x"][sel], rec["y"][sel], rec["theta_deg"][sel])
                lo, hi = min(lo, float(l.min())), max(hi, float(h.max()))
        out[b.name] = (lo, hi)
    return out


def gauge_covered(body, rec, x, t0=None, t1=None):
    """(first, last) time in ``[t0, t1]`` at which the body's outline lay over the point ``x`` of the
    floor, or None: an elevation gauge there read the water under the body, not a free surface."""
    t = rec["t"]
    lo, hi = body_x_extent(body, rec["x"], rec["y"], rec["theta_deg"])
    over = (lo <= x) & (x <= hi)
    if t0 is not None:
        over &= t >= t0
    if t1 is not None:
        over &= t <= t1
    if not over.any():
        return None
    return float(t[over][0]), float(t[over][-1])


def _flag_covered(entry, scene, records, x, t0, t1):
    """Mark a gauge's analysis ``entry`` with the bodies that lay over ``x`` within ``[t0, t1]`` (their
    records from ``bodies.csv``): ``covered_by`` {body: [first, last]} and a ``covered_note``."""
    for b in scene.bodies:
        over = gauge_covered(b, records[b.name], x, t0, t1) if b.name in records else None
        if over is not None:
            entry.setdefault("covered_by", {})[b.name] = list(over)
            entry["covered_note"] = (f"body {b.name} lay over this gauge from {over[0]:.3g} to {over[1]:.3g} s of "
                                     "the window: there it read the water under the body, not the free surface")
