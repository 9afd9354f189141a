"""First-order slip relaxation against the closed-form responses to step, ramp and sine inputs."""

import numpy as np
import pytest

from vdyn.tires.relaxation import relax, relaxation_step

SIGMA, SPEED = 0.5, 20.0
TAU = SIGMA / SPEED


@pytest.mark.parametrize("dt", [1e-3, 5e-3, 0.05])
def test_step_response(dt):
    time = np.arange(0.0, 0.2, dt)
    slip = np.full(time.shape, 0.05)
    slip[0] = 0.0
    lagged = relax(time, slip, SPEED, SIGMA)
    # the input jumps during the first step (linear over it); afterwards the lag decays exactly
    after = time >= dt
    start = relax(time[:2], slip[:2], SPEED, SIGMA)[1]
    expected = 0.05 + (start - 0.05) * np.exp(-(time[after] - dt) / TAU)
    np.testing.assert_allclose(lagged[after], expected, rtol=1e-12)


@pytest.mark.parametrize("dt", [1e-3, 0.02])
def test_ramp_response_is_exact_for_any_step(dt):
    time = np.arange(0.0, 0.3, dt)
    rate = 0.4
    lagged = relax(time, rate * time, SPEED, SIGMA)
    expected = rate * (time - TAU * (1 - np.exp(-time / TAU)))
    np.testing.assert_allclose(lagged, expected, rtol=1e-10, atol=1e-15)


def test_sine_response():
    omega, amplitude = 2 * np.pi * 3.0, 0.02
    time = np.arange(0.0, 1.0, 1e-4)
    lagged = relax(time, amplitude * np.sin(omega * time), SPEED, SIGMA)
    wt = omega * TAU
    expected = amplitude / (1 + wt**2) * (np.sin(omega * time) - wt * np.cos(omega * time) + wt * np.exp(-time / TAU))
    np.testing.assert_allclose(lagged, expected, atol=1e-8)
    # steady amplitude and phase lag of a first-order system
    steady = time > 10 * TAU
    assert np.max(np.abs(lagged[steady])) == pytest.approx(amplitude / np.sqrt(1 + wt**2), rel=1e-3)


def test_standstill_freezes_and_large_steps_stay_bounded():
    assert relaxation_step(0.01, 0.05, 0.05, 0.0, SIGMA, 1e-3) == 0.01
    value = relaxation_step(0.0, 0.05, 0.05, 100.0, 0.01, 1.0)
    assert value == pytest.approx(0.05)
