"""Quaternion PID (ours; the form and gains of seed-004's PID baseline are not in the paper)::

    v = -(K_p q_e,v + K_i ∫ q_e,v dt + K_d (ω - ω_r))

mapped to the actuators by the scenario's allocation (Dᵀ or D⁺ for thrusters)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math import quat_error
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


class QuaternionPIDParams(ComponentParams):
    kind: Literal["quaternion_pid"] = "quaternion_pid"
    kp: NonNegFloat = Field(default=1.0, description="N·m")
    ki: NonNegFloat = Field(default=0.05, description="N·m/s")
    kd: NonNegFloat = Field(default=5.0, description="N·m·s/rad")


@register("controller")
class QuaternionPID(Controller):
    Params = QuaternionPIDParams
    plants = frozenset({"rigid_spacecraft"})
    description = "quaternion PID (ours), v = -(kp q_v + ki ∫q_v + kd ω)"

    def state_shapes(self):
        return {"z": (3,)}

    def initial_state(self, meas):
        return {"z": np.zeros((len(self.gains["kp"]), 3))}

    def command(self, t, meas, ref, states):
        qv = quat_error(meas["q"], ref["q"])[:, 1:]
        return -(self.g("kp") * qv + self.g("ki") * states["z"] + self.g("kd") * (meas["omega"] - ref["omega"]))

    def derivative(self, t, meas, ref, states, applied):
        return {"z": quat_error(meas["q"], ref["q"])[:, 1:]}
