"""Rolling uPlot charts of the signals that matter for each plant kind, and the live metric
readout (settling time so far, energy so far)."""

from __future__ import annotations

from collections import deque

import numpy as np

WINDOW = 400
COLORS = ["#d62728", "#2ca02c", "#1f77b4", "#9467bd", "#ff7f0e", "#8c564b"]


def chart_specs(sim) -> list[tuple[str, str, callable]]:
    """(title, signal, extractor → 1-D array of series values) for this plant."""
    kind = sim.plant.kind
    deg = np.degrees
    specs = []
    if kind in ("rigid_spacecraft", "relative_pose"):
        specs.append(("attitude error (deg)", "attitude_error_angle", lambda s: deg(np.atleast_1d(s[0]))))
    if kind == "rigid_spacecraft":
        specs.append(("body rate ω (rad/s)", "omega", lambda s: s[0]))
        specs.append(("applied torque (N·m)", "torque", lambda s: s[0]))
        if sim.plant.wheels:
            specs.append(("wheel speed Ω (rad/s)", "wheel_speed", lambda s: s[0]))
        if sim.observer is not None:
            specs.append(("observer error ‖ω̃‖ (rad/s)", "omega_error", lambda s: np.atleast_1d(np.linalg.norm(s[0]))))
    elif kind == "formation":
        specs.append(("attitude error per spacecraft (deg)", "attitude_error_angle", lambda s: deg(s[0])))
        specs.append(("torque ‖u_i‖ (N·m)", "torque", lambda s: np.linalg.norm(s[0], axis=-1)))
    elif kind == "relative_pose":
        specs.append(("relative position p (m)", "p", lambda s: s[0]))
        specs.append(("force (N)", "force", lambda s: s[0]))
    elif kind == "quadrotor_attitude":
        specs.append(("Euler angles (deg)", "euler", lambda s: deg(s[0])))
        specs.append(("Euler rates Θ̇ (deg/s)", "euler_rate", lambda s: deg(s[0])))
        specs.append(("body rate (deg/s)", "omega", lambda s: deg(s[0])))
        specs.append(("rotor thrust (N)" if sim.plant.M is not None else "torque (N·m)",
                      "rotor_thrust" if sim.plant.M is not None else "torque", lambda s: s[0]))
        # present only with seed-001's observer and law (LivePlots skips absent signals)
        specs.append(("disturbance estimate d̂ (rad/s²)", "disturbance_hat", lambda s: s[0]))
        specs.append(("filter error e_f", "filter_error", lambda s: s[0]))
    return specs


class LivePlots:
    def __init__(self, gui, sim):
        import viser.uplot as up

        self.sim = sim
        self.t = deque(maxlen=WINDOW)
        self.charts = []
        sig = sim.signals_now()
        for title, name, fn in chart_specs(sim):
            if name not in sig:
                continue
            n = len(fn(sig[name]))
            series = (up.Series(label="t"),) + tuple(
                up.Series(label=f"{i}", stroke=COLORS[i % len(COLORS)], width=1.5) for i in range(n))
            data = (np.zeros(2),) + tuple(np.zeros(2) for _ in range(n))
            h = gui.add_uplot(data, series, title=title, aspect=2.0)
            self.charts.append((h, name, fn, deque(maxlen=WINDOW)))
        self.metrics = gui.add_markdown("")
        self.energy = 0.0
        self.last_t = 0.0
        self.last_above: float | None = 0.0

    def reset(self) -> None:
        self.t.clear()
        for _, _, _, buf in self.charts:
            buf.clear()
        self.energy, self.last_t, self.last_above = 0.0, 0.0, 0.0

    def push(self, t: float, sig: dict) -> None:
        self.t.append(t)
        for _, name, fn, buf in self.charts:
            buf.append(np.asarray(fn(sig[name]), dtype=float))
        dt = max(0.0, t - self.last_t)
        self.last_t = t
        if "torque" in sig:
            self.energy += float(np.sum(sig["torque"][0] ** 2)) * dt
        if "attitude_error_angle" in sig and np.max(sig["attitude_error_angle"][0]) > np.radians(1.0):
            self.last_above = t

    def draw(self, status: str) -> None:
        if len(self.t) >= 2:
            tt = np.asarray(self.t)
            for h, _, _, buf in self.charts:
                arr = np.asarray(buf)
                h.data = (tt,) + tuple(arr[:, i] for i in range(arr.shape[1]))
        settle = f"{self.last_above:.2f} s" if self.last_above is not None else "-"
        self.metrics.content = (f"**t = {self.last_t:.2f} s** · status: {status}  \n"
                                f"last time error > 1°: {settle} · energy ∫‖τ‖² dt = {self.energy:.3f}")
