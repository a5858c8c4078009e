"""A live session: one Simulation stepping in its own process, paced to wall clock, shown
by two Viser servers (the controlling view with the panel, and a view-only presenter view),
driven by commands from the panel or from the session manager's pipe (the WebSocket API).
Both Viser servers listen on loopback behind the session key (:mod:`web.viser_gate`): the
lab server's token-checked proxy is the only way in.

Commands (JSON): ``{"cmd": "set", "path": P, "value": V}`` (any Simulation switch),
``play``, ``pause``, ``toggle``, ``step`` (``n``), ``reset``, ``speed`` (``value``, 0.1-100),
``snapshot``. Frames sent back: ``{"type": "frame", t, status, playing, speed, events,
signals: {...member 0...}, clients}``, never with a non-finite number.
"""

from __future__ import annotations

import threading
import time
import traceback
from typing import Any

import numpy as np

FRAME_HZ = 30.0
MAX_STEPS_PER_TICK = 5000
STEP_CHUNK = 16  # steps between checks of the budget
TICK_BUDGET = 0.025  # s of simulation per 1/30 s frame at most
FRAME_SIGNALS = ("q", "omega", "wheel_speed", "euler", "p", "v", "torque", "force", "rotor_thrust", "command",
                 "actuator_before_faults", "actuator_output", "attitude_error_angle", "omega_hat", "omega_error",
                 "euler_rate", "disturbance_hat", "filter_error")


def _finite_list(a) -> Any:
    a = np.asarray(a, dtype=float)
    return np.where(np.isfinite(a), a, 0.0).tolist()


