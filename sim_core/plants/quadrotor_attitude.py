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
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.functions import matvec
from sim_core.math.lane_elementary import sin_cos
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


def per_member(v: np.ndarray, like: np.ndarray) -> np.ndarray:
    """A per-member array ``v`` (members first, then its own axes) shaped to broadcast against
    ``like``, which may have further axes after the member axis (recordings: ``(B, R, 3)``)."""
    extra = like.ndim - v.ndim
    return v if extra <= 0 else v.reshape(v.shape[:1] + (1,) * extra + v.shape[1:])


#: the values of :func:`euler_trig_into`: sin φ, cos φ, sin θ, cos θ, then the ratios of
#: :func:`euler_trig_ratios_into`
N_TRIG = 8


@kernel
def euler_trig_into(theta, trig):
    """One member's ``(sin φ, cos φ, sin θ, cos θ)`` and their ratios
    (:func:`euler_trig_ratios_into`) into ``trig`` (:data:`N_TRIG`), which W, W⁻¹ and Ẇ of the
    same Θ share (:func:`~sim_core.math.lane_elementary.sin_cos`, whose values the quadrotor
    loop's vectorised lanes give too)."""
    trig[0], trig[1] = sin_cos(theta[0])
    trig[2], trig[3] = sin_cos(theta[1])
    euler_trig_ratios_into(trig)


@kernel
def euler_trig_ratios(sp, cp, st, ct):
    """``(tan θ, sin φ / cos θ, cos φ / cos θ, 1 / cos² θ)`` from the sines and cosines of φ
    and θ: the divisions of W(Θ) (eq. 38) and of Ẇ that depend on Θ alone, done once for
    both, with the sines and cosines (ours, for speed: the same operations as dividing in
    place, so the same numbers)."""
    return st / ct, sp / ct, cp / ct, 1.0 / (ct * ct)


@kernel
def euler_trig_ratios_into(trig):
    """:func:`euler_trig_ratios` of ``trig[0:4]`` into ``trig[4:8]``."""
    trig[4], trig[5], trig[6], trig[7] = euler_trig_ratios(trig[0], trig[1], trig[2], trig[3])


# The matrices below are written once, as 9-tuples in row-major order of the values of
# euler_trig_into (sin φ, cos φ, sin θ, cos θ, tan θ, sin φ/cos θ, cos φ/cos θ, 1/cos² θ):
# the quadrotor loop multiplies them in registers, a member a lane (mat3vec_of), and the
# batched functions write them into arrays (set_mat3).


@kernel
def euler_rate_matrix_entries(sp, cp, tt, spc, cpc):
    """W(Θ) of eq. (38): ``[[1, sφ tθ, cφ tθ], [0, cφ, -sφ], [0, sφ/cθ, cφ/cθ]]``."""
    return 1.0, sp * tt, cp * tt, 0.0, cp, -sp, 0.0, spc, cpc


@kernel
def euler_rate_matrix_inverse_entries(sp, cp, st, ct):
    """W(Θ)⁻¹: ``[[1, 0, -sθ], [0, cφ, sφ cθ], [0, -sφ, cφ cθ]]`` (``ω = W⁻¹ Θ̇``)."""
    return 1.0, 0.0, -st, 0.0, cp, sp * ct, 0.0, -sp, cp * ct


@kernel
def euler_rate_matrix_dot_entries(sp, cp, ct, tt, sec2, dphi, dth):
    """Ẇ(Θ, Θ̇), the time derivative of W(Θ) along Θ̇ = (φ̇, θ̇, ψ̇) (ψ̇ does not enter)."""
    return (0.0, cp * tt * dphi + sp * sec2 * dth, -sp * tt * dphi + cp * sec2 * dth,
            0.0, -sp * dphi, -cp * dphi,
            0.0, (cp * dphi + sp * tt * dth) / ct, (-sp * dphi + cp * tt * dth) / ct)


@kernel
def mat3vec_of(M, v0, v1, v2):
    """``M v`` for a 3×3 ``M`` given as a row-major 9-tuple (the compiled loop's hottest
    product, written out)."""
    return (M[0] * v0 + M[1] * v1 + M[2] * v2, M[3] * v0 + M[4] * v1 + M[5] * v2,
            M[6] * v0 + M[7] * v1 + M[8] * v2)


