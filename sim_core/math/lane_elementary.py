"""The exponential and the natural logarithm written so that a compiled loop over members can
evaluate four of them at once (AVX2 lanes): branch-free, from the bits of the argument, with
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

Used by the laws that raise several errors to fractional powers at every stage (seed-001's
constrained backstepping and its filter), where the compiled loop evaluates several members'
axes together (:mod:`sim_core.loops.quadrotor_attitude`).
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
