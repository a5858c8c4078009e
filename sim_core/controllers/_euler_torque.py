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

from sim_core.plants.quadrotor_attitude import euler_rate_matrix_dot, gyroscopic, measured_euler_rate


def euler_torque(plant, meas: dict[str, np.ndarray], accel: np.ndarray, invert_kinematics: bool = False) -> np.ndarray:
    w = meas["omega"]
    Jd = plant.Jd
    g = gyroscopic(w, Jd)
    if "disturbance_hat" in meas:
        return Jd * (accel - g - meas["disturbance_hat"])
    exact = "disturbance_error" in meas
    if not (exact or invert_kinematics):
        return Jd * (accel - g)
    theta = meas["euler"]
    W, x2 = measured_euler_rate(meas)
    rhs = accel - np.einsum("bij,bj->bi", euler_rate_matrix_dot(theta, x2), w)
    if exact:
        rhs = rhs + meas["disturbance_error"]
    wdot = np.linalg.solve(W, rhs[..., None])[..., 0]
    if exact:
        wdot = wdot - meas["disturbance_true"]
    return Jd * (wdot - g)
