"""Roll analyses of body records (numpy only): free decay, forced motion, response in regular waves.

* **Decay** (a free roll from an initial heel): extrema of ``theta(t)`` refined by a parabola through the
  three samples around each; the damped period is the mean interval between successive extrema of the
  same sign; per cycle ``k`` the logarithmic decrement ``delta_k = ln(|theta_k| / |theta_{k+2}|)`` and the
  equivalent linear damping ratio ``zeta_k = delta_k / sqrt(4 pi^2 + delta_k^2)``.
* **Forced motion** ``theta = A sin(omega t)``: the fluid moment is fitted with ``p sin + q cos``; with
  ``M = -(a44 theta'' + b44 theta' + C44 theta)``, ``a44 = (p + C44 A) / (omega^2 A)`` and
  ``b44 = -q / (omega A)`` (the same for heave and surge with C = rho g B and 0).
* **Waves**: steady roll amplitude and phase by a harmonic fit at the wave frequency, RAO = amplitude /
  (k a); and the same with the body's free roll (a damped sinusoid near its natural period) fitted
  beside it (:func:`response_with_free_transient`), which a record shorter than a few beat periods needs.
  A body free in surge that drifts meets the waves at the encounter frequency ``omega - k U`` (U its
  fitted drift speed along the waves' +x); where that slips the phase by more than
  ``ENCOUNTER_SLIP_CYCLES`` over the window, every fit of that body is made at the encounter frequency
  and its phase against the linear incident wave at the body's own track (:func:`encounter`).
* **Theory** for any surface-piercing box (``potential_flow``: eigenfunction matching, checked against the
  BEM values of docs/validation/references.md#potential-flow), circle or convex polygon (the hybrid boundary elements of
  ``potential_flow.FloatingSection``): the damped period and radiation-only decay, the forced-motion
  coefficients and the response of the free degrees of freedom in waves.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from taichi_mps.analysis.results import BodyAnalysis
from taichi_mps.analysis.signals import decay_analysis, harmonic_coefficients, translation_decay_analysis
from taichi_mps.analysis.waves import WELCH_PEAK_PERIODS, welch_cross_spectrum
from taichi_mps.expectations.bodies import body_theory
from taichi_mps.expectations.hydrostatics import equilibrium_draft, equilibrium_heel, hydrostatics, restoring_moment
from taichi_mps.geometry.outline import body_x_extent
from taichi_mps.io.files import read_bodies_csv
from taichi_mps.mps.rigid_body import mooring_matrices, spec_mooring_matrices, start_body, tension_gradients
from taichi_mps.theory.potential_flow import MODES
from taichi_mps.theory.waves import group_velocity, irregular_arrival, paddle_motion

ENCOUNTER_SLIP_CYCLES = 0.1


"""Fit a drifting body at its encounter frequency where the wave frequency's phase would slip by more
than this over the window (a harmonic fit at the wrong frequency loses about 1.6 % of the amplitude
at a slip of 0.1 cycles, half of it at 0.6)."""


def roll_coefficients(box, omega: float) -> dict:
    """a44 (kg m^2), b44 (N m s) and the wave moment per unit wave amplitude (N m / m) at ``omega``."""
    c = box.coefficients(omega)
    return {"a44": float(c.added_mass[2, 2]), "b44": float(c.damping[2, 2]), "wave_moment": float(abs(c.exciting[2]))}


def _dof_indices(free) -> list[int]:

    return [MODES.index(f) for f in MODES if f in set(free)]


def potential_flow_response(box, omega: float, free, mass: float, inertia: float, c44: float,
                            wave_amplitude: float, extra_roll_damping: float = 0.0, mooring=None) -> dict:
    """Complex amplitudes of the free degrees of freedom (``free``: any of surge, heave, roll; the others
    held) in a regular wave of ``wave_amplitude`` from ``(-omega^2 (M + A) - i omega B + C) xi = X a``.
    ``M`` = diag(mass, mass, inertia about G); ``C``: rho g B in heave, ``c44`` in roll and the heave-roll
    coupling ``-rho g B (x_G - x_W)`` (x_W the waterline's middle, 0 for a symmetric hull); ``mooring``:
    the moorings' linearised ``(K, B)`` (:func:`bodies.mooring_matrices`), added to C and B.  Returns
    {dof: complex amplitude} (m, m, rad)."""

    idx = _dof_indices(free)
    if not idx:
        return {}
    c = box.coefficients(omega)
    rgb = box.rho * box.g * 2 * box.b
    M = np.diag([mass, mass, inertia])
    C = np.zeros((3, 3))
    C[1, 1], C[2, 2] = rgb, c44
    C[1, 2] = C[2, 1] = -rgb * (box.x_g - box.waterline_centre)
    B = c.damping.copy()
    B[2, 2] += extra_roll_damping
    if mooring is not None:
        C = C + mooring[0]
        B = B + mooring[1]
    Z = -omega ** 2 * (M + c.added_mass) - 1j * omega * B + C
    sel = np.ix_(idx, idx)
    xi = np.linalg.solve(Z[sel], c.exciting[idx] * wave_amplitude)
    return {MODES[i]: complex(v) for i, v in zip(idx, xi)}


def potential_flow_roll_amplitude(box, omega: float, inertia: float, c44: float, wave_amplitude: float,
                                  extra_damping: float = 0.0, free=("roll",), mass: float = 0.0) -> float:
    """|theta| (rad) in a regular wave; roll alone (G held, the paper's case) unless ``free`` says more."""
    xi = potential_flow_response(box, omega, free, mass, inertia, c44, wave_amplitude, extra_damping)
    return abs(xi.get("roll", 0.0))


def potential_flow_decay(box, c44: float, inertia: float, dof: str = "roll", extra_damping: float = 0.0) -> dict:
    """Damped period and radiation-only decay of the free oscillation of one mode (roll with G held by
    default; ``dof="heave"`` with ``c44`` the heave stiffness ``rho g B`` and ``inertia`` the mass; a
    moored surge with the moorings' stiffness, their damping as ``extra_damping``, which the damping
    ratio then holds beside radiation's):
    ``omega = sqrt(C / (I + a(omega)))`` by the secant method on ``omega - sqrt(C / (I + a(omega)))``
    from two fixed-point iterates (a44 varies fast with omega in a tank, where the plain fixed point
    took 34 solves; the secant 5-7), damping ratio ``b / (2 sqrt(C (I + a)))``.  A box's heave does not
    couple with sway or roll (symmetry), so the one-mode form is exact for it too."""

    i = MODES.index(dof)

    def step(w):
        return math.sqrt(c44 / (inertia + box.coefficients(w).added_mass[i, i]))

    x0 = math.sqrt(c44 / inertia)
    x1 = step(x0)
    f0 = x1 - x0
    omega = x1
    for _ in range(40):
        f1 = step(x1) - x1
        if abs(f1) < 1e-7 * x1:
            omega = x1
            break
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0) if f1 != f0 else x1 + f1
        if not 0.2 * x1 < x2 < 5.0 * x1:          # a wild secant step: take the fixed-point one
            x2 = x1 + f1
        x0, f0, x1 = x1, f1, x2
        omega = x1
    c = box.coefficients(omega)
    added, damping = float(c.added_mass[i, i]), float(c.damping[i, i])
    zeta = (damping + extra_damping) / (2 * math.sqrt(c44 * (inertia + added)))
    out = {"dof": dof, "omega": omega, "period": 2 * math.pi / (omega * math.sqrt(1 - zeta ** 2)),
           "added_inertia": added, "damping": damping, "radiation_damping_ratio": zeta,
           "radiation_amplitude_ratio_per_cycle": math.exp(-2 * math.pi * zeta / math.sqrt(1 - zeta ** 2))}
    if dof == "roll":
        out.update(a44=added, b44=damping)
    return out


def _window(t, t0, t1):
    sel = np.ones(t.size, bool)
    if t0 is not None:
        sel &= t >= t0
    if t1 is not None:
        sel &= t <= t1
    return sel


def forced_motion_coefficients(t, displacement, load, omega, restoring: float, t0=None, t1=None) -> dict:
    """Added inertia and damping from a forced record: ``displacement = A sin(omega t)`` (rad or m) and
    the fluid load about the same axis; ``restoring`` the hydrostatic stiffness (C44 or rho g B)."""
    t = np.asarray(t, float)
    sel = _window(t, t0, t1)
    ap, aq, _ = harmonic_coefficients(t[sel], np.asarray(displacement)[sel], omega)
    amp = math.hypot(ap, aq)
    shift = math.atan2(aq, ap)          # displacement = A sin(omega t + shift)
    # re-express the load in the displacement's phase
    p, q, _ = harmonic_coefficients(t[sel] + shift / omega, np.asarray(load)[sel], omega)
    added = (p + restoring * amp) / (omega ** 2 * amp)
    damping = -q / (omega * amp)
    return {"amplitude": amp, "added_inertia": added, "damping": damping, "load_amplitude": math.hypot(p, q),
            "window": [float(t[sel][0]), float(t[sel][-1])]}


def response_in_waves(t, theta_deg, omega, k, wave_amplitude, t0=None, t1=None, reference=None,
                      drift: bool = False) -> dict:
    """Steady roll amplitude (deg), its phase against ``reference`` (an incident-wave record on the same
    times, if given, in periods), the RAO ``amplitude / (k a)`` (dimensionless, rad per rad) and the
    fit's ``harmonic`` (p, q of ``p sin(omega t) + q cos(omega t)``).

    ``drift``: fit a steady drift beside the harmonic, ``y ~ p sin + q cos + c + d (t - t_mid)``, for a
    motion with no restoring force (free surge: the waves' mean drift force pushes the body along, and a
    harmonic fit alone would take part of that drift for the oscillation); ``drift_per_s`` is d and
    ``mean_deg`` the mean at the window's middle ``window_middle``."""
    t = np.asarray(t, float)
    sel = _window(t, t0, t1)
    ts, y = t[sel], np.asarray(theta_deg, float)[sel]
    if drift:
        mid = 0.5 * (ts[0] + ts[-1])
        M = np.column_stack([np.sin(omega * ts), np.cos(omega * ts), np.ones_like(ts), ts - mid])
        (p, q, c, slope), *_ = np.linalg.lstsq(M, y, rcond=None)
        p, q, c = float(p), float(q), float(c)
    else:
        p, q, c = harmonic_coefficients(ts, y, omega)
    amp = math.hypot(p, q)
    out = {"amplitude_deg": amp, "mean_deg": c, "rao": math.radians(amp) / (k * wave_amplitude),
           "window": [float(ts[0]), float(ts[-1])], "harmonic": [p, q]}
    if drift:
        out.update(drift_per_s=float(slope), window_middle=float(mid))
    if reference is not None:
        rp, rq, _ = harmonic_coefficients(t[sel], np.asarray(reference)[sel], omega)
        d = (math.atan2(q, p) - math.atan2(rq, rp)) / (2 * math.pi)
        out["phase_periods"] = float(d - math.floor(d + 0.5))
    return out


def encounter(omega: float, k: float, drift_speed: float, window) -> dict | None:
    """The encounter frequency of a body drifting at ``drift_speed`` (m/s along +x, the waves' direction)
    through waves of frequency ``omega`` and wavenumber ``k``: ``omega_e = omega - k U`` (the Doppler
    shift of a crest pattern ``cos(k x - omega t)`` seen from ``x = x0 + U t``), returned with the phase
    slip ``|k U| (t1 - t0) / 2 pi`` in cycles over ``window``, or None where that slip is under
    :data:`ENCOUNTER_SLIP_CYCLES` and the wave frequency serves."""
    slip = abs(k * drift_speed) * (window[1] - window[0]) / (2 * math.pi)
    if slip <= ENCOUNTER_SLIP_CYCLES:
        return None
    omega_e = omega - k * drift_speed
    return {"drift_speed": float(drift_speed), "celerity": omega / k, "omega": float(omega_e),
            "period": 2 * math.pi / omega_e if omega_e > 0 else math.inf, "phase_slip_cycles": float(slip),
            "note": (f"the body drifts at {drift_speed * 1000:+.3g} mm/s ({drift_speed * k / omega:+.1%} of "
                     f"the wave celerity), so it meets the waves every {2 * math.pi / omega_e:.3g} s, not "
                     f"every {2 * math.pi / omega:.3g} s: its motions are fitted at that encounter period and "
                     "phased against the incident wave at its own position; potential flow is for a body "
                     "at rest on average")
            if omega_e > 0 else "the body drifts as fast as the waves travel: no steady response"}


def _transient_fit(s, y, base, omega_d, zeta):
    """Least squares of ``y`` on ``base`` plus a free oscillation ``exp(-zeta omega_n s) (r sin + u cos)
    (omega_d s)``: (coefficients, residual sum of squares)."""
    omega_n = omega_d / math.sqrt(1.0 - zeta * zeta)
    env = np.exp(-zeta * omega_n * s)
    M = np.column_stack([base, env * np.sin(omega_d * s), env * np.cos(omega_d * s)])
    coef, *_ = np.linalg.lstsq(M, y, rcond=None)
    r = y - M @ coef
    return coef, float(r @ r)


def response_with_free_transient(t, theta_deg, omega, natural_period, t0=None, t1=None, reference=None,
                                 max_damping_ratio: float = 0.4, period_range=(0.8, 1.25)) -> dict:
    """The steady response at the wave frequency with the body's own free oscillation fitted beside it.

    Once the incident waves at the body are periodic, a linear body's motion is the steady response plus a
    free oscillation left from the start-up, decaying at the body's damped natural frequency:
    ``theta = p sin(omega t) + q cos(omega t) + c + exp(-zeta omega_n s) (r sin(omega_d s) + u cos(omega_d s))``,
    ``s = t - t0``.  A plain harmonic fit (:func:`response_in_waves`) over a window shorter than the beat
    period ``1 / |1/T - 1/T_d|`` mixes the two (the paper's box: T = 0.8 s, T_d = 1.03 s, a beat of 3.6 s
    in a 10-s record).  The fit is a variable projection: for each (T_d, zeta) of a grid (T_d within
    ``period_range`` of ``natural_period``, outside half a beat of the wave frequency over the window; zeta
    from 0 to ``max_damping_ratio``) the linear coefficients by least squares, then a finer grid around the
    best pair.  The range is kept near the theory's period (MPS decays came within 4 % of it) because on
    a window under one beat a free period far off can fit the start-up as well as the right one.

    Returns amplitude_deg (steady), mean_deg, phase_periods (against ``reference``, if given),
    transient_amplitude_deg (at t0), transient_period, transient_damping_ratio, beats_in_window (the
    window's length over the beat period: under 1 the split is uncertain), the RMS residuals of the
    plain and the two-part fits, and the coefficients (p, q, c, r, u) with omega (for
    :func:`free_transient_model`).  Raises ValueError where the window holds under ``period_range[1]``
    natural periods (or the period is not finite: a body neutral in roll), or no period in the range is
    separable from the wave's."""
    t = np.asarray(t, float)
    sel = _window(t, t0, t1)
    ts, y = t[sel], np.asarray(theta_deg, float)[sel]
    s = ts - ts[0]
    length = float(s[-1])
    if not (math.isfinite(natural_period) and natural_period * period_range[1] < length):
        raise ValueError(f"the natural roll period, {natural_period:.3g} s, is not well within the "
                         f"{length:.3g}-s window")
    base = np.column_stack([np.sin(omega * ts), np.cos(omega * ts), np.ones_like(ts)])
    plain, *_ = np.linalg.lstsq(base, y, rcond=None)
    plain_rss = float(np.sum((y - base @ plain) ** 2))
    f_wave = omega / (2 * math.pi)
    gap = 0.5 / length                               # half a beat over the window, in Hz

    def allowed(period):
        return abs(1.0 / period - f_wave) >= gap

    def search(periods, zetas):
        best = None
        for T_d in periods:
            if not allowed(T_d):
                continue
            for z in zetas:
                coef, rss = _transient_fit(s, y, base, 2 * math.pi / T_d, z)
                if best is None or rss < best[0]:
                    best = (rss, T_d, z, coef)
        return best

    lo, hi = period_range
    best = search(natural_period * np.linspace(lo, hi, int(round((hi - lo) / 0.01)) + 1),
                  np.linspace(0.0, max_damping_ratio, 41))
    if best is None:
        raise ValueError(f"no natural period near {natural_period:.3g} s is separable from the wave period "
                         f"{2 * math.pi / omega:.3g} s over a {length:.3g}-s window")
    _, T_d, z, _ = best
    dT, dz = natural_period * 0.01, max_damping_ratio / 40
    best = search(np.linspace(T_d - dT, T_d + dT, 21), np.clip(np.linspace(z - dz, z + dz, 21), 0.0, 0.99))
    rss, T_d, z, coef = best
    p, q, c, r, u = (float(v) for v in coef)
    out = {"amplitude_deg": math.hypot(p, q), "mean_deg": c, "transient_amplitude_deg": math.hypot(r, u),
           "transient_period": float(T_d), "transient_damping_ratio": float(z),
           "beats_in_window": length * abs(1.0 / T_d - f_wave),
           "rms_residual_plain": math.sqrt(plain_rss / y.size), "rms_residual": math.sqrt(rss / y.size),
           "window": [float(ts[0]), float(ts[-1])], "omega": float(omega),
           "coefficients": [p, q, c, r, u]}
    if reference is not None:
        rp, rq, _ = harmonic_coefficients(ts, np.asarray(reference, float)[sel], omega)
        d = (math.atan2(q, p) - math.atan2(rq, rp)) / (2 * math.pi)
        out["phase_periods"] = float(d - math.floor(d + 0.5))
    return out


def free_transient_model(fit: dict, t) -> tuple[np.ndarray, np.ndarray]:
    """(steady part, steady part + free oscillation) of a :func:`response_with_free_transient` fit at ``t``."""
    t = np.asarray(t, float)
    p, q, c, r, u = fit["coefficients"]
    omega, omega_d, zeta = fit["omega"], 2 * math.pi / fit["transient_period"], fit["transient_damping_ratio"]
    s = t - fit["window"][0]
    steady = p * np.sin(omega * t) + q * np.cos(omega * t) + c
    env = np.exp(-zeta * omega_d / math.sqrt(1.0 - zeta * zeta) * s)
    return steady, steady + env * (r * np.sin(omega_d * s) + u * np.cos(omega_d * s))


def one_period(t, y, period, t0) -> tuple[np.ndarray, np.ndarray]:
    """The samples of ``y`` in ``[t0, t0 + period]``, with time measured from ``t0`` in periods."""
    t = np.asarray(t, float)
    sel = (t >= t0 - 1e-9) & (t <= t0 + period + 1e-9)
    return (t[sel] - t0) / period, np.asarray(y, float)[sel]


def loads_at_row_times(t, load) -> np.ndarray:
    """A load column of ``bodies.csv`` at its rows' times.

    Each row holds the load's mean over the output interval ``(t_prev, t]`` (``RigidBody.interval_load``),
    which is the load at the interval's midpoint to second order; interpolating those midpoint values
    back to the row times puts them in phase with the roll written beside them (a mean left at ``t``
    would lag by half an interval, 0.6 % of a 0.8-s wave period at the 0.01-s interval: enough to bias a
    damping fitted from forced roll)."""
    t = np.asarray(t, float)
    load = np.asarray(load, float)
    if t.size < 2:
        return load
    mid = np.empty_like(t)
    mid[0] = t[0]
    mid[1:] = 0.5 * (t[1:] + t[:-1])
    return np.interp(t, mid, load)


def analyze_bodies(run_dir, scene, start=None, end=None) -> dict[str, BodyAnalysis]:
    """Per body, its :class:`~taichi_mps.analysis.results.BodyAnalysis` (:func:`body_sections`)."""
    return {name: BodyAnalysis.from_json(entry, name=name)
            for name, entry in body_sections(run_dir, scene, start, end).items()}


def body_sections(run_dir, scene, start=None, end=None) -> dict[str, dict]:
    """Per body, the analysis its record calls for (decay, forced motion or waves), with plots
    ``roll_<body>.png`` (roll and M_B against time, with theory; not for a body that moves but never
    rolls, nor for one held in waves, which gets ``loads_<body>.png``), in waves ``moment_<body>.png`` (M_B
    over one wave period, the paper's Fig. 7) and, where
    surge or heave is free, ``motion_<body>.png`` (also, as a plain track, for a free translation that no
    decay or wave analysis covers); ``heave_<body>.png`` for a free heave decay.  Every body with a free
    degree of freedom gets its ``extremes`` (:func:`motion_extremes`)."""


    run_dir = Path(run_dir)
    waves = scene.incident_waves          # None without a wave-maker or where it only absorbs
    records = read_bodies_csv(run_dir / "bodies.csv")
    for rec in records.values():
        for column in ("Fx", "Fy", "M_B"):
            if column in rec:
                rec[column] = loads_at_row_times(rec["t"], rec[column])
    results = {}
    for spec in scene.bodies:
        rec = records.get(spec.name)
        if rec is None or rec["t"].size < 3:
            continue
        t = rec["t"]
        t1 = end if end is not None else float(t[-1])
        hydro = hydrostatics(spec, scene) if scene.water.depth is not None else {}
        entry: dict = {"hydrostatics": hydro}
        inertia = spec.body_inertia
        theory = {}
        if spec.motion is not None:
            m = spec.motion
            omega = 2 * math.pi / m.period
            t0 = start if start is not None else (m.ramp_periods + 1) * m.period
            dof = m.dof
            if dof == "roll":
                disp, load = np.radians(rec["theta_deg"] - spec.initial_roll_deg), rec["M_B"]
                restoring = hydro.get("C44", 0.0)
            elif dof == "heave":
                disp, load = rec["y"] - rec["y"][0], rec["Fy"] - rec["Fy"][0]
                restoring = scene.physics.density * scene.physics.gravity * hydro.get("waterline", 0.0)
            else:
                disp, load = rec["x"] - rec["x"][0], rec["Fx"]
                restoring = 0.0
            coeff = forced_motion_coefficients(t, disp, load, omega, restoring, t0, t1)
            entry["forced"] = {"dof": dof, "omega": omega, "restoring": restoring, **coeff}
            box = body_theory(spec, scene)
            if waves is not None:
                entry["forced"]["note"] = ("waves run too, so the load holds their exciting force beside the "
                                           "radiation load: these are not still water's added inertia and damping")
            elif box is not None:

                i = MODES.index(dof)
                c = box.coefficients(omega)
                pf = {"added_inertia": float(c.added_mass[i, i]), "damping": float(c.damping[i, i])}
                entry["forced"]["potential_flow"] = pf
                entry["forced"]["added_inertia_error"] = coeff["added_inertia"] / pf["added_inertia"] - 1
        elif "roll" in spec.free and waves is None and scene.water.depth is None:
            entry["roll_note"] = ("no roll decay analysed: the water is given as blocks, so it is not still "
                                  "at the start and the roll is not a free decay")
        elif "roll" in spec.free and waves is None:

            heel = equilibrium_heel(spec, scene)
            d = decay_analysis(t, rec["theta_deg"], equilibrium_deg=math.degrees(heel) if math.isfinite(heel) else 0.0)
            if not math.isfinite(heel):
                d["equilibrium_note"] = "no balanced heel within 80 deg with G in place: amplitudes taken about upright"
            entry["decay"] = d
            box = body_theory(spec, scene)
            if hydro and box is not None and hydro["C44"] > 0:
                theory = potential_flow_decay(box, hydro["C44"], inertia)
                entry["potential_flow"] = theory
                entry["period_error"] = d["period"] / theory["period"] - 1 if math.isfinite(d["period"]) else None
                tank_box = body_theory(spec, scene, tank=True)
                if tank_box is not None:
                    entry["potential_flow_tank"] = potential_flow_decay(tank_box, hydro["C44"], inertia)
        elif spec.free and waves is not None and waves.wave == "irregular":
            t1 = _window_end_in_open_tank(entry, spec, rec, scene, end, t1)
            entry["irregular"] = irregular_response(spec, scene, rec, start, t1, hydro, inertia)
        elif spec.free and waves is not None and waves.wave == "solitary":
            entry["waves_note"] = ("a solitary wave passes: there is no steady response, and the extremes are "
                                   "the record's")
        elif spec.free and waves is not None:

            w = waves
            piston = paddle_motion(scene)
            x = spec.gravity_centre[0]
            t0 = steady_window_start(spec, scene, start)
            t1 = _window_end_in_open_tank(entry, spec, rec, scene, end, t1)
            if t0 >= t1 - w.period:
                entry["waves_note"] = (f"no steady response: the window would start at {t0:.3g} s (the wave's "
                                       f"arrival at x = {x:.3g} m plus a period) and the record ends at {t1:.3g} s")
            else:
                a = 0.5 * w.height
                incident = np.array([piston.linear_elevation(x, s) for s in t])
                win = (t >= t0) & (t <= t1)
                omega = piston.omega
                if "surge" in spec.free:
                    drifting = response_in_waves(t, rec["x"], omega, piston.k, a, t0, t1, drift=True)
                    met = encounter(omega, piston.k, drifting["drift_per_s"], drifting["window"])
                    if met is not None:
                        entry["encounter"] = met
                        omega = met["omega"]
                        incident = np.array([piston.linear_elevation(xs, s) for xs, s in zip(rec["x"], t)])
                if omega <= 0:
                    entry["waves_note"] = entry["encounter"]["note"]
                    omega = None
                if omega is not None and "roll" in spec.free:
                    resp = response_in_waves(t, rec["theta_deg"], omega, piston.k, a, t0, t1, incident)
                    p, q, _ = harmonic_coefficients(t[win], rec["M_B"][win], omega)
                    resp["M_B_amplitude"] = math.hypot(p, q)
                    entry["waves"] = resp
                    box = body_theory(spec, scene)
                    if hydro and hydro.get("C44", 0.0) > 0:
                        # the natural period in this tank where the tank theory applies, else open water's
                        tank_box = body_theory(spec, scene, tank=True)
                        guess = tank_box if tank_box is not None else box
                        natural = (potential_flow_decay(guess, hydro["C44"], inertia)["period"] if guess is not None
                                   else 2 * math.pi * math.sqrt(inertia / hydro["C44"]))
                        try:
                            resp["free_transient"] = response_with_free_transient(
                                t, rec["theta_deg"], omega, natural, t0, t1, incident)
                        except ValueError as e:
                            resp["free_transient_note"] = f"no free roll fitted: {e}"
                    # M_B over the last whole period of the window, from an up-crossing of the roll
                    period = 2 * math.pi / omega
                    ts, th = t[win], rec["theta_deg"][win]
                    ups = ts[:-1][(th[:-1] < np.mean(th)) & (th[1:] >= np.mean(th))]
                    ups = ups[ups <= t1 - period]
                    if ups.size:
                        entry["one_period_start"] = float(ups[-1])
                for dof, column in (("surge", "x"), ("heave", "y")):
                    if omega is not None and dof in spec.free:
                        r = response_in_waves(t, rec[column], omega, piston.k, a, t0, t1, incident,
                                              drift=dof == "surge")
                        entry.setdefault("waves_translation", {})[dof] = {
                            "amplitude": r["amplitude_deg"], "mean": r["mean_deg"], "rao": r["amplitude_deg"] / a,
                            **{k: r[k] for k in ("phase_periods", "window", "harmonic", "drift_per_s",
                                                 "window_middle") if k in r}}
                mooring = spec_mooring_matrices(spec, scene)
                for key, tank in (("potential_flow", False), ("potential_flow_tank", True)):
                    if tank and "encounter" in entry:
                        continue      # the tank's form holds the body at its distance from the paddle
                    box = body_theory(spec, scene, tank=tank)
                    if hydro and box is not None:
                        gauges = [(g.name, g.x) for g in scene.gauges if g.type == "elevation"]
                        entry[key] = _theory_in_waves(box, piston, spec, inertia, hydro["C44"], a, gauges,
                                                      mooring)
        if not spec.free and spec.motion is None and waves is not None:
            if waves.wave == "regular":
                _held_body_in_waves(entry, spec, scene, rec, start, t1, hydro)
            elif waves.wave == "irregular":
                entry["irregular"] = irregular_response(spec, scene, rec, start, t1, hydro, inertia)
            else:
                entry["peak_loads"] = solitary_peak_loads(spec, scene, rec)
        if spec.motion is None and waves is None and "heave" in spec.free and hydro:
            entry["heave_decay"] = heave_decay(spec, scene, rec, hydro)
        if spec.moorings and spec.motion is None and waves is None and "surge" in spec.free and hydro:
            entry["surge_decay"] = moored_surge_decay(spec, scene, rec)
        if spec.moorings and (run_dir / "moorings.csv").is_file():
            entry["moorings"] = mooring_statistics(spec, scene, run_dir / "moorings.csv", start, t1)
        if spec.free:
            entry["extremes"] = motion_extremes(spec, rec)
        results[spec.name] = entry
        _plot_body(run_dir, spec, rec, entry, scene)
    return results


def moored_surge_decay(spec, scene, rec) -> dict:
    """Free surge of a moored body in still water, released off the moorings' equilibrium: the damped
    period and decay (:func:`translation_decay_analysis`), against potential flow with the moorings'
    linearised stiffness and damping at the start pose (``potential_flow_decay(dof="surge")``), where
    surge is the only free degree of freedom (a box's surge couples with its roll, and the one-mode form
    holds only with the roll held).  The equilibrium the moorings pull it to is ``x0 + F_x / K_xx``."""

    body = start_body(spec, scene)
    K, B = mooring_matrices(body)
    kxx = float(K[0, 0])
    if kxx <= 0:
        return {"note": "the moorings give no surge stiffness at the start pose (slack lines): no decay to analyse"}
    x_eq = float(rec["x"][0] + body.mooring_force()[0] / kxx)
    offset = float(rec["x"][0] - x_eq)
    if abs(offset) < 0.1 * scene.spacing:
        return {"released_at_equilibrium": True, "initial_offset": offset, "equilibrium_theory": x_eq}
    d = translation_decay_analysis(rec["t"], rec["x"], 0.1 * abs(offset), start=1 if offset > 0 else -1)
    d.update(initial_offset=offset, equilibrium_theory=x_eq, mooring_stiffness=kxx, mooring_damping=float(B[0, 0]))
    box = body_theory(spec, scene)
    if box is None:
        return d
    if list(spec.free) != ["surge"]:
        d["potential_flow_note"] = ("surge couples with the free " + ", ".join(f for f in spec.free if f != "surge")
                                    + ": the one-mode potential-flow decay is given with surge alone free")
        return d
    theory = potential_flow_decay(box, kxx, spec.body_mass, dof="surge", extra_damping=float(B[0, 0]))
    d["potential_flow"] = theory
    if d["periods"]:
        d["first_period_error"] = d["periods"][0] / theory["period"] - 1
        d["period_error"] = d["period"] / theory["period"] - 1
    return d


def mooring_statistics(spec, scene, path, start=None, end=None) -> dict:
    """Per line of ``moorings.csv``: the mean, least and greatest tension, the share of rows it was slack
    and, in regular waves, over the body's steady window the tension's first harmonic at the wave
    frequency (its amplitude and the mean over whole periods)."""

    rows = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["body"] == spec.name:
                rows.setdefault(int(row["line"]), []).append((float(row["t"]), float(row["tension"])))
    out = {}
    w = scene.incident_waves
    theory = _tension_theory(spec, scene) if w is not None and w.wave == "regular" else {}
    for j, samples in sorted(rows.items()):
        t, tension = (np.array(v) for v in zip(*samples))
        sel = np.ones(t.size, dtype=bool)
        if start is not None:
            sel &= t >= start
        if end is not None:
            sel &= t <= end
        if not sel.any():
            continue
        tw, Tw = t[sel], tension[sel]
        line = spec.moorings[j]
        entry = {"anchor": list(line.anchor), "mean": float(np.mean(Tw)), "min": float(np.min(Tw)),
                 "max": float(np.max(Tw)), "slack_fraction": float(np.mean(Tw <= 0.0)), "window": [float(tw[0]), float(tw[-1])]}
        if w is not None and w.wave == "regular":
            t0 = steady_window_start(spec, scene, start)
            win = (t >= t0) & (t <= (end if end is not None else t[-1]))
            if np.sum(win) > 8 and t[win][-1] - t[win][0] >= w.period:
                p, q, mean = harmonic_coefficients(t[win], tension[win], 2 * math.pi / w.period)
                entry["waves"] = {"amplitude": math.hypot(p, q), "mean": mean,
                                  "window": [float(t[win][0]), float(t[win][-1])]}
                entry["waves"].update(theory.get(j, {}))
        out[str(j)] = entry
    return out


def _tension_theory(spec, scene) -> dict:
    """Per mooring line (by index), potential flow's first-harmonic tension in the scene's regular waves:
    a spring stretched along itself by the fairlead's linear motion, ``(k + i omega c) e . (xi_G +
    xi_roll x r)`` (``e`` the line's direction and ``r`` the fairlead off G at the start pose), a
    catenary's tension gradient in the pose times the motion, ``dT/dq . xi``; in open water and in the
    tank where that form applies; a line that goes slack is beyond it."""

    if not spec.free or spec.motion is not None or scene.water.depth is None:
        return {}
    body = start_body(spec, scene)
    mooring = mooring_matrices(body)
    gradients = tension_gradients(body) if any(line.type == "catenary" for line in spec.moorings) else None
    piston = paddle_motion(scene)
    hydro = hydrostatics(spec, scene)
    out = {j: {} for j in range(len(spec.moorings))}
    for key, tank in (("potential_flow", False), ("potential_flow_tank", True)):
        box = body_theory(spec, scene, tank=tank)
        if box is None:
            continue
        xi = potential_flow_response(box, piston.omega, spec.free, spec.body_mass, spec.body_inertia, hydro["C44"],
                                     0.5 * scene.wavemaker.height, mooring=mooring)
        roll = xi.get("roll", 0.0)
        motion = np.array([xi.get("surge", 0.0), xi.get("heave", 0.0), roll])
        for j, (line, now) in enumerate(zip(spec.moorings, body.mooring_lines())):
            if line.type == "catenary":
                out[j][key] = float(abs(gradients[j] @ motion))
                continue
            px, py = now["fairlead"]
            ex, ey = (px - line.anchor[0]) / now["length"], (py - line.anchor[1]) / now["length"]
            rx, ry = px - body.state[0], py - body.state[1]
            stretch = ex * (xi.get("surge", 0.0) - ry * roll) + ey * (xi.get("heave", 0.0) + rx * roll)
            out[j][key] = float(abs((line.stiffness + 1j * piston.omega * line.damping) * stretch))
    return out


def _window_end_in_open_tank(entry, spec, rec, scene, end, t1) -> float:
    """The end of a body's window in waves: ``t1``, or, where no ``end`` was asked for, when the body reached
    the beach's toe or a sponge (:func:`open_tank_left`), with a ``window_end_note`` saying so."""
    left = open_tank_left(spec, rec, scene)
    if end is None and left is not None and left[1] < t1:
        t1 = left[1]
        where = ("the beach's toe, where the depth starts to change" if left[0] == "beach" else
                 f"the {left[0]}, where the water it moves in is damped")
        entry["window_end_note"] = f"the body reached {where}, at {t1:.3g} s: the steady window ends there"
    return t1


def _potential_flow_gains(box, frequencies, free, mass, inertia, c44, mooring=None) -> list:
    """Per frequency (Hz), potential flow's ``|xi| / a`` of each free degree of freedom (roll in degrees per
    m of wave amplitude, surge and heave in m per m; ``mooring`` as in :func:`potential_flow_response`)."""
    return [{dof: abs(v) * (180.0 / math.pi if dof == "roll" else 1.0)
             for dof, v in potential_flow_response(box, 2 * math.pi * fj, free, mass, inertia, c44, 1.0,
                                                   mooring=mooring).items()}
            for fj in frequencies]


#: the Welch bins an irregular-sea transfer function is given at: inside the band, where the incident
#: wave's density is at least this fraction of its peak
IRREGULAR_BIN_FRACTION = 0.02


def irregular_response(spec, scene, rec, start, t1, hydro, inertia, curve_points: int = 32) -> dict:
    """A body in an irregular sea: per free degree of freedom (for a held body: per load, Fx, Fy, M_B) its
    significant amplitude (twice the standard deviation: roll in degrees, surge and heave in m, surge
    without its linear drift, loads in N/m and N m/m) and its transfer function ``H(f) = S_{eta y}(f) /
    S_{eta eta}(f)`` against linear theory's incident wave at G (the paddle's components travelled to
    x_G, so no reflection from the body or the tank is in it), with the coherence ``|S_{eta y}|^2 /
    (S_{eta eta} S_{yy})`` of each Welch bin (segments of eight peak periods,
    :data:`analysis.WELCH_PEAK_PERIODS`) in the band where the incident density is at least
    :data:`IRREGULAR_BIN_FRACTION` of its peak.  Beside them potential flow's ``|xi| / a`` (a held body:
    its exciting loads per unit wave amplitude) at the same frequencies, open water and in the tank where
    that form applies, and the significant amplitude it gives in the same incident wave,
    ``2 sqrt(sum |xi/a|^2 S_{eta eta} df)`` over those bins, and its gains on ``curve_points``
    frequencies evenly over the bins' range (``curve``, for the plot: a resonance is narrower than a Welch
    bin).  The window runs from the sea's arrival at G (:func:`analysis.irregular_arrival`) to ``t1``."""

    motion = paddle_motion(scene)
    x = spec.gravity_centre[0]
    t = rec["t"]
    t0 = start if start is not None else irregular_arrival(motion, x)
    win = (t >= t0) & (t <= t1)
    out = {"window": [float(t0), float(t1)]}
    if win.sum() < 16 or t1 - t0 < 4 * motion.period:
        out["note"] = (f"no record of the established sea at G: it arrives at about {t0:.3g} s and the window "
                       f"ends at {t1:.3g} s")
        return out
    ts = t[win]
    incident = motion.linear_elevation(x, ts)
    segment = WELCH_PEAK_PERIODS * motion.period
    f, s_ee = welch_cross_spectrum(ts, incident, incident, segment)
    s_ee = s_ee.real
    band = (f >= motion.frequencies[0] - motion.df) & (f <= motion.frequencies[-1] + motion.df)
    bins = band & (s_ee >= IRREGULAR_BIN_FRACTION * s_ee[band].max())
    out["frequencies"] = f[bins].tolist()
    out["incident_density"] = s_ee[bins].tolist()
    out["significant_height_incident"] = 4.0 * float(np.std(incident))
    if spec.free:
        series = {dof: (column, "deg per m" if dof == "roll" else "m per m")
                  for dof, column in (("surge", "x"), ("heave", "y"), ("roll", "theta_deg")) if dof in spec.free}
    else:
        series = {column: (column, "N m/m per m" if column == "M_B" else "N/m per m") for column, _ in LOADS}

    mooring = spec_mooring_matrices(spec, scene)

    def gains(box, frequencies):
        if spec.free:
            return _potential_flow_gains(box, frequencies, spec.free, spec.body_mass, inertia, hydro["C44"],
                                         mooring)
        exciting = [box.coefficients(2 * math.pi * fj).exciting for fj in frequencies]
        return [{column: abs(x[MODES.index(dof)]) for column, dof in LOADS} for x in exciting]

    forms, curves = {}, {}
    fine = np.linspace(f[bins][0], f[bins][-1], curve_points) if curve_points > 1 else np.zeros(0)
    for key, tank in (("potential_flow", False), ("potential_flow_tank", True)):
        box = body_theory(spec, scene, tank=tank) if hydro else None
        if box is not None:
            forms[key] = gains(box, f[bins])
            curves[key] = gains(box, fine)
    df = f[1] - f[0]
    for name, (column, unit) in series.items():
        y = np.asarray(rec[column], float)[win]
        if name == "surge":
            y = y - np.polyval(np.polyfit(ts, y, 1), ts)
        _, s_ey = welch_cross_spectrum(ts, incident, y, segment)
        _, s_yy = welch_cross_spectrum(ts, y, y, segment)
        h = s_ey[bins] / s_ee[bins]
        entry = {"significant_amplitude": 2.0 * float(np.std(y)), "transfer": np.abs(h).tolist(),
                 "transfer_unit": unit,
                 "coherence": (np.abs(s_ey[bins]) ** 2 / (s_ee[bins] * s_yy.real[bins])).tolist()}
        for key, form in forms.items():
            gain = np.array([g[name] for g in form])
            entry[key] = {"transfer": gain.tolist(),
                          "significant_amplitude": 2.0 * float(np.sqrt(np.sum(gain ** 2 * s_ee[bins]) * df))}
            if fine.size:
                entry[key]["curve"] = {"f": fine.tolist(), "transfer": [g[name] for g in curves[key]]}
        out[name] = entry
    return out


def significant_response(box, motion, free, mass, inertia, c44, points: int = 16, mooring=None) -> dict:
    """Potential flow's significant amplitude (twice the standard deviation) of each free degree of freedom
    in an irregular sea's target spectrum: ``2 sqrt(sum |xi(f)/a|^2 S(f) df)`` on ``points`` frequencies
    evenly over the sea's band (roll in degrees, surge and heave in m)."""
    f = np.linspace(motion.frequencies[0], motion.frequencies[-1], points)
    weights = motion.spectrum(f) * (f[1] - f[0])
    gains = _potential_flow_gains(box, f, free, mass, inertia, c44, mooring)
    return {dof: 2.0 * math.sqrt(sum(g[dof] ** 2 * w for g, w in zip(gains, weights))) for dof in gains[0]}


def _plot_transfer(run_dir, spec, r):
    """``transfer_<body>.png``: each free motion's transfer function in an irregular sea (the marker's
    shade its coherence) against potential flow's, open water and in the tank."""
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    dofs = [d for d in ("surge", "heave", "roll", "Fx", "Fy", "M_B") if d in r]
    fig, axes = plt.subplots(len(dofs), 1, figsize=(7.5, 2.6 * len(dofs) + 0.6), sharex=True, squeeze=False)
    f = np.asarray(r["frequencies"])
    for ax, dof in zip(axes[:, 0], dofs):
        e = r[dof]
        ax.plot(f, e["transfer"], color="C0", lw=1.0)
        ax.scatter(f, e["transfer"], c=e["coherence"], cmap="Blues", vmin=0.0, vmax=1.0, edgecolors="C0",
                   zorder=3, label=f"{spec.name}: measured (shade: coherence)")
        top = max(e["transfer"])
        for key, style, what in (("potential_flow", "k--", "potential flow, open water"),
                                 ("potential_flow_tank", "k:", "potential flow, this tank")):
            if key in e:
                curve = e[key].get("curve", {"f": f, "transfer": e[key]["transfer"]})
                if key == "potential_flow":
                    top = max(top, max(curve["transfer"]))
                elif max(curve["transfer"]) > 1.2 * top:
                    what += " (clipped: its radiation-damped resonances)"
                ax.plot(curve["f"], curve["transfer"], style, lw=1.0, label=what)
        ax.set_ylim(0.0, 1.2 * top if top > 0 else None)
        ax.set_ylabel(f"{dof} ({e['transfer_unit']})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("f (Hz)")
    fig.suptitle(f"{spec.name} in an irregular sea: transfer functions, window "
                 f"{r['window'][0]:.3g}-{r['window'][1]:.3g} s")
    fig.tight_layout()
    fig.savefig(run_dir / f"transfer_{spec.name}.png", dpi=110)
    plt.close(fig)


def open_tank_left(spec, rec, scene):
    """(what, time) at which a body's outline first reaches over the beach's toe or into a sponge layer
    that it was clear of at the start of its record (``bodies.csv``), or None.  A body that drifts there
    leaves the constant depth that the incident wave and the theory assume (over the slope the waves
    shoal), or moves in water whose velocity the layer damps (eq. 21)."""

    lo, hi = body_x_extent(spec, rec["x"], rec["y"], rec["theta_deg"])
    zones = [(f"{sp.side} sponge", hi > scene.tank.length - sp.length if sp.side == "right" else lo < sp.length)
             for sp in scene.sponges if sp.strength > 0]
    if scene.beach is not None:
        zones.append(("beach", hi > scene.beach.start))
    first = None
    for what, inside in zones:
        if inside[0] or not inside.any():
            continue
        t = float(rec["t"][np.argmax(inside)])
        if first is None or t < first[1]:
            first = (what, t)
    return first


LOADS = (("Fx", "surge"), ("Fy", "heave"), ("M_B", "roll"))


"""The ``bodies.csv`` load columns and the potential-flow modes they answer to."""


def steady_window_start(spec, scene, start=None) -> float:
    """Where a body's steady window in regular waves starts: ``start`` where given, else the wave's
    arrival at G (the ramp, then the group velocity from the paddle) plus a period."""

    if start is not None:
        return start
    w = scene.wavemaker
    arrival = paddle_motion(scene).ramp_time + spec.gravity_centre[0] / group_velocity(
        w.period, scene.water.depth, scene.physics.gravity)
    return arrival + w.period


def _held_body_in_waves(entry, spec, scene, rec, start, t1, hydro):
    """A body held in regular waves: the wave loads on it, ``wave_loads`` {Fx, Fy, M_B: amplitude (N/m or
    N m/m), mean and phase against the linear incident wave at G, in periods}, from a harmonic fit over
    the window from the wave's arrival at G plus a period; beside them potential flow's exciting loads
    (``potential_flow["exciting"]``, open water, and ``potential_flow_tank["exciting"]`` where the tank
    form applies: the diffraction loads on the held hull, docs/validation/references.md's wave moment for the box)."""

    w = scene.wavemaker
    piston = paddle_motion(scene)
    x = spec.gravity_centre[0]
    t0 = steady_window_start(spec, scene, start)
    if t0 >= t1 - w.period:
        entry["waves_note"] = (f"no steady wave loads: the window would start at {t0:.3g} s (the wave's arrival "
                               f"at x = {x:.3g} m plus a period) and the record ends at {t1:.3g} s")
        return
    a = 0.5 * w.height
    t = rec["t"]
    incident = np.array([piston.linear_elevation(x, s) for s in t])
    loads = {}
    for column, _ in LOADS:
        r = response_in_waves(t, rec[column], piston.omega, piston.k, a, t0, t1, incident)
        loads[column] = {"amplitude": r["amplitude_deg"], "mean": r["mean_deg"], "phase_periods": r["phase_periods"],
                         "per_wave_amplitude": r["amplitude_deg"] / a}
    entry["wave_loads"] = {"window": [float(t0), float(t1)], **loads}
    if not hydro:
        return

    for key, tank in (("potential_flow", False), ("potential_flow_tank", True)):
        box = body_theory(spec, scene, tank=tank)
        if box is None:
            continue
        c = box.coefficients(piston.omega)
        scale = max(abs(c.exciting[0]), abs(c.exciting[1])) * max(spec.extent) * a
        theory = {}
        for column, mode in LOADS:
            v = c.exciting[MODES.index(mode)] * a
            if abs(v) <= 1e-9 * scale:            # a circle's moment about its centre: none, and no phase
                theory[column] = {"amplitude": 0.0, "phase_periods": None}
                continue
            lag = (np.angle(v) - piston.k * box.x_g) / (2 * math.pi)
            theory[column] = {"amplitude": float(abs(v)), "phase_periods": float(-lag + math.floor(lag + 0.5))}
        entry.setdefault(key, {})["exciting"] = theory


def solitary_peak_loads(spec, scene, rec) -> dict:
    """A held body's loads as a solitary wave passes: per load (Fx, Fy, M_B) the largest rise and fall
    from its level before the wave (the median over the record from 0.2 s, past the start-up, to the
    arrival of the wave's front at G: 3.8 / kappa ahead of the crest), with their times (from 0.2 s), and
    that level."""

    motion = paddle_motion(scene)
    t = rec["t"]
    front = motion.front_arrival(spec.gravity_centre[0])
    before = (t >= 0.2) & (t < front)
    out = {}
    for column, _ in LOADS:
        y = rec[column]
        level = float(np.median(y[before])) if before.any() else float(y[0])
        d = np.where(t >= 0.2, y - level, 0.0)            # the first 0.2 s are the start-up's
        hi, lo = int(np.argmax(d)), int(np.argmin(d))
        out[column] = {"level": level, "rise": float(d[hi]), "t_rise": float(t[hi]),
                       "fall": float(d[lo]), "t_fall": float(t[lo])}
    return out


def motion_extremes(spec, rec) -> dict:
    """Per free degree of freedom, the least and greatest value over the record and when each came:
    surge and heave as the excursion from the start (m), roll as the angle itself (degrees, an initial
    heel included): the record of any motion, a bore striking a body included, where no decay or wave
    analysis applies."""
    t = rec["t"]
    out = {}
    for dof, column in (("surge", "x"), ("heave", "y"), ("roll", "theta_deg")):
        if dof in spec.free:
            d = rec[column] - (rec[column][0] if dof != "roll" else 0.0)
            lo, hi = int(np.argmin(d)), int(np.argmax(d))
            out[dof] = {"min": float(d[lo]), "t_min": float(t[lo]), "max": float(d[hi]), "t_max": float(t[hi])}
    return out


def _keel_height(spec, y_g):
    """Height of the upright body's keel for its centre of gravity at ``y_g`` (G keeps its height above it)."""
    return y_g - (spec.gravity_centre[1] - spec.keel)


def heave_decay(spec, scene, rec, hydro) -> dict:
    """Free heave of a body released off its equilibrium draft in still water: the damped period and
    decay (``translation_decay_analysis``: no reference level needed, since the discretisation moves
    the equilibrium by a fraction of a spacing), against potential flow at the equilibrium draft
    (``potential_flow_decay(dof="heave")``, stiffness ``rho g B``).  Released within a quarter spacing
    of its floating draft, only the draft it settles at (the mean over the record's last quarter, at
    most 1 s) is reported.  A body denser than the water sinks, and then its final keel height is
    reported instead."""

    Hb = spec.extent[1]
    rho, g = scene.physics.density, scene.physics.gravity
    draft = equilibrium_draft(spec, scene)
    if draft >= Hb:
        return {"sinks": True, "equilibrium_draft": draft, "final_keel_height": float(_keel_height(spec, rec["y"][-1]))}
    y_eq = spec.gravity_centre[1] + (hydro["placed_draft"] - draft)
    offset = float(rec["y"][0] - y_eq)
    if abs(offset) < 0.25 * scene.spacing:
        # released at its floating draft: what heave there is comes from the roll (twice its frequency)
        # or the start-up, not a free heave decay
        t = rec["t"]
        last = t >= t[-1] - min(1.0, 0.25 * (t[-1] - t[0]))
        settled = float(np.mean(rec["y"][last]))
        return {"sinks": False, "released_at_equilibrium": True, "initial_offset": offset, "period": math.nan,
                "equilibrium_theory": y_eq, "equilibrium_draft": draft, "extrema_t": [], "extrema": [],
                "equilibrium_draft_measured": draft - (settled - y_eq)}
    d = translation_decay_analysis(rec["t"], rec["y"], 0.1 * abs(offset), start=-1 if offset < 0 else 1)
    d.update(sinks=False, initial_offset=offset, equilibrium_theory=y_eq, equilibrium_draft=draft)
    if math.isfinite(d["equilibrium"]):
        d["equilibrium_draft_measured"] = draft - (d["equilibrium"] - y_eq)
    box = body_theory(spec, scene)
    if box is not None:
        theory = potential_flow_decay(box, rho * g * hydro["waterline"], spec.body_mass, dof="heave")
        d["potential_flow"] = theory
        if math.isfinite(d["period"]):
            d["period_error"] = d["period"] / theory["period"] - 1
    return d


def _theory_in_waves(box, piston, spec, inertia: float, c44: float, a: float, gauges=(), mooring=None) -> dict:
    """Amplitudes, RAOs and phases (against the incident wave at G) of the free DOFs by potential flow
    (with the moorings' linearised ``mooring`` matrices where moored); in a tank also the wave heights at
    the elevation ``gauges`` ((name, x) pairs) outside the body."""
    xi = potential_flow_response(box, piston.omega, spec.free, spec.body_mass, inertia, c44, a, mooring=mooring)
    theory = {"free": list(spec.free)}
    for dof, v in xi.items():
        lag = (np.angle(v) - piston.k * box.x_g) / (2 * math.pi)     # behind the wave at G
        phase = float(-lag + math.floor(lag + 0.5))
        if dof == "roll":
            amp = abs(v)
            theory.update(amplitude_deg=math.degrees(amp), rao=amp / (piston.k * a), phase_periods=phase,
                          M_B_amplitude=inertia * piston.omega ** 2 * amp)
        else:
            theory.update({f"{dof}_amplitude": abs(v), f"{dof}_rao": abs(v) / a, f"{dof}_phase_periods": phase})
    if box.paddle_distance is not None:

        c = box.coefficients(piston.omega)
        theory["paddle_distance"] = box.paddle_distance
        theory["transmission_body_held"] = float(c.transmission)
        # the wave past the free body: the held body's plus what its motion radiates that way
        w = piston.omega
        right = c.outgoing_right[3] * a + sum(c.outgoing_right[MODES.index(d)] * (-1j * w) * v for d, v in xi.items())
        theory["transmission"] = float(abs(1j * w / box.g * right) / a)
        velocities = [-1j * w * xi.get(d, 0.0) for d in MODES]
        heights = {}
        for name, x in gauges:
            s = x - spec.center[0]
            if -box.paddle_distance <= s <= -box.b or s >= box.b:
                heights[name] = 2 * abs(box.tank_elevation(c, s, velocities, a))
        if heights:
            theory["gauge_heights"] = heights
    return theory


def _plot_body(run_dir, spec, rec, entry, scene):
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    t = rec["t"]
    if "frequencies" in entry.get("irregular", {}):
        _plot_transfer(run_dir, spec, entry["irregular"])
    if "waves_translation" in entry:
        _plot_translations(run_dir, spec, rec, entry, scene)
    elif "heave_decay" not in entry and {"surge", "heave"} & set(spec.free):
        _plot_track(run_dir, spec, rec)
    if "heave_decay" in entry:
        _plot_heave(run_dir, spec, rec, entry["heave_decay"], scene)
    if "wave_loads" in entry:
        _plot_loads(run_dir, spec, rec, entry, scene)
        (run_dir / f"roll_{spec.name}.png").unlink(missing_ok=True)   # held in waves: its roll is its placement
        return
    rolls = "roll" in spec.free or (spec.motion is not None and spec.motion.dof == "roll")
    if not rolls and (spec.free or spec.motion is not None):
        (run_dir / f"roll_{spec.name}.png").unlink(missing_ok=True)   # an earlier analysis's, if any
        return                                   # moves, but never rolls: a flat roll plot says nothing
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5.6), sharex=True)
    a1.plot(t, rec["theta_deg"], lw=1.3, label=f"{spec.name}: roll")
    pf = entry.get("potential_flow", {})
    if "decay" in entry and "radiation_amplitude_ratio_per_cycle" in pf:
        th0 = spec.initial_roll_deg
        env = abs(th0) * pf["radiation_amplitude_ratio_per_cycle"] ** (t / pf["period"])
        a1.plot(t, env, "k--", lw=0.8, label="radiation damping only (potential flow)")
        a1.plot(t, -env, "k--", lw=0.8)
    if "waves" in entry and "amplitude_deg" in pf:
        w0 = entry["waves"]["window"][0]
        a1.axhline(pf["amplitude_deg"], color="k", ls="--", lw=0.8, label=f"potential flow +-{pf['amplitude_deg']:.2f} deg")
        a1.axhline(-pf["amplitude_deg"], color="k", ls="--", lw=0.8)
        a1.axvline(w0, color="0.6", lw=0.8)
        fit = entry["waves"].get("free_transient")
        if fit is not None:
            tw = t[(t >= fit["window"][0]) & (t <= fit["window"][1])]
            steady, model = free_transient_model(fit, tw)
            a1.plot(tw, model, color="k", lw=0.6, alpha=0.7,
                    label=f"fit: steady + free roll (T_d {fit['transient_period']:.3g} s)")
            a1.plot(tw, steady, color="C2", lw=0.9, ls=":", label=f"steady part, +-{fit['amplitude_deg']:.2f} deg")
    a1.set_ylabel("roll (deg)")
    a1.grid(alpha=0.3)
    a1.legend(fontsize=8, loc="upper right")
    a2.plot(t, rec["M_B"], lw=1.0, color="C3", label="M_B, fluid moment about G")
    if "hydrostatics" in entry and entry["hydrostatics"]:

        ref = [-restoring_moment(spec, scene, math.radians(v)) for v in rec["theta_deg"]]
        a2.plot(t, ref, "k:", lw=0.8, label="hydrostatic restoring moment (G in place)")
    a2.set_ylabel("moment (N m / m)")
    a2.set_xlabel("t (s)")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=8, loc="upper right")
    fig.suptitle(f"{spec.name}: roll and buoyancy restoring moment")
    fig.tight_layout()
    fig.savefig(run_dir / f"roll_{spec.name}.png", dpi=110)
    plt.close(fig)
    if "one_period_start" in entry and scene.wavemaker is not None:
        T = entry["encounter"]["period"] if "encounter" in entry else scene.wavemaker.period
        ph, mb = one_period(t, rec["M_B"], T, entry["one_period_start"])
        _, th = one_period(t, rec["theta_deg"], T, entry["one_period_start"])
        fig, ax = plt.subplots(figsize=(6.5, 3.8))
        ax.plot(ph, mb, lw=1.3, color="C3", label="M_B")
        if "M_B_amplitude" in pf:
            s = np.linspace(0, 1, 101)
            ax.plot(s, -pf["M_B_amplitude"] * np.sin(2 * math.pi * s), "k--", lw=0.8,
                    label=f"potential flow, amplitude {pf['M_B_amplitude']:.2f} N m")
        ax2 = ax.twinx()
        ax2.plot(ph, th, lw=0.9, color="C0", alpha=0.7, label="roll")
        ax2.set_ylabel("roll (deg)")
        ax.set_xlabel("t / T from a roll up-crossing")
        ax.set_ylabel("M_B (N m / m)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper left")
        fig.suptitle(f"{spec.name}: buoyancy restoring moment over one wave period (Fig. 7)")
        fig.tight_layout()
        fig.savefig(run_dir / f"moment_{spec.name}.png", dpi=110)
        plt.close(fig)


