"""Atomic file writes (CSV rows appended, JSON replaced whole) and the readers of a run's CSV files."""
from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path

import numpy as np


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
        self._writer.writerow([_fmt_time(row[c]) if c == "t" and c in row else _fmt(row.get(c, ""))
                               for c in self.columns])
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


def _fmt_time(t) -> str:
    """A time to 12 significant digits: the output times are sums of steps, and 0.020000000000000004 is
    0.02 (the schedule lands on multiples of the interval to far better than that)."""
    return repr(float(f"{float(t):.12g}"))


def _fmt(v):
    if isinstance(v, (float, np.floating)):
        return repr(float(v)) if np.isfinite(v) else "nan"
    return v


def write_text_atomic(path: Path, text: str):
    """Write then rename, so readers never see a half-written file."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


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


def read_bodies_csv(path) -> dict[str, dict[str, np.ndarray]]:
    """``bodies.csv`` as {body name: {column: array}}."""

    out: dict[str, dict[str, list]] = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            h = out.setdefault(row["body"], {})
            for k, v in row.items():
                if k != "body":
                    h.setdefault(k, []).append(float(v) if v not in ("", "nan") else math.nan)
    return {name: {k: np.asarray(v) for k, v in h.items()} for name, h in out.items()}
