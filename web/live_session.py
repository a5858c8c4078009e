"""A live session: one Simulation stepping in its own process, paced to wall clock, shown
by two Viser servers (the controlling view with the panel, and a view-only presenter view),
driven by commands from the panel or from the session manager's pipe (the WebSocket API).
Both Viser servers listen on loopback behind the session key (:mod:`web.viser_gate`): the
lab server's token-checked proxy is the only way in.

Commands: the typed union of :mod:`web.commands` (``set``, ``play``, ``pause``, ``toggle``,
``step``, ``reset``, ``speed``, ``snapshot``, ``compare``, ``ensemble``). Frames sent back:
``{"type": "frame", t, status, compiled, playing, speed, events, signals: {...member 0...}, clients}``,
never with a non-finite number; with a comparison on also ``compare: {controller, gains,
status, signals, ghost}``, with an ensemble ``ensemble: {members, median, p5, p95, cloud}``.

A comparison is a second Simulation of the same document and seed whose controller is the
chosen option (with the chosen gains), an ensemble one batched Simulation of N dispersed
members; both step in lock-step with the main run (to its step count after every advance;
one started mid-run catches up within a time budget per frame, ``catching_up`` and not drawn
until it is level), and every switch set on the main run is set on them too, except that the comparison keeps
its controller (and its chosen gains). Starting or stopping either is a ``lab.`` event of
the session's timeline (:mod:`web.commands`), applied again at its time by a replay.
"""

from __future__ import annotations

import threading
import time
import traceback
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from server.finite_json import dumps_finite
from web.commands import (Compare, CommandError, Ensemble, Pause, Play, Reset, Set, Snapshot, Speed, Step, Toggle,
                          lab_command, parse_command, split_events)
from web.session_history import SessionHistory

FRAME_HZ = 30.0
MIN_FRAME_GAP = 1.0 / 120.0  # s between frames at least, when commands bring frames forward
#: how much nicer than the lab server a session process runs: the server relays every frame
#: and routes every command of every session, so when a full classroom asks more CPU than
#: the machine has, the sessions' frames wait, not the relay that the toggles go through
SESSION_NICENESS = 5
MAX_STEPS_PER_TICK = 5000
STEP_CHUNK = 16  # steps between checks of the budget
TICK_BUDGET = 0.025  # s of simulation per 1/30 s frame at most
FOLLOW_BUDGET = 0.05  # s a frame may spend bringing a comparison or an ensemble up to the main run
COMMAND_BUDGET = 2.0  # s a compare / ensemble command spends on that before it answers
CATCH_UP_CHUNK = 256  # steps between checks of those budgets
#: every signal a frame may carry (each plant kind's view carries those of its kind)
FRAME_SIGNALS = ("q", "omega", "wheel_speed", "euler", "p", "v", "torque", "force", "rotor_thrust", "command",
                 "actuator_before_faults", "actuator_output", "attitude_error_angle", "omega_hat", "omega_error",
                 "euler_rate", "disturbance_hat", "filter_error")


def _finite_list(a) -> Any:
    a = np.asarray(a, dtype=float)
    return np.where(np.isfinite(a), a, 0.0).tolist()


def _finite_lists(sig: dict, names: list[str]) -> dict[str, Any]:
    """Member 0's ``sig[k]`` as lists for each name, non-finite values as 0 (one finiteness
    test for all of them: a frame's ten signals are a few numbers each)."""
    rows = [np.asarray(sig[k][0], dtype=float) for k in names]
    if rows and np.isfinite(np.concatenate([r.ravel() for r in rows])).all():
        return {k: r.tolist() for k, r in zip(names, rows)}
    return {k: _finite_list(r) for k, r in zip(names, rows)}


def _step_of(t: float, h: float) -> int:
    """The first step whose time reaches ``t`` (where a Simulation applies an event at ``t``)."""
    k = int(np.ceil((t - 1e-9) / h - 1e-12))
    while k * h < t - 1e-9:
        k += 1
    while k > 0 and (k - 1) * h >= t - 1e-9:
        k -= 1
    return max(k, 0)


