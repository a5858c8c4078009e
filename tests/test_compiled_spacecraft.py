"""The compiled loop of the rigid spacecraft with wheels, observers, noise and lag (the Hu &
Niu 2017 compositions) against the Python-stepped loop on the same kernels.

Both drivers run the same scenario; the compiled one must give the same recordings,
metrics, statuses and events to rounding: they share every kernel, the RK4 sums and the
noise draws, so the two agree to the last bits (TOL leaves room for the compiler ordering
a few operations of the inlined kernels differently over a few hundred steps of a
finite-time law, whose fractional powers amplify ulps near zero)."""

import numpy as np
import pytest

from attlab.catalog import entries
from sim_core import compiled_loop
from sim_core.claims import variant_document
from sim_core.loops import wheeled_spacecraft
from sim_core.scenario import apply_overrides, read_document
from sim_core.simulation import Simulation
from tests.helpers import assert_same_run, compiled_and_python

TOL = 1e-9
HU = [e for e in entries() if e.id.startswith("hu2017/")]
SHORT = {"integrator.duration": 2.0}


def _doc(path, variant=None, **over):
    doc = variant_document(read_document(path), variant)
    return apply_overrides(doc, {**SHORT, **over})


def both(doc, members=1, **kw):
    return compiled_and_python(doc, members, **kw)


def assert_same(a, b):
    assert_same_run(a, b, TOL)


def assert_moved(res):
    """The run did something: the attitude turned and the observer's error moved."""
    q = res.signals["q"]
    assert np.abs(q[:, -1] - q[:, 0]).max() > 1e-3
    if "omega_error" in res.signals:
        e = np.linalg.norm(res.signals["omega_error"], axis=-1)
        assert np.abs(e[:, -1] - e[:, 0]).max() > 1e-3


def _variants():
    for e in HU:
        doc = read_document(e.path)
        for v in list(doc.get("variants", {})) or [None]:
            yield pytest.param(e.path, v, id=f"{e.id}[{v}]")


def test_every_bundled_hu2017_scenario_and_variant_is_covered():
    ids = [e.id for e in HU]
    assert {"hu2017/case_a", "hu2017/case_b", "hu2017/case_c", "hu2017/literal_gains", "hu2017/noise",
            "hu2017/sampled_0p1s"} <= set(ids)
    n = 0
    for e in HU:
        doc = read_document(e.path)
        for v in list(doc.get("variants", {})) or [None]:
            sim = Simulation.from_document(variant_document(doc, v))
            assert compiled_loop.not_covered(sim) is None, (e.id, v, compiled_loop.not_covered(sim))
            assert compiled_loop.loop_for(sim) is wheeled_spacecraft
            for name in sim.controllers:  # every controller option the lab can switch to
                sim.set_switch("controller", name)
                assert compiled_loop.not_covered(sim) is None, (e.id, v, name)
            n += 1
    assert n >= 20


@pytest.mark.parametrize("path, variant", list(_variants()))
def test_hu2017_variant_matches_python_loop(path, variant):
    doc = _doc(path, variant)
    doc["dispersions"] = [{"path": "plant.initial.omega", "distribution": "normal", "std": 0.02},
                          {"path": "plant.wheels.initial_speed", "distribution": "uniform", "low": -30.0, "high": 30.0}]
    sim, fast, slow = both(doc, members=3)
    assert compiled_loop.not_covered(sim) is None
    assert_moved(fast)
    assert_same(fast, slow)
    assert fast.signals["q"].shape[:2] == (3, 201)


@pytest.mark.parametrize("option", ["pd_like", "ref23_standin"])
@pytest.mark.parametrize("noise", [None, "cone", "rotation"])
def test_each_controller_option_with_and_without_noise(scenario_doc, option, noise):
    doc = apply_overrides(scenario_doc("hu2017/case_c"), {**SHORT, "events": [{"t": 0.505, "path": "controller",
                                                                                "value": option}]})
    if noise:
        doc["sensors"] = {"attitude_noise": {"model": noise, "half_angle_deg": 2.0, "period": 0.05}}
    rec = ["q", "omega", "omega_hat", "omega_error", "torque", "command"] + (["q_measured"] if noise else [])
    sim, fast, slow = both(doc, members=2, record=rec)
    assert_same(fast, slow)
    assert_moved(fast)
    if noise:  # the noise is in the measurement, not lost on the way
        assert np.abs(fast.signals["q_measured"] - fast.signals["q"]).max() > 1e-3


