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
from sim_core.math import cross, mrp_from_quat, quat_error, sig
from sim_core.math.mrp import mrp_B, mrp_B_dot
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat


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

    def command(self, t, meas, ref, states):
        p1 = self.g("p1")
        p2 = 2.0 * p1 / (1.0 + p1)
        s = mrp_from_quat(quat_error(meas["q"], ref["q"]))
        w = meas["omega"] - ref["omega"]
        B = mrp_B(s)
        sd = 0.25 * np.einsum("bij,bj->bi", B, w)
        a = -self.g("k3") * sig(s, p1) - self.g("k4") * sig(sd, p2)
        rhs = a - 0.25 * np.einsum("bij,bj->bi", mrp_B_dot(s, sd), w)
        wdot = 4.0 * np.linalg.solve(B, rhs[..., None])[..., 0]
        J = self.plant.J
        H = np.einsum("bij,bj->bi", J, w) + self.plant.wheel_momentum(meas)
        return np.einsum("bij,bj->bi", J, wdot) + cross(w, H)