@dataclass
class Follower:
    """A run stepped in lock-step with the main one: the comparison or the ensemble."""

    sim: Any
    controller: str | None = None  # the comparison's controller
    gains: dict = field(default_factory=dict)
    members: int = 0  # the ensemble's
    keep: set = field(default_factory=set)  # switch paths of the main run not set on this one


class LiveSession:
    def __init__(self, doc: dict, seed: int | None, conn=None):
        from attlab.api import simulation
        from web.scenes import view_for

        sim_events, lab_events = split_events(doc.get("events") or [])
        #: the Simulation's document (the timeline's lab events are the session's to apply)
        self.doc = dict(doc, events=sim_events)
        self.seed, self.conn = seed, conn
        self.sim = simulation(self.doc, seed=seed)
        self.view = view_for(self.sim)
        self.lab_timeline = sorted(((float(e.get("t", 0.0)), str(e["path"]), e.get("value")) for e in lab_events),
                                   key=lambda e: e[0])
        self.lock = threading.RLock()
        self.playing = True
        self.speed = 1.0
        self.acc = 0.0
        self.status = "running"
        self.errors: list[str] = []  # timed events that did not apply (the session goes on)
        self.stop = threading.Event()
        self.compare: Follower | None = None
        self.ensemble: Follower | None = None
        self.history = SessionHistory(self.view.charts(self.sim), self.view.frame_signals)
        #: the signals the frames, the charts and the history use (:meth:`signals`)
        self._used = set(self.view.frame_signals) | {name for _, name, _ in self.view.charts(self.sim)}
        self._restart_timeline()

    def _restart_timeline(self) -> None:
        self.user_events: list[tuple[float, str, Any]] = []  # switches set by commands, in order
        self.lab_events: list[tuple[float, str, Any]] = []  # lab events applied, in order
        self._lab_i = 0

    # ---------------------------------------------------------------- viser

    def start_viser(self, key: str, control_port: int = 0, view_port: int = 0) -> tuple[int, int]:
        """Start both Viser servers on loopback, each refusing any request without ``key``."""
        import viser

        from web.viser_gate import install

        from web.control_panel import ControlPanel
        from web.plots import LivePlots

        install(key)
        S = self.view.scene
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
            if role == "control":  # the scenario's description is on the page, beside the view
                self.panel = ControlPanel(srv.gui, self.sim, self.command)
                # the readout and the charts right under the run controls, above the switches:
                # at 1366x768 the view, the run controls and two charts show without scrolling
                order = self.panel.run_folder.order + 0.01
            else:
                srv.gui.add_markdown(f"**{self.sim.scenario.name}** (presenter view: watching only)")
                order = None
            self.plots.append(LivePlots(srv.gui, self.sim, order=order))
        return self.servers[0].get_port(), self.servers[1].get_port()

    def clients(self) -> int:
        return sum(len(s.get_clients()) for s in getattr(self, "servers", []))

    # ---------------------------------------------------------------- commands

    def command(self, msg: Any) -> dict:
        with self.lock:
            try:
                c = parse_command(msg)
            except CommandError as e:
                return e.reply()
            try:
                self._apply(c)
                return {"ok": True, "frame": self.frame()}
            except CommandError as e:
                return e.reply()
            except (ValueError, KeyError, TypeError) as e:
                return {"ok": False, "error": str(e.args[0] if e.args else e)}

    def _apply(self, c) -> None:
        if isinstance(c, Set):
            self._set(c.path, c.value)
        elif isinstance(c, Play):
            self.playing = True
        elif isinstance(c, Pause):
            self.playing = False
        elif isinstance(c, Toggle):
            self.playing = not self.playing
        elif isinstance(c, Step):
            self.playing = False
            self._advance(c.n, follow_budget=None)  # asked for: the followers too, however long
        elif isinstance(c, Reset):
            self._reset()
        elif isinstance(c, Speed):
            self.speed = c.value
        elif isinstance(c, Snapshot):
            pass
        elif isinstance(c, (Compare, Ensemble)):
            self._lab(c)

    def _set(self, path: str, value: Any) -> None:
        self.sim.set_switch(path, value)
        self.user_events.append((self.sim.t, path, value))
        for name, f in (("compare", self.compare), ("ensemble", self.ensemble)):
            if f is not None and path not in f.keep:
                try:
                    f.sim.set_switch(path, value)
                except ValueError as e:
                    self.errors.append(f"t = {self.sim.t:.3f} s, {name} run: {e}")
        if hasattr(self, "panel"):
            self.panel.sync()

    def _reset(self) -> None:
        self.sim.reset()
        self.acc = 0.0
        self.status = "running"
        self._restart_timeline()
        self.history.clear()
        for p in getattr(self, "plots", []):
            p.reset()
        # a comparison or an ensemble on stays on: rebuilt from t = 0, an event of the new timeline
        if self.compare is not None:
            self._lab(Compare(cmd="compare", controller=self.compare.controller, gains=self.compare.gains))
        if self.ensemble is not None:
            self._lab(Ensemble(cmd="ensemble", members=self.ensemble.members))
        if hasattr(self, "panel"):
            self.panel.sync()

    # ---------------------------------------------------------------- comparison and ensemble

    def _follower_doc(self, skip) -> dict:
        """The main document with the switches set so far by commands as timed events (minus
        the paths in ``skip``): a new run stepped to now passes through the same timeline."""
        events = [e for e in self.doc["events"] if e["path"] not in skip]
        events += [{"t": t, "path": p, "value": v} for t, p, v in self.user_events if p not in skip]
        return dict(self.doc, events=sorted(events, key=lambda e: e["t"]))

    def _build_compare(self, c: Compare) -> Follower:
        from sim_core.simulation import MAIN, Simulation

        if c.controller not in self.sim.controllers:
            raise CommandError(f"compare.controller: unknown controller {c.controller!r}; choices: "
                               f"{sorted(self.sim.controllers)}", "controller")
        prefix = "controller" if c.controller == MAIN else f"controller_options.{c.controller}"
        keep = {"controller"} | {f"{prefix}.{g}" for g in c.gains}
        sim = Simulation.from_document(self._follower_doc(keep), seed=self.sim.seed, source="compare",
                                       compiled=self.sim.compiled)
        sim.set_switch("controller", c.controller)
        for g, v in c.gains.items():
            try:
                sim.set_switch(f"{prefix}.{g}", v)
            except ValueError as e:
                raise CommandError(f"compare.gains.{g}: {e}", f"gains.{g}") from None
        return Follower(sim, controller=c.controller, gains=dict(c.gains), keep=keep)

    def _build_ensemble(self, members: int) -> Follower:
        from sim_core.simulation import Simulation

        sim = Simulation.from_document(self._follower_doc(set()), members=members, seed=self.sim.seed, disperse=True,
                                       source="ensemble", compiled=self.sim.compiled)
        return Follower(sim, members=members)

    def _lab(self, c, budget: float | None = COMMAND_BUDGET) -> None:
        """Start, change or stop the comparison or the ensemble now (an event of the timeline).
        A new run is stepped up to the main run for ``budget`` seconds; the frames that follow
        bring it the rest of the way (until then it is ``catching_up`` and not drawn)."""
        if isinstance(c, Compare):
            f = None if c.controller is None else self._build_compare(c)
            self._catch_up(f, "compare", budget)
            self.compare = f
            self.lab_events.append((self.sim.t, "lab.compare", c.event_value()))
        else:
            n = c.members or 0
            f = self._build_ensemble(n) if n else None
            self._catch_up(f, "ensemble", budget)
            self.ensemble = f
            self.lab_events.append((self.sim.t, "lab.ensemble", n))
        if hasattr(self, "panel"):  # the plots and scenes follow at the next frame (render)
            self.panel.sync_lab(*self._mode())

    def _mode(self) -> tuple[str | None, int]:
        """What the scene and the charts draw: the followers that are up to the main run."""
        return (None if not self._level(self.compare) else self.compare.controller,
                0 if not self._level(self.ensemble) else self.ensemble.members)

    def _level(self, f: Follower | None) -> bool:
        return f is not None and (f.sim.k >= self.sim.k or f.sim.k >= f.sim.n_steps)

    def _catch_up(self, f: Follower | None, name: str, budget: float | None) -> None:
        """Step ``f`` up to the main run's step, for at most ``budget`` seconds (None: all)."""
        if f is None:
            return
        t0 = time.perf_counter()
        while f.sim.k < self.sim.k:
            k = f.sim.k
            try:
                f.sim.step(min(self.sim.k - f.sim.k, CATCH_UP_CHUNK))
            except ValueError as e:
                self.errors.append(f"t = {f.sim.t:.3f} s, {name} run: {e}")
            if f.sim.k == k or (budget is not None and time.perf_counter() - t0 > budget):
                break

    def _follow(self, budget: float | None) -> None:
        for name, f in (("compare", self.compare), ("ensemble", self.ensemble)):
            self._catch_up(f, name, budget)

    def _apply_due_lab_events(self, budget: float | None = COMMAND_BUDGET) -> None:
        while self._lab_i < len(self.lab_timeline) and _step_of(self.lab_timeline[self._lab_i][0], self.sim.h) <= self.sim.k:
            t, path, value = self.lab_timeline[self._lab_i]
            self._lab_i += 1
            try:
                self._lab(lab_command(path, value), budget)
            except (ValueError, KeyError, TypeError) as e:
                self.errors.append(f"t = {self.sim.t:.3f} s: {path}: {e}")
                self.playing = False

    def _next_lab_step(self) -> int | None:
        if self._lab_i >= len(self.lab_timeline):
            return None
        return _step_of(self.lab_timeline[self._lab_i][0], self.sim.h)

    # ---------------------------------------------------------------- stepping

    def _advance(self, n: int, follow_budget: float | None = None) -> float:
        """``n`` steps of the main run (lab events applied at their step), each follower
        stepped after it (for ``follow_budget`` seconds at most when it is catching up)."""
        sim = self.sim
        k0 = sim.k
        end = min(sim.k + n, sim.n_steps)
        while True:
            self._apply_due_lab_events(follow_budget)
            if sim.k >= end:
                break
            m = end - sim.k
            nxt = self._next_lab_step()
            if nxt is not None and nxt > sim.k:
                m = min(m, nxt - sim.k)
            try:
                sim.step(m)
            except ValueError as e:  # a timed event that does not apply: reported, skipped, paused
                self.errors.append(f"t = {sim.t:.3f} s: {e}")
                self.playing = False
                self._follow(follow_budget)
                return (sim.k - k0) * sim.h
            self._follow(follow_budget)
        if sim.k >= sim.n_steps:
            self.status = "finished"
            self.playing = False
        if any(m.status == "diverged" for m in sim.status):
            self.status = "diverged"
            self.playing = False
        return (sim.k - k0) * sim.h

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
                dt_sim += self._advance(k, follow_budget=FOLLOW_BUDGET)
                done += k
                if time.perf_counter() - t0 > TICK_BUDGET:
                    break
            self.acc = min(self.acc - done * self.sim.h, self.sim.h * MAX_STEPS_PER_TICK)
            return dt_sim

    # ---------------------------------------------------------------- frames

    def signals(self) -> tuple[dict, dict | None, dict | None]:
        """The signals now of the main run, the comparison and the ensemble (None when off)."""
        with self.lock:
            # what the frames, the charts and the history use: the Euler-321 angles no view
            # draws are left out (Simulation.signals_now's ``only``)
            used = self._used
            sig = self.sim.signals_now(only=used)
            with np.errstate(all="ignore"):
                sig_c = None if self.compare is None else self.compare.sim.signals_now(only=used)
                sig_e = None if self.ensemble is None else self.ensemble.sim.signals_now(only=used)
        return sig, sig_c, sig_e

    def timeline(self) -> list[dict]:
        """The main run's switch events and the lab events, in time order."""
        ev = [(t, p, v) for t, p, v in self.sim.events] + list(self.lab_events)
        return [{"t": t, "path": p, "value": v} for t, p, v in sorted(ev, key=lambda e: e[0])]

    def _chart_signals(self, sig: dict) -> list[str]:
        return list(dict.fromkeys(name for _, name, _ in self.view.charts(self.sim) if name in sig))

    def frame(self, sig: dict | None = None, sig_c: dict | None = None, sig_e: dict | None = None) -> dict:
        if sig is None:
            sig, sig_c, sig_e = self.signals()
        m = self.sim.status[0]
        names = [k for k in self.view.frame_signals if k in sig]
        out = {
            "type": "frame",
            "t": self.sim.t,
            "step": self.sim.k,
            "duration": self.sim.n_steps * self.sim.h,
            "status": self.status,
            "compiled": self.sim.compiled,
            "playing": self.playing,
            "speed": self.speed,
            "diverged": None if m.status != "diverged" else {"signal": m.signal, "time": m.time},
            "events": self.timeline(),
            "errors": list(self.errors),
            "switches": self._switch_values(),
            "signals": _finite_lists(sig, names),
            "clients": self.clients(),
        }
        scene = (getattr(self, "scenes", None) or [None])[0]
        if self.compare is not None and sig_c is not None:
            cm = self.compare.sim.status[0]
            out["compare"] = {
                "controller": self.compare.controller, "gains": self.compare.gains,
                "status": cm.status, "step": self.compare.sim.k, "catching_up": not self._level(self.compare),
                "signals": _finite_lists(sig_c, [k for k in names if k in sig_c]),
                # the ghost's node in the control view's Viser scene, once drawn there
                "ghost": scene.GHOST_NODE if scene is not None and scene.ghost is not None and scene.ghost.visible
                else None,
            }
        if self.ensemble is not None and sig_e is not None:
            from web.plots import percentiles

            stats = {k: percentiles(sig_e[k]) for k in self._chart_signals(sig_e)}
            out["ensemble"] = {
                "members": self.ensemble.members, "step": self.ensemble.sim.k,
                "catching_up": not self._level(self.ensemble),
                "diverged": sum(s.status == "diverged" for s in self.ensemble.sim.status),
                "p5": {k: v[0].tolist() for k, v in stats.items()},
                "median": {k: v[1].tolist() for k, v in stats.items()},
                "p95": {k: v[2].tolist() for k, v in stats.items()},
                # members drawn in the control view's Viser scene
                "cloud": scene.cloud_members if scene is not None and scene.cloud_nodes else 0,
            }
        return out

    def _switch_values(self) -> dict:
        """The main run's switches now (:meth:`Simulation.switches`), read again only once a
        switch changed (its ``switch_epoch``)."""
        cached = getattr(self, "_switches_at", None)
        if cached is None or cached[0] is not self.sim or cached[1] != self.sim.switch_epoch:
            cached = self._switches_at = (self.sim, self.sim.switch_epoch, self.sim.switches())
        return cached[2]

    def switch_table(self) -> list[dict]:
        """Every switch of the main run as its component declares it (path, kind, group,
        label, choices, range; :class:`sim_core.switches.SwitchSpec`) with its value now: what
        the panel draws its widgets from, for API clients."""
        from sim_core.switches import table_rows

        with self.lock:
            return table_rows(self.sim)

    def export(self, fmt: str | None) -> dict:
        """The session's history (:mod:`web.session_history`) as ``csv`` text or ``png`` bytes."""
        with self.lock:
            if fmt == "csv":
                return {"ok": True, "data": self.history.csv()}
            if fmt == "png":
                return {"ok": True, "data": self.history.png(f"{self.sim.scenario.name} · t = {self.sim.t:.2f} s")}
        return {"ok": False, "error": f"format: expected 'csv' or 'png', got {fmt!r}"}

    def render(self, dt_sim: float, draw_plots: bool, sig: dict, sig_c: dict | None = None,
               sig_e: dict | None = None) -> None:
        with self.lock:
            t, status = self.sim.t, self.status
            compare, members = self._mode()
        self.history.push(t, sig, sig_c, sig_e)
        rows = None  # both panels chart the same run: its rows are computed once a frame
        for srv, scene, plots in zip(self.servers, self.scenes, self.plots):
            plots.set_mode(compare, members)
            rows = plots.push(t, sig, sig_c, sig_e, rows=rows)
            if not srv.get_clients():  # nobody is looking: keep the history, skip the drawing
                scene.stale = True
                continue
            with srv.atomic():
                scene.update(sig, dt_sim)
                want = compare if sig_c is not None else None
                if (scene.ghost is not None and scene.ghost.visible) != (want is not None) or \
                        (want is not None and getattr(scene, "_ghost_for", None) != want):
                    scene.show_ghost(want)
                    scene._ghost_for = want
                if want is not None:
                    scene.update_ghost(sig_c)
                n = members if sig_e is not None else 0
                if scene.cloud_members != n or (n and not scene.cloud_nodes):
                    scene.show_cloud(n)
                if n:
                    scene.update_cloud(sig_e)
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
            if self.stop.is_set():
                break
            now = time.perf_counter()
            dt_sim = self.tick(now - last)
            last = now
            # one evaluation of the signals serves the scene, the plots and the frame
            sig, sig_c, sig_e = self.signals()
            self.render(dt_sim, draw_plots=(k % 3 == 0), sig=sig, sig_c=sig_c, sig_e=sig_e)
            if self.conn is not None:  # every frame (30 Hz) goes on to the WebSocket clients
                with self.lock:
                    self._send_frame(self.frame(sig, sig_c, sig_e))
            k += 1
            self._wait(now + period, now + MIN_FRAME_GAP)

    def _wait(self, deadline: float, earliest: float) -> None:
        """Sleep until ``deadline`` (the next frame's time), unless a command arrives first:
        then return at once, or at ``earliest`` when it came sooner after the last frame, so
        that the frame answering a toggle goes out without waiting for the schedule (up to a
        frame period sooner), and a flood of commands costs at most one frame per
        :data:`MIN_FRAME_GAP`."""
        remaining = deadline - time.perf_counter()
        if remaining <= 0.0:
            return
        if self.conn is None:
            time.sleep(remaining)
            return
        try:
            if not self.conn.poll(remaining):
                return
        except (EOFError, OSError):
            self.stop.set()
            return
        time.sleep(max(0.0, earliest - time.perf_counter()))

    def _poll_commands(self) -> None:
        if self.conn is None:
            return
        try:
            while self.conn.poll():
                msg = self.conn.recv()
                if msg.get("cmd") == "shutdown":
                    self.stop.set()
                    return
                # a download of the history or the switch table: asked by the lab server itself,
                # never a session command
                if msg.get("cmd") == "export":
                    reply = self.export(msg.get("format"))
                elif msg.get("cmd") == "switch_table":
                    reply = {"ok": True, "data": self.switch_table()}
                else:
                    reply = self.command(msg)
                reply["type"] = "reply"
                reply["id"] = msg.get("id")
                self._send(reply)
        except (EOFError, OSError):
            self.stop.set()

    def _send_frame(self, frame: dict) -> None:
        """A frame goes to the lab server as its JSON text, made here once: the server relays
        the text to every viewer as it is (40 sessions' frames, 1,200 a second, would
        otherwise be decoded and encoded again in the one server process)."""
        self._send({"type": "frame", "clients": frame["clients"], "json": dumps_finite(frame)})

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
        import os

        from sim_core import compiled_loop, kernel_cache

        os.nice(SESSION_NICENESS)
        session = LiveSession(doc, seed, conn)
        # a session steps one way from its first step to its last (a share link replays it):
        # compiled when its loop is built; when it is not (a cold machine, the server's builder
        # at work), in Python through the same kernels, so that the first frame need not wait
        # for a compilation, unless that Python path needs the loop's build too (then it waits)
        loop = compiled_loop.loop_for(session.sim)
        if loop is not None and kernel_cache.part_problem(compiled_loop.part_name(loop)) is not None:
            if compiled_loop.python_path_needs(loop):
                conn.send({"type": "building", "parts": [compiled_loop.part_name(loop)]})
                compiled_loop.ready(loop)
            else:
                session.sim.compiled = False  # before its first step; its followers copy it
        ports = session.start_viser(key)
        conn.send({"type": "ready", "ports": ports})
    except Exception as e:
        conn.send({"type": "error", "error": f"{type(e).__name__}: {e}", "trace": traceback.format_exc(limit=4)})
        return
    except KeyboardInterrupt:  # a terminal's Ctrl-C while it starts (as below)
        return
    try:
        session.serve_forever()
    except KeyboardInterrupt:
        # a terminal's Ctrl-C reaches every process of the lab at once: the server stops and
        # says so; a session just ends (a traceback of where it was waiting would tell nothing)
        pass
    finally:
        for s in session.servers:
            try:
                s.stop()
            except Exception:
                pass
