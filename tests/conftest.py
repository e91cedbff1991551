"""Test distribution for the two xdist workers of ``make test`` (``-n 2 --dist loadgroup``).

Each test goes to whichever worker is free, in collection order, except those that share a module-
scoped fixture (a run several tests read): each test using one carries an ``xdist_group`` mark named
after its file, so those tests run on one worker and the fixture is built once; the file's other tests
go wherever a worker is free (until 2026-12-24 the whole file was grouped, which kept e.g. the wave
tank's solitary-wave and flap runs on the worker that built its fixture).  Per test, the two workers
end within a test of each other; per file (``--dist loadfile``, before 2026-12-21), one worker went on
alone with the last long file.

The longest files go first; every other file follows in its usual order.  A file missing from the list
only changes where it runs, never whether it runs.
"""
import os

# numpy's and scipy's OpenBLAS start a thread a core and keep it spinning after each call; beside the
# other worker's kernels that spin takes a core from it (a potential-flow plot: 3.7 s alone, 25 s in the
# suite).  Set before numpy loads; the workers, started after this file is read, inherit it.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest  # noqa: E402

#: the files holding the slowest tests of a serial ``pytest --durations=25`` run (2026-12-18; 664 s in
#: all), the file with the most of them first
LONGEST_FIRST = [
    "test_bodies.py",
    "test_wave_tank.py",
    "test_multigrid.py",
    "test_lattice.py",
    "test_physics.py",
    "test_sweep.py",
    "test_paddle_walls.py",
    "test_regression.py",
]

_SHARED_SCOPES = ("module", "package", "session")


def _uses_a_shared_fixture(item) -> bool:
    info = getattr(item, "_fixtureinfo", None)
    if info is None:
        return False
    return any(defs and defs[-1].scope in _SHARED_SCOPES                  # pytest's own (tmp_path_factory) aside
               and not defs[-1].func.__module__.startswith(("_pytest", "pytest"))
               for defs in info.name2fixturedefs.values())


def pytest_collection_modifyitems(session, config, items):
    rank = {name: k for k, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))     # stable: keeps order within a file
    for item in items:
        if _uses_a_shared_fixture(item):
            item.add_marker(pytest.mark.xdist_group(item.path.name))
