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

from sim_core.math import cross, quat_canonical, quat_exp, quat_multiply
from sim_core.sensors.random_streams import uniform
from sim_core.types import NonNegFloat, PosFloat

STREAM = 11


class AttitudeNoiseParams(BaseModel):
    model_config = {"extra": "forbid"}
    model: Literal["cone", "rotation"] = "rotation"
    half_angle_deg: NonNegFloat = Field(default=0.05, description="cone half-angle β, degrees")
    period: Optional[PosFloat] = Field(default=None, description="resampling period, s (null: every step)")
    enabled: bool = True


def _cap_direction(u_cos: np.ndarray, u_az: np.ndarray, beta: float, axis: np.ndarray) -> np.ndarray:
    """Unit vectors uniform on the cap of half-angle β around ``axis`` (..., 3)."""
    cb = 1.0 - u_cos * (1.0 - np.cos(beta))
    sb = np.sqrt(np.maximum(0.0, 1.0 - cb**2))
    ref = np.where(np.abs(axis[..., :1]) < 0.9, np.array([1.0, 0, 0]), np.array([0, 1.0, 0]))
    a = cross(axis, ref)
    a /= np.linalg.norm(a, axis=-1, keepdims=True)
    b = cross(axis, a)
    phi = 2.0 * np.pi * u_az
    return cb[..., None] * axis + sb[..., None] * (np.cos(phi)[..., None] * a + np.sin(phi)[..., None] * b)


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
        if self.model == "rotation":
            z = 2.0 * u[..., 2] - 1.0
            az = 2.0 * np.pi * u[..., 3]
            r = np.sqrt(np.maximum(0.0, 1.0 - z**2))
            axis = np.stack([r * np.cos(az), r * np.sin(az), z], -1)
            ang = np.arccos(1.0 - u[..., 0] * (1.0 - np.cos(self.beta)))
            return quat_multiply(q, quat_exp(0.5 * ang[..., None] * axis))
        qc = quat_canonical(q)
        s = np.linalg.norm(qc[..., 1:], axis=-1, keepdims=True)
        safe = s > 1e-12
        e = qc[..., 1:] / np.where(safe, s, 1.0)
        e = np.where(safe, e, np.array([1.0, 0, 0]))
        e2 = _cap_direction(u[..., 0], u[..., 1], self.beta, e)
        out = np.concatenate([qc[..., :1], s * e2], -1)
        return np.where(safe, out, qc)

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
