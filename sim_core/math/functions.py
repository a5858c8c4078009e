"""Elementwise nonlinear functions used by the finite-time and saturated laws.

- ``sig(x, a) = |x|^a sign(x)`` (seed-000 §1, seed-001 §0, seed-002 Lemma 1), with sign(0) = 0;
  ``sig_pair`` / ``sig_triple``: one number to two or three exponents with one logarithm;
  ``sig_mirror``: one number to the exponents ``a`` and ``2 - a`` with one power;
  ``sig_of_log``: the same power without a branch or a library call, from a logarithm of
  :mod:`~sim_core.math.lane_elementary`, for laws a compiled loop evaluates in SIMD lanes.
- ``saturate(x, limit)``: per-axis clip to ``[-limit, limit]`` (actuator saturation).
- ``sat_linear(x, limit, slope)``: the clip of a linear function, ``clip(slope x, ±limit)``
  (seed-003's ``Sat``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from sim_core.math.compiled import gufunc, kernel
from sim_core.math.lane_elementary import lane_exp


def broadcast_shape(a: tuple[int, ...], b: tuple[int, ...]) -> tuple[int, ...]:
    """``np.broadcast_shapes`` with the common equal-shapes case answered first (it is on
    the hot path of every product below and numpy's general version costs microseconds)."""
    return a if a == b else np.broadcast_shapes(a, b)


def sign0(x: ArrayLike) -> NDArray[np.float64]:
    """Sign with sign(0) = 0 (numpy's own ``sign`` already does this; named for clarity)."""
    return np.sign(x)


@kernel
def sig_scalar(x: float, a: float) -> float:
    """``|x|^a sign(x)`` of one number (sign(0) = 0; nan stays nan)."""
    if x > 0.0:
        return x**a
    if x < 0.0:
        return -((-x) ** a)
    return x * 0.0


@gufunc("(),()->()")
def _sig(x, a, out):
    out[0] = sig_scalar(x, a)


@kernel
def abs_pow(ax, ln, p):
    """``|x|^p`` from ``ax = |x| > 0`` and ``ln = ln|x|``: ``exp(p ln|x|)``, except
    ``p = 1.5``, taken as ``|x| sqrt|x|`` (seed-001's χ2 = 1.5 of Table 2: a square root
    costs a fraction of an exponential, and rounds once instead of carrying the
    logarithm's error times 1.5)."""
    if p == 1.5:
        return ax * np.sqrt(ax)
    return np.exp(p * ln)


@kernel
def sig_pair(x, a, b):
    """``(sig^a(x), sig^b(x))`` of one number with one logarithm, ``|x|^p = exp(p ln|x|)``
    (:func:`abs_pow`; sign(0) = 0, nan stays nan). Seed-001's law, filter and observer
    raise each of their errors to two or three exponents per evaluation; a logarithm and
    an exponential per power cost half of a ``pow`` call each, and agree with :func:`sig`
    to about 1e-15 (relative)."""
    if x > 0.0:
        ln = np.log(x)
        return abs_pow(x, ln, a), abs_pow(x, ln, b)
    if x < 0.0:
        ax = -x
        ln = np.log(ax)
        return -abs_pow(ax, ln, a), -abs_pow(ax, ln, b)
    z = x * 0.0
    return z, z


@kernel
def sig_triple(x, a, b, c):
    """``(sig^a(x), sig^b(x), sig^c(x))`` with one logarithm (see :func:`sig_pair`)."""
    if x > 0.0:
        ln = np.log(x)
        return abs_pow(x, ln, a), abs_pow(x, ln, b), abs_pow(x, ln, c)
    if x < 0.0:
        ax = -x
        ln = np.log(ax)
        return -abs_pow(ax, ln, a), -abs_pow(ax, ln, b), -abs_pow(ax, ln, c)
    z = x * 0.0
    return z, z, z


#: how :func:`sig_of_log` takes its power: by the exponential (p is never 1.5), as |x| sqrt|x|
#: (p is 1.5 in every lane), or either, as each lane's p says
BY_EXP, BY_ROOT, BY_EITHER = 0, 1, 2


@kernel
def sig_of_log(x, ax, ln, p, how):
    """``sig^p(x)`` from ``ax = |x|`` and ``ln = ln|x|`` (:func:`~sim_core.math.lane_elementary.lane_log`),
    with no branch and no library call, so that a loop over lanes vectorises:
    ``sign(x) exp(p ln|x|)`` (:func:`~sim_core.math.lane_elementary.lane_exp`), or ``|x| sqrt|x|``
    for p = 1.5 (as :func:`abs_pow`). ``how`` (a constant of the caller's: :data:`BY_EXP`,
    :data:`BY_ROOT`, :data:`BY_EITHER`) leaves out the form a caller knows it does not need;
    a lane's value depends only on its own p. sign(0) = 0, nan stays nan."""
    lp = p * (ln if ax > 0.0 else 0.0)  # at 0, p = 0 (χ3) times ln 0 = -inf would raise "invalid"
    if how == BY_EXP:
        r = lane_exp(lp)
    elif how == BY_ROOT:
        r = ax * np.sqrt(ax)
    else:
        e = lane_exp(lp)
        q = ax * np.sqrt(ax)
        r = q if p == 1.5 else e
    s = np.copysign(r, x)
    return s if ax > 0.0 else x * 0.0


@kernel
def sig_mirror(x, a):
    """``(sig^a(x), sig^(2-a)(x))`` with one power: ``sig^(2-a)(x) = x|x| / |x|^a``
    (seed-001's observer gain (10) pairs α1 with α1' = 2 - α1; a division costs a fraction
    of the second exponential). sign(0) = 0, nan stays nan; past |x| ≈ 1e154, where ``x|x|``
    overflows, a state is diverged anyway."""
    if x > 0.0:
        s = np.exp(a * np.log(x))
        return s, x * x / s
    if x < 0.0:
        s = np.exp(a * np.log(-x))
        return -s, -(x * x) / s
    z = x * 0.0
    return z, z


def sig(x: ArrayLike, a: ArrayLike) -> NDArray[np.float64]:
    """``sig^a(x) = |x|^a sign(x)`` elementwise. ``a`` broadcasts against ``x``."""
    return _sig(x, a)


@kernel
def clip_scalar(x: float, limit: float) -> float:
    """``clip(x, -limit, limit)`` of one number (nan stays nan)."""
    if x > limit:
        return limit
    if x < -limit:
        return -limit
    return x


@gufunc("(),()->()")
def _clip(x, limit, out):
    out[0] = clip_scalar(x, limit)


def saturate(x: ArrayLike, limit: ArrayLike | None) -> NDArray[np.float64]:
    """Per-axis saturation ``clip(x, -limit, limit)``; ``limit=None`` passes ``x`` through."""
    x = np.asarray(x, dtype=float)
    if limit is None:
        return x
    return _clip(x, limit)


def sat_linear(x: ArrayLike, limit: ArrayLike, slope: ArrayLike = 1.0) -> NDArray[np.float64]:
    """Linear function clipped at ``±limit``: ``clip(slope * x, -limit, limit)``."""
    return saturate(np.asarray(slope, dtype=float) * np.asarray(x, dtype=float), limit)


@kernel
def cross3(a0, a1, a2, b0, b1, b2):
    """``a × b`` of two 3-vectors given by their components, as a tuple."""
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@kernel
def cross_into(a, b, out):
    """One member's ``a × b`` into ``out`` (which may be neither ``a`` nor ``b``)."""
    out[0], out[1], out[2] = cross3(a[0], a[1], a[2], b[0], b[1], b[2])


@gufunc("(n),(n)->(n)")
def cross(a, b, out):
    """``a × b`` over the last axis."""
    cross_into(a, b, out)


@kernel
def matvec_into(M, v, out):
    """One member's ``M v`` into ``out`` (sums in column order)."""
    for i in range(M.shape[0]):
        s = 0.0
        for j in range(M.shape[1]):
            s += M[i, j] * v[j]
        out[i] = s


@gufunc("(i,j),(j)->(i)")
def matvec(M, v, out):
    """``M v`` over the last axes (a matrix per member, or one for all)."""
    matvec_into(M, v, out)


@kernel
def solve3_into(M, b, out, LU):
    """One member's ``M⁻¹ b`` for a 3×3 ``M`` into ``out`` by Gaussian elimination with
    partial pivoting (LAPACK's ``gesv`` scheme); ``LU`` (3×3) is scratch. A singular ``M``
    gives inf/nan (caught by the divergence check)."""
    for i in range(3):
        out[i] = b[i]
        for j in range(3):
            LU[i, j] = M[i, j]
    for c in range(3):
        p = c
        for r in range(c + 1, 3):
            if abs(LU[r, c]) > abs(LU[p, c]):
                p = r
        if p != c:
            for j in range(3):
                LU[c, j], LU[p, j] = LU[p, j], LU[c, j]
            out[c], out[p] = out[p], out[c]
        for r in range(c + 1, 3):
            f = LU[r, c] / LU[c, c]
            for j in range(c + 1, 3):
                LU[r, j] -= f * LU[c, j]
            out[r] -= f * out[c]
    for i in range(2, -1, -1):
        s = out[i]
        for j in range(i + 1, 3):
            s -= LU[i, j] * out[j]
        out[i] = s / LU[i, i]


@gufunc("(i,i),(i)->(i)")
def solve3(M, b, out):
    """``M⁻¹ b`` over the last axes (3×3 ``M``, see :func:`solve3_into`)."""
    solve3_into(M, b, out, np.empty((3, 3)))
