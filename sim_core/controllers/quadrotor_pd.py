"""Quadrotor attitude PD on Euler angles (ours; seed-001 implements no baseline)::

    u = J (-k_p (Θ - Θ_r) - k_d ω)

with J = diag(J1, J2, J3) so that the gains are in 1/s² and 1/s whatever the vehicle."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


@kernel
def quadrotor_pd_into(euler, omega, euler_ref, Jd, kp, kd, out):
    """One member's ``u = J (-k_p (Θ - Θ_r) - k_d ω)`` into ``out``."""
    for i in range(3):
        out[i] = Jd[i] * (-kp * (euler[i] - euler_ref[i]) - kd * omega[i])


@part_gufunc("(n),(n),(n),(n),(),()->(n)")
def quadrotor_pd(euler, omega, euler_ref, Jd, kp, kd, out):
    quadrotor_pd_into(euler, omega, euler_ref, Jd, kp, kd, out)


class QuadrotorPDParams(ComponentParams):
    kind: Literal["quadrotor_pd"] = "quadrotor_pd"
    kp: NonNegFloat = Field(default=36.0, description="1/s²")
    kd: NonNegFloat = Field(default=12.0, description="1/s")


@register("controller")
class QuadrotorPD(Controller):
    Params = QuadrotorPDParams
    plants = frozenset({"quadrotor_attitude"})
    description = "Euler-angle PD (ours), u = J(-kp (Θ - Θ_r) - kd ω)"

    #: the gains in the order the compiled closed loop passes them to the kernel
    kernel_gains = ("kp", "kd")

    def command(self, t, meas, ref, states):
        return quadrotor_pd(meas["euler"], meas["omega"], ref["euler"], self.plant.Jd, self.g("kp", 0), self.g("kd", 0))
