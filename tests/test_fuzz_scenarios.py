"""Bad input never crashes the core: random and mutated scenario documents either build a
Simulation or raise a ScenarioError naming a field; physical nonsense is refused or reported
as divergence; YAML bombs and deep nesting are refused before they expand."""

import copy
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sim_core.catalog import entries
from sim_core.scenario import ScenarioError, apply_overrides, read_document
from sim_core.simulation import Simulation

BASES = [read_document(e.path) for e in entries() if e.id.startswith(("demos/", "peers/"))]

json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**12, 10**12)
    | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=12),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4),
    max_leaves=12,
)


def _paths(doc, prefix=""):
    out = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            p = f"{prefix}{k}"
            out.append(p)
            out += _paths(v, p + ".")
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            p = f"{prefix}{i}"
            out.append(p)
            out += _paths(v, p + ".")
    return out


def _try_build(doc):
    try:
        sim = Simulation.from_document(doc, source="fuzz.yaml")
    except ScenarioError as e:
        msg = str(e)
        assert msg and ("fuzz.yaml" in msg or ":" in msg)
        return None
    sim.step(3)
    for v in sim.signals_now().values():
        assert np.isfinite(v).all() or sim.status[0].status == "diverged"
    return sim


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(base=st.sampled_from(range(len(BASES))), picks=st.lists(st.tuples(st.integers(0, 10**6), json_values), min_size=1, max_size=3),
       drop=st.booleans())
def test_mutated_documents_give_a_scenario_or_a_field_error(base, picks, drop):
    doc = copy.deepcopy(BASES[base])
    for k, value in picks:
        paths = _paths(doc)
        path = paths[k % len(paths)]
        if drop and "." in path:
            parent, _, last = path.rpartition(".")
            holder = doc
            try:  # a generated key with a dot in it makes the dotted path ambiguous: no drop then
                for part in parent.split("."):
                    holder = holder[int(part)] if isinstance(holder, list) else holder[part]
            except (KeyError, IndexError, ValueError, TypeError):
                holder = None
            if isinstance(holder, dict):
                holder.pop(last, None)
                continue
        try:
            doc = apply_overrides(doc, {path: value})
        except ScenarioError as e:
            # generated keys may be empty or contain dots: the override is refused by name
            assert path in str(e) or repr(path) in str(e)
            return
    _try_build(doc)


@settings(max_examples=60, deadline=None)
@given(doc=st.dictionaries(st.text(max_size=10), json_values, max_size=6))
def test_random_documents_are_refused_cleanly(doc):
    with pytest.raises(ScenarioError):
        Simulation.from_document(doc, source="fuzz.yaml")


@pytest.mark.parametrize("path, value, expect", [
    ("plant.inertia", [[1, 0, 0], [0, 1, 0], [0, 0, 0]], "positive definite"),
    ("plant.inertia", [[float("nan"), 0, 0], [0, 1, 0], [0, 0, 1]], "finite"),
    ("plant.initial.q", [0, 0, 0, 0], "zero norm"),
    ("plant.initial.omega", [math.inf, 0, 0], "finite"),
    ("integrator.step", -0.01, "integrator.step"),
    ("integrator.duration", 1e12, "steps"),
])
def test_physical_nonsense_is_a_validation_error(scenario_doc, path, value, expect):
    doc = apply_overrides(scenario_doc("peers/basilisk_mrp_feedback"), {path: value})
    with pytest.raises(ScenarioError, match=expect):
        Simulation.from_document(doc)


def test_absurd_gains_report_divergence_with_signal_and_time(scenario_doc):
    doc = apply_overrides(scenario_doc("demos/spacecraft_slew"),
                          {"controller.kp": 1e12, "controller.kd": 0.0, "actuators.saturation": None, "integrator.duration": 5.0})
    res = Simulation.from_document(doc).run()
    assert res.status == "diverged"
    assert res.members[0].signal.startswith("plant.") and res.members[0].time < 5.0
    assert all(np.isfinite(v).all() for v in res.signals.values())


def test_yaml_bomb_and_deep_nesting_are_refused(tmp_path):
    levels = ['a: &a ["x","x","x","x","x","x","x","x","x"]']
    for i in range(8):
        prev, cur = chr(97 + i), chr(98 + i)
        levels.append(f"{cur}: &{cur} [" + ",".join([f"*{prev}"] * 9) + "]")
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text("\n".join(levels) + "\n")
    with pytest.raises(ScenarioError, match="expands to more than"):
        read_document(bomb)
    deep = tmp_path / "deep.yaml"
    deep.write_text("a: " + "[" * 200 + "]" * 200 + "\n")
    with pytest.raises(ScenarioError, match="nested deeper"):
        read_document(deep)
    big = tmp_path / "big.yaml"
    big.write_text("x: " + "1" * 3_000_000)
    with pytest.raises(ScenarioError, match="at most"):
        read_document(big)
