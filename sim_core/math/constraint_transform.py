"""The constraint-enforcing state transformation of Xuan-Mung et al. (2025), eqs. (16)-(19)
(seed-001 §3.1)::

    σ = c² - x²,   ε = x / σ,   μ = dε/dx = (c² + x²) / σ²

ε runs to ±∞ as x approaches ±c, so a law that keeps ε bounded keeps ``|x| < c``
(Remark 4). Elementwise; ``c`` broadcasts against ``x``. Written once, as the scalar kernel
:func:`constraint_scalar` that the law's kernel and the batched function share.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from sim_core.math.compiled import gufunc, kernel


@kernel
def constraint_scalar(x, c):
    """``(ε, μ, σ)`` of one number ``x`` for the bound ``|x| < c``."""
    c2 = c * c
    xx = x * x
    sigma = c2 - xx
    return x / sigma, (c2 + xx) / (sigma * sigma), sigma


@gufunc("(),()->(),(),()")
def _constraint_transform(x, c, eps, mu, sigma):
    eps[0], mu[0], sigma[0] = constraint_scalar(x, c)


def constraint_transform(x: ArrayLike, c: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
    """``(ε, μ, σ)`` of eqs. (16)-(17) for the symmetric bound ``|x| < c``."""
    return _constraint_transform(np.asarray(x, dtype=float), np.asarray(c, dtype=float))
