"""Test ordering for the two xdist workers of ``make test`` (``-n 2 --dist loadfile``).

A worker takes the next whole file when it is free, in collection order. Alphabetical order put the
wave-tank file, one of the longest, last: one worker ran it alone while the other sat idle. The
longest files now go first; every other file follows in its usual order. A file missing from the
list only changes where it runs, never whether it runs.
"""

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


def pytest_collection_modifyitems(session, config, items):
    rank = {name: k for k, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))     # stable: keeps order within a file
