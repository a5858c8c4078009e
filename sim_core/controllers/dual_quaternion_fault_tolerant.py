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

One member's law is one kernel (:func:`dff_into`: the surfaces, the command and the adaptive
rates), which the batched methods call through a generalized ufunc and the compiled loop
(:mod:`sim_core.loops.relative_pose`) calls directly; the ADF stand-in is the same kernel
with the adaptation and the linear term set to zero.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller, along
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.functions import clip_scalar, cross3, sig_scalar
from sim_core.math.quaternion import quat_error_into, quat_rotate_into, quat_to_rotvec_into
from sim_core.plants.relative_pose import natural_wrench_into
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


@kernel
def bortz_of(e, w):
    """One member's ``ė = [I + ½ e× + (1/‖e‖²)(1 - (‖e‖/2) cot(‖e‖/2)) (e×)²] ω`` (the Bortz
    equation; the series 1/12 below ‖e‖ = 1e-4) as a tuple."""
    n = np.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
    k = 1.0 / 12.0 if n < 1e-4 else (1.0 - 0.5 * n / np.tan(0.5 * n)) / n**2
    c0, c1, c2 = cross3(e[0], e[1], e[2], w[0], w[1], w[2])
    d0, d1, d2 = cross3(e[0], e[1], e[2], c0, c1, c2)  # (e×)² ω
    return w[0] + 0.5 * c0 + k * d0, w[1] + 0.5 * c1 + k * d1, w[2] + 0.5 * c2 + k * d2


@kernel
def dff_into(q, p, w, v, nu, q_ref, p_ref, rho, g, J0, a, e, mu, out, s, s2, drho, W, C):
    """One member's DFF: the surfaces (28) into ``s`` (attitude) and ``s2`` (position), the
    command (29) with the nominal part (31) into ``out`` (force, then torque) and the adaptive
    rates (30) into ``drho``. ``g``: α, c, c', β, β', κ, κ', k1, σ, σ', Φ, δ, m_f0 (the ADF
    stand-in: β = k, β' = k', κ = κ' = k1 = σ = σ' = 0 and ``rho`` zero); ``J0``: J_f0;
    ``a``, ``e``, ``mu``: the leader's orbit; ``W`` (5, 4), ``C`` (3, 3): scratch."""
    alpha, c, c_d, beta, beta_d, kappa, kappa_d, k1, sigma, sigma_d, phi, dlt, m0 = (
        g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8], g[9], g[10], g[11], g[12])
    eq, e_xi, e_p, F0, T0 = W[0], W[1], W[2], W[3], W[4]
    quat_error_into(q, q_ref, eq)
    quat_to_rotvec_into(eq, e_xi)  # e_ξ = 2 ln e_q
    eq[1], eq[2], eq[3] = -eq[1], -eq[2], -eq[3]
    quat_rotate_into(eq, p_ref, e_p)  # e_q* ∘ p_d ∘ e_q
    for i in range(3):
        e_p[i] = p[i] - e_p[i]
        s[i] = w[i] + c * sig_scalar(e_xi[i], alpha)
        s2[i] = v[i] + c_d * sig_scalar(e_p[i], alpha)
    # the nominal part (31): Ξ_0 = F_0 + m_f0 D', Ξ'_0 = T_0 + J_f0 D
    natural_wrench_into(q, p, w, v, nu, a, e, mu, m0, J0, F0, T0, C)
    b0, b1, b2 = bortz_of(e_xi, w)
    x0, x1, x2 = cross3(w[0], w[1], w[2], e_p[0], e_p[1], e_p[2])
    D0 = c * alpha * (abs(e_xi[0]) + dlt) ** (alpha - 1.0) * b0
    D1 = c * alpha * (abs(e_xi[1]) + dlt) ** (alpha - 1.0) * b1
    D2 = c * alpha * (abs(e_xi[2]) + dlt) ** (alpha - 1.0) * b2
    ep_dot = (v[0] - x0, v[1] - x1, v[2] - x2)
    inv_phi = 1.0 / phi
    for i in range(3):
        Dd = c_d * alpha * (abs(e_p[i]) + dlt) ** (alpha - 1.0) * ep_dot[i]
        Xi = F0[i] + m0 * Dd
        Xi_t = T0[i] + (J0[i, 0] * D0 + J0[i, 1] * D1 + J0[i, 2] * D2)
        out[i] = -Xi - (beta_d + rho[3 + i]) * clip_scalar(inv_phi * s2[i], 1.0) - kappa_d * s2[i]
        out[3 + i] = -Xi_t - (beta + rho[i]) * clip_scalar(inv_phi * s[i], 1.0) - kappa * s[i]
        drho[i] = k1 * abs(s[i]) - sigma * rho[i]
        drho[3 + i] = k1 * abs(s2[i]) - sigma_d * rho[3 + i]


@part_gufunc("(k),(m),(m),(m),(),(k),(m),(l),(g),(m,m),(),(),()->(l),(m),(m),(l)")
def _dff(q, p, w, v, nu, q_ref, p_ref, rho, g, J0, a, e, mu, out, s, s2, drho):
    dff_into(q, p, w, v, nu, q_ref, p_ref, rho, g, J0, a, e, mu, out, s, s2, drho, np.empty((5, 4)), np.empty((3, 3)))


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

    #: the gains in the kernel's order (:func:`dff_into`), then the nominal inertia
    kernel_gains = ("alpha", "c", "c_dual", "beta", "beta_dual", "kappa", "kappa_dual", "k1", "sigma", "sigma_dual",
                    "boundary_layer", "singularity_delta", "nominal_mass")

    def kernel_parameters(self) -> tuple[np.ndarray, np.ndarray]:
        """Every member's gains ``(B, 13)`` in kernel order and nominal inertia ``(B, 3, 3)``."""
        return np.stack([self.gains[k] for k in self.kernel_gains], axis=1), self.gains["nominal_inertia"]

    def _evaluate(self, meas, ref, states):
        """The command, the surfaces and the adaptive rates of every member (:func:`dff_into`)."""
        g, J0 = self.kernel_parameters()
        rho = states.get("rho_hat")
        if rho is None:  # the ADF stand-in: no estimates
            rho = np.zeros(meas["q"].shape[:-1] + (6,))
        pl = self.plant
        x = meas["q"].ndim - 2  # a time axis after the members (recorded signals)
        return _dff(meas["q"], meas["p"], meas["omega"], meas["v"], meas["nu"][..., 0], along(ref["q"], x),
                    along(ref["p"], x), rho, along(g, x), along(J0, x), along(pl.a, x), along(pl.e, x),
                    along(pl.mu[:, 0], x))

    def signals(self, meas, ref, states) -> dict:
        _, s, s2, _ = self._evaluate(meas, ref, states)
        return {"sliding_s": s, "sliding_s_dual": s2}

    def command(self, t, meas, ref, states):
        return self._evaluate(meas, ref, states)[0]

    def derivative(self, t, meas, ref, states, applied):
        return {"rho_hat": self._evaluate(meas, ref, states)[3]}
