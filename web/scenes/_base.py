"""The scene contract: ``build`` adds the nodes to one Viser server's scene, ``update`` moves
them to the simulation's current signals (member 0). One SceneView per Viser server."""

from __future__ import annotations

import numpy as np

RED = (220, 40, 40)
GREY = (150, 150, 150)
BODY = (90, 140, 220)
GOLD = (230, 180, 40)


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


class SceneView:
    def __init__(self, server, sim):
        self.server = server
        self.sim = sim
        #: set while no browser watches this server (updates skipped); the next view redraws
        self.stale = False

    def camera(self, position, look_at=(0.0, 0.0, 0.0)) -> None:
        """Where a newly connected browser's camera starts."""
        cam = self.server.initial_camera
        cam.position = tuple(float(x) for x in position)
        cam.look_at = tuple(float(x) for x in look_at)

    def build(self) -> None:
        raise NotImplementedError

    def update(self, sig: dict, dt_sim: float) -> None:
        raise NotImplementedError
