"""The one harmonic fit and its one phase convention (taichi_mps.analysis.signals), on records with known answers."""
import math

import numpy as np
import pytest

from taichi_mps.analysis.signals import amplitude_phase, harmonic_coefficients, lag_behind_sine
from taichi_mps.analysis.tank import fit_harmonic
from taichi_mps.analysis.waves import phase_lag


def test_the_fit_recovers_a_cosine_with_a_mean_and_a_second_frequency_beside_it():
    t = np.linspace(0.0, 12.0, 3001)
    y = 0.7 * np.cos(3.0 * t - 0.4) + 0.2 + 0.3 * np.sin(5.0 * t + 1.0)
    amplitude, phi = amplitude_phase(t, y, 3.0, [5.0])
    assert amplitude == pytest.approx(0.7, abs=1e-12) and phi == pytest.approx(0.4, abs=1e-12)
    p, q, c = harmonic_coefficients(t, y, 3.0, [5.0])
    assert (p, q, c) == pytest.approx((0.7 * math.sin(0.4), 0.7 * math.cos(0.4), 0.2), abs=1e-12)
    # without the second frequency beside it the fit is off: the test sees a dropped column
    assert abs(amplitude_phase(t, y, 3.0)[0] - 0.7) > 1e-4


@pytest.mark.parametrize("lag", [0.0, 0.3, -2.0, math.pi])
def test_a_lag_behind_the_motions_sine_is_the_same_number_for_waves_and_tanks(lag):
    """A record ``sin(omega t - lag)``: the tank's fit and the wave analysis's phase against a ``sin(omega t)``
    reference report the same lag (rad and periods)."""
    omega = 2.0 * math.pi / 0.8
    t = np.linspace(0.0, 8.0, 4001)
    y = 0.05 * np.sin(omega * t - lag)
    amplitude, tank_lag = fit_harmonic(t, y, 0.8)
    assert amplitude == pytest.approx(0.05, rel=1e-12)
    assert math.isclose(tank_lag, math.remainder(lag, 2 * math.pi), abs_tol=1e-9) or \
        math.isclose(abs(tank_lag), math.pi, abs_tol=1e-9) and math.isclose(abs(lag), math.pi, abs_tol=1e-9)
    periods = phase_lag(t, y, np.sin(omega * t), omega)
    assert math.remainder(periods * 2 * math.pi - tank_lag, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert -math.pi < lag_behind_sine(amplitude_phase(t, y, omega)[1]) <= math.pi


def test_the_tank_analysis_reports_its_lines_without_the_cli():
    """analyze's lines for a moving tank come from the analysis (the CLI only prints them)."""
    from taichi_mps.analysis.results import TankAnalysis

    r = TankAnalysis.from_json({"motion": "sway", "period": 1.24, "window": [4.96, None], "natural_periods": [0.992, 0.58],
         "gauges": {"eta_right": {"amplitude": 0.012, "lag_rad": 0.0, "theory": 0.0123, "error": -0.024}},
         "load": {"amplitude": 62.6, "lag_rad": 0.0, "column": "Fx", "theory": 64.2, "error": -0.025}})
    lines = r.report_lines()
    assert lines[0].startswith("tank sway at T = 1.24 s; natural periods 0.992, 0.58 s")
    assert lines[1] == "eta_right: 12 mm (linear theory 12.3 mm, -2.4%)"
    assert lines[2] == "Fx: 62.6 N/m (linear theory 64.2 N/m, -2.5%)"
