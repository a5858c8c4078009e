"""A small Python client for the lab server, for notebooks and scripts.

::

    from server.client import LabClient

    lab = LabClient("http://127.0.0.1:8000")
    job = lab.submit("peers/basilisk_mrp_feedback", members=200, seed=1)
    lab.wait(job)                              # or: for ev in lab.events(job): print(ev)
    summary = lab.result(job)                  # metrics per member and statistics
    sig = lab.signals(job, signals=["q"])      # numpy arrays (members, time, ...)
"""

from __future__ import annotations

import io
import json
import time
from pathlib import Path
from typing import Any, Iterator

import httpx
import numpy as np


class LabError(Exception):
    def __init__(self, status: int, detail: Any):
        super().__init__(f"HTTP {status}: {detail}")
        self.status = status
        self.detail = detail


class LabClient:
    def __init__(self, url: str = "http://127.0.0.1:8000", timeout: float = 60.0):
        self.url = url.rstrip("/")
        self.http = httpx.Client(base_url=self.url, timeout=timeout)

    def _check(self, r: httpx.Response) -> httpx.Response:
        if r.status_code >= 400:
            try:
                detail = r.json().get("detail")
            except ValueError:
                detail = r.text
            raise LabError(r.status_code, detail)
        return r

    # scenarios
    def scenarios(self) -> list[dict]:
        return self._check(self.http.get("/api/scenarios")).json()

    def validate(self, document: dict) -> dict:
        return self._check(self.http.post("/api/scenarios/validate", json=document)).json()

    # jobs
    def submit(self, scenario: str | dict, members: int = 1, seed: int | None = None, overrides: dict | None = None,
               sweep: dict | None = None, variant: str | None = None, record: list[str] | None = None) -> str:
        body = {"scenario": scenario, "members": members, "seed": seed, "overrides": overrides or {},
                "sweep": sweep or {}, "variant": variant, "record": record}
        return self._check(self.http.post("/api/jobs", json=body)).json()["id"]

    def job(self, job_id: str) -> dict:
        return self._check(self.http.get(f"/api/jobs/{job_id}")).json()

    def jobs(self) -> list[dict]:
        return self._check(self.http.get("/api/jobs")).json()

    def cancel(self, job_id: str) -> dict:
        return self._check(self.http.delete(f"/api/jobs/{job_id}")).json()

    def events(self, job_id: str) -> Iterator[dict]:
        """Status and progress messages (server-sent events) until the job ends."""
        with self.http.stream("GET", f"/api/jobs/{job_id}/events", timeout=None) as r:
            self._check(r)
            for line in r.iter_lines():
                if line.startswith("data: "):
                    yield json.loads(line[6:])

    def wait(self, job_id: str, timeout: float | None = None, poll: float = 0.2) -> dict:
        """The job's info once it has ended; ``timeout`` seconds, if given, bounds the wait
        (``TimeoutError``), else it waits for as long as the job runs."""
        end = None if timeout is None else time.monotonic() + timeout
        while True:
            info = self.job(job_id)
            if info["status"] in ("done", "failed", "cancelled", "diverged"):
                return info
            if end is not None and time.monotonic() > end:
                raise TimeoutError(f"job {job_id} still {info['status']} after {timeout} s")
            time.sleep(poll)

    def result(self, job_id: str) -> dict:
        return self._check(self.http.get(f"/api/jobs/{job_id}/result")).json()

    def signals(self, job_id: str, members: list[int] | None = None, signals: list[str] | None = None) -> dict[str, np.ndarray]:
        params = {"format": "npz"}
        if members:
            params["members"] = ",".join(map(str, members))
        if signals:
            params["signals"] = ",".join(signals)
        r = self._check(self.http.get(f"/api/jobs/{job_id}/result", params=params))
        with np.load(io.BytesIO(r.content)) as z:
            return {k: z[k] for k in z.files}

    def download(self, job_id: str, out: str | Path) -> dict[str, str]:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        files = {"summary": out / "summary.json", "npz": out / "signals.npz", "csv": out / "signals.csv"}
        files["summary"].write_text(json.dumps(self.result(job_id), indent=2))
        for fmt in ("npz", "csv"):
            r = self._check(self.http.get(f"/api/jobs/{job_id}/result", params={"format": fmt}))
            files[fmt].write_bytes(r.content)
        return {k: str(v) for k, v in files.items()}

    # share links
    def share(self, scenario: str | dict, overrides: dict | None = None, seed: int | None = None,
              events: list[dict] | None = None, variant: str | None = None) -> str:
        body = {"scenario": scenario, "overrides": overrides or {}, "seed": seed, "events": events or [], "variant": variant}
        return self._check(self.http.post("/api/share", json=body)).json()["id"]

    def get_share(self, share_id: str) -> dict:
        return self._check(self.http.get(f"/api/share/{share_id}")).json()
