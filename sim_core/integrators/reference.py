"""scipy ``solve_ivp`` (RK45, tight tolerances) over one step, as a reference integrator
for tests. Sampled quantities (held commands and noise) stay fixed within the step, as in
:func:`sim_core.integrators.rk4.rk4_step`; the batch is flattened into one ODE."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from sim_core.integrators.rk4 import Deriv


def solve_ivp_step(f: Deriv, t: float, x: np.ndarray, h: float, rtol: float, atol: float):
    shape = x.shape
    _, aux = f(t, x)

    def rhs(tt, y):
        return f(tt, y.reshape(shape))[0].ravel()

    sol = solve_ivp(rhs, (t, t + h), x.ravel(), method="RK45", rtol=rtol, atol=atol)
    return sol.y[:, -1].reshape(shape), aux
