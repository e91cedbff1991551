"""A run's records at each output time: gauges, diagnostics, bodies, mooring lines and a moving tank's load,
kept as histories and written to the run directory's CSV files.

The rows are built here from the model's state (the solver knows no output); the columns are
:mod:`taichi_mps.io.columns`'. On resume each file is cut back to the checkpoint's time and read back into
the histories, then appended to.
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np

from taichi_mps.io.columns import BODY_COLUMNS, DIAGNOSTIC_COLUMNS, MOORING_COLUMNS, TANK_COLUMNS
from taichi_mps.io.files import CsvWriter, truncate_csv
from taichi_mps.run.probes import diagnostics, evaluate_gauges


class Recorders:
    """The histories (whether or not the run writes a directory) and, once :meth:`open`, the writers."""

    def __init__(self, scene, model, tank_load):
        self.scene = scene
        self.model = model
        self.tank_load = tank_load
        #: gauge histories: ``t`` and one list per gauge, at the output interval
        self.history: dict[str, list] = {"t": []}
        #: per body name: {column: list}
        self.body_history: dict[str, dict[str, list]] = {b.name: {} for b in model.bodies}
        #: per moored body, per line: the ``moorings.csv`` columns at every output time
        self.mooring_history: dict[str, dict[int, dict[str, list]]] = {
            b.name: {} for b in model.bodies if b.spec.moorings}
        #: ``tank.csv``'s columns, with a moving tank
        self.tank_history: dict[str, list] = {}
        #: (t, mean level) at each diagnostics row (this process's), for the summary's level drift
        self.levels: list[tuple[float, float]] = []
        self._writers: dict[str, Optional[CsvWriter]] = {}

    @property
    def moored(self) -> bool:
        return bool(self.mooring_history)

    def _files(self) -> dict[str, list[str]]:
        files = {"gauges": ["t"] + [g.name for g in self.scene.gauges], "diagnostics": DIAGNOSTIC_COLUMNS}
        if self.model.bodies:
            files["bodies"] = BODY_COLUMNS
        if self.moored:
            files["moorings"] = MOORING_COLUMNS
        if self.tank_load is not None:
            files["tank"] = TANK_COLUMNS
        return files

    def open(self, out_dir: Path):
        """New CSV files in ``out_dir``, their header rows written."""
        self._writers = {name: CsvWriter(out_dir / f"{name}.csv", columns) for name, columns in self._files().items()}

    def reopen(self, out_dir: Path, t_max: float):
        """Resume: each file cut back to the rows up to ``t_max``, those read back into the histories, and
        the files opened for appending."""
        rows = {name: truncate_csv(out_dir / f"{name}.csv", t_max) for name in self._files()}
        for row in rows["gauges"]:
            for k, v in row.items():
                self.history.setdefault(k, []).append(float(v))
        for row in rows.get("bodies", []):
            hist = self.body_history.setdefault(row["body"], {})
            for k, v in row.items():
                if k != "body":
                    hist.setdefault(k, []).append(float(v))
        for row in rows.get("moorings", []):
            self._keep_mooring_row(row)
        for row in rows.get("tank", []):
            for k, v in row.items():
                self.tank_history.setdefault(k, []).append(float(v))
        self._writers = {name: CsvWriter(out_dir / f"{name}.csv", columns, append=True)
                         for name, columns in self._files().items()}

    def _write(self, name: str, row: dict):
        writer = self._writers.get(name)
        if writer is not None:
            writer.write(row)

    def record(self, time: float, state: dict):
        """Every record's row at ``time`` from the model and ``state`` (a numpy copy of this step's)."""
        sensors = self.model.sensors
        gauges = evaluate_gauges(self.scene, state, sensors.row() if sensors is not None else None)
        self.history["t"].append(time)
        for k, v in gauges.items():
            self.history.setdefault(k, []).append(v)
        self._write("gauges", {"t": time, **gauges})
        if "diagnostics" in self._writers:
            row = diagnostics(self.scene, self.model, state)
            self.levels.append((time, row["mean_level"]))
            self._write("diagnostics", {"t": time, **row})
        if self.tank_load is not None:
            row = self.tank_load.row(state, time)
            for k, v in row.items():
                self.tank_history.setdefault(k, []).append(v)
            self._write("tank", row)
        for body in self.model.bodies:
            row = body.row(time)
            hist = self.body_history[body.name]
            for k, v in row.items():
                if k != "body":
                    hist.setdefault(k, []).append(v)
            self._write("bodies", row)
            if body.spec.moorings:
                for line in body.mooring_rows(time):
                    self._keep_mooring_row(line)
                    self._write("moorings", line)

    def _keep_mooring_row(self, row: dict):
        """Append one ``moorings.csv`` row (as written, or as read back on resume) to the histories."""
        hist = self.mooring_history[row["body"]].setdefault(int(row["line"]), {})
        for k in MOORING_COLUMNS:
            if k not in ("body", "line"):
                hist.setdefault(k, []).append(float(row[k]))

    def close(self):
        for writer in self._writers.values():
            if writer is not None:
                writer.close()
        self._writers = {}

    # ------------------------------------------------------------------ the histories as arrays
    def gauge_arrays(self) -> dict[str, np.ndarray]:
        return {k: np.asarray(v, dtype=float) for k, v in self.history.items()}

    def body_arrays(self) -> dict[str, dict[str, np.ndarray]]:
        return {name: {k: np.asarray(v, dtype=float) for k, v in h.items()} for name, h in self.body_history.items()}

    def mooring_arrays(self) -> dict[str, dict[int, dict[str, np.ndarray]]]:
        return {name: {j: {k: np.asarray(v, dtype=float) for k, v in h.items()} for j, h in lines.items()}
                for name, lines in self.mooring_history.items()}
