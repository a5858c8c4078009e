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
from sim_core.math import quat_error, quat_to_rotvec
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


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

    def command(self, t, meas, ref, states):
        theta_n = quat_to_rotvec(quat_error(meas["q"], ref["q"]))
        f = -self.g("kp_position") * (meas["p"] - ref["p"]) - self.g("kd_position") * meas["v"]
        tau = -self.g("kp_attitude") * theta_n - self.g("kd_attitude") * meas["omega"]
        return np.concatenate([f, tau], -1)
