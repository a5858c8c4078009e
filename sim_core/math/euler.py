"""Euler angles of the 3-2-1 (yaw ψ, pitch θ, roll φ) sequence.

``q = q_z(ψ) ⊗ q_y(θ) ⊗ q_x(φ)`` (body → inertial). Angles are returned and taken in the
order ``[yaw, pitch, roll]`` as in Basilisk's ``euler321``. The quadrotor plant keeps its own
``Θ = [φ, θ, ψ]`` state (seed-001 §4) and converts with :func:`quat_from_euler321`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from sim_core.math.compiled import gufunc, kernel
from sim_core.math.functions import clip_scalar


@kernel
def euler321_into(q, out):
    """One member's ``[ψ, θ, φ]`` (rad) of a unit quaternion ``q`` into ``out``::

        ψ = atan2(2(q0 q3 + q1 q2), 1 - 2(q2² + q3²))
        θ = asin(clip(2(q0 q2 - q3 q1), ±1))        in [-π/2, π/2]
        φ = atan2(2(q0 q1 + q2 q3), 1 - 2(q1² + q2²))"""
    w, x, y, z = q[0], q[1], q[2], q[3]
    out[0] = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    out[1] = np.arcsin(clip_scalar(2.0 * (w * y - z * x), 1.0))
    out[2] = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))


@gufunc("(n),(m)->(m)")
def _euler321(q, three, out):
    euler321_into(q, out)


_THREE = np.zeros(3)  # gives the gufunc its output length


def euler321_from_quat(q: ArrayLike) -> NDArray[np.float64]:
    """``[ψ, θ, φ]`` (rad) of a unit quaternion (:func:`euler321_into`), over leading axes."""
    return _euler321(np.asarray(q, dtype=float), _THREE)


def quat_from_euler321(angles: ArrayLike) -> NDArray[np.float64]:
    """Quaternion of ``[ψ, θ, φ]`` (rad)."""
    a = 0.5 * np.asarray(angles, dtype=float)
    cy, sy = np.cos(a[..., 0]), np.sin(a[..., 0])
    cp, sp = np.cos(a[..., 1]), np.sin(a[..., 1])
    cr, sr = np.cos(a[..., 2]), np.sin(a[..., 2])
    q = np.empty(a.shape[:-1] + (4,))
    q[..., 0] = cy * cp * cr + sy * sp * sr
    q[..., 1] = cy * cp * sr - sy * sp * cr
    q[..., 2] = cy * sp * cr + sy * cp * sr
    q[..., 3] = sy * cp * cr - cy * sp * sr
    return q
