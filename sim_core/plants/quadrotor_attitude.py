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


class QuadrotorAttitudeParams(ComponentParams):
    kind: Literal["quadrotor_attitude"] = "quadrotor_attitude"
    inertia: list[PosFloat] = Field(default=[0.0119, 0.0131, 0.0232], description="diag(J1, J2, J3), kg·m²")
    rotors: Optional[RotorsParams] = None
    initial: QuadrotorInitial = QuadrotorInitial()


def euler_rate_matrix(theta: np.ndarray) -> np.ndarray:
    """W(Θ) of eq. (38), shape ``(..., 3, 3)``."""
    phi, th = theta[..., 0], theta[..., 1]
    sp, cp, tt, ct = np.sin(phi), np.cos(phi), np.tan(th), np.cos(th)
    one, zero = np.ones_like(phi), np.zeros_like(phi)
    return np.stack(
        [
            np.stack([one, sp * tt, cp * tt], -1),
            np.stack([zero, cp, -sp], -1),
            np.stack([zero, sp / ct, cp / ct], -1),
        ],
        -2,
    )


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
        J1, J2, J3 = self.Jd[:, 0], self.Jd[:, 1], self.Jd[:, 2]
        gyro = np.stack(
            [(J2 - J3) / J1 * w[:, 1] * w[:, 2], (J3 - J1) / J2 * w[:, 2] * w[:, 0], (J1 - J2) / J3 * w[:, 0] * w[:, 1]],
            -1,
        )
        wdot = gyro + self.body_torque(u) / self.Jd + d
        return {"euler": np.einsum("bij,bj->bi", euler_rate_matrix(s["euler"]), w), "omega": wdot}

    def truth(self, s):
        e = s["euler"]
        return {
            "euler": e,
            "omega": s["omega"],
            "euler_rate": np.einsum("bij,bj->bi", euler_rate_matrix(e), s["omega"]),
            "q": quat_from_euler321(e[:, ::-1]),
        }

    def control_signals(self, u):
        if self.M is not None:
            return {"rotor_thrust": u, "torque": self.body_torque(u)}
        return {"torque": u}

    def default_allocation(self):
        return np.linalg.pinv(self.M) if self.M is not None else None
