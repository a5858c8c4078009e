"""Skew matrix and direction-cosine matrices.

``skew(a) @ b = a × b``. ``dcm_from_quat(q)`` returns ``R(q)``, the matrix that maps body
components to inertial components (``v_I = R v_B``); the paper DCM of seed-000 eq. (21),
``C(q) = (q0² - qvᵀqv) I + 2 qv qvᵀ - 2 q0 S(qv)``, is its transpose.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def skew(a: ArrayLike) -> NDArray[np.float64]:
    """Cross-product matrix ``S(a)``, shape ``(..., 3, 3)``."""
    a = np.asarray(a, dtype=float)
    x, y, w = a[..., 0], a[..., 1], a[..., 2]
    S = np.zeros(a.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2] = -w, y
    S[..., 1, 0], S[..., 1, 2] = w, -x
    S[..., 2, 0], S[..., 2, 1] = -y, x
    return S


def dcm_from_quat(q: ArrayLike) -> NDArray[np.float64]:
    """``R(q) = (q0² - qvᵀqv) I + 2 qv qvᵀ + 2 q0 S(qv)`` (body → inertial), ``(..., 3, 3)``."""
    q = np.asarray(q, dtype=float)
    q0 = q[..., 0, None, None]
    qv = q[..., 1:]
    eye = np.eye(3)
    return (
        (q0**2 - np.sum(qv * qv, -1)[..., None, None]) * eye
        + 2.0 * qv[..., :, None] * qv[..., None, :]
        + 2.0 * q0 * skew(qv)
    )


def quat_from_dcm(R: ArrayLike) -> NDArray[np.float64]:
    """Inverse of :func:`dcm_from_quat` (Shepperd's method, branch-free via the largest
    diagonal candidate), returning ``q0 >= 0``."""
    R = np.asarray(R, dtype=float)
    tr = np.trace(R, axis1=-2, axis2=-1)
    cand = np.stack(
        [1 + tr, 1 + 2 * R[..., 0, 0] - tr, 1 + 2 * R[..., 1, 1] - tr, 1 + 2 * R[..., 2, 2] - tr], -1
    )
    i = np.argmax(cand, -1)
    s = np.sqrt(np.maximum(np.take_along_axis(cand, i[..., None], -1)[..., 0], 0.0))
    s = np.where(s == 0, 1.0, s)
    w = (R[..., 2, 1] - R[..., 1, 2])
    x = (R[..., 0, 2] - R[..., 2, 0])
    y = (R[..., 1, 0] - R[..., 0, 1])
    a = (R[..., 0, 1] + R[..., 1, 0])
    b = (R[..., 0, 2] + R[..., 2, 0])
    c = (R[..., 1, 2] + R[..., 2, 1])
    rows = np.stack(
        [
            np.stack([s * s, w, x, y], -1),
            np.stack([w, s * s, a, b], -1),
            np.stack([x, a, s * s, c], -1),
            np.stack([y, b, c, s * s], -1),
        ],
        -2,
    )
    q = np.take_along_axis(rows, i[..., None, None], -2)[..., 0, :] / (2.0 * s[..., None])
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)
