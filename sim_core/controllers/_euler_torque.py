"""Body torque that gives a desired Euler-angle acceleration ``Θ̈ = a`` on the quadrotor,
shared by the seed-001 law and our backstepping baseline. Three cases, by what the active
observer put in the measurement (seed-001 §4.3, eq. 40 lumps everything but g(ω) into d)::

    d̂ from the disturbance observer:     u = J (a - g(ω) - d̂)                       (25)
    exact-derivative observer (oracle):   u = J [W⁻¹(a + d̃ - Ẇω) - g(ω) - d_ω]
    no observer:                          u = J (a - g(ω))        (d̂ = 0; or, with
                                          invert_kinematics, J [W⁻¹(a - Ẇω) - g(ω)])

In the exact case the observer's d̂ equals the true lumped disturbance less its own error
d̃ = γ1 η_e2; since that disturbance contains the control itself (R(Θ) J⁻¹ u), the law's
``hu + g + d̂ = a`` is solved for u in closed form, which is what an exact derivative of
the measured rate gives in continuous time (research §4.3, the "ideal" loop of §10).
"""

from __future__ import annotations

import numpy as np

from sim_core.math.compiled import gufunc, kernel
from sim_core.plants.quadrotor_attitude import (
    N_TRIG,
    euler_rate_matrix_dot_of,
    euler_rate_matrix_inverse_of,
    euler_trig_into,
    gyroscopic_into,
    mat3vec_into,
    measured_euler_rate,
)

#: the three cases above (and the no-observer case with the kinematics inverted), by code
WITH_ESTIMATE, EXACT, PLAIN, INVERT = 0, 1, 2, 3


@kernel
def euler_torque_into(mode, omega, Jd, accel, trig, x2, d_hat, d_err, d_true, out, M, rhs, wdot):
    """One member's torque for ``Θ̈ = accel`` into ``out``; ``mode`` one of the codes above,
    ``trig`` the sines and cosines of Θ (``euler_trig_into``), ``d_hat``, ``d_err``,
    ``d_true`` the observer's d̂, d̃ and the true d_ω (read only in their cases); ``M``
    (3×3), ``rhs`` and ``wdot`` are scratch."""
    gyroscopic_into(omega, Jd, out)  # out holds g(ω) until the last line
    if mode == WITH_ESTIMATE:
        for i in range(3):
            out[i] = Jd[i] * (accel[i] - out[i] - d_hat[i])
    elif mode == PLAIN:
        for i in range(3):
            out[i] = Jd[i] * (accel[i] - out[i])
    else:
        euler_rate_matrix_dot_of(trig, x2, M)
        mat3vec_into(M, omega, rhs)
        for i in range(3):
            rhs[i] = accel[i] - rhs[i]
            if mode == EXACT:
                rhs[i] = rhs[i] + d_err[i]
        euler_rate_matrix_inverse_of(trig, M)
        mat3vec_into(M, rhs, wdot)
        for i in range(3):
            if mode == EXACT:
                wdot[i] = wdot[i] - d_true[i]
            out[i] = Jd[i] * (wdot[i] - out[i])


@gufunc("(),(n),(n),(n),(n),(n),(n),(n),(n)->(n)")
def _euler_torque(mode, omega, Jd, accel, theta, x2, d_hat, d_err, d_true, out):
    trig = np.empty(N_TRIG)
    euler_trig_into(theta, trig)
    euler_torque_into(int(mode), omega, Jd, accel, trig, x2, d_hat, d_err, d_true, out, np.empty((3, 3)),
                      np.empty(3), np.empty(3))


def euler_torque(plant, meas: dict[str, np.ndarray], accel: np.ndarray, invert_kinematics: bool = False) -> np.ndarray:
    w = meas["omega"]
    zero = np.zeros_like(w)
    if "disturbance_hat" in meas:
        mode = WITH_ESTIMATE
    elif "disturbance_error" in meas:
        mode = EXACT
    else:
        mode = INVERT if invert_kinematics else PLAIN
    x2 = measured_euler_rate(meas)[1]
    return _euler_torque(float(mode), w, plant.Jd, accel, meas["euler"], x2, meas.get("disturbance_hat", zero),
                         meas.get("disturbance_error", zero), meas.get("disturbance_true", zero))
