"""Batch jobs over REST against a real server: submit, progress, results in each format,
Monte Carlo chunking, sweeps, cancellation, and bad requests."""

import csv
import io

import httpx
import numpy as np
import pytest

from server.client import LabClient, LabError
from sim_core.scenario import read_document
from sim_core.simulation import Simulation
from tests.conftest import SCENARIOS

PEER = "peers/basilisk_mrp_feedback"


def short(duration=5.0):
    return {"integrator.duration": duration}


def test_monte_carlo_job_matches_local_run_whatever_the_chunking(lab_server):
    srv = lab_server("--workers", "2", "--chunk-members", "3")
    lab = LabClient(srv.url)
    job = lab.submit(PEER, members=10, seed=4, overrides=short())
    events = list(lab.events(job))
    assert events[-1]["status"] == "done"
    progress = [e["progress"] for e in events]
    assert progress == sorted(progress) and progress[-1] == 1.0
    info = lab.job(job)
    assert info["chunks"] == 4 and info["members"] == 10
    sig = lab.signals(job, signals=["q", "omega"])
    doc = read_document(SCENARIOS / f"{PEER}.yaml")
    doc["integrator"]["duration"] = 5.0
    local = Simulation.from_document(doc, members=10, seed=4).run()
    np.testing.assert_array_equal(sig["q"], local.signals["q"])
    np.testing.assert_array_equal(sig["omega"], local.signals["omega"])
    summary = lab.result(job)
    np.testing.assert_allclose(summary["metrics"]["energy"], local.metrics["energy"], rtol=1e-12)
    st = summary["statistics"]["energy"]
    assert st["mean"] == pytest.approx(float(np.mean(local.metrics["energy"])))
    assert st["p5"] <= st["p50"] <= st["p95"]


def test_result_formats_and_selection(lab_server):
    srv = lab_server()
    lab = LabClient(srv.url)
    job = lab.submit(PEER, members=3, seed=1, overrides=short(1.0))
    assert lab.wait(job)["status"] == "done"
    js = httpx.get(f"{srv.url}/api/jobs/{job}/result", params={"format": "json", "members": "2", "signals": "omega"}).json()
    assert js["members"] == [2] and list(js["signals"]) == ["omega"]
    npz = lab.signals(job, members=[2], signals=["omega"])
    np.testing.assert_allclose(np.asarray(js["signals"]["omega"]), npz["omega"])
    text = httpx.get(f"{srv.url}/api/jobs/{job}/result", params={"format": "csv", "members": "0,2", "signals": "q"}).text
    rows = list(csv.DictReader(io.StringIO(text)))
    assert {r["member"] for r in rows} == {"0", "2"} and set(rows[0]) == {"member", "t", "q_0", "q_1", "q_2", "q_3"}
    all_q = lab.signals(job, signals=["q"])["q"]
    assert float(rows[-1]["q_3"]) == all_q[2, -1, 3]
    bad = httpx.get(f"{srv.url}/api/jobs/{job}/result", params={"format": "json", "signals": "nope"})
    assert bad.status_code == 422 and bad.json()["detail"][0]["path"] == "signals"
    bad = httpx.get(f"{srv.url}/api/jobs/{job}/result", params={"format": "json", "members": "9"})
    assert bad.status_code == 422 and bad.json()["detail"][0]["path"] == "members"


def test_sweep_runs_the_cross_product(lab_server):
    srv = lab_server()
    lab = LabClient(srv.url)
    job = lab.submit(PEER, members=2, seed=2, overrides=short(10.0),
                     sweep={"controller.K": [0.5, 2.0], "controller.P": [3.0, 6.0, 12.0]})
    assert lab.wait(job)["status"] == "done"
    s = lab.result(job)
    assert s["members"] == 12 and len(s["sweep"]) == 6
    assert s["sweep"][0]["values"] == {"controller.K": 0.5, "controller.P": 3.0}
    assert s["member_point"] == [p for p in range(6) for _ in range(2)]
    energy = [pt["statistics"]["energy"]["mean"] for pt in s["sweep"]]
    assert len(set(round(e, 9) for e in energy)) == 6  # each point really ran its own gains
    # member 0 of point 0 equals a local run with those gains
    doc = read_document(SCENARIOS / f"{PEER}.yaml")
    doc["integrator"]["duration"] = 10.0
    doc["controller"].update(K=0.5, P=3.0)
    local = Simulation.from_document(doc, members=2, seed=2).run()
    assert s["metrics"]["energy"][0] == pytest.approx(float(local.metrics["energy"][0]), rel=1e-12)


def test_cancel(lab_server):
    srv = lab_server("--workers", "1")
    lab = LabClient(srv.url)
    # a sensor model keeps it out of the compiled loop: it steps in Python, long enough to cancel
    long_job = lab.submit(PEER, members=1, overrides={"integrator.duration": 2000.0, "sensors.rate_gyro.noise_std": 0.0})
    queued = lab.submit(PEER, members=1, overrides=short(1.0))
    for _ in range(100):
        if lab.job(long_job)["status"] == "running":
            break
        import time; time.sleep(0.1)
    info = lab.cancel(long_job)
    assert info["status"] == "cancelled"
    assert lab.wait(queued)["status"] == "done"  # the next job got the worker
    assert lab.job(long_job)["status"] == "cancelled"
    r = httpx.get(f"{srv.url}/api/jobs/{long_job}/result")
    assert r.status_code == 409


