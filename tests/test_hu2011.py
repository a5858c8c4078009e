"""Hu et al. (2011): claims, the thruster geometry, a controller blind to the fault, and
live fault switching equal to a declared onset."""

import json
import subprocess
import sys

import numpy as np
import pytest

from tests.helpers import verify_rows

from sim_core.actuators.faults import FaultSet
from sim_core.actuators.thrusters import SquareCantedThrusters
from sim_core.scenario import apply_overrides, variant_document
from sim_core.simulation import Simulation


@pytest.fixture(scope="module")
def rows():
    return verify_rows("hu2011")


def test_every_claim_is_as_declared(rows):
    assert [(r["scenario"], r["claim"], r["status"]) for r in rows if not r["ok"]] == []
    assert sum(r["kind"] == "reproduces" for r in rows) >= 15
    # the stuck-force rows read the injected fault back: checks, not results
    assert {r["kind"] for r in rows if r["claim"] == "stuck-force"} == {"check"}
    by = {(r["scenario"], r["claim"]): r for r in rows}
    # ASMC's offset grows with the stuck value
    assert by[("hu2011_stuck_case_ii", "asmc-0.01")]["measured"] > by[("hu2011_stuck_case_i", "asmc-0.01")]["measured"]
    # the documented mismatches really do not hold
    assert not by[("hu2011_stuck_case_i", "settle-100s")]["holds"]
    # with the time-varying part of the disturbance the AISMC keeps a small residual; with the
    # constant part only (Remark 5's condition) it reaches zero steady error
    for case in ("normal", "outage", "stuck_case_i", "stuck_case_i_inverse", "stuck_case_ii", "stuck_case_ii_inverse"):
        tv, const = by[(f"hu2011_{case}", "zero-error")], by[(f"hu2011_{case}", "zero-error-constant")]
        assert 1e-4 < tv["measured"] < 1e-3 and const["measured"] < 1e-4
        assert by[(f"hu2011_{case}", "pid-vs-aismc")]["metric"] == "pid.iae / aismc.iae"  # a transient metric
    # the stuck fault is harder than the outage for the ASMC (a constant torque it cannot integrate away)
    assert by[("hu2011_stuck_case_i", "stuck-vs-outage-asmc")]["holds"]


def test_disturbance_has_time_varying_and_constant_parts(scenario_doc):
    for case in ("normal", "outage", "stuck_case_i", "stuck_case_i_inverse", "stuck_case_ii", "stuck_case_ii_inverse"):
        kinds = [t["kind"] for t in scenario_doc(f"hu2011/{case}")["disturbance"]["terms"]]
        assert kinds == ["constant", "sinusoid"], case


def test_distribution_from_geometry():
    D = SquareCantedThrusters(d=1.0, c=0.5, cant_deg=5.0, pattern="alt").matrix()
    np.testing.assert_allclose(D[:, 0], [0.0616, -0.4365, 0.5597], atol=1e-4)
    assert np.allclose(D.sum(axis=1), 0.0)  # equal forces, no net torque
    ev = np.linalg.eigvalsh(D @ D.T)
    assert 60 < ev[2] / ev[0] < 90  # the weak x axis
    for k in range(4):  # any single failure leaves full rank
        assert np.linalg.matrix_rank(np.delete(D, k, axis=1)) == 3
    r = np.array([[-1.0, 0.5, 0.5]])
    f = D[:, 0]
    assert abs(f @ r[0]) < 1e-12  # torque ⟂ arm


def test_controller_is_blind_to_the_fault(scenario_doc):
    doc = variant_document(scenario_doc("hu2011/stuck_case_i"), "aismc")
    sim = Simulation.from_document(doc)
    ctrl = sim.controllers["main"]
    for v in vars(ctrl).values():
        assert not isinstance(v, FaultSet)
    sim.step(600)  # past the 5 s onset
    plant_s, lag, obs_s, ctrl_s = sim._split(sim.x)
    meas, _ = sim._measure(sim.t, sim.plant.truth(plant_s), obs_s)
    u_fault = ctrl.command(sim.t, meas, sim.ref, ctrl_s["main"])
    sim.set_switch("faults.thruster1_stuck.enabled", False)
    u_none = ctrl.command(sim.t, dict(meas), sim.ref, {k: v.copy() for k, v in ctrl_s["main"].items()})
    np.testing.assert_array_equal(u_fault, u_none)
    assert set(meas) <= {"q", "omega"}


def test_live_fault_switch_equals_declared_onset(scenario_doc):
    base = apply_overrides(variant_document(scenario_doc("hu2011/stuck_case_i"), "aismc"), {"integrator.duration": 12.0})
    declared = Simulation.from_document(base).run()
    live_doc = apply_overrides(base, {"faults.0.enabled": False, "faults.0.onset": 0.0})
    sim = Simulation.from_document(live_doc)
    sim.step(500)
    assert sim.t == pytest.approx(5.0)
    sim.set_switch("faults.thruster1_stuck.enabled", True)
    live = sim.run()  # records from t = 5 s on
    np.testing.assert_array_equal(declared.t[50:], live.t)
    np.testing.assert_array_equal(declared.signals["q"][:, 50:], live.signals["q"])
    np.testing.assert_array_equal(declared.signals["actuator_output"][:, 50:], live.signals["actuator_output"])
    out = declared.signals["actuator_output"][0, :, 0]
    assert np.all(out[declared.t >= 5.0] == 0.5) and np.any(out[declared.t < 5.0] != 0.5)
