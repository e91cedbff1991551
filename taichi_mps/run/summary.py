"""``summary.json``: a run's status, diagnosis, resolved parameters, counts, timings, warnings and provenance.

The file is strict JSON, written atomically at the start of a run, at every change of parameter and at
its end (docs/guide/outputs.md lists the keys).
"""
from __future__ import annotations

import subprocess
from pathlib import Path
from typing import Optional

import numpy as np
import taichi as ti

from taichi_mps import __version__
from taichi_mps.expectations.hydrostatics import hydrostatics


def git_commit() -> Optional[str]:
    """The commit of the checkout the package runs from, or None outside a git checkout."""
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=Path(__file__).resolve().parent,
                             capture_output=True, text=True, timeout=5)
        return out.stdout.strip() or None
    except Exception:
        return None


def _bodies(sim) -> dict:
    if not sim.model.bodies:
        return {}
    return {"bodies": {body.name: {"mass": body.mass, "inertia": body.inertia,
                                   "added_mass_estimate": list(body.added_mass), "particles": body.end - body.start,
                                   "hydrostatics": hydrostatics(body.spec, sim.scene)}
                       for body in sim.model.bodies}}


def _level_drift(levels: list) -> Optional[dict]:
    """The open water's mean level (``diagnostics.csv``'s ``mean_level``) first and last, and its drift."""
    finite = [(t, h) for t, h in levels if h == h]
    if not finite:
        return None
    (t0, h0), (t1, h1) = finite[0], finite[-1]
    return {"mean_level_first": h0, "t_first": t0, "mean_level_last": h1, "t_last": t1, "level_drift_m": h1 - h0}


def _sensor_oscillation(sim) -> Optional[dict]:
    """Per ``pressure`` gauge: how much its step readings swing from one step to the next (the rows
    average that out; :meth:`~taichi_mps.mps.pressure_sensors.PressureSensors.oscillation`)."""
    sensors = sim.model.sensors
    if sensors is None:
        return None
    return dict(zip(sensors.names, sensors.oscillation()))


def run_summary(sim) -> dict:
    """The summary of ``sim`` (a :class:`~taichi_mps.run.simulation.Simulation`) as it stands."""
    its, taken, model = sim._cg_iterations, sim._dt_taken, sim.model
    return {
        "scene": sim.scene.name,
        "status": sim.status,
        "diagnosis": sim.diagnosis,
        "parameters": sim.scene.model_dump(mode="json"),
        "particles": sim.particles.count,
        "dt": sim.dt,
        "adaptive_dt": {"courant": sim.scene.time.courant, "min": float(min(taken)), "max": float(max(taken)),
                        "mean": float(np.mean(taken))} if sim.adaptive and taken else None,
        "steps": sim.steps,
        "t_end": sim.time,
        "wall_time_s": sim._wall_time,
        "steps_run": sim.steps - sim._steps_at_start,
        "cg_iterations_mean": float(np.mean(its)) if its else 0.0,
        "cg_iterations_max": int(np.max(its)) if its else 0,
        "cg_residual_max": sim._cg_residual_max,
        "warnings": sim.warnings + sim.runlog.repeated_lines(),
        "resumed_from": sim.resumed_from,
        "volume": _level_drift(sim.records.levels),
        "pressure_sensors": _sensor_oscillation(sim),
        "frames": {"count": sim.frame_count,
                   "ms_per_frame": sim.frame_time_s / sim.frame_count * 1e3 if sim.frame_count else None},
        "derived": {
            "n0": model.n0,
            "lambda": model.constants.lam,
            "laplacian_scale": model.constants.laplacian_scale,
            "surface_asymmetry0": model.constants.surface_asymmetry0,
            "cutoff_radius": sim.scene.cutoff_radius,
            **_bodies(sim),
        },
        "provenance": {
            "package_version": __version__,
            "git_commit": git_commit(),
            "float_precision": "float64",
            "arch": sim.arch,
            "arch_requested": sim.arch_requested,
            "threads": sim.threads,
            "serial_loops": model.serial,
            "loops": model.loops.name,
            "deterministic": sim.deterministic,
            "taichi_version": ".".join(map(str, ti.__version__)),
        },
    }