def test_job_list_and_websocket(lab_server):
    srv = lab_server()
    lab = LabClient(srv.url)
    job = lab.submit(PEER, overrides=short(2.0))
    import asyncio
    import json

    import websockets

    async def follow():
        async with websockets.connect(f"ws://127.0.0.1:{srv.port}/api/jobs/{job}/ws") as ws:
            msgs = []
            async for m in ws:
                msgs.append(json.loads(m))
            return msgs

    msgs = asyncio.run(follow())
    assert msgs[-1]["status"] == "done"
    assert any(j["id"] == job for j in lab.jobs())


@pytest.mark.parametrize("body, status, path", [
    ({"scenario": PEER, "members": 0}, 422, "members"),
    ({"scenario": PEER, "members": 10**9}, 422, "members"),
    ({"scenario": "no/such"}, 422, "scenario"),
    ({"scenario": PEER, "overrides": {"controller.K": -1}}, 422, "scenario.controller.mrp_feedback.K"),
    ({"scenario": PEER, "overrides": {"plant.initial.q": [0, 0, 0, 0]}}, 422, "scenario.plant.rigid_spacecraft.initial.q"),
    ({"scenario": PEER, "sweep": {"controller.P": [1.0, "x"]}}, 422, "sweep[1].controller.mrp_feedback.P"),
    ({"scenario": PEER, "sweep": {"controller.P": []}}, 422, "sweep.controller.P"),
    ({"scenario": PEER, "surprise": 1}, 422, "surprise"),
    ({"scenario": PEER, "overrides": {"integrator.step": 1e-9}}, 422, "scenario.integrator"),
])
def test_bad_job_requests_name_the_field(lab_server, body, status, path):
    srv = lab_server()
    r = httpx.post(f"{srv.url}/api/jobs", json=body)
    assert r.status_code == status, r.text
    assert any(d["path"] == path for d in r.json()["detail"]), r.json()


def test_validate_endpoint_and_oversized_body(lab_server):
    srv = lab_server()
    doc = read_document(SCENARIOS / f"{PEER}.yaml")
    assert httpx.post(f"{srv.url}/api/scenarios/validate", json=doc).json() == {"valid": True, "name": "basilisk_mrp_feedback"}
    doc["plant"]["inertia"] = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]
    r = httpx.post(f"{srv.url}/api/scenarios/validate", json=doc)
    assert r.status_code == 422
    d = r.json()["detail"][0]
    assert d["path"] == "scenario.plant.rigid_spacecraft.inertia" and "positive definite" in d["message"]
    big = {"scenario": PEER, "overrides": {"description": "x" * 3_000_000}}
    assert httpx.post(f"{srv.url}/api/jobs", json=big).status_code == 413
    sc = httpx.get(f"{srv.url}/api/scenarios").json()
    assert any(s["id"] == "hu2017/case_b" and s["claims"] >= 4 for s in sc)
    one = httpx.get(f"{srv.url}/api/scenarios/hu2017/case_b").json()
    assert one["document"]["name"] == "hu2017_case_b" and one["claims"]
    assert httpx.get(f"{srv.url}/api/scenarios/nope").status_code == 404
    assert httpx.get(f"{srv.url}/openapi.json").json()["info"]["title"] == "Attitude Lab"


def test_client_errors_and_submit_cli(lab_server, tmp_path):
    import json
    import subprocess
    import sys

    srv = lab_server()
    lab = LabClient(srv.url)
    with pytest.raises(LabError) as e:
        lab.submit(PEER, members=0)
    assert e.value.status == 422
    out = subprocess.run([sys.executable, "-m", "attlab.cli", "submit", PEER, "--server", srv.url, "--members", "3",
                          "--set", "integrator.duration=2.0", "--out", str(tmp_path / "o")],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    res = json.loads(out.stdout.strip().splitlines()[-1])
    assert res["status"] == "done"
    assert np.load(tmp_path / "o" / "signals.npz")["q"].shape[:2] == (3, 201)
    out = subprocess.run([sys.executable, "-m", "attlab.cli", "submit", PEER, "--server", srv.url, "--set",
                          "controller.K=-2"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "controller.mrp_feedback.K" in out.stderr


def test_a_worker_process_runs_nicer_than_the_server_and_the_live_sessions(tmp_path):
    """A local worker process lowers its own priority JOB_NICENESS steps before it runs its
    chunk (batch work takes the CPU the server and the live sessions leave), and still
    delivers the chunk."""
    import multiprocessing as mp
    import os

    from server.worker import JOB_NICENESS, process_entry
    from web.live_session import SESSION_NICENESS

    assert JOB_NICENESS > SESSION_NICENESS > 0
    doc = read_document(SCENARIOS / "peers" / "basilisk_mrp_feedback.yaml")
    parent, child = mp.Pipe(duplex=False)
    out = tmp_path / "chunk.npz"
    p = mp.get_context("spawn").Process(target=process_entry, args=(
        {"doc": doc, "point": {"integrator.duration": 3.0}, "members": 2, "seed": 1, "member_offset": 0,
         "disperse": False}, str(out), child))
    p.start()
    child.close()
    kind, _ = parent.recv()
    nice = os.getpriority(os.PRIO_PROCESS, p.pid)  # the process exists until it is joined
    while kind == "progress":
        kind, _ = parent.recv()
    p.join(60)
    assert kind == "done" and out.stat().st_size > 0
    assert nice == min(19, os.getpriority(os.PRIO_PROCESS, 0) + JOB_NICENESS)
