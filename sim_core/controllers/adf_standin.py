"""Stand-in for Dong, Hu & Ma (2016)'s "ADF" baseline, for the relative-pose plant.

**What the paper says.** ADF is "the controller presented in Ref. [15]" (Wang et al.'s
finite-time control of spacecraft formation in dual numbers), with the gains α = 2/3,
ĉ = 0.1 + ε 0.1 and k̂ = 2 + ε 5, "chosen by trial and error method to achieve the desired
performance". The paper gives neither its law nor its treatment of faults.

**What we assumed (ours).** The DFF structure of eqs. (28)-(31) without the parts the paper
credits to DFF: the same terminal sliding manifold (28) and nominal part Ξ̂_0 (31), no adaptive
fault estimate ρ̂ (30) and no linear term κ̂ ŝ, and the sign replaced by the same boundary
layer Φ as DFF (it runs DFF's kernel with the adaptation and the linear term set to zero)::

    s_i  = e_ωi + c_i  sig^α(e_ξi),      s'_i = e_vi + c'_i sig^α(e_pi)         (28), ĉ = c + ε c'
    τ_u  = -Ξ'_0 - k  sat(s /Φ)                                               (ours)
    f_u  = -Ξ_0  - k' sat(s'/Φ)                                               (ours), k̂ = k + ε k'

so the torque gain is k = 2 N·m and the force gain k' = 5 N. Ref. [15]'s own law may differ
(for example a finite-time power of ŝ); a comparison that holds against this law is a
comparison with our stand-in, not with Ref. [15]. The law sees neither the faults nor the true
mass and inertia.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers.dual_quaternion_fault_tolerant import DualQuaternionFaultTolerant
from sim_core.registry import ComponentParams, register
from sim_core.types import Inertia, PosFloat


class ADFStandinParams(ComponentParams):
    kind: Literal["adf_standin"] = "adf_standin"
    alpha: float = Field(default=2.0 / 3.0, gt=0.5, lt=1.0, description="α of sig^α (paper: 2/3)")
    c: PosFloat = Field(default=0.1, description="real part of ĉ, attitude (paper: 0.1)")
    c_dual: PosFloat = Field(default=0.1, description="dual part of ĉ, position (paper: 0.1)")
    k: PosFloat = Field(default=2.0, description="real part of k̂: torque gain, N·m (paper: 2)")
    k_dual: PosFloat = Field(default=5.0, description="dual part of k̂: force gain, N (paper: 5)")
    boundary_layer: PosFloat = Field(default=0.01, description="Φ of sat(s/Φ) (ours, as for DFF)")
    singularity_delta: PosFloat = Field(default=1e-6, description="δ of (|e| + δ)^(α-1)")
    nominal_mass: PosFloat = Field(default=300.0, description="m_f0, kg")
    nominal_inertia: Inertia = Field(default=[[85.0, 0.0, 0.0], [0.0, 79.0, 0.0], [0.0, 0.0, 87.0]], description="J_f0, kg·m²")


@register("controller")
class ADFStandin(DualQuaternionFaultTolerant):
    Params = ADFStandinParams
    description = "stand-in for Dong et al. 2016's ADF baseline (Ref. [15]): DFF's manifold and nominal part, fixed gains, no adaptation (ours)"

    def state_shapes(self) -> dict[str, tuple[int, ...]]:
        return {}

    def initial_state(self, meas: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {}

    def kernel_parameters(self) -> tuple[np.ndarray, np.ndarray]:
        """DFF's kernel with β = k, β' = k' and the adaptation and linear term off: every
        member's gains ``(B, 13)`` in :func:`dff_into`'s order and nominal inertia."""
        g = self.gains
        zero = np.zeros_like(g["k"])
        cols = [g["alpha"], g["c"], g["c_dual"], g["k"], g["k_dual"], zero, zero, zero, zero, zero,
                g["boundary_layer"], g["singularity_delta"], g["nominal_mass"]]
        return np.stack(cols, axis=1), g["nominal_inertia"]

    def derivative(self, t, meas, ref, states, applied) -> dict[str, np.ndarray]:
        return {}
