"""STAND-IN for the Ref. [23] (Zou) finite-time attitude controller of seed-000's Case C.
This is NOT Zou's law: the paper gives only its gains (Table 2: k3 = 0.1, k4 = 0.1,
p1 = 0.6, ρ1 = 0.1, ρ2 = 1, unused here). Research §5.2's placeholder, a homogeneous
finite-time "PD" with computed torque in MRPs::

    σ = MRP(q_r* ⊗ q),  σ̇ = G(σ) ω̂,  G = B(σ)/4
    a = -k3 sig^p1(σ) - k4 sig^p2(σ̇),   p2 = 2 p1 / (1 + p1)
    u = J G⁻¹ (a - Ġ ω̂) + ω̂ × (J ω̂ + G_w J_w Ω)
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math.compiled import gufunc, kernel
from sim_core.math.functions import cross_into, sig_scalar, solve3_into
from sim_core.math.mrp import mrp_B_dot_into, mrp_B_into, mrp_from_quat_into
from sim_core.math.quaternion import quat_error_into
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat


@kernel
def ref23_standin_into(q, w, q_ref, w_ref, k3, k4, p1, J, h_wheels, out, q_e, V, Ms):
    """One member's stand-in law (module docstring) into ``out``; ``h_wheels`` is
    ``G_w J_w Ω`` (or 0); ``q_e`` (4), ``V`` (5×3) and ``Ms`` (3×3×3) are scratch."""
    p2 = 2.0 * p1 / (1.0 + p1)
    s, wr, sd, rhs, wdot = V[0], V[1], V[2], V[3], V[4]
    B, Bd, LU = Ms[0], Ms[1], Ms[2]
    quat_error_into(q, q_ref, q_e)
    mrp_from_quat_into(q_e, s)
    for i in range(3):
        wr[i] = w[i] - w_ref[i]
    mrp_B_into(s, B)
    for i in range(3):
        sd[i] = 0.25 * (B[i, 0] * wr[0] + B[i, 1] * wr[1] + B[i, 2] * wr[2])
    mrp_B_dot_into(s, sd, Bd)
    for i in range(3):
        a = -k3 * sig_scalar(s[i], p1) - k4 * sig_scalar(sd[i], p2)
        rhs[i] = a - 0.25 * (Bd[i, 0] * wr[0] + Bd[i, 1] * wr[1] + Bd[i, 2] * wr[2])
    solve3_into(B, rhs, wdot, LU)
    for i in range(3):
        rhs[i] = J[i, 0] * wr[0] + J[i, 1] * wr[1] + J[i, 2] * wr[2] + h_wheels[i]  # H
    cross_into(wr, rhs, out)
    for i in range(3):
        out[i] += 4.0 * (J[i, 0] * wdot[0] + J[i, 1] * wdot[1] + J[i, 2] * wdot[2])


@gufunc("(n),(m),(n),(m),(),(),(),(m,m),(m)->(m)")
def ref23_standin(q, w, q_ref, w_ref, k3, k4, p1, J, h_wheels, out):
    ref23_standin_into(q, w, q_ref, w_ref, k3, k4, p1, J, h_wheels, out, np.empty(4), np.empty((5, 3)),
                       np.empty((3, 3, 3)))


class Ref23StandinParams(ComponentParams):
    kind: Literal["ref23_standin"] = "ref23_standin"
    k3: PosFloat = 0.1
    k4: PosFloat = 0.1
    p1: float = Field(default=0.6, gt=0.0, lt=1.0)


@register("controller")
class Ref23Standin(Controller):
    Params = Ref23StandinParams
    plants = frozenset({"rigid_spacecraft"})
    description = "STAND-IN for Zou's Ref. [23] controller (homogeneous MRP PD, research §5.2); not Zou's law"

    #: the gains in the order the compiled closed loop passes them to the kernel
    kernel_gains = ("k3", "k4", "p1")

    def command(self, t, meas, ref, states):
        w = meas["omega"]
        return ref23_standin(meas["q"], w, ref["q"], ref["omega"], self.g("k3", 0), self.g("k4", 0), self.g("p1", 0),
                             self.plant.J, np.broadcast_to(self.plant.wheel_momentum(meas), w.shape))
