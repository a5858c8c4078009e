"""Quadrotor attitude PD on Euler angles (ours; seed-001 implements no baseline)::

    u = J (-k_p (Θ - Θ_r) - k_d ω)

with J = diag(J1, J2, J3) so that the gains are in 1/s² and 1/s whatever the vehicle."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


class QuadrotorPDParams(ComponentParams):
    kind: Literal["quadrotor_pd"] = "quadrotor_pd"
    kp: NonNegFloat = Field(default=36.0, description="1/s²")
    kd: NonNegFloat = Field(default=12.0, description="1/s")


@register("controller")
class QuadrotorPD(Controller):
    Params = QuadrotorPDParams
    plants = frozenset({"quadrotor_attitude"})
    description = "Euler-angle PD (ours), u = J(-kp (Θ - Θ_r) - kd ω)"

    def command(self, t, meas, ref, states):
        e = meas["euler"] - ref["euler"]
        return self.plant.Jd * (-self.g("kp") * e - self.g("kd") * meas["omega"])
