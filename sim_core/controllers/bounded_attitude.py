"""Bounded attitude laws for one spacecraft of Mehrabian & Khorasani (2015) (seed-003 §2.1-2.2).

With rate feedback, Lemma IV.1, eq. (29)::

    u = -α [δq̄ + β Sat(δω)] + Ω × J Ω

Without rate feedback, Lemma V.1, eq. (34), through the filter ``z`` whose derivative is a
dirty derivative of δq̄::

    ż = γ (δq̄ - z),   u = -α [δq̄ + β Ē(δq)ᵀ Sat(ż)] + Ω × J Ω

``Sat(x) = clip(slope x, -1, 1)`` per component (eq. 44, slope 5). Per axis
``|u_r| <= α (1 + β)`` for (29).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.controllers._sync_errors import feedforward, station_errors
from sim_core.math import E_bar_T, sat_linear
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat, Vector3


class BoundedAttitudeParams(ComponentParams):
    kind: Literal["bounded_attitude"] = "bounded_attitude"
    alpha: PosFloat = Field(default=0.5, description="Δ = α I")
    beta: PosFloat = 1.0
    slope: PosFloat = Field(default=5.0, description="slope of Sat (eq. 44)")
    rate_feedback: bool = Field(default=True, description="(29) with measured rates; false: (34) with the filter z")
    gamma: PosFloat = Field(default=20.0, description="filter gain γ of (34)")
    z0: Vector3 = Field(default=[10.0, 10.0, 10.0], description="z(0) of (34)")


@register("controller")
class BoundedAttitude(Controller):
    Params = BoundedAttitudeParams
    plants = frozenset({"rigid_spacecraft"})
    description = "Mehrabian & Khorasani 2015 bounded law, (29) with or (34) without rate feedback"

    def state_shapes(self):
        return {} if self.rate_feedback else {"z": (3,)}

    def initial_state(self, meas):
        return {} if self.rate_feedback else {"z": self.gains["z0"].copy()}

    def _zdot(self, dq, states):
        return self.g("gamma") * (dq[:, 1:] - states["z"])

    def command(self, t, meas, ref, states):
        dq, Om, dw = station_errors(meas["q"], meas["omega"], ref["q"], ref["omega"])
        a, b, s = self.g("alpha"), self.g("beta"), self.g("slope")
        if self.rate_feedback:
            damp = sat_linear(dw, 1.0, s)
        else:
            damp = E_bar_T(dq, sat_linear(self._zdot(dq, states), 1.0, s))
        return -a * (dq[:, 1:] + b * damp) + feedforward(self.plant.J, Om)

    def derivative(self, t, meas, ref, states, applied):
        if self.rate_feedback:
            return {}
        dq, _, _ = station_errors(meas["q"], meas["omega"], ref["q"], ref["omega"])
        return {"z": self._zdot(dq, states)}
