"""Chaser-target relative 6-DOF motion in dual quaternions (seed-002 §3, eqs. 19-22).

The leader (target) flies a Keplerian orbit with its body frame locked to its Hill frame
(x radial, y along-track, z orbit normal; research §3.4 convention A). The follower's pose
relative to the leader is ``q̂_fl = q_fl + ε ½ q_fl ∘ p`` with ``p`` in the follower frame,
and its relative velocity motor ``ω̂_fl = ω + ε v`` with ``v = ṗ + ω × p``. Component form
of eq. (22) (research §3.2, checked there against an inertial two-body simulation)::

    C = R(q_fl)ᵀ,  w = C ω_l,  u = C v_l + w × p,  ω_f = ω + w,  v_f = v + u
    m v̇ = -m ω_f × v_f + m (ω × u + v × w) - m (C v̇_l + (C ω̇_l) × p) + f_g + f_d + f_u
    J ω̇ = -ω_f × J ω_f + J (ω × w - C ω̇_l) + τ_g + τ_d + τ_u
    q̇_fl = ½ q_fl ∘ [0, ω],   ṗ = v - ω × p

Gravity is point mass plus gravity gradient (§3.3)::

    r_f = C r_l + p,  f_g = -μ m r_f / |r_f|³,  τ_g = 3 μ / |r_f|⁵ r_f × (J r_f)

The leader's true anomaly ν is a state, ``ν̇ = sqrt(μ/p³)(1 + e cos ν)²``. The input is the
wrench ``[f, τ]`` in follower axes (6 channels); so is the disturbance.

One member's natural wrench and derivative are kernels (:func:`natural_wrench_into`,
:func:`relative_pose_derivative_into`), which the batched methods call through generalized
ufuncs and the compiled loop (:mod:`sim_core.loops.relative_pose`) calls directly.
"""

from __future__ import annotations

from typing import Literal, Sequence

import numpy as np
from pydantic import Field

from sim_core.math import quat_normalize
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.dual_quaternion import dq_from_pose
from sim_core.math.functions import cross3
from sim_core.math.quaternion import quat_kinematics_into
from sim_core.plants._base import Plant
from sim_core.registry import ComponentParams, register
from sim_core.stacking import stack
from sim_core.types import FiniteFloat, Inertia, PosFloat, Quaternion, Vector3

MU_EARTH = 3.986004e14


class LeaderOrbitParams(ComponentParams):
    kind: Literal["kepler"] = "kepler"
    semi_major_axis: PosFloat = Field(default=6.878e6, description="a, m")
    eccentricity: float = Field(default=0.0, ge=0.0, lt=1.0)
    true_anomaly_deg: FiniteFloat = Field(default=0.0, description="ν(0), degrees")
    mu: PosFloat = MU_EARTH


class RelativeInitial(ComponentParams):
    kind: Literal["initial"] = "initial"
    q: Quaternion = [1.0, 0, 0, 0]
    p: Vector3 = Field(default=[0.0, 0, 0], description="relative position in follower axes, m")
    omega: Vector3 = Field(default=[0.0, 0, 0], description="relative angular velocity ω_fl, rad/s")
    v: Vector3 = Field(default=[0.0, 0, 0], description="dual part of ω̂_fl, ṗ + ω × p, m/s")


class RelativePoseParams(ComponentParams):
    kind: Literal["relative_pose"] = "relative_pose"
    mass: PosFloat = Field(default=100.0, description="follower mass, kg")
    inertia: Inertia = Field(default=[[22, 0, 0], [0, 20, 0], [0, 0, 23]])
    leader: LeaderOrbitParams = Field(default_factory=LeaderOrbitParams)
    initial: RelativeInitial = Field(default_factory=RelativeInitial)


@kernel
def hill_leader_of(nu, a, e, mu):
    """The leader's orbit at true anomaly ν: ``(r, ṙ, r̈, ν̇, ν̈)`` (its state in its own Hill
    axes: r_l = [r, 0, 0], ω_l = [0, 0, ν̇], ω̇_l = [0, 0, ν̈], v_l = [ṙ, r ν̇, 0],
    v̇_l = [r̈, ṙ ν̇ + r ν̈, 0])."""
    slr = a * (1.0 - e**2)
    c = 1.0 + e * np.cos(nu)
    r = slr / c
    nud = np.sqrt(mu / slr**3) * c**2
    rd = np.sqrt(mu / slr) * e * np.sin(nu)
    nudd = -2.0 * rd * nud / r
    rdd = r * nud**2 - mu / r**2
    return r, rd, rdd, nud, nudd


@kernel
def _body(C, x0, x1, x2):
    """``C x`` for the 3×3 ``C`` (a tuple)."""
    return (C[0, 0] * x0 + C[0, 1] * x1 + C[0, 2] * x2, C[1, 0] * x0 + C[1, 1] * x1 + C[1, 2] * x2,
            C[2, 0] * x0 + C[2, 1] * x1 + C[2, 2] * x2)


