"""Faults against a real server: a killed worker, a killed server, a Dask cluster."""

import os
import signal
import sqlite3
import subprocess
import sys

import httpx
import numpy as np
import pytest

from server.client import LabClient
from server.storage import sha256_file
from tests.helpers import wait_until

PEER = "peers/basilisk_mrp_feedback"
# a sensor model keeps the peer out of the compiled loop, so the job steps in Python and runs
# long enough (about a second per 60 simulated seconds) to be killed while it runs
SLOW = {"sensors.rate_gyro.noise_std": 0.0}


def wait_running(lab, job):
    """The job's info once a worker runs it; fails at once if it ended without running."""
    def running():
        info = lab.job(job)
        if info["status"] in ("done", "failed", "cancelled", "diverged"):
            raise AssertionError(f"job {job} ended before it was seen running: {info}")
        return info if info["status"] == "running" and info["workers"] else None
    return wait_until(running, f"job {job} to run", poll=0.05)


def test_killed_worker_fails_only_its_job(lab_server):
    srv = lab_server("--workers", "2", "--max-attempts", "1")
    lab = LabClient(srv.url)
    victim = lab.submit(PEER, overrides={"integrator.duration": 500.0, **SLOW})
    other = lab.submit(PEER, members=4, seed=3, overrides={"integrator.duration": 10.0})
    pid = wait_running(lab, victim)["workers"][0]
    os.kill(pid, signal.SIGKILL)
    info = lab.wait(victim)
    assert info["status"] == "failed"
    assert f"worker process {pid} died" in info["error"] and "SIGKILL" in info["error"]
    assert lab.wait(other)["status"] == "done"
    again = lab.submit(PEER, overrides={"integrator.duration": 1.0})  # the server still takes work
    assert lab.wait(again)["status"] == "done"


def test_killed_worker_is_retried_once(lab_server):
    srv = lab_server("--workers", "1")  # default: two attempts
    lab = LabClient(srv.url)
    job = lab.submit(PEER, overrides={"integrator.duration": 60.0, **SLOW})
    pid = wait_running(lab, job)["workers"][0]
    os.kill(pid, signal.SIGKILL)
    info = lab.wait(job)
    assert info["status"] == "done"
    q = lab.signals(job, signals=["q"])["q"]
    assert q.shape[1] == 6001


def test_bad_scenario_fails_its_job_not_the_worker(lab_server, scenario_doc):
    srv = lab_server("--workers", "1")
    lab = LabClient(srv.url)
    doc = scenario_doc(PEER)
    doc["record"] = ["q", "no_such_signal"]  # valid document, fails when the run starts
    bad = lab.submit(doc)
    good = lab.submit(PEER, overrides={"integrator.duration": 1.0})
    info = lab.wait(bad)
    assert info["status"] == "failed" and "no_such_signal" in info["error"]
    assert lab.wait(good)["status"] == "done"


def test_server_killed_with_queued_and_running_jobs(lab_server, tmp_path):
    data = tmp_path / "lab"
    srv = lab_server("--workers", "1", data=data)
    lab = LabClient(srv.url)
    done_job = lab.submit(PEER, members=3, seed=9, overrides={"integrator.duration": 2.0})
    assert lab.wait(done_job)["status"] == "done"
    before = lab.signals(done_job)
    sha = lab.job(done_job)["result_sha256"]
    running = lab.submit(PEER, overrides={"integrator.duration": 150.0, **SLOW})
    queued = [lab.submit(PEER, members=2, seed=i, overrides={"integrator.duration": 3.0}) for i in range(3)]
    wait_running(lab, running)
    srv.kill()  # SIGKILL the server and its workers
    # the database is intact on disk
    db = sqlite3.connect(data / "lab.sqlite")
    assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    db.close()
    srv2 = lab_server("--workers", "2", data=data)
    lab2 = LabClient(srv2.url)
    ids = {j["id"] for j in lab2.jobs()}
    assert ids == {done_job, running, *queued}
    info = lab2.job(done_job)
    assert info["status"] == "done" and info["result_sha256"] == sha
    assert sha256_file(data / "jobs" / done_job / "result.npz") == sha
    after = lab2.signals(done_job)
    np.testing.assert_array_equal(before["q"], after["q"])
    for j in [running, *queued]:  # the interrupted job re-runs, the queued ones run
        assert lab2.wait(j)["status"] == "done"


def test_unwritable_data_dir_is_a_clear_startup_error(tmp_path):
    target = tmp_path / "file-not-dir"
    target.write_text("x")
    r = subprocess.run([sys.executable, "-m", "attlab.cli", "serve", "--port", "0", "--data", str(target)],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "data directory" in r.stderr


def test_dask_local_cluster_gives_identical_results(lab_server):
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None, scheduler_port=0) as cluster:
        srv = lab_server("--dask", cluster.scheduler_address, "--chunk-members", "2")
        lab = LabClient(srv.url)
        job = lab.submit(PEER, members=5, seed=8, overrides={"integrator.duration": 3.0})
        assert lab.wait(job)["status"] == "done"
        via_dask = lab.signals(job)
    local = lab_server("--chunk-members", "5")
    lab_l = LabClient(local.url)
    job_l = lab_l.submit(PEER, members=5, seed=8, overrides={"integrator.duration": 3.0})
    assert lab_l.wait(job_l)["status"] == "done"
    via_local = lab_l.signals(job_l)
    for k in ("q", "omega", "torque"):
        np.testing.assert_array_equal(via_dask[k], via_local[k])


def test_data_dir_failure_on_a_job_is_a_clear_error(lab_server, tmp_path):
    data = tmp_path / "lab"
    srv = lab_server("--workers", "1", data=data)
    lab = LabClient(srv.url)
    blocker = lab.submit(PEER, overrides={"integrator.duration": 20.0, **SLOW})
    victim = lab.submit(PEER, overrides={"integrator.duration": 1.0})
    # the victim's result folder becomes a file: every write there fails (as on a full disk)
    job_dir = data / "jobs" / victim
    for f in job_dir.iterdir():
        spec = f.read_bytes() if f.name == "spec.json" else None
    import shutil

    shutil.rmtree(job_dir)
    job_dir.write_text("not a directory")
    info = lab.wait(victim)
    assert info["status"] == "failed" and "cannot" in info["error"] and victim in info["error"]
    assert lab.wait(blocker)["status"] == "done"  # the others are not affected
    assert spec is not None
    assert lab.wait(lab.submit(PEER, overrides={"integrator.duration": 1.0}))["status"] == "done"
