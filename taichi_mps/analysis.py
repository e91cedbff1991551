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

import math

import numpy as np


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


#: gauge spacing, in wavelengths modulo a half, where the two-gauge separation is well conditioned
#: (Goda & Suzuki 1976: 0.05 < dx / L < 0.45; at a multiple of half a wavelength the system is singular)
GODA_SUZUKI_RANGE = (0.05, 0.45)


def reflection_two_gauges(t, eta1, eta2, x1, x2, k, omega, t0=None, t1=None) -> dict:
    """Goda-Suzuki separation at one frequency.  ``eta = Re[a_I e^{i(omega t - k x)} + a_R e^{i(omega t + k x)}]``;
    ValueError where the gauges' spacing is outside ``GODA_SUZUKI_RANGE`` (modulo half a wavelength)."""
    t = np.asarray(t, float)
    sel = np.isfinite(eta1) & np.isfinite(eta2)
    if t0 is not None:
        sel &= t >= t0
    if t1 is not None:
        sel &= t <= t1

    def complex_amplitude(e):
        amp, phi = harmonic_fit(t[sel], np.asarray(e)[sel], omega)
        return amp * np.exp(-1j * phi)               # A cos(wt - phi) = Re[A e^{-i phi} e^{iwt}]

    if not sel.any() or t[sel][-1] - t[sel][0] < 2 * math.pi / omega:
        raise ValueError("less than one wave period of record in the window")
    c1, c2 = complex_amplitude(eta1), complex_amplitude(eta2)
    # c_j = a_I e^{-i k x_j} + a_R e^{+i k x_j}
    M = np.array([[np.exp(-1j * k * x1), np.exp(1j * k * x1)], [np.exp(-1j * k * x2), np.exp(1j * k * x2)]])
    spacing = abs(x2 - x1) * k / (2 * math.pi)      # in wavelengths; |det M| = 2 |sin(k dx)|
    if not GODA_SUZUKI_RANGE[0] <= spacing % 0.5 <= GODA_SUZUKI_RANGE[1]:
        raise ValueError(f"the gauges are {spacing:.3f} wavelengths apart: the two-gauge separation needs "
                         f"{GODA_SUZUKI_RANGE[0]}-{GODA_SUZUKI_RANGE[1]} of a wavelength (modulo a half), "
                         "outside which it is near-singular")
    a_i, a_r = np.linalg.solve(M, np.array([c1, c2]))
    return {"incident_amplitude": float(abs(a_i)), "reflected_amplitude": float(abs(a_r)),
            "reflection_coefficient": float(abs(a_r) / abs(a_i))}


def bessel_j(n: int, x: float) -> float:
    """``J_n(x)`` from Bessel's integral ``(1/pi) int_0^pi cos(n tau - x sin tau) dtau`` (the trapezoidal
    rule on a periodic integrand: exact to rounding at 512 points for ``|x| < 100``); numpy has no
    Bessel functions and scipy is not a run-time dependency."""
    tau = np.linspace(0.0, math.pi, 513)
    f = np.cos(n * tau - x * np.sin(tau))
    return float((f.sum() - 0.5 * (f[0] + f[-1])) / 512)


def runup_amplification(omega: float, depth: float, slope: float, gravity: float) -> float:
    """Runup amplitude over incident amplitude, ``R / a = 2 / sqrt(J0(chi)^2 + J1(chi)^2)`` with
    ``chi = 2 omega L / sqrt(g h)``, ``L = h / slope`` the beach's horizontal length: the linear
    shallow-water standing wave on a plane beach joined to water of constant depth ``h`` (Keller &
    Keller 1964; the form of Madsen & Fuhrman 2008).  It is 2 at a vertical wall (``L = 0``) and grows
    as ``sqrt(chi)``; the theory needs long waves (``k h`` small) that do not break on the slope."""
    chi = 2.0 * omega * (depth / slope) / math.sqrt(gravity * depth)
    return 2.0 / math.sqrt(bessel_j(0, chi) ** 2 + bessel_j(1, chi) ** 2)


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
    from .wavemaker import paddle_motion, synolakis_runup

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


def _plot_solitary(run_dir, t, rows, gauges, motion):
    """``gauges_theory.png`` for a solitary wave: each elevation gauge against Boussinesq's wave."""
    _plot_gauges(run_dir, t, {g.name: _column(rows, g.name) for g in gauges}, gauges,
                 lambda x: [motion.elevation(x, s) for s in t], "Boussinesq's solitary wave (target)",
                 f"solitary wave: H = {motion.height} m in h = {motion.depth} m, c = {motion.celerity:.3g} m/s")


