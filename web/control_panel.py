"""The control panel (Viser GUI) of a live session: run controls, controller and observer
choice, gains, faults, noise, disturbance and graph links. Every change goes through the
session's command handler, so panel and WebSocket API act the same and every change is an
event in the timeline."""

from __future__ import annotations

from typing import Any, Callable

SPEEDS = ["0.1", "0.25", "0.5", "1", "2", "5", "10", "25", "50", "100"]
OFF = "off"
MEMBERS = [OFF, "10", "25", "50", "100"]


class ControlPanel:
    def __init__(self, gui, sim, command: Callable[[dict], dict]):
        self.gui, self.sim, self.command = gui, sim, command
        self.handles: dict[str, Any] = {}
        self._syncing = False
        self._build()

    def _on(self, handle, fn):
        @handle.on_update
        def _(_event) -> None:
            if not self._syncing:
                fn(handle.value)

        return handle

    def _set(self, path: str):
        return lambda v: self.command({"cmd": "set", "path": path, "value": v})

    def _build(self) -> None:
        gui, sim = self.gui, self.sim
        sw = sim.switches()
        with gui.add_folder("Run"):
            self.play = gui.add_button("Play / pause")
            self.play.on_click(lambda _: self.command({"cmd": "toggle"}))
            gui.add_button("Step").on_click(lambda _: self.command({"cmd": "step", "n": 1}))
            gui.add_button("Reset").on_click(lambda _: self.command({"cmd": "reset"}))
            self.speed = self._on(gui.add_dropdown("Speed (x real time)", SPEEDS, initial_value="1"),
                                  lambda v: self.command({"cmd": "speed", "value": float(v)}))
        with gui.add_folder("Controller"):
            names = list(sim.controllers)
            self.handles["controller"] = self._on(gui.add_dropdown("Controller", names, initial_value=sw["controller"]),
                                                  self._set("controller"))
            if sim.observer is not None:
                self.handles["observer"] = self._on(gui.add_checkbox(f"Observer ({sim.observer.kind})", sw["observer"]),
                                                    self._set("observer"))
            for path, v in sw.items():
                law = sim.controllers["main" if path.startswith("controller.") else path.split(".")[1]] \
                    if path.startswith(("controller.", "controller_options.")) else None
                if law is not None and isinstance(v, str) and path.split(".")[-1] in law.options:
                    label = path.replace("controller_options.", "").replace("controller.", "main.")
                    self.handles[path] = self._on(
                        gui.add_dropdown(label, list(law.options[path.split(".")[-1]]), initial_value=v), self._set(path))
                    continue
                if (path.startswith("controller.") or path.startswith("controller_options.")) and isinstance(v, float):
                    hi = max(1.0, abs(v) * 4.0)
                    self.handles[path] = self._on(
                        gui.add_slider(path.replace("controller_options.", "").replace("controller.", "main."),
                                       0.0, hi, hi / 200.0, v), self._set(path))
        if sim.faults.names:
            with gui.add_folder("Faults"):
                for i, name in enumerate(sim.faults.names):
                    p = f"faults.{name}"
                    self.handles[p + ".enabled"] = self._on(
                        gui.add_checkbox(f"{name} ({sim.faults.kind[i]})", sw[p + ".enabled"]), self._set(p + ".enabled"))
                    vals = sw[p + ".value"]
                    if sim.faults.kind[i] != "outage" and vals:
                        lo, hi = (0.0, 1.0) if sim.faults.kind[i] == "loss_of_effectiveness" else (-2.0, 2.0)
                        self.handles[p + ".value"] = self._on(
                            gui.add_slider(f"{name} value", lo, hi, 0.01, float(vals[0])), self._set(p + ".value"))
        with gui.add_folder("Noise and disturbance"):
            for path in ("sensors.attitude_noise.enabled", "sensors.rate_gyro.enabled", "disturbance.enabled"):
                if path in sw:
                    self.handles[path] = self._on(gui.add_checkbox(path.split(".")[-2].replace("_", " "), sw[path]),
                                                  self._set(path))
            if "sensors.attitude_noise.model" in sw:
                p = "sensors.attitude_noise.model"
                self.handles[p] = self._on(gui.add_dropdown("noise model", ["cone", "rotation"], initial_value=sw[p]),
                                           self._set(p))
            if "sensors.attitude_noise.half_angle_deg" in sw:
                p = "sensors.attitude_noise.half_angle_deg"
                self.handles[p] = self._on(gui.add_slider("noise half-angle (deg)", 0.0, 1.0, 0.01, sw[p]), self._set(p))
        graph = [p for p in sw if p.startswith("graph.")]
        if graph:
            with gui.add_folder("Graph links"):
                for p in graph:
                    parts = p.split(".")
                    label = (f"link SC{int(parts[2]) + 1}-SC{int(parts[3]) + 1}" if parts[1] == "edge"
                             else f"SC{int(parts[2]) + 1} sees the reference")
                    self.handles[p] = self._on(gui.add_checkbox(label, bool(sw[p])),
                                               lambda v, p=p: self.command({"cmd": "set", "path": p,
                                                                            "value": (1.0 if v else 0.0) if "edge" in p else v}))
        with gui.add_folder("Compare and Monte Carlo"):
            # a second run of the same scenario, seed, faults and events with another controller
            # (or the same law with other gains), drawn as a ghost; and a live Monte Carlo cloud
            self.compare = self._on(gui.add_dropdown("Compare with", [OFF] + list(sim.controllers), initial_value=OFF),
                                    lambda v: self._compare())
            self.compare_gains = self._on(gui.add_text("Compare gains (JSON)", initial_value=""),
                                          lambda v: self._compare() if self.compare.value != OFF else None)
            self.members = self._on(gui.add_dropdown("Monte Carlo members", MEMBERS, initial_value=OFF),
                                    lambda v: self.command({"cmd": "ensemble", "members": 0 if v == OFF else int(v)}))
            self.lab_note = gui.add_markdown("")
        self.share = gui.add_markdown("")

    def _compare(self) -> None:
        import json

        name = self.compare.value
        text = self.compare_gains.value.strip()
        try:
            gains = json.loads(text) if text else {}
        except ValueError:
            self.lab_note.content = "compare gains: expected a JSON object such as {\"kp\": 20}"
            return
        reply = self.command({"cmd": "compare", "controller": None if name == OFF else name,
                              "gains": gains if name != OFF else {}})
        self.lab_note.content = "" if reply.get("ok") else f"**{reply.get('error')}**"

    def sync_lab(self, compare: str | None, members: int) -> None:
        """Show the comparison's controller and the ensemble's size (after API commands)."""
        self._syncing = True
        try:
            c = OFF if compare is None else compare
            if self.compare.value != c:
                self.compare.value = c
            m = OFF if not members else str(members)
            if m not in self.members.options:
                self.members.options = list(self.members.options) + [m]
            if self.members.value != m:
                self.members.value = m
        finally:
            self._syncing = False

    def sync(self) -> None:
        """Show the simulation's current switch values (after WebSocket commands or a reset)."""
        sw = self.sim.switches()
        self._syncing = True
        try:
            for path, h in self.handles.items():
                if path not in sw:
                    continue
                v = sw[path]
                if path.endswith(".value") and isinstance(v, list):
                    v = float(v[0]) if v else 0.0
                if path.startswith("graph.edge."):
                    v = bool(v)
                if h.value != v:
                    h.value = v
        finally:
            self._syncing = False