def test_noise_every_step_sampled_control_and_constant_disturbance(scenario_doc):
    doc = apply_overrides(scenario_doc("hu2017/noise"), {
        **SHORT, "integrator.control_period": 0.05, "integrator.record_every": 3,
        "sensors.attitude_noise.period": None, "sensors.attitude_noise.half_angle_deg": 1.0,
        "actuators.saturation": [0.2, 0.3, 0.25],
        "disturbance.terms": [{"kind": "constant", "value": [0.01, -0.02, 0.005]},
                              {"kind": "sinusoid", "amplitude": [0.01, 0.01, 0.01], "frequency": 3.0}],
    })
    sim, fast, slow = both(doc, members=2)
    assert compiled_loop.not_covered(sim) is None
    assert_same(fast, slow)
    assert np.isclose(np.abs(fast.signals["torque"][..., 0]).max(), 0.2)  # the saturation binds


def test_no_lag_no_friction_no_observer_mrp_law(scenario_doc):
    doc = apply_overrides(scenario_doc("hu2017/case_a"), {
        **SHORT, "actuators.lag_time_constant": 0.0, "plant.wheels.friction": None, "observer": None,
        "plant.wheels.initial_speed": [50.0, -20.0, 0.0],
        "controller": {"kind": "mrp_feedback", "K": 5.0, "P": 20.0},
        "record": ["q", "omega", "wheel_speed", "torque", "command"], "metrics": [],
    })
    sim, fast, slow = both(doc)
    assert compiled_loop.not_covered(sim) is None and sim.chain.T == 0
    assert_same(fast, slow)
    assert_moved(fast)


def test_divergence_freezes_the_same_member_at_the_same_step(scenario_doc):
    # the printed gains' ±1 N·m limit cycle spins the wheels up past 100 rad/s within the run
    doc = apply_overrides(scenario_doc("hu2017/literal_gains"), {**SHORT, "divergence_limit": 100.0})
    doc["dispersions"] = [{"path": "plant.initial.omega", "distribution": "normal", "std": 0.05}]
    _, fast, slow = both(doc, members=6)
    assert_same(fast, slow)
    diverged = [m for m in fast.members if m.status == "diverged"]
    assert diverged and all(m.time > 0.1 for m in diverged)


def test_a_fault_and_switches_leave_coverage_mid_run_and_come_back(scenario_doc):
    doc = apply_overrides(scenario_doc("hu2017/case_c"), {
        **SHORT,
        "faults": [{"name": "x_weak", "kind": "loss_of_effectiveness", "channels": [0], "value": 0.3,
                    "onset": 0.0, "enabled": False}],
        "sensors": {"attitude_noise": {"model": "rotation", "half_angle_deg": 0.5, "period": 0.1}},
        "events": [{"t": 0.3, "path": "faults.x_weak.enabled", "value": True},
                   {"t": 0.8, "path": "faults.x_weak.enabled", "value": False},
                   {"t": 1.0, "path": "observer", "value": False},
                   {"t": 1.2, "path": "sensors.attitude_noise.enabled", "value": False},
                   {"t": 1.5, "path": "controller.k2", "value": 8.0},
                   {"t": 1.7, "path": "observer", "value": True}],
    })
    sim = Simulation.from_document(doc, compiled=True)
    assert compiled_loop.not_covered(sim) is None
    sim.step(50)
    assert compiled_loop.not_covered(sim) == "an enabled fault"
    sim.step(50)
    assert compiled_loop.not_covered(sim) is None
    sim, fast, slow = both(doc)
    assert_same(fast, slow)
    # the fault changed the run (else the check above would be vacuous)
    others = [e for e in doc["events"] if not e["path"].startswith("faults.")]
    plain = Simulation.from_document(apply_overrides(doc, {"events": others}), compiled=False).run()
    assert np.abs(plain.signals["omega"][:, 60] - fast.signals["omega"][:, 60]).max() > 1e-6


