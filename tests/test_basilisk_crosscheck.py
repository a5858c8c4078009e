"""Physics cross-check: the project against Basilisk itself, run side by side.

Basilisk runs its own hub, simpleNav, inertial3D, attTrackingError, mrpFeedback and
extForceTorque modules (bench/peers/basilisk_mrp_feedback.py); the project runs
scenarios/peers/basilisk_mrp_feedback.yaml. Both must agree to 1e-6 in q and ω after 50 s.
"""

import json
import subprocess
import sys

import numpy as np
import pytest

from bench.peers.basilisk_mrp_feedback import run_basilisk
from sim_core.math import mrp_from_quat, quat_canonical
from sim_core.simulation import Simulation

J = np.array([[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]])
# the value Basilisk gave when the peer scenario was set up (the reference)
Q_BASILISK = np.array([0.99699485, 0.02157983, -0.04219703, 0.06127802])


@pytest.fixture(scope="module")
def nominal_peer():
    return run_basilisk(J, [0.1, -0.2, 0.3], [0.01, -0.01, 0.005], K=1.0, P=6.0, step=0.01, duration=50.0)


def test_basilisk_itself_reproduces_reference(nominal_peer):
    np.testing.assert_allclose(nominal_peer.q, Q_BASILISK, atol=1e-8)


def test_cli_run_agrees_with_basilisk(nominal_peer):
    out = subprocess.run(
        [sys.executable, "-m", "attlab.cli", "run", "peers/basilisk_mrp_feedback", "--json"],
        capture_output=True, text=True, check=True,
    )
    summary = json.loads(out.stdout)
    assert summary["status"] == "done"
    np.testing.assert_allclose(summary["final"]["q"], nominal_peer.q, atol=1e-6)
    np.testing.assert_allclose(summary["final"]["omega"], nominal_peer.omega, atol=1e-6)


def test_dispersed_members_agree_with_basilisk(scenario_doc):
    doc = scenario_doc("peers/basilisk_mrp_feedback")
    sim = Simulation.from_document(doc, members=6, seed=3)
    s0 = sim.layout_plant(sim.x)
    q0, w0 = s0["q"].copy(), s0["omega"].copy()
    res = sim.run()
    assert np.abs(q0[0] - q0[1]).max() > 1e-2  # really dispersed
    for i in range(6):
        peer = run_basilisk(J, mrp_from_quat(q0[i]), w0[i], K=1.0, P=6.0, step=0.01, duration=50.0)
        np.testing.assert_allclose(quat_canonical(res.final("q")[i]), peer.q, atol=1e-6, err_msg=f"member {i}")
        np.testing.assert_allclose(res.final("omega")[i], peer.omega, atol=1e-6, err_msg=f"member {i}")