@kernel
def set_mat3(M, out):
    """A row-major 9-tuple ``M`` into the 3×3 array ``out``."""
    out[0, 0], out[0, 1], out[0, 2] = M[0], M[1], M[2]
    out[1, 0], out[1, 1], out[1, 2] = M[3], M[4], M[5]
    out[2, 0], out[2, 1], out[2, 2] = M[6], M[7], M[8]


@kernel
def euler_rate_matrix_of(trig, W):
    """W(Θ) of eq. (38) into ``W`` (3×3) from :func:`euler_trig_into`'s values."""
    set_mat3(euler_rate_matrix_entries(trig[0], trig[1], trig[4], trig[5], trig[6]), W)


@kernel
def euler_rate_matrix_inverse_of(trig, W_inv):
    """W(Θ)⁻¹ into ``W_inv`` (3×3)."""
    set_mat3(euler_rate_matrix_inverse_entries(trig[0], trig[1], trig[2], trig[3]), W_inv)


@kernel
def euler_rate_matrix_dot_of(trig, theta_dot, Wd):
    """Ẇ(Θ, Θ̇) into ``Wd`` (3×3)."""
    set_mat3(euler_rate_matrix_dot_entries(trig[0], trig[1], trig[3], trig[4], trig[7], theta_dot[0], theta_dot[1]), Wd)


@kernel
def mat3vec_into(M, v, out):
    """One member's ``M v`` for a 3×3 array ``M`` into ``out`` (:func:`mat3vec_of`)."""
    out[0], out[1], out[2] = mat3vec_of((M[0, 0], M[0, 1], M[0, 2], M[1, 0], M[1, 1], M[1, 2], M[2, 0], M[2, 1],
                                      M[2, 2]), v[0], v[1], v[2])


@kernel
def gyroscopic_of(p, q, r, J1, J2, J3):
    """g(ω) of eqs. (37)/(40): ``((J2 - J3)/J1 q r, (J3 - J1)/J2 r p, (J1 - J2)/J3 p q)``."""
    return (J2 - J3) / J1 * q * r, (J3 - J1) / J2 * r * p, (J1 - J2) / J3 * p * q


@kernel
def gyroscopic_into(omega, Jd, out):
    """One member's g(ω) (:func:`gyroscopic_of`) into ``out``."""
    out[0], out[1], out[2] = gyroscopic_of(omega[0], omega[1], omega[2], Jd[0], Jd[1], Jd[2])


@kernel
def body_acceleration(g, torque, J, d):
    """One axis of eq. (37): ``ω̇_i = g_i(ω) + u_i / J_i + d_i``."""
    return g + torque / J + d


@kernel
def quadrotor_derivative_into(W, omega, torque, Jd, d, dtheta, domega):
    """One member's eqs. (37)-(38): ``Θ̇ = W ω`` and ``ω̇ = g(ω) + J⁻¹u + d`` (``torque``: the
    body torque u) into ``dtheta`` and ``domega``."""
    mat3vec_into(W, omega, dtheta)
    gyroscopic_into(omega, Jd, domega)
    for i in range(3):
        domega[i] = body_acceleration(domega[i], torque[i], Jd[i], d[i])


@part_gufunc("(n)->(n,n)")
def _euler_rate_matrix(theta, W):
    trig = np.empty(N_TRIG)
    euler_trig_into(theta, trig)
    euler_rate_matrix_of(trig, W)


@part_gufunc("(n)->(n,n)")
def _euler_rate_matrix_inverse(theta, W_inv):
    trig = np.empty(N_TRIG)
    euler_trig_into(theta, trig)
    euler_rate_matrix_inverse_of(trig, W_inv)


@part_gufunc("(n),(n)->(n,n)")
def _euler_rate_matrix_dot(theta, theta_dot, Wd):
    trig = np.empty(N_TRIG)
    euler_trig_into(theta, trig)
    euler_rate_matrix_dot_of(trig, theta_dot, Wd)


@part_gufunc("(n,n),(n)->(n)")
def mat3vec(M, v, out):
    """``M v`` over the last axes for 3×3 matrices (:func:`mat3vec_into`)."""
    mat3vec_into(M, v, out)


