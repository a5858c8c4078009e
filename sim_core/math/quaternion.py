"""Scalar-first Hamilton quaternions ``q = [q0, qv]``, batched over leading axes.

Product (seed-000 §1, seed-002 eq. 14)::

    p ⊗ q = [p0 q0 - pv·qv,  p0 qv + q0 pv + pv × qv]

Kinematics (seed-000 eq. 7): ``q̇ = ½ q ⊗ [0, ω] = ½ E(q) ω`` with ω the body rate in body
axes, so ``q`` maps body vectors to inertial ones. The error of ``q`` relative to a
reference ``q_r`` is ``q_e = q_r* ⊗ q`` (body relative to reference frame).
Log/exp (seed-002 eq. 17): ``ln q = [0, (θ/2) n]`` for ``q = [cos θ/2, n sin θ/2]``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from sim_core.math.compiled import gufunc, kernel
from sim_core.math.functions import cross, cross3

_EPS = 1e-12


def pure(v: ArrayLike) -> NDArray[np.float64]:
    """The pure quaternion ``[0, v]``."""
    v = np.asarray(v, dtype=float)
    return np.concatenate([np.zeros(v.shape[:-1] + (1,)), v], -1)


@kernel
def hamilton(p0, p1, p2, p3, q0, q1, q2, q3):
    """``p ⊗ q`` of two quaternions given by their components, as a tuple (the one product
    that :func:`quat_multiply`, :func:`quat_error` and :func:`quat_kinematics` share)."""
    return (p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3,
            p0 * q1 + q0 * p1 + p2 * q3 - p3 * q2,
            p0 * q2 + q0 * p2 + p3 * q1 - p1 * q3,
            p0 * q3 + q0 * p3 + p1 * q2 - p2 * q1)


@kernel
def quat_multiply_into(p, q, out):
    """One member's ``p ⊗ q`` into ``out`` (which may be neither ``p`` nor ``q``)."""
    out[0], out[1], out[2], out[3] = hamilton(p[0], p[1], p[2], p[3], q[0], q[1], q[2], q[3])


@gufunc("(n),(n)->(n)")
def quat_multiply(p, q, out):
    """Hamilton product ``p ⊗ q``; shapes broadcast, last axis 4."""
    quat_multiply_into(p, q, out)


def quat_conjugate(q: ArrayLike) -> NDArray[np.float64]:
    """``q* = [q0, -qv]`` (the inverse of a unit quaternion)."""
    q = np.asarray(q, dtype=float)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


@kernel
def quat_normalize_into(q, out):
    """One member's ``q / |q|`` into ``out`` (may be ``q``); a zero quaternion stays zero."""
    n = np.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    if n < _EPS:
        n = 1.0
    for i in range(4):
        out[i] = q[i] / n


@gufunc("(n)->(n)")
def quat_normalize(q, out):
    """``q / |q|``. A zero quaternion stays zero (callers validate against it upstream)."""
    quat_normalize_into(q, out)


def quat_canonical(q: ArrayLike) -> NDArray[np.float64]:
    """The representative with ``q0 >= 0`` (same rotation)."""
    q = np.asarray(q, dtype=float)
    return np.where(q[..., :1] < 0, -q, q)


@kernel
def quat_rotate_into(q, v, out):
    """One member's ``vec(q ⊗ [0, v] ⊗ q*)`` into ``out``: ``v + q0 t + qv × t``, ``t = 2 qv × v``."""
    c0, c1, c2 = cross3(q[1], q[2], q[3], v[0], v[1], v[2])
    t0, t1, t2 = 2.0 * c0, 2.0 * c1, 2.0 * c2
    c0, c1, c2 = cross3(q[1], q[2], q[3], t0, t1, t2)
    out[0] = v[0] + q[0] * t0 + c0
    out[1] = v[1] + q[0] * t1 + c1
    out[2] = v[2] + q[0] * t2 + c2


@gufunc("(n),(m)->(m)")
def quat_rotate(q, v, out):
    """``vec(q ⊗ [0, v] ⊗ q*)``: body components → inertial components."""
    quat_rotate_into(q, v, out)


@kernel
def quat_error_into(q, q_ref, out):
    """One member's ``q_ref* ⊗ q``, canonical (``q_e0 >= 0``), into ``out``."""
    e0, e1, e2, e3 = hamilton(q_ref[0], -q_ref[1], -q_ref[2], -q_ref[3], q[0], q[1], q[2], q[3])
    s = -1.0 if e0 < 0 else 1.0
    out[0], out[1], out[2], out[3] = s * e0, s * e1, s * e2, s * e3


@gufunc("(n),(n)->(n)")
def quat_error(q, q_ref, out):
    """Attitude error ``q_e = q_ref* ⊗ q``, canonical (``q_e0 >= 0``)."""
    quat_error_into(q, q_ref, out)


@kernel
def quat_exp_into(v, out):
    """One member's ``exp([0, v]) = [cos|v|, sin|v| v/|v|]`` into ``out`` (4 values; the
    series ``1 - |v|²/6`` for ``sin|v|/|v|`` below ``|v| = 1e-8``)."""
    a = np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    sinc = 1.0 - a * a / 6.0 if a < 1e-8 else np.sin(a) / a
    out[0] = np.cos(a)
    for i in range(3):
        out[i + 1] = sinc * v[i]


