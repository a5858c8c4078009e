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

from sim_core.math import sig

Chi3Rule = Literal["printed", "floor_chi1", "none"]


def chi3_exponent(e_f: np.ndarray, chi1, chi2, rule: Chi3Rule = "printed") -> np.ndarray:
    """χ3 of eq. (24) (or its regularisation)."""
    a = np.abs(e_f)
    chi3 = np.where(a < 1.0, np.minimum(a, chi1), np.maximum(a, chi2))
    if rule == "floor_chi1":
        chi3 = np.maximum(chi3, chi1)
    return chi3


def filter_rate(e_f: np.ndarray, chi1, chi2, tau, rule: Chi3Rule = "printed") -> np.ndarray:
    """ν̂̇1, the right-hand side of eq. (23)."""
    total = sig(e_f, chi1) + sig(e_f, chi2)
    if rule != "none":
        total = total + sig(e_f, chi3_exponent(e_f, chi1, chi2, rule))
    return -total / tau
