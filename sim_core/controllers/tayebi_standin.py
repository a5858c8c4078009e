"""STAND-INS for the velocity-free baselines of seed-003: Tayebi 2008 [20] (one spacecraft)
and Abdessameud & Tayebi 2009 [13] (formation). Their equations are not in the paper; these
are research §2.6's reconstructions (B-single and B1), not the published laws.

Each spacecraft carries an auxiliary unit quaternion ``Q_p`` (initialised at the reference)
whose error ``Q_e = Q_p⁻¹ ⊗ δq`` supplies damping without rate measurement::

    Q̇_p = ½ Q_p ⊗ [0, Γ Q̄_e]
    one spacecraft:  u = -k_p δq̄ - k_d Q̄_e                       (|u_r| <= k_p + k_d)
    formation (B1):  u_j = -k_p b_j δq̄_j - Σ_n k a_jn q̄_jn - k_d Q̄_e,j
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.controllers._sync_errors import pair_errors, station_errors
from sim_core.math import quat_conjugate, quat_kinematics, quat_multiply, quat_normalize
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat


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

    def _Qe(self, dq, states):
        return quat_multiply(quat_conjugate(quat_normalize(states["Q_p"])), dq)

    def derivative(self, t, meas, ref, states, applied):
        dq = self._dq(meas, ref)
        Qe = self._Qe(dq, states)
        G = self.gains["Gamma"].reshape((-1,) + (1,) * (len(self.agent_shape) + 1))
        return {"Q_p": quat_kinematics(quat_normalize(states["Q_p"]), G * Qe[..., 1:])}


@register("controller")
class TayebiStandin(_AuxiliaryQuaternion):
    Params = TayebiStandinParams
    plants = frozenset({"rigid_spacecraft"})
    description = "STAND-IN for Tayebi 2008 velocity-free law (reconstructed, research §2.6); not the published law"

    def _dq(self, meas, ref):
        return station_errors(meas["q"], meas["omega"], ref["q"], ref["omega"])[0]

    def command(self, t, meas, ref, states):
        dq = self._dq(meas, ref)
        return -self.g("kp") * dq[:, 1:] - self.g("kd") * self._Qe(dq, states)[:, 1:]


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

    def _dq(self, meas, ref):
        return station_errors(meas["q"], meas["omega"], ref["q"][:, None, :], ref["omega"][:, None, :])[0]

    def command(self, t, meas, ref, states):
        dq = self._dq(meas, ref)
        q_jn, _ = pair_errors(meas["q"], meas["omega"])
        G = lambda k: self.gains[k][:, None, None]  # noqa: E731
        b = self.plant.reference_gain[..., None]
        coupling = np.einsum("bjn,bjnk->bjk", self.plant.adjacency, q_jn[..., 1:])
        return -G("kp") * b * dq[..., 1:] - G("k") * coupling - G("kd") * self._Qe(dq, states)[..., 1:]
