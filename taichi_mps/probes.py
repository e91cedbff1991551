"""Wave gauges, diagnostics and the run directory's writers (DESIGN.md section 5).

Gauges are evaluated in numpy on the state copied at output intervals (never per step).

* ``elevation`` / ``column_height`` at ``x``: fluid particles whose centre lies within one spacing of
  ``x`` are sorted by height and walked upward from the lowest; the walk stops at the first vertical gap
  wider than 2.5 spacings, so drops and splashes above the water column are ignored.  The surface is
  the last particle centre plus half a row (``dp/2``; ``h dp / 2`` on the hexagonal lattice of
  :func:`~taichi_mps.scene.lattice_geometry`), so a still surface at ``depth`` reads exactly ``depth``.
  ``elevation`` reports it minus the still-water depth; ``column_height`` reports it as is.
* ``front``: fluid particles within two spacings of the floor, sorted by ``x`` and walked from the
  leftmost with the same gap rule; the front is the last centre plus ``dp/2``.  With
  ``direction: left`` (water released from the right wall) the walk starts from the rightmost and the
  front is the last centre minus ``dp/2``.  With ``level: h`` the band is the two spacings from ``h``
  above the floor up instead: over a wet bed of depth ``d`` (water already on the floor ahead, whose
  floor band runs to the far wall) a level above ``d`` reads the bore's front, the leading edge of
  the water deeper than ``h``.
* ``pressure``: mean pressure of fluid particles within ``radius`` (default two spacings) of ``point``.
* ``runup``: the water's edge on the beach, in m above the still water: fluid particles from ``level``
  (default one spacing) to ``level`` + two spacings above the slope along its normal, walked up the
  slope from its toe with the same gap rule (a gap of 2.5 spacings along the slope stops it, so a drop
  ahead of the swash is not the edge); the edge is the last particle's centre plus half a row, so
  still water reads 0.  The default leaves out a single layer on the slope: the beach is a staircase
  of lattice sites, and its steps keep one particle each after a swash has drained (a run of a
  1:3.3 beach, dp = 0.008: with ``level: 0`` the reading stuck at the first swash's 29 mm above still
  water for the rest of the run).
A gauge with no particle to read reports NaN.
"""
from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from typing import Optional

import numpy as np

from .scene import FLUID

GAP = 2.5


def _walk(values: np.ndarray, dp: float) -> Optional[float]:
    if values.size == 0:
        return None
    v = np.sort(values)
    gaps = np.flatnonzero(np.diff(v) > GAP * dp)
    return float(v[gaps[0]] if gaps.size else v[-1])


def surface_height(fluid_pos: np.ndarray, x: float, dp: float, half_row: Optional[float] = None) -> float:
    band = np.abs(fluid_pos[:, 0] - x) < dp
    top = _walk(fluid_pos[band, 1], dp)
    return np.nan if top is None else top + (0.5 * dp if half_row is None else half_row)


def front_position(fluid_pos: np.ndarray, dp: float, direction: str = "right", level: float = 0.0) -> float:
    floor = fluid_pos[:, 1] < level + 2.0 * dp
    if level > 0.0:
        floor &= fluid_pos[:, 1] >= level
    sign = 1.0 if direction == "right" else -1.0
    lead = _walk(sign * fluid_pos[floor, 0], dp)
    return np.nan if lead is None else sign * (lead + 0.5 * dp)


def runup_elevation(fluid_pos: np.ndarray, dp: float, start: float, slope: float, level: float,
                    half_row: Optional[float] = None, thickness: Optional[float] = None) -> float:
    x, y = fluid_pos[:, 0], fluid_pos[:, 1]
    cos = 1.0 / np.sqrt(1.0 + slope * slope)
    above_slope = (y - slope * (x - start)) * cos
    thickness = dp if thickness is None else thickness
    band = (x > start) & (above_slope < thickness + 2.0 * dp)
    if thickness > 0.0:
        band &= above_slope >= thickness
    if not band.any():
        return np.nan
    along = ((x - start) + slope * y) * cos
    edge = _walk(along[band], dp)
    top = y[band][np.argmin(np.abs(along[band] - edge))]
    return float(top + (0.5 * dp if half_row is None else half_row) - level)


def mean_pressure(fluid_pos: np.ndarray, fluid_p: np.ndarray, point, radius: float) -> float:
    d = np.hypot(fluid_pos[:, 0] - point[0], fluid_pos[:, 1] - point[1])
    sel = d < radius
    return float(fluid_p[sel].mean()) if sel.any() else np.nan


