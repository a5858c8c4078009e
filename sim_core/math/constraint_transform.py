"""The constraint-enforcing state transformation of Xuan-Mung et al. (2025), eqs. (16)-(19)
(seed-001 §3.1)::

    σ = c² - x²,   ε = x / σ,   μ = dε/dx = (c² + x²) / σ²

ε runs to ±∞ as x approaches ±c, so a law that keeps ε bounded keeps ``|x| < c``
(Remark 4). Elementwise; ``c`` broadcasts against ``x``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def constraint_transform(x: ArrayLike, c: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
    """``(ε, μ, σ)`` of eqs. (16)-(17) for the symmetric bound ``|x| < c``."""
    x = np.asarray(x, dtype=float)
    c2 = np.asarray(c, dtype=float) ** 2
    sigma = c2 - x * x
    return x / sigma, (c2 + x * x) / sigma**2, sigma