def _plot_gauges(run_dir, t, series, gauges, theory, theory_label, title, covered=None):
    """``gauges_theory.png``: each elevation gauge's record (``series``, by name) against ``theory(x)``
    (the theory's elevation at the gauge on the times ``t``), the times a body lay over it (``covered``:
    gauge name to {body: [first, last]}) shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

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


def body_x_span(body) -> tuple[float, float]:
    """The x-interval a body can cover at any roll: its geometric centre +- half its outline's diagonal."""
    w, h = body.extent
    half = 0.5 * math.hypot(w, h)
    return body.center[0] - half, body.center[0] + half


def body_x_extent(body, x, y, theta_deg) -> tuple[np.ndarray, np.ndarray]:
    """The x-interval (lo, hi) the body's outline covers with G at ``(x, y)`` rolled by ``theta_deg``
    (arrays of a ``bodies.csv`` record)."""
    from . import polygon as pg
    from .bodies import outline_polygon

    x, y, th = (np.atleast_1d(np.asarray(v, float)) for v in (x, y, theta_deg))
    gx, gy = body.gravity_centre
    poly = outline_polygon(body)
    if poly is None:                                   # a circle: its centre rotates about G
        poly, r = np.array([body.center], float), body.radius
    else:
        r = 0.0
    rel = poly - np.array([gx, gy])
    c, s = np.cos(np.radians(th)), np.sin(np.radians(th))
    xs = x[:, None] + c[:, None] * rel[None, :, 0] - s[:, None] * rel[None, :, 1]
    return xs.min(axis=1) - r, xs.max(axis=1) + r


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


def reflection_gauge_pairs(gauges, bodies=(), spans=None) -> list:
    """The pairs of gauges (each with an ``x``) with no body between them.  The two-gauge method splits the
    elevation at two points into one wave each way along open water; a body between the gauges (the
    cylinder scene's 0.5 m and 1.6 m gauges either side of the cylinder at 1.0 m) makes its coefficient
    meaningless (1.10 was printed there for a 0.7-s wave).  ``spans``: the bodies' x-intervals where they
    move (:func:`swept_x_spans`), else each body's :func:`body_x_span` about its place."""
    spans = list(spans) if spans is not None else [body_x_span(b) for b in bodies or ()]
    out = []
    for i, a in enumerate(gauges):
        for b in gauges[i + 1:]:
            lo, hi = sorted((a.x, b.x))
            if not any(s0 <= hi and s1 >= lo for s0, s1 in spans):
                out.append((a, b))
    return out


