"""Classic (asymptotic, unconstrained) backstepping on the quadrotor's Euler angles: ours,
a baseline for seed-001, which implements none::

    e1 = Θ - Θ_r,   α = -k1 e1             (virtual Euler rate)
    e2 = Θ̇ - α
    Θ̈ = -k1 Θ̇ - e1 - k2 e2                (V = ½‖e1‖² + ½‖e2‖², V̇ = -k1‖e1‖² - k2‖e2‖²)

mapped to torque with the kinematics inverted exactly, or through the active disturbance
observer's d̂ when there is one (:mod:`._euler_torque`). No constraint handling: it shows
what the barrier transform of the paper buys.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.controllers._euler_torque import euler_torque
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.plants.quadrotor_attitude import measured_euler_rate
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat


@kernel
def quadrotor_backstepping_into(euler, x2, euler_ref, k1, k2, out):
    """One member's Euler acceleration ``Θ̈ = -k1 Θ̇ - e1 - k2 e2`` (``x2`` = Θ̇) into ``out``."""
    for i in range(3):
        e1 = euler[i] - euler_ref[i]
        e2 = x2[i] + k1 * e1
        out[i] = -k1 * x2[i] - e1 - k2 * e2


@part_gufunc("(n),(n),(n),(),()->(n)")
def quadrotor_backstepping_accel(euler, x2, euler_ref, k1, k2, out):
    quadrotor_backstepping_into(euler, x2, euler_ref, k1, k2, out)


class QuadrotorBacksteppingParams(ComponentParams):
    kind: Literal["quadrotor_backstepping"] = "quadrotor_backstepping"
    k1: PosFloat = Field(default=3.0, description="outer-loop gain, 1/s")
    k2: PosFloat = Field(default=8.0, description="inner-loop gain, 1/s")


@register("controller")
class QuadrotorBackstepping(Controller):
    Params = QuadrotorBacksteppingParams
    plants = frozenset({"quadrotor_attitude"})
    description = "classic backstepping on Euler angles (ours; baseline for seed-001)"

    #: the gains in the order the compiled closed loop passes them to the kernel
    kernel_gains = ("k1", "k2")

    def command(self, t, meas, ref, states):
        accel = quadrotor_backstepping_accel(meas["euler"], measured_euler_rate(meas)[1], ref["euler"], self.g("k1", 0),
                                             self.g("k2", 0))
        return euler_torque(self.plant, meas, accel, invert_kinematics=True)
