"""Finite-time output-feedback attitude controller of Hu & Niu (2017), eqs. (52), (64)-(65)
(seed-000 §4), an adding-a-power-integrator law on the measured quaternion and the
observer's rate estimate::

    ω̂_d = -k1 sig^κ(qv)                                        (52)
    η   = sig^(1/κ)(ω̂) + k1^(1/κ) qv
    h   = J⁻¹[-ω̂ × (J ω̂ + G J_w Ω)] + θ²γ2 sig^α1(q̃v)          (64, with J_w Ω as in (20))
    u   = J [-k2 sig^(2κ-1)(η) - h]                              (65)

``qv`` is the vector part of the error of the measured attitude against the reference. The
injection ``θ²γ2 sig^α1(q̃v)`` comes from the active observer (``accel_injection``; zero when
the controller runs on measured rates). Exponent 2κ - 1 follows the paper's proof, not the
textbook (2κ - 1)/κ (research §4.2, §9 item 11).

Gains: Table 2 prints k1 = 10, k2 = 15, κ = 13/15. Under the paper's 1 N·m limit k1 = 10
falls into a ±1 N·m limit cycle (research §0 item 4, §9 item 1); the default here is the
calibrated k1 = 1.0 that reproduces the paper's 17 s, and scenarios/hu2017/literal_gains.yaml
keeps k1 = 10 as a documented mismatch.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math.compiled import gufunc, kernel
from sim_core.math.functions import cross_into, matvec_into, sig_scalar
from sim_core.math.quaternion import quat_error_into
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat


@kernel
def finite_time_output_feedback_into(q, w, q_ref, w_ref, k1, k2, kappa, J, h_wheels, inj, out, q_e, w_e, v3):
    """One member's eq. (65) into ``out``; ``h_wheels`` is ``G J_w Ω`` (or 0), ``inj`` the
    observer's injection (or 0); ``q_e`` (4), ``w_e`` and ``v3`` (3) are scratch."""
    quat_error_into(q, q_ref, q_e)
    a = 1.0 / kappa
    k1a = k1**a
    b = 2.0 * kappa - 1.0
    for i in range(3):
        w_e[i] = w[i] - w_ref[i]
    for i in range(3):
        eta = sig_scalar(w_e[i], a) + k1a * q_e[i + 1]
        q_e[i] = -k2 * sig_scalar(eta, b) - inj[i]  # the wanted angular acceleration (q_e[:3] reused)
    matvec_into(J, w_e, v3)
    for i in range(3):
        v3[i] += h_wheels[i]
    cross_into(w_e, v3, out)  # ω × (J ω + h_w)
    matvec_into(J, q_e, v3)  # J × the acceleration in q_e[:3]
    for i in range(3):
        out[i] += v3[i]


@gufunc("(n),(m),(n),(m),(),(),(),(m,m),(m),(m)->(m)")
def finite_time_output_feedback(q, w, q_ref, w_ref, k1, k2, kappa, J, h_wheels, inj, out):
    finite_time_output_feedback_into(q, w, q_ref, w_ref, k1, k2, kappa, J, h_wheels, inj, out,
                                     np.empty(4), np.empty(3), np.empty(3))


class FiniteTimeOutputFeedbackParams(ComponentParams):
    kind: Literal["finite_time_output_feedback"] = "finite_time_output_feedback"
    k1: PosFloat = Field(default=1.0, description="virtual-control gain (Table 2 prints 10; see module notes)")
    k2: PosFloat = Field(default=15.0, description="1/s")
    kappa: float = Field(default=13.0 / 15.0, gt=0.5, lt=1.0, description="κ = κ1/κ2 in (1/2, 1), odd integers")
    wheel_momentum_in_h: bool = Field(default=True, description="include G J_w Ω in h (consistent with (20))")


@register("controller")
class FiniteTimeOutputFeedback(Controller):
    Params = FiniteTimeOutputFeedbackParams
    plants = frozenset({"rigid_spacecraft"})
    description = "Hu & Niu 2017 finite-time output-feedback law, eq. (65)"

    #: the gains in the order the compiled closed loop passes them to the kernel
    kernel_gains = ("k1", "k2", "kappa")

    def command(self, t, meas, ref, states):
        w = meas["omega"]
        h_w = self.plant.wheel_momentum(meas) if self.wheel_momentum_in_h else 0.0
        return finite_time_output_feedback(
            meas["q"], w, ref["q"], ref["omega"], self.g("k1", 0), self.g("k2", 0), self.g("kappa", 0),
            self.plant.J, np.broadcast_to(h_w, w.shape), np.broadcast_to(meas.get("accel_injection", 0.0), w.shape))
