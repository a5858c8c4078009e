"""Finite-time angular-velocity observer of Hu & Niu (2017), eqs. (19)-(20) (seed-000 §3).

With the estimation error ``q̃ = q̂⁻¹ ⊗ q`` (sign flipped so that ``q̃0 >= 0``),
``P = (q̃0 I + S(q̃v))/2`` and ``C(q̃)`` the DCM of eq. (21) (``C⁻¹ = R(q̃)``)::

    (19) q̂̇ = ½ E(q̂) C(q̃)⁻¹ [ω̂ + θγ1 P⁻¹ sig^α(q̃v) + 2γ3 q̃v / (q̃0 (1 - q̃vᵀq̃v))]
    (20) J ω̂̇ = -ω̂ × (J ω̂ + G J_w Ω) + u + θ²γ2 J sig^α1(q̃v),   α1 = 2α - 1

``u`` is the torque actually delivered to the body (saturated, lagged, faulty: research §3.2
and §9 item 8), ``q`` the measured attitude and ``Ω`` the measured wheel speeds. The
reconstruction of (19) reproduces the printed error kinematics (23),
``q̃̇v = P ω̃ - θγ1 sig^α(q̃v) - γ3 q̃v/(1 - q̃vᵀq̃v)``, which the tests check by finite
differences. Gains default to Table 2 (γ1 = 1.5, γ2 = 1.2, γ3 = 1.5, θ = 6, α = 0.95).

Besides ``omega`` (= ω̂) the observer exports ``accel_injection`` = θ²γ2 sig^α1(q̃v), the
term of (20) that the controller of eq. (65) cancels (at steady state it balances
J⁻¹(d + d_f)).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.math import dcm_from_quat, quat_canonical, quat_conjugate, quat_kinematics, quat_multiply, quat_normalize, sig
from sim_core.math import cross, skew
from sim_core.observers._base import Observer
from sim_core.registry import ComponentParams, register
from sim_core.stacking import columns
from sim_core.types import PosFloat, Vector3


class FiniteTimeVelocityObserverParams(ComponentParams):
    kind: Literal["finite_time_velocity"] = "finite_time_velocity"
    gamma1: PosFloat = 1.5
    gamma2: PosFloat = 1.2
    gamma3: PosFloat = 1.5
    theta: PosFloat = 6.0
    alpha: float = Field(default=0.95, gt=0.5, lt=1.0, description="α in (1/2, 1); α1 = 2α - 1")
    omega_hat0: Vector3 = Field(default=[0.1, 0.1, 0.1], description="ω̂(0), rad/s (q̂(0) = measured q(0))")


def error_quaternion(q_hat: np.ndarray, q: np.ndarray) -> np.ndarray:
    """``q̃ = q̂⁻¹ ⊗ q`` on the ``q̃0 >= 0`` branch."""
    return quat_canonical(quat_multiply(quat_conjugate(q_hat), q))


def correction(qt: np.ndarray, theta, gamma1, gamma3, alpha) -> np.ndarray:
    """``θγ1 P⁻¹ sig^α(q̃v) + 2γ3 q̃v/(q̃0(1 - q̃vᵀq̃v))``, the bracket of (19) less ω̂."""
    q0, qv = qt[..., :1], qt[..., 1:]
    P = 0.5 * (q0[..., None] * np.eye(3) + skew(qv))
    term1 = np.linalg.solve(P, (theta * gamma1 * sig(qv, alpha))[..., None])[..., 0]
    term2 = 2.0 * gamma3 * qv / (q0 * (1.0 - np.sum(qv * qv, -1, keepdims=True)))
    return term1 + term2


@register("observer")
class FiniteTimeVelocityObserver(Observer):
    Params = FiniteTimeVelocityObserverParams
    plants = frozenset({"rigid_spacecraft"})
    description = "Hu & Niu 2017 finite-time angular-velocity observer, eqs. (19)-(20)"

    def __init__(self, params, plant):
        super().__init__(params, plant)
        self.g1, self.g2, self.g3, self.theta, self.alpha = columns(params, "gamma1", "gamma2", "gamma3", "theta", "alpha")
        self.alpha1 = 2.0 * self.alpha - 1.0
        self.w0 = np.asarray([p.omega_hat0 for p in params], dtype=float)

    def state_shapes(self):
        return {"q_hat": (4,), "omega_hat": (3,)}

    def initial_state(self, meas):
        return {"q_hat": np.asarray(meas["q"], dtype=float).copy(), "omega_hat": self.w0.copy()}

    def _qt(self, states, meas):
        return error_quaternion(states["q_hat"], meas["q"])

    def estimate(self, states, meas):
        qt = self._qt(states, meas)
        return {
            "omega": states["omega_hat"],
            "accel_injection": self.theta**2 * self.g2 * sig(qt[:, 1:], self.alpha1),
            "q_tilde": qt,
        }

    def derivative(self, t, states, meas, plant_input):
        qh, wh = states["q_hat"], states["omega_hat"]
        qt = self._qt(states, meas)
        bracket = wh + correction(qt, self.theta, self.g1, self.g3, self.alpha)
        rate = np.einsum("bij,bj->bi", dcm_from_quat(qt), bracket)  # C(q̃)⁻¹ = R(q̃)
        J = self.plant.J
        u = self.plant.control_signals(plant_input)["torque"]
        H = np.einsum("bij,bj->bi", J, wh) + self.plant.wheel_momentum(meas)
        inj = self.theta**2 * self.g2 * sig(qt[:, 1:], self.alpha1)
        wdot = np.einsum("bij,bj->bi", self.plant.J_inv, -cross(wh, H) + u) + inj
        return {"q_hat": quat_kinematics(qh, rate), "omega_hat": wdot}

    def normalize(self, states):
        states["q_hat"] = quat_normalize(states["q_hat"])
        return states
