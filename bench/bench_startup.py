"""Start-up: ``attlab serve`` until it answers, and the first live frame after a page load.

- serve: wall seconds from starting the process to the first 200 from ``/api/scenarios``
  (a fresh data directory: SQLite created, workers started);
- live, API: from requesting ``/live/new`` (which starts the session process and its Viser
  servers) to the first frame on the session's WebSocket;
- live, browser (``--browser``, Debian's Chromium through Playwright): from ``page.goto`` of
  ``/live/new`` to the 3-D canvas inside the viewer and the panel's first control;
- cold kernel cache: ``attlab serve`` on an empty ``--cache-dir`` (it compiles the core's
  kernels under the cache lock before it answers, and starts building the compiled loops in
  the background), then the first live frame of the lab's default scenario
  (``demos/spacecraft_slew``, whose loop is then built or being built), against the same
  with the cache warm; and ``attlab run peers/basilisk_mrp_feedback`` on an empty cache
  (the core and the one loop it runs) against the same warm;
- ``scripts/lab`` on an environment that is already current (the README's first command the
  second time: it checks its install stamp and installs nothing) against ``attlab serve``
  started directly, in the same run.

``python bench/bench_startup.py [--repeat 3] [--browser]``
"""

from __future__ import annotations

import argparse
import asyncio
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.helpers import LabServer  # noqa: E402

SCENARIO = "hu2017/case_c"
DEFAULT_SCENARIO = "demos/spacecraft_slew"  # the gallery's first button
PEER = "peers/basilisk_mrp_feedback"
CHROMIUM_ARGS = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                 "--disable-background-networking"]


async def first_frame(srv, scenario: str = SCENARIO) -> float:
    import websockets

    t0 = time.perf_counter()
    r = httpx.post(f"{srv.url}/live/new", data={"scenario": scenario}, timeout=300)
    sid, token = r.headers["location"].split("/live/")[1].split("?token=")
    async with websockets.connect(f"ws://127.0.0.1:{srv.port}/ws/live/{sid}?token={token}") as ws:
        while json.loads(await ws.recv()).get("type") != "frame":
            pass
    dt = time.perf_counter() - t0
    httpx.delete(f"{srv.url}/api/live/{sid}", params={"token": token})
    return dt


def browser_load(srv) -> tuple[float, float]:
    import shutil

    from playwright.sync_api import sync_playwright

    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
        page = b.new_page(viewport={"width": 1400, "height": 850})
        t0 = time.perf_counter()
        page.goto(f"{srv.url}/live/new?scenario={SCENARIO}")
        page.locator("#start").click()
        frame = page.frame_locator("#viewer")
        frame.locator("canvas").first.wait_for(timeout=120_000)
        canvas = time.perf_counter() - t0
        frame.get_by_text("Play / pause").wait_for(timeout=120_000)
        panel = time.perf_counter() - t0
        b.close()
    return canvas, panel


def cli_run(cache: Path) -> float:
    """Wall seconds of ``attlab run PEER --json`` with its kernel cache in ``cache``."""
    import subprocess

    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "attlab.cli", "run", PEER, "--json", "--cache-dir", str(cache)], cwd=ROOT,
                   check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def scripts_lab_ready() -> float:
    """Seconds from starting ``scripts/lab`` to its first 200, on an environment that is current."""
    import os
    import signal
    import subprocess

    from tests.helpers import free_port

    port = free_port()
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        proc = subprocess.Popen([str(ROOT / "scripts" / "lab"), "--port", str(port)], cwd=ROOT, start_new_session=True,
                                env={**os.environ, "ATTLAB_DATA": d}, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            while True:
                try:
                    if httpx.get(f"http://127.0.0.1:{port}/api/scenarios", timeout=1).status_code == 200:
                        return time.perf_counter() - t0
                except httpx.HTTPError:
                    time.sleep(0.05)
                if proc.poll() is not None:
                    raise RuntimeError(f"scripts/lab exited with {proc.returncode}")
        finally:
            os.killpg(proc.pid, signal.SIGINT)
            proc.wait(timeout=20)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--browser", action="store_true")
    args = ap.parse_args()
    serve, frames, canvases, panels = [], [], [], []
    for _ in range(args.repeat):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            srv = LabServer(Path(d)).start()
            serve.append(time.perf_counter() - t0)
            try:
                frames.append(asyncio.run(first_frame(srv)))
                if args.browser:
                    c, p = browser_load(srv)
                    canvases.append(c)
                    panels.append(p)
            finally:
                srv.stop()
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        srv = LabServer(Path(d) / "data", "--cache-dir", str(Path(d) / "cache")).start()
        cold = time.perf_counter() - t0
        cold_frame = asyncio.run(first_frame(srv, DEFAULT_SCENARIO))
        srv.stop()
        t0 = time.perf_counter()
        srv = LabServer(Path(d) / "data", "--cache-dir", str(Path(d) / "cache")).start()
        warm = time.perf_counter() - t0
        warm_frame = asyncio.run(first_frame(srv, DEFAULT_SCENARIO))
        srv.stop()
    with tempfile.TemporaryDirectory() as d:
        run_cold = cli_run(Path(d) / "cache")
        run_warm = cli_run(Path(d) / "cache")
    lab_times = [scripts_lab_ready() for _ in range(args.repeat)]
    med = statistics.median
    print(f"cold kernel cache: attlab serve ready in {cold:.2f} s, then the first live frame of {DEFAULT_SCENARIO} "
          f"{cold_frame:.2f} s later ({cold + cold_frame:.2f} s in all); with the cache warm {warm:.2f} s and "
          f"{warm_frame:.2f} s")
    print(f"cold kernel cache: attlab run {PEER} --json {run_cold:.2f} s; warm {run_warm:.2f} s")
    print(f"scripts/lab (environment current) ready: median {med(lab_times):.2f} s = "
          f"{med(lab_times) / med(serve):.2f}x attlab serve started directly")
    print(f"attlab serve ready: median {med(serve):.2f} s (runs: {', '.join(f'{x:.2f}' for x in serve)})")
    print(f"first live frame (API, from /live/new): median {med(frames):.2f} s")
    if canvases:
        print(f"browser: 3-D canvas after page load median {med(canvases):.2f} s, control panel {med(panels):.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
