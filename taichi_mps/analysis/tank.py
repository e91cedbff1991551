"""Analysis of a moving tank's run: wall elevations and loads against linear sloshing theory, free sloshing."""
from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Optional

import numpy as np

from taichi_mps.analysis.results import TankAnalysis
from taichi_mps.analysis.signals import amplitude_phase, lag_behind_sine, translation_decay_analysis
from taichi_mps.expectations.tank import linear_response
from taichi_mps.theory.sloshing import TankMotionHistory, natural_frequencies


def fit_harmonic(t: np.ndarray, y: np.ndarray, period: float, extra_periods: Optional[list] = None) -> tuple:
    """(amplitude, lag in rad behind the motion's ``sin(w t)``) of the first harmonic at ``period``, with a sine
    and a cosine at each of ``extra_periods`` fitted beside (:func:`~taichi_mps.analysis.signals.amplitude_phase`)."""
    amplitude, phi = amplitude_phase(t, y, 2.0 * math.pi / period, [2.0 * math.pi / T for T in extra_periods or []])
    return amplitude, lag_behind_sine(phi)


def analyze_tank(run_dir, scene, start: Optional[float] = None, end: Optional[float] = None) -> TankAnalysis:
    """The steady response of a moving tank's run against linear theory: the first harmonic at the
    forcing period (the first free mode fitted beside it, which the ramp starts) of every elevation
    gauge and of the load that theory gives (``Fx`` for a sway, ``M`` for a roll), over [start, end]
    (default: from two periods after the ramp to the end)."""

    m = scene.tank.motion
    run_dir = Path(run_dir)
    history = TankMotionHistory(scene)
    if math.isfinite(history.stop_time):          # the forced response ends where the ramp down starts
        end = min(end if end is not None else math.inf, history.stop_time - history.ramp_time)
    modes = natural_frequencies(scene.tank.length, scene.water.depth or 0.0, 3, scene.physics.gravity) \
        if scene.water.depth else None
    free = [2 * math.pi / modes[0]] if modes is not None else []
    wall = linear_response(scene)
    t0 = start if start is not None else (m.ramp_periods + 2) * m.period
    out = {"motion": m.type, "period": m.period, "window": [t0, end if end is not None and math.isfinite(end) else None],
           "natural_periods": [float(2 * math.pi / w) for w in modes] if modes is not None else None,
           "gauges": {}, "load": None}

    def fit(t, y):
        keep = (t >= t0) & (t <= (end if end is not None else math.inf)) & np.isfinite(y)
        if keep.sum() < 8 or t[keep][-1] - t[keep][0] < m.period:
            return None
        periods = [T for T in free if abs(T - m.period) > 0.05 * m.period]
        amplitude, phase = fit_harmonic(t[keep], y[keep], m.period, periods)
        return {"amplitude": amplitude, "lag_rad": phase}

    with open(run_dir / "gauges.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["t"]) for r in rows])
    for g in (g for g in scene.gauges if g.type == "elevation"):
        r = fit(t, np.array([float(row[g.name]) for row in rows]))
        if r is None:
            continue
        theory = linear_response(scene, at=g.x)
        if theory is not None:
            r["theory"] = abs(theory["wall_elevation"])
            if _off_the_nodes(scene, g.x, wall):
                r["error"] = r["amplitude"] / r["theory"] - 1
            else:
                r["note"] = "near a node of the forced modes: no relative error"
        out["gauges"][g.name] = r
    if math.isfinite(history.stop_time) and modes is not None:
        out["free"] = _free_sloshing(scene, history, t, rows, free[0], wall)
    with open(run_dir / "tank.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if len(rows) > 2:
        t = np.array([float(r["t"]) for r in rows])
        mid = t - 0.5 * (t[1] - t[0])                  # the loads are means over the interval before
        key = "Fx" if m.type == "sway" else "M"
        r = fit(mid, np.array([float(row[key]) for row in rows]))
        if r is not None:
            r["column"] = key
            if wall is not None:
                value = wall["force"] if m.type == "sway" else wall["moment"]
                r["theory"] = abs(value)
                r["error"] = r["amplitude"] / r["theory"] - 1
            out["load"] = r
    return TankAnalysis.from_json(out)


def _off_the_nodes(scene, x: float, wall: Optional[dict]) -> bool:
    """Whether linear theory's forced elevation at ``x`` is at least 5 % of the wall's (``wall``:
    :func:`linear_response` of the scene; no theory: yes)."""
    if wall is None:
        return True
    return abs(linear_response(scene, at=x)["wall_elevation"]) >= 0.05 * abs(wall["wall_elevation"])


def _free_sloshing(scene, history: TankMotionHistory, t, rows, first_period: float, wall: Optional[dict]) -> dict:
    """After a motion with ``cycles`` stops: each wall gauge's free sloshing (the elevation gauges that
    are no node of the forced modes), its damped period from turning points two apart against the first
    natural period, and its damping ratio from the swings' logarithmic decrement (roll_analysis'
    translation_decay_analysis).  Turning points closer than 30 % of the largest swing (the higher modes'
    ripples) are passed over."""

    out = {"from": history.stop_time, "theory_period": first_period, "gauges": {}}
    after = t >= history.stop_time
    if t[after].size < 4 or t[-1] - history.stop_time < 2 * first_period:
        out["note"] = (f"the record ends {t[-1] - history.stop_time:.3g} s after the motion stops: too short for "
                       f"two free periods ({first_period:.3g} s each)")
        return out
    for g in scene.gauges:
        if g.type != "elevation" or not _off_the_nodes(scene, g.x, wall):
            continue
        eta = np.array([float(r[g.name]) for r in rows])[after]
        swing = float(np.nanmax(eta) - np.nanmin(eta))
        r = translation_decay_analysis(t[after], eta, 0.3 * swing)
        entry = {"period": r["period"], "periods": r["periods"],
                 "damping_ratio": float(np.mean(r["damping_ratios"])) if r["damping_ratios"] else math.nan}
        if math.isfinite(r["period"]):
            entry["period_error"] = r["period"] / first_period - 1
        out["gauges"][g.name] = entry
    return out
