"""Relative pose (chaser-target) view. Scene: the target at the origin with its orbit (Hill)
frame, the chaser at its relative pose, and the trail of its relative position; a comparison
run as a translucent orange chaser, a Monte Carlo ensemble as a cloud of chaser positions
with thin axes. Charts: attitude error, relative position, force."""

from __future__ import annotations

import numpy as np

from sim_core.math import quat_rotate
from web.scenes._base import (BODY, GHOST, GHOST_OPACITY, GOLD, RED, PlantView, SceneView, faulty_channels,
                              finite_points)

TRAIL = 400
FRAME_SIGNALS = ("q", "omega", "p", "v", "torque", "force", "command", "actuator_before_faults", "actuator_output",
                 "attitude_error_angle")


def chart_specs(sim) -> list:
    return [("attitude error (deg)", "attitude_error_angle", lambda s: np.degrees(s)[:, None]),
            ("relative position p (m)", "p", lambda s: s),
            ("force (N)", "force", lambda s: s)]


def chaser_position(q: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Follower-frame position → leader (target) frame."""
    return quat_rotate(np.asarray(q, np.float64), np.asarray(p, np.float64))


class ChaserTargetScene(SceneView):
    def build(self) -> None:
        sc = self.server.scene
        sc.add_grid("/grid", width=30, height=30, position=(0, 0, -5))
        self.camera((22.0, -18.0, 14.0))
        sc.add_frame("/target", axes_length=3.0, axes_radius=0.06)
        sc.add_box("/target/hull", color=GOLD, dimensions=(2.0, 1.6, 1.6))
        sc.add_label("/target/label", "target (orbit frame: x radial, y along-track, z normal)", position=(0, 0, 1.5))
        self.chaser = sc.add_frame("/chaser", axes_length=1.5, axes_radius=0.04)
        self.hull = sc.add_box("/chaser/hull", color=BODY, dimensions=(1.0, 0.8, 0.8))
        self.trail_pts: list[np.ndarray] = []
        self.trail = sc.add_line_segments("/trail", np.zeros((1, 2, 3), np.float32), colors=(120, 120, 255), thickness=0.05)

    def update(self, sig: dict, dt_sim: float) -> None:
        q, p = sig["q"][0], sig["p"][0]
        pos = chaser_position(q, p)
        self.chaser.wxyz = tuple(q)
        self.chaser.position = tuple(pos)
        self.hull.color = RED if faulty_channels(self.sim, self.sim.t) else BODY
        self.trail_pts.append(pos.astype(np.float32))
        self.trail_pts = self.trail_pts[-TRAIL:]
        if len(self.trail_pts) > 1:
            pts = np.asarray(self.trail_pts)
            self.trail.points = np.stack([pts[:-1], pts[1:]], 1)

    def build_ghost(self) -> None:
        sc = self.server.scene
        g = self.GHOST_NODE
        self.ghost = sc.add_frame(g, axes_length=1.2, axes_radius=0.03, visible=False)
        sc.add_box(f"{g}/hull", color=GHOST, dimensions=(1.0, 0.8, 0.8), opacity=GHOST_OPACITY)
        self.ghost_label = sc.add_label(f"{g}/label", "compare", position=(0, 0, -1.0))

    def update_ghost(self, sig: dict) -> None:
        q, p = sig["q"][0], sig["p"][0]
        self.ghost.wxyz = tuple(q)
        self.ghost.position = tuple(chaser_position(q, p))

    def update_cloud(self, sig: dict) -> None:
        pos = chaser_position(sig["q"], sig["p"])
        self._attitude_cloud(sig["q"], pos, 0.8, tips=False)
        if len(self.cloud_nodes) == 1:  # and the positions as a point cloud
            self.cloud_nodes.append(self.server.scene.add_point_cloud(
                f"{self.CLOUD_NODE}/positions", points=np.zeros((len(pos), 3), np.float32), colors=(140, 140, 200),
                point_size=0.25, point_shape="circle"))
        self.cloud_nodes[1].points = finite_points(pos)


VIEW = PlantView("relative_pose", ChaserTargetScene, chart_specs, FRAME_SIGNALS)
