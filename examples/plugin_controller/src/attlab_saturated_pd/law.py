"""Saturated quaternion PD for a rigid spacecraft.

    u = -sat_umax(k_p q_e,v + k_d (ω - ω_r)),   q_e = q_r* ⊗ q (canonical, q_e0 >= 0)

with ``sat`` clipping each axis to ``[-u_max, u_max]`` (N·m). Inputs (``meas``): ``q``
(``(B, 4)``, scalar-first, body to inertial) and ``omega`` (``(B, 3)``, rad/s, body axes; the
observer's estimate when one is active); reference ``ref["q"]``, ``ref["omega"]``. Output: the
body torque command ``(B, 3)`` in N·m. No internal states.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math import quat_error
from sim_core.registry import ComponentParams
from sim_core.types import NonNegFloat, PosFloat


class SaturatedPDParams(ComponentParams):
    kind: Literal["saturated_pd"] = "saturated_pd"
    kp: NonNegFloat = Field(default=1.0, description="attitude gain, N·m")
    kd: NonNegFloat = Field(default=5.0, description="rate gain, N·m·s/rad")
    u_max: PosFloat = Field(default=0.1, description="torque limit per axis, N·m")


class SaturatedPD(Controller):
    """Registered as a controller through its entry point (the base class names the role)."""

    Params = SaturatedPDParams
    plants = frozenset({"rigid_spacecraft"})
    description = "saturated quaternion PD, u = -sat(kp q_e,v + kd (ω - ω_r))"

    def command(self, t, meas, ref, states):
        q_e = quat_error(meas["q"], ref["q"])
        u = self.g("kp") * q_e[:, 1:] + self.g("kd") * (meas["omega"] - ref["omega"])
        lim = self.g("u_max")
        return -np.clip(u, -lim, lim)
