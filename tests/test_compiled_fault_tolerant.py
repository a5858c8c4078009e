"""The compiled loop of the rigid spacecraft under faults and disturbances, with laws that
carry states (:mod:`sim_core.loops.fault_tolerant_spacecraft`: the Hu et al. 2011
compositions and Mehrabian & Khorasani's single spacecraft), against the Python-stepped loop on the same kernels; and the kernels it
shares with that loop (the AISMC and PID laws, the fault model) against the equations
written out independently here.

Each run goes past hu2011's fault onset (5 s) and first proves that it did something, so an
agreement is never one of two runs that did nothing."""

import numpy as np
import pytest

from sim_core import catalog, compiled_loop
from sim_core.actuators.faults import FaultParams, FaultSet
from sim_core.controllers.adaptive_integral_sliding_mode import _aismc_command, _aismc_rates
from sim_core.controllers.quaternion_pid import _quaternion_pid
from sim_core.loops import fault_tolerant_spacecraft
from sim_core.math import quat_error
from sim_core.scenario import apply_overrides, read_document, variant_document
from sim_core.simulation import Simulation
from tests.helpers import assert_every_case_runs_in, assert_same_run, bundled_cases, compiled_and_python

TOL = 1e-9
HU = [e for e in catalog.entries() if e.id.startswith("hu2011/") or e.id == "mehrabian2015/single_sc"]
PAST_ONSET = {"integrator.duration": 7.0}


def _doc(sid, variant=None, **over):
    doc = variant_document(read_document(catalog.resolve(sid)), variant)
    return apply_overrides(doc, {**PAST_ONSET, **over})


def test_every_hu2011_and_single_spacecraft_scenario_variant_and_controller_option_is_covered():
    assert_every_case_runs_in(HU, fault_tolerant_spacecraft, 34)


@pytest.mark.parametrize("sid, variant", bundled_cases(HU))
def test_variant_matches_python_loop(sid, variant):
    doc = _doc(sid, variant)
    doc["dispersions"] = [{"path": "plant.initial.omega", "distribution": "normal", "std": 0.01}]
    sim, fast, slow = compiled_and_python(doc, members=3)
    assert fast.info["compiled"] is True and slow.info["compiled"] is False
    assert np.abs(fast.signals["q"][:, -1] - fast.signals["q"][:, 0]).max() > 1e-3  # the run did something
    assert_same_run(fast, slow, TOL)


def test_every_fault_kind_step_and_ramp_disturbances_and_sampled_control(scenario_doc):
    """Four fault kinds on overlapping channels of the four thrusters, with onsets and an
    end, members with their own fault values, step and ramp disturbance terms, a saturation
    that binds and a sampled law."""
    doc = apply_overrides(scenario_doc("hu2011/normal"), {
        **PAST_ONSET, "integrator.control_period": 0.05, "actuators.saturation": 2.0,
        "faults": [{"name": "weak", "kind": "loss_of_effectiveness", "channels": [0, 1], "value": [0.4, 0.7],
                    "onset": 1.0},
                   {"name": "offset", "kind": "bias", "channels": [1, 2], "value": 0.2, "onset": 2.0, "end": 5.5},
                   {"name": "jam", "kind": "stuck", "channels": [2], "value": -0.3, "onset": 3.0},
                   {"name": "dead", "kind": "outage", "channels": [3], "onset": 4.0}],
        "disturbance.terms": [{"kind": "constant", "value": [0.005, 0.005, 0.005]},
                              {"kind": "step", "value": [0.01, -0.01, 0.0], "time": 1.5, "until": 3.5},
                              {"kind": "ramp", "slope": [0.0, 0.002, -0.001], "start": 2.5}],
    })
    doc["dispersions"] = [{"path": "faults.0.value", "distribution": "uniform", "low": 0.2, "high": 0.9}]
    sim, fast, slow = compiled_and_python(doc, members=3, record=["q", "omega", "command", "actuator_output",
                                                                   "actuator_before_faults", "torque", "disturbance"])
    assert compiled_loop.not_covered(sim) is None
    assert_same_run(fast, slow, TOL)
    out, before, t = fast.signals["actuator_output"], fast.signals["actuator_before_faults"], fast.t
    late = t >= 4.5
    np.testing.assert_array_equal(out[:, late, 2], -0.3)  # stuck overrides the bias
    np.testing.assert_array_equal(out[:, late, 3], 0.0)
    assert np.abs(out[:, t < 1.0] - before[:, t < 1.0]).max() == 0.0  # nothing before the first onset
    assert np.ptp(fast.signals["actuator_output"][:, late, 0] / before[:, late, 0], axis=0).max() > 1e-3
    assert np.abs(before[..., :]).max() == pytest.approx(2.0)  # the saturation binds
    d = fast.signals["disturbance"]
    np.testing.assert_allclose(d[0, (t >= 1.5) & (t < 2.5)][:, 0], 0.015)


