"""Error variables of seed-003 §1.3, for one spacecraft or a formation (not a component).

Station keeping (19)-(21): ``δq_j = q*⁻¹ ⊗ q_j``, ``Ω_j = R̄(δq_j) ω*``, ``δω_j = ω_j - Ω_j``.
Formation keeping (25)-(26): ``q_jn = q_n⁻¹ ⊗ q_j``, ``ω_jn = ω_j - R̄(q_jn) ω_n``, with
``R̄(q) = R(q)ᵀ`` the paper's inertial-to-body matrix. Signs are never canonicalised: the
laws use vector parts, and flipping a sign would change them discontinuously (research §8).
"""

from __future__ import annotations

import numpy as np

from sim_core.math import cross, quat_conjugate, quat_multiply, quat_rotate
from sim_core.math.compiled import kernel
from sim_core.math.functions import cross3
from sim_core.math.quaternion import hamilton, quat_rotate_into


@kernel
def station_error_into(q, q_ref, w_ref, dq, Om):
    """One spacecraft's ``δq = q*⁻¹ ⊗ q`` into ``dq`` and ``Ω = R̄(δq) ω*`` into ``Om``
    (19)-(20), as :func:`station_errors`."""
    dq[0], dq[1], dq[2], dq[3] = hamilton(q_ref[0], -q_ref[1], -q_ref[2], -q_ref[3], q[0], q[1], q[2], q[3])
    dq[1], dq[2], dq[3] = -dq[1], -dq[2], -dq[3]  # R̄(δq) ω* = rotation by δq*
    quat_rotate_into(dq, w_ref, Om)
    dq[1], dq[2], dq[3] = -dq[1], -dq[2], -dq[3]


@kernel
def feedforward_of(J, Om):
    """One spacecraft's ``Ω × J Ω``, as a tuple (:func:`feedforward`)."""
    h0 = J[0, 0] * Om[0] + J[0, 1] * Om[1] + J[0, 2] * Om[2]
    h1 = J[1, 0] * Om[0] + J[1, 1] * Om[1] + J[1, 2] * Om[2]
    h2 = J[2, 0] * Om[0] + J[2, 1] * Om[1] + J[2, 2] * Om[2]
    return cross3(Om[0], Om[1], Om[2], h0, h1, h2)


def station_errors(q: np.ndarray, w: np.ndarray, q_ref: np.ndarray, w_ref: np.ndarray):
    """``δq``, ``Ω``, ``δω`` (shapes of q, w; refs broadcast)."""
    dq = quat_multiply(quat_conjugate(q_ref), q)
    Om = quat_rotate(quat_conjugate(dq), w_ref)
    return dq, Om, w - Om


def pair_errors(q: np.ndarray, w: np.ndarray):
    """``q_jn`` and ``ω_jn`` for every ordered pair, as ``(..., N, N, 4)`` and ``(..., N, N, 3)``
    from ``q`` (..., N, 4) and ``ω`` (..., N, 3) (members first, then any time axis)."""
    qj, qn = q[..., :, None, :], q[..., None, :, :]
    q_jn = quat_multiply(quat_conjugate(qn), qj)
    w_jn = w[..., :, None, :] - quat_rotate(quat_conjugate(q_jn),
                                            np.broadcast_to(w[..., None, :, :], q_jn.shape[:-1] + (3,)))
    return q_jn, w_jn


def feedforward(J: np.ndarray, Om: np.ndarray) -> np.ndarray:
    """``Ω × J Ω`` (zero for the paper's ω* = 0)."""
    return cross(Om, np.einsum("...ij,...j->...i", J, Om))
