"""Constrained finite-time backstepping of Xuan-Mung et al. (2025), eqs. (16)-(25) (seed-001
§3), per axis on x1 = Θ and x2 = Θ̇ (Euler rates, which is what the design constrains;
research §4.6)::

    ε_i = x_i/(c_i² - x_i²),  μ_i = dε_i/dx_i                        (16)-(17)
    e1 = ε1 - ν0,  ν0 = x_d1/(c1² - x_d1²)                          (18)
    ν1 = (1/μ1)(μ_d1 ẋ_d1 - k11 sig^χ1(e1) - k12 sig^χ2(e1))         (21)  (ẋ_d1 = 0: set points)
    e_f = ν̂1 - ν1/σ2,  τ ν̂̇1 = -Σ sig^χj(e_f)                        (23)-(24), fast_finite_time_filter
    e2 = ε2 - ν̂1                                                     (19)
    u = (J/μ2)[ν̂̇1 - μ2 g - μ2 d̂ - μ1σ2 e1 - k21 sig^χ1(e2) - k22 sig^χ2(e2)]   (25)

The last line is applied as ``Θ̈ = a = A/μ2`` through :mod:`._euler_torque` (d̂ from the
active disturbance observer, 0 without one). Gains default to Table 2 with the equations'
naming (k11, k12 on e1; k21, k22 on e2; research §9 A6). ν̂1(0) = ν1(0)/σ2(0) (ours: the
paper gives none, and any other start overflows the χ3 term).

``rate_cap`` (ours, research §9 A9): a saturation |ν1| <= rate_cap·c2 of the virtual control.
The printed law (rate_cap = 0) cannot follow the paper's own 25/25/30° step: ν1 asks for
180-470°/s against a 45°/s bound and the filter overflows within milliseconds. Runs with a cap
are a modified scheme and are labelled so.

The law is written once, over *lanes* (:func:`constrained_backstepping_lanes`; ours, for
speed, no change to the equations): one lane is one axis of one member, with its own state,
set point and bounds (the scalar gains are shared by the lanes of one call), and the loop
over lanes has no branch and no library call (the powers are
:func:`~sim_core.math.functions.sig_of_log` of a
:func:`~sim_core.math.lane_elementary.lane_log`), so LLVM evaluates four lanes at once. The
compiled quadrotor loop runs eight members' axes as one call; the batched function runs one
member's three axes the same way, so both give the same numbers to the bit. Those numbers
differ from the C library's ``exp`` and ``log`` by rounding only (both within 1 ulp).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.controllers._euler_torque import euler_torque
from sim_core.controllers.fast_finite_time_filter import RULES, filter_rate_of_log
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.constraint_transform import constraint_scalar
from sim_core.math.functions import BY_EITHER, BY_EXP, BY_ROOT, clip_scalar, sig_of_log
from sim_core.math.lane_elementary import lane_log
from sim_core.plants.quadrotor_attitude import measured_euler_rate, per_member
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat, Vector3


#: the law's terms, in the order :func:`constrained_backstepping_into` writes them
TERMS = ("e1", "nu1", "mu1", "eps2", "mu2", "sigma2", "target", "e_f", "nu_hat_dot", "e2", "accel")
#: each term's row in a terms array
T_E1, T_NU1, T_MU1, T_EPS2, T_MU2, T_SIGMA2, T_TARGET, T_E_F, T_NU_HAT_DOT, T_E2, T_ACCEL = range(len(TERMS))
#: the rows of a terms array: the terms, then the lanes' own scratch, ln|e1|, ln|e2| and
#: ln|e_f|, which one pass over the lanes writes and the next reads
LN_E1, LN_E2, LN_EF = len(TERMS), len(TERMS) + 1, len(TERMS) + 2
N_TERM_ROWS = len(TERMS) + 3
#: its gains in kernel order (c1, c2 in rad and rad/s, 3 values each, then the scalars)
KERNEL_GAINS = ("c1", "c2", "chi1", "chi2", "k11", "k12", "k21", "k22", "tau", "rate_cap")
#: the rows of a lanes array (:func:`constrained_backstepping_lanes`), one column per lane:
#: what differs between the axes; the scalar gains are shared by the lanes of one call
LANE_ROWS = ("x1", "x2", "x_d", "nu_hat", "c1", "c2")
X1, X2, XD, NU, C1, C2 = range(len(LANE_ROWS))
N_LANE_ROWS = len(LANE_ROWS)
#: lanes a compiled loop evaluates per pass of the vectorised loop (LLVM's four AVX2 lanes,
#: twice): a call over a multiple of it leaves no lane to the slower scalar remainder
LANE_GROUP = 8


@kernel
def set_lanes(x1, x2, x_d, nu_hat, g, L, at):
    """One member's three axes into lanes ``at`` … ``at + 2`` of ``L``: Θ, Θ̇, the set point,
    the filter state and the bounds c1, c2 of its :data:`KERNEL_GAINS` row ``g``."""
    for i in range(3):
        j = at + i
        L[X1, j], L[X2, j], L[XD, j], L[NU, j], L[C1, j], L[C2, j] = x1[i], x2[i], x_d[i], nu_hat[i], g[i], g[3 + i]


@kernel
def _lanes(j0, j1, L, chi1, chi2, k11, k12, k21, k22, tau, rate_cap, rule, T, how2):
    # Six passes over the lanes, each a short chain of operations (ours, for speed: one pass
    # per lane made a chain of three logarithms, four exponentials and a dozen divisions,
    # which the processor could not overlap across lanes; the same operations, so the same
    # numbers).
    for j in range(j0, j1):  # the constraint transforms (16)-(17), e1 and e2
        c1, c2 = L[C1, j], L[C2, j]
        eps1, mu1, _ = constraint_scalar(L[X1, j], c1)
        eps2, mu2, sigma2 = constraint_scalar(L[X2, j], c2)
        T[T_E1, j], T[T_MU1, j] = eps1 - constraint_scalar(L[XD, j], c1)[0], mu1
        T[T_EPS2, j], T[T_MU2, j], T[T_SIGMA2, j], T[T_E2, j] = eps2, mu2, sigma2, eps2 - L[NU, j]
    for j in range(j0, j1):
        T[LN_E1, j], T[LN_E2, j] = lane_log(abs(T[T_E1, j])), lane_log(abs(T[T_E2, j]))
    for j in range(j0, j1):  # the virtual control (21), the filter's target and error
        e1 = T[T_E1, j]
        a, ln = abs(e1), T[LN_E1, j]
        nu1 = -(k11 * sig_of_log(e1, a, ln, chi1, BY_EXP) + k12 * sig_of_log(e1, a, ln, chi2, how2)) / T[T_MU1, j]
        cap = rate_cap * L[C2, j]
        nu1 = clip_scalar(nu1, cap) if cap > 0 else nu1
        target = nu1 / T[T_SIGMA2, j]
        T[T_NU1, j], T[T_TARGET, j], T[T_E_F, j] = nu1, target, L[NU, j] - target
    for j in range(j0, j1):
        T[LN_EF, j] = lane_log(abs(T[T_E_F, j]))
    for j in range(j0, j1):  # the filter (23)
        e_f = T[T_E_F, j]
        T[T_NU_HAT_DOT, j] = filter_rate_of_log(e_f, abs(e_f), T[LN_EF, j], chi1, chi2, tau, rule, how2)
    for j in range(j0, j1):  # the law (25), a = A/μ2
        e2 = T[T_E2, j]
        a, ln = abs(e2), T[LN_E2, j]
        A = (T[T_NU_HAT_DOT, j] - T[T_MU1, j] * T[T_SIGMA2, j] * T[T_E1, j] - k21 * sig_of_log(e2, a, ln, chi1, BY_EXP)
             - k22 * sig_of_log(e2, a, ln, chi2, how2))
        T[T_ACCEL, j] = A / T[T_MU2, j]


@kernel
def constrained_backstepping_lanes(j0, j1, L, g, rule, T):
    """The terms of eqs. (16)-(25) for lanes ``j0 … j1-1`` of ``L`` (:data:`LANE_ROWS` by
    lane: per lane ``x1`` = Θ_i, ``x2`` = Θ̇_i, the set point, the filter state ν̂1 and the
    bounds) into the same columns of the rows of ``T`` (:data:`TERMS`, then the lanes'
    scratch: :data:`N_TERM_ROWS` rows), with the scalar
    gains of the :data:`KERNEL_GAINS` row ``g``; the term ``accel`` is the Euler
    acceleration ``a = A/μ2`` of eq. (25). χ1 < 1 is taken by its exponential; with χ2 = 1.5 (Table 2)
    the lanes run without the χ2 exponentials (:func:`sig_of_log`), which changes no value."""
    if g[7] == 1.5:
        _lanes(j0, j1, L, g[6], g[7], g[8], g[9], g[10], g[11], g[12], g[13], rule, T, BY_ROOT)
    else:
        _lanes(j0, j1, L, g[6], g[7], g[8], g[9], g[10], g[11], g[12], g[13], rule, T, BY_EITHER)


@kernel
def constrained_backstepping_into(x1, x2, x_d, nu_hat, g, rule, T, L):
    """One member's terms into the rows of ``T`` (:data:`N_TERM_ROWS`×3, :data:`TERMS`) through the lanes of
    ``L`` (scratch, 6×3): ``x1`` = Θ, ``x2`` = Θ̇, ``x_d`` the set point,
    ``nu_hat`` the filter state, ``g`` the member's :data:`KERNEL_GAINS` row."""
    set_lanes(x1, x2, x_d, nu_hat, g, L, 0)
    constrained_backstepping_lanes(0, 3, L, g, rule, T)


