"""The compiled closed loop against the Python-stepped loop on the same kernels.

Both drivers run the same scenario; the compiled one must give the same recordings,
metrics, statuses and events (to rounding: they share every kernel and the RK4 sums), and
must hand over to the Python loop whenever a switch leaves what it covers."""

import numpy as np
import pytest

from sim_core import compiled_loop
from sim_core.loops import fault_tolerant_spacecraft, rigid_spacecraft
from sim_core.scenario import apply_overrides
from sim_core.simulation import Simulation
from tests.helpers import assert_same_run, compiled_and_python

TOL = 1e-12


@pytest.fixture
def peer(scenario_doc):
    return apply_overrides(scenario_doc("peers/basilisk_mrp_feedback"), {"integrator.duration": 8.0})


def both(doc, members=1, **kw):
    return compiled_and_python(doc, members, **kw)


def assert_same(a, b):
    assert_same_run(a, b, TOL)


def test_peer_batch_matches_python_loop(peer):
    sim, fast, slow = both(peer, members=12)
    assert compiled_loop.not_covered(sim) is None
    assert_same(fast, slow)
    assert fast.signals["q"].shape == (12, 801, 4)
    # the run did move: a recording that ignored the state would also "agree"
    assert np.abs(fast.signals["q"][:, -1] - fast.signals["q"][:, 0]).max() > 0.05


def test_continuous_law_with_allocation_saturation_and_recording_stride(peer):
    doc = apply_overrides(peer, {
        "controller": {"kind": "quaternion_pd", "kp": 4.0, "kd": 9.0},
        "integrator.control_period": None,
        "integrator.record_every": 7,
        "actuators": {"allocation": [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.5, 0.5, 0.5]],
                      "distribution": [[1, 0, 0, 0.4], [0, 1, 0, 0.4], [0, 0, 1, 0.4]],
                      "saturation": [0.3, 0.3, 0.3, 0.1]},
    })
    sim, fast, slow = both(doc, members=5, record=["q", "omega", "command", "actuator_output", "torque"])
    assert compiled_loop.not_covered(sim) is None
    assert_same(fast, slow)
    # the saturation binds, so the chain is exercised, not bypassed
    assert np.isclose(np.abs(fast.signals["actuator_output"][..., :3]).max(), 0.3)


def test_divergence_freezes_the_same_member_at_the_same_step(peer):
    doc = apply_overrides(peer, {"divergence_limit": 1.5, "plant.initial.omega": [0.3, -0.2, 0.1],
                                 "controller.K": 0.0, "controller.P": 0.0})
    doc["dispersions"] = [{"path": "plant.initial.omega", "distribution": "normal", "std": 1.0}]
    _, fast, slow = both(doc, members=16)
    assert_same(fast, slow)
    diverged = [m for m in fast.members if m.status == "diverged"]
    assert 0 < len(diverged) < 16
    assert any(m.time > 0.5 for m in diverged)  # at least one crosses mid-run (torque-free tumbling)


def test_timed_events_and_a_switch_out_of_coverage(peer):
    doc = apply_overrides(peer, {
        "faults": [{"name": "x_weak", "kind": "loss_of_effectiveness", "channels": [0], "value": 0.3,
                    "enabled": False}],
        "events": [{"t": 1.005, "path": "controller.P", "value": 2.0},
                   {"t": 3.0, "path": "faults.x_weak.enabled", "value": True}],
    })
    sim = Simulation.from_document(doc, compiled=True)
    assert compiled_loop.not_covered(sim) is None
    assert compiled_loop.loop_for(sim) is rigid_spacecraft
    sim.step(400)  # 4 s: the fault is on now, so the rest runs the loop with faults
    assert compiled_loop.loop_for(sim) is fault_tolerant_spacecraft
    sim, fast, slow = both(doc)
    assert_same(fast, slow)
    # the gain event changed the run (else the check above would be vacuous)
    plain = Simulation.from_document(apply_overrides(doc, {"events": []})).run()
    assert np.abs(plain.signals["omega"][:, 150] - fast.signals["omega"][:, 150]).max() > 1e-4


def test_live_stepping_in_segments_matches(peer):
    fast = Simulation.from_document(peer, compiled=True)
    slow = Simulation.from_document(peer, compiled=False)
    for n in (1, 16, 3, 100, 16):
        fast.step(n)
        slow.step(n)
    fast.set_switch("controller.K", 3.0)
    slow.set_switch("controller.K", 3.0)
    fast.step(50)
    slow.step(50)
    assert fast.k == slow.k == 186
    np.testing.assert_allclose(fast.x, slow.x, rtol=0, atol=TOL)
    a, b = fast.signals_now(), slow.signals_now()
    for k in ("q", "omega", "torque", "command", "attitude_error_angle"):
        np.testing.assert_allclose(a[k], b[k], rtol=0, atol=TOL, err_msg=k)


@pytest.mark.parametrize("sid, override, reason", [
    ("mehrabian2015/single_sc", {"integrator.method": "solve_ivp"}, "integrator solve_ivp"),
    ("mehrabian2015/formation", {"actuators.lag_time_constant": 0.1}, "an actuator lag"),
    ("hu2011/normal", {"sensors": {"rate_gyro": {"noise_std": 0.001}}}, "a sensor model"),
])
def test_uncovered_compositions_say_why(scenario_doc, sid, override, reason):
    sim = Simulation.from_document(apply_overrides(scenario_doc(sid), override))
    assert reason in compiled_loop.not_covered(sim).split("; ")
