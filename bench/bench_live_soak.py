"""Live-session soak: memory of one session over time, and connect/disconnect cycles.

Starts ``attlab serve`` on loopback, opens one live session, keeps a WebSocket viewer on it
for ``--minutes`` (default 30) at 10x speed with resets at the end of each run, sampling the
resident memory of the server and of the session process; then opens and closes
``--cycles`` (default 100) sessions and WebSocket connections, and counts the live sessions
and child processes left. Prints the figures; nothing here is a test.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import sys
import tempfile
import time
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests import helpers  # noqa: E402
from tests.helpers import LabServer  # noqa: E402


def rss_mb(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


def children(pid: int) -> list[int]:
    out = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                ppid = int(next(l for l in (p / "status").read_text().splitlines() if l.startswith("PPid:")).split()[1])
            except (OSError, StopIteration, ValueError):
                continue
            if ppid == pid:
                out.append(int(p.name))
    return out


def descendants(pid: int) -> set[int]:
    seen, todo = set(), [pid]
    while todo:
        for c in children(todo.pop()):
            if c not in seen:
                seen.add(c)
                todo.append(c)
    return seen


def open_session(srv):
    return helpers.open_session(srv.url, "demos/spacecraft_slew")


async def soak(srv, sid, token, minutes: float):
    url = f"ws://127.0.0.1:{srv.port}/ws/live/{sid}?token={token}"
    import websockets

    pid = helpers.session_pid(srv)
    samples = []
    async with websockets.connect(url, max_size=None) as ws:
        await ws.send(json.dumps({"cmd": "speed", "value": 10}))
        end = time.monotonic() + 60 * minutes
        next_sample = time.monotonic()
        while time.monotonic() < end:
            msg = json.loads(await ws.recv())
            if msg.get("type") == "frame" and msg["status"] == "finished":
                await ws.send(json.dumps({"cmd": "reset"}))
            if time.monotonic() >= next_sample:
                samples.append((time.monotonic(), rss_mb(srv.proc.pid), rss_mb(pid)))
                next_sample += max(1.0, 6.0 * minutes)
    return samples


async def cycle(srv, n: int):
    import websockets

    for _ in range(n):
        sid, token = open_session(srv)
        async with websockets.connect(f"ws://127.0.0.1:{srv.port}/ws/live/{sid}?token={token}") as ws:
            await ws.recv()
        httpx.delete(f"{srv.url}/api/live/{sid}", params={"token": token})


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=30.0)
    ap.add_argument("--cycles", type=int, default=100)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        srv = LabServer(Path(d), "--workers", "1", "--max-sessions", "200", "--max-sessions-per-client", "200").start()
        try:
            sid, token = open_session(srv)
            samples = asyncio.run(soak(srv, sid, token, args.minutes))
            t0 = samples[0][0]
            print("t (s)   server RSS (MB)   session RSS (MB)")
            for t, a, b in samples:
                print(f"{t - t0:7.0f}   {a:15.1f}   {b:16.1f}")
            first, last = samples[min(1, len(samples) - 1)], samples[-1]
            print(f"session memory growth after warm-up: {last[2] - first[2]:+.1f} MB over {(last[0] - first[0]) / 60:.1f} min")
            httpx.delete(f"{srv.url}/api/live/{sid}", params={"token": token})
            before = descendants(srv.proc.pid)
            t = time.perf_counter()
            asyncio.run(cycle(srv, args.cycles))
            time.sleep(3)
            after = descendants(srv.proc.pid)
            info = httpx.get(f"{srv.url}/openapi.json").status_code
            print(f"{args.cycles} open/connect/close cycles in {time.perf_counter() - t:.1f} s; "
                  f"server descendants before {len(before)}, after {len(after)}; server answering: {info == 200}")
        finally:
            srv.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
