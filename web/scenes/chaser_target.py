"""Chaser-target scene: the target at the origin with its orbit (Hill) frame, the chaser at
its relative pose, and the trail of its relative position."""

from __future__ import annotations

import numpy as np

from sim_core.math import quat_rotate
from web.scenes._base import BODY, GOLD, RED, SceneView, faulty_channels

TRAIL = 400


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
        pos = quat_rotate(q, p)  # follower-frame position → leader (target) frame
        self.chaser.wxyz = tuple(q)
        self.chaser.position = tuple(pos)
        self.hull.color = RED if faulty_channels(self.sim, self.sim.t) else BODY
        self.trail_pts.append(pos.astype(np.float32))
        self.trail_pts = self.trail_pts[-TRAIL:]
        if len(self.trail_pts) > 1:
            pts = np.asarray(self.trail_pts)
            self.trail.points = np.stack([pts[:-1], pts[1:]], 1)
