"""A square-wave disturbance term: ``a`` for the first half of every period, ``-a`` for the
second (``a`` per axis: N·m for torque axes; N then N·m for the relative-pose plant)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.disturbances.time_functions import DisturbanceTerm
from sim_core.registry import ComponentParams
from sim_core.types import FiniteFloat, PosFloat


class SquareWaveParams(ComponentParams):
    kind: Literal["square_wave"] = "square_wave"
    amplitude: list[FiniteFloat] = Field(description="a, per disturbance axis")
    period: PosFloat = Field(default=10.0, description="period, s")


class SquareWave(DisturbanceTerm):
    Params = SquareWaveParams
    description = "±a, switching every half period"

    def __init__(self, params, size):
        super().__init__(params, size)
        self.a = self.per_member(params, "amplitude")
        self.period = np.asarray([p.period for p in params])[:, None]

    @staticmethod
    def components(p):
        return len(p.amplitude)

    def __call__(self, t):
        return np.where((t % self.period) < 0.5 * self.period, self.a, -self.a)
