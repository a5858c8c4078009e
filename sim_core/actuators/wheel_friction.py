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

from sim_core.math.compiled import gufunc, kernel
from sim_core.registry import ComponentParams
from sim_core.stacking import stack
from sim_core.types import NonNegFloat, PosFloat


@kernel
def friction_scalar(w: float, bd: float, bk: float, bs: float, ws: float) -> float:
    """``d_f = β_d Ω + [β_k + β_s / (1 + (Ω/Ω_s)²)] sgn(Ω)`` of one wheel (sgn(0) = 0)."""
    r = w / ws
    s = 1.0 if w > 0.0 else (-1.0 if w < 0.0 else 0.0)
    return bd * w + (bk + bs / (1.0 + r * r)) * s


@gufunc("(),(),(),(),()->()")
def _friction(w, bd, bk, bs, ws, out):
    out[0] = friction_scalar(w, bd, bk, bs, ws)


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
        return _friction(omega, self.bd, self.bk, self.bs, self.ws)

    def kernel_params(self) -> np.ndarray:
        """``(B, 4)``: β_d, β_k, β_s, Ω_s per member, in :func:`friction_scalar`'s order."""
        return np.concatenate([self.bd, self.bk, self.bs, self.ws], axis=1)