def _steady_translation(r, omega, tw):
    """The fitted steady motion of a ``waves_translation`` entry at the window's times ``tw``: its mean,
    drift and harmonic."""
    p, q = r["harmonic"]
    trend = r["mean"] + r.get("drift_per_s", 0.0) * (tw - r.get("window_middle", 0.0))
    return trend + p * np.sin(omega * tw) + q * np.cos(omega * tw)


def _plot_translations(run_dir, spec, rec, entry, scene):
    """``motion_<body>.png``: each free translation in waves (surge, heave) about its mean over the
    steady window, the harmonic fitted there and the potential-flow amplitudes (open water, and the tank
    where that form applies)."""
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    t = rec["t"]
    dofs = list(entry["waves_translation"])
    omega = entry["encounter"]["omega"] if "encounter" in entry else 2 * math.pi / scene.wavemaker.period
    fig, axes = plt.subplots(len(dofs), 1, figsize=(9, 2.9 * len(dofs) + 0.6), sharex=True, squeeze=False)
    for ax, dof in zip(axes[:, 0], dofs):
        r = entry["waves_translation"][dof]
        y = rec["x" if dof == "surge" else "y"]
        w0, w1 = r["window"]
        ax.plot(t, (y - r["mean"]) * 1000, lw=1.3, label=f"{spec.name}: {dof} about its steady mean")
        tw = t[(t >= w0) & (t <= w1)]
        fit = _steady_translation(r, omega, tw)
        label = f"steady fit, +-{r['amplitude'] * 1000:.3g} mm"
        if "drift_per_s" in r:
            label += f", drifting {r['drift_per_s'] * 1000:+.3g} mm/s"
        ax.plot(tw, (fit - r["mean"]) * 1000, color="k", lw=0.7, alpha=0.8, label=label)
        ax.axvline(w0, color="0.6", lw=0.8)
        for key, style, what in (("potential_flow", "--", "potential flow"),
                                 ("potential_flow_tank", ":", "potential flow in this tank")):
            amp = entry.get(key, {}).get(f"{dof}_amplitude")
            if amp is not None:
                ax.axhline(amp * 1000, color="k", ls=style, lw=0.8, label=f"{what} +-{amp * 1000:.3g} mm")
                ax.axhline(-amp * 1000, color="k", ls=style, lw=0.8)
        ax.set_ylabel(f"{dof} (mm)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel("t (s)")
    title = f"{spec.name}: motion in waves (T = {scene.wavemaker.period:.3g} s"
    if "encounter" in entry:
        title += f", met every {entry['encounter']['period']:.3g} s as it drifts"
    fig.suptitle(title + ")")
    fig.tight_layout()
    fig.savefig(run_dir / f"motion_{spec.name}.png", dpi=110)
    plt.close(fig)


def _plot_loads(run_dir, spec, rec, entry, scene):
    """``loads_<body>.png`` for a body held in waves: Fx, Fy and M_B, the harmonic fitted over the window
    and potential flow's exciting-load amplitudes about the fitted mean."""
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    t = rec["t"]
    w0, w1 = entry["wave_loads"]["window"]
    omega = 2 * math.pi / scene.wavemaker.period
    fig, axes = plt.subplots(3, 1, figsize=(9, 7.6), sharex=True)
    units = {"Fx": "N / m", "Fy": "N / m", "M_B": "N m / m"}
    for ax, (column, _) in zip(axes, LOADS):
        r = entry["wave_loads"][column]
        ax.plot(t, rec[column], lw=1.0, label=f"{spec.name}: {column}")
        tw = t[(t >= w0) & (t <= w1)]
        p, q, c = harmonic_coefficients(tw, rec[column][(t >= w0) & (t <= w1)], omega)
        ax.plot(tw, p * np.sin(omega * tw) + q * np.cos(omega * tw) + c, "k", lw=0.7,
                label=f"harmonic fit, +-{r['amplitude']:.3g}")
        for key, style, what in (("potential_flow", "--", "potential flow"),
                                 ("potential_flow_tank", ":", "potential flow in this tank")):
            th = entry.get(key, {}).get("exciting", {}).get(column)
            if th is not None:
                ax.hlines([r["mean"] + th["amplitude"], r["mean"] - th["amplitude"]], w0, w1, colors="k",
                          linestyles=style, lw=0.8, label=f"{what} +-{th['amplitude']:.3g}")
        ax.axvline(w0, color="0.6", lw=0.8)
        ax.set_ylabel(f"{column} ({units[column]})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(f"{spec.name}: wave loads, held (T = {scene.wavemaker.period:.3g} s)")
    fig.tight_layout()
    fig.savefig(run_dir / f"loads_{spec.name}.png", dpi=110)
    plt.close(fig)


def _plot_track(run_dir, spec, rec):
    """``motion_<body>.png`` where no wave or decay analysis covers a free translation (water given as
    blocks, a bore striking the body): surge and heave from the start, and the roll where it is free."""
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    t = rec["t"]
    rows = [(dof, col) for dof, col in (("surge", "x"), ("heave", "y"), ("roll", "theta_deg")) if dof in spec.free]
    fig, axes = plt.subplots(len(rows), 1, figsize=(9, 2.4 * len(rows) + 0.6), sharex=True, squeeze=False)
    for ax, (dof, col) in zip(axes[:, 0], rows):
        if dof == "roll":
            ax.plot(t, rec[col], lw=1.2, label=f"{spec.name}: roll")
        else:
            ax.plot(t, (rec[col] - rec[col][0]) * 1000, lw=1.2, label=f"{spec.name}: {dof} from the start")
        ax.set_ylabel(f"{dof} ({'deg' if dof == 'roll' else 'mm'})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle(f"{spec.name}: motion")
    fig.tight_layout()
    fig.savefig(run_dir / f"motion_{spec.name}.png", dpi=110)
    plt.close(fig)


def _plot_heave(run_dir, spec, rec, d, scene):
    """``heave_<body>.png``: the heave about the equilibrium of hydrostatics, the turning points the
    decay analysis used and the radiation-only envelope; the vertical fluid force against the weight."""
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    t = rec["t"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5.6), sharex=True)
    if d.get("sinks"):
        a1.plot(t, _keel_height(spec, rec["y"]) * 1000, lw=1.3, label=f"{spec.name}: keel height above the floor")
        a1.set_ylabel("keel (mm)")
        title = f"{spec.name}: sinks (equilibrium draft {d['equilibrium_draft']:.3g} m exceeds its height)"
    else:
        y_eq = d["equilibrium_theory"]
        a1.plot(t, (rec["y"] - y_eq) * 1000, lw=1.3, label=f"{spec.name}: heave about the hydrostatic equilibrium")
        if d["extrema_t"]:
            a1.plot(d["extrema_t"], (np.asarray(d["extrema"]) - y_eq) * 1000, "o", ms=3, color="C1",
                    label="turning points (decay analysis)")
        pf = d.get("potential_flow")
        if pf is not None and abs(d["initial_offset"]) > 0:
            env = abs(d["initial_offset"]) * pf["radiation_amplitude_ratio_per_cycle"] ** (t / pf["period"]) * 1000
            a1.plot(t, env, "k--", lw=0.8, label=f"radiation damping only (potential flow, {pf['period']:.3g} s)")
            a1.plot(t, -env, "k--", lw=0.8)
        a1.set_ylabel("heave (mm)")
        title = f"{spec.name}: free heave"
    a1.grid(alpha=0.3)
    a1.legend(fontsize=8, loc="upper right")
    a2.plot(t, rec["Fy"], lw=1.0, color="C3", label="Fy, fluid force")
    a2.axhline(spec.body_mass * scene.physics.gravity, color="k", ls=":", lw=0.8, label="weight")
    a2.set_ylabel("force (N / m)")
    a2.set_xlabel("t (s)")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=8, loc="upper right")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(run_dir / f"heave_{spec.name}.png", dpi=110)
    plt.close(fig)
