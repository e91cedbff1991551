"""The dry dam break against Martin & Moyce (1952): the residual column height at the wall (docs/validation,
"Dam break"; the table in docs/validation/references.md#dam-break)."""
import math
from pathlib import Path

import numpy as np

from taichi_mps import Simulation
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.theory.dam_break import COLUMN_HEIGHT, COLUMN_TAU

SCENE = Path(__file__).resolve().parents[2] / "scenes" / "dam_break.yaml"
A, G = 0.1, 9.81                                    # the column of scenes/dam_break.yaml: a wide, 2a high
#: the mean and largest departure allowed, in units of 2a: measured +0.019 / 0.051 at dp = 0.005 and +0.014 /
#: 0.045 at dp = 0.0025 (the discretisation moves the mean by 0.005), plus the table's own 0.02 between sources
MEAN, LARGEST = 0.04, 0.07


def _column_departure(gravity: float) -> np.ndarray:
    scene = load_scene(SCENE, {"time.end": 0.55, "output.interval": 0.0025,
                                                            "physics.gravity": gravity})
    sim = Simulation(scene, frames=False)
    assert sim.run() == "completed"
    h = sim.histories()
    tau = np.asarray(h["t"]) * math.sqrt(G / A)    # the table's scale is the real g's, whatever the run's
    return np.interp(COLUMN_TAU, tau, np.asarray(h["h_wall"]) / (2 * A)) - np.array(COLUMN_HEIGHT)


def test_the_column_at_the_wall_falls_as_martin_and_moyces():
    d = _column_departure(G)
    assert abs(np.mean(d)) < MEAN and np.max(np.abs(d)) < LARGEST, d


def test_the_column_comparison_fails_with_gravity_a_fifth_weaker():
    d = _column_departure(0.8 * G)
    assert abs(np.mean(d)) > MEAN or np.max(np.abs(d)) > LARGEST, d
