"""The dual-quaternion relative 6-DOF plant against an independent inertial simulation:
leader and follower as two-body point masses, follower attitude with gravity-gradient torque,
integrated by scipy in inertial axes; the relative pose is formed afterwards."""

import numpy as np
from scipy.integrate import solve_ivp

from sim_core.math import dcm_from_quat, quat_canonical, quat_conjugate, quat_from_dcm, quat_kinematics, quat_multiply
from sim_core.plants.relative_pose import MU_EARTH
from sim_core.scenario import validate
from sim_core.simulation import Simulation

A, E, NU0 = 6.878e6, 0.05, np.radians(10.0)
M, J = 100.0, np.array([[22.0, 0.5, 0], [0.5, 20, 0.2], [0, 0.2, 23]])
Q0 = np.array([0.96, 0.2, -0.15, 0.1]) / np.linalg.norm([0.96, 0.2, -0.15, 0.1])
P0, W0, V0 = np.array([10.0, -4.0, 2.0]), np.array([0.002, -0.001, 0.003]), np.array([0.01, 0.02, -0.005])
T = 600.0


def hill_frame(r, v):
    x = r / np.linalg.norm(r)
    z = np.cross(r, v)
    z /= np.linalg.norm(z)
    return np.stack([x, np.cross(z, x), z], -1)  # columns: body axes in inertial


def inertial_truth():
    slr = A * (1 - E**2)
    r0 = slr / (1 + E * np.cos(NU0))
    nud = np.sqrt(MU_EARTH / slr**3) * (1 + E * np.cos(NU0)) ** 2
    rd = np.sqrt(MU_EARTH / slr) * E * np.sin(NU0)
    rl = r0 * np.array([np.cos(NU0), np.sin(NU0), 0.0])
    R_l = np.stack([[np.cos(NU0), np.sin(NU0), 0], [-np.sin(NU0), np.cos(NU0), 0], [0, 0, 1.0]], -1)
    vl = R_l @ np.array([rd, r0 * nud, 0.0])
    w_l_hill = np.array([0, 0, nud])
    q_l = quat_from_dcm(R_l)
    q_f = quat_multiply(q_l, Q0)
    R_f = dcm_from_quat(q_f)
    C = R_f.T @ R_l  # leader axes → follower axes
    rf = rl + R_f @ P0
    w_f = W0 + C @ w_l_hill
    vf = R_f @ (V0 + C @ (R_l.T @ vl) + np.cross(C @ w_l_hill, P0))

    def rhs(t, y):
        rl, vl, rf, vf, q, w = y[0:3], y[3:6], y[6:9], y[9:12], y[12:16], y[16:19]
        R = dcm_from_quat(q)
        rb = R.T @ rf
        tau = 3 * MU_EARTH / np.linalg.norm(rb) ** 5 * np.cross(rb, J @ rb)
        return np.concatenate([vl, -MU_EARTH * rl / np.linalg.norm(rl) ** 3, vf, -MU_EARTH * rf / np.linalg.norm(rf) ** 3,
                               quat_kinematics(q, w), np.linalg.solve(J, tau - np.cross(w, J @ w))])

    sol = solve_ivp(rhs, (0, T), np.concatenate([rl, vl, rf, vf, q_f, w_f]), rtol=1e-12, atol=1e-9, method="DOP853")
    y = sol.y[:, -1]
    R_l = hill_frame(y[0:3], y[3:6])
    q_f = y[12:16] / np.linalg.norm(y[12:16])
    q_fl = quat_canonical(quat_multiply(quat_conjugate(quat_from_dcm(R_l)), q_f))
    p = dcm_from_quat(q_f).T @ (y[6:9] - y[0:3])
    return q_fl, p


def test_relative_model_matches_inertial_truth():
    doc = {
        "name": "relative_check",
        "plant": {"kind": "relative_pose", "mass": M, "inertia": J.tolist(),
                  "leader": {"kind": "kepler", "semi_major_axis": A, "eccentricity": E, "true_anomaly_deg": 10.0},
                  "initial": {"q": Q0.tolist(), "p": P0.tolist(), "omega": W0.tolist(), "v": V0.tolist()}},
        "controller": {"kind": "pose_pd", "kp_position": 0, "kd_position": 0, "kp_attitude": 0, "kd_attitude": 0},
        "integrator": {"step": 0.25, "duration": T, "record_every": 100},
    }
    res = Simulation(validate(doc)).run()
    q_true, p_true = inertial_truth()
    assert np.linalg.norm(p_true - P0) > 5.0  # it drifted: the check is not trivial
    np.testing.assert_allclose(res.final("p")[0], p_true, atol=1e-5)
    np.testing.assert_allclose(quat_canonical(res.final("q")[0]), q_true, atol=1e-8)
