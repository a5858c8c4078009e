"""The view contract of a plant kind. A :class:`SceneView` (one per Viser server): ``build``
adds the nodes to the server's scene, ``update`` moves them to the simulation's current
signals (member 0); ``update_ghost`` draws a comparison run as a translucent ghost and
``update_cloud`` a Monte Carlo ensemble as one faint batched object. A :class:`PlantView`
ties a plant kind to its scene, its default charts and the signals its frames carry."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

RED = (220, 40, 40)
GREY = (150, 150, 150)
BODY = (90, 140, 220)
GOLD = (230, 180, 40)
GHOST = (255, 140, 30)  # the comparison run
CLOUD = (120, 120, 120)  # Monte Carlo members
GHOST_OPACITY = 0.35

#: (chart title, signal, extractor: the batched signal (B, ...) -> series values (B, n))
ChartSpec = tuple[str, str, Callable[[np.ndarray], np.ndarray]]


def faulty_channels(sim, t: float) -> set[int]:
    """Channels (flattened index) affected by an active fault now."""
    out: set[int] = set()
    for k in sim.faults.active(t):
        out |= set(np.flatnonzero(sim.faults.mask[k].ravel()).tolist())
    return out


def box_mesh(dims=(1.0, 1.0, 1.0)):
    """Vertices and faces of a box centred at the origin."""
    x, y, z = (d / 2 for d in dims)
    v = np.array([[-x, -y, -z], [x, -y, -z], [x, y, -z], [-x, y, -z], [-x, -y, z], [x, -y, z], [x, y, z], [-x, y, z]])
    f = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4], [2, 3, 7], [2, 7, 6],
                  [1, 2, 6], [1, 6, 5], [0, 4, 7], [0, 7, 3]])
    return v.astype(np.float32), f.astype(np.uint32)


def align_z(axis: np.ndarray) -> np.ndarray:
    """Quaternion rotating +z onto ``axis`` (for cylinders along an axis)."""
    from sim_core.math import quat_from_rotvec

    a = np.asarray(axis, float) / np.linalg.norm(axis)
    z = np.array([0.0, 0.0, 1.0])
    c = np.cross(z, a)
    s = np.linalg.norm(c)
    if s < 1e-9:
        return np.array([1.0, 0, 0, 0]) if a[2] > 0 else np.array([0.0, 1, 0, 0])
    return quat_from_rotvec(c / s * np.arctan2(s, float(z @ a)))


def body_axes(q: np.ndarray, length: float) -> np.ndarray:
    """World positions of the tips of the body axes x, y, z of attitudes ``q`` (..., 4): (..., 3, 3)."""
    from sim_core.math import quat_rotate

    q = np.asarray(q, dtype=np.float64)
    return quat_rotate(q[..., None, :], np.eye(3) * float(length))


def unit_wxyz(q: np.ndarray) -> np.ndarray:
    """Finite unit quaternions for drawing (a diverged member's NaN becomes the identity)."""
    q = np.asarray(q, dtype=np.float32).reshape(-1, 4)
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    ok = np.isfinite(n) & (n > 1e-6)
    return np.where(ok, q / np.where(ok, n, 1.0), np.array([1.0, 0, 0, 0], np.float32))


def finite_points(p: np.ndarray) -> np.ndarray:
    p = np.asarray(p, dtype=np.float32).reshape(-1, 3)
    return np.where(np.isfinite(p), np.clip(p, -1e4, 1e4), 0.0).astype(np.float32)


class SceneView:
    #: the scene node of the comparison ghost (made by :meth:`build_ghost`)
    GHOST_NODE = "/ghost"
    CLOUD_NODE = "/cloud"

    def __init__(self, server, sim):
        self.server = server
        self.sim = sim
        #: set while no browser watches this server (updates skipped); the next view redraws
        self.stale = False
        self.ghost = None
        self.ghost_label = None
        self.cloud_members = 0
        self.cloud_nodes: list = []

    def camera(self, position, look_at=(0.0, 0.0, 0.0)) -> None:
        """Where a newly connected browser's camera starts."""
        cam = self.server.initial_camera
        cam.position = tuple(float(x) for x in position)
        cam.look_at = tuple(float(x) for x in look_at)

    def build(self) -> None:
        raise NotImplementedError

    def update(self, sig: dict, dt_sim: float) -> None:
        raise NotImplementedError

    # ------------------------------------------------------------ comparison ghost

    def build_ghost(self) -> None:
        """Add the ghost's nodes under :attr:`GHOST_NODE` (hidden) and set ``self.ghost``."""
        raise NotImplementedError

    def show_ghost(self, label: str | None) -> None:
        """Show the ghost labelled ``label`` (the compare run's controller), or hide it (None)."""
        if self.ghost is None:
            self.build_ghost()
        self.ghost.visible = label is not None
        if self.ghost_label is not None and label is not None:
            self.ghost_label.text = f"compare: {label}"

    def update_ghost(self, sig: dict) -> None:
        raise NotImplementedError

    # ------------------------------------------------------------ Monte Carlo cloud

    def show_cloud(self, members: int) -> None:
        """Draw ``members`` ensemble members (0 removes the cloud)."""
        for node in self.cloud_nodes:
            node.remove()
        self.cloud_nodes = []
        self.cloud_members = members

    def update_cloud(self, sig: dict) -> None:
        raise NotImplementedError

    def _attitude_cloud(self, q: np.ndarray, positions: np.ndarray, length: float, tips: bool) -> None:
        """Thin batched axes of every member's attitude at ``positions`` and (``tips``) a point
        cloud of the tips of their body axes: the spread of the ensemble around the nominal."""
        wxyz = unit_wxyz(q)
        pos = finite_points(positions)
        sc = self.server.scene
        if not self.cloud_nodes:
            self.cloud_nodes.append(sc.add_batched_axes(f"{self.CLOUD_NODE}/axes", batched_wxyzs=wxyz, batched_positions=pos,
                                                        axes_length=length, axes_radius=0.005 * length))
            if tips:
                n = len(wxyz)
                cols = np.repeat(np.array([[250, 160, 160], [160, 230, 160], [160, 170, 250]], np.uint8)[None], n, 0)
                self.cloud_nodes.append(sc.add_point_cloud(f"{self.CLOUD_NODE}/tips", points=np.zeros((3 * n, 3), np.float32),
                                                           colors=cols.reshape(-1, 3), point_size=0.015 * length,
                                                           point_shape="circle"))
        axes = self.cloud_nodes[0]
        axes.batched_wxyzs = wxyz
        axes.batched_positions = pos
        if tips and len(self.cloud_nodes) > 1:
            t = body_axes(wxyz.astype(float), 1.05 * length) + pos[:, None, :]
            self.cloud_nodes[1].points = finite_points(t)


@dataclass(frozen=True)
class PlantView:
    """Everything the live lab shows of one plant kind."""

    kind: str
    scene: type[SceneView]
    charts: Callable[[object], list[ChartSpec]]
    frame_signals: tuple[str, ...]