def evaluate_gauges(scene, state: dict) -> dict:
    from .scene import lattice_geometry

    dp = scene.spacing
    cell = lattice_geometry(scene)
    half_row = 0.5 * dp * (1.0 if cell is None else cell[1])
    fluid = state["kind"] == FLUID
    pos = state["position"][fluid]
    out = {}
    for g in scene.gauges:
        if g.type == "elevation":
            level = scene.still_water_level or 0.0
            out[g.name] = surface_height(pos, g.x, dp, half_row) - level
        elif g.type == "column_height":
            out[g.name] = surface_height(pos, g.x, dp, half_row)
        elif g.type == "front":
            out[g.name] = front_position(pos, dp, g.direction or "right", g.level or 0.0)
        elif g.type == "runup":
            out[g.name] = runup_elevation(pos, dp, scene.beach.start, scene.beach.slope, scene.still_water_level,
                                          half_row, g.level)
        elif g.type == "pressure":
            out[g.name] = mean_pressure(pos, state["pressure"][fluid], g.point, g.radius or 2.0 * dp)
    return out


def diagnostics(scene, model, state: dict) -> dict:
    """Row of ``diagnostics.csv``.  ``fluid_volume`` is ``A sum_i min(1, n0/n_i)``: the lattice
    area of the fluid, reduced where particles are compressed (surface particles count fully); ``A``
    is a particle's area, ``dp^2`` on the square lattice (``model.particle_area``)."""
    area = model.particle_area
    rho = scene.physics.density
    fluid = state["kind"] == FLUID
    pos = state["position"][fluid]
    vel = state["velocity"][fluid]
    n = state["number_density"][fluid]
    volume = area * float(np.minimum(1.0, model.n0 / np.maximum(n, 1e-12)).sum())
    return {
        "fluid_count": int(fluid.sum()),
        "fluid_volume": volume,
        "kinetic_energy": 0.5 * rho * area * float((vel**2).sum()),
        "potential_energy": rho * area * scene.physics.gravity * float(pos[:, 1].sum()),
        "surface_count": int(state["surface"][fluid].sum()),
        "cg_iterations": model.last_cg_iterations,
        "cg_residual": model.last_cg_residual,
        "courant": getattr(model, "last_courant", 0.0),
        "dt": model.dt_limit,
    }


class CsvWriter:
    """Appends rows and flushes each one, so a killed run keeps every row written so far."""

    def __init__(self, path: Path, columns: list[str], append: bool = False):
        self.path = Path(path)
        self.columns = columns
        self._file = open(self.path, "a" if append else "w", newline="")
        self._writer = csv.writer(self._file)
        if not append:
            self._writer.writerow(columns)
            self._file.flush()

    def write(self, row: dict):
        self._writer.writerow([_fmt(row.get(c, "")) for c in self.columns])
        self._file.flush()

    def close(self):
        if not self._file.closed:
            self._file.close()


def truncate_csv(path: Path, t_max: float) -> list[dict]:
    """Keep the header and the rows with ``t <= t_max`` (atomically); returns the kept rows.  Used on
    resume, so rows written after the checkpoint by the killed run are not duplicated."""
    path = Path(path)
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], [r for r in rows[1:] if r and float(r[0]) <= t_max]
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(body)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    return [dict(zip(header, r)) for r in body]


def _fmt(v):
    if isinstance(v, (float, np.floating)):
        return repr(float(v)) if np.isfinite(v) else "nan"
    return v


def write_json_atomic(path: Path, data: dict):
    """Write then rename, so readers never see a half-written file.  A number that is not finite (an
    analysis with no waves in its window, say) is written as ``null``: ``NaN`` and ``Infinity`` are not
    JSON (RFC 8259), and JavaScript's, Go's and Rust's parsers refuse a file that holds them."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w") as f:
        json.dump(json_safe(data), f, indent=2, allow_nan=False)
        f.write("\n")
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def json_safe(o):
    """``o`` with numpy scalars and arrays made Python numbers and lists, tuples lists, non-finite floats
    ``None``, and anything else that JSON cannot hold its ``str``."""
    if isinstance(o, dict):
        return {str(k): json_safe(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [json_safe(v) for v in o]
    if isinstance(o, np.ndarray):
        return json_safe(o.tolist())
    if isinstance(o, (bool, np.bool_)):
        return bool(o)
    if isinstance(o, (int, np.integer)):
        return int(o)
    if isinstance(o, (float, np.floating)):
        return float(o) if np.isfinite(o) else None
    if o is None or isinstance(o, str):
        return o
    return str(o)
