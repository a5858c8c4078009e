"""A terminal's Ctrl-C reaches every process of the foreground process group at once: the lab
server, its job workers and its live sessions. The lab stops, every one of its processes
exits, and nothing is printed but the lab's own lines (no traceback from a process that was
interrupted in the middle of its work)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import httpx

from server.client import LabClient
from tests.conftest import ROOT
from tests.helpers import free_port, open_session, process_group_sockets, wait_until
from tests.test_kernel_cache import PEER


def test_ctrl_c_stops_the_server_its_workers_and_its_sessions_without_a_traceback(tmp_path):
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    log = tmp_path / "serve.log"
    with open(log, "wb") as out:
        proc = subprocess.Popen([sys.executable, "-m", "attlab.cli", "serve", "--port", str(port), "--data",
                                 str(tmp_path / "data"), "--workers", "2"], cwd=ROOT, stdout=out,
                                stderr=subprocess.STDOUT, start_new_session=True)
    try:
        def answers() -> bool:
            assert proc.poll() is None, log.read_text()
            try:
                return httpx.get(f"{url}/api/scenarios", timeout=10).status_code == 200
            except httpx.HTTPError:
                return False

        wait_until(answers, "the lab server to answer")
        lab = LabClient(url)
        job = lab.submit(PEER, members=2, seed=1)
        assert lab.wait(job)["status"] == "done"
        sid, _ = open_session(url, "demos/spacecraft_slew")
        wait_until(lambda: httpx.get(f"{url}/api/live/{sid}", timeout=10).json()["step"] > 0,
                   "the live session to step")
        group = set(process_group_sockets(proc.pid))
        assert len(group) >= 3, group  # the server, a worker and the session at least
        os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does
        proc.wait()
        wait_until(lambda: not process_group_sockets(proc.pid), "every process of the lab to exit")
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=10)
    text = log.read_text()
    assert "Traceback" not in text and "KeyboardInterrupt" not in text, text[-4000:]
