"""Classical fixed-step Runge-Kutta 4 on a batched state ``x`` of shape ``(B, n)``::

    k1 = f(t, x),  k2 = f(t + h/2, x + h/2 k1),  k3 = f(t + h/2, x + h/2 k2),  k4 = f(t + h, x + h k3)
    x⁺ = x + h/6 (k1 + 2 k2 + 2 k3 + k4)

``f`` returns ``(ẋ, aux)``; the auxiliary signals of the first stage (the values at ``t``)
are returned for recording.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

Deriv = Callable[[float, np.ndarray], tuple[np.ndarray, Any]]


def rk4_step(f: Deriv, t: float, x: np.ndarray, h: float) -> tuple[np.ndarray, Any]:
    k1, aux = f(t, x)
    k2, _ = f(t + 0.5 * h, x + 0.5 * h * k1)
    k3, _ = f(t + 0.5 * h, x + 0.5 * h * k2)
    k4, _ = f(t + h, x + h * k3)
    return x + (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4), aux
