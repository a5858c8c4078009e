"""Dual-quaternion finite-time fault-tolerant control "DFF" of Dong, Hu & Ma (2016)
(seed-002 §5-6, eqs. 28-32), for the relative-pose plant.

Errors (desired ω̂_d = 0): ``e_ξ = 2 ln e_q`` (rotation vector of ``q_d* ⊗ q``),
``e_p = p - e_q* ∘ p_d ∘ e_q``, ``e_ω = ω``, ``e_v = v``. Terminal sliding manifold (28)::

    s_i = e_ωi + c_i sig^α(e_ξi),    s'_i = e_vi + c'_i sig^α(e_pi)

Control law (29), sign replaced by ``sat(·/Φ)`` as in the paper's simulation::

    f_u = -Ξ_0  - (β' + ρ̂') sat(s'/Φ) - κ' s'        (force, from the dual part)
    τ_u = -Ξ'_0 - (β  + ρ̂ ) sat(s /Φ) - κ  s         (torque, from the real part)

with the nominal part (31) ``Ξ̂_0`` = the plant's natural wrench evaluated with the nominal
``m_f0``, ``J_f0`` plus ``M̂_f0 D̂``, ``D_i = c α |e_ξi|^(α-1) ė_ξi``, ``D'_i = c' α |e_pi|^(α-1) ė_pi``
(the TSM singularity regularised as ``(|e| + δ)^(α-1)``), ``ė_ξ`` from the Bortz equation and
``ė_p = e_v - e_ω × e_p``. Adaptive law (30): ``ρ̂̇ = k1 |s| - σ ρ̂`` per axis and channel.
Table 2 gains by default (``κ̂`` read as 2 + ε2). The law sees neither the faults nor the true
mass and inertia.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math import cross, quat_conjugate, quat_error, quat_rotate, quat_to_rotvec, sat_linear, sig, skew
from sim_core.registry import ComponentParams, register
from sim_core.types import Inertia, PosFloat


class DFFParams(ComponentParams):
    kind: Literal["dual_quaternion_fault_tolerant"] = "dual_quaternion_fault_tolerant"
    alpha: float = Field(default=2.0 / 3.0, gt=0.5, lt=1.0)
    c: PosFloat = 0.01
    c_dual: PosFloat = 0.03
    beta: PosFloat = 3.0
    beta_dual: PosFloat = 3.0
    kappa: PosFloat = 2.0
    kappa_dual: PosFloat = 2.0
    k1: PosFloat = 0.5
    sigma: PosFloat = 0.001
    sigma_dual: PosFloat = 0.001
    boundary_layer: PosFloat = Field(default=0.01, description="Φ of sat(s/Φ); not given in the paper")
    singularity_delta: PosFloat = Field(default=1e-6, description="δ of (|e| + δ)^(α-1)")
    nominal_mass: PosFloat = Field(default=300.0, description="m_f0, kg")
    nominal_inertia: Inertia = Field(default=[[85.0, 0.0, 0.0], [0.0, 79.0, 0.0], [0.0, 0.0, 87.0]], description="J_f0, kg·m²")


def bortz(e: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``ė = [I + ½ e× + (1/‖e‖²)(1 - (‖e‖/2) cot(‖e‖/2)) (e×)²] ω`` (series near 0)."""
    n = np.linalg.norm(e, axis=-1)
    small = n < 1e-4
    nn = np.where(small, 1.0, n)
    k = np.where(small, 1.0 / 12.0, (1.0 - 0.5 * nn / np.tan(0.5 * nn)) / nn**2)
    S = skew(e)
    return w + 0.5 * cross(e, w) + k[:, None] * np.einsum("bij,bj->bi", S @ S, w)


@register("controller")
class DualQuaternionFaultTolerant(Controller):
    Params = DFFParams
    plants = frozenset({"relative_pose"})
    description = "Dong, Hu & Ma 2016 dual-quaternion finite-time fault-tolerant law (DFF), eqs. (28)-(32)"

    @classmethod
    def command_shape_for(cls, plant) -> tuple[int, ...]:
        return (6,)

    def state_shapes(self):
        return {"rho_hat": (6,)}  # [attitude (3), translation (3)]

    def initial_state(self, meas):
        return {"rho_hat": np.zeros((len(self.gains["c"]), 6))}

    def _surfaces(self, meas, ref):
        eq = quat_error(meas["q"], ref["q"])
        e_xi = quat_to_rotvec(eq)
        e_p = meas["p"] - quat_rotate(quat_conjugate(eq), ref["p"])
        e_w, e_v = meas["omega"], meas["v"]
        a = self.g("alpha")
        s = e_w + self.g("c") * sig(e_xi, a)
        s2 = e_v + self.g("c_dual") * sig(e_p, a)
        return e_xi, e_p, e_w, e_v, s, s2

    def signals(self, meas, ref, states) -> dict:
        _, _, _, _, s, s2 = self._surfaces(meas, ref)
        return {"sliding_s": s, "sliding_s_dual": s2}

    def _nominal(self, meas: dict, e_xi: np.ndarray, e_p: np.ndarray, e_w: np.ndarray,
                 e_v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The nominal part (31): ``(Ξ_0, Ξ'_0)``, force and torque, with ``m_f0``, ``J_f0``."""
        a, dlt = self.g("alpha"), self.g("singularity_delta")
        D = self.g("c") * a * (np.abs(e_xi) + dlt) ** (a - 1.0) * bortz(e_xi, e_w)
        D2 = self.g("c_dual") * a * (np.abs(e_p) + dlt) ** (a - 1.0) * (e_v - cross(e_w, e_p))
        m0 = self.gains["nominal_mass"][:, None]
        J0 = self.gains["nominal_inertia"]
        F0, T0 = self.plant.natural_wrench(meas, m0, J0)
        return F0 + m0 * D2, T0 + np.einsum("bij,bj->bi", J0, D)

    def command(self, t, meas, ref, states):
        e_xi, e_p, e_w, e_v, s, s2 = self._surfaces(meas, ref)
        Xi, Xi_t = self._nominal(meas, e_xi, e_p, e_w, e_v)
        rho = states["rho_hat"]
        phi = self.g("boundary_layer")
        f = -Xi - (self.g("beta_dual") + rho[:, 3:]) * sat_linear(s2, 1.0, 1.0 / phi) - self.g("kappa_dual") * s2
        tau = -Xi_t - (self.g("beta") + rho[:, :3]) * sat_linear(s, 1.0, 1.0 / phi) - self.g("kappa") * s
        return np.concatenate([f, tau], -1)

    def derivative(self, t, meas, ref, states, applied):
        _, _, _, _, s, s2 = self._surfaces(meas, ref)
        rho = states["rho_hat"]
        k1 = self.g("k1")
        return {"rho_hat": np.concatenate([k1 * np.abs(s) - self.g("sigma") * rho[:, :3],
                                           k1 * np.abs(s2) - self.g("sigma_dual") * rho[:, 3:]], -1)}
