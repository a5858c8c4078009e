"""The claim model: every claim is evaluated whatever its kind, a known mismatch that holds is
flagged, every bundled claim declares its kind, construction checks are never counted as
reproductions, and the README's table counts the kinds from the files."""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from sim_core.claims import evaluate
from sim_core.scenario import CLAIM_KINDS, ScenarioError, read_document, validate

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
PAPERS = ["hu2017", "hu2011", "mehrabian2015", "dong2016", "xuanmung2025"]


class _Fake:
    def __init__(self, **metrics):
        self.metrics = {k: np.array([v]) for k, v in metrics.items()}


def _claims_doc(scenario_doc, claims):
    doc = scenario_doc("demos/spacecraft_slew")
    doc["dispersions"] = []
    doc["claims"] = claims
    return doc


def test_every_kind_is_evaluated_and_a_holding_known_mismatch_is_flagged(scenario_doc):
    claims = [
        {"id": "r", "quote": "q", "metric": "settling_time", "paper": 10.0, "tolerance": 1.0, "kind": "reproduces"},
        {"id": "r-fail", "quote": "q", "metric": "settling_time", "paper": 20.0, "tolerance": 1.0, "kind": "reproduces"},
        {"id": "km", "quote": "q", "metric": "settling_time", "paper": 10.5, "tolerance": 1.0, "kind": "known-mismatch",
         "reason": "documented"},
        {"id": "km-miss", "quote": "q", "metric": "settling_time", "paper": 30.0, "tolerance": 1.0, "kind": "known-mismatch",
         "reason": "documented"},
        {"id": "chk", "quote": "q", "metric": "energy", "paper": 0.2, "bound": 1.0, "relation": "less_than", "kind": "check",
         "reason": "ours"},
    ]
    rows, _ = evaluate(_claims_doc(scenario_doc, claims), results={None: _Fake(settling_time=10.2, energy=0.5)})
    by = {r.claim: r for r in rows}
    assert [by[c].holds for c in ("r", "r-fail", "km", "km-miss", "chk")] == [True, False, True, False, True]
    assert by["r"].status == "holds" and by["r-fail"].status == "FAILED"
    assert by["km"].status == "NOW-HOLDS" and not by["km"].ok
    assert by["km-miss"].status == "mismatch" and by["km-miss"].ok
    # the paper's value stays the paper's; our bound is what the relation tests
    assert by["chk"].paper == 0.2 and by["chk"].bound == 1.0 and by["chk"].status == "holds"
    assert {r.kind for r in rows} == {"reproduces", "known-mismatch", "check"}


@pytest.mark.parametrize("kind", ["known-mismatch", "calibrated", "modified"])
def test_kinds_that_need_a_reason_say_it(scenario_doc, kind):
    doc = _claims_doc(scenario_doc, [{"id": "x", "quote": "q", "metric": "energy", "kind": kind}])
    with pytest.raises(ScenarioError):
        validate(doc)
    doc["claims"][0]["reason"] = "because"
    validate(doc)


def test_a_claim_without_a_kind_is_rejected(scenario_doc):
    with pytest.raises(ScenarioError):
        validate(_claims_doc(scenario_doc, [{"id": "x", "quote": "q", "metric": "energy"}]))


def test_verify_exits_non_zero_when_a_known_mismatch_holds(tmp_path, scenario_doc):
    doc = _claims_doc(scenario_doc, [
        {"id": "km", "quote": "q", "metric": "energy", "relation": "greater_than", "kind": "known-mismatch",
         "reason": "says it does not hold"}])
    doc["integrator"]["duration"] = 5.0
    p = tmp_path / "km.yaml"
    p.write_text(yaml.safe_dump(doc))
    out = subprocess.run([sys.executable, "-m", "attlab.cli", "verify", str(p), "--json", "--jobs", "1"],
                         capture_output=True, text=True)
    assert out.returncode == 1, out.stderr
    (row,) = json.loads(out.stdout)
    assert row["kind"] == "known-mismatch" and row["holds"] and row["status"] == "NOW-HOLDS" and not row["ok"]
    assert {"kind", "paper", "measured", "holds", "status", "test"} <= set(row)


def _bundled_claims():
    out = []
    for paper in PAPERS:
        for p in sorted((SCENARIOS / paper).glob("*.yaml")):
            if p.name.startswith("_"):
                continue
            for c in validate(read_document(p), str(p)).claims:
                out.append((paper, p.stem, c))
    return out


def test_every_bundled_claim_has_a_kind():
    claims = _bundled_claims()
    assert len(claims) > 100
    for paper, case, c in claims:
        assert c.kind in CLAIM_KINDS, (paper, case, c.id)
        if c.kind in ("known-mismatch", "calibrated", "modified"):
            assert c.reason, (paper, case, c.id)


# construction checks and results on schemes we changed: never counted as reproductions
NOT_REPRODUCES = {
    ("dong2016", "dff"): {"R6-force", "R6-torque", "R5"},
    ("mehrabian2015", "single_sc"): {"S1-bound-29"},
    ("hu2017", "case_b"): {"B1", "B2", "B3", "B4"},
    ("hu2017", "case_a"): {"A1-bound", "A3"},
}


def test_no_construction_check_is_counted_as_a_reproduction():
    kinds = {(paper, case, c.id): c.kind for paper, case, c in _bundled_claims()}
    for (paper, case), ids in NOT_REPRODUCES.items():
        for cid in ids:
            assert kinds[(paper, case, cid)] != "reproduces", (paper, case, cid)
    for (paper, case, cid), kind in kinds.items():
        if cid == "stuck-force" or cid.endswith("-bound") and case == "formation":
            assert kind == "check", (paper, case, cid)
        if paper == "xuanmung2025" and case in ("flight_step", "fig2_grid"):
            assert kind != "reproduces", (case, cid)  # the rate-capped law, the ideal exact loop
    # every comparison with a stand-in is modified (holds against our stand-in) or a known mismatch
    for paper, case, c in _bundled_claims():
        if "standin" in c.metric or "ref23" in c.metric:
            assert c.kind in ("modified", "known-mismatch"), (paper, case, c.id)


def test_readme_counts_claims_by_kind_from_the_files():
    from attlab.claims import claims_table

    readme = (ROOT / "README.md").read_text()
    m = re.search(r"<!-- claims-table -->\n(.*?)\n<!-- /claims-table -->", readme, re.S)
    assert m, "README has no generated claims table"
    assert m.group(1).strip() == claims_table().strip()


def test_scenario_descriptions_cite_the_paper_not_our_notes():
    for p in SCENARIOS.rglob("*.yaml"):
        assert "research §" not in p.read_text(), p
