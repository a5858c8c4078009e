"""Live switches, their event record, replay from events, and divergence reporting."""

import numpy as np
import pytest

from sim_core.scenario import apply_overrides
from sim_core.simulation import Simulation


@pytest.fixture
def slew(scenario_doc):
    return apply_overrides(scenario_doc("demos/spacecraft_slew"), {"integrator.duration": 6.0})


def test_switches_listed(slew):
    sim = Simulation.from_document(slew)
    sw = sim.switches()
    for key in ("controller", "controller.kp", "faults.wheel_x_weak.enabled", "sensors.attitude_noise.enabled",
                "disturbance.enabled", "controller_options.basilisk_mrp.K"):
        assert key in sw


def test_switch_changes_run_and_is_recorded_then_replays(slew):
    sim = Simulation.from_document(slew)
    sim.step(200)
    sim.set_switch("controller", "basilisk_mrp")
    sim.step(100)
    sim.set_switch("faults.wheel_x_weak.enabled", True)
    sim.set_switch("controller_options.basilisk_mrp.P", 30.0)
    live = sim.run()
    assert [(round(t, 6), p) for t, p, _ in live.events] == [
        (2.0, "controller"), (3.0, "faults.wheel_x_weak.enabled"), (3.0, "controller_options.basilisk_mrp.P")]
    plain = Simulation.from_document(slew).run()
    assert np.abs(plain.final("q") - live.final("q")).max() > 1e-3
    # the same scenario with the events as a timeline reproduces the live run exactly
    timeline = [{"t": t, "path": p, "value": v} for t, p, v in live.events]
    replay = Simulation.from_document(apply_overrides(slew, {"events": timeline})).run()
    np.testing.assert_array_equal(replay.final("q"), live.final("q"))
    np.testing.assert_array_equal(replay.signals["torque"][:, -1], live.signals["torque"][:, -1])


def test_bad_switch_is_a_clear_error(slew):
    sim = Simulation.from_document(slew)
    with pytest.raises(ValueError, match="unknown controller 'pid'"):
        sim.set_switch("controller", "pid")
    with pytest.raises(ValueError, match="no fault named 'nope'"):
        sim.set_switch("faults.nope.enabled", True)
    with pytest.raises(ValueError, match="has no gain 'zz'"):
        sim.set_switch("controller.zz", 1.0)
    with pytest.raises(ValueError, match="finite"):
        sim.set_switch("sensors.attitude_noise.half_angle_deg", float("inf"))
    assert sim.events == []


def test_fault_semantics(slew):
    doc = apply_overrides(slew, {"faults": [
        {"name": "stuck_y", "kind": "stuck", "channels": [1], "value": 0.3, "onset": 1.0},
        {"name": "dead_z", "kind": "outage", "channels": [2], "onset": 2.0},
        {"name": "half_x", "kind": "loss_of_effectiveness", "channels": [0], "value": 0.5, "onset": 0.0},
    ], "actuators.lag_time_constant": 0.0})
    res = Simulation.from_document(doc).run()
    t, out, cmd = res.t, res.signals["actuator_output"][0], res.signals["command"][0]
    assert np.all(out[t >= 1.0, 1] == 0.3)
    assert np.all(out[t >= 2.0, 2] == 0.0)
    assert np.any(out[t < 1.0, 1] != 0.3)
    np.testing.assert_allclose(out[:, 0], 0.5 * np.clip(cmd[:, 0], -1, 1))


def test_divergence_names_signal_and_time(scenario_doc):
    doc = apply_overrides(scenario_doc("peers/basilisk_mrp_feedback"),
                          {"controller.K": 1e6, "controller.P": 0.0, "integrator.duration": 5.0})
    res = Simulation.from_document(doc, members=3, seed=1).run()
    assert res.status == "diverged"
    m = res.members[0]
    assert m.status == "diverged" and m.signal.startswith("plant.") and 0 < m.time < 5.0
    assert all(np.isfinite(v).all() for v in res.signals.values())


def test_formation_link_fault_slows_sync(scenario_doc):
    doc = apply_overrides(scenario_doc("demos/formation_sync"), {"integrator.duration": 60.0})
    a = Simulation.from_document(doc).run()
    sim = Simulation.from_document(doc)
    sim.set_switch("graph.edge.0.1", 0.0)
    sim.set_switch("graph.edge.0.3", 0.0)  # SC1, the only one seeing the reference, is cut off
    b = sim.run()
    err_a = a.signals["attitude_error_angle"][0, -1, 1:].max()
    err_b = b.signals["attitude_error_angle"][0, -1, 1:].max()
    assert err_b > 3 * err_a


def test_noise_model_switch(slew):
    doc = apply_overrides(slew, {"sensors.attitude_noise.enabled": True, "sensors.attitude_noise.half_angle_deg": 0.5,
                                 "integrator.duration": 1.0})
    a = Simulation.from_document(doc)
    assert a.switches()["sensors.attitude_noise.model"] == "rotation"
    a.set_switch("sensors.attitude_noise.model", "cone")
    ra = a.run()
    b = Simulation.from_document(apply_overrides(doc, {"sensors.attitude_noise.model": "cone"})).run()
    np.testing.assert_array_equal(ra.signals["q_measured"], b.signals["q_measured"])
    with pytest.raises(ValueError, match="expected 'cone' or 'rotation'"):
        a.set_switch("sensors.attitude_noise.model", "gaussian")
