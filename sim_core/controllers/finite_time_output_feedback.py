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
from sim_core.math import cross, quat_error, sig
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat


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

    def command(self, t, meas, ref, states):
        k1, k2, kappa = self.g("k1"), self.g("k2"), self.g("kappa")
        qv = quat_error(meas["q"], ref["q"])[:, 1:]
        w = meas["omega"] - ref["omega"]
        eta = sig(w, 1.0 / kappa) + k1 ** (1.0 / kappa) * qv
        J = self.plant.J
        H = np.einsum("bij,bj->bi", J, w)
        if self.wheel_momentum_in_h:
            H = H + self.plant.wheel_momentum(meas)
        inj = meas.get("accel_injection", 0.0)
        accel = -k2 * sig(eta, 2.0 * kappa - 1.0) - inj
        return np.einsum("bij,bj->bi", J, accel) + cross(w, H)
