"""Quadrotor attitude: body-rate dynamics with diagonal inertia and Euler kinematics
(seed-001 §4, eqs. 37-39, Table 1).

::

    ṗ = (J2 - J3)/J1 q r + u_p/J1 + d_p          (and cyclic)        (37)
    Θ̇ = W(Θ) ω,  W = [[1, sφ tθ, cφ tθ], [0, cφ, -sφ], [0, sφ/cθ, cφ/cθ]]   (38)

Θ = [φ, θ, ψ] (roll, pitch, yaw). As in eq. (37) the disturbance ``d`` is an angular
acceleration (rad/s²), not a torque. With ``rotors`` set, the input is the four rotor
thrusts of the plus-configuration mixer (seed-001 eq. 41, signs as in research §4.5)::

    u_p = l (F2 - F4),  u_q = l (F3 - F1),  u_r = c_d (F1 - F2 + F3 - F4)
"""

from __future__ import annotations

from typing import Literal, Optional, Sequence

import numpy as np
from pydantic import Field

from sim_core.math import quat_from_euler321
from sim_core.math.functions import broadcast_shape
from sim_core.plants._base import Plant
from sim_core.registry import ComponentParams, register
from sim_core.stacking import stack
from sim_core.types import PosFloat, Vector3


class RotorsParams(ComponentParams):
    kind: Literal["plus"] = "plus"
    arm_length: PosFloat = Field(default=0.225, description="l, m")
    drag_ratio: PosFloat = Field(default=0.05, description="c_d, yaw torque per unit thrust, m")


class QuadrotorInitial(ComponentParams):
    kind: Literal["initial"] = "initial"
    euler_deg: Vector3 = Field(default=[0.0, 0, 0], description="Θ(0) = [roll, pitch, yaw], degrees")
    omega_deg: Vector3 = Field(default=[0.0, 0, 0], description="body rate ω(0), deg/s")
    euler_rate_deg: Optional[Vector3] = Field(
        default=None, description="Θ̇(0), deg/s; when given it sets ω(0) = W(Θ0)⁻¹ Θ̇(0) instead of omega_deg")


class QuadrotorAttitudeParams(ComponentParams):
    kind: Literal["quadrotor_attitude"] = "quadrotor_attitude"
    inertia: list[PosFloat] = Field(default=[0.0119, 0.0131, 0.0232], description="diag(J1, J2, J3), kg·m²")
    rotors: Optional[RotorsParams] = None
    initial: QuadrotorInitial = Field(default_factory=QuadrotorInitial)


def euler_rate_matrix(theta: np.ndarray) -> np.ndarray:
    """W(Θ) of eq. (38), shape ``(..., 3, 3)``."""
    phi, th = theta[..., 0], theta[..., 1]
    sp, cp, ct = np.sin(phi), np.cos(phi), np.cos(th)
    tt = np.sin(th) / ct
    W = np.zeros(theta.shape[:-1] + (3, 3))
    W[..., 0, 0] = 1.0
    W[..., 0, 1], W[..., 0, 2] = sp * tt, cp * tt
    W[..., 1, 1], W[..., 1, 2] = cp, -sp
    W[..., 2, 1], W[..., 2, 2] = sp / ct, cp / ct
    return W


def euler_rate_matrix_dot(theta: np.ndarray, theta_dot: np.ndarray) -> np.ndarray:
    """Ẇ(Θ, Θ̇), the time derivative of :func:`euler_rate_matrix` (for d/dt Θ̇ = Ẇω + Wω̇)."""
    phi, th = theta[..., 0], theta[..., 1]
    dphi, dth = theta_dot[..., 0], theta_dot[..., 1]
    sp, cp, ct = np.sin(phi), np.cos(phi), np.cos(th)
    tt = np.sin(th) / ct
    sec2 = 1.0 / ct**2
    Wd = np.zeros(theta.shape[:-1] + (3, 3))
    Wd[..., 0, 1] = cp * tt * dphi + sp * sec2 * dth
    Wd[..., 0, 2] = -sp * tt * dphi + cp * sec2 * dth
    Wd[..., 1, 1], Wd[..., 1, 2] = -sp * dphi, -cp * dphi
    Wd[..., 2, 1] = (cp * dphi + sp * tt * dth) / ct
    Wd[..., 2, 2] = (-sp * dphi + cp * tt * dth) / ct
    return Wd


