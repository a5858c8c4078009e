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

Each evaluation is one kernel per member (:func:`aismc_command_into`,
:func:`aismc_rates_into`), which the batched methods call through generalized ufuncs and
the compiled loop (:mod:`sim_core.loops.fault_tolerant_spacecraft`) calls directly.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.functions import clip_scalar, cross3
from sim_core.math.quaternion import quat_error_into
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat, PosFloat


@kernel
def aismc_terms_into(q, w, q_ref, w_ref, z, KP, KI, lam, nD, S, qe):
    """One member's sliding variable ``S`` (11) into ``S`` and the regressor norms
    ``(‖Y1‖, ‖Y2‖)`` (15), returned (``qe``: 4 values of scratch)."""
    quat_error_into(q, q_ref, qe)
    q0 = qe[0]
    we0, we1, we2 = w[0] - w_ref[0], w[1] - w_ref[1], w[2] - w_ref[2]
    c0, c1, c2 = cross3(qe[1], qe[2], qe[3], we0, we1, we2)
    qd0, qd1, qd2 = 0.5 * (q0 * we0 + c0), 0.5 * (q0 * we1 + c1), 0.5 * (q0 * we2 + c2)
    S[0] = qd0 + KP * qe[1] + KI * z[0]
    S[1] = qd1 + KP * qe[2] + KI * z[1]
    S[2] = qd2 + KP * qe[3] + KI * z[2]
    a = 0.0  # ‖q̈_r - λ S‖ with q̈_r = -K_P q̇ - K_I q
    b = 0.0  # ‖q̇_r‖ with q̇_r = -K_P q - K_I z
    qd = (qd0, qd1, qd2)
    for i in range(3):
        e = (-KP * qd[i] - KI * qe[i + 1]) - lam * S[i]
        r = -KP * qe[i + 1] - KI * z[i]
        a += e * e
        b += r * r
    n_qd = np.sqrt(qd0 * qd0 + qd1 * qd1 + qd2 * qd2)
    y1a, y1b = np.sqrt(a), np.sqrt(b) * n_qd
    c = 0.5 * (1.0 / max(abs(q0), 1e-6))  # ‖P‖/2 = 1/(2|q0|)
    y2a, y2b, y2c = c * 1.0, c * nD, c * n_qd**2
    return np.sqrt(y1a * y1a + y1b * y1b), np.sqrt(y2a * y2a + y2b * y2b + y2c * y2c)


@kernel
def aismc_command_into(q, w, q_ref, w_ref, z, alpha, KP, KI, K, lam, eps, nD, out, S, qe):
    """One member's ``v = -[K S + (α̂1 ‖Y1‖ + α̂2 ‖Y2‖) sat(S/ε)]`` (16), (26) into ``out``."""
    y1, y2 = aismc_terms_into(q, w, q_ref, w_ref, z, KP, KI, lam, nD, S, qe)
    gain = alpha[0] * y1 + alpha[1] * y2
    for i in range(3):
        out[i] = -(K * S[i] + gain * clip_scalar((1.0 / eps) * S[i], 1.0))


@kernel
def aismc_rates_into(q, w, q_ref, w_ref, z, alpha, beta, KP, KI, lam, gamma, eta, nD, dz, dalpha, dbeta, S, qe):
    """One member's state rates: ``ż = q``, ``α̂̇_i = γ_i ‖Y_i‖ ‖S‖ - β_i² α̂_i``,
    ``β̇_i = -η_i β_i`` (17)."""
    y1, y2 = aismc_terms_into(q, w, q_ref, w_ref, z, KP, KI, lam, nD, S, qe)
    n_S = np.sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2])
    for i in range(3):
        dz[i] = qe[i + 1]
    dalpha[0] = gamma[0] * y1 * n_S - beta[0] ** 2 * alpha[0]
    dalpha[1] = gamma[1] * y2 * n_S - beta[1] ** 2 * alpha[1]
    for i in range(2):
        dbeta[i] = -eta[i] * beta[i]


@part_gufunc("(n),(m),(n),(m),(m),(k),(),(),(),(),(),()->(m)")
def _aismc_command(q, w, q_ref, w_ref, z, alpha, KP, KI, K, lam, eps, nD, out):
    aismc_command_into(q, w, q_ref, w_ref, z, alpha, KP, KI, K, lam, eps, nD, out, np.empty(3), np.empty(4))


@part_gufunc("(n),(m),(n),(m),(m),(k),(k),(),(),(),(k),(k),()->(m),(k),(k)")
def _aismc_rates(q, w, q_ref, w_ref, z, alpha, beta, KP, KI, lam, gamma, eta, nD, dz, dalpha, dbeta):
    aismc_rates_into(q, w, q_ref, w_ref, z, alpha, beta, KP, KI, lam, gamma, eta, nD, dz, dalpha, dbeta,
                     np.empty(3), np.empty(4))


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

    def command(self, t, meas, ref, states):
        g = self.gains
        return _aismc_command(meas["q"], meas["omega"], ref["q"], ref["omega"], states["z"], states["alpha_hat"],
                              g["KP"], g["KI"], g["K"], g["lam"], g["eps"], self._dnorm())

    def derivative(self, t, meas, ref, states, applied):
        g = self.gains
        dz, dalpha, dbeta = _aismc_rates(meas["q"], meas["omega"], ref["q"], ref["omega"], states["z"],
                                         states["alpha_hat"], states["beta"], g["KP"], g["KI"], g["lam"], g["gamma"],
                                         g["eta"], self._dnorm())
        return {"z": dz, "alpha_hat": dalpha, "beta": dbeta}