@part_gufunc("(n),(n),(n),(n),(k),(),(m)->(m,n)")  # compiled with the quadrotor loop, not the core
def _constrained_backstepping(x1, x2, x_d, nu_hat, g, rule, rows, T):
    constrained_backstepping_into(x1, x2, x_d, nu_hat, g, int(rule), T, np.empty((N_LANE_ROWS, 3)))


_ROWS = np.zeros(N_TERM_ROWS)  # gives the gufunc its number of rows


class ConstrainedBacksteppingParams(ComponentParams):
    kind: Literal["constrained_backstepping"] = "constrained_backstepping"
    c1_deg: Vector3 = Field(default=[36.0, 36.0, 36.0], description="attitude bound c1 (Table 2: π/5), deg")
    c2_deg: Vector3 = Field(default=[45.0, 45.0, 45.0], description="Euler-rate bound c2 (Table 2: π/4), deg/s")
    chi1: float = Field(default=0.7, gt=0.0, lt=1.0, description="χ1 in (0, 1)")
    chi2: float = Field(default=1.5, gt=1.0, le=5.0, description="χ2 > 1")
    k11: PosFloat = Field(default=1.0, description="e1, sig^χ1 term")
    k12: PosFloat = Field(default=2.0, description="e1, sig^χ2 term")
    k21: PosFloat = Field(default=10.0, description="e2, sig^χ1 term")
    k22: PosFloat = Field(default=30.0, description="e2, sig^χ2 term")
    tau: PosFloat = Field(default=0.01, description="filter constant τ, s")
    chi3_rule: Literal["printed", "floor_chi1", "none"] = Field(default="printed", description="eq. (24) or our regularisations")
    rate_cap: float = Field(default=0.0, ge=0.0, lt=1.0, description="|ν1| <= rate_cap·c2 (ours); 0 = the printed law")


