"""Invalid scenarios give one clear error naming the field path, and nothing runs."""

import copy

import pytest

from sim_core.scenario import ScenarioError, apply_overrides, load_scenario, parse_override, validate
from sim_core.simulation import Simulation


@pytest.fixture
def base(scenario_doc):
    return scenario_doc("demos/spacecraft_slew")


@pytest.mark.parametrize(
    "path, value, expect",
    [
        ("plant.inertia", [[1, 0, 0], [0, -1, 0], [0, 0, 1]], "plant.rigid_spacecraft.inertia"),
        ("plant.inertia", [[1, 2, 0], [0, 1, 0], [0, 0, 1]], "symmetric"),
        ("plant.initial.q", [0, 0, 0, 0], "zero norm"),
        ("plant.initial.q", [1, 0, 0], "4 numbers"),
        ("plant.initial.omega", [0, "fast", 0], "plant.rigid_spacecraft.initial.omega.1"),
        ("plant.initial.omega", [0, float("nan"), 0], "finite"),
        ("controller.kind", "no_such_law", "controller"),
        ("controller.kp", -1.0, "controller.quaternion_pd.kp"),
        ("controller", {"kind": "quadrotor_pd"}, "is for plants ['quadrotor_attitude']"),
        ("integrator.step", 0.0, "integrator.step"),
        ("integrator.duration", 10.005, "whole number of steps"),
        ("actuators.saturation", -1, "actuators.saturation"),
        ("faults.0.kind", "explode", "faults.0.kind"),
        ("plant.wheels.axes", [[1, 0, 0], [0, 2, 0], [0, 0, 1]], "axes.1: expected a unit vector"),
        ("surprise", 1, "surprise"),
        ("disturbance.terms.0.kind", "eval", "disturbance.terms.0"),
    ],
)
def test_bad_field_named(base, path, value, expect):
    doc = apply_overrides(base, {path: value})
    with pytest.raises(ScenarioError) as e:
        Simulation.from_document(doc, source="x.yaml")
    assert "x.yaml" in str(e.value)
    assert expect in str(e.value)


def test_missing_required_section(base):
    doc = copy.deepcopy(base)
    del doc["integrator"]
    with pytest.raises(ScenarioError, match="integrator: Field required"):
        validate(doc, "f.yaml")


def test_component_level_errors_are_scenario_errors(base):
    doc = apply_overrides(base, {"actuators.saturation": [1.0, 1.0]})
    with pytest.raises(ScenarioError, match="actuators.saturation: expected 1 or 3"):
        Simulation.from_document(doc)
    doc = apply_overrides(base, {"disturbance.terms": [{"kind": "constant", "value": [1.0, 2.0]}]})
    with pytest.raises(ScenarioError, match="disturbance.terms.0: expected 3 components"):
        Simulation.from_document(doc)


def test_file_errors(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("name: [unclosed\n")
    with pytest.raises(ScenarioError, match="bad.yaml: not valid YAML"):
        load_scenario(p)
    p.write_text("- a list\n")
    with pytest.raises(ScenarioError, match="expected a mapping"):
        load_scenario(p)
    p.write_text("!!python/object/apply:os.system ['echo hi']\n")
    with pytest.raises(ScenarioError, match="not valid YAML"):
        load_scenario(p)
    with pytest.raises(ScenarioError, match="cannot read"):
        load_scenario(tmp_path / "missing.yaml")


def test_overrides(base):
    assert parse_override("controller.kp=3.5") == ("controller.kp", 3.5)
    assert parse_override("plant.initial.omega=[0.1, 0, 0]") == ("plant.initial.omega", [0.1, 0, 0])
    with pytest.raises(ScenarioError, match="expected dotted.path=value"):
        parse_override("controller.kp")
    with pytest.raises(ScenarioError, match="no list item"):
        apply_overrides(base, {"faults.7.value": 1})
    sc = validate(apply_overrides(base, {"controller.kp": 3.5}))
    assert sc.controller.kp == 3.5
