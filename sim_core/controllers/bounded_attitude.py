"""Bounded attitude laws for one spacecraft of Mehrabian & Khorasani (2015) (seed-003 §2.1-2.2).

With rate feedback, Lemma IV.1, eq. (29)::

    u = -α [δq̄ + β Sat(δω)] + Ω × J Ω

Without rate feedback, Lemma V.1, eq. (34), through the filter ``z`` whose derivative is a
dirty derivative of δq̄::

    ż = γ (δq̄ - z),   u = -α [δq̄ + β Ē(δq)ᵀ Sat(ż)] + Ω × J Ω

``Sat(x) = clip(slope x, -1, 1)`` per component (eq. 44, slope 5). Per axis
``|u_r| <= α (1 + β)`` for (29). One member's law is one kernel
(:func:`bounded_attitude_into`), which the batched methods call through a generalized
ufunc and the compiled loop calls directly.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sim_core.controllers._base import Controller
from sim_core.controllers._sync_errors import feedforward_of, station_error_into
from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.functions import clip_scalar, cross3
from sim_core.registry import ComponentParams, register
from sim_core.types import PosFloat, Vector3


@kernel
def bounded_attitude_into(q, w, q_ref, w_ref, z, J, alpha, beta, slope, gamma, rate_feedback, out, dz, dq, Om):
    """One member's command (29) (``rate_feedback``) or (34) into ``out`` and the filter's rate
    ``ż = γ (δq̄ - z)`` into ``dz`` (34 only; ``dq`` (4), ``Om`` (3): scratch)."""
    station_error_into(q, q_ref, w_ref, dq, Om)
    f0, f1, f2 = feedforward_of(J, Om)
    if rate_feedback:  # Sat(δω)
        d0 = clip_scalar(slope * (w[0] - Om[0]), 1.0)
        d1 = clip_scalar(slope * (w[1] - Om[1]), 1.0)
        d2 = clip_scalar(slope * (w[2] - Om[2]), 1.0)
    else:  # Ē(δq)ᵀ Sat(ż)
        for i in range(3):
            dz[i] = gamma * (dq[i + 1] - z[i])
        s0, s1, s2 = clip_scalar(slope * dz[0], 1.0), clip_scalar(slope * dz[1], 1.0), clip_scalar(slope * dz[2], 1.0)
        c0, c1, c2 = cross3(dq[1], dq[2], dq[3], s0, s1, s2)
        d0, d1, d2 = dq[0] * s0 - c0, dq[0] * s1 - c1, dq[0] * s2 - c2
    out[0] = -alpha * (dq[1] + beta * d0) + f0
    out[1] = -alpha * (dq[2] + beta * d1) + f1
    out[2] = -alpha * (dq[3] + beta * d2) + f2


@part_gufunc("(n),(m),(n),(m),(m),(m,m),(),(),(),(),()->(m),(m)")
def _bounded_attitude(q, w, q_ref, w_ref, z, J, alpha, beta, slope, gamma, rate_feedback, out, dz):
    bounded_attitude_into(q, w, q_ref, w_ref, z, J, alpha, beta, slope, gamma, rate_feedback != 0.0, out, dz,
                          np.empty(4), np.empty(3))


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

    def _evaluate(self, meas, ref, states):
        g = self.gains
        z = states["z"] if not self.rate_feedback else np.zeros_like(meas["omega"])
        return _bounded_attitude(meas["q"], meas["omega"], ref["q"], ref["omega"], z, self.plant.J, g["alpha"],
                                 g["beta"], g["slope"], g["gamma"], float(self.rate_feedback))

    def command(self, t, meas, ref, states):
        return self._evaluate(meas, ref, states)[0]

    def derivative(self, t, meas, ref, states, applied):
        if self.rate_feedback:
            return {}
        return {"z": self._evaluate(meas, ref, states)[1]}
