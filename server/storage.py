"""Durable storage: one SQLite file (jobs, chunks, shares) and result files.

Every state change is a committed transaction, so a killed server loses nothing that was
acknowledged: on restart, queued jobs stay queued, chunks that were running are queued again
and finished results (files with a recorded SHA-256) are kept.
"""

from __future__ import annotations

import hashlib
import json
import sqlite3
import threading
import time
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from attlab.npz_stream import npz_header  # noqa: F401  (the result routes read headers through it)

SCHEMA = """
CREATE TABLE IF NOT EXISTS jobs (
    id TEXT PRIMARY KEY,
    created REAL NOT NULL,
    started REAL,
    finished REAL,
    status TEXT NOT NULL,
    request TEXT NOT NULL,
    scenario TEXT NOT NULL,
    error TEXT,
    result_sha256 TEXT,
    n_chunks INTEGER NOT NULL
);
CREATE TABLE IF NOT EXISTS chunks (
    job_id TEXT NOT NULL,
    idx INTEGER NOT NULL,
    point INTEGER NOT NULL,
    member_offset INTEGER NOT NULL,
    members INTEGER NOT NULL,
    status TEXT NOT NULL,
    attempts INTEGER NOT NULL DEFAULT 0,
    progress REAL NOT NULL DEFAULT 0,
    pid INTEGER,
    error TEXT,
    sha256 TEXT,
    PRIMARY KEY (job_id, idx)
);
CREATE INDEX IF NOT EXISTS chunks_status ON chunks(status);
CREATE TABLE IF NOT EXISTS shares (
    id TEXT PRIMARY KEY,
    document TEXT NOT NULL,
    created REAL NOT NULL
);
"""

TERMINAL = ("done", "failed", "cancelled", "diverged")


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


class CorruptResult(Exception):
    """A stored result whose bytes no longer match the SHA-256 recorded when it was written."""


