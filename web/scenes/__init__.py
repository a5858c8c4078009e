"""What the live lab shows of each plant kind: one view module per kind (its 3-D scene with
the comparison ghost and the Monte Carlo cloud, its default charts, the signals its frames
carry), found through :data:`VIEWS` by :func:`view_for`; :func:`scene_for` picks the scene."""

from __future__ import annotations

import importlib

from web.scenes._base import PlantView, SceneView

#: plant kind → the module (under web.scenes) whose ``VIEW`` shows it
VIEWS = {
    "rigid_spacecraft": "spacecraft",
    "formation": "formation",
    "relative_pose": "chaser_target",
    "quadrotor_attitude": "quadrotor",
}


def view_for(sim_or_kind) -> PlantView:
    kind = sim_or_kind if isinstance(sim_or_kind, str) else sim_or_kind.plant.kind
    if kind not in VIEWS:
        raise ValueError(f"no 3-D scene for plant {kind!r}")
    return importlib.import_module(f"web.scenes.{VIEWS[kind]}").VIEW


def scene_for(sim) -> type[SceneView]:
    return view_for(sim).scene
