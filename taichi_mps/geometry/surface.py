"""Where the water is, read from particle centres: surface height, front and run-up edge.

The rule (each walk stops at the first gap wider than :data:`GAP` spacings) is documented in
:mod:`taichi_mps.run.probes`, which evaluates a scene's gauges with it.
"""
from __future__ import annotations

from typing import Optional

import numpy as np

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


def surface_profile(fluid_pos: np.ndarray, xs: np.ndarray, dp: float, half_row: Optional[float] = None) -> np.ndarray:
    """:func:`surface_height` at each of ``xs`` (columns at least two spacings apart), from one sort of the
    particles instead of one scan each; NaN where a column holds no particle."""
    xs = np.asarray(xs, float)
    out = np.full(xs.size, np.nan)
    if xs.size == 0 or fluid_pos.size == 0:
        return out
    k = np.searchsorted(xs, fluid_pos[:, 0])                     # the column at or right of each particle
    left = np.clip(k - 1, 0, xs.size - 1)
    right = np.clip(k, 0, xs.size - 1)
    near = np.where(np.abs(fluid_pos[:, 0] - xs[left]) <= np.abs(fluid_pos[:, 0] - xs[right]), left, right)
    inside = np.abs(fluid_pos[:, 0] - xs[near]) < dp
    col, y = near[inside], fluid_pos[inside, 1]
    order = np.lexsort((y, col))
    col, y = col[order], y[order]
    bounds = np.searchsorted(col, np.arange(xs.size + 1))
    offset = 0.5 * dp if half_row is None else half_row
    for j in range(xs.size):
        top = _walk(y[bounds[j]:bounds[j + 1]], dp)
        if top is not None:
            out[j] = top + offset
    return out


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
