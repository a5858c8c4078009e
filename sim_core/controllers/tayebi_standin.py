"""STAND-INS for the velocity-free baselines of seed-003: Tayebi 2008 [20] (one spacecraft)
and Abdessameud & Tayebi 2009 [13] (formation). Their equations are not in the paper; these
are research §2.6's reconstructions (B-single and B1), not the published laws.

Each spacecraft carries an auxiliary unit quaternion ``Q_p`` (initialised at the reference)
whose error ``Q_e = Q_p⁻¹ ⊗ δq`` supplies damping without rate measurement::

    Q̇_p = ½ Q_p ⊗ [0, Γ Q̄_e]
    one spacecraft:  u = -k_p δq̄ - k_d Q̄_e                       (|u_r| <= k_p + k_d)
    formation (B1):  u_j = -k_p b_j δq̄_j - Σ_n k a_jn q̄_jn - k_d Q̄_e,j

The formation law of one member is one kernel (:func:`abdessameud_tayebi_into`), which the
batched methods call through a generalized ufunc and the compiled formation loop directly.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.quaternion import hamilton, quat_kinematics_into, quat_normalize_into
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat


@kernel
def abdessameud_tayebi_into(q, q_ref, Q_p, A, b, kp, k, kd, Gamma, out, dQ_p, dq, Qn, Qe, v):
    """One member's formation ``q`` (N, 4) with auxiliary quaternions ``Q_p`` (N, 4): every
    agent's ``u_j`` (B1) into ``out`` (N, 3) and ``Q̇_p`` into ``dQ_p`` (N, 4) (``dq``, ``Qn``,
    ``Qe`` (4), ``v`` (3): scratch). One spacecraft (N = 1, ``A = 0``, ``b = 1``) is the
    single-spacecraft stand-in: the coupling adds an exact zero."""
    N = q.shape[0]
    for j in range(N):
        dq[0], dq[1], dq[2], dq[3] = hamilton(q_ref[0], -q_ref[1], -q_ref[2], -q_ref[3], q[j, 0], q[j, 1], q[j, 2],
                                              q[j, 3])  # δq_j (station_errors)
        quat_normalize_into(Q_p[j], Qn)
        Qe[0], Qe[1], Qe[2], Qe[3] = hamilton(Qn[0], -Qn[1], -Qn[2], -Qn[3], dq[0], dq[1], dq[2], dq[3])
        s0 = s1 = s2 = 0.0  # Σ_n a_jn q̄_jn
        for n in range(N):
            _, e1, e2, e3 = hamilton(q[n, 0], -q[n, 1], -q[n, 2], -q[n, 3], q[j, 0], q[j, 1], q[j, 2], q[j, 3])
            s0 += A[j, n] * e1
            s1 += A[j, n] * e2
            s2 += A[j, n] * e3
        out[j, 0] = -kp * b[j] * dq[1] - k * s0 - kd * Qe[1]
        out[j, 1] = -kp * b[j] * dq[2] - k * s1 - kd * Qe[2]
        out[j, 2] = -kp * b[j] * dq[3] - k * s2 - kd * Qe[3]
        v[0], v[1], v[2] = Gamma * Qe[1], Gamma * Qe[2], Gamma * Qe[3]
        quat_kinematics_into(Qn, v, dQ_p[j])


@part_gufunc("(a,n),(a,m),(n),(a,n),(a,a),(a),(),(),(),()->(a,m),(a,n)")
def _abdessameud_tayebi(q, w, q_ref, Q_p, A, b, kp, k, kd, Gamma, out, dQ_p):
    # the law reads no rate (velocity free): ω only gives the command its shape
    abdessameud_tayebi_into(q, q_ref, Q_p, A, b, kp, k, kd, Gamma, out, dQ_p, np.empty(4), np.empty(4), np.empty(4),
                            np.empty(3))


class TayebiStandinParams(ComponentParams):
    kind: Literal["tayebi_standin"] = "tayebi_standin"
    kp: PosFloat = 0.5
    kd: PosFloat = 0.5
    Gamma: PosFloat = Field(default=2.0, description="Γ (the paper's 'β = 2')")


class _AuxiliaryQuaternion(Controller):
    """Shared auxiliary-quaternion damping of both stand-ins."""

    agent_shape: tuple[int, ...] = ()

    def state_shapes(self):
        return {"Q_p": self.agent_shape + (4,)}

    def initial_state(self, meas):
        B = len(self.gains["kp"])
        return {"Q_p": np.broadcast_to(np.array([1.0, 0, 0, 0]), (B,) + self.agent_shape + (4,)).copy()}



@register("controller")
class TayebiStandin(_AuxiliaryQuaternion):
    Params = TayebiStandinParams
    plants = frozenset({"rigid_spacecraft"})
    description = "STAND-IN for Tayebi 2008 velocity-free law (reconstructed, research §2.6); not the published law"

    def _evaluate(self, meas, ref, states):
        """The formation kernel on a formation of one (no links, the reference seen)."""
        g = self.gains
        B = len(g["kp"])
        u, dQ = _abdessameud_tayebi(meas["q"][:, None], meas["omega"][:, None], ref["q"], states["Q_p"][:, None],
                                    np.zeros((B, 1, 1)), np.ones((B, 1)), g["kp"], np.zeros(B), g["kd"], g["Gamma"])
        return u[:, 0], dQ[:, 0]

    def command(self, t, meas, ref, states):
        return self._evaluate(meas, ref, states)[0]

    def derivative(self, t, meas, ref, states, applied):
        return {"Q_p": self._evaluate(meas, ref, states)[1]}


class AbdessameudTayebiStandinParams(ComponentParams):
    kind: Literal["abdessameud_tayebi_standin"] = "abdessameud_tayebi_standin"
    kp: PosFloat = 2.0
    k: PosFloat = Field(default=2.0, description="edge gain k_jn")
    kd: PosFloat = 2.0
    Gamma: PosFloat = 2.0


@register("controller")
class AbdessameudTayebiStandin(_AuxiliaryQuaternion):
    Params = AbdessameudTayebiStandinParams
    plants = frozenset({"formation"})
    description = "STAND-IN for Abdessameud & Tayebi 2009 formation law (B1 reconstruction); not the published law"

    def __init__(self, params, plant, context=None):
        super().__init__(params, plant, context)
        self.agent_shape = (plant.n_agents,)

    def _evaluate(self, meas, ref, states):
        g = self.gains
        return _abdessameud_tayebi(meas["q"], meas["omega"], ref["q"], states["Q_p"], self.plant.adjacency, self.plant.reference_gain,
                                   g["kp"], g["k"], g["kd"], g["Gamma"])

    def command(self, t, meas, ref, states):
        return self._evaluate(meas, ref, states)[0]

    def derivative(self, t, meas, ref, states, applied):
        return {"Q_p": self._evaluate(meas, ref, states)[1]}
