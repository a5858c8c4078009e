"""Quaternion PD: ``u = -k_p q_e,v - k_d (ω - ω_r)`` with ``q_e = q_r* ⊗ q`` (canonical,
q_e0 >= 0). The seed-000 "PD-like" baseline uses the same law on the observer's ω̂
(research §5.1)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math import quat_error
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


class QuaternionPDParams(ComponentParams):
    kind: Literal["quaternion_pd"] = "quaternion_pd"
    kp: NonNegFloat = Field(default=1.0, description="attitude gain, N·m")
    kd: NonNegFloat = Field(default=5.0, description="rate gain, N·m·s/rad")


@register("controller")
class QuaternionPD(Controller):
    Params = QuaternionPDParams
    plants = frozenset({"rigid_spacecraft"})
    description = "quaternion PD, u = -kp q_e,v - kd (ω - ω_r)"

    def command(self, t, meas, ref, states):
        qe = quat_error(meas["q"], ref["q"])
        return -self.g("kp") * qe[..., 1:] - self.g("kd") * (meas["omega"] - ref["omega"])
