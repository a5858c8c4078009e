"""Quadrotor attitude view. Scene: the body, four rotors whose size follows their thrust (red
when faulty), and the ±36° roll/pitch constraint bounds of seed-001 as lines; a comparison
run as a translucent orange airframe, a Monte Carlo ensemble as thin axes and axis tips.
Charts: Euler angles and rates, body rate, rotor thrust (or torque), and seed-001's
disturbance estimate and filter error when present."""

from __future__ import annotations

import numpy as np

from web.scenes._base import BODY, GHOST, GHOST_OPACITY, GREY, RED, PlantView, SceneView, faulty_channels

S = 4.0  # display scale: arms of 0.225 m are drawn 0.9 m long
ARMS = np.array([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]], float)  # plus configuration, motors 1-4
FRAME_SIGNALS = ("q", "omega", "euler", "torque", "rotor_thrust", "command", "actuator_before_faults",
                 "actuator_output", "attitude_error_angle", "euler_rate", "disturbance_hat", "filter_error")


def chart_specs(sim) -> list:
    deg = np.degrees
    rotors = sim.plant.M is not None
    return [("Euler angles (deg)", "euler", lambda s: deg(s)),
            ("Euler rates Θ̇ (deg/s)", "euler_rate", lambda s: deg(s)),
            ("body rate (deg/s)", "omega", lambda s: deg(s)),
            ("rotor thrust (N)" if rotors else "torque (N·m)", "rotor_thrust" if rotors else "torque", lambda s: s),
            # present only with seed-001's observer and law (LivePlots skips absent signals)
            ("disturbance estimate d̂ (rad/s²)", "disturbance_hat", lambda s: s),
            ("filter error e_f", "filter_error", lambda s: s)]


class QuadrotorScene(SceneView):
    def _arm(self) -> float:
        return S * (self.sim.plant.M[0, 1] if self.sim.plant.M is not None else 0.225)

    def build(self) -> None:
        sc = self.server.scene
        sc.add_grid("/grid", width=4, height=4, position=(0, 0, -1))
        self.camera((2.4, -2.0, 1.8))
        self.body = sc.add_frame("/quad", axes_length=0.8, axes_radius=0.02)
        l = self._arm()
        sc.add_box("/quad/arm_x", color=BODY, dimensions=(2 * l, 0.06, 0.04))
        sc.add_box("/quad/arm_y", color=BODY, dimensions=(0.06, 2 * l, 0.04))
        self.rotors = [sc.add_cylinder(f"/quad/rotor{i + 1}", radius=0.22, height=0.02, color=GREY,
                                       position=tuple(l * a + [0, 0, 0.05])) for i, a in enumerate(ARMS)]
        c = np.radians(36.0)
        pts = []
        for ang in (c, -c):
            pts.append([[0, 0, 0], [1.2 * np.sin(ang), 0, 1.2 * np.cos(ang)]])
            pts.append([[0, 0, 0], [0, 1.2 * np.sin(ang), 1.2 * np.cos(ang)]])
        sc.add_line_segments("/bounds", np.asarray(pts, np.float32), colors=(230, 120, 40), thickness=0.015)
        sc.add_label("/bounds/label", "±36° roll/pitch bounds", position=(0, 0, 1.3))

    def update(self, sig: dict, dt_sim: float) -> None:
        self.body.wxyz = tuple(sig["q"][0])
        if "rotor_thrust" in sig:
            F = sig["rotor_thrust"][0]
            ref = max(1e-6, float(np.abs(F).max()))
            bad = faulty_channels(self.sim, self.sim.t)
            for i, r in enumerate(self.rotors):
                r.scale = (0.4 + 0.6 * abs(F[i]) / ref, 0.4 + 0.6 * abs(F[i]) / ref, 1.0)
                r.color = RED if i in bad else GREY

    def build_ghost(self) -> None:
        sc = self.server.scene
        l = self._arm()
        g = self.GHOST_NODE
        self.ghost = sc.add_frame(g, axes_length=0.6, axes_radius=0.01, visible=False)
        sc.add_box(f"{g}/arm_x", color=GHOST, dimensions=(2 * l, 0.06, 0.04), opacity=GHOST_OPACITY)
        sc.add_box(f"{g}/arm_y", color=GHOST, dimensions=(0.06, 2 * l, 0.04), opacity=GHOST_OPACITY)
        for i, a in enumerate(ARMS):
            sc.add_cylinder(f"{g}/rotor{i + 1}", radius=0.22, height=0.02, color=GHOST, opacity=GHOST_OPACITY,
                            position=tuple(l * a + [0, 0, 0.05]))
        self.ghost_label = sc.add_label(f"{g}/label", "compare", position=(0, 0, -0.4))

    def update_ghost(self, sig: dict) -> None:
        self.ghost.wxyz = tuple(sig["q"][0])

    def update_cloud(self, sig: dict) -> None:
        q = sig["q"]
        self._attitude_cloud(q, np.zeros((len(q), 3)), 1.1, tips=True)


VIEW = PlantView("quadrotor_attitude", QuadrotorScene, chart_specs, FRAME_SIGNALS)
