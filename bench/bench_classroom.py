"""A classroom of live sessions: pace and toggle latency with N sessions on one server.

Starts ``attlab serve`` on loopback, opens N live sessions of ``hu2017/case_c`` (the paper's
full scheme at 1x real time) and one WebSocket client per session. After a warm-up each
client toggles the observer every 2 s (staggered across clients) and times the first frame
whose switches show the new value. Per session: pace = simulated seconds / wall seconds over
the window (target within 5% of 1), frames per second received (target 30); over all
toggles: p50 / p95 latency (target p95 < 100 ms); and the CPU time per frame delivered of the
lab server (which relays every frame) and of the session processes (which step and encode
them), what bounds the session count on a machine. ``--sweep`` repeats for several N and
reports the largest N meeting both targets. ``--compare-half`` turns compare mode on in every
other session (the scenario's ``pd_like`` option as a second run in lock-step, drawn as a
ghost and a second trace), so that half the sessions step two simulations.

``python bench/bench_classroom.py [--sessions 20] [--seconds 20] [--sweep 5,10,15,20,25] [--compare-half]``
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import httpx
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.helpers import LabServer  # noqa: E402

SCENARIO = "hu2017/case_c"
COMPARE_WITH = "pd_like"  # one of the scenario's controller_options


def _cpu_seconds(pid: int) -> float | None:
    """User + system CPU seconds of a process so far (None once it is gone)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _descendants(pid: int) -> list[int]:
    """Every process below ``pid`` (its job workers, kernel-cache builder, session processes)."""
    kids = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    parent = int(f.read().rsplit(")", 1)[1].split()[1])
            except OSError:
                continue
            if parent == pid:
                kids += [int(d), *_descendants(int(d))]
    return kids


def _is_session(pid: int) -> bool:
    """A live-session process (forked by the server's forkserver, whose command line it keeps;
    the forkserver itself and idle workers add next to nothing)."""
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return b"forkserver" in f.read()
    except OSError:
        return False


def open_session(srv) -> tuple[str, str]:
    r = httpx.post(f"{srv.url}/live/new", data={"scenario": SCENARIO}, timeout=120)
    if r.status_code != 303:
        raise RuntimeError(f"opening a session: {r.status_code} {r.text}")
    sid, token = r.headers["location"].split("/live/")[1].split("?token=")
    return sid, token


async def client(srv, sid, token, warmup, seconds, offset):
    import websockets

    frames, latencies = [], []
    url = f"ws://127.0.0.1:{srv.port}/ws/live/{sid}?token={token}"
    async with websockets.connect(url, max_size=None) as ws:
        start = time.monotonic()
        end = start + warmup + seconds
        next_toggle = start + warmup + offset
        pending = None  # (value, sent at)
        while time.monotonic() < end:
            msg = json.loads(await ws.recv())
            now = time.monotonic()
            if msg.get("type") != "frame":
                continue
            if now >= start + warmup:
                frames.append((now, msg["t"]))
            obs = msg["switches"].get("observer")
            if pending is not None and obs == pending[0]:
                latencies.append(now - pending[1])
                pending = None
            if pending is None and now >= next_toggle:
                pending = (not obs, time.monotonic())
                await ws.send(json.dumps({"cmd": "set", "path": "observer", "value": pending[0]}))
                next_toggle += 2.0
    return frames, latencies


async def run_clients(srv, sessions, warmup, seconds):
    n = len(sessions)
    tasks = [client(srv, sid, tok, warmup, seconds, 2.0 * i / n) for i, (sid, tok) in enumerate(sessions)]
    return await asyncio.gather(*tasks)


def start_compare(srv, sid, token) -> None:
    r = httpx.post(f"{srv.url}/api/live/{sid}/command", params={"token": token},
                   json={"cmd": "compare", "controller": COMPARE_WITH}, timeout=60)
    if r.status_code != 200 or not r.json().get("ok"):
        raise RuntimeError(f"starting the comparison: {r.status_code} {r.text[:300]}")


