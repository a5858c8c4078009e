"""Dong, Hu & Ma (2016): claims, and the t = 0 values of research §8.5 (algebra, errors,
sliding variables, leader state, nominal gravity)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from tests.helpers import verify_rows

from sim_core.math import euler321_from_quat, quat_conjugate, quat_error, quat_rotate, quat_to_rotvec
from sim_core.simulation import Simulation


@pytest.fixture(scope="module")
def rows():
    return verify_rows("dong2016")


def test_every_claim_is_as_declared(rows):
    assert [(r["claim"], r["status"]) for r in rows if not r["ok"]] == []
    assert sum(r["kind"] == "reproduces" for r in rows) >= 4
    by = {r["claim"]: r for r in rows}
    assert 200 < by["R1"]["measured"] < 400 and 250 < by["R3"]["measured"] < 400
    assert by["R2"]["measured"] < 400
    # comparisons with the ADF/ADT stand-ins are never reproductions
    assert all(r["kind"] in ("modified", "known-mismatch") for r in rows if "standin" in r["metric"])
    assert {r["claim"] for r in rows if "standin" in r["metric"]} >= {"R7-rapidity-adf", "R7-rapidity-adt", "R7-path-adf", "R7-path-adt"}


def test_initial_values_match_the_reconstruction(scenario_doc):
    sim = Simulation.from_document(scenario_doc("dong2016/dff"))
    sig = sim.signals_now()
    q = sig["q"][0]
    np.testing.assert_allclose(q, [0.62450487, 0.50000390, 0.51960405, 0.30000234], atol=1e-8)
    np.testing.assert_allclose(sig["dual_part"][0], [19.4902, -1.3430, -16.1126, -10.4266], atol=1e-4)
    e_xi = quat_to_rotvec(quat_error(q, np.array([1.0, 0, 0, 0])))
    np.testing.assert_allclose(e_xi, [1.14761, 1.19259, 0.68856], atol=1e-5)
    np.testing.assert_allclose(quat_rotate(quat_conjugate(q), [0, -10.0, 0]), [-8.94314, -3.19989, 3.12745], atol=1e-5)
    np.testing.assert_allclose(sig["sliding_s"][0], [0.0109613, 0.0112459, 0.0077976], atol=1e-7)
    np.testing.assert_allclose(sig["sliding_s_dual"][0], [-0.148894, -0.389600, -0.166946], atol=1e-6)
    np.testing.assert_allclose(euler321_from_quat(q)[::-1], [1.6135, 0.3565, 1.2673], atol=1e-4)
    r_l, w_l, wd_l, v_l, vd_l, nud = sim.plant.leader(np.radians([10.0]))
    np.testing.assert_allclose(w_l[0, 2], 1.121564e-3, rtol=1e-6)
    np.testing.assert_allclose(wd_l[0, 2], -8.5686e-9, rtol=1e-4)
    np.testing.assert_allclose(v_l[0], [26.2124, 7696.2205, 0], atol=1e-3)
    np.testing.assert_allclose(vd_l[0, :2], [0.166729, -0.0293989], rtol=1e-4)
    # nominal gravity on the follower: the law's Ξ_0 with m0 = 300 kg
    s = {k[6:]: v for k, v in sim.layout.unpack(sim.x).items() if k.startswith("plant.")}
    F0, _ = sim.plant.natural_wrench(s, np.array([[300.0]]), np.diag([85.0, 79.0, 87.0])[None])
    from sim_core.math import dcm_from_quat

    C = dcm_from_quat(q).T
    r_f = C @ np.array([7000e3 * (1 - 0.02**2) / (1 + 0.02 * np.cos(np.radians(10))), 0, 0]) + s["p"][0]
    f_g0 = -3.986004e14 * 300 * r_f / np.linalg.norm(r_f) ** 3
    np.testing.assert_allclose(f_g0, [-711.1, -368.0, -2410.0], atol=0.5)
    assert np.isfinite(F0).all()


def test_faults_are_applied_after_saturation(scenario_doc):
    sim = Simulation.from_document(scenario_doc("dong2016/dff"))
    sig = sim.signals_now()
    cmd = sig["command"][0]
    sat = np.clip(cmd, -np.array([5, 5, 5, 1, 1, 1.0]), np.array([5, 5, 5, 1, 1, 1.0]))
    np.testing.assert_allclose(sig["actuator_output"][0], sat * [0.6, 0.8, 0.75, 0.85, 0.5, 0.6], atol=1e-12)
    assert sig["force"][0, 1] > 0 and np.all(sig["torque"][0] < 0)  # initial signs (research §12.3)
