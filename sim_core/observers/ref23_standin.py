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

from sim_core.math import mrp_from_quat
from sim_core.math.compiled import gufunc, kernel
from sim_core.math.functions import cross_into, sig_scalar, solve3_into
from sim_core.math.mrp import mrp_B, mrp_B_dot_into, mrp_B_into, mrp_from_quat_into
from sim_core.observers._base import Observer
from sim_core.registry import ComponentParams, register
from sim_core.stacking import columns
from sim_core.types import PosFloat, Vector3


@kernel
def ref23_rate_into(q, x2_hat, out, M, LU):
    """One member's ``ω̂ = G(x1)⁻¹ x̂2 = 4 B(x1)⁻¹ x̂2`` with ``x1 = σ(q)`` into ``out``;
    ``M``, ``LU`` (3×3) are scratch (``M`` keeps ``B(x1)``, ``out``'s first use holds x1)."""
    mrp_from_quat_into(q, out)
    mrp_B_into(out, M)
    solve3_into(M, x2_hat, out, LU)
    for i in range(3):
        out[i] = 4.0 * out[i]


@kernel
def ref23_observer_derivative_into(q, x1_hat, x2_hat, torque, h_wheels, J, J_inv, gains, dx1, dx2, V, Ms):
    """One member's stand-in observer (module docstring) into ``dx1``, ``dx2``: ``q`` the
    measured attitude, ``torque`` the delivered body torque, ``h_wheels`` ``G J_w Ω``,
    ``gains`` = (θ, k1, k2, σ); ``V`` (5×3) and ``Ms`` (3×3×3) are scratch."""
    theta, k1, k2, sg = gains[0], gains[1], gains[2], gains[3]
    x1, w, H, wdot = V[0], V[1], V[2], V[3]
    M, Md = Ms[0], Ms[1]
    ref23_rate_into(q, x2_hat, w, M, Ms[2])
    mrp_from_quat_into(q, x1)
    mrp_B_dot_into(x1, x2_hat, Md)
    for i in range(3):
        H[i] = J[i, 0] * w[0] + J[i, 1] * w[1] + J[i, 2] * w[2] + h_wheels[i]
    c = V[4]
    cross_into(w, H, c)
    for i in range(3):
        H[i] = torque[i] - c[i]  # -ω̂ × H + u
    for i in range(3):
        wdot[i] = J_inv[i, 0] * H[0] + J_inv[i, 1] * H[1] + J_inv[i, 2] * H[2]
    for i in range(3):
        F = 0.0
        for j in range(3):
            F += 0.25 * Md[i, j] * w[j] + 0.25 * M[i, j] * wdot[j]
        e = x1[i] - x1_hat[i]
        dx1[i] = x2_hat[i] + theta * k1 * sig_scalar(e, sg)
        dx2[i] = F + theta * theta * k2 * sig_scalar(e, 2.0 * sg - 1.0)


@gufunc("(n),(m)->(m)")
def _rate(q, x2_hat, out):
    ref23_rate_into(q, x2_hat, out, np.empty((3, 3)), np.empty((3, 3)))


@gufunc("(n),(m),(m),(m),(m),(m,m),(m,m),(k)->(m),(m)")
def _derivative(q, x1_hat, x2_hat, torque, h_wheels, J, J_inv, gains, dx1, dx2):
    ref23_observer_derivative_into(q, x1_hat, x2_hat, torque, h_wheels, J, J_inv, gains, dx1, dx2,
                                   np.empty((5, 3)), np.empty((3, 3, 3)))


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
        #: ``(B, 4)``: θ, k1, k2, σ per member, in :func:`ref23_observer_derivative_into`'s order
        self.kernel_gains = np.concatenate([self.theta, self.k1, self.k2, self.sig_exp], axis=1)

    def state_shapes(self):
        return {"x1_hat": (3,), "x2_hat": (3,)}

    @staticmethod
    def _x1(meas):
        return mrp_from_quat(meas["q"])  # σ(q) on the |σ| <= 1 branch, as the kernels take it

    def initial_state(self, meas):
        x1 = self._x1(meas)
        return {"x1_hat": x1.copy(), "x2_hat": 0.25 * np.einsum("bij,bj->bi", mrp_B(x1), self.w0)}

    def estimate(self, states, meas):
        return {"omega": _rate(meas["q"], states["x2_hat"])}

    def derivative(self, t, states, meas, plant_input):
        u = self.plant.control_signals(plant_input)["torque"]
        h_w = np.broadcast_to(self.plant.wheel_momentum(meas), u.shape)
        dx1, dx2 = _derivative(meas["q"], states["x1_hat"], states["x2_hat"], u, h_w, self.plant.J,
                               self.plant.J_inv, self.kernel_gains)
        return {"x1_hat": dx1, "x2_hat": dx2}
