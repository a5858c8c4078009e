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
"""

from __future__ import annotations

from typing import Literal, Sequence

import numpy as np
from pydantic import Field

from sim_core.math import cross, dcm_from_quat, quat_kinematics, quat_normalize
from sim_core.math.dual_quaternion import dq_from_pose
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


def _hill_leader(nu, a, e, mu):
    """Leader state in its own Hill axes: r_l, ω_l, ω̇_l, v_l, v̇_l (each (B, 3)) and ν̇."""
    slr = a * (1.0 - e**2)
    r = slr / (1.0 + e * np.cos(nu))
    nud = np.sqrt(mu / slr**3) * (1.0 + e * np.cos(nu)) ** 2
    rd = np.sqrt(mu / slr) * e * np.sin(nu)
    nudd = -2.0 * rd * nud / r
    rdd = r * nud**2 - mu / r**2
    z = np.zeros_like(r)
    r_l = np.stack([r, z, z], -1)
    w_l = np.stack([z, z, nud], -1)
    wd_l = np.stack([z, z, nudd], -1)
    v_l = np.stack([rd, r * nud, z], -1)
    vd_l = np.stack([rdd, rd * nud + r * nudd, z], -1)
    return r_l, w_l, wd_l, v_l, vd_l, nud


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
        return _hill_leader(nu, self.a, self.e, self.mu[:, 0])

    def natural_wrench(self, s: dict, mass: np.ndarray, inertia: np.ndarray):
        """The wrench terms of eq. (22) other than control and disturbance, for a follower of
        ``mass`` (B, 1) and ``inertia`` (B, 3, 3): ``(F, T)`` such that
        ``m v̇ = F + f`` and ``J ω̇ = T + τ``. The plant uses its true mass and inertia; the
        DFF law's nominal part Ξ̂_0 (31) calls it with the nominal ones."""
        q, p, w, v = s["q"], s["p"], s["omega"], s["v"]
        r_l, w_l, wd_l, v_l, vd_l, _ = self.leader(s["nu"][:, 0])
        C = np.swapaxes(dcm_from_quat(q), -1, -2)
        mv = lambda M, x: np.einsum("bij,bj->bi", M, x)  # noqa: E731
        ww = mv(C, w_l)
        uu = mv(C, v_l) + cross(ww, p)
        wf = w + ww
        vf = v + uu
        wd_c = mv(C, wd_l)
        r_f = mv(C, r_l) + p
        rn = np.linalg.norm(r_f, axis=-1, keepdims=True)
        f_g = -self.mu * mass * r_f / rn**3
        tau_g = 3.0 * self.mu / rn**5 * cross(r_f, mv(inertia, r_f))
        F = mass * (-cross(wf, vf) + cross(w, uu) + cross(v, ww) - (mv(C, vd_l) + cross(wd_c, p))) + f_g
        T = -cross(wf, mv(inertia, wf)) + mv(inertia, cross(w, ww) - wd_c) + tau_g
        return F, T

    def derivative(self, t, s, u_in, d):
        q, p, w, v = s["q"], s["p"], s["omega"], s["v"]
        F, T = self.natural_wrench(s, self.m, self.J)
        _, _, _, _, _, nud = self.leader(s["nu"][:, 0])
        return {
            "q": quat_kinematics(q, w),
            "p": v - cross(w, p),
            "omega": np.einsum("bij,bj->bi", self.J_inv, T + u_in[:, 3:] + d[:, 3:]),
            "v": (F + u_in[:, :3] + d[:, :3]) / self.m,
            "nu": nud[:, None],
        }

    def normalize(self, s):
        s["q"] = quat_normalize(s["q"])
        return s

    def truth(self, s):
        out = dict(s)
        out["dual_quaternion"] = dq_from_pose(s["q"], s["p"])
        out["dual_part"] = out["dual_quaternion"][:, 4:]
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
