"""STAND-IN for the Ref. [23] (Zou) finite-time observer of seed-000's comparisons.
This is NOT Zou's observer: the paper gives only its gains (Table 2: θ = 10, k1 = 0.2,
k2 = 0.15, σ = 0.7) and says it works in Rodrigues parameters and estimates their
derivative. The structure below is research §5.2's guess (a semi-global finite-time
observer of Shen-Xia type on MRPs), kept so that Cases A and C can run; its numbers say
nothing about Zou's scheme::

    x1 = σ(q) (MRP),  e = x1 - x̂1
    x̂1̇ = x̂2 + θ k1 sig^σ(e)
    x̂2̇ = Ġ ω̂ + G J⁻¹[-ω̂ × (J ω̂ + G_w J_w Ω) + u] + θ² k2 sig^(2σ-1)(e)
    ω̂  = G(x1)⁻¹ x̂2,   G(σ) = B(σ)/4
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.math import cross, mrp_from_quat, quat_error, sig
from sim_core.math.mrp import mrp_B, mrp_B_dot
from sim_core.observers._base import Observer
from sim_core.registry import ComponentParams, register
from sim_core.stacking import columns
from sim_core.types import PosFloat, Vector3


class Ref23StandinObserverParams(ComponentParams):
    kind: Literal["ref23_standin_observer"] = "ref23_standin_observer"
    theta: PosFloat = 10.0
    k1: PosFloat = 0.2
    k2: PosFloat = 0.15
    sigma: float = Field(default=0.7, gt=0.5, lt=1.0)
    omega_hat0: Vector3 = [0.1, 0.1, 0.1]


@register("observer")
class Ref23StandinObserver(Observer):
    Params = Ref23StandinObserverParams
    plants = frozenset({"rigid_spacecraft"})
    description = "STAND-IN for Zou's Ref. [23] observer (structure guessed, research §5.2); not Zou's law"

    def __init__(self, params, plant):
        super().__init__(params, plant)
        self.theta, self.k1, self.k2, self.sig_exp = columns(params, "theta", "k1", "k2", "sigma")
        self.w0 = np.asarray([p.omega_hat0 for p in params], dtype=float)

    def state_shapes(self):
        return {"x1_hat": (3,), "x2_hat": (3,)}

    @staticmethod
    def _x1(meas):
        return mrp_from_quat(quat_error(meas["q"], np.array([1.0, 0, 0, 0])))

    def initial_state(self, meas):
        x1 = self._x1(meas)
        return {"x1_hat": x1.copy(), "x2_hat": 0.25 * np.einsum("bij,bj->bi", mrp_B(x1), self.w0)}

    def _omega(self, x1, x2):
        return 4.0 * np.linalg.solve(mrp_B(x1), x2[..., None])[..., 0]

    def estimate(self, states, meas):
        return {"omega": self._omega(self._x1(meas), states["x2_hat"])}

    def derivative(self, t, states, meas, plant_input):
        x1 = self._x1(meas)
        x1h, x2h = states["x1_hat"], states["x2_hat"]
        e = x1 - x1h
        w = self._omega(x1, x2h)
        G = 0.25 * mrp_B(x1)
        Gdot = 0.25 * mrp_B_dot(x1, x2h)
        J = self.plant.J
        H = np.einsum("bij,bj->bi", J, w) + self.plant.wheel_momentum(meas)
        u = self.plant.control_signals(plant_input)["torque"]
        wdot = np.einsum("bij,bj->bi", self.plant.J_inv, -cross(w, H) + u)
        F = np.einsum("bij,bj->bi", Gdot, w) + np.einsum("bij,bj->bi", G, wdot)
        return {
            "x1_hat": x2h + self.theta * self.k1 * sig(e, self.sig_exp),
            "x2_hat": F + self.theta**2 * self.k2 * sig(e, 2.0 * self.sig_exp - 1.0),
        }
