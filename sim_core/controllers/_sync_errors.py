"""Error variables of seed-003 §1.3, for one spacecraft or a formation (not a component).

Station keeping (19)-(21): ``δq_j = q*⁻¹ ⊗ q_j``, ``Ω_j = R̄(δq_j) ω*``, ``δω_j = ω_j - Ω_j``.
Formation keeping (25)-(26): ``q_jn = q_n⁻¹ ⊗ q_j``, ``ω_jn = ω_j - R̄(q_jn) ω_n``, with
``R̄(q) = R(q)ᵀ`` the paper's inertial-to-body matrix. Signs are never canonicalised: the
laws use vector parts, and flipping a sign would change them discontinuously (research §8).
"""

from __future__ import annotations

import numpy as np

from sim_core.math import cross, quat_conjugate, quat_multiply, quat_rotate


def station_errors(q: np.ndarray, w: np.ndarray, q_ref: np.ndarray, w_ref: np.ndarray):
    """``δq``, ``Ω``, ``δω`` (shapes of q, w; refs broadcast)."""
    dq = quat_multiply(quat_conjugate(q_ref), q)
    Om = quat_rotate(quat_conjugate(dq), w_ref)
    return dq, Om, w - Om


def pair_errors(q: np.ndarray, w: np.ndarray):
    """``q_jn`` and ``ω_jn`` for every ordered pair, as ``(B, N, N, 4)`` and ``(B, N, N, 3)``."""
    qj, qn = q[:, :, None, :], q[:, None, :, :]
    q_jn = quat_multiply(quat_conjugate(qn), qj)
    w_jn = w[:, :, None, :] - quat_rotate(quat_conjugate(q_jn), np.broadcast_to(w[:, None, :, :], q_jn.shape[:-1] + (3,)))
    return q_jn, w_jn


def feedforward(J: np.ndarray, Om: np.ndarray) -> np.ndarray:
    """``Ω × J Ω`` (zero for the paper's ω* = 0)."""
    return cross(Om, np.einsum("...ij,...j->...i", J, Om))
