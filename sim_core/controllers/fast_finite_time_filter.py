"""The fast-converging finite-time command filter of Xuan-Mung et al. (2025), eqs. (23)-(24)
(seed-001 §3.3). It tracks the virtual command ``ν1/σ2`` with output ``ν̂1`` and supplies
its derivative in place of the analytic one::

    e_f = ν̂1 - ν1/σ2
    τ ν̂̇1 = -sig^χ1(e_f) - sig^χ2(e_f) - sig^χ3(e_f)                  (23)
    χ3 = min(|e_f|, χ1)  if |e_f| < 1,   max(|e_f|, χ2)  otherwise      (24)

``chi3_rule`` (research §9 A5):

- ``printed``: (24) as printed. For small errors χ3 = |e_f|, so sig^χ3 tends to a relay
  sgn(e_f) of amplitude 1/τ: the loop chatters (about (1/τ)c2²J_i N·m of torque) and a
  400 Hz controller falls into a ±2° limit cycle.
- ``floor_chi1``: χ3 = max(χ3, χ1), our regularisation; no relay term.
- ``none``: no χ3 term (ours).

For |e_f| > χ2 the printed gain grows like |e_f|^|e_f|; a filter that falls behind overflows
and the member is reported diverged (the paper's step reference does this, research §9 A9).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from sim_core.math.compiled import kernel, part_gufunc
from sim_core.math.functions import BY_EITHER, BY_EXP, sig_of_log
from sim_core.math.lane_elementary import lane_log

Chi3Rule = Literal["printed", "floor_chi1", "none"]
#: the χ3 rules by the code the kernels take
RULES: dict[str, int] = {"printed": 0, "floor_chi1": 1, "none": 2}


@kernel
def chi3_scalar(e_f, chi1, chi2, rule):
    """χ3 of eq. (24) for one error (``rule``: a code of :data:`RULES`); nan stays nan."""
    a = abs(e_f)
    if a < 1.0:
        chi3 = a if (a < chi1 or a != a) else chi1
    else:
        chi3 = a if (a > chi2 or a != a) else chi2
    if rule == 1:
        chi3 = chi3 if (chi3 > chi1 or chi3 != chi3) else chi1
    return chi3


@kernel
def filter_rate_of_log(e_f, a, ln, chi1, chi2, tau, rule, how2):
    """ν̂̇1 of eq. (23) for one error from ``a = |e_f|`` and ``ln = ln|e_f|``, without a
    branch (:func:`~sim_core.math.functions.sig_of_log`, χ1 < 1 by its exponential, χ2 as
    ``how2`` says, χ3 either way: it is χ2 for 1 <= |e_f| <= χ2), so that the law's lanes
    vectorise. The rule ``none`` adds a zero for the χ3 term."""
    s1 = sig_of_log(e_f, a, ln, chi1, BY_EXP)
    s2 = sig_of_log(e_f, a, ln, chi2, how2)
    s3 = sig_of_log(e_f, a, ln, chi3_scalar(e_f, chi1, chi2, rule), BY_EITHER)
    return -(s1 + s2 + (0.0 if rule == 2 else s3)) / tau


@kernel
def filter_rate_scalar(e_f, chi1, chi2, tau, rule):
    """ν̂̇1 of eq. (23) for one error."""
    a = abs(e_f)
    return filter_rate_of_log(e_f, a, lane_log(a), chi1, chi2, tau, rule, BY_EITHER)


@part_gufunc("(),(),(),()->()")
def _chi3(e_f, chi1, chi2, rule, out):
    out[0] = chi3_scalar(e_f, chi1, chi2, int(rule))


@part_gufunc("(),(),(),(),()->()")
def _filter_rate(e_f, chi1, chi2, tau, rule, out):
    out[0] = filter_rate_scalar(e_f, chi1, chi2, tau, int(rule))


def chi3_exponent(e_f: np.ndarray, chi1, chi2, rule: Chi3Rule = "printed") -> np.ndarray:
    """χ3 of eq. (24) (or its regularisation)."""
    return _chi3(e_f, chi1, chi2, float(RULES[rule]))


def filter_rate(e_f: np.ndarray, chi1, chi2, tau, rule: Chi3Rule = "printed") -> np.ndarray:
    """ν̂̇1, the right-hand side of eq. (23)."""
    return _filter_rate(e_f, chi1, chi2, tau, float(RULES[rule]))
