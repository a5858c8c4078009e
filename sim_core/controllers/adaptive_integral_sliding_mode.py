"""Adaptive integral-type sliding-mode control (AISMC) of Hu, Zhang, Huo & Xiao (2011)
(seed-004 §2, Eqs. (11)-(17), (26)); with ``KI = 0`` it is their ASMC baseline.

With ``q`` the vector part of the attitude error (q0 its scalar part), ``R = q0 I + q×``,
``q̇ = ½ R ω``, ``z = ∫ q dt``::

    S      = q̇ + K_P q + K_I z                                  (11)
    q̇_r    = -K_P q - K_I z,   q̈_r = -K_P q̇ - K_I q             (12)-(13)
    Y1     = [‖q̈_r - λ S‖, ‖q̇_r‖ ‖q̇‖],  Y2 = ‖P‖/2 [1, ‖D‖, ‖q̇‖²],  ‖P‖ = 1/|q0|   (15)
    v      = -[K S + (α̂1 ‖Y1‖ + α̂2 ‖Y2‖) sat(S/ε)]              (16), boundary layer (26)
    α̂̇_i    = γ_i ‖Y_i‖ ‖S‖ - β_i² α̂_i,   β̇_i = -η_i β_i         (17)

The thruster forces are ``u = Dᵀ v`` (actuators.allocation: transpose, as reconstructed) or
``u = D⁺ v`` (allocation: pinv, our option: it evens out the 65× weaker x axis so K can be
~50× smaller). Eqs. (16)-(17) are missing from the extraction; the forms above are research
§2.3-2.4's reconstruction (variant A). The law never sees the fault matrix E, the stuck
values or the fault time (Remark 3): it reads only the measured attitude and rate.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math import cross, quat_error, sat_linear
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat, PosFloat


class AISMCParams(ComponentParams):
    kind: Literal["adaptive_integral_sliding_mode"] = "adaptive_integral_sliding_mode"
    KP: PosFloat = Field(default=0.3, description="surface gain K_P (ours; Table 1 is missing)")
    KI: NonNegFloat = Field(default=0.02, description="integral gain K_I (0 gives the ASMC baseline)")
    K: PosFloat = Field(default=2000.0, description="feedback gain K = k I (ours; ~40 with pinv allocation)")
    lam: PosFloat = Field(default=0.1, description="λ of Y1")
    gamma: list[PosFloat] = Field(default=[1.0, 1.0], min_length=2, max_length=2)
    eta: list[PosFloat] = Field(default=[0.1, 0.1], min_length=2, max_length=2)
    beta0: list[PosFloat] = Field(default=[1.0, 1.0], min_length=2, max_length=2)
    alpha0: list[NonNegFloat] = Field(default=[0.0, 0.0], min_length=2, max_length=2)
    eps: PosFloat = Field(default=0.01, description="boundary layer ε of sat(S/ε)")


def _n(x):
    return np.sqrt(np.sum(x * x, axis=-1))


@register("controller")
class AdaptiveIntegralSlidingMode(Controller):
    Params = AISMCParams
    plants = frozenset({"rigid_spacecraft"})
    description = "Hu et al. 2011 adaptive integral sliding-mode FTC (KI = 0: ASMC)"

    def state_shapes(self):
        return {"z": (3,), "alpha_hat": (2,), "beta": (2,)}

    def initial_state(self, meas):
        B = len(self.gains["KP"])
        return {"z": np.zeros((B, 3)), "alpha_hat": self.gains["alpha0"].copy(), "beta": self.gains["beta0"].copy()}

    def _dnorm(self) -> float:
        if not hasattr(self, "_nD"):
            D = getattr(self, "distribution", None)
            self._nD = float(np.linalg.norm(D, 2)) if D is not None else 1.0
        return self._nD

    def _terms(self, meas, ref, states):
        # command() and derivative() of one evaluation share these terms; the memo holds the
        # very objects it was computed from, so an identity match cannot be a recycled id
        memo = getattr(self, "_memo", None)
        if memo is not None and memo[0] is meas and memo[1] is states["z"]:
            return memo[2]
        out = self._compute_terms(meas, ref, states)
        self._memo = (meas, states["z"], out)
        return out

    def _compute_terms(self, meas, ref, states):
        qe = quat_error(meas["q"], ref["q"])
        q0, q = qe[:, :1], qe[:, 1:]
        w = meas["omega"] - ref["omega"]
        qd = 0.5 * (q0 * w + cross(q, w))
        KP, KI, lam = self.g("KP"), self.g("KI"), self.g("lam")
        z = states["z"]
        S = qd + KP * q + KI * z
        qr_d = -KP * q - KI * z
        qr_dd = -KP * qd - KI * q
        nD = self._dnorm()
        nP = 1.0 / np.maximum(np.abs(q0[:, 0]), 1e-6)
        Y1 = np.stack([_n(qr_dd - lam * S), _n(qr_d) * _n(qd)], -1)
        Y2 = 0.5 * nP[:, None] * np.stack([np.ones_like(nP), np.full_like(nP, nD), _n(qd) ** 2], -1)
        return q, S, _n(Y1), _n(Y2)

    def command(self, t, meas, ref, states):
        q, S, y1, y2 = self._terms(meas, ref, states)
        a = states["alpha_hat"]
        gain = (a[:, 0] * y1 + a[:, 1] * y2)[:, None]
        return -(self.g("K") * S + gain * sat_linear(S, 1.0, 1.0 / self.g("eps")))

    def derivative(self, t, meas, ref, states, applied):
        q, S, y1, y2 = self._terms(meas, ref, states)
        beta = states["beta"]
        gamma, eta = self.gains["gamma"], self.gains["eta"]
        adot = gamma * np.stack([y1, y2], -1) * _n(S)[:, None] - beta**2 * states["alpha_hat"]
        return {"z": q, "alpha_hat": adot, "beta": -eta * beta}
