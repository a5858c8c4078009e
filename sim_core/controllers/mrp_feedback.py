"""MRP feedback, Basilisk's ``mrpFeedback`` with its integral term off (K_I < 0) and an
inertially fixed reference (ω_r = 0, so its feed-forward terms vanish)::

    u = -K σ_BR - P ω_BR,    σ_BR = MRP(q_r* ⊗ q) on the |σ| <= 1 branch

K in N·m, P in N·m·s/rad. This is the law of the Basilisk cross-check scenario."""

from __future__ import annotations

from typing import Literal

import numpy as np

from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math.compiled import gufunc, kernel
from sim_core.math.mrp import mrp_from_quat_into
from sim_core.math.quaternion import quat_error_into
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


@kernel
def mrp_feedback_into(q, w, q_ref, w_ref, K, P, out, q_e):
    """One member's ``u = -K σ_BR - P (ω - ω_r)`` into ``out`` (``q_e``: 4 values of scratch)."""
    quat_error_into(q, q_ref, q_e)
    mrp_from_quat_into(q_e, out)
    for i in range(3):
        out[i] = -K * out[i] - P * (w[i] - w_ref[i])


@gufunc("(n),(m),(n),(m),(),()->(m)")
def mrp_feedback(q, w, q_ref, w_ref, K, P, out):
    mrp_feedback_into(q, w, q_ref, w_ref, K, P, out, np.empty(4))


class MRPFeedbackParams(ComponentParams):
    kind: Literal["mrp_feedback"] = "mrp_feedback"
    K: NonNegFloat = Field(default=1.0, description="MRP gain, N·m")
    P: NonNegFloat = Field(default=6.0, description="rate gain, N·m·s/rad")


@register("controller")
class MRPFeedback(Controller):
    Params = MRPFeedbackParams
    plants = frozenset({"rigid_spacecraft"})
    description = "Basilisk mrpFeedback (no integral), u = -K σ - P ω"

    #: the gains in the order the compiled closed loop passes them to the kernel
    kernel_gains = ("K", "P")

    def command(self, t, meas, ref, states):
        return mrp_feedback(meas["q"], meas["omega"], ref["q"], ref["omega"], self.g("K", 0), self.g("P", 0))
