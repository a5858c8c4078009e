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

One member's formation is one kernel (:func:`distributed_sync_into`: the command and the
filters' rates), which the batched methods call through a generalized ufunc and the compiled
formation loop calls directly.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.controllers._sync_errors import feedforward_of, station_error_into
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.functions import clip_scalar, cross3
from sim_core.math.quaternion import hamilton, quat_rotate_into
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat, Vector3


@kernel
def distributed_sync_into(q, w, q_ref, w_ref, A, b, z, zp, J, alpha, lam, beta, slope, gamma, rate_feedback,
                          printed_sign, printed_form, out, dz, dzp, dq, qjn, Om, v, c):
    """One member's formation (``q`` (N, 4), ``ω`` (N, 3); filter states ``z`` (N, 3),
    ``z_pair`` (N, N, 3), unused with ``rate_feedback``): every agent's command (37)/(40) into
    ``out`` (N, 3) and the filters' rates (41) into ``dz``, ``dzp`` (``dq`` (4), ``qjn`` (4),
    ``Om``, ``v``, ``c`` (3 each): scratch). Station and pair errors as ``_sync_errors``: never
    canonicalised."""
    N = q.shape[0]
    for j in range(N):
        station_error_into(q[j], q_ref, w_ref, dq, Om)  # δq_j, Ω_j; δω_j = ω_j - Ω_j   (19)-(21)
        if not rate_feedback:  # ż_j = γ (δq̄_j - z_j); its Ē(δq_j)ᵀ ż_j into v
            for k in range(3):
                dz[j, k] = gamma * (dq[k + 1] - z[j, k])
            c0, c1, c2 = cross3(dq[1], dq[2], dq[3], dz[j, 0], dz[j, 1], dz[j, 2])
            v[0], v[1], v[2] = dq[0] * dz[j, 0] - c0, dq[0] * dz[j, 1] - c1, dq[0] * dz[j, 2] - c2
        s0 = s1 = s2 = 0.0
        for n in range(N):
            # q_jn = q_n⁻¹ ⊗ q_j, ω_jn = ω_j - R̄(q_jn) ω_n   (25)-(26)
            qjn[0], qjn[1], qjn[2], qjn[3] = hamilton(q[n, 0], -q[n, 1], -q[n, 2], -q[n, 3], q[j, 0], q[j, 1],
                                                      q[j, 2], q[j, 3])
            if rate_feedback:
                qjn[1], qjn[2], qjn[3] = -qjn[1], -qjn[2], -qjn[3]
                quat_rotate_into(qjn, w[n], c)
                qjn[1], qjn[2], qjn[3] = -qjn[1], -qjn[2], -qjn[3]
                a0 = qjn[1] + beta * ((w[j, 0] - Om[0]) + 0.5 * (w[j, 0] - c[0]))
                a1 = qjn[2] + beta * ((w[j, 1] - Om[1]) + 0.5 * (w[j, 1] - c[1]))
                a2 = qjn[3] + beta * ((w[j, 2] - Om[2]) + 0.5 * (w[j, 2] - c[2]))
            else:  # ż_jn = γ (q̄_jn - z_jn)
                for k in range(3):
                    dzp[j, n, k] = gamma * (qjn[k + 1] - zp[j, n, k])
                c0, c1, c2 = cross3(qjn[1], qjn[2], qjn[3], dzp[j, n, 0], dzp[j, n, 1], dzp[j, n, 2])
                a0 = qjn[1] + beta * (v[0] + (qjn[0] * dzp[j, n, 0] - c0))
                a1 = qjn[2] + beta * (v[1] + (qjn[0] * dzp[j, n, 1] - c1))
                a2 = qjn[3] + beta * (v[2] + (qjn[0] * dzp[j, n, 2] - c2))
            la = lam * A[j, n]
            s0 += la * clip_scalar(slope * a0, 1.0)
            s1 += la * clip_scalar(slope * a1, 1.0)
            s2 += la * clip_scalar(slope * a2, 1.0)
        sign = -1.0 if printed_sign and b[j] > 0 else 1.0
        f0, f1, f2 = feedforward_of(J[j], Om)  # + Ω_j × J_j Ω_j
        if printed_form:
            out[j, 0] = -alpha * (b[j] * dq[1] + sign * s0) + f0
            out[j, 1] = -alpha * (b[j] * dq[2] + sign * s1) + f1
            out[j, 2] = -alpha * (b[j] * dq[3] + sign * s2) + f2
        else:
            out[j, 0] = -alpha * b[j] * dq[1] - sign * s0 + f0
            out[j, 1] = -alpha * b[j] * dq[2] - sign * s1 + f1
            out[j, 2] = -alpha * b[j] * dq[3] - sign * s2 + f2


@part_gufunc("(a,n),(a,m),(n),(m),(a,a),(a),(a,m),(a,a,m),(a,m,m),(),(),(),(),(),(),(),()->(a,m),(a,m),(a,a,m)")
def _distributed_sync(q, w, q_ref, w_ref, A, b, z, zp, J, alpha, lam, beta, slope, gamma, rate_feedback, printed_sign,
                      printed_form, out, dz, dzp):
    distributed_sync_into(q, w, q_ref, w_ref, A, b, z, zp, J, alpha, lam, beta, slope, gamma, rate_feedback != 0.0,
                          printed_sign != 0.0, printed_form != 0.0, out, dz, dzp, np.empty(4), np.empty(4), np.empty(3),
                          np.empty(3), np.empty(3))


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

    def _evaluate(self, meas, ref, states):
        """The command and the filters' rates of every member (:func:`distributed_sync_into`)."""
        B, n = self.plant.adjacency.shape[:2]
        g = self.gains
        z = states["z"] if not self.rate_feedback else np.zeros((B, n, 3))
        zp = states["z_pair"] if not self.rate_feedback else np.zeros((B, n, n, 3))
        return _distributed_sync(meas["q"], meas["omega"], ref["q"], ref["omega"], self.plant.adjacency,
                                 self.plant.reference_gain, z, zp, self.plant.J, g["alpha"], g["lam"], g["beta"],
                                 g["slope"], g["gamma"], float(self.rate_feedback),
                                 float(self.leader_sign == "printed"), float(self.coupling_form == "printed"))

    def command(self, t, meas, ref, states):
        return self._evaluate(meas, ref, states)[0]

    def derivative(self, t, meas, ref, states, applied):
        if self.rate_feedback:
            return {}
        _, dz, dzp = self._evaluate(meas, ref, states)
        return {"z": dz, "z_pair": dzp}
