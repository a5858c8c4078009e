"""MRP feedback, Basilisk's ``mrpFeedback`` with its integral term off (K_I < 0) and an
inertially fixed reference (ω_r = 0, so its feed-forward terms vanish)::

    u = -K σ_BR - P ω_BR,    σ_BR = MRP(q_r* ⊗ q) on the |σ| <= 1 branch

K in N·m, P in N·m·s/rad. This is the law of the Basilisk cross-check scenario."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math import mrp_from_quat, quat_error
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


class MRPFeedbackParams(ComponentParams):
    kind: Literal["mrp_feedback"] = "mrp_feedback"
    K: NonNegFloat = Field(default=1.0, description="MRP gain, N·m")
    P: NonNegFloat = Field(default=6.0, description="rate gain, N·m·s/rad")


@register("controller")
class MRPFeedback(Controller):
    Params = MRPFeedbackParams
    plants = frozenset({"rigid_spacecraft"})
    description = "Basilisk mrpFeedback (no integral), u = -K σ - P ω"

    def command(self, t, meas, ref, states):
        sigma = mrp_from_quat(quat_error(meas["q"], ref["q"]))
        return -self.g("K") * sigma - self.g("P") * (meas["omega"] - ref["omega"])
