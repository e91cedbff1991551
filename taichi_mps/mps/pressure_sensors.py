"""Pressure sensors: the pressure at a point, fitted to its disc's particles at every step and averaged over each output interval.

A sensor (a ``pressure`` gauge) is a disc of radius ``R`` about a point ``x_s``, on a wall or in the water.
At every step it takes the fluid and wall particles (the pressure equation's particles; dummies, whose
pressure is a copy, are left out) whose centres lie in the disc and fits the linear field

    P(x) ~ a + b . (x - x_s)

to their pressures by least squares (normal equations ``sum_j q_j q_j^T c = sum_j q_j P_j`` with
``q_j = (1, x_j - x_s)``); ``a`` is the step's reading. The fit is exact for a hydrostatic field, so a
sensor on a floor or at a free surface reads the pressure at its point, where the plain mean of a disc
cut by a wall reads it at the particles' centroid. A disc with fewer than three particles, or with all
of them on one line, reads their mean.

The reported value is the mean of the step readings since the previous row: a transducer sampled at the
output rate behind an averaging filter. The steps' own scatter (the MPS pressure's step-to-step
oscillation) is in the readings, not in the row-to-row series (measured in docs/validation,
"Wall pressure").
"""
import math
from typing import Optional

import numpy as np
import taichi as ti

from taichi_mps.geometry.lattice import DUMMY


@ti.data_oriented
class PressureSensors:
    """The scene's ``pressure`` gauges, in the order given: ``names``, ``points`` (m, (G, 2)) and ``radii``
    (m, G)."""

    #: the running sums (zeroed at the start, kept in checkpoints)
    _SAVED = ("total", "samples", "last", "square", "change", "changes", "readings", "has_last")

    @classmethod
    def for_scene(cls, fields, scene) -> Optional["PressureSensors"]:
        """The sensors of ``scene``'s ``pressure`` gauges (radius two spacings unless given), or None."""
        sensed = [g for g in scene.gauges if g.type == "pressure"]
        if not sensed:
            return None
        return cls(fields, [g.name for g in sensed], [g.point for g in sensed],
                   [g.radius or 2.0 * scene.spacing for g in sensed])

    def __init__(self, fields, names, points, radii):
        self.names = list(names)
        self.n = fields.n
        self.count = g = len(radii)
        self.serial = fields.streaming_serial
        self.position = fields.position
        self.pressure = fields.pressure
        self.kind = fields.kind
        self.point = ti.Vector.field(2, ti.f64, g)
        self.radius = ti.field(ti.f64, g)
        #: the normal equations of the current step's fit, per sensor
        self.normal = ti.Matrix.field(3, 3, ti.f64, g)
        self.moment = ti.Vector.field(3, ti.f64, g)
        #: the sum of the step readings since the last row, and how many steps gave one
        self.total = ti.field(ti.f64, g)
        self.samples = ti.field(ti.i32, g)
        #: over the run: the last step's reading, the sums of the readings' squares and of the squared
        #: changes from one step to the next, and how many changes (the oscillation the rows average out)
        self.last = ti.field(ti.f64, g)
        self.square = ti.field(ti.f64, g)
        self.change = ti.field(ti.f64, g)
        self.changes = ti.field(ti.i32, g)
        self.readings = ti.field(ti.i32, g)
        self.has_last = ti.field(ti.i32, g)
        self.point.from_numpy(np.asarray(points, dtype=np.float64).reshape(g, 2))
        self.radius.from_numpy(np.asarray(radii, dtype=np.float64))
        for name in self._SAVED:
            getattr(self, name).fill(0)

    @ti.func
    def _reading(self, s):
        """The fitted ``a`` of sensor ``s`` (module docstring); NaN-free: the mean where the fit is singular."""
        A = self.normal[s]
        b = self.moment[s]
        value = b[0] / A[0, 0]
        det = A.determinant()
        # singular: fewer than three particles or all on one line (det scales as count^3 R^4)
        if A[0, 0] >= 3.0 and det > 1e-6 * A[0, 0] ** 3 * self.radius[s] ** 4:
            value = (A.inverse() @ b)[0]
        return value

    def sample(self):
        """A step's readings: into the row's running sums and the run's oscillation."""
        self._accumulate(1)

    @ti.kernel
    def _accumulate(self, track: ti.i32):
        """The present readings added to the row's running sums; with ``track``, to the run's too."""
        for s in range(self.count):
            self.normal[s] = ti.Matrix.zero(ti.f64, 3, 3)
            self.moment[s] = ti.Vector.zero(ti.f64, 3)
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.kind[i] != DUMMY:
                for s in range(self.count):
                    d = self.position[i] - self.point[s]
                    if d.norm() < self.radius[s]:
                        q = ti.Vector([1.0, d[0], d[1]])
                        self.normal[s] += q.outer_product(q)
                        self.moment[s] += q * self.pressure[i]
        for s in range(self.count):
            if self.normal[s][0, 0] > 0.0:
                value = self._reading(s)
                self.total[s] += value
                self.samples[s] += 1
                if track:
                    self.square[s] += value * value
                    self.readings[s] += 1
                    if self.has_last[s]:
                        self.change[s] += (value - self.last[s]) ** 2
                        self.changes[s] += 1
                    self.last[s] = value
                    self.has_last[s] = 1
            elif track:
                self.has_last[s] = 0

    def read(self) -> np.ndarray:
        """Each sensor's mean over the steps since the last call (G,), the running sums then cleared. With
        no step since then (the first row) the present step is read; a sensor whose disc held no particle
        at any of the steps reads NaN."""
        samples = self.samples.to_numpy()
        if not samples.any():                     # no step since the last row: the present one
            self._accumulate(0)
            samples = self.samples.to_numpy()
        totals = self.total.to_numpy()
        self.total.fill(0.0)
        self.samples.fill(0)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(samples > 0, totals / np.maximum(samples, 1), math.nan)

    def row(self) -> dict:
        """:meth:`read` by gauge name (the ``pressure`` columns of a ``gauges.csv`` row)."""
        return dict(zip(self.names, self.read().tolist()))

    def oscillation(self) -> list[dict]:
        """Per sensor, over the run's steps (a resumed run's included): ``step_to_step_rms`` (Pa), the RMS change of the
        reading from one step to the next, ``relative``, that over the readings' RMS (None where no two
        successive steps gave a reading), and ``changes``, how many step-to-step changes it counts."""
        n, change, square, samples = (f.to_numpy() for f in (self.changes, self.change, self.square, self.readings))
        out = []
        for k in range(self.count):
            if n[k] == 0:
                out.append({"step_to_step_rms": None, "relative": None, "changes": 0})
                continue
            rms_change = math.sqrt(change[k] / n[k])
            rms = math.sqrt(square[k] / max(samples[k], 1))
            out.append({"step_to_step_rms": rms_change, "relative": rms_change / rms if rms > 0 else None,
                        "changes": int(n[k])})
        return out

    def state_dict(self) -> dict:
        """The running sums (a checkpoint between rows resumes the interval's mean and the oscillation's sums)."""
        return {f"sensor_{name}": getattr(self, name).to_numpy() for name in self._SAVED}

    def load_state_dict(self, state: dict):
        for name in self._SAVED:
            field = getattr(self, name)
            saved = state.get(f"sensor_{name}")
            if saved is not None and len(saved) == self.count:
                field.from_numpy(np.asarray(saved))        # a checkpoint keeps each sum's dtype
            else:
                field.fill(0)
