"""Dual numbers, dual vectors and unit dual quaternions (seed-002 §2, eqs. 1-18, 20).

Storage: a dual quaternion ``q̂ = q + ε q'`` is an array ``(..., 8)`` = ``[q, q']``; a dual
vector (motor) ``â = a + ε a'`` is ``(..., 6)`` = ``[a, a']``.

- product (13): ``q̂1 ∘ q̂2 = q1 q2 + ε (q1 q2' + q1' q2)``
- conjugate (16): ``q̂* = q* + ε q'*``
- log (18): ``ln q̂ = ln q + ε q* q'``; for a pose ``q̂ = q + ε ½ q ∘ p`` this gives
  ``2 ln q̂ = θ n + ε p``
- dual cross (15): ``â × b̂ = a × b + ε (a × b' + a' × b)``
- swap: ``(d/dε + ε)(a + ε a') = a' + ε a``
- dual inertia (20): ``M̂ â = m a' + ε J a``, ``M̂⁻¹ ŷ = J⁻¹ y' + ε y / m``
- real inner product (7): ``⟨â, b̂⟩ = a·b + a'·b'``
- corresponding product (10)-(11): ``λ̂ ⊙ â = λ a + ε λ' a'``
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from sim_core.math.functions import cross
from sim_core.math.quaternion import (
    pure,
    quat_conjugate,
    quat_log,
    quat_multiply,
)


def _split(x: ArrayLike, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    x = np.asarray(x, dtype=float)
    return x[..., :n], x[..., n:]


def dq_multiply(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Dual-quaternion product (13)."""
    a0, a1 = _split(a, 4)
    b0, b1 = _split(b, 4)
    return np.concatenate([quat_multiply(a0, b0), quat_multiply(a0, b1) + quat_multiply(a1, b0)], -1)


def dq_conjugate(a: ArrayLike) -> NDArray[np.float64]:
    """``q̂* = q* + ε q'*`` (16)."""
    a0, a1 = _split(a, 4)
    return np.concatenate([quat_conjugate(a0), quat_conjugate(a1)], -1)


def dq_from_pose(q: ArrayLike, p_body: ArrayLike) -> NDArray[np.float64]:
    """``q̂ = q + ε ½ q ∘ p`` (19) with the position ``p`` in the body (rotated) frame."""
    q = np.asarray(q, dtype=float)
    return np.concatenate([q, 0.5 * quat_multiply(q, pure(p_body))], -1)


def dq_to_pose(a: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(q, p)`` with ``p = 2 vec(q* ∘ q')`` (body-frame position)."""
    q, qd = _split(a, 4)
    return q, 2.0 * quat_multiply(quat_conjugate(q), qd)[..., 1:]


def dq_log(a: ArrayLike) -> NDArray[np.float64]:
    """Vector parts of ``ln q̂ = ln q + ε q* ∘ q'`` (18), as a dual vector ``(..., 6)``."""
    q, qd = _split(a, 4)
    return np.concatenate([quat_log(q), quat_multiply(quat_conjugate(q), qd)[..., 1:]], -1)


def dq_adjoint(a: ArrayLike, motor: ArrayLike) -> NDArray[np.float64]:
    """``q̂* ∘ ŵ ∘ q̂`` for a pure dual vector ``ŵ`` (frame change of a velocity motor)."""
    w, u = _split(motor, 3)
    wq = np.concatenate([pure(w), pure(u)], -1)
    out = dq_multiply(dq_multiply(dq_conjugate(a), wq), a)
    return np.concatenate([out[..., 1:4], out[..., 5:8]], -1)


def dual_cross(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """``â × b̂ = a × b + ε (a × b' + a' × b)`` (15)."""
    a0, a1 = _split(a, 3)
    b0, b1 = _split(b, 3)
    return np.concatenate([cross(a0, b0), cross(a0, b1) + cross(a1, b0)], -1)


def dual_swap(a: ArrayLike) -> NDArray[np.float64]:
    """``(d/dε + ε)(a + ε a') = a' + ε a``."""
    a0, a1 = _split(a, 3)
    return np.concatenate([a1, a0], -1)


def dual_inner(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Real inner product ``a·b + a'·b'`` (7)."""
    return np.sum(np.asarray(a, dtype=float) * np.asarray(b, dtype=float), -1)


def dual_corresponding(gain: ArrayLike, a: ArrayLike) -> NDArray[np.float64]:
    """``λ̂ ⊙ â``: real part times real part, dual times dual ((10)-(11)); ``gain`` is a dual
    vector ``(..., 6)`` of per-axis gains or a ``(..., 2)`` dual scalar."""
    gain = np.asarray(gain, dtype=float)
    a = np.asarray(a, dtype=float)
    if gain.shape[-1] == 2:
        gain = np.repeat(gain, 3, axis=-1)
    return gain * a


def dual_inertia_apply(mass: ArrayLike, inertia: ArrayLike, a: ArrayLike) -> NDArray[np.float64]:
    """``M̂ â = m a' + ε J a`` (20): velocity motor → momentum motor."""
    a0, a1 = _split(a, 3)
    m = np.asarray(mass, dtype=float)[..., None]
    return np.concatenate([m * a1, np.einsum("...ij,...j->...i", inertia, a0)], -1)


def dual_inertia_solve(mass: ArrayLike, inertia: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
    """``M̂⁻¹ ŷ = J⁻¹ y' + ε y / m``: wrench motor → acceleration motor."""
    y0, y1 = _split(y, 3)
    m = np.asarray(mass, dtype=float)[..., None]
    return np.concatenate([np.linalg.solve(inertia, y1[..., None])[..., 0], y0 / m], -1)
