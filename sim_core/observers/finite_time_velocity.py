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

from sim_core.math import quat_error, quat_normalize
from sim_core.math.compiled import gufunc, kernel
from sim_core.math.functions import sig_scalar
from sim_core.math.quaternion import quat_error_into, quat_kinematics_into, quat_rotate_into
from sim_core.plants.rigid_spacecraft import rigid_body_derivative_into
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
    return quat_error(q, q_hat)


@kernel
def injection_into(q_tilde, theta, gamma2, alpha1, out):
    """``θ²γ2 sig^α1(q̃v)`` (the injection of eq. 20) into ``out``."""
    c = theta**2 * gamma2
    for i in range(3):
        out[i] = c * sig_scalar(q_tilde[i + 1], alpha1)


@kernel
def correction_into(q_tilde, theta, gamma1, gamma3, alpha, out):
    """``θγ1 P⁻¹ sig^α(q̃v) + 2γ3 q̃v/(q̃0(1 - q̃vᵀq̃v))``, the bracket of (19) less ω̂, into
    ``out``. ``P = ½(q̃0 I + S(v))`` is inverted in closed form:
    ``(q̃0 I + S(v))⁻¹ = (q̃0² I - q̃0 S(v) + v vᵀ) / (q̃0 (q̃0² + vᵀv))``."""
    q0, v0, v1, v2 = q_tilde[0], q_tilde[1], q_tilde[2], q_tilde[3]
    c = theta * gamma1
    b0, b1, b2 = c * sig_scalar(v0, alpha), c * sig_scalar(v1, alpha), c * sig_scalar(v2, alpha)
    vv = v0 * v0 + v1 * v1 + v2 * v2
    vb = v0 * b0 + v1 * b1 + v2 * b2
    den1 = 0.5 * q0 * (q0 * q0 + vv)  # P⁻¹ = 2 (q̃0 I + S(v))⁻¹
    t2 = 2.0 * gamma3 / (q0 * (1.0 - vv))
    out[0] = (q0 * q0 * b0 - q0 * (v1 * b2 - v2 * b1) + v0 * vb) / den1 + t2 * v0
    out[1] = (q0 * q0 * b1 - q0 * (v2 * b0 - v0 * b2) + v1 * vb) / den1 + t2 * v1
    out[2] = (q0 * q0 * b2 - q0 * (v0 * b1 - v1 * b0) + v2 * vb) / den1 + t2 * v2


@kernel
def observer_derivative_into(q_hat, w_hat, q, torque, h_wheels, J, J_inv, gains, dq_hat, dw_hat, q_tilde, v3):
    """One member's eqs. (19)-(20) into ``dq_hat``, ``dw_hat``; ``gains`` = (γ1, γ2, γ3, θ, α);
    ``q_tilde`` (4) and ``v3`` (3) are scratch. (20) is the body equation on ω̂ with the
    delivered torque, plus the injection."""
    g1, g2, g3, theta, alpha = gains[0], gains[1], gains[2], gains[3], gains[4]
    quat_error_into(q, q_hat, q_tilde)
    rigid_body_derivative_into(q_hat, w_hat, torque, h_wheels, J, J_inv, dq_hat, dw_hat)
    injection_into(q_tilde, theta, g2, 2.0 * alpha - 1.0, v3)
    for i in range(3):
        dw_hat[i] += v3[i]
    correction_into(q_tilde, theta, g1, g3, alpha, v3)
    for i in range(3):
        v3[i] += w_hat[i]
    rate = dq_hat[0:3]  # C(q̃)⁻¹ [ω̂ + correction] = R(q̃) [...], then q̂̇ = ½ q̂ ⊗ [0, rate]
    quat_rotate_into(q_tilde, v3, rate)
    for i in range(3):
        v3[i] = rate[i]
    quat_kinematics_into(q_hat, v3, dq_hat)


@gufunc("(n),(m),(n),(m),(m),(m,m),(m,m),(k)->(n),(m)")
def observer_derivative(q_hat, w_hat, q, torque, h_wheels, J, J_inv, gains, dq_hat, dw_hat):
    observer_derivative_into(q_hat, w_hat, q, torque, h_wheels, J, J_inv, gains, dq_hat, dw_hat,
                             np.empty(4), np.empty(3))


@gufunc("(n),(m),(),(),()->(m)")
def _injection(q_tilde, like, theta, gamma2, alpha1, out):
    injection_into(q_tilde, theta, gamma2, alpha1, out)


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
        #: ``(B, 5)``: γ1, γ2, γ3, θ, α per member, in :func:`observer_derivative_into`'s order
        self.kernel_gains = np.concatenate([self.g1, self.g2, self.g3, self.theta, self.alpha], axis=1)

    def state_shapes(self):
        return {"q_hat": (4,), "omega_hat": (3,)}

    def initial_state(self, meas):
        return {"q_hat": np.asarray(meas["q"], dtype=float).copy(), "omega_hat": self.w0.copy()}

    def _qt(self, states, meas):
        return error_quaternion(states["q_hat"], meas["q"])

    def estimate(self, states, meas):
        qt = self._qt(states, meas)
        per_member = qt.shape[:1] + (1,) * (qt.ndim - 2)  # the (B, 1) gains against q̃'s loop axes
        return {
            "omega": states["omega_hat"],
            "accel_injection": _injection(qt, qt[..., 1:], self.theta.reshape(per_member),
                                          self.g2.reshape(per_member), self.alpha1.reshape(per_member)),
            "q_tilde": qt,
        }

    def derivative(self, t, states, meas, plant_input):
        u = self.plant.control_signals(plant_input)["torque"]
        h_w = np.broadcast_to(self.plant.wheel_momentum(meas), u.shape)
        dq, dw = observer_derivative(states["q_hat"], states["omega_hat"], meas["q"], u, h_w,
                                     self.plant.J, self.plant.J_inv, self.kernel_gains)
        return {"q_hat": dq, "omega_hat": dw}

    def normalize(self, states):
        states["q_hat"] = quat_normalize(states["q_hat"])
        return states
