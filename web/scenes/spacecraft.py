"""Rigid spacecraft view. Scene: the body with its axes, the reference attitude as a ghost,
reaction wheels spinning at (a visible fraction of) their speed, faulty actuators in red; a
comparison run as a translucent orange body, a Monte Carlo ensemble as thin axes and the
tips of every member's body axes. Charts: attitude error, body rate, torque, wheel speed,
observer error."""

from __future__ import annotations

import numpy as np

from sim_core.math import quat_from_rotvec, quat_multiply
from web.scenes._base import (BODY, GHOST, GHOST_OPACITY, GREY, RED, PlantView, SceneView, align_z,
                              faulty_channels)

DIMS = (1.2, 1.0, 0.8)
FRAME_SIGNALS = ("q", "omega", "wheel_speed", "torque", "command", "actuator_before_faults", "actuator_output",
                 "attitude_error_angle", "omega_hat", "omega_error", "disturbance_hat", "filter_error")


def chart_specs(sim) -> list:
    specs = [("attitude error (deg)", "attitude_error_angle", lambda s: np.degrees(s)[:, None]),
             ("body rate ω (rad/s)", "omega", lambda s: s),
             ("applied torque (N·m)", "torque", lambda s: s)]
    if sim.plant.wheels:
        specs.append(("wheel speed Ω (rad/s)", "wheel_speed", lambda s: s))
    if sim.observer is not None:
        specs.append(("observer error ‖ω̃‖ (rad/s)", "omega_error", lambda s: np.linalg.norm(s, axis=-1)[:, None]))
    return specs


class SpacecraftScene(SceneView):
    def build(self) -> None:
        sc = self.server.scene
        sc.add_grid("/grid", width=6, height=6, position=(0, 0, -1.5))
        self.camera((3.2, 2.6, 2.0))
        self.ref = sc.add_box("/reference", color=GREY, dimensions=DIMS, opacity=0.25,
                              wxyz=tuple(self.sim.ref["q"][0]))
        self.body = sc.add_frame("/sc", axes_length=1.0, axes_radius=0.02)
        sc.add_box("/sc/hull", color=BODY, dimensions=DIMS, opacity=0.85)
        self.wheels = []
        self.spin = np.zeros(0)
        if self.sim.plant.wheels:
            G = self.sim.plant.G
            self.spin = np.zeros(G.shape[1])
            for i in range(G.shape[1]):
                axis = G[:, i]
                pos = tuple(0.75 * axis * np.array(DIMS) / max(DIMS) + 0.0)
                base = align_z(axis)
                node = sc.add_frame(f"/sc/wheel{i}", show_axes=False, position=pos, wxyz=tuple(base))
                disc = sc.add_cylinder(f"/sc/wheel{i}/disc", radius=0.18, height=0.06, color=(60, 60, 60))
                sc.add_box(f"/sc/wheel{i}/marker", color=(250, 250, 250), dimensions=(0.16, 0.03, 0.07), position=(0.08, 0, 0))
                self.wheels.append((node, disc, base))
        self.plumes = []
        thrusters = self.sim.scenario.actuators.thrusters
        if thrusters is not None:
            r, f = thrusters.geometry()
            scale = 0.6 / max(np.abs(r).max(), 1e-9)
            for i in range(len(r)):
                # a plume points against the thrust, from the nozzle; its length follows |F_i|
                base = align_z(-f[i])
                node = sc.add_frame(f"/sc/thruster{i}", show_axes=False, position=tuple(r[i] * scale), wxyz=tuple(base))
                sc.add_box(f"/sc/thruster{i}/nozzle", color=(80, 80, 80), dimensions=(0.08, 0.08, 0.08))
                plume = sc.add_cylinder(f"/sc/thruster{i}/plume", radius=0.05, height=1.0, color=(255, 160, 40),
                                        opacity=0.7, position=(0, 0, 0.0), scale=(1.0, 1.0, 0.01))
                self.plumes.append(plume)
        self.label = sc.add_label("/sc/label", "spacecraft", position=(0, 0, 0.7))

    def update(self, sig: dict, dt_sim: float) -> None:
        self.body.wxyz = tuple(sig["q"][0])
        if self.plumes:
            F = sig["actuator_output"][0]
            ref = max(1.0, float(np.abs(F).max()))
            bad = faulty_channels(self.sim, self.sim.t)
            for i, plume in enumerate(self.plumes):
                length = 0.05 + 0.8 * abs(F[i]) / ref
                plume.scale = (1.0, 1.0, length)
                plume.position = (0.0, 0.0, 0.5 * length * np.sign(F[i] if F[i] != 0 else 1.0))
                plume.color = RED if i in bad else (255, 160, 40)
        self.ref.wxyz = tuple(self.sim.ref["q"][0])
        if self.wheels:
            bad = faulty_channels(self.sim, self.sim.t)
            # the displayed spin is slowed 20x so that hundreds of rad/s stay visible
            self.spin = (self.spin + sig["wheel_speed"][0] * dt_sim / 20.0) % (2 * np.pi)
            for i, (node, disc, base) in enumerate(self.wheels):
                node.wxyz = tuple(quat_multiply(base, quat_from_rotvec(np.array([0, 0, self.spin[i]]))))
                disc.color = RED if i in bad else (60, 60, 60)

    def build_ghost(self) -> None:
        sc = self.server.scene
        self.ghost = sc.add_frame(self.GHOST_NODE, axes_length=0.8, axes_radius=0.012, visible=False)
        sc.add_box(f"{self.GHOST_NODE}/hull", color=GHOST, dimensions=DIMS, opacity=GHOST_OPACITY)
        self.ghost_label = sc.add_label(f"{self.GHOST_NODE}/label", "compare", position=(0, 0, -0.7))

    def update_ghost(self, sig: dict) -> None:
        self.ghost.wxyz = tuple(sig["q"][0])

    def update_cloud(self, sig: dict) -> None:
        q = sig["q"]
        self._attitude_cloud(q, np.zeros((len(q), 3)), 1.5, tips=True)  # longer than the hull


VIEW = PlantView("rigid_spacecraft", SpacecraftScene, chart_specs, FRAME_SIGNALS)
