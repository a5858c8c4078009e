"""Modified Rodrigues parameters ``σ = qv / (1 + q0)`` with shadow-set switching.

Kinematics (Schaub & Junkins): ``σ̇ = ¼ [(1 - σᵀσ) I + 2 S(σ) + 2 σ σᵀ] ω``.
Shadow set: ``σˢ = -σ / σᵀσ``, used whenever ``|σ| > 1`` so that ``|σ| <= 1`` (rotation ≤ 180°).
Used at the edges (Basilisk's ``mrpFeedback`` peer, the Ref. [23] stand-in of seed-000).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from sim_core.math.compiled import gufunc, kernel
from sim_core.math.functions import cross


@kernel
def mrp_from_quat_into(q, out):
    """One member's ``σ = qv/(1+q0)`` on the ``q0 >= 0`` branch into ``out`` (3 values)."""
    s = -1.0 if q[0] < 0 else 1.0
    d = 1.0 + s * q[0]
    for i in range(3):
        out[i] = s * q[i + 1] / d


@gufunc("(n),(m)->(m)")
def _mrp_from_quat(q, like, out):
    mrp_from_quat_into(q, out)


def mrp_from_quat(q: ArrayLike) -> NDArray[np.float64]:
    """``σ = qv/(1+q0)`` on the ``q0 >= 0`` branch, so ``|σ| <= 1``."""
    q = np.asarray(q, dtype=float)
    return _mrp_from_quat(q, q[..., 1:])


def quat_from_mrp(s: ArrayLike) -> NDArray[np.float64]:
    """``q = [(1 - σᵀσ), 2σ] / (1 + σᵀσ)``."""
    s = np.asarray(s, dtype=float)
    s2 = np.sum(s * s, -1, keepdims=True)
    return np.concatenate([(1.0 - s2), 2.0 * s], -1) / (1.0 + s2)


def mrp_shadow(s: ArrayLike) -> NDArray[np.float64]:
    """Switch to the shadow set where ``|σ| > 1``."""
    s = np.asarray(s, dtype=float)
    s2 = np.sum(s * s, -1, keepdims=True)
    return np.where(s2 > 1.0, -s / np.where(s2 == 0, 1.0, s2), s)


def mrp_kinematics(s: ArrayLike, omega: ArrayLike) -> NDArray[np.float64]:
    """``σ̇ = B(σ) ω / 4``."""
    s = np.asarray(s, dtype=float)
    omega = np.asarray(omega, dtype=float)
    s2 = np.sum(s * s, -1, keepdims=True)
    return 0.25 * ((1.0 - s2) * omega + 2.0 * cross(s, omega) + 2.0 * s * np.sum(s * omega, -1, keepdims=True))


@kernel
def mrp_B_into(s, out):
    """One member's ``B(σ) = (1 - σᵀσ) I + 2 S(σ) + 2 σ σᵀ`` into ``out`` (3×3)."""
    c = 1.0 - (s[0] * s[0] + s[1] * s[1] + s[2] * s[2])
    for i in range(3):
        for j in range(3):
            out[i, j] = 2.0 * s[i] * s[j]
        out[i, i] += c
    out[0, 1] -= 2.0 * s[2]
    out[0, 2] += 2.0 * s[1]
    out[1, 0] += 2.0 * s[2]
    out[1, 2] -= 2.0 * s[0]
    out[2, 0] -= 2.0 * s[1]
    out[2, 1] += 2.0 * s[0]


@kernel
def mrp_B_dot_into(s, sd, out):
    """One member's time derivative of ``B(σ)`` along ``σ̇``,
    ``-2 σᵀσ̇ I + 2 S(σ̇) + 2 (σ̇ σᵀ + σ σ̇ᵀ)``, into ``out`` (3×3)."""
    c = -2.0 * (s[0] * sd[0] + s[1] * sd[1] + s[2] * sd[2])
    for i in range(3):
        for j in range(3):
            out[i, j] = 2.0 * (sd[i] * s[j] + s[i] * sd[j])
        out[i, i] += c
    out[0, 1] -= 2.0 * sd[2]
    out[0, 2] += 2.0 * sd[1]
    out[1, 0] += 2.0 * sd[2]
    out[1, 2] -= 2.0 * sd[0]
    out[2, 0] -= 2.0 * sd[1]
    out[2, 1] += 2.0 * sd[0]


@gufunc("(n)->(n,n)")
def _mrp_B(s, out):
    mrp_B_into(s, out)


@gufunc("(n),(n)->(n,n)")
def _mrp_B_dot(s, sd, out):
    mrp_B_dot_into(s, sd, out)


def mrp_B(s: ArrayLike) -> NDArray[np.float64]:
    """The matrix ``B(σ) = (1 - σᵀσ) I + 2 S(σ) + 2 σ σᵀ`` (so that σ̇ = B ω / 4)."""
    s = np.asarray(s, dtype=float)
    return _mrp_B(s)


def mrp_B_dot(s: ArrayLike, s_dot: ArrayLike) -> NDArray[np.float64]:
    """Time derivative of ``B(σ)`` along ``σ̇``: ``-2 σᵀσ̇ I + 2 S(σ̇) + 2 (σ̇ σᵀ + σ σ̇ᵀ)``."""
    s = np.asarray(s, dtype=float)
    return _mrp_B_dot(s, np.asarray(s_dot, dtype=float))