def analyze_run(run_dir, scene, start=None, end=None) -> dict:
    """Wave statistics of every elevation gauge of a run, phase against linear theory, and the
    reflection coefficient from the pair of elevation gauges whose spacing is nearest a quarter
    wavelength.  Writes ``analysis.json`` and ``gauges_theory.png`` into the run directory."""
    import csv
    import json
    from pathlib import Path

    from .probes import write_json_atomic
    from .wavemaker import group_velocity, paddle_motion

    run_dir = Path(run_dir)
    with open(run_dir / "gauges.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["t"]) for r in rows])
    gauges = [g for g in scene.gauges if g.type == "elevation"]
    runup = any(g.type == "runup" for g in scene.gauges)
    result = {"window": {}, "gauges": {}}
    records = {}
    if scene.bodies and (run_dir / "bodies.csv").is_file():
        from .roll_analysis import analyze_bodies, read_bodies_csv

        result["bodies"] = analyze_bodies(run_dir, scene, start, end)
        records = read_bodies_csv(run_dir / "bodies.csv")
    if scene.wavemaker is None and runup:       # no waves to compare with: the highest edge, and when
        result["runup"] = {}
        for g in (g for g in scene.gauges if g.type == "runup"):
            tw, edge = _window(t, _column(rows, g.name), start, end)
            if edge.size:
                i = int(np.argmax(edge))
                result["runup"][g.name] = {"highest": float(edge[i]), "time_of_highest": float(tw[i])}
    if scene.wavemaker is None or not (gauges or runup):
        write_json_atomic(run_dir / "analysis.json", result)
        return json.loads(json.dumps(result))
    if scene.wavemaker.wave == "solitary":
        _analyze_solitary(result, scene, t, rows, start, end, records)
        write_json_atomic(run_dir / "analysis.json", result)
        if gauges:
            _plot_solitary(run_dir, t, rows, gauges, paddle_motion(scene))
        return json.loads(json.dumps(result))
    w = scene.wavemaker
    piston = paddle_motion(scene)
    cg = group_velocity(w.period, scene.water.depth, scene.physics.gravity)
    t_end = end if end is not None else float(t[-1])
    series = {}
    for g in gauges:
        eta = _column(rows, g.name)
        series[g.name] = eta
        t0 = start if start is not None else piston.ramp_time + g.x / cg + w.period
        stats = wave_statistics(t, eta, t0, t_end)
        if not stats["waves"]:
            stats["note"] = (f"no whole wave between {t0:.3g} s (the wave's arrival at {g.x:g} m plus a period) "
                             f"and {t_end:.3g} s" + (": the record is too short" if t0 >= t_end - w.period else ""))
        entry = {"x": g.x, "window": [t0, t_end], **stats,
                 "height_error": (stats["height"] - w.height) / w.height if stats["waves"] else None,
                 "period_error": (stats["period"] - w.period) / w.period if stats["waves"] else None}
        if stats["waves"]:
            theory = np.array([piston.linear_elevation(g.x, s) for s in t])
            entry["phase_lag_periods"] = phase_lag(t, eta, theory, piston.omega, t0, t_end)
        _flag_covered(entry, scene, records, g.x, t0, t_end)
        result["gauges"][g.name] = entry
    if len(gauges) >= 2:
        quarter = 0.25 * 2 * math.pi / piston.k
        t0 = start if start is not None else piston.ramp_time + min(g.x for g in gauges) / cg + w.period
        open_gauges = [g for g in gauges if "covered_by" not in result["gauges"][g.name]]
        pairs = reflection_gauge_pairs(open_gauges, scene.bodies,
                                       swept_x_spans(scene, records, t0, t_end).values())
        if not pairs:
            result["reflection"] = {"gauges": [], "error": "a body lies between every two elevation gauges, and the "
                                    "two-gauge method needs a stretch of open water between them"
                                    + (" (gauges a body passed over are left out)" if len(open_gauges) < len(gauges)
                                       else "")}
        else:
            a, b = min(pairs, key=lambda p: abs(abs(p[1].x - p[0].x) - quarter))
            t0 = start if start is not None else piston.ramp_time + max(a.x, b.x) / cg + w.period
            try:
                r = reflection_two_gauges(t, series[a.name], series[b.name], a.x, b.x, piston.k, piston.omega, t0,
                                          t_end)
                result["reflection"] = {"gauges": [a.name, b.name], "window": [t0, t_end], **r}
            except (ValueError, np.linalg.LinAlgError) as exc:
                result["reflection"] = {"gauges": [a.name, b.name], "error": str(exc)}
    _bodies_against_measured_waves(result, scene, piston)
    if runup:
        _analyze_runup(result, scene, t, rows, piston, cg, start, t_end)
    result["theory"] = {"period": w.period, "height": w.height, "k": piston.k, "kh": piston.kh,
                        "stroke": piston.stroke, "group_velocity": cg}
    write_json_atomic(run_dir / "analysis.json", result)
    if gauges:
        _plot_against_theory(run_dir, t, series, gauges, piston,
                             {n: g.get("covered_by", {}) for n, g in result["gauges"].items()})
    return json.loads(json.dumps(result))


def _bodies_against_measured_waves(result, scene, piston):
    """Roll RAO on the wave height measured at the nearest elevation gauge upstream of each body (the
    generated wave may differ from the target), and the potential-flow amplitude scaled to it."""
    for spec in scene.bodies:
        entry = result.get("bodies", {}).get(spec.name, {})
        if "waves" not in entry:
            continue
        upstream = [(name, g) for name, g in result["gauges"].items()
                    if g["x"] < spec.x_range[0] and g.get("waves") and "covered_by" not in g]
        if not upstream:
            continue
        name, g = max(upstream, key=lambda item: item[1]["x"])
        a = 0.5 * g["height"]
        w = entry["waves"]
        w["incident_gauge"] = name
        w["incident_height_measured"] = g["height"]
        w["rao_measured_wave"] = math.radians(w["amplitude_deg"]) / (piston.k * a)
        if "potential_flow" in entry:
            entry["potential_flow"]["amplitude_deg_at_measured_wave"] = (
                entry["potential_flow"]["amplitude_deg"] * g["height"] / scene.wavemaker.height)


def _plot_against_theory(run_dir, t, series, gauges, piston, covered=None):
    """``gauges_theory.png``: each elevation gauge against linear theory, the times a body lay over it
    (``covered``: gauge name to {body: [first, last]}) shaded."""
    _plot_gauges(run_dir, t, series, gauges, lambda x: [piston.linear_elevation(x, s) for s in t],
                 "linear theory (no ramp)",
                 f"wave gauges against linear theory: T = {piston.period} s, H = {piston.height} m", covered)
