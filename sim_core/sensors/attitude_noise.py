"""Attitude measurement noise (seed-000 §6.2).

- ``cone`` (N1, the paper's literal text): keep the eigenangle θ of ``q`` and tilt its
  eigenaxis ``e`` uniformly within a spherical cap of half-angle β around it
  (``cos β' ~ U[cos β, 1]``, azimuth ``~ U[0, 2π)``). The perturbation of ``qv`` is about
  ``|qv| β``, so it vanishes at the target attitude (research §0 item 8).
- ``rotation`` (N2): ``q_meas = q ⊗ δq`` with a uniformly random axis and an angle drawn as
  β' above: a noise floor that does not vanish.

Samples are redrawn every ``period`` seconds (each step when ``period`` is null) and held.
"""

from __future__ import annotations

from typing import Literal, Optional

import numpy as np
from pydantic import BaseModel, Field

from sim_core.math.compiled import gufunc, kernel
from sim_core.math.functions import cross3
from sim_core.math.quaternion import quat_exp_into, quat_multiply_into
from sim_core.sensors.random_streams import uniform
from sim_core.types import NonNegFloat, PosFloat

STREAM = 11


class AttitudeNoiseParams(BaseModel):
    model_config = {"extra": "forbid"}
    model: Literal["cone", "rotation"] = "rotation"
    half_angle_deg: NonNegFloat = Field(default=0.05, description="cone half-angle β, degrees")
    period: Optional[PosFloat] = Field(default=None, description="resampling period, s (null: every step)")
    enabled: bool = True


@kernel
def attitude_noise_into(rotation, beta, q, u, out, v3, dq):
    """One member's measured attitude from ``q`` and the held uniforms ``u`` (4) into
    ``out``: the ``rotation`` model (``q ⊗ δq``) when ``rotation`` is nonzero, else the
    ``cone`` model (the eigenaxis of canonical ``q`` tilted within the cap of half-angle β);
    ``v3`` (3) and ``dq`` (4) are scratch."""
    cb = 1.0 - u[0] * (1.0 - np.cos(beta))  # cos β' ~ U[cos β, 1]
    if rotation != 0.0:
        z = 2.0 * u[2] - 1.0
        az = 2.0 * np.pi * u[3]
        r = np.sqrt(max(0.0, 1.0 - z * z))
        half = 0.5 * np.arccos(cb)
        v3[0], v3[1], v3[2] = half * (r * np.cos(az)), half * (r * np.sin(az)), half * z
        quat_exp_into(v3, dq)
        quat_multiply_into(q, dq, out)
        return
    sg = -1.0 if q[0] < 0 else 1.0  # canonical q (q0 >= 0)
    q0, e0, e1, e2 = sg * q[0], sg * q[1], sg * q[2], sg * q[3]
    s = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
    if not s > 1e-12:
        out[0], out[1], out[2], out[3] = q0, e0, e1, e2
        return
    e0, e1, e2 = e0 / s, e1 / s, e2 / s
    sb = np.sqrt(max(0.0, 1.0 - cb * cb))
    if abs(e0) < 0.9:  # a, b: an orthonormal pair across the axis e
        a0, a1, a2 = cross3(e0, e1, e2, 1.0, 0.0, 0.0)
    else:
        a0, a1, a2 = cross3(e0, e1, e2, 0.0, 1.0, 0.0)
    na = np.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    a0, a1, a2 = a0 / na, a1 / na, a2 / na
    b0, b1, b2 = cross3(e0, e1, e2, a0, a1, a2)
    phi = 2.0 * np.pi * u[1]
    c, sn = np.cos(phi), np.sin(phi)
    out[0] = q0
    out[1] = s * (cb * e0 + sb * (c * a0 + sn * b0))
    out[2] = s * (cb * e1 + sb * (c * a1 + sn * b1))
    out[3] = s * (cb * e2 + sb * (c * a2 + sn * b2))


@gufunc("(n),(n),(),()->(n)")
def _attitude_noise(q, u, rotation, beta, out):
    attitude_noise_into(rotation, beta, q, u, out, np.empty(3), np.empty(4))


class AttitudeNoise:
    def __init__(self, params: AttitudeNoiseParams):
        self.model = params.model
        self.beta = np.deg2rad(params.half_angle_deg)
        self.period = params.period
        self.enabled = params.enabled

    def sample(self, seed: int, members: np.ndarray, counter: int, q_shape: tuple[int, ...]) -> np.ndarray:
        """Random inputs for one hold period: ``(B, *agents, 4)`` uniforms."""
        n = int(np.prod(q_shape[1:-1], dtype=int)) if len(q_shape) > 2 else 1
        u = uniform(seed, members, STREAM, counter, 4 * n)
        return u.reshape((len(members),) + tuple(q_shape[1:-1]) + (4,))

    def apply(self, q: np.ndarray, u: np.ndarray) -> np.ndarray:
        if not self.enabled or self.beta == 0.0:
            return q
        return _attitude_noise(q, u, 1.0 if self.model == "rotation" else 0.0, self.beta)

    def switch_table(self) -> list:
        """``sensors.attitude_noise.enabled``, ``.half_angle_deg`` and ``.model``."""
        from sim_core.switches import finite, switch

        def set_model(v):
            if v not in ("cone", "rotation"):
                raise ValueError(f"noise model {v!r}: expected 'cone' or 'rotation'")
            self.model = v

        p = "sensors.attitude_noise"
        return [
            switch(p + ".enabled", "bool", "Noise and disturbance", "attitude noise", lambda: self.enabled,
                   lambda v: setattr(self, "enabled", bool(v))),
            switch(p + ".half_angle_deg", "number", "Noise and disturbance", "noise half-angle (deg)",
                   lambda: float(np.rad2deg(self.beta)), lambda v: setattr(self, "beta", float(np.deg2rad(finite(v)))),
                   low=0.0, high=1.0),
            switch(p + ".model", "choice", "Noise and disturbance", "noise model", lambda: self.model, set_model,
                   choices=["cone", "rotation"]),
        ]