def test_live_switches_move_between_loops_and_laws_mid_run(scenario_doc):
    doc = _doc("hu2011/stuck_case_ii", None, events=[
        {"t": 1.0, "path": "controller", "value": "pid"},
        {"t": 2.0, "path": "faults.thruster1_stuck.value", "value": [-0.4]},
        {"t": 3.0, "path": "controller", "value": "asmc"},
        {"t": 5.5, "path": "faults.thruster1_stuck.enabled", "value": False},
        {"t": 6.0, "path": "disturbance.enabled", "value": False},
        {"t": 6.5, "path": "controller", "value": "main"}],
        metrics=[{"name": "iae", "kind": "effort", "signal": "attitude_error_vector"},
                 {"name": "fuel", "kind": "effort", "signal": "actuator_output"}])  # no law's own signal
    sim, fast, slow = compiled_and_python(doc, members=2, record=["q", "omega", "command", "actuator_output", "torque"])
    assert fast.info["compiled"] is True
    assert_same_run(fast, slow, TOL)
    # a switch did change the run (the stuck value from t = 5 s)
    plain = Simulation.from_document(_doc("hu2011/stuck_case_ii")).run(record=["actuator_output"])
    i = int(np.searchsorted(fast.t, 5.2))
    assert abs(plain.signals["actuator_output"][0, i, 0] - fast.signals["actuator_output"][0, i, 0]) > 0.1


def test_live_stepping_in_segments_matches(scenario_doc):
    doc = _doc("hu2011/stuck_case_i")
    fast = Simulation.from_document(doc, compiled=True)
    slow = Simulation.from_document(doc, compiled=False)
    for n in (1, 16, 3, 480, 16, 7):  # across the onset at step 500
        fast.step(n)
        slow.step(n)
    for s in (fast, slow):
        s.set_switch("controller", "pid")
        s.set_switch("controller_options.pid.kd", 200.0)
    fast.step(50)
    slow.step(50)
    assert fast.k == slow.k == 573
    np.testing.assert_allclose(fast.x, slow.x, rtol=0, atol=TOL)
    a, b = fast.signals_now(), slow.signals_now()
    assert a["actuator_output"][0, 0] == 0.5  # the stuck thruster
    for k in ("q", "omega", "torque", "command", "actuator_output", "controller_z"):
        np.testing.assert_allclose(a[k], b[k], rtol=0, atol=TOL, err_msg=k)


def test_divergence_freezes_the_same_member_at_the_same_step(scenario_doc):
    doc = apply_overrides(scenario_doc("hu2011/stuck_case_i"), {**PAST_ONSET, "divergence_limit": 3.0})
    doc["dispersions"] = [{"path": "controller.alpha0", "distribution": "uniform", "low": 0.0, "high": 4.0}]
    _, fast, slow = compiled_and_python(doc, members=6)
    assert_same_run(fast, slow, TOL)
    diverged = [m for m in fast.members if m.status == "diverged"]
    assert 0 < len(diverged) < 6


@pytest.mark.parametrize("override, reason", [
    ({"sensors": {"rate_gyro": {"noise_std": 0.001}}}, "a sensor model"),
    ({"actuators.lag_time_constant": 0.05}, "an actuator lag"),
    ({"integrator.method": "solve_ivp"}, "integrator solve_ivp"),
])
def test_uncovered_compositions_say_why(scenario_doc, override, reason):
    sim = Simulation.from_document(apply_overrides(scenario_doc("hu2011/normal"), override))
    assert fault_tolerant_spacecraft.not_covered(sim) == reason
    assert reason in compiled_loop.not_covered(sim).split("; ")  # with the rigid loop's own reason


# --------------------------------------------------------------- the shared kernels


