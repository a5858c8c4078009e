"""The fixed-step RK4 core against scipy's adaptive RK45 as a reference integrator.

Friction's sign(Ω) is discontinuous at Ω = 0 and would stall an adaptive solver, so the
wheel case runs with friction off; the lag, saturation and wheel coupling stay in."""

import numpy as np

from sim_core.scenario import apply_overrides
from sim_core.simulation import Simulation


def _compare(doc, names, atol):
    a = Simulation.from_document(doc).run()
    b = Simulation.from_document(apply_overrides(doc, {"integrator.method": "solve_ivp"})).run()
    for n in names:
        np.testing.assert_allclose(a.final(n), b.final(n), rtol=1e-6, atol=atol, err_msg=n)
    assert np.abs(a.final("q") - a.signals["q"][:, 0]).max() > 0.01  # it moved


def test_rk4_matches_solve_ivp_wheels(scenario_doc):
    doc = apply_overrides(
        scenario_doc("demos/spacecraft_slew"),
        {"integrator.duration": 5.0, "plant.wheels.friction": None, "disturbance.terms": []},
    )
    _compare(doc, ["q", "omega", "wheel_speed"], 1e-7)


def test_rk4_matches_solve_ivp_continuous_mrp(scenario_doc):
    doc = apply_overrides(
        scenario_doc("peers/basilisk_mrp_feedback"), {"integrator.duration": 20.0, "integrator.control_period": None}
    )
    _compare(doc, ["q", "omega"], 1e-9)