def measured_euler_rate(meas: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """``(W(Θ), Θ̇ = W(Θ)ω)`` of the measured Euler angles and rates, computed once per
    measurement dict (observer, law and torque mapping of one evaluation share it)."""
    cached = meas.get("_euler_rate_cache")
    # valid only for the very arrays it was made from (a sensor that adds noise replaces them)
    if cached is None or cached[0] is not meas["euler"] or cached[1] is not meas["omega"]:
        W = euler_rate_matrix(meas["euler"])
        cached = (meas["euler"], meas["omega"], W, np.einsum("bij,bj->bi", W, meas["omega"]))
        meas["_euler_rate_cache"] = cached
    return cached[2], cached[3]


def gyroscopic(omega: np.ndarray, Jd: np.ndarray) -> np.ndarray:
    """g(ω) of eqs. (37)/(40): ``[(J2-J3)/J1 qr, (J3-J1)/J2 rp, (J1-J2)/J3 pq]``."""
    J1, J2, J3 = Jd[..., 0], Jd[..., 1], Jd[..., 2]
    p, q, r = omega[..., 0], omega[..., 1], omega[..., 2]
    out = np.empty(broadcast_shape(omega.shape, Jd.shape))
    out[..., 0] = (J2 - J3) / J1 * q * r
    out[..., 1] = (J3 - J1) / J2 * r * p
    out[..., 2] = (J1 - J2) / J3 * p * q
    return out


@register("plant")
class QuadrotorAttitude(Plant):
    Params = QuadrotorAttitudeParams
    family = "euler"

    def __init__(self, params: Sequence[QuadrotorAttitudeParams]):
        super().__init__(params)
        self.Jd = stack(params, "inertia")  # (B, 3)
        if len(params[0].inertia) != 3:
            raise ValueError("inertia: expected 3 diagonal values")
        self.theta0 = np.deg2rad([p.initial.euler_deg for p in params])
        self.w0 = np.deg2rad([p.initial.omega_deg for p in params])
        rates = [p.initial.euler_rate_deg for p in params]
        if any(r is not None for r in rates):
            if any(r is None for r in rates):
                raise ValueError("initial.euler_rate_deg: give it for every member or none")
            W0 = euler_rate_matrix(self.theta0)
            self.w0 = np.linalg.solve(W0, np.deg2rad(rates)[..., None])[..., 0]
        rp = params[0].rotors
        if rp is not None:
            l, c = rp.arm_length, rp.drag_ratio
            self.M = np.array([[0, l, 0, -l], [-l, 0, l, 0], [c, -c, c, -c]], dtype=float)
            self.input_shape = (4,)
        else:
            self.M = None
            self.input_shape = (3,)

    def state_shapes(self):
        return {"euler": (3,), "omega": (3,)}

    def initial_state(self):
        return {"euler": self.theta0.copy(), "omega": self.w0.copy()}

    def body_torque(self, u):
        return u @ self.M.T if self.M is not None else u

    def derivative(self, t, s, u, d):
        w = s["omega"]
        wdot = gyroscopic(w, self.Jd) + self.body_torque(u) / self.Jd + d
        return {"euler": np.einsum("bij,bj->bi", euler_rate_matrix(s["euler"]), w), "omega": wdot}

    def truth(self, s):
        e = s["euler"]
        W = euler_rate_matrix(e)
        rate = np.einsum("bij,bj->bi", W, s["omega"])
        return {
            "euler": e,
            "omega": s["omega"],
            "euler_rate": rate,
            "q": quat_from_euler321(e[:, ::-1]),
            "_euler_rate_cache": (e, s["omega"], W, rate),  # for measured_euler_rate
        }

    def input_signals(self, truth, u, d):
        """The lumped disturbance of seed-001 eq. (40), ``d = Θ̈ - g(ω) - J⁻¹u``: the
        kinematic coupling ``Ṙ ω + R ω̇`` plus the external ``d_ω``; what the
        disturbance observer estimates."""
        w, theta, x2 = truth["omega"], truth["euler"], truth["euler_rate"]
        model = gyroscopic(w, self.Jd) + self.body_torque(u) / self.Jd  # g(ω) + J⁻¹u
        x2dot = (np.einsum("bij,bj->bi", euler_rate_matrix_dot(theta, x2), w)
                 + np.einsum("bij,bj->bi", euler_rate_matrix(theta), model + d))
        return {"lumped_disturbance": x2dot - model}

    def control_signals(self, u):
        if self.M is not None:
            return {"rotor_thrust": u, "torque": self.body_torque(u)}
        return {"torque": u}

    def default_allocation(self):
        return np.linalg.pinv(self.M) if self.M is not None else None
