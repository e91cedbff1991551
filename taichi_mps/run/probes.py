"""Wave gauges, diagnostics and the run directory's writers (docs/guide/outputs.md).

Gauges are evaluated in numpy on the state copied at output intervals, except ``pressure``, which the
model's :class:`~taichi_mps.mps.pressure_sensors.PressureSensors` read at every step.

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
* ``pressure``: the pressure at ``point`` fitted (linear least squares) to the fluid and wall particles
  within ``radius`` (default two spacings) of it at every step, averaged over the output interval
  (:mod:`taichi_mps.mps.pressure_sensors`).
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

from typing import Optional

import numpy as np

from taichi_mps.geometry.lattice import FLUID
from taichi_mps.geometry.outline import body_x_extent
from taichi_mps.geometry.surface import front_position, runup_elevation, surface_height, surface_profile
from taichi_mps.setup.particles import lattice_geometry


def evaluate_gauges(scene, state: dict, pressures: Optional[dict] = None) -> dict:
    """One row of ``gauges.csv`` from ``state``; ``pressures``: the sensors' readings by gauge name
    (:meth:`~taichi_mps.mps.pressure_sensors.PressureSensors.row`; None: the row leaves those out)."""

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
        elif g.type == "pressure" and pressures is not None:
            out[g.name] = pressures[g.name]
    return out


def level_columns(scene, model, state: dict) -> np.ndarray:
    """The x of the open water's columns, two spacings apart: clear of the paddle's reach, the beach and,
    by three spacings, each body where it is now."""
    dp = scene.spacing
    lo = 3.0 * dp + (model.piston.advance if model.piston is not None else 0.0)
    hi = (scene.beach.start if scene.beach is not None else scene.tank.length) - 3.0 * dp
    xs = np.arange(lo, hi, 2.0 * dp)
    for spec, (x, y, theta) in zip(scene.bodies, state.get("bodies", ())):
        x0, x1 = body_x_extent(spec, x, y, np.degrees(theta))
        xs = xs[(xs < x0[0] - 3.0 * dp) | (xs > x1[0] + 3.0 * dp)]
    return xs


def mean_level(scene, model, state: dict) -> float:
    """The open water's mean surface height (m above the floor), read as the elevation gauges read it:
    waves average out over the tank, so its drift is the water's expansion or loss (a stirred square
    lattice recrystallising), which ``fluid_volume`` (from the number density) does not see."""
    fluid = state["kind"] == FLUID
    xs = level_columns(scene, model, state)
    cell = lattice_geometry(scene)
    half_row = 0.5 * scene.spacing * (1.0 if cell is None else cell[1])
    heights = surface_profile(state["position"][fluid], xs, scene.spacing, half_row)
    return float(np.nanmean(heights)) if np.isfinite(heights).any() else float("nan")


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
        "mean_level": mean_level(scene, model, state),
    }