@register("controller")
class ConstrainedBackstepping(Controller):
    Params = ConstrainedBacksteppingParams
    plants = frozenset({"quadrotor_attitude"})
    description = "Xuan-Mung 2025 constrained finite-time backstepping with fast filter, eqs. (16)-(25)"
    options = {"chi3_rule": ("printed", "floor_chi1", "none")}

    def state_shapes(self):
        return {"nu_hat": (3,)}

    def kernel_gains(self) -> np.ndarray:
        """``(B, 14)``: :data:`KERNEL_GAINS` per member, the bounds in radians."""
        cols = [np.deg2rad(self.gains["c1_deg"]), np.deg2rad(self.gains["c2_deg"])]
        cols += [self.gains[g][:, None] for g in KERNEL_GAINS[2:]]
        return np.concatenate(cols, axis=1)

    def _terms(self, meas, ref, nu_hat=None):
        x1 = meas["euler"]
        x2 = measured_euler_rate(meas)[1]
        g = per_member(self.kernel_gains(), x1)
        T = _constrained_backstepping(x1, x2, per_member(ref["euler"], x1), np.zeros_like(x1) if nu_hat is None else nu_hat,
                                      g, float(RULES[self.chi3_rule]), _ROWS)
        out = {k: T[..., i, :] for i, k in enumerate(TERMS)}
        if nu_hat is None:  # only ν1/σ2 (the filter's start) is wanted
            for k in ("e_f", "nu_hat_dot", "e2", "accel"):
                del out[k]
        return out

    def initial_state(self, meas):
        return {"nu_hat": self._terms(meas, self.reference)["target"]}

    def _terms_cached(self, meas, ref, nu_hat):
        key = ("_constrained_backstepping", id(self))
        hit = meas.get(key)
        if hit is None or hit[0] is not nu_hat:
            hit = (nu_hat, self._terms(meas, ref, nu_hat))
            meas[key] = hit
        return hit[1]

    def command(self, t, meas, ref, states):
        return euler_torque(self.plant, meas, self._terms_cached(meas, ref, states["nu_hat"])["accel"])

    def derivative(self, t, meas, ref, states, applied):
        return {"nu_hat": self._terms_cached(meas, ref, states["nu_hat"])["nu_hat_dot"]}

    def signals(self, meas, ref, states):
        if "nu_hat" not in states:
            return {}
        k = self._terms(meas, ref, states["nu_hat"])
        return {"filter_error": k["e_f"], "virtual_rate": k["nu1"], "transformed_error": np.stack([k["e1"], k["e2"]], -2)}