@part_gufunc("(n),(n)->(n)")
def _gyroscopic(omega, Jd, out):
    gyroscopic_into(omega, Jd, out)


@part_gufunc("(n,n),(n),(n),(n),(n)->(n),(n)")
def _quadrotor_derivative(W, omega, torque, Jd, d, dtheta, domega):
    quadrotor_derivative_into(W, omega, torque, Jd, d, dtheta, domega)


def euler_rate_matrix(theta: np.ndarray) -> np.ndarray:
    """W(Θ) of eq. (38), shape ``(..., 3, 3)``."""
    return _euler_rate_matrix(np.asarray(theta, dtype=float))


def euler_rate_matrix_inverse(theta: np.ndarray) -> np.ndarray:
    """W(Θ)⁻¹, shape ``(..., 3, 3)``."""
    return _euler_rate_matrix_inverse(np.asarray(theta, dtype=float))


def euler_rate_matrix_dot(theta: np.ndarray, theta_dot: np.ndarray) -> np.ndarray:
    """Ẇ(Θ, Θ̇), the time derivative of :func:`euler_rate_matrix` (for d/dt Θ̇ = Ẇω + Wω̇)."""
    return _euler_rate_matrix_dot(np.asarray(theta, dtype=float), np.asarray(theta_dot, dtype=float))


def measured_euler_rate(meas: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """``(W(Θ), Θ̇ = W(Θ)ω)`` of the measured Euler angles and rates, computed once per
    measurement dict (observer, law and torque mapping of one evaluation share it)."""
    cached = meas.get("_euler_rate_cache")
    # valid only for the very arrays it was made from (a sensor that adds noise replaces them)
    if cached is None or cached[0] is not meas["euler"] or cached[1] is not meas["omega"]:
        W = euler_rate_matrix(meas["euler"])
        cached = (meas["euler"], meas["omega"], W, mat3vec(W, meas["omega"]))
        meas["_euler_rate_cache"] = cached
    return cached[2], cached[3]


def gyroscopic(omega: np.ndarray, Jd: np.ndarray) -> np.ndarray:
    """g(ω) of eqs. (37)/(40): ``[(J2-J3)/J1 qr, (J3-J1)/J2 rp, (J1-J2)/J3 pq]`` (per-member
    ``Jd`` broadcasts over any axes of ``omega`` after the member axis)."""
    return _gyroscopic(omega, per_member(np.asarray(Jd, dtype=float), omega))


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
            self.w0 = mat3vec(euler_rate_matrix_inverse(self.theta0), np.deg2rad(rates))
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
        return matvec(self.M, u) if self.M is not None else u

    def derivative(self, t, s, u, d):
        dtheta, domega = _quadrotor_derivative(euler_rate_matrix(s["euler"]), s["omega"], self.body_torque(u),
                                               self.Jd, d)
        return {"euler": dtheta, "omega": domega}

    def truth(self, s):
        e = s["euler"]
        W = euler_rate_matrix(e)
        rate = mat3vec(W, s["omega"])
        return {
            "euler": e,
            "omega": s["omega"],
            "euler_rate": rate,
            "q": quat_from_euler321(e[..., ::-1]),
            "_euler_rate_cache": (e, s["omega"], W, rate),  # for measured_euler_rate
        }

    def input_signals(self, truth, u, d):
        """The lumped disturbance of seed-001 eq. (40), ``d = Θ̈ - g(ω) - J⁻¹u``: the
        kinematic coupling ``Ṙ ω + R ω̇`` plus the external ``d_ω``; what the
        disturbance observer estimates."""
        w, theta, x2 = truth["omega"], truth["euler"], truth["euler_rate"]
        model = gyroscopic(w, self.Jd) + self.body_torque(u) / per_member(self.Jd, w)  # g(ω) + J⁻¹u
        x2dot = mat3vec(euler_rate_matrix_dot(theta, x2), w) + mat3vec(euler_rate_matrix(theta), model + d)
        return {"lumped_disturbance": x2dot - model}

    def control_signals(self, u):
        if self.M is not None:
            return {"rotor_thrust": u, "torque": self.body_torque(u)}
        return {"torque": u}

    def default_allocation(self):
        return np.linalg.pinv(self.M) if self.M is not None else None
