"""Reaction-wheel friction: viscous + Coulomb + Stribeck (seed-000 eq. 8, Table 1).

For wheel i::

    d_f,i = β_d Ω_i + [β_k + β_s / (1 + (Ω_i/Ω_s)²)] sgn(Ω_i)

with sgn(0) = 0. The torque brakes the wheel (``J_w Ω̇ = -τ - d_f``) and enters the body
equation with ``+`` (seed-000 eq. 6).
"""

from __future__ import annotations

from typing import Literal, Sequence

import numpy as np
from pydantic import Field

from sim_core.math import sign0
from sim_core.registry import ComponentParams
from sim_core.stacking import stack
from sim_core.types import NonNegFloat, PosFloat


class WheelFrictionParams(ComponentParams):
    kind: Literal["stribeck"] = "stribeck"
    viscous: NonNegFloat = Field(default=0.0000318, description="β_d, N·m·s/rad")
    coulomb: NonNegFloat = Field(default=0.004, description="β_k, N·m")
    stribeck: NonNegFloat = Field(default=0.005, description="β_s, N·m")
    stribeck_speed: PosFloat = Field(default=2.5, description="Ω_s, rad/s")


class WheelFriction:
    def __init__(self, params: Sequence[WheelFrictionParams]):
        self.bd = stack(params, "viscous")[:, None]
        self.bk = stack(params, "coulomb")[:, None]
        self.bs = stack(params, "stribeck")[:, None]
        self.ws = stack(params, "stribeck_speed")[:, None]

    def torque(self, omega: np.ndarray) -> np.ndarray:
        return self.bd * omega + (self.bk + self.bs / (1.0 + (omega / self.ws) ** 2)) * sign0(omega)
