"""Stand-in for Dong, Hu & Ma (2016)'s "ADT" baseline, for the relative-pose plant.

**What the paper says.** ADT is "the one given in Ref. [16]", a "nonlinear adaptive coupling
tracking controller based on dual quaternion" that "also considered the uncertainties of mass
and inertia", with the gains K_r = 0.05 I3, K_q = 0.25 I3, K_v = 15 I3, K_ω = 15 I3,
K_i = diag(100, 100, 100, 100, 100, 100, 1), K_f = 0.8 I3 and K_τ = 0.8 I3, "chosen by trial
and error method". The paper gives neither the law nor the meaning of each gain.

**What we assumed (ours).** A certainty-equivalence adaptive law on a linear sliding variable,
with the gains read as: K_r, K_q the slopes of the position and attitude errors in the sliding
variable, K_v, K_ω its feedback gains, K_i the adaptation gains of the seven mass-inertia
parameters θ = (J11, J22, J33, J12, J13, J23, m), K_f, K_τ those of constant force and torque
disturbance estimates. With ``e_p`` the position error and ``q_ev`` the vector part of the
attitude error (both as in DFF's eq. (28); desired ω̂_d = 0)::

    s_p = e_v + K_r e_p,          s_a = e_ω + K_q q_ev                                  (ours)
    m ṡ_p = m Y_m + f + f_d,       Y_m = F_0(1) + K_r ė_p,      ė_p = e_v - e_ω × e_p
    J ṡ_a = Σ_k θ_k Y_k + τ + τ_d, Y_k = T_0(E_k) + E_k K_q q̇_ev, q̇_ev = ½ (q_e0 e_ω + q_ev × e_ω)
    f = -m̂ Y_m - K_v s_p - d̂_f,    τ = -Σ_k θ̂_k Y_k - K_ω s_a - d̂_τ
    θ̂̇_m = K_i,m s_pᵀ Y_m,  θ̂̇_k = K_i,k s_aᵀ Y_k,  d̂̇_f = Proj(K_f s_p),  d̂̇_τ = Proj(K_τ s_a)

``Proj`` (ours) stops an estimate at ±``disturbance_bound`` (the actuator limits by default):
without it the estimates wind up while the 5 N force saturates on the 45 m approach and the
position loop diverges, which would make any comparison with it a straw man.

``F_0``, ``T_0`` are the plant's natural wrench (eq. (22) without control and disturbance),
linear in the mass and in the inertia entries (``E_k`` the symmetric basis matrices); θ̂(0)
is the nominal m_f0, J_f0 of DFF. With ``V = ½ m s_pᵀ s_p + ½ s_aᵀ J s_a`` plus the quadratic
estimation errors, ``V̇ = -K_v‖s_p‖² - K_ω‖s_a‖²`` for constant disturbances and no
saturation. Ref. [16]'s own law uses the dual-quaternion logarithm error and its own
regressor; a comparison that holds against this law is a comparison with our stand-in. The
law sees neither the faults nor the true mass and inertia.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.math import cross, quat_conjugate, quat_error, quat_rotate
from sim_core.registry import ComponentParams, register
from sim_core.types import Inertia, NonNegFloat, PosFloat

#: symmetric basis of the inertia: J = Σ_k θ_k E_k for θ = (J11, J22, J33, J12, J13, J23)
_BASIS = np.zeros((6, 3, 3))
for _k, (_i, _j) in enumerate([(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]):
    _BASIS[_k, _i, _j] = _BASIS[_k, _j, _i] = 1.0


class ADTStandinParams(ComponentParams):
    kind: Literal["adt_standin"] = "adt_standin"
    K_r: PosFloat = Field(default=0.05, description="position slope of s_p, 1/s (paper: 0.05)")
    K_q: PosFloat = Field(default=0.25, description="attitude slope of s_a, 1/s (paper: 0.25)")
    K_v: PosFloat = Field(default=15.0, description="feedback on s_p, N·s/m (paper: 15)")
    K_omega: PosFloat = Field(default=15.0, description="feedback on s_a, N·m·s (paper: 15)")
    K_i: list[NonNegFloat] = Field(default=[100, 100, 100, 100, 100, 100, 1], min_length=7, max_length=7,
                                   description="adaptation gains of (J11, J22, J33, J12, J13, J23, m) (paper's values)")
    K_f: NonNegFloat = Field(default=0.8, description="adaptation gain of the force disturbance (paper: 0.8)")
    K_tau: NonNegFloat = Field(default=0.8, description="adaptation gain of the torque disturbance (paper: 0.8)")
    disturbance_bound: list[PosFloat] = Field(default=[5.0, 5.0, 5.0, 1.0, 1.0, 1.0], min_length=6, max_length=6,
                                              description="projection bound of d̂ (force N, torque N·m; ours)")
    nominal_mass: PosFloat = Field(default=300.0, description="m̂(0), kg")
    nominal_inertia: Inertia = Field(default=[[85.0, 0.0, 0.0], [0.0, 79.0, 0.0], [0.0, 0.0, 87.0]], description="Ĵ(0), kg·m²")


@register("controller")
class ADTStandin(Controller):
    Params = ADTStandinParams
    plants = frozenset({"relative_pose"})
    description = "stand-in for Dong et al. 2016's ADT baseline (Ref. [16]): adaptive mass-inertia and disturbance estimates (ours)"

    @classmethod
    def command_shape_for(cls, plant) -> tuple[int, ...]:
        return (6,)

    def state_shapes(self) -> dict[str, tuple[int, ...]]:
        return {"theta_hat": (7,), "d_hat": (6,)}  # (J11, J22, J33, J12, J13, J23, m); (force, torque)

    def initial_state(self, meas: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        J0 = self.gains["nominal_inertia"]
        theta = np.concatenate([J0[:, [0, 1, 2, 0, 0, 1], [0, 1, 2, 1, 2, 2]], self.gains["nominal_mass"][:, None]], -1)
        return {"theta_hat": theta, "d_hat": np.zeros((len(theta), 6))}

    def _terms(self, meas: dict[str, np.ndarray], ref: dict[str, np.ndarray]):
        eq = quat_error(meas["q"], ref["q"])
        q0, qv = eq[:, :1], eq[:, 1:]
        e_p = meas["p"] - quat_rotate(quat_conjugate(eq), ref["p"])
        w, v = meas["omega"], meas["v"]
        s_p = v + self.g("K_r") * e_p
        s_a = w + self.g("K_q") * qv
        ep_dot = v - cross(w, e_p)
        qv_dot = 0.5 * (q0 * w + cross(qv, w))
        # regressors: the natural wrench of unit mass and of each inertia basis matrix, in one call
        B = len(eq)
        tiled = {k: np.repeat(x, 7, axis=0) for k, x in meas.items() if isinstance(x, np.ndarray) and len(x) == B}
        inertia = np.concatenate([_BASIS, np.zeros((1, 3, 3))])
        F, T = self.plant.natural_wrench(tiled, np.tile([[0.0]] * 6 + [[1.0]], (B, 1)), np.tile(inertia, (B, 1, 1)))
        Y_m = F.reshape(B, 7, 3)[:, 6] + self.g("K_r") * ep_dot
        Y_J = T.reshape(B, 7, 3)[:, :6] + np.einsum("kij,bj->bki", _BASIS, self.g("K_q") * qv_dot)
        return s_p, s_a, Y_m, Y_J

    def command(self, t: float, meas: dict[str, np.ndarray], ref: dict[str, np.ndarray],
                states: dict[str, np.ndarray]) -> np.ndarray:
        s_p, s_a, Y_m, Y_J = self._terms(meas, ref)
        th, d = states["theta_hat"], states["d_hat"]
        f = -th[:, 6:7] * Y_m - self.g("K_v") * s_p - d[:, :3]
        tau = -np.einsum("bk,bki->bi", th[:, :6], Y_J) - self.g("K_omega") * s_a - d[:, 3:]
        return np.concatenate([f, tau], -1)

    def derivative(self, t, meas, ref, states, applied) -> dict[str, np.ndarray]:
        s_p, s_a, Y_m, Y_J = self._terms(meas, ref)
        Ki = self.gains["K_i"]
        dth = np.concatenate([np.einsum("bki,bi->bk", Y_J, s_a), np.sum(Y_m * s_p, -1, keepdims=True)], -1) * Ki
        dd = np.concatenate([self.g("K_f") * s_p, self.g("K_tau") * s_a], -1)
        d, bound = states["d_hat"], self.gains["disturbance_bound"]
        dd = np.where((np.abs(d) >= bound) & (d * dd > 0), 0.0, dd)  # projection onto |d̂| <= bound
        return {"theta_hat": dth, "d_hat": dd}

    def signals(self, meas, ref, states) -> dict[str, np.ndarray]:
        s_p, s_a, _, _ = self._terms(meas, ref)
        return {"sliding_s": s_a, "sliding_s_dual": s_p}
