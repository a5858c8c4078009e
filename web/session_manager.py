"""Live sessions seen from the server: start one process per session, relay commands to
it and frames from it, count viewers, reap idle or dead sessions, refuse beyond the cap.

Each session has a control token (the link that opened it) and a presenter link without
one: viewers receive frames but their commands are refused."""

from __future__ import annotations

import asyncio
import itertools
import json
import multiprocessing as mp
import secrets
import threading
import time
from dataclasses import dataclass, field
from typing import Any


class LabFull(Exception):
    pass


def _offer(q: asyncio.Queue, msg: dict | str) -> None:
    """Queue a frame for a subscriber; a slow one loses old frames, never blocks the rest."""
    if q.full():
        try:
            q.get_nowait()
        except asyncio.QueueEmpty:
            pass
    q.put_nowait(msg)


@dataclass
class Session:
    id: str
    token: str
    doc: dict
    seed: int | None
    proc: Any
    conn: Any
    ports: tuple[int, int] = (0, 0)
    frame_json: str | None = None  # the last frame, as the session encoded it
    frame_clients: int = 0  # viewers of its Viser views, as that frame counted them
    alive: bool = True
    ended: str | None = None
    created: float = field(default_factory=time.time)
    last_seen: float = field(default_factory=time.time)
    owner: str = ""  # the client address that opened it
    viser_key: str = ""  # opens the session's Viser servers; known to the lab server only
    subscribers: list = field(default_factory=list)  # (loop, asyncio.Queue)
    replies: dict = field(default_factory=dict)
    send_lock: threading.Lock = field(default_factory=threading.Lock)
    _parsed: tuple = (None, None)  # (frame_json, its dict), decoded when asked for

    @property
    def frame(self) -> dict | None:
        """The last frame as a dict (decoded from its text the first time it is asked for:
        the relay itself never decodes frames)."""
        text, obj = self._parsed
        if text is not self.frame_json:
            text = self.frame_json
            obj = json.loads(text) if text is not None else None
            self._parsed = (text, obj)
        return obj


