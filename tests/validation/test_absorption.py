"""Active absorption in the MPS tank: a solitary wave sent down a short tank comes back from the far wall and
is absorbed by the paddle that made it, where the rigid paddle sends it back whole (docs/validation,
"Active absorption").  The reference is the wall's: linear long-wave theory reflects the pulse entirely at a
held paddle, and not at all at a paddle that moves as the arriving wave's water does."""
import math

import numpy as np
import pytest

from taichi_mps import Simulation
from taichi_mps.scene_checks.problems import load_scene

LENGTH, DEPTH, HEIGHT, GAUGE = 3.0, 0.2, 0.04, 1.5
SCENE = {
    "name": "solitary_absorption",
    "physics": {"gravity": 9.81, "density": 1000.0, "viscosity": 1.0e-6},
    "discretisation": {"spacing": 0.0125},
    "solver": {"preconditioner": "multigrid", "tolerance": 1.0e-8},
    "time": {"dt": 0.00125, "end": 6.8},
    "tank": {"length": LENGTH, "height": 0.4},
    "water": {"depth": DEPTH},
    "wavemaker": {"type": "piston", "wave": "solitary", "height": HEIGHT, "absorption": True},
    "gauges": [{"name": "g", "type": "elevation", "x": GAUGE}],
    "output": {"interval": 0.01, "checkpoint_interval": 100.0},
}


def _passes(sim):
    """The gauge's three passes: the wave on its way (1), back from the far wall (2), back from the paddle (3):
    the first crest, then the largest reading in size within 0.4 s of each long-wave arrival after it."""
    h = sim.histories()
    t, eta = np.asarray(h["t"]), np.asarray(h["g"])         # the elevation above the still water
    c = math.sqrt(9.81 * (DEPTH + HEIGHT))
    first = int(np.nanargmax(np.where(t < 3.0, eta, -np.inf)))
    t1 = t[first]
    out = [eta[first]]
    for arrival in (t1 + 2 * (LENGTH - GAUGE) / c, t1 + 2 * LENGTH / c):
        near = np.abs(t - arrival) < 0.4
        out.append(float(np.nanmax(np.abs(eta[near]))) if near.any() else math.nan)
    return out, t1


@pytest.fixture(scope="module")
def absorbed(tmp_path_factory):
    sim = Simulation(load_scene(SCENE), out_dir=tmp_path_factory.mktemp("absorbing"), frames=False)
    assert sim.run() == "completed"
    return sim


def test_the_absorbing_paddle_sends_back_a_tenth_of_a_returning_solitary_wave(absorbed):
    """Measured at dp = 0.0125: 35.8, 29.0 and 4.2 mm (the third a trough and the level the paddle leaves
    after taking back a little more water than it pushed in: 0.14; 0.18 with the probe two spacings out);
    the rigid paddle sends back 0.99 of it (dp = 0.01).  The bound is the larger measurement's plus the 0.03
    the crest readings scatter by between probe placements."""
    (a1, a2, a3), _ = _passes(absorbed)
    assert a1 == pytest.approx(HEIGHT, rel=0.15)        # the wave it makes: Boussinesq's (Goring's motion)
    assert a2 > 0.7 * a1                                # the far wall sends it back
    assert a3 / a2 < 0.21


def test_the_absorbing_paddle_ends_near_its_rest_position(absorbed):
    """The paddle pushed the wave's volume in and took it back: it ends near where it started (measured
    -53 mm against a stroke of 206 mm: it also takes back the shelf that trails the wave), inside its
    stroke limit."""
    p = absorbed.model.paddle
    assert abs(p.x) < 0.3 * p.motion.advance and p.x > -p.retreat_limit