@gufunc("(m),(n)->(n)")
def _quat_exp(v, like, out):
    quat_exp_into(v, out)


_Q4 = np.zeros(4)
_V3 = np.zeros(3)  # gives a 3-vector output its core dimension


def quat_exp(v: ArrayLike) -> NDArray[np.float64]:
    """``exp([0, v]) = [cos|v|, sin|v| v/|v|]`` (so ``quat_exp(θ n / 2)`` is a rotation by θ)."""
    return _quat_exp(np.asarray(v, dtype=float), _Q4)


def quat_log(q: ArrayLike) -> NDArray[np.float64]:
    """Vector part of ``ln q = [0, arccos(q0)/sqrt(1-q0²) qv]`` (seed-002 eq. 17), i.e. ``θ n / 2``
    with θ in ``[0, 2π]``; the identity maps to zero."""
    q = np.asarray(q, dtype=float)
    q0 = np.clip(q[..., :1], -1.0, 1.0)
    qv = q[..., 1:]
    s = np.linalg.norm(qv, axis=-1, keepdims=True)
    ang = np.arctan2(s, q0)
    factor = np.where(s < 1e-8, 1.0 / np.where(np.abs(q0) < _EPS, 1.0, q0), ang / np.where(s < 1e-8, 1.0, s))
    return factor * qv


def quat_from_rotvec(phi: ArrayLike) -> NDArray[np.float64]:
    """Quaternion of the rotation vector ``φ = θ n`` (angle θ about axis n)."""
    return quat_exp(0.5 * np.asarray(phi, dtype=float))


@kernel
def quat_to_rotvec_into(q, out):
    """One member's rotation vector ``θ n``, θ in ``[0, π]``, into ``out``: ``2 ln`` of the
    canonical ``q`` (:func:`quat_log` of :func:`quat_canonical`, step by step)."""
    sg = -1.0 if q[0] < 0 else 1.0
    q0 = min(max(sg * q[0], -1.0), 1.0)
    v0, v1, v2 = sg * q[1], sg * q[2], sg * q[3]
    s = np.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    f = 1.0 / (1.0 if abs(q0) < _EPS else q0) if s < 1e-8 else np.arctan2(s, q0) / s
    out[0], out[1], out[2] = 2.0 * (f * v0), 2.0 * (f * v1), 2.0 * (f * v2)


@gufunc("(n),(m)->(m)")
def _quat_to_rotvec(q, like, out):
    quat_to_rotvec_into(q, out)


def quat_to_rotvec(q: ArrayLike) -> NDArray[np.float64]:
    """Rotation vector ``θ n`` with θ in ``[0, π]`` (shortest rotation; :func:`quat_to_rotvec_into`)."""
    return _quat_to_rotvec(np.asarray(q, dtype=float), _V3)


@kernel
def quat_angle_of(q) -> float:
    """Rotation angle in ``[0, π]`` of one member's ``q``: ``2 atan2(|qv|, |q0|)``."""
    return 2.0 * np.arctan2(np.sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]), abs(q[0]))


@gufunc("(n)->()")
def _quat_angle(q, out):
    out[0] = quat_angle_of(q)


def quat_angle(q: ArrayLike) -> NDArray[np.float64]:
    """Rotation angle in ``[0, π]`` of ``q`` (:func:`quat_angle_of`), over leading axes."""
    return _quat_angle(np.asarray(q, dtype=float))


@kernel
def quat_kinematics_into(q, w, out):
    """One member's ``q̇ = ½ q ⊗ [0, ω]`` into ``out``."""
    d0, d1, d2, d3 = hamilton(q[0], q[1], q[2], q[3], 0.0, w[0], w[1], w[2])
    out[0], out[1], out[2], out[3] = 0.5 * d0, 0.5 * d1, 0.5 * d2, 0.5 * d3


@gufunc("(n),(m)->(n)")
def quat_kinematics(q, omega, out):
    """``q̇ = ½ q ⊗ [0, ω] = ½ [-q_vᵀω, q0 ω + q_v × ω]`` (seed-000 eq. 7)."""
    quat_kinematics_into(q, omega, out)


def quat_from_scalar_last(q: ArrayLike) -> NDArray[np.float64]:
    """``[x, y, z, w]`` (scalar last, e.g. seed-003) → ``[w, x, y, z]``."""
    q = np.asarray(q, dtype=float)
    return np.concatenate([q[..., 3:], q[..., :3]], -1)


def quat_to_scalar_last(q: ArrayLike) -> NDArray[np.float64]:
    """``[w, x, y, z]`` → ``[x, y, z, w]``."""
    q = np.asarray(q, dtype=float)
    return np.concatenate([q[..., 1:], q[..., :1]], -1)


def E_bar_T(q: ArrayLike, v: ArrayLike) -> NDArray[np.float64]:
    """``Ē(q)ᵀ v`` with ``Ē(q) = q0 I + S(qv)`` (seed-003 eq. 11; ``q̇v = ½ Ē ω``): ``q0 v - qv × v``."""
    q = np.asarray(q, dtype=float)
    return q[..., :1] * v - cross(q[..., 1:], v)
