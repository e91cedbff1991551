"""The absorbing paddle's law in a linear tank of its own theory: it makes the target wave when nothing
comes back, and it radiates the wave that cancels a returning one's reflection when something does."""
import math

import numpy as np
import pytest

from taichi_mps.mps.absorption import AbsorbingPaddle
from taichi_mps.theory.wavemaker import paddle_transfer
from taichi_mps.theory.waves import PistonMotion


def _paddle(period=0.8, depth=0.5, distance=0.04, drift_periods=16.0):
    p = object.__new__(AbsorbingPaddle)           # the law alone: no particles, no Taichi
    p.motion = PistonMotion(period, 0.05, depth, ramp_periods=2.0)
    p.transfer = paddle_transfer(2 * math.pi / period, depth, distance=distance)
    p.drift_time, p.mean_time, p.start_time = drift_periods * period, 0.5 * drift_periods * period, p.motion.ramp_time
    p.x, p.u, p.time, p.mean_unexplained = 0.0, 0.0, 0.0, 0.0
    return p


def _run(p, incoming_amplitude, dt=0.002, duration=60.0):
    """Step the law against linear theory at the probe: the paddle's own ``P U + Q X`` plus, for a wave
    ``A cos(w t)`` arriving at the face, ``2 A cos(k x) cos(w t)`` (it and its reflection from a held paddle)."""
    tr = p.transfer
    out = []
    for n in range(int(duration / dt)):
        t = n * dt
        eta = (tr.velocity_coefficient * p.u + tr.displacement_coefficient * p.x
               + 2 * incoming_amplitude * tr.standing_factor * math.cos(tr.omega * t))
        u = p.velocity_for(t + dt, eta)
        p.x += u * dt
        p.u, p.time = u, t + dt
        out.append((p.time, u, p.motion.velocity(p.time), p.x))
    return np.array(out).T


def _harmonic(t, y, omega):
    a = np.c_[np.cos(omega * t), np.sin(omega * t)]
    c = np.linalg.lstsq(a, y, rcond=None)[0]
    return c[0] - 1j * c[1]                       # y = Re[c e^{i w t}]


@pytest.mark.parametrize("period,depth", [(0.8, 0.5), (1.6, 0.9), (2.5, 0.3)])
def test_with_nothing_coming_back_the_paddle_follows_its_target(period, depth):
    p = _paddle(period, depth)
    t, u, ut, x = _run(p, 0.0)
    last = t > t[-1] - 4 * period
    c, ct = _harmonic(t[last], u[last], p.transfer.omega), _harmonic(t[last], ut[last], p.transfer.omega)
    assert abs(c / ct - 1) < 0.03
    assert abs(np.mean(x[last])) < 0.05 * p.motion.stroke              # no drift


@pytest.mark.parametrize("period,depth", [(0.8, 0.5), (1.6, 0.9), (2.5, 0.3)])
def test_a_returning_wave_is_met_by_the_motion_that_cancels_its_reflection(period, depth):
    """A returning wave of amplitude A at the face: the correction must radiate -A, i.e. move with
    ``-(omega / B) A cos(w t)`` beside the target's motion."""
    a = 0.01
    p = _paddle(period, depth)
    t, u, ut, _ = _run(p, a)
    tr = p.transfer
    last = t > t[-1] - 4 * period
    correction = _harmonic(t[last], u[last] - ut[last], tr.omega)
    expected = -tr.velocity_gain * a
    assert abs(correction / expected - 1) < 0.05


def test_a_broken_gain_is_caught():
    """The test above fails when the law's gain is off by 20 %."""
    a = 0.01
    p = _paddle()
    good = p.transfer
    p.transfer = type(good)(omega=good.omega, k=good.k, progressive=good.progressive * 1.2,
                            near_field=good.near_field, distance=good.distance)
    t, u, ut, _ = _run(p, a)
    last = t > t[-1] - 4 * 0.8
    correction = _harmonic(t[last], u[last] - ut[last], good.omega)
    assert abs(correction / (-good.velocity_gain * a) - 1) > 0.1
