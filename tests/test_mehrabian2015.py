"""Mehrabian & Khorasani (2015): claims, the relative error kinematics (27), conventions,
the torque bounds at every step for every member, and the printed leader sign's divergence."""

import json
import subprocess
import sys

import numpy as np
import pytest

from tests.helpers import verify_rows

from sim_core.controllers._sync_errors import pair_errors
from sim_core.math import (
    dcm_from_quat,
    quat_conjugate,
    quat_from_scalar_last,
    quat_kinematics,
    quat_multiply,
    quat_normalize,
    quat_to_scalar_last,
    skew,
)
from sim_core.scenario import apply_overrides, variant_document
from sim_core.simulation import Simulation

rng = np.random.default_rng(3)


@pytest.fixture(scope="module")
def rows():
    return verify_rows("mehrabian2015")


def test_every_claim_is_as_declared(rows):
    assert [(r["scenario"], r["claim"], r["measured"], r["status"]) for r in rows if not r["ok"]] == []
    assert sum(r["kind"] == "reproduces" for r in rows) >= 25
    by = {(r["scenario"], r["claim"]): r for r in rows}
    assert by[("mehrabian2015_monte_carlo", "V-437")]["kind"] == "known-mismatch"
    # every one of P1-P5 is banded, at a factor 4, for the four schemes of Tables II-III
    bands = [r for r in rows if r["claim"].startswith("band-")]
    assert len(bands) == 20 and {r["tolerance"] for r in bands} == {4.0}
    for r in bands:  # a miss is a known mismatch that says by how much
        assert r["holds"] == (r["kind"] != "known-mismatch")
        if not r["holds"]:
            assert "times the paper's" in r["reason"]
    # a trend claim needs its ratio 10 % past 1: Table III's P1 (ours 0.997, the paper's 0.17) does not reproduce
    p1 = by[("mehrabian2015_monte_carlo", "III-P1")]
    assert p1["kind"] == "known-mismatch" and 0.9 < p1["measured"] < 1.1
    # Table IV: without rate feedback every metric is worse
    for i in range(1, 6):
        assert by[("mehrabian2015_monte_carlo", f"IV-P{i}")]["measured"] > 1.0


def test_relative_error_kinematics_eq27():
    """q̇_jn = ½ E(q_jn) ω_jn with ω_jn = ω_j - R̄(q_jn) ω_n (finite differences)."""
    B = 40
    q = quat_normalize(rng.standard_normal((B, 2, 4)))
    w = rng.standard_normal((B, 2, 3))
    q_jn, w_jn = pair_errors(q, w)
    h = 1e-6
    qd = quat_kinematics(q, w)
    fd = (pair_errors(q + h * qd, w)[0] - pair_errors(q - h * qd, w)[0]) / (2 * h)
    np.testing.assert_allclose(fd[:, 0, 1], quat_kinematics(q_jn[:, 0, 1], w_jn[:, 0, 1]), atol=1e-8)


def test_convention_conversions_round_trip():
    q = quat_normalize(rng.standard_normal((50, 4)))
    np.testing.assert_array_equal(quat_from_scalar_last(quat_to_scalar_last(q)), q)
    # the paper's product matrix Q(p) (scalar last) is the Hamilton product
    p, r = q[:25], q[25:]
    ps, rs = quat_to_scalar_last(p), quat_to_scalar_last(r)
    pv, p4 = ps[:, :3], ps[:, 3:]
    Ebar = p4[:, :, None] * np.eye(3) + skew(pv)
    Q = np.concatenate([np.concatenate([Ebar, pv[:, :, None]], 2),
                        np.concatenate([-pv[:, None, :], p4[:, :, None]], 2)], 1)
    np.testing.assert_allclose(quat_from_scalar_last(np.einsum("bij,bj->bi", Q, rs)), quat_multiply(p, r), atol=1e-14)
    # the paper's R̄(q) (inertial → body, eq. 9) is the transpose of ours
    q4, qv = ps[:, 3:, None], pv
    Rbar = (q4**2 - np.sum(qv**2, 1)[:, None, None]) * np.eye(3) + 2 * qv[:, :, None] * qv[:, None, :] - 2 * q4 * skew(qv)
    np.testing.assert_allclose(Rbar, np.swapaxes(dcm_from_quat(p), 1, 2), atol=1e-14)
    np.testing.assert_allclose(quat_multiply(quat_conjugate(p), p)[:, 0], 1.0)


@pytest.mark.parametrize("variant, leader, follower", [("set1_rate", 80.0, 60.0), ("set2_velocity_free", 8.0, 6.0)])
def test_torque_bounds_hold_for_every_member_at_every_step(scenario_doc, variant, leader, follower):
    doc = variant_document(scenario_doc("mehrabian2015/monte_carlo"), variant)
    doc = apply_overrides(doc, {"integrator.duration": 30.0, "integrator.record_every": 1, "record": ["torque"], "metrics": []})
    res = Simulation.from_document(doc, members=10, seed=4).run()
    u = np.abs(res.signals["torque"])  # (members, time, agents, 3)
    assert u.shape[:3] == (10, 601, 4)
    assert u[:, :, 0].max() <= leader + 1e-9
    assert u[:, :, 1:].max() <= follower + 1e-9
    assert u[:, :, 1:].max() > 0.5 * follower  # the bound is approached, so the check bites


def test_printed_leader_sign_diverges(scenario_doc):
    doc = variant_document(scenario_doc("mehrabian2015/formation"), "set2_rate")
    doc = apply_overrides(doc, {"controller.leader_sign": "printed", "integrator.duration": 200.0, "metrics": []})
    res = Simulation.from_document(doc).run()
    assert np.linalg.norm(res.signals["omega"][0, -1], axis=-1).max() > 10.0
    fixed = Simulation.from_document(apply_overrides(doc, {"controller.leader_sign": "fixed"})).run()
    assert np.linalg.norm(fixed.signals["omega"][0, -1], axis=-1).max() < 0.1
