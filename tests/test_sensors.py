"""Noise models: statistics, bounds, and seeded reproducibility."""

import numpy as np

from sim_core.math import quat_angle, quat_error, quat_from_rotvec, quat_multiply, quat_conjugate
from sim_core.sensors.attitude_noise import AttitudeNoise, AttitudeNoiseParams
from sim_core.sensors.random_streams import normal, uniform
from sim_core.sensors.rate_gyro import RateGyro, RateGyroParams

members = np.arange(5000, dtype=np.uint64)


def test_counter_streams_are_uniform_independent_and_reproducible():
    u = uniform(42, members, 1, 7, 3)
    assert u.shape == (5000, 3) and u.min() >= 0 and u.max() < 1
    assert abs(u.mean() - 0.5) < 0.01 and abs(u.var() - 1 / 12) < 0.003
    assert abs(np.corrcoef(u[:, 0], u[:, 1])[0, 1]) < 0.05
    np.testing.assert_array_equal(u, uniform(42, members, 1, 7, 3))
    np.testing.assert_array_equal(u[17:18], uniform(42, members[17:18], 1, 7, 3))  # alone = in batch
    assert np.abs(u - uniform(43, members, 1, 7, 3)).max() > 0.5
    assert np.abs(u - uniform(42, members, 1, 8, 3)).max() > 0.5
    z = normal(1, members, 2, 0, 4)
    assert abs(z.mean()) < 0.03 and abs(z.std() - 1) < 0.03


def test_cone_noise_keeps_angle_and_respects_half_angle():
    beta = 0.05
    noise = AttitudeNoise(AttitudeNoiseParams(model="cone", half_angle_deg=beta))
    q = np.tile(quat_from_rotvec(np.array([0.8, -0.5, 0.3])), (5000, 1))
    qm = noise.apply(q, noise.sample(3, members, 0, q.shape))
    np.testing.assert_allclose(quat_angle(qm), quat_angle(q), atol=1e-12)  # eigenangle kept
    ax, axm = q[:, 1:] / np.linalg.norm(q[:, 1:], axis=1, keepdims=True), qm[:, 1:] / np.linalg.norm(qm[:, 1:], axis=1, keepdims=True)
    tilt = np.degrees(np.arccos(np.clip(np.sum(ax * axm, 1), -1, 1)))
    assert tilt.max() <= beta * (1 + 1e-6) and tilt.max() > 0.9 * beta
    # uniform over the cap: P(tilt < β/√2) = (1 - cos(β/√2)) / (1 - cos β) ≈ 1/2
    assert abs(np.mean(tilt < beta / np.sqrt(2)) - 0.5) < 0.03
    # at the target attitude the literal cone model does nothing (research §0 item 8)
    ident = np.tile([1.0, 0, 0, 0], (10, 1))
    np.testing.assert_array_equal(noise.apply(ident, noise.sample(3, members[:10], 0, ident.shape)), ident)


def test_rotation_noise_angle_bounded_and_not_vanishing():
    beta = 0.05
    noise = AttitudeNoise(AttitudeNoiseParams(model="rotation", half_angle_deg=beta))
    q = np.tile([1.0, 0, 0, 0], (5000, 1))
    qm = noise.apply(q, noise.sample(9, members, 0, q.shape))
    ang = np.degrees(quat_angle(quat_multiply(quat_conjugate(q), qm)))
    assert ang.max() <= beta * (1 + 1e-6) and ang.mean() > 0.5 * beta
    axes = qm[:, 1:] / np.linalg.norm(qm[:, 1:], axis=1, keepdims=True)
    assert np.abs(axes.mean(0)).max() < 0.05  # isotropic


def test_gyro_noise_and_bias():
    g = RateGyro(RateGyroParams(noise_std=0.01, bias=[0.001, 0, -0.002]))
    w = np.zeros((5000, 3))
    wm = g.apply(w, g.sample(4, members, 0, w.shape))
    np.testing.assert_allclose(wm.mean(0), [0.001, 0, -0.002], atol=5e-4)
    np.testing.assert_allclose(wm.std(0), 0.01, rtol=0.05)


def test_noisy_run_reproducible_and_seed_dependent(scenario_doc):
    from sim_core.scenario import apply_overrides
    from sim_core.simulation import Simulation

    doc = apply_overrides(scenario_doc("demos/spacecraft_slew"),
                          {"sensors.attitude_noise.enabled": True, "integrator.duration": 2.0})
    a = Simulation.from_document(doc, seed=1).run()
    b = Simulation.from_document(doc, seed=1).run()
    c = Simulation.from_document(doc, seed=2).run()
    np.testing.assert_array_equal(a.signals["q_measured"], b.signals["q_measured"])
    assert np.abs(a.signals["q_measured"] - c.signals["q_measured"]).max() > 1e-6
    # held for the 0.1 s sample period
    qm = a.signals["q_measured"][0]
    e = quat_error(qm, a.signals["q"][0])
    assert quat_angle(e).max() <= np.radians(0.05) * (1 + 1e-6)
