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
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.controllers._euler_torque import euler_torque
from sim_core.controllers.fast_finite_time_filter import filter_rate
from sim_core.math import sig
from sim_core.math.constraint_transform import constraint_transform
from sim_core.plants.quadrotor_attitude import measured_euler_rate
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat, Vector3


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

    def _terms(self, meas, ref, nu_hat=None):
        c1, c2 = np.deg2rad(self.g("c1_deg")), np.deg2rad(self.g("c2_deg"))
        chi1, chi2 = self.g("chi1"), self.g("chi2")
        x1 = meas["euler"]
        x2 = measured_euler_rate(meas)[1]
        eps1, mu1, _ = constraint_transform(x1, c1)
        nu0 = constraint_transform(ref["euler"], c1)[0]
        e1 = eps1 - nu0
        nu1 = -(self.g("k11") * sig(e1, chi1) + self.g("k12") * sig(e1, chi2)) / mu1
        cap = self.g("rate_cap") * c2
        nu1 = np.where(cap > 0, np.clip(nu1, -cap, cap), nu1)
        eps2, mu2, sigma2 = constraint_transform(x2, c2)
        out = {"e1": e1, "nu1": nu1, "mu1": mu1, "eps2": eps2, "mu2": mu2, "sigma2": sigma2, "target": nu1 / sigma2}
        if nu_hat is not None:
            out["e_f"] = nu_hat - out["target"]
            out["nu_hat_dot"] = filter_rate(out["e_f"], chi1, chi2, self.g("tau"), self.chi3_rule)
            out["e2"] = eps2 - nu_hat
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
        k = self._terms_cached(meas, ref, states["nu_hat"])
        chi1, chi2 = self.g("chi1"), self.g("chi2")
        A = (k["nu_hat_dot"] - k["mu1"] * k["sigma2"] * k["e1"]
             - self.g("k21") * sig(k["e2"], chi1) - self.g("k22") * sig(k["e2"], chi2))
        return euler_torque(self.plant, meas, A / k["mu2"])

    def derivative(self, t, meas, ref, states, applied):
        return {"nu_hat": self._terms_cached(meas, ref, states["nu_hat"])["nu_hat_dot"]}

    def signals(self, meas, ref, states):
        if "nu_hat" not in states:
            return {}
        k = self._terms(meas, ref, states["nu_hat"])
        return {"filter_error": k["e_f"], "virtual_rate": k["nu1"], "transformed_error": np.stack([k["e1"], k["e2"]], -2)}