@kernel
def natural_wrench_into(q, p, w, v, nu, a, e, mu, mass, J, F, T, C):
    """One member's wrench terms of eq. (22) other than control and disturbance, for a
    follower of ``mass`` and inertia ``J``, into ``F`` and ``T`` (``m v̇ = F + f``,
    ``J ω̇ = T + τ``); ``C``: 3×3 scratch, receives ``R(q)ᵀ``."""
    r, rd, rdd, nud, nudd = hill_leader_of(nu, a, e, mu)
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    d = q0 * q0 - (q1 * q1 + q2 * q2 + q3 * q3)
    # C = R(q)ᵀ with R = (q0² - qvᵀqv) I + 2 qv qvᵀ + 2 q0 S(qv)   (dcm_from_quat)
    C[0, 0], C[1, 1], C[2, 2] = d + 2.0 * q1 * q1, d + 2.0 * q2 * q2, d + 2.0 * q3 * q3
    C[1, 0], C[0, 1] = 2.0 * q1 * q2 - 2.0 * q0 * q3, 2.0 * q2 * q1 + 2.0 * q0 * q3
    C[2, 0], C[0, 2] = 2.0 * q1 * q3 + 2.0 * q0 * q2, 2.0 * q3 * q1 - 2.0 * q0 * q2
    C[2, 1], C[1, 2] = 2.0 * q2 * q3 - 2.0 * q0 * q1, 2.0 * q3 * q2 + 2.0 * q0 * q1
    ww0, ww1, ww2 = _body(C, 0.0, 0.0, nud)                               # w = C ω_l
    c0, c1, c2 = cross3(ww0, ww1, ww2, p[0], p[1], p[2])
    b0, b1, b2 = _body(C, rd, r * nud, 0.0)
    uu0, uu1, uu2 = b0 + c0, b1 + c1, b2 + c2                             # u = C v_l + w × p
    wf0, wf1, wf2 = w[0] + ww0, w[1] + ww1, w[2] + ww2
    vf0, vf1, vf2 = v[0] + uu0, v[1] + uu1, v[2] + uu2
    wd0, wd1, wd2 = _body(C, 0.0, 0.0, nudd)                              # C ω̇_l
    b0, b1, b2 = _body(C, r, 0.0, 0.0)
    rf0, rf1, rf2 = b0 + p[0], b1 + p[1], b2 + p[2]                       # r_f = C r_l + p
    rn = np.sqrt(rf0 * rf0 + rf1 * rf1 + rf2 * rf2)
    g = -mu * mass
    j0, j1, j2 = _body(J, rf0, rf1, rf2)
    t0, t1, t2 = cross3(rf0, rf1, rf2, j0, j1, j2)
    kg = 3.0 * mu / rn**5
    a0, a1, a2 = cross3(wf0, wf1, wf2, vf0, vf1, vf2)
    e0, e1, e2 = cross3(w[0], w[1], w[2], uu0, uu1, uu2)
    h0, h1, h2 = cross3(v[0], v[1], v[2], ww0, ww1, ww2)
    b0, b1, b2 = _body(C, rdd, rd * nud + r * nudd, 0.0)                  # C v̇_l
    c0, c1, c2 = cross3(wd0, wd1, wd2, p[0], p[1], p[2])
    F[0] = mass * (-a0 + e0 + h0 - (b0 + c0)) + g * rf0 / rn**3
    F[1] = mass * (-a1 + e1 + h1 - (b1 + c1)) + g * rf1 / rn**3
    F[2] = mass * (-a2 + e2 + h2 - (b2 + c2)) + g * rf2 / rn**3
    j0, j1, j2 = _body(J, wf0, wf1, wf2)
    a0, a1, a2 = cross3(wf0, wf1, wf2, j0, j1, j2)
    e0, e1, e2 = cross3(w[0], w[1], w[2], ww0, ww1, ww2)
    j0, j1, j2 = _body(J, e0 - wd0, e1 - wd1, e2 - wd2)
    T[0] = -a0 + j0 + kg * t0
    T[1] = -a1 + j1 + kg * t1
    T[2] = -a2 + j2 + kg * t2


@kernel
def relative_pose_derivative_into(q, p, w, v, nu, u, d, a, e, mu, m, J, J_inv, dq, dp, dw, dv, F, T, C):
    """One member's ẋ (eq. 22 and the leader's ν̇) under the wrench input ``u`` and
    disturbance ``d`` (force, then torque), into ``dq``, ``dp``, ``dw``, ``dv``; returns ν̇
    (``F``, ``T``: 3 values of scratch each, ``C``: 3×3)."""
    natural_wrench_into(q, p, w, v, nu, a, e, mu, m, J, F, T, C)
    quat_kinematics_into(q, w, dq)
    c0, c1, c2 = cross3(w[0], w[1], w[2], p[0], p[1], p[2])
    dp[0], dp[1], dp[2] = v[0] - c0, v[1] - c1, v[2] - c2
    t0, t1, t2 = T[0] + u[3] + d[3], T[1] + u[4] + d[4], T[2] + u[5] + d[5]
    dw[0], dw[1], dw[2] = _body(J_inv, t0, t1, t2)
    for i in range(3):
        dv[i] = (F[i] + u[i] + d[i]) / m
    return hill_leader_of(nu, a, e, mu)[3]


