"""The job digest (``GET /api/jobs/{id}/digest``) that the /jobs pages draw, against a real
server: its numbers are the result's, all finite; bad parameters name the field; its cost is
checked against ``max_response_bytes`` before any data is read; and the pages' templates are
autoescaped and shipped with the package."""

import fnmatch
import json
import sys

import httpx
import numpy as np
import pytest

from server.client import LabClient
from sim_core.claims import evaluate
from sim_core.scenario import read_document
from tests.conftest import ROOT, SCENARIOS
from tests.helpers import LabServer

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

PEER = "peers/basilisk_mrp_feedback"
LIMIT = 60_000  # max_response_bytes of this module's server: small enough to refuse a full-size digest


@pytest.fixture(scope="module")
def srv(tmp_path_factory):
    s = LabServer(tmp_path_factory.mktemp("lab"), "--workers", "1", "--limit", f"max_response_bytes={LIMIT}").start()
    yield s
    s.stop()


@pytest.fixture(scope="module")
def mc_job(srv):
    lab = LabClient(srv.url)
    job = lab.submit(PEER, members=6, seed=5, overrides={"integrator.duration": 2.0})
    assert lab.wait(job)["status"] == "done"
    return job


def strict_json(r: httpx.Response):
    """The body parsed refusing NaN/Infinity anywhere."""
    def bad(text):
        raise AssertionError(f"non-finite number {text} in the digest")
    return json.loads(r.text, parse_constant=bad)


def test_digest_is_the_results_numbers(srv, mc_job):
    r = httpx.get(f"{srv.url}/api/jobs/{mc_job}/digest", params={"samples": 40, "bins": 7})
    assert r.status_code == 200, r.text
    d = strict_json(r)
    lab = LabClient(srv.url)
    sig = lab.signals(mc_job, signals=["q", "attitude_error_angle"])  # what this server's limit lets through at once
    summary = lab.result(mc_job)
    t = sig["t"]
    idx = np.unique(np.linspace(0, len(t) - 1, 40).round().astype(int))
    np.testing.assert_allclose(d["t"], t[idx])
    assert d["members"] == 6 and d["sweep"] is None and d["claims"] == []
    # envelopes: p5/p50/p95 over the members at the sampled times, per component
    env = {(e["signal"], e["component"]): e for e in d["envelopes"]}
    assert {k[0] for k in env} == set(summary["signals"])
    assert [k[1] for k in env if k[0] == "q"] == ["0", "1", "2", "3"]
    p5, p50, p95 = np.percentile(sig["q"][:, idx, 2], [5, 50, 95], axis=0)
    np.testing.assert_allclose(env[("q", "2")]["p50"], p50, rtol=1e-12)
    np.testing.assert_allclose(env[("q", "2")]["p5"], p5, rtol=1e-12)
    np.testing.assert_allclose(env[("q", "2")]["p95"], p95, rtol=1e-12)
    np.testing.assert_allclose(env[("attitude_error_angle", "")]["p50"],
                               np.median(sig["attitude_error_angle"][:, idx], axis=0), rtol=1e-12)
    # histograms: every member in a bin, edges one more than counts, the metric's statistics
    hist = {h["name"]: h for h in d["histograms"]}
    assert set(hist) == set(summary["metrics"])
    energy = hist["energy"]
    assert len(energy["counts"]) == 7 and len(energy["edges"]) == 8 and sum(energy["counts"]) == 6
    values = np.asarray(summary["metrics"]["energy"])
    assert energy["edges"][0] == values.min() and energy["edges"][-1] == values.max()
    assert energy["p50"] == pytest.approx(summary["statistics"]["energy"]["p50"], rel=1e-12)
    # a 2 s run never settles: every member non-finite, no bin, nulls (not NaN)
    st = hist["settling_time"]
    assert st["counts"] == [] and st["non_finite"] == 6 and st["p50"] is None


def test_digest_reads_only_the_sampled_rows_of_the_stored_result(srv, mc_job):
    from server.routers.jobs import _stored_array

    with np.load(srv.data / "jobs" / mc_job / "result.npz") as z:
        for k in ("signal__q", "signal__omega", "t"):
            mm = _stored_array(z, k)
            assert isinstance(mm, np.memmap)
            np.testing.assert_array_equal(mm, z[k])


@pytest.mark.parametrize("params, path", [
    ({"bins": 0}, "query.bins"), ({"bins": 201}, "query.bins"), ({"samples": 1}, "query.samples"),
    ({"samples": 1001}, "query.samples"), ({"samples": "many"}, "query.samples"), ({"signals": "q,nope"}, "signals"),
])
def test_digest_validation_names_the_field(srv, mc_job, params, path):
    r = httpx.get(f"{srv.url}/api/jobs/{mc_job}/digest", params=params)
    assert r.status_code == 422
    assert [e["path"] for e in r.json()["detail"]] == [path]


def test_digest_cost_is_bounded_before_reading(srv, mc_job):
    # 6 members × 11 components × 200 samples × 8 bytes is past this server's 60 kB: refused, naming what to lower
    r = httpx.get(f"{srv.url}/api/jobs/{mc_job}/digest")
    assert r.status_code == 413
    (err,) = r.json()["detail"]
    assert err["path"] == "samples" and "fewer samples or signals" in err["message"]
    # fewer samples, or fewer signals, fit
    assert httpx.get(f"{srv.url}/api/jobs/{mc_job}/digest", params={"samples": 50}).status_code == 200
    small = httpx.get(f"{srv.url}/api/jobs/{mc_job}/digest", params={"signals": "attitude_error_angle"})
    assert small.status_code == 200 and len(small.content) < LIMIT
    assert [e["signal"] for e in small.json()["envelopes"]] == ["attitude_error_angle"]