class LiveSession:
    def __init__(self, doc: dict, seed: int | None, conn=None):
        from attlab.api import simulation

        self.doc, self.seed, self.conn = doc, seed, conn
        self.sim = simulation(doc, seed=seed)
        self.lock = threading.RLock()
        self.playing = True
        self.speed = 1.0
        self.acc = 0.0
        self.status = "running"
        self.errors: list[str] = []  # timed events that did not apply (the session goes on)
        self.stop = threading.Event()

    # ---------------------------------------------------------------- viser

    def start_viser(self, key: str, control_port: int = 0, view_port: int = 0) -> tuple[int, int]:
        """Start both Viser servers on loopback, each refusing any request without ``key``."""
        import viser

        from web.viser_gate import install

        from web.control_panel import ControlPanel
        from web.plots import LivePlots
        from web.scenes import scene_for

        install(key)
        S = scene_for(self.sim)
        self.servers = []
        self.scenes = []
        self.plots = []
        for role, port in (("control", control_port), ("view", view_port)):
            srv = viser.ViserServer(host="127.0.0.1", port=port or _free_port("127.0.0.1"), verbose=False,
                                    label=f"Attitude Lab · {self.sim.scenario.name}")
            srv.gui.configure_theme(show_share_button=False, control_width="large", show_logo=False)
            srv.scene.set_up_direction("+z")
            scene = S(srv, self.sim)
            scene.build()
            self.servers.append(srv)
            self.scenes.append(scene)
            if role == "control":
                srv.gui.add_markdown(f"**{self.sim.scenario.name}**: {self.sim.scenario.description[:300]}")
                self.panel = ControlPanel(srv.gui, self.sim, self.command)
            else:
                srv.gui.add_markdown(f"**{self.sim.scenario.name}** (presenter view: watching only)")
            self.plots.append(LivePlots(srv.gui, self.sim))
        return self.servers[0].get_port(), self.servers[1].get_port()

    def clients(self) -> int:
        return sum(len(s.get_clients()) for s in getattr(self, "servers", []))

    # ---------------------------------------------------------------- commands

    def command(self, msg: dict) -> dict:
        with self.lock:
            try:
                cmd = msg.get("cmd")
                if cmd == "set":
                    self.sim.set_switch(str(msg["path"]), msg.get("value"))
                    if hasattr(self, "panel"):
                        self.panel.sync()
                elif cmd == "play":
                    self.playing = True
                elif cmd == "pause":
                    self.playing = False
                elif cmd == "toggle":
                    self.playing = not self.playing
                elif cmd == "step":
                    n = int(msg.get("n", 1))
                    if not 1 <= n <= 100_000:
                        raise ValueError("step: n must be 1..100000")
                    self.playing = False
                    self._advance(n)
                elif cmd == "reset":
                    self.sim.reset()
                    self.acc = 0.0
                    self.status = "running"
                    for p in getattr(self, "plots", []):
                        p.reset()
                    if hasattr(self, "panel"):
                        self.panel.sync()
                elif cmd == "speed":
                    v = float(msg["value"])
                    if not (0.1 <= v <= 100.0):
                        raise ValueError("speed: expected 0.1 to 100 (times real time)")
                    self.speed = v
                elif cmd == "snapshot":
                    pass
                else:
                    raise ValueError(f"unknown command {cmd!r}; commands: set, play, pause, toggle, step, reset, speed, snapshot")
                return {"ok": True, "frame": self.frame()}
            except (ValueError, KeyError, TypeError) as e:
                return {"ok": False, "error": str(e.args[0] if e.args else e)}

    # ---------------------------------------------------------------- stepping

    def _advance(self, n: int) -> float:
        k0 = self.sim.k
        try:
            self.sim.step(n)
        except ValueError as e:  # a timed event that does not apply: reported, skipped, paused
            self.errors.append(f"t = {self.sim.t:.3f} s: {e}")
            self.playing = False
            return (self.sim.k - k0) * self.sim.h
        if self.sim.k >= self.sim.n_steps:
            self.status = "finished"
            self.playing = False
        if any(m.status == "diverged" for m in self.sim.status):
            self.status = "diverged"
            self.playing = False
        return (self.sim.k - k0) * self.sim.h

    def tick(self, wall_dt: float) -> float:
        """Advance by the wall time elapsed (times the speed), within a compute budget per
        frame: a scenario slower than real time falls behind instead of freezing the loop."""
        with self.lock:
            if not self.playing:
                return 0.0
            self.acc += self.speed * wall_dt
            n = min(int(self.acc / self.sim.h + 1e-9), MAX_STEPS_PER_TICK)
            t0, done, dt_sim = time.perf_counter(), 0, 0.0
            while done < n and self.playing:
                k = min(STEP_CHUNK, n - done)
                dt_sim += self._advance(k)
                done += k
                if time.perf_counter() - t0 > TICK_BUDGET:
                    break
            self.acc = min(self.acc - done * self.sim.h, self.sim.h * MAX_STEPS_PER_TICK)
            return dt_sim

    def frame(self, sig: dict | None = None) -> dict:
        sig = self.sim.signals_now() if sig is None else sig
        m = self.sim.status[0]
        return {
            "type": "frame",
            "t": self.sim.t,
            "step": self.sim.k,
            "duration": self.sim.n_steps * self.sim.h,
            "status": self.status,
            "playing": self.playing,
            "speed": self.speed,
            "diverged": None if m.status != "diverged" else {"signal": m.signal, "time": m.time},
            "events": [{"t": t, "path": p, "value": v} for t, p, v in self.sim.events],
            "errors": list(self.errors),
            "switches": self.sim.switches(),
            "signals": {k: _finite_list(sig[k][0]) for k in FRAME_SIGNALS if k in sig},
            "clients": self.clients(),
        }

    def render(self, dt_sim: float, draw_plots: bool, sig: dict) -> None:
        with self.lock:
            t, status = self.sim.t, self.status
        for srv, scene, plots in zip(self.servers, self.scenes, self.plots):
            plots.push(t, sig)
            if not srv.get_clients():  # nobody is looking: keep the history, skip the drawing
                scene.stale = True
                continue
            with srv.atomic():
                scene.update(sig, dt_sim)
                if draw_plots or scene.stale:
                    plots.draw(status)
                scene.stale = False

    # ---------------------------------------------------------------- process main

    def serve_forever(self) -> None:
        period = 1.0 / FRAME_HZ
        last = time.perf_counter()
        k = 0
        while not self.stop.is_set():
            self._poll_commands()
            now = time.perf_counter()
            dt_sim = self.tick(now - last)
            last = now
            with self.lock:  # one evaluation of the signals serves the scene, the plots and the frame
                sig = self.sim.signals_now()
            self.render(dt_sim, draw_plots=(k % 3 == 0), sig=sig)
            if self.conn is not None:  # every frame (30 Hz) goes on to the WebSocket clients
                with self.lock:
                    self._send(self.frame(sig))
            k += 1
            time.sleep(max(0.0, period - (time.perf_counter() - now)))

    def _poll_commands(self) -> None:
        if self.conn is None:
            return
        try:
            while self.conn.poll():
                msg = self.conn.recv()
                if msg.get("cmd") == "shutdown":
                    self.stop.set()
                    return
                reply = self.command(msg)
                reply["type"] = "reply"
                reply["id"] = msg.get("id")
                self._send(reply)
        except (EOFError, OSError):
            self.stop.set()

    def _send(self, msg: dict) -> None:
        try:
            self.conn.send(msg)
        except (BrokenPipeError, OSError):
            self.stop.set()


def _free_port(host: str) -> int:
    import socket

    with socket.socket() as s:
        s.bind((host, 0))
        return s.getsockname()[1]


def session_main(doc: dict, seed: int | None, key: str, conn) -> None:
    """Entry point of a live-session process; ``key`` opens its Viser servers."""
    try:
        session = LiveSession(doc, seed, conn)
        ports = session.start_viser(key)
        conn.send({"type": "ready", "ports": ports})
    except Exception as e:
        conn.send({"type": "error", "error": f"{type(e).__name__}: {e}", "trace": traceback.format_exc(limit=4)})
        return
    try:
        session.serve_forever()
    finally:
        for s in session.servers:
            try:
                s.stop()
            except Exception:
                pass
