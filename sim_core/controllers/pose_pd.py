"""Dual-quaternion PD for the relative-pose plant (a stand-in baseline, not seed-002's DFF)::

    F̂_u = -k̂_p ⊙ swap(2 ln q̂_e) - k̂_d ⊙ swap(ω̂_fl)  →  f = -k_pp (p - p_r) - k_dp v,
                                                        τ = -k_pq θn - k_dq ω

with ``q̂_e`` the pose error (attitude from ``q_r* ⊗ q``, position ``p - p_r``); the swap
puts the translational parts in the wrench's real (force) slot (seed-002 §2.3)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.quaternion import quat_error_into, quat_to_rotvec_into
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


@kernel
def pose_pd_into(q, p, w, v, q_ref, p_ref, kpp, kdp, kpq, kdq, out, qe, th):
    """One member's wrench ``[f, τ]`` into ``out`` (``qe`` (4), ``th`` (3): scratch)."""
    quat_error_into(q, q_ref, qe)
    quat_to_rotvec_into(qe, th)
    for i in range(3):
        out[i] = -kpp * (p[i] - p_ref[i]) - kdp * v[i]
        out[3 + i] = -kpq * th[i] - kdq * w[i]


@part_gufunc("(n),(m),(m),(m),(n),(m),(),(),(),(),(l)->(l)")
def _pose_pd(q, p, w, v, q_ref, p_ref, kpp, kdp, kpq, kdq, like, out):
    pose_pd_into(q, p, w, v, q_ref, p_ref, kpp, kdp, kpq, kdq, out, np.empty(4), np.empty(3))


_W6 = np.zeros(6)  # gives the wrench its core dimension


class PosePDParams(ComponentParams):
    kind: Literal["pose_pd"] = "pose_pd"
    kp_position: NonNegFloat = Field(default=2.0, description="N/m")
    kd_position: NonNegFloat = Field(default=40.0, description="N·s/m")
    kp_attitude: NonNegFloat = Field(default=0.5, description="N·m/rad")
    kd_attitude: NonNegFloat = Field(default=5.0, description="N·m·s/rad")


@register("controller")
class PosePD(Controller):
    Params = PosePDParams
    plants = frozenset({"relative_pose"})
    description = "dual-quaternion PD on position and attitude (stand-in baseline)"

    @classmethod
    def command_shape_for(cls, plant) -> tuple[int, ...]:
        return (6,)

    #: the gains in the order the compiled loop passes them to the kernel
    kernel_gains = ("kp_position", "kd_position", "kp_attitude", "kd_attitude")

    def command(self, t, meas, ref, states):
        g = self.gains
        return _pose_pd(meas["q"], meas["p"], meas["omega"], meas["v"], ref["q"], ref["p"], g["kp_position"],
                        g["kd_position"], g["kp_attitude"], g["kd_attitude"], _W6)
