"""Metrics on signals with known answers."""

import numpy as np
import pytest

from sim_core.metrics import energy, effort, euler_path_length, overshoot, rmse, settling_time, steady_state_error
from sim_core.math import quat_from_euler321

t = np.linspace(0.0, 10.0, 10001)


def test_settling_time_of_exponential():
    y = np.exp(-t)[None, :]
    # e^{-t} = 0.02 at t = ln 50 = 3.912
    assert settling_time(y, t, 0.02)[0] == pytest.approx(np.log(50.0), abs=2e-3)
    assert settling_time(y, t, 2.0)[0] == 0.0
    assert np.isinf(settling_time(np.ones((1, t.size)), t, 0.5)[0])


def test_settling_time_uses_last_exceedance():
    y = np.where((t > 6.0) & (t < 6.5), 1.0, 0.0)[None, :] + np.exp(-t)[None, :]
    assert settling_time(y, t, 0.5)[0] == pytest.approx(6.5, abs=2e-3)


def test_energy_and_effort_of_constant_and_sine():
    u = np.stack([np.full_like(t, 3.0), np.full_like(t, 4.0)], -1)[None]  # ‖u‖ = 5
    norm = np.linalg.norm(u, axis=-1)
    assert energy(norm, t)[0] == pytest.approx(250.0)
    assert effort(norm, t)[0] == pytest.approx(50.0)
    s = np.abs(np.sin(t))[None]
    assert energy(s, t)[0] == pytest.approx(5.0 - np.sin(20.0) / 4.0, rel=1e-6)


def test_steady_state_and_rmse():
    y = (1.0 + 0.0 * t)[None]
    y[:, t >= 8.0] = 0.2
    assert steady_state_error(y, t, 2.0)[0] == pytest.approx(0.2)
    assert rmse(np.sin(t * 2 * np.pi)[None])[0] == pytest.approx(np.sqrt(0.5), rel=1e-3)


def test_overshoot_of_damped_oscillator():
    zeta = 0.3
    wd = np.sqrt(1 - zeta**2)
    x = np.exp(-zeta * t) * (np.cos(wd * t) + zeta / wd * np.sin(wd * t))
    expected = np.exp(-zeta * np.pi / wd)
    assert overshoot(x[None, :, None])[0] == pytest.approx(expected, rel=1e-4)
    assert overshoot(np.exp(-t)[None, :, None])[0] == 0.0


def test_euler_path_length_of_straight_yaw():
    yaw = np.linspace(0.0, 1.2, 500)
    q = quat_from_euler321(np.stack([yaw, 0 * yaw, 0 * yaw], -1))[None]
    assert euler_path_length(q)[0] == pytest.approx(1.2, rel=1e-9)
    # through ±π: unwrapped, not a 2π jump
    yaw2 = np.linspace(3.0, 3.4, 200)
    q2 = quat_from_euler321(np.stack([yaw2, 0 * yaw2, 0 * yaw2], -1))[None]
    assert euler_path_length(q2)[0] == pytest.approx(0.4, rel=1e-6)


def test_crossing_sees_components_that_start_at_zero():
    """A regulated axis that starts at zero, is pushed off and comes back through zero has a
    crossing, measured against the side of its first departure; one that never crosses has none."""
    from sim_core.metrics import crossing

    t = np.linspace(0.0, 10.0, 2001)
    bump = 0.3 * t * np.exp(-t)                       # leaves zero upwards and returns, no crossing
    through = bump - 0.02 * np.exp(-0.5 * (t - 6.0) ** 2)   # the same, then dips 0.02-ish below zero
    x = np.stack([np.zeros_like(t), bump, through], axis=-1)[None]
    assert crossing(x[:, :, :2])[0] == 0.0
    assert crossing(x)[0] == pytest.approx(-through.min(), rel=1e-12)
    assert -through.min() > 0.015
    # a component starting away from zero keeps its initial sign as the reference
    y = np.exp(-t) * np.cos(2.0 * t)
    assert crossing(y[None, :, None])[0] == pytest.approx(-y.min(), rel=1e-12)
    # starting negative and departing negative: the excursion is above zero
    assert crossing(-x)[0] == pytest.approx(-through.min(), rel=1e-12)
    assert crossing(np.zeros((2, 5, 3))).tolist() == [0.0, 0.0]