def test_digest_of_unknown_or_unfinished_jobs(srv):
    assert httpx.get(f"{srv.url}/api/jobs/nope/digest").status_code == 404
    lab = LabClient(srv.url)
    job = lab.submit(PEER, members=50, seed=1)  # 50 s × 50 members: cancelled long before it ends
    httpx.delete(f"{srv.url}/api/jobs/{job}")
    r = httpx.get(f"{srv.url}/api/jobs/{job}/digest")
    assert r.status_code == 409 and "cancelled" in r.json()["detail"]


def test_sweep_curve_and_claims(srv):
    lab = LabClient(srv.url)
    sweep = lab.submit(PEER, members=2, seed=2, overrides={"integrator.duration": 1.0},
                       sweep={"controller.K": [0.5, 2.0, 4.0]})
    paper = lab.submit("hu2017/literal_gains")
    assert lab.wait(sweep)["status"] == "done" and lab.wait(paper)["status"] == "done"
    d = strict_json(httpx.get(f"{srv.url}/api/jobs/{sweep}/digest", params={"samples": 10}))
    s = d["sweep"]
    assert s["paths"] == ["controller.K"] and s["x"] == [0.5, 2.0, 4.0]
    assert s["labels"] == ["controller.K=0.5", "controller.K=2.0", "controller.K=4.0"]
    per_point = lab.result(sweep)["sweep"]
    assert s["metrics"]["energy"]["mean"] == pytest.approx([p["statistics"]["energy"]["mean"] for p in per_point],
                                                           rel=1e-12)
    # a paper case's claims, measured on the job as `attlab verify` measures them (one member, the file's seed)
    d = strict_json(httpx.get(f"{srv.url}/api/jobs/{paper}/digest", params={"samples": 10}))
    rows, _ = evaluate(read_document(SCENARIOS / "hu2017/literal_gains.yaml"))
    assert [c["id"] for c in d["claims"]] == [r.claim for r in rows]
    for c, r in zip(d["claims"], rows):
        assert c["status"] == r.status
        if r.measured is None or np.isinf(r.measured):
            assert c["measured"] is None and c["measured_text"] in ("never", "-inf", None)
        else:
            assert c["measured"] == pytest.approx(r.measured, rel=1e-9)
    assert "attlab verify" in d["claims_note"]


def test_pages_are_autoescaped():
    from web.pages import render

    page = render("message.html", title="<b>x</b>", text="<script>alert(1)</script>").body.decode()
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in page and "<script>alert" not in page
    assert "&lt;b&gt;x&lt;/b&gt;" in page


def test_job_pages_are_served(srv, mc_job):
    assert httpx.get(f"{srv.url}/jobs/nope").status_code == 404
    page = httpx.get(f"{srv.url}/jobs/{mc_job}")
    assert page.status_code == 200 and f'AttlabJobs.jobPage("{mc_job}")' in page.text
    assert f'href="/api/jobs/{mc_job}/result?format=npz"' in page.text
    jobs = httpx.get(f"{srv.url}/jobs", params={"scenario": PEER}).text
    assert f'<option value="{PEER}" selected>' in jobs
    assert 'href="/jobs"' in httpx.get(srv.url + "/").text
    js = httpx.get(srv.url + "/static/jobs.js")
    assert js.status_code == 200 and js.headers["content-type"].startswith("text/javascript")
    assert "AttlabJobs" in js.text
    for bad in ("/static/nope.js", "/static/..%2Fpages.py", "/static/pages.py"):
        assert httpx.get(srv.url + bad).status_code == 404
    # nothing is loaded from another host
    for html in (page.text, jobs):
        assert "http://" not in html and "https://" not in html


def test_templates_and_scripts_are_package_data():
    globs = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["web"]
    shipped = [p for p in (ROOT / "web").rglob("*") if p.is_file() and p.parent.name in ("templates", "static")]
    assert shipped
    for p in shipped:
        rel = p.relative_to(ROOT / "web").as_posix()
        assert any(fnmatch.fnmatch(rel, g) for g in globs), f"web/{rel} is not in pyproject.toml's package-data"
    deps = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    assert any(d.lower().startswith("jinja2") for d in deps)


def test_a_built_wheel_carries_the_templates_and_scripts(tmp_path):
    """A non-editable install gets the pages: build a wheel from a copy of the sources."""
    import shutil
    import subprocess
    import zipfile

    src = tmp_path / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    for name in ("sim_core", "attlab", "server", "web", "scenarios"):
        shutil.copytree(ROOT / name, src / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    out = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", str(src),
                          "-w", str(tmp_path / "dist")], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    (wheel,) = (tmp_path / "dist").glob("*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {f"web/{p.relative_to(ROOT / 'web').as_posix()}" for d in ("templates", "static")
                for p in (ROOT / "web" / d).iterdir() if p.is_file()}
    assert {"web/templates/job.html", "web/templates/jobs.html", "web/static/jobs.js"} <= expected
    assert expected <= names, sorted(expected - names)