@part_gufunc("(),(),(),(),(k)->(k)")
def _hill_leader(nu, a, e, mu, like, out):
    out[0], out[1], out[2], out[3], out[4] = hill_leader_of(nu, a, e, mu)


_F5 = np.zeros(5)  # gives the leader's five values their core dimension


@part_gufunc("(n),(m),(m),(m),(),(),(),(),(),(m,m)->(m),(m)")
def _natural_wrench(q, p, w, v, nu, a, e, mu, mass, J, F, T):
    natural_wrench_into(q, p, w, v, nu, a, e, mu, mass, J, F, T, np.empty((3, 3)))


@part_gufunc("(n),(m),(m),(m),(o),(k),(k),(),(),(),(),(m,m),(m,m)->(n),(m),(m),(m),(o)")
def _relative_pose_derivative(q, p, w, v, nu, u, d, a, e, mu, m, J, J_inv, dq, dp, dw, dv, dnu):
    dnu[0] = relative_pose_derivative_into(q, p, w, v, nu[0], u, d, a, e, mu, m, J, J_inv, dq, dp, dw, dv,
                                           np.empty(3), np.empty(3), np.empty((3, 3)))


@register("plant")
class RelativePose(Plant):
    Params = RelativePoseParams
    family = "pose"
    input_shape = (6,)
    disturbance_shape = (6,)

    def __init__(self, params: Sequence[RelativePoseParams]):
        super().__init__(params)
        self.m = stack(params, "mass")[:, None]
        self.J = stack(params, "inertia")
        self.J_inv = np.linalg.inv(self.J)
        self.a = np.asarray([p.leader.semi_major_axis for p in params])
        self.e = np.asarray([p.leader.eccentricity for p in params])
        self.mu = np.asarray([p.leader.mu for p in params])[:, None]
        self.nu0 = np.deg2rad([p.leader.true_anomaly_deg for p in params])
        self.init = {k: np.asarray([getattr(p.initial, k) for p in params]) for k in ("q", "p", "omega", "v")}

    def state_shapes(self):
        return {"q": (4,), "p": (3,), "omega": (3,), "v": (3,), "nu": (1,)}

    def initial_state(self):
        s = {k: v.copy() for k, v in self.init.items()}
        s["nu"] = self.nu0[:, None].copy()
        return s

    def leader(self, nu: np.ndarray):
        """The leader's state in its own Hill axes at true anomaly ``nu`` (B,): r_l, ω_l, ω̇_l,
        v_l, v̇_l (each (B, 3)) and ν̇ (:func:`hill_leader_of`)."""
        r, rd, rdd, nud, nudd = np.moveaxis(_hill_leader(nu, self.a, self.e, self.mu[:, 0], _F5), -1, 0)
        z = np.zeros_like(r)
        return (np.stack([r, z, z], -1), np.stack([z, z, nud], -1), np.stack([z, z, nudd], -1),
                np.stack([rd, r * nud, z], -1), np.stack([rdd, rd * nud + r * nudd, z], -1), nud)

    def natural_wrench(self, s: dict, mass: np.ndarray, inertia: np.ndarray):
        """The wrench terms of eq. (22) other than control and disturbance, for a follower of
        ``mass`` (B, 1) and ``inertia`` (B, 3, 3): ``(F, T)`` such that ``m v̇ = F + f`` and
        ``J ω̇ = T + τ`` (:func:`natural_wrench_into`). The plant uses its true mass and
        inertia; the laws' nominal parts call the kernel with the nominal ones."""
        return _natural_wrench(s["q"], s["p"], s["omega"], s["v"], s["nu"][..., 0], self.a, self.e, self.mu[:, 0],
                               np.asarray(mass, dtype=float)[..., 0], inertia)

    def derivative(self, t, s, u_in, d):
        dq, dp, dw, dv, dnu = _relative_pose_derivative(
            s["q"], s["p"], s["omega"], s["v"], s["nu"], u_in, d, self.a, self.e, self.mu[:, 0], self.m[:, 0],
            self.J, self.J_inv)
        return {"q": dq, "p": dp, "omega": dw, "v": dv, "nu": dnu}

    def normalize(self, s):
        s["q"] = quat_normalize(s["q"])
        return s

    def truth(self, s):
        out = dict(s)
        out["dual_quaternion"] = dq_from_pose(s["q"], s["p"])
        out["dual_part"] = out["dual_quaternion"][..., 4:]
        return out

    def control_signals(self, u):
        return {"force": u[..., :3], "torque": u[..., 3:]}

    def derived_signals(self, sig, ref):
        """Position and dual-part errors against the reference pose (members first, then any
        time axis)."""
        lead = sig["p"].ndim - 1
        r_p = ref["p"].reshape(ref["p"].shape[:1] + (1,) * (lead - 1) + ref["p"].shape[1:])
        r_d = dq_from_pose(ref["q"], ref["p"])[:, 4:]
        r_d = r_d.reshape(r_d.shape[:1] + (1,) * (lead - 1) + r_d.shape[1:])
        return {"position_error": sig["p"] - r_p, "dual_part_error": sig["dual_part"] - r_d}
