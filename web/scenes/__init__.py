"""3-D scenes, one module per plant kind; :func:`scene_for` picks the one for a simulation."""

from __future__ import annotations

from web.scenes._base import SceneView


def scene_for(sim) -> type[SceneView]:
    kind = sim.plant.kind
    if kind == "rigid_spacecraft":
        from web.scenes.spacecraft import SpacecraftScene as S
    elif kind == "formation":
        from web.scenes.formation import FormationScene as S
    elif kind == "relative_pose":
        from web.scenes.chaser_target import ChaserTargetScene as S
    elif kind == "quadrotor_attitude":
        from web.scenes.quadrotor import QuadrotorScene as S
    else:
        raise ValueError(f"no 3-D scene for plant {kind!r}")
    return S
