"""The exponential, the natural logarithm, the sine and the cosine written so that a compiled
loop over members can evaluate four of them at once (AVX2 lanes): branch-free, from the bits of the argument, with
no call into the C library (a library call is one argument at a time and stops LLVM from
vectorising the loop around it).

Both follow fdlibm's reductions and polynomials (``e_exp.c``, ``e_log.c``)::

    exp(x) = 2^k exp(r),  k = round(x / ln 2),  r = x - k ln 2 (in two parts, hi - lo)
             exp(r) = 1 - ((lo - r c/(2 - c)) - hi),  c = r - r²(P1 + r²(P2 + … P5))
    log(x) = k ln 2 + log(1 + f),  x = 2^k (1 + f),  √2/2 ≤ 1 + f < √2
             log(1 + f) = f - f²/2 + s (f²/2 + R(s²)),  s = f / (2 + f)

and stay within 1 ulp of the exact value (``tests/test_math.py`` checks them against
60-digit decimal arithmetic). The differences from fdlibm are ours and only about what AVX2
can do: the integer k is carried as a double and turned into the bits of 2^k by adding
1.5·2^52 (AVX2 has no 64-bit integer-to-float conversion), 2^k is applied as two factors so
that exp's results between 2^-1074 and 2^-1022 (subnormal) and up to the overflow need no
branch, and the special values (0, negative, ±inf, nan) are selected at the end instead of
returned early. ``exp`` returns inf past about 709.78 and 0 below about -745.13, as the
library does.

Sine and cosine follow fdlibm's ``e_rem_pio2.c`` (x = n π/2 + y, π/2 in three parts) and
``k_sin.c``/``k_cos.c`` (polynomials on [-π/4, π/4]); :func:`lane_sin_cos` documents what
is ours.

Used by the laws that raise several errors to fractional powers at every stage (seed-001's
constrained backstepping and its filter), where the compiled loop evaluates several members'
axes together (:mod:`sim_core.loops.quadrotor_attitude`), and by the quadrotor's Euler
kinematics (W(Θ) and its kin, :func:`sim_core.plants.quadrotor_attitude.euler_trig_into`),
whose sines and cosines that loop takes for a block of members at once.
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic

from sim_core.math.compiled import kernel


@intrinsic
def _bits_of(typingctx, x):
    """The IEEE-754 bits of a double, as an int64 (a reinterpretation, no conversion)."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


