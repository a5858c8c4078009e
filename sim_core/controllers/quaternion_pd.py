"""Quaternion PD: ``u = -k_p q_e,v - k_d (ω - ω_r)`` with ``q_e = q_r* ⊗ q`` (canonical,
q_e0 >= 0). The seed-000 "PD-like" baseline uses the same law on the observer's ω̂
(research §5.1)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math.compiled import gufunc, kernel
from sim_core.math.quaternion import quat_error_into
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


@kernel
def quaternion_pd_into(q, w, q_ref, w_ref, kp, kd, out, q_e):
    """One member's ``u = -k_p q_e,v - k_d (ω - ω_r)`` into ``out`` (``q_e``: 4 values of scratch)."""
    quat_error_into(q, q_ref, q_e)
    for i in range(3):
        out[i] = -kp * q_e[i + 1] - kd * (w[i] - w_ref[i])


@gufunc("(n),(m),(n),(m),(),()->(m)")
def quaternion_pd(q, w, q_ref, w_ref, kp, kd, out):
    quaternion_pd_into(q, w, q_ref, w_ref, kp, kd, out, np.empty(4))


class QuaternionPDParams(ComponentParams):
    kind: Literal["quaternion_pd"] = "quaternion_pd"
    kp: NonNegFloat = Field(default=1.0, description="attitude gain, N·m")
    kd: NonNegFloat = Field(default=5.0, description="rate gain, N·m·s/rad")


@register("controller")
class QuaternionPD(Controller):
    Params = QuaternionPDParams
    plants = frozenset({"rigid_spacecraft"})
    description = "quaternion PD, u = -kp q_e,v - kd (ω - ω_r)"

    #: the gains in the order the compiled closed loop passes them to the kernel
    kernel_gains = ("kp", "kd")

    def command(self, t, meas, ref, states):
        return quaternion_pd(meas["q"], meas["omega"], ref["q"], ref["omega"], self.g("kp", 0), self.g("kd", 0))
