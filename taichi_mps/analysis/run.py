"""``analyze_run``: every analysis a run directory's scene calls for, written to ``analysis.json``."""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from taichi_mps.analysis.bodies import body_sections
from taichi_mps.analysis.results import RunAnalysis
from taichi_mps.analysis.tank import analyze_tank
from taichi_mps.analysis.waves import (
    _analyze_irregular,
    _analyze_runup,
    _analyze_solitary,
    _column,
    _flag_covered,
    _no_open_pair,
    _plot_gauges,
    _plot_solitary,
    _window,
    _write_spectra,
    phase_lag,
    reflection_two_gauges,
    swept_x_spans,
    wave_statistics,
)
from taichi_mps.io.files import read_bodies_csv, write_json_atomic
from taichi_mps.theory.waves import group_velocity, paddle_motion, reflection_gauge_pairs


def analyze_run(run_dir, scene, start=None, end=None) -> RunAnalysis:
    """Wave statistics of every elevation gauge of a run, phase against linear theory, and the
    reflection coefficient from the pair of elevation gauges whose spacing is nearest a quarter
    wavelength.  Writes ``analysis.json`` and ``gauges_theory.png`` into the run directory."""


    run_dir = Path(run_dir)
    with open(run_dir / "gauges.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["t"]) for r in rows])
    gauges = [g for g in scene.gauges if g.type == "elevation"]
    runup = any(g.type == "runup" for g in scene.gauges)
    result = {"window": {}, "gauges": {}}
    records = {}
    if scene.bodies and (run_dir / "bodies.csv").is_file():

        result["bodies"] = body_sections(run_dir, scene, start, end)
        records = read_bodies_csv(run_dir / "bodies.csv")
    if scene.wavemaker is None and runup:       # no waves to compare with: the highest edge, and when
        result["runup"] = {}
        for g in (g for g in scene.gauges if g.type == "runup"):
            tw, edge = _window(t, _column(rows, g.name), start, end)
            if edge.size:
                i = int(np.argmax(edge))
                result["runup"][g.name] = {"highest": float(edge[i]), "time_of_highest": float(tw[i])}
    if scene.tank.motion is not None and (run_dir / "tank.csv").is_file():

        result["tank"] = analyze_tank(run_dir, scene, start, end)
    if scene.incident_waves is None or not (gauges or runup):
        return _written(result, scene, run_dir)
    if scene.wavemaker.wave == "irregular":
        motion, spectra, series = _analyze_irregular(result, scene, t, rows, gauges, start, end, records)
        typed = _written(result, scene, run_dir)
        if gauges:
            _write_spectra(run_dir, motion, spectra, result.get("reflection", {}).get("gauges"))
            _plot_gauges(run_dir, t, series, gauges,
                         lambda x: motion.linear_elevation(x, t), "linear theory (no ramp)",
                         f"irregular sea against linear theory: JONSWAP H_m0 = {motion.height} m, "
                         f"T_p = {motion.period} s", {n: e.get("covered_by", {}) for n, e in result["gauges"].items()})
        return typed
    if scene.wavemaker.wave == "solitary":
        _analyze_solitary(result, scene, t, rows, start, end, records)
        typed = _written(result, scene, run_dir)
        if gauges:
            _plot_solitary(run_dir, t, rows, gauges, paddle_motion(scene))
        return typed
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
            result["reflection"] = {"gauges": [], "error": _no_open_pair(open_gauges, gauges)}
        else:
            a, b = min(pairs, key=lambda p: abs(abs(p[1].x - p[0].x) - quarter))
            t0 = start if start is not None else piston.ramp_time + max(a.x, b.x) / cg + w.period
            try:
                r = reflection_two_gauges(t, series[a.name], series[b.name], a.x, b.x, piston.k, piston.omega, t0,
                                          t_end)
                result["reflection"] = {"gauges": [a.name, b.name], "window": [t0, t_end], **r}
            except (ValueError, np.linalg.LinAlgError) as exc:
                result["reflection"] = {"gauges": [a.name, b.name], "error": str(exc)}
    _bodies_against_measured_waves(result, scene, piston, cg, t, series)
    if runup:
        _analyze_runup(result, scene, t, rows, piston, cg, start, t_end)
    result["theory"] = {"period": w.period, "height": w.height, "k": piston.k, "kh": piston.kh,
                        "stroke": piston.stroke, "group_velocity": cg}
    typed = _written(result, scene, run_dir)
    if gauges:
        _plot_against_theory(run_dir, t, series, gauges, piston,
                             {n: g.get("covered_by", {}) for n, g in result["gauges"].items()})
    return typed


def _bodies_against_measured_waves(result, scene, piston, cg, t, series):
    """Roll RAO on the wave height measured at the nearest elevation gauge upstream of each body (the
    generated wave may differ from the target), and the potential-flow amplitude scaled to it.

    The height is read only before the body's own reflection is back at the gauge: from the gauge's
    window start (the wave's arrival plus a period) to ``(2 x_face - x_gauge) / c_g``, the time the
    front of the wave, reflected by the body's upstream face, returns (the wave starts at the paddle at
    t = 0). A gauge with under two periods in that window gives no incident height: it sees the
    body's reflection standing on the incident wave, whose local height is not the incident's (a
    gauge 0.3 m ahead of the paper's box read 0.0065 m of a 0.026 m wave), and ``incident_note`` says so."""
    for spec in scene.bodies:
        entry = result.get("bodies", {}).get(spec.name, {})
        if "waves" not in entry:
            continue
        upstream = [(name, g) for name, g in result["gauges"].items()
                    if g["x"] < spec.x_range[0] and g.get("waves") and "covered_by" not in g]
        if not upstream:
            continue
        name, g = max(upstream, key=lambda item: item[1]["x"])
        w = entry["waves"]
        t0 = g["window"][0]
        back = (2.0 * spec.x_range[0] - g["x"]) / cg
        clean = wave_statistics(t, series[name], t0, back) if back - t0 >= 2.0 * piston.period else {"waves": 0}
        if not clean["waves"]:
            w["incident_note"] = (f"no incident height from {name}: the body's reflection is back there at "
                                  f"{back:.3g} s, before two periods of the wave it makes from {t0:.3g} s")
            continue
        height = clean["height"]
        a = 0.5 * height
        w["incident_gauge"] = name
        w["incident_height_measured"] = height
        w["incident_window"] = [t0, back]
        w["rao_measured_wave"] = math.radians(w["amplitude_deg"]) / (piston.k * a)
        if "potential_flow" in entry:
            entry["potential_flow"]["amplitude_deg_at_measured_wave"] = (
                entry["potential_flow"]["amplitude_deg"] * height / scene.wavemaker.height)


def _plot_against_theory(run_dir, t, series, gauges, piston, covered=None):
    """``gauges_theory.png``: each elevation gauge against linear theory, the times a body lay over it
    (``covered``: gauge name to {body: [first, last]}) shaded."""
    _plot_gauges(run_dir, t, series, gauges, lambda x: [piston.linear_elevation(x, s) for s in t],
                 "linear theory (no ramp)",
                 f"wave gauges against linear theory: T = {piston.period} s, H = {piston.height} m", covered)


def _written(result: dict, scene, run_dir) -> RunAnalysis:
    """The analysis as :class:`~taichi_mps.analysis.results.RunAnalysis`, its JSON written to ``analysis.json``."""
    typed = RunAnalysis.from_json(result, gauge_types=tuple(g.type for g in scene.gauges), run_dir=str(run_dir))
    write_json_atomic(Path(run_dir) / "analysis.json", typed.to_json())
    return typed
