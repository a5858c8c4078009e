"""Shared test helpers: a real lab server in its own process group on a free loopback port."""

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LabServer:
    def __init__(self, data: Path, *args: str, env: dict[str, str] | None = None):
        self.data = data
        self.args = list(args)
        self.env = env
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.proc = None

    def start(self) -> "LabServer":
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "attlab.cli", "serve", "--port", str(self.port), "--data", str(self.data), *self.args],
            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, start_new_session=True, env=self.env)
        # it waits as long as the server takes to start (building kernels on a cold cache can take
        # minutes): pytest's timeout is the hang guard, and an exited server fails at once
        while True:
            if self.proc.poll() is not None:
                raise RuntimeError(f"server exited with {self.proc.returncode}")
            try:
                if httpx.get(self.url + "/api/scenarios", timeout=10).status_code == 200:
                    return self
            except httpx.HTTPError:
                pass
            time.sleep(0.1)

    def kill(self) -> None:
        """SIGKILL the server and every process it started (its workers)."""
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.proc.wait(timeout=10)

    def stop(self) -> None:
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                pass
        if self.proc:
            try:
                os.killpg(self.proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass


def wait_until(condition, what: str, poll: float = 0.1, give_up=None):
    """Poll ``condition()`` until it returns something truthy, and return that. There is no time
    limit: a state that never comes is stopped by the suite's hang guard (pyproject.toml's pytest
    ``timeout``), so no test bounds how fast anything happens (speed is bench/'s). ``give_up()``,
    when given and truthy, fails at once with ``what`` (e.g. the process that should get there
    has exited)."""
    while True:
        v = condition()
        if v:
            return v
        if give_up is not None and give_up():
            raise AssertionError(f"gave up waiting for {what}")
        time.sleep(poll)


def verify_rows(*refs: str) -> list[dict]:
    """``attlab verify REF... --json`` in a subprocess: one row per claim."""
    import json

    out = subprocess.run([sys.executable, "-m", "attlab.cli", "verify", *refs, "--json"], capture_output=True, text=True)
    assert out.returncode in (0, 1), out.stderr
    return json.loads(out.stdout)


def open_session(url: str, scenario: str = "demos/quadrotor_step", **fields) -> tuple[str, str]:
    """Open a live session as the gallery's button does (a POST) and return (id, token). The
    POST starts a session process, which takes as long as the machine needs: it waits without
    a time limit (the suite's hang guard, pyproject.toml's pytest ``timeout``, fails a test
    that never gets an answer)."""
    r = httpx.post(f"{url}/live/new", data={"scenario": scenario, **fields}, timeout=None)
    assert r.status_code == 303, r.text
    sid, token = r.headers["location"].split("/live/")[1].split("?token=")
    return sid, token


def process_group_sockets(pgid: int) -> dict[int, set[int]]:
    """Every process of process group ``pgid`` (a server started with start_new_session) and
    the TCP ports it listens on, read from /proc (Linux)."""
    inode_pid: dict[str, int] = {}
    pids: dict[int, set[int]] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text()
            if int(stat.rsplit(")", 1)[1].split()[2]) != pgid:
                continue
            pids[int(entry)] = set()
            for fd in os.listdir(f"/proc/{entry}/fd"):
                link = os.readlink(f"/proc/{entry}/fd/{fd}")
                if link.startswith("socket:["):
                    inode_pid[link[8:-1]] = int(entry)
        except (OSError, ValueError, IndexError):
            continue
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            f = line.split()
            if f[3] == "0A" and f[9] in inode_pid:  # LISTEN
                pids[inode_pid[f[9]]].add(int(f[1].rsplit(":", 1)[1], 16))
    return pids


def session_pid(srv: "LabServer", exclude: set[int] = frozenset()) -> int:
    """The pid of a live session's process: the server's process that listens on two ports
    (its Viser views) other than the server's own."""
    found = [pid for pid, ports in process_group_sockets(srv.proc.pid).items()
             if len(ports - {srv.port}) >= 2 and pid not in exclude]
    assert found, "no live-session process found"
    return max(found)


def compiled_and_python(doc, members=1, **kw):
    """The same run compiled (the path the lab picks) and Python-stepped, seed 3: the compiled
    Simulation and both Results."""
    from sim_core.simulation import Simulation

    fast = Simulation.from_document(doc, members=members, seed=3, compiled=True)
    slow = Simulation.from_document(doc, members=members, seed=3, compiled=False)
    return fast, fast.run(**kw), slow.run(**kw)


def assert_same_run(a, b, tol):
    """Two Results agree: signals and metrics to ``tol``, statuses and events exactly."""
    import numpy as np

    assert sorted(a.signals) == sorted(b.signals)
    np.testing.assert_array_equal(a.t, b.t)
    for k in a.signals:
        np.testing.assert_allclose(a.signals[k], b.signals[k], rtol=0, atol=tol, err_msg=k)
    for k in a.metrics:
        np.testing.assert_allclose(a.metrics[k], b.metrics[k], rtol=0, atol=tol, err_msg=k)
    assert [m.__dict__ for m in a.members] == [m.__dict__ for m in b.members]
    assert [(round(t, 9), p, v) for t, p, v in a.events] == [(round(t, 9), p, v) for t, p, v in b.events]


def bundled_cases(entries) -> list:
    """``pytest.param(scenario id, variant)`` for every bundled scenario in ``entries`` and
    each of its variants (None: the scenario as written)."""
    import pytest

    from sim_core.scenario import read_document

    out = []
    for e in entries:
        doc = read_document(e.path)
        out += [pytest.param(e.id, v, id=f"{e.id}[{v}]") for v in [None] + sorted(doc.get("variants") or {})]
    return out


def assert_every_case_runs_in(entries, loop, at_least: int) -> None:
    """Every scenario of ``entries``, every variant and every controller option it can switch
    to runs compiled, by ``loop`` (None: by any loop); and there are at least ``at_least`` cases."""
    from sim_core import catalog, compiled_loop
    from sim_core.scenario import read_document, variant_document
    from sim_core.simulation import Simulation

    cases = bundled_cases(entries)
    for sid, v in (c.values for c in cases):
        sim = Simulation.from_document(variant_document(read_document(catalog.resolve(sid)), v))
        for name in sim.controllers:
            sim.set_switch("controller", name)
            assert compiled_loop.not_covered(sim) is None, (sid, v, name, compiled_loop.not_covered(sim))
            assert loop is None or compiled_loop.loop_for(sim) is loop, (sid, v, name)
    assert len(cases) >= at_least