@intrinsic
def _double_of(typingctx, bits):
    """The double whose IEEE-754 bits are the int64 ``bits``."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


_LN2_HI = 6.93147180369123816490e-01
_LN2_LO = 1.90821492927058770002e-10
_INV_LN2 = 1.44269504088896338700e00
_P1 = 1.66666666666666019037e-01
_P2 = -2.77777777770155933842e-03
_P3 = 6.61375632143793436117e-05
_P4 = -1.65339022054652515390e-06
_P5 = 4.13813679705723846039e-08
_LG1 = 6.666666666666735130e-01
_LG2 = 3.999999999940941908e-01
_LG3 = 2.857142874366239149e-01
_LG4 = 2.222219843214978396e-01
_LG5 = 1.818357216161805012e-01
_LG6 = 1.531383769920937332e-01
_LG7 = 1.479819860511658591e-01
#: 1.5·2^52: adding it to a double of magnitude below 2^51 rounds it to an integer held in
#: the low bits of the sum's mantissa
_SHIFT = 6755399441055744.0
_TWO52 = 4503599627370496.0
_TWO54 = 1.8014398509481984e16
_TINY = 2.2250738585072014e-308  # the smallest normal double
#: fdlibm's split point: a mantissa above √2 is halved and the exponent raised by one
_SPLIT = 0x3FE6A09E
_MANTISSA = 0x000FFFFFFFFFFFFF


@kernel
def _pow2(k):
    """2^k for an integral double ``k``, |k| <= 1022."""
    return _double_of((_bits_of(k + _SHIFT) - _bits_of(_SHIFT) + 1023) << 52)


@kernel
def lane_exp(x):
    """e^x of one double (see the module docstring)."""
    xc = min(max(x, -1000.0), 1000.0)  # past ±1000 the result is 0 or inf either way
    k = (xc * _INV_LN2 + _SHIFT) - _SHIFT
    hi = xc - k * _LN2_HI
    lo = k * _LN2_LO
    r = hi - lo
    t = r * r
    c = r - t * (_P1 + t * (_P2 + t * (_P3 + t * (_P4 + t * _P5))))
    y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi)
    k1 = (k * 0.5 + _SHIFT) - _SHIFT
    y = y * _pow2(k1) * _pow2(k - k1)
    return y if x == x else x


@kernel
def lane_log(x):
    """ln x of one double (see the module docstring): -inf at 0, nan below 0, inf at inf."""
    sub = x < _TINY
    xs = x * _TWO54 if sub else x  # a subnormal, scaled into the normal range
    t = _bits_of(xs) + ((0x3FF00000 - _SPLIT) << 32)
    m = _double_of((t & _MANTISSA) + (_SPLIT << 32))  # 1 + f in [√2/2, √2)
    k = _double_of((t >> 52) | (0x433 << 52)) - _TWO52 - (1023.0 + (54.0 if sub else 0.0))
    f = m - 1.0
    s = f / (2.0 + f)
    z = s * s
    w = z * z
    R = z * (_LG1 + w * (_LG3 + w * (_LG5 + w * _LG7))) + w * (_LG2 + w * (_LG4 + w * _LG6))
    hfsq = 0.5 * f * f
    y = k * _LN2_HI - ((hfsq - (s * (hfsq + R) + k * _LN2_LO)) - f)
    y = -np.inf if x == 0.0 else y
    y = np.nan if x < 0.0 else y
    return x if (x != x or x == np.inf) else y


# sin and cos: fdlibm's reduction by π/2 (e_rem_pio2.c, π/2 in three 33-bit parts and their
# tails) and its kernels on [-π/4, π/4] (k_sin.c, k_cos.c)
_INV_PIO2 = 6.36619772367581382433e-01
_PIO2_1 = 1.57079632673412561417e00
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_2T = 2.02226624879595063154e-21
_PIO2_3 = 2.02226624871116645580e-21
_PIO2_3T = 8.47842766036889956997e-32
_S1 = -1.66666666666666324348e-01
_S2 = 8.33333333332248946124e-03
_S3 = -1.98412698298579493134e-04
_S4 = 2.75573137070700676789e-06
_S5 = -2.50507602534068634195e-08
_S6 = 1.58969099521155010221e-10
_C1 = 4.16666666666666019037e-02
_C2 = -1.38888888888741095749e-03
_C3 = 2.48015872894767294178e-05
_C4 = -2.75573143513906633035e-07
_C5 = 2.08757232129817482790e-09
_C6 = -1.13596475577881948265e-11
#: |x| up to which :func:`lane_sin_cos` reduces exactly enough (2^19 π/2: the multiple of
#: π/2 times each 33-bit part of π/2 stays exact); beyond it, and for inf or nan,
#: :func:`sin_cos` asks the C library
SIN_COS_MAX = 823549.6


@kernel
def _reduction_step(t, fn, part, tail):
    """A further step of fdlibm's reduction (e_rem_pio2.c): ``t`` less ``fn`` times the next
    33-bit part of π/2, and that subtraction's rounding error with the part's tail."""
    w = fn * part
    r = t - w
    return r, fn * tail - ((t - r) - w)


@kernel
def lane_sin_cos(x):
    """``(sin x, cos x)`` for ``|x| <=`` :data:`SIN_COS_MAX`, branch-free (see the module
    docstring): ``x = n π/2 + y0 + y1``, then fdlibm's kernels of ``y0 + y1`` and a quadrant
    chosen by selects. fdlibm takes the second and third steps of the reduction only when the
    first one cancels; here every argument takes all three (ours: one path for every lane,
    and never less accurate). Outside that range the result is meaningless (nan for inf and
    nan): use :func:`sin_cos`."""
    fn = (x * _INV_PIO2 + _SHIFT) - _SHIFT  # n, rounded to the nearest
    r, w = _reduction_step(x - fn * _PIO2_1, fn, _PIO2_2, _PIO2_2T)
    r, w = _reduction_step(r, fn, _PIO2_3, _PIO2_3T)
    y0 = r - w
    y1 = (r - y0) - w
    z = y0 * y0
    v = z * y0
    sr = _S2 + z * (_S3 + z * _S4) + z * (z * z) * (_S5 + z * _S6)
    s = y0 - ((z * (0.5 * y1 - v * sr) - y1) - v * _S1)
    w = z * z
    cr = z * (_C1 + z * (_C2 + z * _C3)) + w * w * (_C4 + z * (_C5 + z * _C6))
    hz = 0.5 * z
    w = 1.0 - hz
    c = w + (((1.0 - w) - hz) + (z * cr - y0 * y1))
    q = fn - 4.0 * np.floor(0.25 * fn)  # n mod 4
    sin = s if q == 0.0 else (c if q == 1.0 else (-s if q == 2.0 else -c))
    cos = c if q == 0.0 else (-s if q == 1.0 else (-c if q == 2.0 else s))
    return sin, cos


@kernel
def sin_cos(x):
    """``(sin x, cos x)`` of any double: :func:`lane_sin_cos` within its range, else the C
    library's (one scalar; a loop over lanes calls :func:`lane_sin_cos` and mends the rare
    lanes outside its range after, as :func:`sin_cos_lanes` does)."""
    if abs(x) <= SIN_COS_MAX:
        return lane_sin_cos(x)
    return np.sin(x), np.cos(x)


@kernel
def sin_cos_lanes(n, a, s, c):
    """``s[j], c[j] = sin a[j], cos a[j]`` for ``j < n``: one vectorised pass of
    :func:`lane_sin_cos`, then the C library for the lanes outside its range."""
    for j in range(n):
        s[j], c[j] = lane_sin_cos(a[j])
    for j in range(n):
        if not abs(a[j]) <= SIN_COS_MAX:
            s[j], c[j] = np.sin(a[j]), np.cos(a[j])
