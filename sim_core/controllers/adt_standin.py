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
law sees neither the faults nor the true mass and inertia. One member's law is one kernel
(:func:`adt_into`), which the batched methods call through a generalized ufunc and the
compiled loop calls directly.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller, along
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.functions import cross3
from sim_core.math.quaternion import quat_error_into, quat_rotate_into
from sim_core.plants.relative_pose import natural_wrench_into
from sim_core.registry import ComponentParams, register
from sim_core.types import Inertia, NonNegFloat, PosFloat

@kernel
def adt_into(q, p, w, v, nu, q_ref, p_ref, theta, d_hat, g, bound, a, e, mu, out, s_p, s_a, dth, dd, W, Y, C):
    """One member's ADT stand-in: the sliding variables into ``s_p``, ``s_a``, the command into
    ``out`` (force, then torque) and the estimates' rates into ``dth`` (θ̂: J11, J22, J33, J12,
    J13, J23, m) and ``dd`` (d̂, projected onto ``|d̂| <= bound``). ``g``: K_r, K_q, K_v, K_ω,
    K_f, K_τ, K_i (7); ``W`` (4, 4), ``Y`` (10, 3), ``C`` (3, 3): scratch."""
    K_r, K_q, K_v, K_w, K_f, K_t = g[0], g[1], g[2], g[3], g[4], g[5]
    eq, e_p, F, T = W[0], W[1], W[2], W[3]
    quat_error_into(q, q_ref, eq)
    q0 = eq[0]
    eq[1], eq[2], eq[3] = -eq[1], -eq[2], -eq[3]
    quat_rotate_into(eq, p_ref, e_p)
    eq[1], eq[2], eq[3] = -eq[1], -eq[2], -eq[3]
    x0, x1, x2 = cross3(eq[1], eq[2], eq[3], w[0], w[1], w[2])
    qv_dot = (0.5 * (q0 * w[0] + x0), 0.5 * (q0 * w[1] + x1), 0.5 * (q0 * w[2] + x2))
    for i in range(3):
        e_p[i] = p[i] - e_p[i]
        s_p[i] = v[i] + K_r * e_p[i]
        s_a[i] = w[i] + K_q * eq[1 + i]
    x0, x1, x2 = cross3(w[0], w[1], w[2], e_p[0], e_p[1], e_p[2])
    ep_dot = (v[0] - x0, v[1] - x1, v[2] - x2)
    # regressors: the natural wrench of unit mass (Y_m) and of each inertia basis matrix (Y_k)
    J = Y[7:10]  # the inertia basis matrix E_k, zero between uses
    for i in range(3):
        for k in range(3):
            J[i, k] = 0.0
    natural_wrench_into(q, p, w, v, nu, a, e, mu, 1.0, J, F, T, C)
    for i in range(3):
        Y[6, i] = F[i] + K_r * ep_dot[i]
    for k in range(6):
        r, c = _BASIS_ENTRY[k]
        J[r, c] = J[c, r] = 1.0
        natural_wrench_into(q, p, w, v, nu, a, e, mu, 0.0, J, F, T, C)
        kq0, kq1, kq2 = K_q * qv_dot[0], K_q * qv_dot[1], K_q * qv_dot[2]
        for i in range(3):  # T_0(E_k) + E_k K_q q̇_ev
            Y[k, i] = T[i] + (J[i, 0] * kq0 + J[i, 1] * kq1 + J[i, 2] * kq2)
        J[r, c] = J[c, r] = 0.0
    for i in range(3):
        tau = 0.0
        for k in range(6):
            tau += theta[k] * Y[k, i]
        out[i] = -theta[6] * Y[6, i] - K_v * s_p[i] - d_hat[i]
        out[3 + i] = -tau - K_w * s_a[i] - d_hat[3 + i]
    for k in range(6):
        dth[k] = (Y[k, 0] * s_a[0] + Y[k, 1] * s_a[1] + Y[k, 2] * s_a[2]) * g[6 + k]
    dth[6] = (Y[6, 0] * s_p[0] + Y[6, 1] * s_p[1] + Y[6, 2] * s_p[2]) * g[12]
    for i in range(3):
        dd[i] = K_f * s_p[i]
        dd[3 + i] = K_t * s_a[i]
    for i in range(6):  # projection onto |d̂| <= bound
        if abs(d_hat[i]) >= bound[i] and d_hat[i] * dd[i] > 0:
            dd[i] = 0.0


#: (row, column) of each symmetric inertia basis matrix E_k, in θ's order
_BASIS_ENTRY = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))


@part_gufunc("(k),(m),(m),(m),(),(k),(m),(t),(l),(g),(l),(),(),()->(l),(m),(m),(t),(l)")
def _adt(q, p, w, v, nu, q_ref, p_ref, theta, d_hat, g, bound, a, e, mu, out, s_p, s_a, dth, dd):
    adt_into(q, p, w, v, nu, q_ref, p_ref, theta, d_hat, g, bound, a, e, mu, out, s_p, s_a, dth, dd,
             np.empty((4, 4)), np.empty((10, 3)), np.empty((3, 3)))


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

    def _evaluate(self, meas, ref, states):
        """The command, sliding variables and estimates' rates of every member (:func:`adt_into`)."""
        G = self.gains
        g = np.concatenate([np.stack([G[k] for k in ("K_r", "K_q", "K_v", "K_omega", "K_f", "K_tau")], axis=1),
                            G["K_i"]], axis=1)
        pl = self.plant
        x = meas["q"].ndim - 2  # a time axis after the members (recorded signals)
        return _adt(meas["q"], meas["p"], meas["omega"], meas["v"], meas["nu"][..., 0], along(ref["q"], x),
                    along(ref["p"], x), states["theta_hat"], states["d_hat"], along(g, x),
                    along(G["disturbance_bound"], x), along(pl.a, x), along(pl.e, x), along(pl.mu[:, 0], x))

    def command(self, t: float, meas: dict[str, np.ndarray], ref: dict[str, np.ndarray],
                states: dict[str, np.ndarray]) -> np.ndarray:
        return self._evaluate(meas, ref, states)[0]

    def derivative(self, t, meas, ref, states, applied) -> dict[str, np.ndarray]:
        _, _, _, dth, dd = self._evaluate(meas, ref, states)
        return {"theta_hat": dth, "d_hat": dd}

    def signals(self, meas, ref, states) -> dict[str, np.ndarray]:
        _, s_p, s_a, _, _ = self._evaluate(meas, ref, states)
        return {"sliding_s": s_a, "sliding_s_dual": s_p}
