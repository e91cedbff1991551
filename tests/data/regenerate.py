"""Regenerate the stored roll histories the regression tests compare against:

    .venv/bin/python tests/data/regenerate.py            # every case
    .venv/bin/python tests/data/regenerate.py roll_decay # one

Each case is a scene of ``scenes/`` with coarse overrides (seconds of run time); the history is the
body's roll angle and fluid moment at the output interval, written to ``tests/data/<case>.csv``.
Regenerate only for a deliberate change of the physics, and say so in the commit.
"""
import csv
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent

CASES = {
    # the paper's damped roll, dp = 0.02 (box 15 x 5 particles), first 1.2 s (more than one roll period)
    "roll_decay": ("scenes/roll_decay.yaml", {
        "discretisation.spacing": 0.02, "time.dt": 0.002, "time.end": 1.2, "output.interval": 0.02}),
    # the box in waves, in a shortened tank at dp = 0.02 with a wave it resolves (T = 1 s, H = 0.04 m)
    "box_in_waves": ("scenes/box_in_waves.yaml", {
        "discretisation.spacing": 0.02, "time.dt": 0.002, "time.end": 2.6, "output.interval": 0.02,
        "tank.length": 2.6, "beach.start": 1.9, "sponges[0].length": 0.6,
        "wavemaker.period": 1.0, "wavemaker.height": 0.04, "wavemaker.ramp_periods": 1.0}),
}


def run_case(name, extra=None):
    """(t, theta_deg, M_B) arrays of a case, run in this process (``extra``: more overrides)."""
    import numpy as np

    from taichi_mps.run.simulation import Simulation

    scene, overrides = CASES[name]
    sim = Simulation.from_file(ROOT / scene, overrides={**overrides, **(extra or {})}, deterministic=True)
    status = sim.run()
    if status != "completed":
        raise RuntimeError(f"{name}: {status}: {sim.diagnosis}")
    h = sim.body_histories()["box"]
    return np.column_stack([h["t"], h["theta_deg"], h["M_B"]])


def read_case(name):
    import numpy as np

    with open(HERE / f"{name}.csv", newline="") as f:
        rows = list(csv.reader(f))[1:]
    return np.array([[float(v) for v in r] for r in rows])


def main(names):
    for name in names or list(CASES):
        data = run_case(name)
        with open(HERE / f"{name}.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["t", "theta_deg", "M_B"])
            for row in data:
                w.writerow([repr(float(v)) for v in row])
        print(f"{name}: {len(data)} rows -> {HERE / (name + '.csv')}")


if __name__ == "__main__":
    main(sys.argv[1:])