def _random_case(rng, B=64):
    q = rng.normal(size=(B, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    qr = rng.normal(size=(B, 4))
    qr /= np.linalg.norm(qr, axis=1, keepdims=True)
    return q, rng.normal(size=(B, 3)), qr, rng.normal(size=(B, 3)) * 0.1, rng.normal(size=(B, 3))


def _n(x):
    return np.linalg.norm(x, axis=-1)


def test_aismc_kernels_implement_eqs_11_to_17():
    """Eqs. (11)-(17), (26) of research §2.3-2.4, written out here with numpy."""
    rng = np.random.default_rng(4)
    q, w, qr, wr, z = _random_case(rng)
    B = len(q)
    alpha, beta = rng.uniform(0, 2, (B, 2)), rng.uniform(0.1, 1, (B, 2))
    KP, KI, K, lam, eps = (rng.uniform(0.1, 1, B) for _ in range(5))
    gamma, eta, nD = rng.uniform(0.5, 2, (B, 2)), rng.uniform(0.05, 0.2, (B, 2)), 1.7
    e = quat_error(q, qr)
    q0, qv, we = e[:, :1], e[:, 1:], w - wr
    qd = 0.5 * (q0 * we + np.cross(qv, we))
    S = qd + KP[:, None] * qv + KI[:, None] * z                                            # (11)
    qr_d, qr_dd = -KP[:, None] * qv - KI[:, None] * z, -KP[:, None] * qd - KI[:, None] * qv  # (12)-(13)
    y1 = _n(np.stack([_n(qr_dd - lam[:, None] * S), _n(qr_d) * _n(qd)], -1))              # (15)
    y2 = _n(0.5 / np.abs(q0) * np.stack([np.ones(B), np.full(B, nD), _n(qd) ** 2], -1))
    v = -(K[:, None] * S + (alpha[:, 0] * y1 + alpha[:, 1] * y2)[:, None] * np.clip(S / eps[:, None], -1, 1))  # (16)
    np.testing.assert_allclose(_aismc_command(q, w, qr, wr, z, alpha, KP, KI, K, lam, eps, nD), v, rtol=1e-12)
    dz, da, db = _aismc_rates(q, w, qr, wr, z, alpha, beta, KP, KI, lam, gamma, eta, nD)
    np.testing.assert_allclose(dz, qv, rtol=1e-14)
    np.testing.assert_allclose(da, gamma * np.stack([y1, y2], -1) * _n(S)[:, None] - beta**2 * alpha, rtol=1e-12)  # (17)
    np.testing.assert_allclose(db, -eta * beta, rtol=1e-14)
    assert np.abs(v).max() > 0.1 and (np.abs(S / eps[:, None]) < 1).any() and (np.abs(S / eps[:, None]) > 1).any()


def test_pid_kernel():
    rng = np.random.default_rng(5)
    q, w, qr, wr, z = _random_case(rng)
    kp, ki, kd = (rng.uniform(0.1, 2, len(q)) for _ in range(3))
    qv = quat_error(q, qr)[:, 1:]
    u, dz = _quaternion_pid(q, w, qr, wr, z, kp, ki, kd)
    np.testing.assert_allclose(u, -(kp[:, None] * qv + ki[:, None] * z + kd[:, None] * (w - wr)), rtol=1e-12)
    np.testing.assert_allclose(dz, qv, rtol=0)


def test_fault_kernel_composes_as_the_fault_model_says():
    """Effectiveness multiplies and biases add, in order; stuck values then override both;
    an agent's fault (formation channels on two axes) touches that agent only."""
    B, shape = 3, (2, 4)
    faults = [FaultParams(name="a", kind="loss_of_effectiveness", channels=[0, 1], value=[0.5, 0.25], agent=1),
              FaultParams(name="b", kind="bias", channels=[1, 2], value=0.1),
              FaultParams(name="c", kind="stuck", channels=[2], value=-0.7, onset=1.0),
              FaultParams(name="d", kind="outage", channels=[3], agent=0, end=2.0)]
    fs = FaultSet([faults] * B, shape)
    tau = np.random.default_rng(6).normal(size=(B,) + shape)
    expect = tau.copy()
    expect[:, 1, 0] *= 0.5
    expect[:, 1, 1] = expect[:, 1, 1] * 0.25 + 0.1
    expect[:, :, 2] = -0.7
    expect[:, 0, 3] = 0.0
    expect[:, 0, 1] += 0.1
    np.testing.assert_allclose(fs.apply(1.5, tau), expect, rtol=1e-15)
    expect[:, 0, 3] = tau[:, 0, 3]  # after its end
    np.testing.assert_allclose(fs.apply(2.5, tau), expect, rtol=1e-15)
    assert fs.apply(0.5, np.zeros((B,) + shape))[0, 0, 2] == 0.1  # before the stuck fault's onset
