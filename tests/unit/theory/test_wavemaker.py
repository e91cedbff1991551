"""The paddle's mode expansion against the closed forms it must reproduce (Biesel's H/S for a piston and a
flap, the dispersion relation, the profile itself) and its long-wave limit."""
import math

import numpy as np
import pytest

from taichi_mps.theory.wavemaker import (evanescent_wavenumbers, paddle_modes, paddle_transfer,
                                         shallow_water_transfer)
from taichi_mps.theory.waves import biesel_ratio, flap_ratio, wavenumber

CASES = [(0.7, 0.9), (1.0, 0.9), (1.6, 0.9), (2.0, 0.2), (0.6, 0.3), (4.0, 0.5)]


@pytest.mark.parametrize("period,depth", CASES)
def test_the_progressive_transfer_is_biesels_for_a_piston_and_a_flap(period, depth):
    omega, k = 2 * math.pi / period, wavenumber(period, depth)
    assert paddle_transfer(omega, depth).progressive == pytest.approx(biesel_ratio(k * depth), rel=1e-9)
    for hinge in (0.0, 0.2 * depth):
        flap = paddle_transfer(omega, depth, hinge_height=hinge)
        assert flap.progressive == pytest.approx(flap_ratio(k, depth, hinge), rel=1e-9)


@pytest.mark.parametrize("period,depth", CASES)
def test_the_evanescent_wavenumbers_solve_the_dispersion_relation_one_per_interval(period, depth):
    omega = 2 * math.pi / period
    kn = evanescent_wavenumbers(omega, depth)
    residual = omega ** 2 + 9.81 * kn * np.tan(kn * depth)
    assert np.max(np.abs(residual)) < 1e-6 * omega ** 2
    n = np.arange(1, kn.size + 1)
    assert np.all((kn * depth > (n - 0.5) * math.pi) & (kn * depth < n * math.pi))


@pytest.mark.parametrize("hinge", [None, 0.0, 0.3])
def test_the_modes_sum_back_to_the_paddles_velocity_profile(hinge):
    """Completeness: the progressive mode and the evanescent ones expand the face's velocity profile (1 for a
    piston, linear above a flap's hinge); the series converges as 1/n^2, so 200 modes hold it to ~1 %."""
    depth = 0.9
    m = paddle_modes(2 * math.pi / 1.0, depth, hinge_height=hinge, modes=200)
    z = np.linspace(-0.85 * depth, -0.1 * depth, 7)
    arm = depth - (hinge or 0.0)
    expected = np.ones_like(z) if hinge is None else np.clip((z + arm) / arm, 0, None)
    assert np.max(np.abs(m.profile(z, depth) - expected)) < 0.02


def test_the_near_field_vanishes_for_long_waves_and_decays_away_from_the_paddle():
    depth = 0.5
    long = paddle_transfer(2 * math.pi / 20.0, depth)
    deep = paddle_transfer(2 * math.pi / 0.8, depth)
    assert abs(long.near_field) < 1e-3 * long.progressive < deep.near_field
    far = paddle_transfer(2 * math.pi / 0.8, depth, distance=depth)
    assert 0 < far.near_field < 0.3 * deep.near_field
    # the long-wave limit: omega / B -> c / h, the shallow-water gain of a solitary wave's paddle
    assert long.velocity_gain == pytest.approx(shallow_water_transfer(depth).velocity_gain, rel=0.01)


def test_the_probe_coefficients_put_the_progressive_delay_into_the_displacement_term():
    t = paddle_transfer(2 * math.pi / 0.8, 0.5, distance=0.04)
    kx = t.k * 0.04
    assert t.velocity_coefficient == pytest.approx(t.progressive / t.omega * math.cos(kx))
    assert t.displacement_coefficient == pytest.approx(t.near_field + t.progressive * math.sin(kx))
    # at one frequency: (B/w) U(t - x/c) = P U(t) + (Q - E) X(t) for X = sin(wt), U = w cos(wt)
    s = np.linspace(0, 2, 50)
    delayed = t.progressive / t.omega * t.omega * np.cos(t.omega * s - kx)
    split = t.velocity_coefficient * t.omega * np.cos(t.omega * s) + (t.displacement_coefficient - t.near_field) * np.sin(t.omega * s)
    assert np.allclose(delayed, split)
