"""The run directory: the names of what a run writes there, and the rule that one run never mixes with another.

A new run refuses a directory that holds anything: another run's frames, snapshots or records would
otherwise survive beyond the new run's count and mix into its video and its re-rendering. With
``overwrite`` the files and folders a run writes (:data:`RUN_ENTRIES`, :data:`RUN_SUFFIXES`) are removed
first; a directory that holds anything else is refused even then, so an ``--out`` mistyped as a home
directory deletes nothing.
"""
from __future__ import annotations

import json
import shutil
from pathlib import Path

from taichi_mps.errors import ConfigError

#: the files and folders of the run-directory contract (docs/guide/outputs.md)
RUN_ENTRIES = frozenset({
    "summary.json", "run.log", "scene.yaml", "gauges.csv", "diagnostics.csv", "bodies.csv", "moorings.csv",
    "tank.csv", "analysis.json", "spectra.csv", "animation.mp4", "animation.gif",
    "frames", "snapshots", "checkpoints", "vtk",
})
#: plots and images a run or ``analyze`` writes beside them
RUN_SUFFIXES = (".png",)

#: the resolved scene a run keeps beside its outputs (``--resume`` reads it back)
SCENE_FILE = "scene.yaml"


def is_run_entry(path: Path) -> bool:
    return path.name in RUN_ENTRIES or (path.is_file() and path.suffix in RUN_SUFFIXES)


def describe(out_dir: Path) -> str:
    """What ``out_dir`` holds, in a few words: the run its summary names, or its first entries."""
    summary = out_dir / "summary.json"
    if summary.is_file():
        try:
            data = json.loads(summary.read_text())
            return f"a run of scene {data.get('scene')!r} to t = {data.get('t_end')} s ({data.get('status')})"
        except (OSError, ValueError):
            pass
    names = sorted(p.name for p in out_dir.iterdir())
    return ", ".join(names[:4]) + (", ..." if len(names) > 4 else "")


def prepare_new(out_dir: Path, overwrite: bool = False):
    """Make sure a new run can write ``out_dir``: absent or empty, or (``overwrite``) holding only a
    run's files, which are removed. Raises :class:`ConfigError` naming ``--out`` otherwise; writes
    nothing then."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise ConfigError([("--out", str(out_dir), "is a file, not a directory")], subject="run directory")
    if not out_dir.exists() or not any(out_dir.iterdir()):
        return
    if not overwrite:
        raise ConfigError([("--out", str(out_dir), f"is not empty: it holds {describe(out_dir)}. A run never "
                            "mixes with another: pass --overwrite to replace it, --resume to continue it, or "
                            "choose another --out")], subject="run directory")
    foreign = [p.name for p in out_dir.iterdir() if not is_run_entry(p)]
    if foreign:
        raise ConfigError([("--overwrite", str(out_dir), "refused: the directory holds files that are not a run's ("
                            + ", ".join(sorted(foreign)[:5]) + "); choose another --out")], subject="run directory")
    for p in out_dir.iterdir():
        if p.is_dir():
            shutil.rmtree(p)
        else:
            p.unlink()
