"""Hu & Niu (2017): claims, observer error dynamics, the unsaturated closed loop, and the
lab's freedom to mix controllers and observers."""

import json
import subprocess
import sys

import numpy as np
import pytest

from tests.helpers import verify_rows as run_verify

from sim_core.math import quat_kinematics, quat_normalize, sig, skew
from sim_core.observers.finite_time_velocity import error_quaternion
from sim_core.scenario import apply_overrides, validate
from sim_core.simulation import Simulation

rng = np.random.default_rng(5)


@pytest.fixture(scope="module")
def verify_rows():
    return run_verify("hu2017")


def test_every_claim_is_as_declared(verify_rows):
    assert [(r["scenario"], r["claim"], r["measured"], r["status"]) for r in verify_rows if not r["ok"]] == []
    for r in verify_rows:
        assert set(r) >= {"scenario", "claim", "kind", "paper", "measured", "holds", "tolerance", "status"}
    by = {(r["scenario"], r["claim"]): r for r in verify_rows}
    # k1 and the PD-like gains were chosen for 17 s and 30 s: calibrated, with their sensitivity
    assert {by[("hu2017_case_b", c)]["kind"] for c in ("B1", "B2", "B3", "B4")} == {"calibrated"}
    assert by[("hu2017_case_b", "B1-k1")]["measured"] > 25.0 and by[("hu2017_case_b", "B2-pd")]["measured"] < 25.0
    # A1-bound's 1.5 s is ours; the paper's value stays 0.2 s
    ab = by[("hu2017_case_a", "A1-bound")]
    assert ab["paper"] == 0.2 and ab["bound"] == 1.5 and ab["kind"] == "check"
    # no comparison with the Ref. [23] stand-in counts as a reproduction
    for r in verify_rows:
        if "ref23" in r["metric"]:
            assert r["kind"] in ("modified", "known-mismatch"), r["claim"]
    # C5 no longer quotes Case B's 17 s
    assert by[("hu2017_case_c", "C5")]["paper"] is None
    # the noise case covers all three schemes
    assert {"N1-pd_like-rotation", "N2-pd_like-cone", "N1-ref23-rotation", "N2-ref23-cone"} <= {c for _, c in by}


def test_case_b_ordering_and_documented_mismatches(verify_rows):
    by = {(r["scenario"], r["claim"]): r for r in verify_rows}
    b1, b2 = by[("hu2017_case_b", "B1")], by[("hu2017_case_b", "B2")]
    assert b1["measured"] < b2["measured"]  # proposed settles before PD
    assert by[("hu2017_case_b", "B3")]["holds"] and by[("hu2017_case_b", "B4")]["holds"]
    # the observer's 0.2 s is documented as not reproduced, and really is not
    a1 = by[("hu2017_case_a", "A1")]
    assert a1["kind"] == "known-mismatch" and not a1["holds"] and 0.6 < a1["measured"] < 1.0
    # the literal k1 = 10 does not converge
    lit = by[("hu2017_literal_gains", "L1")]
    assert lit["kind"] == "known-mismatch" and lit["measured"] is None and lit["measured_text"] == "never"


def test_verify_exit_code_fails_on_a_broken_claim(tmp_path, scenario_doc):
    import yaml

    doc = scenario_doc("hu2017/case_b")
    doc["claims"] = [dict(doc["claims"][0], paper=5.0, tolerance=0.5)]  # the paper did not say 5 s
    doc["variants"] = {"proposed": {}}
    doc["integrator"]["duration"] = 25.0
    p = tmp_path / "broken.yaml"
    p.write_text(yaml.safe_dump(doc))
    out = subprocess.run([sys.executable, "-m", "attlab.cli", "verify", str(p), "--json"], capture_output=True, text=True)
    assert out.returncode == 1
    assert json.loads(out.stdout)[0]["status"] == "FAILED"


def _obs_sim(scenario_doc, **over):
    doc = apply_overrides(scenario_doc("hu2017/case_b"), {"variants": {}, **over})
    return Simulation(validate(doc))