def test_live_stepping_in_segments_matches(scenario_doc):
    doc = apply_overrides(scenario_doc("hu2017/noise"), {"integrator.duration": 5.0})
    fast = Simulation.from_document(doc, compiled=True)
    slow = Simulation.from_document(doc, compiled=False)
    for n in (1, 16, 3, 100, 16, 7):
        fast.step(n)
        slow.step(n)
    for s in (fast, slow):
        s.set_switch("controller", "ref23_standin")
        s.set_switch("sensors.attitude_noise.model", "rotation")
    fast.step(50)
    slow.step(50)
    assert fast.k == slow.k == 193
    np.testing.assert_allclose(fast.x, slow.x, rtol=0, atol=TOL)
    a, b = fast.signals_now(), slow.signals_now()
    for k in ("q", "omega", "omega_hat", "torque", "command", "q_measured", "wheel_speed"):
        np.testing.assert_allclose(a[k], b[k], rtol=0, atol=TOL, err_msg=k)


def test_switches_flipped_between_frames_reach_the_compiled_loop(scenario_doc):
    """A live session steps three steps a frame; the loop packs its switch-dependent inputs
    once per switch state (sim_core/loops/switch_state_inputs.py). Gains, the observer, the
    disturbance and the law flipped between frames must reach the next frame's steps: the
    compiled run stays with the Python-stepped one, and each change moved the run."""
    doc = apply_overrides(scenario_doc("hu2017/case_c"), {"integrator.duration": 5.0})
    changes = {30: ("controller.k2", 8.0), 60: ("observer", False), 90: ("disturbance.enabled", False),
               120: ("controller", "pd_like"), 150: ("controller_options.pd_like.kp", 2.0)}

    def run(flips, compiled=True):
        sim = Simulation.from_document(doc, compiled=compiled)
        trace = []
        for frame in range(180):
            if frame in flips:
                sim.set_switch(*flips[frame])
            sim.step(3)
            trace.append(sim.x.copy())
        assert sim.python_reason is None or not compiled, sim.python_reason  # every step compiled
        return np.stack(trace)

    fast = run(changes)
    np.testing.assert_allclose(fast, run(changes, compiled=False), rtol=0, atol=TOL)
    for frame in changes:  # each flip took effect in its frame: the run without it parts there
        without = run({f: c for f, c in changes.items() if f != frame})
        moved = np.abs(fast - without).max(axis=(1, 2))
        assert moved[frame - 1] == 0 and moved[frame:].max() > 1e-9, (frame, changes[frame])


def test_noise_switched_on_mid_period_holds_the_draw_of_its_period(scenario_doc):
    """While the attitude sensor is off, the compiled loop draws only the held value a segment
    leaves (sim_core/loops/wheeled_spacecraft.py, _noise_draws). Switched on in the middle of
    a 0.1 s sample period (t = 1.23 s), the run must use the draw of that period, as the
    Python-stepped loop (which draws every period) does; and the noise moved the run."""
    doc = apply_overrides(scenario_doc("demos/spacecraft_slew"), {"integrator.duration": 3.0})
    assert doc["sensors"]["attitude_noise"]["enabled"] is False and doc["sensors"]["attitude_noise"]["period"] == 0.1

    def run(compiled, on_at=41):
        sim = Simulation.from_document(doc, compiled=compiled)
        trace = []
        for frame in range(80):
            if frame == on_at:
                sim.set_switch("sensors.attitude_noise.enabled", True)
            sim.step(3)
            trace.append(sim.signals_now()["q_measured"].copy())
        assert sim.python_reason is None or not compiled, sim.python_reason
        return np.stack(trace)

    fast = run(True)
    np.testing.assert_allclose(fast, run(False), rtol=0, atol=TOL)
    quiet = run(True, on_at=None)
    assert np.abs(fast[41] - quiet[41]).max() > 1e-5 and np.abs(fast[40] - quiet[40]).max() == 0


@pytest.mark.parametrize("override, reason", [
    ({"sensors": {"rate_gyro": {"noise_std": 0.001}}}, "a rate gyro"),
    ({"integrator.method": "solve_ivp"}, "integrator solve_ivp"),
    ({"faults": [{"name": "f", "kind": "bias", "channels": [1], "value": 0.01}]}, "an enabled fault"),
])
def test_uncovered_compositions_say_why(scenario_doc, override, reason):
    sim = Simulation.from_document(apply_overrides(scenario_doc("hu2017/case_c"), override))
    assert compiled_loop.not_covered(sim) == reason
