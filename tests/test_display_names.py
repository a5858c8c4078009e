"""Display names: every bundled scenario and variant names each of its laws, its observer and
its faults, and gives a symbol and a unit for every gain the live lab can switch; a wrong
``display:`` entry is refused with a message naming the field."""

import copy

import pytest

from attlab import catalog
from sim_core.scenario import ScenarioError, read_document, validate, variant_document
from sim_core.simulation import Simulation
from web.display import Label, labels


def _cases():
    for e in catalog.entries():
        doc = read_document(e.path)
        for v in [None, *(doc.get("variants") or {})]:
            yield pytest.param(e.path, v, id=f"{e.id}:{v or 'base'}")


@pytest.mark.parametrize("path, variant", list(_cases()))
def test_every_switch_has_a_display_name(path, variant):
    doc = variant_document(read_document(path), variant)
    sc = validate(doc, str(path))
    names = labels(sc)
    sim = Simulation(sc, compiled=False)
    switches = sim.switches()
    for name in ["main", *sc.controller_options]:
        prefix = "controller" if name == "main" else f"controller_options.{name}"
        assert prefix in names and names[prefix].label, f"{prefix}: no display name"
        assert names[prefix].description, f"{prefix}: no description"
        for g in sim.controllers[name].gains:
            path_ = f"{prefix}.{g}"
            assert path_ in switches
            lab = names.get(path_)
            assert lab is not None and lab.symbol and lab.unit, f"{path_}: no symbol and unit"
    if sc.observer is not None:
        assert "observer" in names and names["observer"].label and names["observer"].description
    for f in sc.faults:
        assert f"faults.{f.name}" in names, f"faults.{f.name}: no display name"
    for p, lab in names.items():  # nothing named that the run does not have
        assert isinstance(lab, Label)
        root = p.split(".")[0]
        assert root in ("controller", "controller_options", "observer", "faults"), p


def test_variant_switching_the_law_shows_that_law():
    doc = read_document(catalog.resolve("hu2017/case_b"))
    assert labels(validate(doc))["controller"].label.startswith("Proposed")
    pd = labels(validate(variant_document(doc, "pd_like")))
    assert pd["controller"].label == "PD-like baseline (ours)"
    assert pd["controller.kp"].symbol == "k_p" and pd["controller.kp"].unit == "N·m"
    assert labels(validate(doc))["controller.k1"].equation.startswith("(52), (65)")


def _doc():
    return copy.deepcopy(read_document(catalog.resolve("demos/spacecraft_slew")))


@pytest.mark.parametrize("display, field", [
    ({"controllers": {"nope": {"label": "x"}}}, "display.controllers.nope"),
    ({"laws": {"no_such_law": {"label": "x"}}}, "display.laws.no_such_law"),
    ({"laws": {"quaternion_pd": {"label": "x", "gains": {"kq": {"symbol": "k", "unit": "1"}}}}},
     "display.laws.quaternion_pd.gains.kq"),
    ({"observers": {"no_such_observer": {"label": "x"}}}, "display.observers.no_such_observer"),
    ({"laws": {"quaternion_pd": {"label": "x", "colour": "red"}}}, "display.laws.quaternion_pd.colour"),
    ({"laws": {"quaternion_pd": {"label": ""}}}, "display.laws.quaternion_pd.label"),
    ({"laws": {"quaternion_pd": {"label": "x", "gains": {"kp": {"symbol": "k"}}}}},
     "display.laws.quaternion_pd.gains.kp.unit"),
    ({"faults": {"wheel_x_weak": {"description": "no label"}}}, "display.faults.wheel_x_weak.label"),
    ({"legend": {}}, "display.legend"),
])
def test_invalid_display_entries_are_refused(display, field):
    doc = _doc()
    doc["display"] = display
    with pytest.raises(ScenarioError) as e:
        validate(doc, "test.yaml")
    assert field in str(e.value), str(e.value)
