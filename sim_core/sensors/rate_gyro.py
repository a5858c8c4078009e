"""Rate gyro: ``ω_meas = ω + b + n``, with constant bias ``b`` (rad/s) and white noise
``n ~ N(0, σ²)`` per axis, redrawn every ``period`` seconds (each step when null) and held."""

from __future__ import annotations

from typing import Optional

import numpy as np
from pydantic import BaseModel, Field

from sim_core.sensors.random_streams import normal
from sim_core.types import NonNegFloat, PosFloat, Vector3

STREAM = 12


class RateGyroParams(BaseModel):
    model_config = {"extra": "forbid"}
    noise_std: NonNegFloat = Field(default=0.0, description="σ per axis, rad/s")
    bias: Vector3 = Field(default=[0.0, 0, 0], description="constant bias, rad/s")
    period: Optional[PosFloat] = None
    enabled: bool = True


class RateGyro:
    def __init__(self, params: RateGyroParams):
        self.std = params.noise_std
        self.bias = np.asarray(params.bias, dtype=float)
        self.period = params.period
        self.enabled = params.enabled

    def sample(self, seed: int, members: np.ndarray, counter: int, w_shape: tuple[int, ...]) -> np.ndarray:
        n = int(np.prod(w_shape[1:], dtype=int))
        return normal(seed, members, STREAM, counter, n).reshape((len(members),) + tuple(w_shape[1:]))

    def apply(self, w: np.ndarray, z: np.ndarray) -> np.ndarray:
        if not self.enabled:
            return w
        return w + self.bias + self.std * z

    def switch_table(self) -> list:
        """``sensors.rate_gyro.enabled`` and ``.noise_std``."""
        from sim_core.switches import finite, switch

        p = "sensors.rate_gyro"
        return [
            switch(p + ".enabled", "bool", "Noise and disturbance", "rate gyro", lambda: self.enabled,
                   lambda v: setattr(self, "enabled", bool(v))),
            switch(p + ".noise_std", "number", "Noise and disturbance", "gyro noise std (rad/s)", lambda: self.std,
                   lambda v: setattr(self, "std", finite(v)), low=0.0, high=max(0.01, 4.0 * self.std)),
        ]
