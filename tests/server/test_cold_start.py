"""A lab server started on an empty kernel cache, with 20 jobs submitted at once the moment
it answers: the server builds the cache once, in its own process, before any worker starts,
and every job completes; the undispersed ones give the Basilisk peer's numbers."""

import os
from concurrent.futures import ThreadPoolExecutor

import httpx
import numpy as np

from server.client import LabClient
from tests.helpers import LabServer, open_session, wait_until
from tests.test_kernel_cache import PEER, Q_BASILISK


def test_cold_cache_server_completes_twenty_concurrent_jobs(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("ATTLAB_CACHE_DIR", "NUMBA_CACHE_DIR")}
    cache = tmp_path / "cache"
    srv = LabServer(tmp_path / "data", "--workers", "2", "--cache-dir", str(cache), env=env).start()
    try:
        lab = LabClient(srv.url)
        members = [1 + i % 3 for i in range(20)]
        with ThreadPoolExecutor(8) as pool:
            jobs = list(pool.map(lambda i: LabClient(srv.url).submit(PEER, members=members[i], seed=i), range(20)))
        for job, m in zip(jobs, members):
            info = lab.wait(job)
            assert info["status"] == "done", info
            q = np.asarray(lab.signals(job, signals=["q"])["q"])
            assert q.shape[0] == m and np.isfinite(q).all()
            if m == 1:  # a single run is the nominal scenario: Basilisk's
                np.testing.assert_allclose(q[0, -1], Q_BASILISK, atol=1e-6)
        assert len(list(cache.glob("kernels/*/MANIFEST.json"))) == 1
    finally:
        srv.stop()


def _builders(cache) -> list[int]:
    """Processes building compiled loops into ``cache`` (kernel_cache.build_parts_in_background)."""
    from pathlib import Path

    out = []
    for p in Path("/proc").iterdir():
        if not p.name.isdigit():
            continue
        try:
            cmd = (p / "cmdline").read_bytes()
            env = (p / "environ").read_bytes()
        except OSError:
            continue
        if b"compiled_loop.warm" in cmd and f"ATTLAB_CACHE_DIR={cache}".encode() in env.split(b"\0"):
            out.append(int(p.name))
    return out


def test_a_stopped_server_stops_its_loop_builder_and_the_cache_stays_usable(tmp_path):
    """On an empty cache the server builds the compiled loops in a background process; stopped
    (Ctrl-C) while that runs, it ends the builder too, and the loop it left half-built is
    built again by the next run that needs it. A live session opened during the build steps
    in Python from its first frame instead of waiting for the loop."""
    import json
    import signal
    import subprocess
    import sys
    import time

    from tests.conftest import ROOT

    env = {k: v for k, v in os.environ.items() if k not in ("ATTLAB_CACHE_DIR", "NUMBA_CACHE_DIR")}
    cache = tmp_path / "cache"
    srv = LabServer(tmp_path / "data", "--cache-dir", str(cache), env=env).start()
    try:
        pids = _builders(cache)
        assert len(pids) == 1, pids  # building, the default scenario's loop first
        # a live session opened meanwhile does not wait for that loop: it steps in Python
        sid, token = open_session(srv.url, "demos/spacecraft_slew")
        def loop_built() -> bool:
            return bool(list(cache.glob("kernels/*/MANIFEST.wheeled_spacecraft.json"))) or _builders(cache) != pids

        # frames must come before the loop's build ends (the build bounds the wait)
        while (state := httpx.get(f"{srv.url}/api/live/{sid}", timeout=10).json())["step"] == 0 and not loop_built():
            time.sleep(0.2)
        assert not loop_built() and state["step"] > 0, state
        assert state["compiled"] is False and state["status"] == "running", state
        assert all(np.isfinite(v).all() for v in map(np.asarray, state["signals"].values()))
        srv.proc.send_signal(signal.SIGINT)  # the server only, as a terminal's Ctrl-C reaches uvicorn
        srv.proc.wait(timeout=30)
        # the builder it started goes with it (were it left behind, this waits until pytest's timeout)
        wait_until(lambda: _builders(cache) == [], "the server's loop builder to exit")
    finally:
        srv.stop()
    r = subprocess.run([sys.executable, "-m", "attlab.cli", "run", "hu2017/case_c", "--json", "--cache-dir", str(cache)],
                       cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    summary = json.loads(r.stdout)
    assert summary["status"] == "done" and summary["compiled"] is True
    code = "from sim_core import kernel_cache as k; print(k.problem(), k.part_problem('wheeled_spacecraft'))"
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=dict(env, ATTLAB_CACHE_DIR=str(cache)),
                         capture_output=True, text=True)
    assert out.stdout.split() == ["None", "None"], out.stdout + out.stderr
