"""Schemathesis against the lab's own OpenAPI schema on a real server: generated requests
(well over 1,000 across the operations) never get a 5xx and every response matches the
schema. Plus the shapes a hostile client sends: deep JSON, huge numbers of members."""

import json

import httpx
import pytest
import schemathesis
from hypothesis import HealthCheck, settings

from tests.helpers import LabServer


@pytest.fixture(scope="module")
def fuzz_server(tmp_path_factory):
    s = LabServer(tmp_path_factory.mktemp("fuzz"), "--workers", "1", "--max-sessions", "2").start()
    yield s
    s.stop()


@pytest.fixture(scope="module")
def api_schema(fuzz_server):
    return schemathesis.openapi.from_url(f"{fuzz_server.url}/openapi.json")


def test_generated_requests(api_schema):
    """Each operation gets its own Hypothesis run (schemathesis' pytest plugin is not used:
    it does not load under this pytest); the requests are counted."""
    from hypothesis import given

    sent = {"n": 0}
    checks = [schemathesis.checks.not_a_server_error, schemathesis.checks.response_schema_conformance]
    ops = [r.ok() for r in api_schema.get_all_operations()]
    assert len(ops) >= 12
    for op in ops:
        @settings(max_examples=90, deadline=None, suppress_health_check=list(HealthCheck), database=None)
        @given(case=op.as_strategy())
        def run(case):
            sent["n"] += 1
            case.call_and_validate(checks=checks, timeout=30)

        run()
    assert sent["n"] >= 1000, sent


def test_scenario_names_that_are_not_bundled_scenarios(fuzz_server, scenario_doc, tmp_path):
    """A name too long for the file system, a NUL byte, a traversal and a server file that
    is a valid scenario: each is an unknown scenario (422 on ``scenario``), never a 500 and
    never a read of a file outside the bundled scenarios."""
    import yaml

    outside = tmp_path / "outside.yaml"
    outside.write_text(yaml.safe_dump(scenario_doc("peers/basilisk_mrp_feedback")))
    for name in ("T\u0337" * 200 + "o" * 300, "peers/basilisk\x00", "../../pyproject", str(outside),
                 str(outside.with_suffix(""))):
        r = httpx.post(f"{fuzz_server.url}/api/jobs", json={"scenario": name})
        assert r.status_code == 422, (name[:40], r.status_code, r.text[:200])
        assert r.json()["detail"][0]["path"] == "scenario"
        assert "no such file or bundled scenario" in r.json()["detail"][0]["message"]
    r = httpx.post(f"{fuzz_server.url}/api/jobs", json={"scenario": "peers/basilisk_mrp_feedback",
                                                         "overrides": {"integrator.duration": 0.1}})
    assert r.status_code in (200, 201, 202), r.text


def test_hostile_bodies(fuzz_server):
    url = fuzz_server.url
    deep = "[" * 50_000 + "]" * 50_000
    r = httpx.post(f"{url}/api/scenarios/validate", content=deep, headers={"content-type": "application/json"})
    assert 400 <= r.status_code < 500
    r = httpx.post(f"{url}/api/jobs", json={"scenario": "peers/basilisk_mrp_feedback", "members": 10**9})
    assert r.status_code == 422 and r.json()["detail"][0]["path"] == "members"
    r = httpx.post(f"{url}/api/jobs", content=b"\xff\xfe not json", headers={"content-type": "application/json"})
    assert r.status_code in (400, 422) and "detail" in r.json()
    r = httpx.post(f"{url}/api/jobs", content="x" * 3_000_000, headers={"content-type": "application/json"})
    assert r.status_code == 413
    for path in ("/api/jobs/../../etc/passwd", "/api/share/%00", "/api/live/' OR 1=1"):
        assert httpx.get(url + path).status_code in (404, 422)