def test_observer_error_dynamics_match_eq23(scenario_doc):
    """(19) with q̃ = q̂⁻¹ ⊗ q gives q̃̇v = P ω̃ - θγ1 sig^α(q̃v) - γ3 q̃v/(1 - q̃vᵀq̃v) (23)."""
    sim = _obs_sim(scenario_doc)
    obs = sim.observer
    B = 50
    q = quat_normalize(rng.standard_normal((B, 4)))
    small = quat_normalize(np.concatenate([np.ones((B, 1)), 0.05 * rng.standard_normal((B, 3))], 1))
    from sim_core.math import quat_multiply, quat_conjugate

    q_hat = quat_multiply(q, quat_conjugate(small))
    w, w_hat = rng.standard_normal((B, 3)) * 0.2, rng.standard_normal((B, 3)) * 0.2
    obs.plant.J = np.broadcast_to(obs.plant.J[:1], (B, 3, 3))
    obs.plant.J_inv = np.linalg.inv(obs.plant.J)
    obs.plant.Jw = np.broadcast_to(obs.plant.Jw[:1], (B, 3))
    for name in ("g1", "g2", "g3", "theta", "alpha", "alpha1"):
        setattr(obs, name, np.broadcast_to(getattr(obs, name)[:1], (B, 1)))
    meas = {"q": q, "wheel_speed": np.zeros((B, 3))}
    d = obs.derivative(0.0, {"q_hat": q_hat, "omega_hat": w_hat}, meas, np.zeros((B, 3)))
    h = 1e-6
    qt = lambda qh, qq: error_quaternion(qh, qq)  # noqa: E731
    fd = (qt(q_hat + h * d["q_hat"], q + h * quat_kinematics(q, w))
          - qt(q_hat - h * d["q_hat"], q - h * quat_kinematics(q, w))) / (2 * h)
    e = qt(q_hat, q)
    q0, qv = e[:, :1], e[:, 1:]
    P = 0.5 * (q0[:, :, None] * np.eye(3) + skew(qv))
    wt = w - w_hat
    expected = (np.einsum("bij,bj->bi", P, wt) - 9.0 * sig(qv, 0.95)
                - 1.5 * qv / (1 - np.sum(qv**2, 1, keepdims=True)))
    np.testing.assert_allclose(fd[:, 1:], expected, atol=1e-7)


def test_unsaturated_loop_gives_power_integrator_dynamics(scenario_doc):
    """Without saturation, lag, disturbance and friction, (65) with (20) makes ω̂̇ = -k2 sig^(2κ-1)(η)."""
    sim = _obs_sim(scenario_doc, **{"actuators.saturation": None, "actuators.lag_time_constant": 0.0,
                                    "disturbance.terms": [], "plant.wheels.friction": None,
                                    "plant.wheels.initial_speed": [40.0, -20.0, 10.0]})
    sim.step(3)
    dx, aux = sim._deriv(sim.t, sim.x)
    d = sim.layout.unpack(dx)["observer.omega_hat"]
    meas = aux["meas"]
    kappa = 13 / 15
    qv = meas["q"][:, 1:] * np.sign(meas["q"][:, :1])
    eta = sig(meas["omega"], 1 / kappa) + qv
    np.testing.assert_allclose(d, -15.0 * sig(eta, 2 * kappa - 1), rtol=1e-10, atol=1e-12)


def test_momentum_only_changes_by_disturbance_impulse(scenario_doc):
    sim = _obs_sim(scenario_doc, **{"disturbance.terms": [], "integrator.duration": 20.0,
                                    "plant.initial.omega": [0.02, -0.01, 0.015]})
    H0 = sim.plant.angular_momentum(sim.layout_plant(sim.x))
    res = sim.run()
    H1 = sim.plant.angular_momentum(sim.layout_plant(sim.x))
    assert np.abs(H1 - H0).max() < 1e-9 * np.abs(H0).max()
    assert np.abs(res.signals["wheel_speed"]).max() > 100  # momentum went through the wheels


@pytest.mark.parametrize("controller", ["main", "pd_like", "ref23_standin"])
@pytest.mark.parametrize("observer", [None, "finite_time_velocity", "ref23_standin_observer"])
def test_any_controller_with_any_observer(scenario_doc, controller, observer):
    over = {"integrator.duration": 5.0}
    if observer is None:  # true rates: no ω̂ to record or measure
        over.update({"observer": None, "record": None, "metrics": []})
    elif observer == "ref23_standin_observer":
        over["observer"] = {"kind": observer}
    sim = _obs_sim(scenario_doc, **over)
    sim.set_switch("controller", controller)
    res = sim.run()
    assert res.status == "done"
    assert np.abs(res.signals["torque"]).max() <= 1.0 + 1e-12  # the 1 N·m limit holds
    # they all make progress from the 97° initial error in 5 s
    ang = res.signals["attitude_error_vector"][0]
    assert np.linalg.norm(ang[-1]) < np.linalg.norm(ang[0])


def test_observer_switch_falls_back_to_measured_rates(scenario_doc):
    sim = _obs_sim(scenario_doc, **{"integrator.duration": 2.0})
    sim.step(50)
    sim.set_switch("observer", False)
    _, aux = sim._deriv(sim.t, sim.x)
    np.testing.assert_array_equal(aux["meas"]["omega"], aux["truth"]["omega"])
    assert "accel_injection" not in aux["meas"]


def test_report_writes_every_figure(tmp_path):
    out = subprocess.run([sys.executable, "-m", "attlab.cli", "report", "hu2017", "--out", str(tmp_path)],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    for fig in range(1, 19):
        assert any(p.endswith(f"_fig_{fig}.png") for p in pngs), fig
    index = (tmp_path / "index.html").read_text()
    assert "B1" in index and "known-mismatch" in index and "reproduces" in index
    for p in pngs:
        assert p in index
        assert (tmp_path / p).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
