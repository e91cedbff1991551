"""The test tree and its distribution over the two xdist workers of ``make test`` (``-n 2 --dist loadgroup``).

``unit/`` tests one module's functions on data with known answers (no run of more than a few steps);
``integration/`` runs short scenes through the command line, the run loop, checkpoints, rendering and
sweeps; ``validation/`` compares runs of seconds of simulated time with independent references (theory,
experiment, potential flow) and is marked ``slow`` here, as are a few long integration runs (marked in their
files): ``make test-fast`` leaves them out, ``make test`` (what CI runs) keeps them.  ``helpers.py`` and ``data/`` are shared by all three.

Each test goes to whichever worker is free, in collection order, except those that share a module-
scoped fixture (a run several tests read): each test using one carries an ``xdist_group`` mark named
after its file, so those tests run on one worker and the fixture is built once; the file's other tests
go wherever a worker is free.  Per test, the two workers end within a test of each other; per file
(``--dist loadfile``) one worker went on alone with the last long file.

The longest files go first; every other file follows in its usual order.  A file missing from the list
only changes where it runs, never whether it runs.
"""
import os
import sys
from pathlib import Path

# ``from helpers import ...`` from any of the three folders
sys.path.insert(0, str(Path(__file__).resolve().parent))

# numpy's and scipy's OpenBLAS start a thread a core and keep it spinning after each call; beside the
# other worker's kernels that spin takes a core from it (a potential-flow plot: 3.7 s alone, 25 s in the
# suite).  Set before numpy loads; the workers, started after this file is read, inherit it.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest  # noqa: E402

#: the files holding the slowest tests (``pytest --durations=0``), the file with the most of them first
LONGEST_FIRST = [
    "test_sloshing.py",
    "test_bodies.py",
    "test_wave_tank.py",
    "test_robustness.py",
    "test_physics.py",
    "test_wall_pressure.py",
    "test_sweep.py",
    "test_lattice.py",
    "test_multigrid.py",
    "test_loop_policy.py",
    "test_moorings.py",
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
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)) if "unit" not in item.path.parts else len(rank))     # stable: keeps order within a file
    for item in items:
        if "validation" in item.path.parts:
            item.add_marker(pytest.mark.slow)
        if _uses_a_shared_fixture(item):
            item.add_marker(pytest.mark.xdist_group(str(item.path.relative_to(Path(__file__).parent))))
