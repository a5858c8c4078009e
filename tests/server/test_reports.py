"""Paper reports are built in the background: a request answers at once, two servers on one
data folder build a report once, and a build killed half-way leaves no half report."""

import os
from pathlib import Path

import httpx
import yaml

from tests.helpers import LabServer, wait_until

TINY = """
name: tiny_case
description: a short peer run with one claim, so that its report builds in seconds
extends: _peer.yaml
integrator: {method: rk4, step: 0.01, duration: 2.0, control_period: 0.01}
claims:
  - id: energy-positive
    quote: "the controller spends some energy"
    metric: energy
    paper: 0.0
    relation: greater_than
    kind: check
"""


def scenarios(tmp: Path) -> Path:
    root = tmp / "scenarios"
    (root / "tiny").mkdir(parents=True)
    src = Path(__file__).resolve().parents[2] / "scenarios" / "peers" / "basilisk_mrp_feedback.yaml"
    (root / "tiny" / "_peer.yaml").write_text(src.read_text())
    (root / "tiny" / "case.yaml").write_text(TINY)
    yaml.safe_load(TINY)  # the fixture itself is valid YAML
    return root


def test_report_builds_in_the_background_once(tmp_path):
    env = dict(os.environ, ATTLAB_SCENARIOS=str(scenarios(tmp_path)))
    data = tmp_path / "data"
    # a build killed half-way left its temporary folder: it must be ignored and redone
    stale = data / "reports" / ".tiny.building"
    stale.mkdir(parents=True)
    (stale / "index.html").write_text("half")
    a = LabServer(data, env=env).start()
    b = LabServer(data, env=env).start()
    try:
        url = "/reports/tiny/index.html"
        first = httpx.get(a.url + url, timeout=10)
        assert first.status_code == 202 and "being built" in first.text  # answered, not built, in the request
        other = httpx.get(b.url + url, timeout=10)  # building elsewhere, or already built: never a half report
        assert other.status_code in (200, 202) and "half" not in other.text
        r = wait_until(lambda: (lambda r: r if r.status_code == 200 else None)(httpx.get(a.url + url, timeout=10)),
                       "the report to be built", poll=0.5)
        assert r.status_code == 200 and "energy-positive" in r.text and "half" not in r.text
        assert httpx.get(b.url + url, timeout=10).text == r.text  # one report, served by both
        reports = data / "reports"
        assert sorted(p.name for p in reports.iterdir() if not p.name.endswith(".lock")) == ["tiny"]
    finally:
        a.stop()
        b.stop()
