"""Regression: roll histories of coarse runs of the two body scenes against ``tests/data/*.csv``.

The stored histories and the command that regenerates them are in ``tests/data/regenerate.py``.  Runs are
deterministic (serial loops), so an unchanged solver reproduces them to round-off.  Tolerances: roll within
0.05 deg everywhere, the fluid moment within 0.1 N m (RMS).  What they catch, measured on the roll-decay
case when they were set (maximum roll difference over 1.2 s): gamma 0.01 -> 0.02: 2.2 deg; re 2.3 -> 2.1 dp:
0.76 deg; viscosity x 10: 0.17 deg; inertia 0.36 -> 0.37 kg m^2: 1.2 deg.
"""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "data"))
from regenerate import CASES, read_case, run_case  # noqa: E402

ROLL_TOLERANCE_DEG = 0.05
MOMENT_RMS_TOLERANCE = 0.1


@pytest.mark.parametrize("case", [pytest.param(c, marks=pytest.mark.slow) if c == "box_in_waves" else c
                                  for c in sorted(CASES)])   # the box in waves: a long run, make test only
def test_roll_history_matches_the_stored_one(case):
    stored = read_case(case)
    new = run_case(case)
    assert new.shape == stored.shape
    assert np.allclose(new[:, 0], stored[:, 0])
    assert np.abs(new[:, 1] - stored[:, 1]).max() < ROLL_TOLERANCE_DEG
    assert np.sqrt(np.mean((new[:, 2] - stored[:, 2]) ** 2)) < MOMENT_RMS_TOLERANCE
    assert np.abs(stored[:, 1]).max() > 3.0          # the stored record does roll: the test can fail
