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

from sim_core.math.compiled import kernel, part_gufunc
from sim_core.plants.quadrotor_attitude import (
    N_TRIG,
    euler_rate_matrix_dot_entries,
    euler_rate_matrix_inverse_entries,
    euler_trig_into,
    gyroscopic_of,
    mat3vec_of,
    measured_euler_rate,
)

#: the three cases above (and the no-observer case with the kinematics inverted), by code
WITH_ESTIMATE, EXACT, PLAIN, INVERT = 0, 1, 2, 3


@kernel
def euler_torque_of(mode, w, J, a, trig, x2, d_hat, d_err, d_true):
    """One member's torque for ``Θ̈ = a``, as a 3-tuple; ``mode`` one of the codes above; ``w``
    (ω), ``J`` (the inertias), ``a``, ``x2`` (Θ̇) and the observer's d̂, d̃ and the true d_ω
    (read only in their cases) 3-tuples; ``trig`` the values of ``euler_trig_into`` (a
    tuple)."""
    g = gyroscopic_of(w[0], w[1], w[2], J[0], J[1], J[2])
    if mode == WITH_ESTIMATE:
        return J[0] * (a[0] - g[0] - d_hat[0]), J[1] * (a[1] - g[1] - d_hat[1]), J[2] * (a[2] - g[2] - d_hat[2])
    if mode == PLAIN:
        return J[0] * (a[0] - g[0]), J[1] * (a[1] - g[1]), J[2] * (a[2] - g[2])
    wd_w = mat3vec_of(euler_rate_matrix_dot_entries(trig[0], trig[1], trig[3], trig[4], trig[7], x2[0], x2[1]),
                      w[0], w[1], w[2])
    r0, r1, r2 = a[0] - wd_w[0], a[1] - wd_w[1], a[2] - wd_w[2]
    if mode == EXACT:
        r0, r1, r2 = r0 + d_err[0], r1 + d_err[1], r2 + d_err[2]
    acc = mat3vec_of(euler_rate_matrix_inverse_entries(trig[0], trig[1], trig[2], trig[3]), r0, r1, r2)
    if mode == EXACT:
        acc = (acc[0] - d_true[0], acc[1] - d_true[1], acc[2] - d_true[2])
    return J[0] * (acc[0] - g[0]), J[1] * (acc[1] - g[1]), J[2] * (acc[2] - g[2])


@part_gufunc("(),(n),(n),(n),(n),(n),(n),(n),(n)->(n)")
def _euler_torque(mode, omega, Jd, accel, theta, x2, d_hat, d_err, d_true, out):
    trig = np.empty(N_TRIG)
    euler_trig_into(theta, trig)
    out[0], out[1], out[2] = euler_torque_of(
        int(mode), (omega[0], omega[1], omega[2]), (Jd[0], Jd[1], Jd[2]), (accel[0], accel[1], accel[2]),
        (trig[0], trig[1], trig[2], trig[3], trig[4], trig[5], trig[6], trig[7]), (x2[0], x2[1], x2[2]),
        (d_hat[0], d_hat[1], d_hat[2]), (d_err[0], d_err[1], d_err[2]), (d_true[0], d_true[1], d_true[2]))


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
