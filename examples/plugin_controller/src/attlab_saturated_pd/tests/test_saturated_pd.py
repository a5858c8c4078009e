"""The example law against its formula, and the square wave against its definition."""

import numpy as np

from ..disturbance import SquareWave, SquareWaveParams
from ..law import SaturatedPD, SaturatedPDParams


class _Plant:
    input_shape = (3,)


def test_small_errors_are_pd_and_large_ones_saturate():
    law = SaturatedPD([SaturatedPDParams(kp=2.0, kd=1.0, u_max=0.1)] * 2, _Plant())
    half = np.deg2rad(1.0) / 2  # a 1° error about x, and a 90° one
    q = np.array([[np.cos(half), np.sin(half), 0, 0], [np.cos(np.pi / 4), 0, np.sin(np.pi / 4), 0]])
    w = np.array([[0.0, 0.001, 0], [0, 0, 0]])
    ref = {"q": np.array([[1.0, 0, 0, 0]] * 2), "omega": np.zeros((2, 3))}
    u = law.command(0.0, {"q": q, "omega": w}, ref, {})
    np.testing.assert_allclose(u[0], [-2.0 * np.sin(half), -0.001, 0.0])
    np.testing.assert_allclose(u[1], [0.0, -0.1, 0.0])


def test_square_wave_switches_every_half_period():
    term = SquareWave([SquareWaveParams(amplitude=[1.0, 0, -2.0], period=4.0)], 3)
    np.testing.assert_array_equal(term(1.0), [[1.0, 0, -2.0]])
    np.testing.assert_array_equal(term(3.0), [[-1.0, 0, 2.0]])
    np.testing.assert_array_equal(term(5.0), [[1.0, 0, -2.0]])
