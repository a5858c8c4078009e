"""Consensus PD for a formation (a stand-in baseline, not one of the papers' laws)::

    u_i = -k_p [ b_i vec(q_r* ⊗ q_i) + Σ_j a_ij vec(q_j* ⊗ q_i) ]
          -k_d ω_i - k_w Σ_j a_ij (ω_i - ω_j)

with the graph's adjacency ``a_ij`` and reference access ``b_i`` read from the plant at each
call, so that link faults act at once. Error quaternions are canonical (scalar part >= 0).
All pairs are formed at once as a ``(B, N, N, 4)`` array."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math import quat_error
from sim_core.registry import ComponentParams, register
from sim_core.types import NonNegFloat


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
        q, w = meas["q"], meas["omega"]
        A = self.plant.adjacency
        b = self.plant.reference_gain[..., None]
        e_ref = quat_error(q, ref["q"][:, None, :])[..., 1:]
        e_pair = quat_error(q[:, :, None, :], q[:, None, :, :])[..., 1:]  # q_j* ⊗ q_i at [i, j]
        att = b * e_ref + np.einsum("bij,bijk->bik", A, e_pair)
        rel_w = np.sum(A, -1)[..., None] * w - np.einsum("bij,bjk->bik", A, w)
        kp, kd, kw = (self.gains[k][:, None, None] for k in ("kp", "kd", "kw"))
        return -kp * att - kd * w - kw * rel_w
