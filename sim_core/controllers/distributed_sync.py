"""Distributed bounded attitude synchronization of Mehrabian & Khorasani (2015)
(seed-003 §2.3-2.4), leader-follower on an undirected graph.

With rate feedback and exchange, Theorem VI.1 (37)/(38), as reconstructed (R-VI)::

    u_j = -α b_j δq̄_j - Σ_n λ a_jn Sat(q̄_jn + β δω_j + ½ β ω_jn) + Ω_j × J_j Ω_j

Without rate measurement or exchange, Theorem VII.1 (40)/(41) (R-VII), one filter per
spacecraft and one per (spacecraft, neighbour) pair::

    ż_j = γ (δq̄_j - z_j),   ż_jn = γ (q̄_jn - z_jn)
    u_j = -α b_j δq̄_j - Σ_n λ a_jn Sat(q̄_jn + β [Ē(δq_j)ᵀ ż_j + Ē(q_jn)ᵀ ż_jn]) + Ω_j × J_j Ω_j

``b_j`` = 1 for members that see the reference (the leader), ``a_jn`` the graph (both read
from the plant each call, so link faults act at once), λ, β the Table I gains. Two
corrections to the printed laws (research §2.3, §6 A1-A2), each selectable:
``leader_sign: printed`` puts the printed "-Σ" in the leader's bracket (it diverges);
``coupling_form: printed`` lets Δ multiply the sum too (it breaks the Table I bounds).
Per axis ``|u_r| <= α b_j + λ Σ_n a_jn`` in the corrected form.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.controllers._sync_errors import feedforward, pair_errors, station_errors
from sim_core.math import E_bar_T, sat_linear
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat, Vector3


class DistributedSyncParams(ComponentParams):
    kind: Literal["distributed_sync"] = "distributed_sync"
    alpha: PosFloat = Field(default=2.0, description="Δ_j = α I (Table I: 20 or 2)")
    lam: PosFloat = Field(default=3.0, description="edge weight λ (Table I: 30 or 3)")
    beta: PosFloat = Field(default=0.6, description="β_jn (Table I: 0.6)")
    slope: PosFloat = Field(default=5.0, description="slope of Sat (eq. 44)")
    rate_feedback: bool = Field(default=True, description="(37)/(38); false: (40)/(41) with filters")
    gamma: PosFloat = 20.0
    z0: Vector3 = Field(default=[10.0, 10.0, 10.0], description="initial value of every filter state")
    leader_sign: Literal["fixed", "printed"] = "fixed"
    coupling_form: Literal["additive", "printed"] = "additive"


@register("controller")
class DistributedSync(Controller):
    Params = DistributedSyncParams
    plants = frozenset({"formation"})
    description = "Mehrabian & Khorasani 2015 distributed bounded synchronization, (37)/(38) or (40)/(41)"

    def state_shapes(self):
        n = self.plant.n_agents
        return {} if self.rate_feedback else {"z": (n, 3), "z_pair": (n, n, 3)}

    def initial_state(self, meas):
        if self.rate_feedback:
            return {}
        B, n = self.plant.adjacency.shape[:2]
        z0 = self.gains["z0"]
        return {"z": np.broadcast_to(z0[:, None, :], (B, n, 3)).copy(),
                "z_pair": np.broadcast_to(z0[:, None, None, :], (B, n, n, 3)).copy()}

    def _errors(self, meas, ref):
        q, w = meas["q"], meas["omega"]
        dq, Om, dw = station_errors(q, w, ref["q"][:, None, :], ref["omega"][:, None, :])
        q_jn, w_jn = pair_errors(q, w)
        return dq, Om, dw, q_jn, w_jn

    def _zdots(self, dq, q_jn, states):
        g = self.gains["gamma"][:, None, None]
        return g * (dq[..., 1:] - states["z"]), g[..., None] * (q_jn[..., 1:] - states["z_pair"])

    def command(self, t, meas, ref, states):
        dq, Om, dw, q_jn, w_jn = self._errors(meas, ref)
        G = lambda k: self.gains[k][:, None, None]  # noqa: E731
        a, lam, beta, s = G("alpha"), G("lam"), G("beta"), G("slope")
        if self.rate_feedback:
            arg = q_jn[..., 1:] + beta[..., None] * (dw[:, :, None, :] + 0.5 * w_jn)
        else:
            zd, zd_pair = self._zdots(dq, q_jn, states)
            arg = q_jn[..., 1:] + beta[..., None] * (E_bar_T(dq, zd)[:, :, None, :] + E_bar_T(q_jn, zd_pair))
        A = self.plant.adjacency[..., None]  # (B, N, N, 1)
        coupling = np.sum(lam[..., None] * A * sat_linear(arg, 1.0, s[..., None]), axis=2)  # (B, N, 3)
        b = self.plant.reference_gain[..., None]
        sign = np.where(b > 0, -1.0, 1.0) if self.leader_sign == "printed" else 1.0
        if self.coupling_form == "printed":
            u = -a * (b * dq[..., 1:] + sign * coupling)
        else:
            u = -a * b * dq[..., 1:] - sign * coupling
        return u + feedforward(self.plant.J, Om)

    def derivative(self, t, meas, ref, states, applied):
        if self.rate_feedback:
            return {}
        dq, _, _, q_jn, _ = self._errors(meas, ref)
        zd, zd_pair = self._zdots(dq, q_jn, states)
        return {"z": zd, "z_pair": zd_pair}
