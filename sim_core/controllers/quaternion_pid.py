"""Quaternion PID (ours; the form and gains of seed-004's PID baseline are not in the paper)::

    v = -(K_p q_e,v + K_i ∫ q_e,v dt + K_d (ω - ω_r))

mapped to the actuators by the scenario's allocation (Dᵀ or D⁺ for thrusters)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.quaternion import quat_error_into
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


@kernel
def quaternion_pid_into(q, w, q_ref, w_ref, z, kp, ki, kd, out, dz, q_e):
    """One member's ``v = -(k_p q_e,v + k_i z + k_d (ω - ω_r))`` into ``out`` and its
    integrator's rate ``ż = q_e,v`` into ``dz`` (``q_e``: 4 values of scratch)."""
    quat_error_into(q, q_ref, q_e)
    for i in range(3):
        out[i] = -(kp * q_e[i + 1] + ki * z[i] + kd * (w[i] - w_ref[i]))
        dz[i] = q_e[i + 1]


@part_gufunc("(n),(m),(n),(m),(m),(),(),()->(m),(m)")
def _quaternion_pid(q, w, q_ref, w_ref, z, kp, ki, kd, out, dz):
    quaternion_pid_into(q, w, q_ref, w_ref, z, kp, ki, kd, out, dz, np.empty(4))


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

    def _evaluate(self, meas, ref, states):
        g = self.gains
        return _quaternion_pid(meas["q"], meas["omega"], ref["q"], ref["omega"], states["z"], g["kp"], g["ki"], g["kd"])

    def command(self, t, meas, ref, states):
        return self._evaluate(meas, ref, states)[0]

    def derivative(self, t, meas, ref, states, applied):
        return {"z": self._evaluate(meas, ref, states)[1]}