class Storage:
    def __init__(self, db_path: Path, jobs_dir: Path):
        self.jobs_dir = jobs_dir
        self._verified: dict[str, tuple[int, int, str]] = {}  # job -> (mtime_ns, size, sha) last checked
        db_path.parent.mkdir(parents=True, exist_ok=True)
        jobs_dir.mkdir(parents=True, exist_ok=True)
        probe = jobs_dir / ".write-test"
        probe.write_bytes(b"ok")  # fail at start-up, clearly, if the data dir is not writable
        probe.unlink()
        self._lock = threading.RLock()
        self.db = sqlite3.connect(str(db_path), check_same_thread=False, isolation_level=None)
        self.db.row_factory = sqlite3.Row
        self.db.execute("PRAGMA journal_mode=WAL")
        self.db.execute("PRAGMA synchronous=FULL")
        self.db.executescript(SCHEMA)

    # -------------------------------------------------------------- helpers

    def _exec(self, sql: str, args: Iterable[Any] = ()) -> sqlite3.Cursor:
        with self._lock:
            return self.db.execute(sql, tuple(args))

    def _tx(self, statements: list[tuple[str, tuple]]) -> None:
        with self._lock:
            self.db.execute("BEGIN IMMEDIATE")
            try:
                for sql, args in statements:
                    self.db.execute(sql, args)
                self.db.execute("COMMIT")
            except BaseException:
                self.db.execute("ROLLBACK")
                raise

    def job_dir(self, job_id: str) -> Path:
        return self.jobs_dir / job_id

    def open_result(self, job_id: str, expected_sha256: str | None):
        """The job's ``result.npz`` (numpy's lazy NPZ reader), after checking its SHA-256
        against the one recorded when it was written; the check is redone whenever the file's
        modification time or size changes. A mismatch raises :class:`CorruptResult`."""

        path = self.job_dir(job_id) / "result.npz"
        try:
            st = path.stat()
        except FileNotFoundError:
            raise CorruptResult(f"the result file of job {job_id} is missing") from None
        seen = self._verified.get(job_id)
        if seen is None or seen[:2] != (st.st_mtime_ns, st.st_size) or seen[2] != expected_sha256:
            actual = sha256_file(path)
            if actual != expected_sha256:
                raise CorruptResult(f"the result file of job {job_id} fails its SHA-256 check (recorded "
                                    f"{(expected_sha256 or 'none')[:12]}…, found {actual[:12]}…): it is corrupt or was "
                                    "replaced, so it is not served")
            self._verified[job_id] = (st.st_mtime_ns, st.st_size, actual)
        return np.load(path)

    # -------------------------------------------------------------- jobs

    def create_job(self, job_id: str, request: dict, scenario: str, chunks: list[tuple[int, int, int]]) -> None:
        now = time.time()
        stmts = [("INSERT INTO jobs (id, created, status, request, scenario, n_chunks) VALUES (?,?,?,?,?,?)",
                  (job_id, now, "queued", json.dumps(request), scenario, len(chunks)))]
        for i, (point, offset, n) in enumerate(chunks):
            stmts.append(("INSERT INTO chunks (job_id, idx, point, member_offset, members, status) VALUES (?,?,?,?,?,?)",
                          (job_id, i, point, offset, n, "queued")))
        self._tx(stmts)

    def job(self, job_id: str) -> sqlite3.Row | None:
        return self._exec("SELECT * FROM jobs WHERE id=?", (job_id,)).fetchone()

    def jobs(self, limit: int = 1000) -> list[sqlite3.Row]:
        return self._exec("SELECT * FROM jobs ORDER BY created DESC LIMIT ?", (limit,)).fetchall()

    def count_active_jobs(self) -> int:
        return self._exec("SELECT COUNT(*) FROM jobs WHERE status IN ('queued','running')").fetchone()[0]

    def chunks(self, job_id: str) -> list[sqlite3.Row]:
        return self._exec("SELECT * FROM chunks WHERE job_id=? ORDER BY idx", (job_id,)).fetchall()

    def next_chunks(self, n: int) -> list[sqlite3.Row]:
        return self._exec(
            "SELECT c.* FROM chunks c JOIN jobs j ON j.id = c.job_id WHERE c.status='queued' "
            "AND j.status IN ('queued','running') ORDER BY j.created, c.idx LIMIT ?", (n,)).fetchall()

    def set_job(self, job_id: str, **fields) -> None:
        keys = ", ".join(f"{k}=?" for k in fields)
        self._exec(f"UPDATE jobs SET {keys} WHERE id=?", (*fields.values(), job_id))

    def set_chunk(self, job_id: str, idx: int, **fields) -> None:
        keys = ", ".join(f"{k}=?" for k in fields)
        self._exec(f"UPDATE chunks SET {keys} WHERE job_id=? AND idx=?", (*fields.values(), job_id, idx))

    def start_chunk(self, job_id: str, idx: int, pid: int | None) -> None:
        now = time.time()
        self._tx([
            ("UPDATE chunks SET status='running', attempts=attempts+1, pid=?, progress=0 WHERE job_id=? AND idx=?",
             (pid, job_id, idx)),
            ("UPDATE jobs SET status='running', started=COALESCE(started, ?) WHERE id=? AND status='queued'",
             (now, job_id)),
        ])

    def recover(self) -> int:
        """After a restart: interrupted chunks and jobs go back to the queue."""
        with self._lock:
            n = self.db.execute("SELECT COUNT(*) FROM chunks WHERE status='running'").fetchone()[0]
            self._tx([
                ("UPDATE chunks SET status='queued', pid=NULL, progress=0 WHERE status='running'", ()),
                ("UPDATE jobs SET status='queued' WHERE status='running'", ()),
            ])
        return n

    def integrity_ok(self) -> bool:
        return self._exec("PRAGMA integrity_check").fetchone()[0] == "ok"

    # -------------------------------------------------------------- shares

    def put_share(self, share_id: str, document: str) -> None:
        self._exec("INSERT OR IGNORE INTO shares (id, document, created) VALUES (?,?,?)", (share_id, document, time.time()))

    def share(self, share_id: str) -> str | None:
        row = self._exec("SELECT document FROM shares WHERE id=?", (share_id,)).fetchone()
        return None if row is None else row[0]

    def close(self) -> None:
        with self._lock:
            self.db.close()