def measure(n: int, warmup: float, seconds: float, compare_half: bool = False) -> dict:
    with tempfile.TemporaryDirectory() as d:
        srv = LabServer(Path(d), "--workers", "1", "--max-sessions", str(n), "--max-sessions-per-client", str(n),
                        "--idle-timeout", "600")
        try:
            srv.start()
            t0 = time.perf_counter()
            sessions = []
            for i in range(n):
                sessions.append(open_session(srv))
                if compare_half and i % 2 == 0:  # from the start, as a teacher would
                    start_compare(srv, *sessions[-1])
            opened = time.perf_counter() - t0
            for sid, token in sessions:  # all from t = 0, so none ends (50 s) inside a slow opening
                for cmd in ("reset", "play"):  # a finished run stays paused after its reset
                    httpx.post(f"{srv.url}/api/live/{sid}/command", params={"token": token}, json={"cmd": cmd},
                               timeout=60)
            procs = _descendants(srv.proc.pid)
            session_procs = {p for p in procs if _is_session(p)}
            cpu0 = {p: _cpu_seconds(p) for p in [srv.proc.pid, *procs]}
            results = asyncio.run(run_clients(srv, sessions, warmup, seconds))
            cpu1 = {p: _cpu_seconds(p) for p in cpu0}
        finally:
            srv.stop()
    paces, rates, lat = [], [], []
    for frames, latencies in results:
        (w0, t0), (w1, t1) = frames[0], frames[-1]
        paces.append((t1 - t0) / (w1 - w0))
        rates.append((len(frames) - 1) / (w1 - w0))
        lat += latencies
    lat = np.asarray(lat) * 1e3
    # CPU per frame delivered (warm-up included, as the CPU clock runs through it): the lab
    # server (relaying every frame) and the session processes (stepping and encoding them)
    delivered = sum(len(frames) for frames, _ in results) * (warmup + seconds) / seconds
    spent = {p: cpu1[p] - cpu0[p] for p in cpu0 if cpu1[p] is not None and cpu0[p] is not None}
    server_cpu = spent.pop(srv.proc.pid, float("nan"))
    sessions_cpu = sum(v for p, v in spent.items() if p in session_procs)
    row = {"sessions": n, "compare": (n + 1) // 2 if compare_half else 0, "open_s": opened, "pace_min": min(paces), "pace_max": max(paces),
           "frames_per_s_min": min(rates), "toggles": int(lat.size),
           "latency_p50_ms": float(np.percentile(lat, 50)) if lat.size else float("nan"),
           "latency_p95_ms": float(np.percentile(lat, 95)) if lat.size else float("nan"),
           "server_cpu_ms_per_frame": 1e3 * server_cpu / delivered,
           "session_cpu_ms_per_frame": 1e3 * sessions_cpu / delivered}
    row["meets"] = bool(abs(row["pace_min"] - 1) <= 0.05 and abs(row["pace_max"] - 1) <= 0.05
                        and row["latency_p95_ms"] < 100.0)
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sessions", type=int, default=20)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--warmup", type=float, default=5.0)
    ap.add_argument("--sweep", default=None, help="comma-separated session counts")
    ap.add_argument("--compare-half", action="store_true",
                    help=f"compare mode on in every other session (with {COMPARE_WITH!r})")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    counts = [int(c) for c in args.sweep.split(",")] if args.sweep else [args.sessions]
    rows = []
    for n in counts:
        row = measure(n, args.warmup, args.seconds, args.compare_half)
        rows.append(row)
        if not args.json:
            print(f"{n:3d} sessions ({row['compare']} comparing): opened in {row['open_s']:.1f} s; pace {row['pace_min']:.3f}-{row['pace_max']:.3f}; "
                  f"frames/s >= {row['frames_per_s_min']:.1f}; toggle latency p50 {row['latency_p50_ms']:.0f} ms, "
                  f"p95 {row['latency_p95_ms']:.0f} ms over {row['toggles']} toggles; CPU per frame: server "
                  f"{row['server_cpu_ms_per_frame']:.2f} ms, session {row['session_cpu_ms_per_frame']:.2f} ms; "
                  f"meets targets: {row['meets']}",
                  flush=True)
    best = max((r["sessions"] for r in rows if r["meets"]), default=0)
    if args.json:
        print(json.dumps({"rows": rows, "largest_meeting_targets": best}, indent=2))
    else:
        print(f"largest session count meeting both targets: {best}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
