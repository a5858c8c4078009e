"""Paper reports built in the background, once, shared by every server process.

A report (``attlab report PAPER``: every claim of the paper's scenarios, run and checked,
with plots) takes minutes, so a request never builds it: :meth:`ReportBuilder.status`
answers at once ("ready", "building", or "failed: why") and starts a build in a background
thread when there is none. The build writes into a temporary folder beside the report's and
renames it into place when complete, under a file lock per paper, so processes started at
once build it once and a build killed half-way leaves no half report (the next request
starts again).
"""

from __future__ import annotations

import shutil
import threading
from pathlib import Path


class ReportBuilder:
    def __init__(self, root: Path):
        self.root = root
        self._lock = threading.Lock()
        self._threads: dict[str, threading.Thread] = {}
        self._failed: dict[str, str] = {}

    def folder(self, paper: str) -> Path:
        return self.root / paper

    def status(self, paper: str) -> str:
        """"ready", "building" (a build runs: here or in another process), or "failed: ..."."""
        if (self.folder(paper) / "index.html").exists():
            return "ready"
        with self._lock:
            if paper in self._failed:
                return "failed: " + self._failed.pop(paper)  # reported once; the next request retries
            t = self._threads.get(paper)
            if t is None or not t.is_alive():
                t = threading.Thread(target=self._build, args=(paper,), name=f"report-{paper}", daemon=True)
                self._threads[paper] = t
                t.start()
        return "building"

    def _build(self, paper: str) -> None:
        from filelock import FileLock

        from attlab.report import write_report

        self.root.mkdir(parents=True, exist_ok=True)
        final = self.folder(paper)
        try:
            with FileLock(str(self.root / f".{paper}.lock")):  # one builder across processes
                if (final / "index.html").exists():
                    return
                tmp = self.root / f".{paper}.building"
                shutil.rmtree(tmp, ignore_errors=True)  # what a killed build left
                write_report(paper, tmp)
                shutil.rmtree(final, ignore_errors=True)
                tmp.rename(final)
        except Exception as e:  # reported to the next request; the server goes on
            with self._lock:
                self._failed[paper] = f"{type(e).__name__}: {e}"
