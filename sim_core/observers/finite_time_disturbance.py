"""Finite-time unknown-input disturbance observer of Xuan-Mung et al. (2025), eqs. (6)-(15)
(seed-001 §2), per axis on the quadrotor's x1 = Θ, x2 = Θ̇::

    (6)  ẋ2 = -γ1 ẋ1 + h u + d_l,   d_l = d + γ1 ẋ1 + g         lumped disturbance
    (7)  ẍa = -γ1 ẋa + h u                                        auxiliary system
    (8)  η = [x1 - xa, x2 - ẋa]
    (9)  η̂̇1 = η̂2,   η̂̇2 = η̇2 + ρ(η - η̂)                         ((1/γ2) ψ̇ = η̇2: γ2 cancels)
    (10) ρ(e) = Σ_i λ sig^αi(e_i) + λ' sig^αi'(e_i) + λ'' e_i,
         α1 = α/(2-α), α2 = α, α1' = (4-3α)/(2-α), α2' = (4-3α)/(3-2α)
    (11) d̂_l = γ1 η̂2 + η̇2
    (12) d̂ = -γ1 x2 - g + d̂_l

so that the estimation error obeys ``ė1 = e2, ė2 = -ρ(e)`` (13) and d - d̂ = γ1 e2 (14)-(15).
The paper does not say how η̇2 (the derivative of the measured rate) is obtained
(research §9 A3). ``derivative`` chooses:

- ``filtered`` (ours): η̇2 ≈ (η2 - z)/T_f with ż = (η2 - z)/T_f, a first-order dirty
  derivative, the continuous-time counterpart of a backward difference. d̂ then lags d by
  about T_f; since d contains the control (R(Θ)J⁻¹u) this closes a fast loop through u.
- ``exact``: η̇2 taken exactly. Then (13) is autonomous and d̂ = d - γ1 e2 exactly; the
  observer integrates e = η - η̂ and the law solves the control-dependent loop in closed form
  (:mod:`sim_core.controllers._euler_torque`). This needs the true external d_ω, which the
  Simulation supplies as an oracle: the research notes' "ideal" closed loop (§10), the only
  one that reproduces the paper's near-constraint Fig. 2 runs.

Gains default to Table 2: α = 0.7, [λ, λ', λ''] = [5, 1, 2] for both error components
(research §2, mapping [A]), γ1 = 0.1, γ2 = 0.01 (no effect).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.functions import sig_mirror, sig_pair
from sim_core.observers._base import Observer
from sim_core.plants.quadrotor_attitude import gyroscopic, measured_euler_rate, per_member
from sim_core.registry import ComponentParams, register
from sim_core.stacking import columns, stack
from sim_core.types import FiniteFloat, PosFloat


class FiniteTimeDisturbanceObserverParams(ComponentParams):
    kind: Literal["finite_time_disturbance"] = "finite_time_disturbance"
    alpha: float = Field(default=0.7, gt=0.0, lt=1.0, description="α in (0, 1)")
    lam: PosFloat = Field(default=5.0, description="λ_i, the sig^αi gain")
    lam_p: PosFloat = Field(default=1.0, description="λ_i', the sig^αi' gain")
    lam_pp: PosFloat = Field(default=2.0, description="λ_i'', the linear gain")
    gamma1: PosFloat = 0.1
    gamma2: PosFloat = Field(default=0.01, description="cancels out of (9)-(11); kept for the record")
    derivative: Literal["filtered", "exact"] = Field(default="filtered", description="how η̇2 is obtained (see module notes)")
    derivative_time_constant: PosFloat = Field(default=0.002, description="T_f of the filtered derivative, s")
    eta_hat0: list[FiniteFloat] = Field(default=[0.0, 0.0], min_length=2, max_length=2,
                                        description="η̂(0) = [η̂1, η̂2] on every axis (η(0) = 0)")


def exponents(alpha):
    """(α1, α2, α1', α2') of eq. (10); α1 + α1' = 2 for every α."""
    return alpha / (2 - alpha), alpha, (4 - 3 * alpha) / (2 - alpha), (4 - 3 * alpha) / (3 - 2 * alpha)


@kernel
def rho_scalar(e1, e2, a1, a2, a2p, lam, lam_p, lam_pp):
    """ρ(η_e) of eq. (10) for one axis, with the exponents of :func:`exponents` but α1', which
    (10) makes 2 - α1: ``e1`` to α1 and α1' with one power
    (:func:`~sim_core.math.functions.sig_mirror`), ``e2`` to α2 and α2' with one logarithm
    (:func:`~sim_core.math.functions.sig_pair`)."""
    s1, s1p = sig_mirror(e1, a1)
    s2, s2p = sig_pair(e2, a2, a2p)
    return lam * s1 + lam_p * s1p + lam_pp * e1 + lam * s2 + lam_p * s2p + lam_pp * e2


@kernel
def filtered_estimate_scalar(x2, xa_dot, z, eta_hat2, g, gamma1, Tf):
    """d̂ of eqs. (11)-(12) for one axis, with the filtered η̇2 (``g``: that axis of g(ω))."""
    eta2_dot = (x2 - xa_dot - z) / Tf
    d_l = gamma1 * eta_hat2 + eta2_dot
    return -gamma1 * x2 - g + d_l


