"""The control panel (Viser GUI) of a live session: run controls, controller and observer
choice, gains, faults, noise, disturbance and graph links. Every change goes through the
session's command handler, so panel and WebSocket API act the same and every change is an
event in the timeline."""

from __future__ import annotations

from typing import Any, Callable

from web.display import labels

SPEEDS = ["0.1", "0.25", "0.5", "1", "2", "5", "10", "25", "50", "100"]
OFF = "off"
MEMBERS = [OFF, "10", "25", "50", "100"]


class ControlPanel:
    def __init__(self, gui, sim, command: Callable[[dict], dict]):
        self.gui, self.sim, self.command = gui, sim, command
        self.labels = labels(sim.scenario)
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

    def _label(self, spec) -> tuple[str, str | None]:
        """A switch's label and hover text: the scenario's display names (:mod:`web.display`)
        where it has them (a gain's symbol and unit, its description and equation on hover),
        else the component's own label; the path itself stays the API's."""
        p, lab = spec.path, self.labels.get(spec.path)
        if p.startswith(("controller.", "controller_options.")) and lab is not None:
            owner = "" if p.startswith("controller.") else p.split(".")[1] + ": "
            text = owner + (lab.symbol or p.split(".")[-1]) + (f" [{lab.unit}]" if lab.unit else "")
            eq = f"eq. {lab.equation}" if lab.equation else None
            return text, " · ".join(x for x in (lab.description, eq, p) if x)
        if p == "observer" and lab is not None:
            return f"Observer: {lab.label}", " · ".join(x for x in (lab.description, spec.label) if x)
        if p.startswith("faults.") and p.endswith(".enabled"):
            fl = self.labels.get(p[: -len(".enabled")])
            if fl is not None:
                return fl.label, " · ".join(x for x in (fl.description, spec.label) if x)
        return spec.label, None

    def _widget(self, spec, value):
        """The widget for one switch (:class:`sim_core.switches.SwitchSpec`): a dropdown for a
        choice, a checkbox for a toggle or a graph link, a slider for a number (and for the
        first value of a ranged vector, e.g. a fault's); unranged vectors have no widget."""
        gui, p = self.gui, spec.path
        text, hint = self._label(spec)
        if spec.kind == "choice":
            return self._on(gui.add_dropdown(text, spec.choices, initial_value=value, hint=hint), self._set(p))
        if spec.kind == "bool":
            return self._on(gui.add_checkbox(text, bool(value), hint=hint), self._set(p))
        if spec.kind == "link":
            return self._on(gui.add_checkbox(text, bool(value), hint=hint),
                            lambda v: self.command({"cmd": "set", "path": p, "value": 1.0 if v else 0.0}))
        if spec.low is None or spec.high is None or (isinstance(value, list) and not value):
            return None
        first = value[0] if isinstance(value, list) else value
        return self._on(gui.add_slider(text, spec.low, spec.high, (spec.high - spec.low) / 200.0, float(first),
                                       hint=hint), self._set(p))

    def _legend(self) -> str:
        """What each controller choice is, by its name (the dropdown's values stay the API's)."""
        rows = []
        for name in self.sim.controllers:
            prefix = "controller" if name == "main" else f"controller_options.{name}"
            lab = self.labels.get(prefix)
            if lab is not None:
                rows.append(f"- **{name}**: {lab.label}" + (f" ({lab.description})" if lab.description else ""))
        return "\n".join(rows)

    def _build(self) -> None:
        gui, sim = self.gui, self.sim
        self.run_folder = gui.add_folder("Run")
        with self.run_folder:
            self.play = gui.add_button("Play / pause")
            self.play.on_click(lambda _: self.command({"cmd": "toggle"}))
            gui.add_button("Step").on_click(lambda _: self.command({"cmd": "step", "n": 1}))
            gui.add_button("Reset").on_click(lambda _: self.command({"cmd": "reset"}))
            self.speed = self._on(gui.add_dropdown("Speed (x real time)", SPEEDS, initial_value="1"),
                                  lambda v: self.command({"cmd": "speed", "value": float(v)}))
        groups: dict[str, list] = {}
        for sw_ in sim.switch_table().values():  # the switches as their components declare them
            if sw_.spec.listed:
                groups.setdefault(sw_.spec.group, []).append(sw_)
        for group, items in groups.items():
            with gui.add_folder(group):
                for sw_ in items:
                    h = self._widget(sw_.spec, sw_.get())
                    if h is not None:
                        self.handles[sw_.spec.path] = h
                    if sw_.spec.path == "controller" and self._legend():
                        self.legend = gui.add_markdown(self._legend())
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
