"""Consensus PD for a formation (a stand-in baseline, not one of the papers' laws)::

    u_i = -k_p [ b_i vec(q_r* ⊗ q_i) + Σ_j a_ij vec(q_j* ⊗ q_i) ]
          -k_d ω_i - k_w Σ_j a_ij (ω_i - ω_j)

with the graph's adjacency ``a_ij`` and reference access ``b_i`` read from the plant at each
call, so that link faults act at once. Error quaternions are canonical (scalar part >= 0).
One member's formation is one kernel (:func:`consensus_pd_into`), which :meth:`ConsensusPD.command`
calls through a generalized ufunc and the compiled formation loop calls directly."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.quaternion import quat_error_into
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


@kernel
def consensus_pd_into(q, w, q_ref, A, b, kp, kd, kw, out, e):
    """One member's formation ``q`` (N, 4), ``ω`` (N, 3): every agent's ``u_i`` into ``out``
    (N, 3), with the adjacency ``A`` (N, N) and reference access ``b`` (N,) (``e``: 4 values
    of scratch)."""
    N = q.shape[0]
    for i in range(N):
        s0 = s1 = s2 = 0.0  # Σ_j a_ij vec(q_j* ⊗ q_i)
        r0 = r1 = r2 = 0.0  # Σ_j a_ij ω_j
        deg = 0.0
        for j in range(N):
            quat_error_into(q[i], q[j], e)
            s0 += A[i, j] * e[1]
            s1 += A[i, j] * e[2]
            s2 += A[i, j] * e[3]
            r0 += A[i, j] * w[j, 0]
            r1 += A[i, j] * w[j, 1]
            r2 += A[i, j] * w[j, 2]
            deg += A[i, j]
        quat_error_into(q[i], q_ref, e)
        out[i, 0] = -kp * (b[i] * e[1] + s0) - kd * w[i, 0] - kw * (deg * w[i, 0] - r0)
        out[i, 1] = -kp * (b[i] * e[2] + s1) - kd * w[i, 1] - kw * (deg * w[i, 1] - r1)
        out[i, 2] = -kp * (b[i] * e[3] + s2) - kd * w[i, 2] - kw * (deg * w[i, 2] - r2)


@part_gufunc("(a,n),(a,m),(n),(a,a),(a),(),(),()->(a,m)")
def _consensus_pd(q, w, q_ref, A, b, kp, kd, kw, out):
    consensus_pd_into(q, w, q_ref, A, b, kp, kd, kw, out, np.empty(4))


class ConsensusPDParams(ComponentParams):
    kind: Literal["consensus_pd"] = "consensus_pd"
    kp: NonNegFloat = Field(default=1.0, description="N·m")
    kd: NonNegFloat = Field(default=4.0, description="N·m·s/rad")
    kw: NonNegFloat = Field(default=1.0, description="relative-rate gain, N·m·s/rad")


@register("controller")
class ConsensusPD(Controller):
    Params = ConsensusPDParams
    plants = frozenset({"formation"})
    description = "consensus PD over the communication graph (stand-in baseline)"

    def command(self, t, meas, ref, states):
        g = self.gains
        return _consensus_pd(meas["q"], meas["omega"], ref["q"], self.plant.adjacency, self.plant.reference_gain,
                             g["kp"], g["kd"], g["kw"])