@kernel
def filtered_rates_scalar(x1, x2, xa, xa_dot, eta_hat1, eta_hat2, z, torque, J, gamma1, Tf,
                          a1, a2, a2p, lam, lam_p, lam_pp):
    """``(ẍa, η̂̇2, ż)`` of eqs. (7)-(9) for one axis with the filtered η̇2 (``torque``: that
    axis of the body torque the plant received; ẋa = xa_dot, η̂̇1 = η̂2 need no kernel)."""
    xa_ddot = -gamma1 * xa_dot + torque / J
    eta1 = x1 - xa
    eta2 = x2 - xa_dot
    eta2_dot = (eta2 - z) / Tf
    return xa_ddot, eta2_dot + rho_scalar(eta1 - eta_hat1, eta2 - eta_hat2, a1, a2, a2p, lam, lam_p, lam_pp), eta2_dot


@part_gufunc("(),(),(),(),(),(),(),()->()")
def _rho(e1, e2, a1, a2, a2p, lam, lam_p, lam_pp, out):
    out[0] = rho_scalar(e1, e2, a1, a2, a2p, lam, lam_p, lam_pp)


@part_gufunc("(),(),(),(),(),(),()->()")
def _filtered_estimate(x2, xa_dot, z, eta_hat2, g, gamma1, Tf, out):
    out[0] = filtered_estimate_scalar(x2, xa_dot, z, eta_hat2, g, gamma1, Tf)


@part_gufunc("(),(),(),(),(),(),(),(),(),(),(),(),(),(),(),(),()->(),(),()")
def _filtered_rates(x1, x2, xa, xa_dot, eta_hat1, eta_hat2, z, torque, J, gamma1, Tf, a1, a2, a2p, lam, lam_p,
                    lam_pp, xa_ddot, eta_hat2_dot, z_dot):
    xa_ddot[0], eta_hat2_dot[0], z_dot[0] = filtered_rates_scalar(
        x1, x2, xa, xa_dot, eta_hat1, eta_hat2, z, torque, J, gamma1, Tf, a1, a2, a2p, lam, lam_p, lam_pp)


def rho(e1: np.ndarray, e2: np.ndarray, alpha, lam, lam_p, lam_pp) -> np.ndarray:
    """ρ(η_e) of eq. (10)."""
    a1, a2, _, a2p = exponents(alpha)
    return _rho(e1, e2, a1, a2, a2p, lam, lam_p, lam_pp)


@register("observer")
class FiniteTimeDisturbanceObserver(Observer):
    Params = FiniteTimeDisturbanceObserverParams
    plants = frozenset({"quadrotor_attitude"})
    description = "Xuan-Mung 2025 finite-time disturbance observer, eqs. (6)-(12)"

    def __init__(self, params, plant):
        super().__init__(params, plant)
        self.alpha, self.lam, self.lam_p, self.lam_pp, self.gamma1, self.Tf = columns(
            params, "alpha", "lam", "lam_p", "lam_pp", "gamma1", "derivative_time_constant")
        self.exact = params[0].derivative == "exact"
        #: the Simulation adds the true external disturbance to the measurement as ``disturbance_true``
        self.needs_true_disturbance = self.exact
        self.eta_hat0 = stack(params, "eta_hat0")  # (B, 2)

    def state_shapes(self):
        if self.exact:
            return {"eta_e1": (3,), "eta_e2": (3,)}
        return {"xa": (3,), "xa_dot": (3,), "eta_hat1": (3,), "eta_hat2": (3,), "z": (3,)}

    def initial_state(self, meas):
        e = np.broadcast_to(self.eta_hat0[:, None, :], meas["euler"].shape[:1] + (3, 2))
        if self.exact:  # η(0) = 0, so η_e(0) = -η̂(0)
            return {"eta_e1": -e[..., 0].copy(), "eta_e2": -e[..., 1].copy()}
        x2 = self._x2(meas)
        return {"xa": meas["euler"].copy(), "xa_dot": x2.copy(), "eta_hat1": e[..., 0].copy(), "eta_hat2": e[..., 1].copy(),
                "z": np.zeros_like(x2)}

    @staticmethod
    def _x2(meas):
        return measured_euler_rate(meas)[1]

    def gains(self, like: np.ndarray) -> tuple[np.ndarray, ...]:
        """``(γ1, T_f, α1, α2, α2', λ, λ', λ'')`` per member (α1' = 2 - α1 is implied:
        :func:`rho_scalar`), shaped to broadcast against ``like`` (a state block, possibly with
        a recording axis)."""
        a1, a2, _, a2p = exponents(self.alpha)
        return tuple(per_member(v, like) for v in (self.gamma1, self.Tf, a1, a2, a2p, self.lam, self.lam_p,
                                                     self.lam_pp))

    def estimate(self, states, meas):
        if self.exact:
            return {"disturbance_error": per_member(self.gamma1, states["eta_e2"]) * states["eta_e2"]}
        x2 = self._x2(meas)
        gamma1, Tf = self.gains(x2)[:2]
        g = gyroscopic(meas["omega"], self.plant.Jd)
        return {"disturbance_hat": _filtered_estimate(x2, states["xa_dot"], states["z"], states["eta_hat2"], g,
                                                      gamma1, Tf)}

    def derivative(self, t, states, meas, plant_input):
        gamma1, Tf, *rest = self.gains(meas["euler"])
        if self.exact:
            return {"eta_e1": states["eta_e2"], "eta_e2": -_rho(states["eta_e1"], states["eta_e2"], *rest)}
        x2 = self._x2(meas)
        u = self.plant.control_signals(plant_input)["torque"]
        xa_ddot, eta_hat2_dot, z_dot = _filtered_rates(
            meas["euler"], x2, states["xa"], states["xa_dot"], states["eta_hat1"], states["eta_hat2"], states["z"], u,
            self.plant.Jd, gamma1, Tf, *rest)
        return {"xa": states["xa_dot"], "xa_dot": xa_ddot, "eta_hat1": states["eta_hat2"], "eta_hat2": eta_hat2_dot,
                "z": z_dot}