class SessionManager:
    def __init__(self, max_sessions: int = 40, idle_timeout: float = 120.0, max_per_client: int = 5):
        self.max_sessions = max_sessions
        self.max_per_client = max_per_client
        self.idle_timeout = idle_timeout
        self.sessions: dict[str, Session] = {}
        self._lock = threading.RLock()
        self._ctx = mp.get_context("forkserver")
        self._ids = itertools.count()
        self._stop = threading.Event()
        self._reaper = threading.Thread(target=self._reap_loop, daemon=True, name="live-reaper")
        self._reaper.start()

    # ------------------------------------------------------------ lifecycle

    def create(self, doc: dict, seed: int | None = None, timeout: float = 60.0, owner: str = "") -> Session:
        from web.live_session import session_main

        with self._lock:
            live = [s for s in self.sessions.values() if s.alive]
            if len(live) >= self.max_sessions:
                raise LabFull(f"the lab is full: {len(live)} live sessions (at most {self.max_sessions}); try again later")
            mine = [s for s in live if s.owner == owner]
            if owner and len(mine) >= self.max_per_client:
                raise LabFull(f"you already have {len(mine)} live sessions open (at most {self.max_per_client} per "
                              "client); close one first")
        parent, child = self._ctx.Pipe(duplex=True)
        key = secrets.token_hex(16)
        proc = self._ctx.Process(target=session_main, args=(doc, seed, key, child), daemon=True)
        proc.start()
        child.close()
        msg = self._first_message(proc, parent, timeout)
        if msg.get("type") != "ready":
            proc.join(timeout=5)
            raise ValueError(msg.get("error", "the live session failed to start"))
        sid = secrets.token_hex(8)
        s = Session(id=sid, token=secrets.token_urlsafe(12), doc=doc, seed=seed, proc=proc, conn=parent,
                    ports=tuple(msg["ports"]), owner=owner, viser_key=key)
        with self._lock:
            self.sessions[sid] = s
        threading.Thread(target=self._reader, args=(s,), daemon=True, name=f"live-{sid}").start()
        return s

    @staticmethod
    def _first_message(proc, conn, timeout: float) -> dict:
        """The session's "ready" (or its error); past a "building" message (its compiled loops
        are being built, the first time this machine runs them) the wait is the kernel
        cache's lock timeout instead of ``timeout``."""
        from sim_core.kernel_cache import LOCK_TIMEOUT

        wait = timeout
        while True:
            if not conn.poll(wait):
                proc.kill()
                raise RuntimeError("the live session did not start in time")
            msg = conn.recv()
            if msg.get("type") != "building":
                return msg
            wait = LOCK_TIMEOUT

    def get(self, sid: str) -> Session | None:
        return self.sessions.get(sid)

    def close(self, sid: str, why: str = "closed") -> None:
        s = self.sessions.get(sid)
        if s is None or not s.alive:
            return
        try:
            with s.send_lock:
                s.conn.send({"cmd": "shutdown"})
        except OSError:
            pass
        s.proc.join(timeout=3)
        if s.proc.is_alive():
            s.proc.kill()
        self._mark_dead(s, why)

    def shutdown(self) -> None:
        self._stop.set()
        for sid in list(self.sessions):
            self.close(sid, "server stopped")

    # ------------------------------------------------------------ relaying

    def _reader(self, s: Session) -> None:
        while True:
            try:
                msg = s.conn.recv()
            except (EOFError, OSError):
                break
            if msg.get("type") == "frame":
                s.frame_json, s.frame_clients = msg["json"], msg["clients"]
                if s.frame_clients:
                    s.last_seen = time.time()
                self._publish(s, s.frame_json)
            elif msg.get("type") == "reply":
                ev = s.replies.get(msg.get("id"))
                if ev is not None:
                    ev[1] = msg
                    ev[0].set()
        code = s.proc.exitcode if not s.proc.is_alive() else None
        if s.alive:
            self._mark_dead(s, f"the session's worker process ended (exit code {code})")

    def _mark_dead(self, s: Session, why: str) -> None:
        s.alive = False
        s.ended = why
        self._publish(s, {"type": "ended", "reason": why, "events": (s.frame or {}).get("events", [])})

    def _publish(self, s: Session, msg: dict | str) -> None:
        """Queue ``msg`` for every subscriber: a frame as the session's JSON text, any other
        message as a dict."""
        for loop, q in list(s.subscribers):
            try:
                loop.call_soon_threadsafe(_offer, q, msg)
            except RuntimeError:  # the subscriber's loop is gone
                pass

    def command(self, s: Session, msg: dict, timeout: float = 10.0) -> dict:
        if not s.alive:
            return {"ok": False, "error": f"session ended: {s.ended}"}
        rid = next(self._ids)
        ev = [threading.Event(), None]
        s.replies[rid] = ev
        try:
            with s.send_lock:
                s.conn.send(dict(msg, id=rid))
            if not ev[0].wait(timeout):
                return {"ok": False, "error": "the session did not answer"}
            return ev[1]
        except OSError as e:
            return {"ok": False, "error": f"session unreachable: {e}"}
        finally:
            s.replies.pop(rid, None)

    def subscribe(self, s: Session) -> asyncio.Queue:
        q: asyncio.Queue = asyncio.Queue(maxsize=64)
        s.subscribers.append((asyncio.get_running_loop(), q))
        s.last_seen = time.time()
        return q

    def unsubscribe(self, s: Session, q) -> None:
        s.subscribers = [(lp, qq) for lp, qq in s.subscribers if qq is not q]
        s.last_seen = time.time()

    # ------------------------------------------------------------ reaping

    def _reap_loop(self) -> None:
        while not self._stop.wait(1.0):
            now = time.time()
            for s in list(self.sessions.values()):
                if not s.alive:
                    continue
                if not s.proc.is_alive():
                    self._mark_dead(s, f"the session's worker process died (exit code {s.proc.exitcode})")
                elif s.subscribers or s.frame_clients:
                    s.last_seen = now
                elif now - s.last_seen > self.idle_timeout:
                    self.close(s.id, f"idle for {self.idle_timeout:.0f} s")

    def live_count(self) -> int:
        return sum(1 for s in self.sessions.values() if s.alive)
