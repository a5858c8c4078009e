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
    def __init__(self, data: Path, *args: str, env: dict[str, str] | None = None, start_timeout: float = 30.0):
        self.data = data
        self.args = list(args)
        self.env = env
        self.start_timeout = start_timeout
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.proc = None

    def start(self) -> "LabServer":
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "attlab.cli", "serve", "--port", str(self.port), "--data", str(self.data), *self.args],
            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, start_new_session=True, env=self.env)
        end = time.monotonic() + self.start_timeout
        while time.monotonic() < end:
            if self.proc.poll() is not None:
                raise RuntimeError(f"server exited with {self.proc.returncode}")
            try:
                if httpx.get(self.url + "/api/scenarios", timeout=1).status_code == 200:
                    return self
            except httpx.HTTPError:
                time.sleep(0.1)
        raise RuntimeError("server did not start")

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


def verify_rows(*refs: str) -> list[dict]:
    """``attlab verify REF... --json`` in a subprocess: one row per claim."""
    import json

    out = subprocess.run([sys.executable, "-m", "attlab.cli", "verify", *refs, "--json"], capture_output=True, text=True)
    assert out.returncode in (0, 1), out.stderr
    return json.loads(out.stdout)
