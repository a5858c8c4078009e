"""The job manager: a scheduler thread that feeds queued chunks to worker processes (or to a
Dask cluster), follows their progress, retries or fails chunks whose worker died, and merges
a job's chunks into its result when the last one finishes.

Each local chunk runs in its own process (started from a forkserver, so start-up is cheap
and safe beside uvicorn's threads): a killed worker takes down only its chunk, never a pool
shared with other jobs.
"""

from __future__ import annotations

import json
import math
import multiprocessing as mp
import os
import shutil
import signal
import threading
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from server.config import ServerConfig
from server.job_request import ResolvedJob
from attlab.npz_stream import stream_concatenate
from server.storage import TERMINAL, Storage, sha256_file


@dataclass
class Running:
    job_id: str
    idx: int
    members: int
    proc: Any = None  # multiprocessing.Process
    conn: Any = None
    future: Any = None  # dask future
    progress: float = 0.0
    outcome: tuple | None = None
    started: float = field(default_factory=time.time)


class JobManager:
    def __init__(self, storage: Storage, config: ServerConfig):
        self.storage = storage
        self.config = config
        self.running: dict[tuple[str, int], Running] = {}
        self._stop = threading.Event()
        self._wake = threading.Event()
        self._lock = threading.RLock()
        self._thread: threading.Thread | None = None
        self._ctx = mp.get_context("forkserver")
        self._ctx.set_forkserver_preload(["server.worker"])
        self._dask = None

    # ------------------------------------------------------------------ lifecycle

    def start(self) -> None:
        self.requeued_at_start = self.storage.recover()
        if self.config.dask_address:
            from distributed import Client

            self._dask = Client(self.config.dask_address, timeout="10s")
        self._thread = threading.Thread(target=self._loop, name="job-manager", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        self._wake.set()
        if self._thread:
            self._thread.join(timeout=10)
        with self._lock:
            for r in self.running.values():
                if r.proc is not None and r.proc.is_alive():
                    r.proc.kill()
        if self._dask is not None:
            self._dask.close()

    # ------------------------------------------------------------------ API side

    def submit(self, job: ResolvedJob, request: dict) -> str:
        job_id = uuid.uuid4().hex[:16]
        from sim_core.batch import MAX_RECORD_BYTES

        per_chunk = max(1, min(self.config.chunk_members, math.ceil(job.members / self.config.workers),
                               MAX_RECORD_BYTES // job.record_bytes_per_member))
        chunks = []
        for p in range(len(job.points)):
            for off in range(0, job.members, per_chunk):
                chunks.append((p, off, min(per_chunk, job.members - off)))
        d = self.storage.job_dir(job_id)
        d.mkdir(parents=True, exist_ok=True)
        spec = {"doc": job.doc, "points": job.points, "members": job.members, "seed": job.seed,
                "record": request.get("record")}
        (d / "spec.json").write_text(json.dumps(spec))
        self.storage.create_job(job_id, request, job.scenario.name, chunks)
        self._wake.set()
        return job_id

    def cancel(self, job_id: str) -> bool:
        row = self.storage.job(job_id)
        if row is None or row["status"] in TERMINAL:
            return False
        self.storage.set_job(job_id, status="cancelled", finished=time.time())
        with self._lock:
            for key, r in list(self.running.items()):
                if r.job_id == job_id:
                    self._kill(r)
                    self.running.pop(key, None)
        self.storage._exec("UPDATE chunks SET status='cancelled' WHERE job_id=? AND status IN ('queued','running')", (job_id,))
        return True

    def progress(self, job_id: str) -> tuple[float, list[int]]:
        chunks = self.storage.chunks(job_id)
        total = sum(c["members"] for c in chunks) or 1
        done, pids = 0.0, []
        with self._lock:
            for c in chunks:
                if c["status"] == "done":
                    done += c["members"]
                r = self.running.get((job_id, c["idx"]))
                if r is not None:
                    done += r.progress * c["members"]
                    if r.proc is not None and r.proc.pid:
                        pids.append(r.proc.pid)
        return min(1.0, done / total), pids

    # ------------------------------------------------------------------ scheduler

    def _loop(self) -> None:
        while not self._stop.is_set():
            try:
                self._reap()
                self._launch()
            except Exception as e:  # keep scheduling whatever one job does
                print(f"job manager: {type(e).__name__}: {e}", flush=True)
            self._wake.wait(0.05)
            self._wake.clear()

    def _spec(self, job_id: str) -> dict:
        return json.loads((self.storage.job_dir(job_id) / "spec.json").read_text())

    def _launch(self) -> None:
        with self._lock:
            free = self.config.workers - len(self.running)
        if free <= 0:
            return
        for c in self.storage.next_chunks(free):
            key = (c["job_id"], c["idx"])
            if key in self.running:
                continue
            try:
                spec = self._spec(c["job_id"])
            except (OSError, ValueError) as e:  # its folder is gone, unreadable or full: fail it, clearly
                print(f"job {c['job_id']}: cannot read its files in {self.storage.job_dir(c['job_id'])}: {e}", flush=True)
                self._fail(c["job_id"], f"job {c['job_id']}: its files on the server cannot be read "
                                        f"({getattr(e, 'strerror', None) or type(e).__name__}); see the server's log")
                continue
            chunk_spec = {"doc": spec["doc"], "point": spec["points"][c["point"]], "members": c["members"],
                          "member_offset": c["member_offset"], "seed": spec["seed"],
                          "disperse": spec["members"] > 1, "record": spec.get("record")}
            out = str(self._chunk_path(c["job_id"], c["idx"]))
            r = Running(job_id=c["job_id"], idx=c["idx"], members=c["members"])
            if self._dask is not None:
                from server.worker import run_chunk

                r.future = self._dask.submit(run_chunk, chunk_spec, pure=False, key=f"{c['job_id']}-{c['idx']}-{time.time()}")
                pid = None
            else:
                from server.worker import process_entry

                parent, child = self._ctx.Pipe(duplex=False)
                r.proc = self._ctx.Process(target=process_entry, args=(chunk_spec, out, child), daemon=True)
                r.proc.start()
                child.close()
                r.conn = parent
                pid = r.proc.pid
            with self._lock:
                self.running[key] = r
            self.storage.start_chunk(c["job_id"], c["idx"], pid)

    def _chunk_path(self, job_id: str, idx: int) -> Path:
        return self.storage.job_dir(job_id) / f"chunk-{idx:05d}.npz"

    def _kill(self, r: Running) -> None:
        if r.proc is not None and r.proc.is_alive():
            r.proc.kill()
        if r.future is not None:
            r.future.cancel()

    def _reap(self) -> None:
        with self._lock:
            items = list(self.running.items())
        for key, r in items:
            finished = False
            if r.proc is not None:
                try:
                    while r.conn.poll():
                        kind, val = r.conn.recv()
                        if kind == "progress":
                            r.progress = val
                        else:
                            r.outcome = (kind, val)
                except (EOFError, OSError):
                    pass
                if not r.proc.is_alive():
                    r.proc.join()
                    finished = True
                    if r.outcome is None:
                        code = r.proc.exitcode
                        why = f"signal {-code} ({signal.Signals(-code).name})" if code and code < 0 else f"exit code {code}"
                        r.outcome = ("crash", f"worker process {r.proc.pid} died: {why}")
            elif r.future is not None and r.future.done():
                finished = True
                try:
                    data = r.future.result()
                    path = self._chunk_path(r.job_id, r.idx)
                    path.with_suffix(".tmp").write_bytes(data)
                    os.replace(path.with_suffix(".tmp"), path)
                    r.outcome = ("done", None)
                except Exception as e:
                    from sim_core.scenario import ScenarioError

                    kind = "error" if isinstance(e, (ScenarioError, ValueError)) else "crash"
                    r.outcome = (kind, f"{type(e).__name__}: {e}")
            if finished:
                with self._lock:
                    self.running.pop(key, None)
                self._finish_chunk(r)

    def _finish_chunk(self, r: Running) -> None:
        job = self.storage.job(r.job_id)
        if job is None or job["status"] in TERMINAL:
            return
        kind, msg = r.outcome
        if kind == "done":
            path = self._chunk_path(r.job_id, r.idx)
            self.storage.set_chunk(r.job_id, r.idx, status="done", progress=1.0, pid=None, sha256=sha256_file(path))
            if all(c["status"] == "done" for c in self.storage.chunks(r.job_id)):
                try:
                    self._merge(r.job_id)
                except OSError as e:  # a full or unwritable data directory fails the job, clearly
                    print(f"job {r.job_id}: cannot store the result in {self.storage.job_dir(r.job_id)}: {e}", flush=True)
                    self._fail(r.job_id, f"job {r.job_id}: the server cannot store the result ({e.strerror or type(e).__name__})")
        elif kind == "error":  # the scenario itself fails: deterministic, no retry
            self.storage.set_chunk(r.job_id, r.idx, status="failed", error=msg, pid=None)
            self._fail(r.job_id, msg)
        else:
            chunk = [c for c in self.storage.chunks(r.job_id) if c["idx"] == r.idx][0]
            if chunk["attempts"] < self.config.max_attempts:
                self.storage.set_chunk(r.job_id, r.idx, status="queued", pid=None, error=msg)
            else:
                self.storage.set_chunk(r.job_id, r.idx, status="failed", pid=None, error=msg)
                self._fail(r.job_id, f"{msg} (after {chunk['attempts']} attempts)")

    def _fail(self, job_id: str, msg: str) -> None:
        self.storage.set_job(job_id, status="failed", error=msg, finished=time.time())
        with self._lock:
            for key, r in list(self.running.items()):
                if r.job_id == job_id:
                    self._kill(r)
                    self.running.pop(key, None)
        self.storage._exec("UPDATE chunks SET status='cancelled' WHERE job_id=? AND status='queued'", (job_id,))

    # ------------------------------------------------------------------ merge

    def _merge(self, job_id: str) -> None:
        """Concatenate the chunks' arrays along the member axis into ``result.npz``, one array
        and one chunk at a time (:func:`stream_concatenate`): memory is bounded by the largest
        array of one chunk, not by the job."""
        chunks = self.storage.chunks(job_id)
        spec = self._spec(job_id)
        paths = [self._chunk_path(job_id, c["idx"]) for c in chunks]
        metas, metrics = [], {}
        for p in paths:
            with np.load(p) as z:
                metas.append(json.loads(bytes(z["meta"]).decode()))
                if not metrics:
                    t = z["t"]
                    keys = [k for k in z.files if k not in ("meta", "t")]
                for k in keys:
                    if k.startswith("metric__"):
                        metrics.setdefault(k[len("metric__"):], []).append(z[k])
        metrics = {k: np.concatenate(v) for k, v in metrics.items()}
        members = [m for meta in metas for m in meta["members"]]
        point_of = np.asarray([c["point"] for c in chunks for _ in range(c["members"])])
        d = self.storage.job_dir(job_id)
        tmp = d / "result.tmp.npz"
        stream_concatenate(tmp, paths, keys, {"t": t, "point": point_of})
        os.replace(tmp, d / "result.npz")
        signals = sorted(k[len("signal__"):] for k in keys if k.startswith("signal__"))
        summary = build_summary(job_id, metas[0]["scenario"], t, signals, metrics, members, point_of, spec)
        slow = [m["not_compiled"] for m in metas if m.get("not_compiled")]
        summary["compiled"] = all(m.get("compiled") for m in metas)  # which path every chunk ran
        if slow:
            summary["not_compiled"] = slow[0]
        (d / "summary.tmp.json").write_text(json.dumps(summary))
        os.replace(d / "summary.tmp.json", d / "summary.json")
        for p in paths:
            p.unlink(missing_ok=True)
        status = "diverged" if any(m["status"] == "diverged" for m in members) else "done"
        self.storage.set_job(job_id, status=status, finished=time.time(), result_sha256=sha256_file(d / "result.npz"))


def _stats(v: np.ndarray) -> dict:
    fin = v[np.isfinite(v)]
    if not fin.size:
        return {"mean": None, "std": None, "min": None, "max": None, "p5": None, "p50": None, "p95": None,
                "non_finite": int(v.size)}
    return {"mean": float(fin.mean()), "std": float(fin.std()), "min": float(fin.min()), "max": float(fin.max()),
            "p5": float(np.percentile(fin, 5)), "p50": float(np.percentile(fin, 50)),
            "p95": float(np.percentile(fin, 95)), "non_finite": int(v.size - fin.size)}


def _clean(v):
    return [None if not np.isfinite(x) else float(x) for x in np.asarray(v, dtype=float)]


def build_summary(job_id, scenario, t, signals, metrics, members, point_of, spec) -> dict:
    points = spec["points"]
    per_point = []
    for p, values in enumerate(points):
        sel = np.asarray(point_of) == p
        per_point.append({"point": p, "values": values,
                          "statistics": {k: _stats(np.asarray(v)[sel]) for k, v in metrics.items()}})
    return {
        "job": job_id,
        "scenario": scenario,
        "members": len(members),
        "members_per_point": spec["members"],
        "seed": spec["seed"],
        "t_final": float(t[-1]) if len(t) else 0.0,
        "signals": signals,
        "metrics": {k: _clean(v) for k, v in metrics.items()},
        "statistics": {k: _stats(np.asarray(v, dtype=float)) for k, v in metrics.items()},
        "sweep": per_point if len(points) > 1 or points != [{}] else [],
        "member_status": members,
        "member_point": list(map(int, point_of)),
    }


def cleanup_job_dir(path: Path) -> None:
    shutil.rmtree(path, ignore_errors=True)
