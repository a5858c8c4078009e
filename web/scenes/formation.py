"""Formation view. Scene: every spacecraft at its slot (one batched mesh, so 50 stay smooth),
the communication graph as edges (grey when a link is cut), the reference-aware members in
gold; a comparison run as a translucent orange ghost formation (one batched mesh), a Monte
Carlo ensemble as thin batched axes of every member's spacecraft at their slots. Charts:
attitude error per spacecraft, torque norm per spacecraft."""

from __future__ import annotations

import numpy as np

from web.scenes._base import BODY, GHOST, GHOST_OPACITY, GOLD, PlantView, SceneView, box_mesh, unit_wxyz

EDGE = (60, 160, 90)
FRAME_SIGNALS = ("q", "omega", "torque", "command", "actuator_before_faults", "actuator_output", "attitude_error_angle")


def chart_specs(sim) -> list:
    return [("attitude error per spacecraft (deg)", "attitude_error_angle", lambda s: np.degrees(s)),
            ("torque ‖u_i‖ (N·m)", "torque", lambda s: np.linalg.norm(s, axis=-1))]


class FormationScene(SceneView):
    def build(self) -> None:
        p = self.sim.plant
        self.slots = p.slots[0].astype(np.float32)
        span = float(np.abs(self.slots).max() or 1.0)
        self.size = max(1.0, span / 6)
        v, f = box_mesh((1.2 * self.size, self.size, 0.8 * self.size))
        self.box = (v, f)
        sc = self.server.scene
        sc.add_grid("/grid", width=3 * span, height=3 * span, position=(0, 0, -span / 2))
        self.camera((1.8 * span, -1.6 * span, 1.4 * span))
        n = p.n_agents
        self.mesh = sc.add_batched_meshes_simple("/formation", v, f, batched_wxyzs=np.tile([1.0, 0, 0, 0], (n, 1)),
                                                 batched_positions=self.slots, batched_colors=self._colors())
        self.axes = sc.add_batched_axes("/formation_axes", batched_wxyzs=np.tile([1.0, 0, 0, 0], (n, 1)),
                                        batched_positions=self.slots, axes_length=self.size, axes_radius=0.04 * self.size)
        self.edges = sc.add_line_segments("/graph", self._edge_points(), colors=self._edge_colors(), thickness=0.05 * self.size)
        sc.add_frame("/reference", axes_length=2 * self.size, axes_radius=0.05 * self.size, wxyz=tuple(self.sim.ref["q"][0]),
                     position=(0, 0, span / 2))
        sc.add_label("/reference/label", "reference", position=(0, 0, 0.5 * self.size))
        for i in range(n):
            sc.add_label(f"/labels/sc{i + 1}", f"SC{i + 1}", position=tuple(self.slots[i] + [0, 0, self.size]))

    def _pairs(self):
        n = self.sim.plant.n_agents
        return [(i, j) for i in range(n) for j in range(i + 1, n)]

    def _edge_points(self):
        pts = [[self.slots[i], self.slots[j]] for i, j in self._pairs()]
        return np.asarray(pts, dtype=np.float32).reshape(-1, 2, 3)

    def _edge_colors(self):
        A = self.sim.plant.adjacency[0]
        cols = [[EDGE if A[i, j] > 0 else (235, 235, 235)] * 2 for i, j in self._pairs()]
        return np.asarray(cols, dtype=np.uint8).reshape(-1, 2, 3)

    def _colors(self):
        b = self.sim.plant.reference_gain[0]
        return np.asarray([GOLD if b[i] > 0 else BODY for i in range(len(b))], dtype=np.uint8)

    def update(self, sig: dict, dt_sim: float) -> None:
        q = sig["q"][0].astype(np.float32)
        self.mesh.batched_wxyzs = q
        self.axes.batched_wxyzs = q
        self.mesh.batched_colors = self._colors()
        self.edges.colors = self._edge_colors()

    def build_ghost(self) -> None:
        sc = self.server.scene
        n = self.sim.plant.n_agents
        v, f = self.box
        g = self.GHOST_NODE
        self.ghost = sc.add_frame(g, show_axes=False, visible=False)
        self.ghost_mesh = sc.add_batched_meshes_simple(
            f"{g}/formation", v * 1.05, f, batched_wxyzs=np.tile([1.0, 0, 0, 0], (n, 1)), batched_positions=self.slots,
            batched_colors=np.tile(np.array(GHOST, np.uint8), (n, 1)), opacity=GHOST_OPACITY)
        self.ghost_label = sc.add_label(f"{g}/label", "compare", position=(0, 0, -float(np.abs(self.slots).max() or 1.0) / 2))

    def update_ghost(self, sig: dict) -> None:
        self.ghost_mesh.batched_wxyzs = unit_wxyz(sig["q"][0])

    def update_cloud(self, sig: dict) -> None:
        q = sig["q"]  # (members, agents, 4)
        pos = np.broadcast_to(self.slots[None], q.shape[:-1] + (3,)).reshape(-1, 3)
        self._attitude_cloud(q.reshape(-1, 4), pos, 0.8 * self.size, tips=False)


VIEW = PlantView("formation", FormationScene, chart_specs, FRAME_SIGNALS)
