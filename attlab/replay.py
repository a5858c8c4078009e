"""A run in 3-D inside a Jupyter cell.

:func:`lab_replay_html` (what :meth:`attlab.api.RunResult.replay` shows) replays one member
in the lab's own scene for its plant kind (``web/scenes``: the spacecraft with its wheels and
reference ghost, the formation, the chaser and target, the quadrotor with its rotors, faulty
actuators in red), exactly as a live session draws it: the member is run again from its
scenario, seed and member index, which reproduces it exactly, and each frame is recorded
with Viser's scene serializer. :func:`replay_html` plays back a recorded Dataset (a run loaded
from NetCDF, say) with a box per body and its axes. Either page is standalone HTML (Viser's
own client, no server left running), embedded in an iframe; at most ``max_frames`` frames."""

from __future__ import annotations

import contextlib
import html
import io
import socket
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

if TYPE_CHECKING:  # pragma: no cover
    from sim_core.simulation import Simulation


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _poses(ds: xr.Dataset, member: int) -> tuple[np.ndarray, np.ndarray]:
    """``(T, N, 4)`` attitudes and ``(T, N, 3)`` positions of the N bodies of one member."""
    if "q" not in ds:
        raise ValueError("replay needs the attitude signal q in the recording (record: [q, ...])")
    q = ds["q"].isel(member=member).values
    q = q[:, None, :] if q.ndim == 2 else q
    n = q.shape[1]
    if "p" in ds:
        p = ds["p"].isel(member=member).values
        p = p[:, None, :] if p.ndim == 2 else p
        scale = max(float(np.abs(p).max()), 1e-9)
        pos = p * (5.0 / scale)  # the largest excursion 5 scene units
    else:
        pos = np.zeros(q.shape[:2] + (3,))
        pos[..., 1] = 2.5 * (np.arange(n) - (n - 1) / 2)  # a row of agents
    return q, pos


def replay_html(ds: xr.Dataset, *, member: int = 0, max_frames: int = 300, speed: float = 1.0,
                dark_mode: bool = False) -> str:
    """The standalone HTML page of the replay (a Viser recording of the scene)."""
    import viser

    q, pos = _poses(ds, member)
    t = ds["time"].values
    idx = np.unique(np.linspace(0, len(t) - 1, min(max_frames, len(t))).round().astype(int))
    with contextlib.redirect_stdout(io.StringIO()):  # the server's banner: it serves nobody
        server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    try:
        server.scene.add_grid("/grid", width=20.0, height=20.0, position=(0.0, 0.0, -2.0))
        bodies = []
        for i in range(q.shape[1]):
            frame = server.scene.add_frame(f"/body{i}", axes_length=1.2, axes_radius=0.04,
                                           wxyz=q[idx[0], i], position=pos[idx[0], i])
            server.scene.add_box(f"/body{i}/hull", color=(180, 180, 200), dimensions=(1.0, 0.8, 0.6))
            bodies.append(frame)
        rec = server.get_scene_serializer()
        for k, j in enumerate(idx):
            for i, frame in enumerate(bodies):
                frame.wxyz = q[j, i]
                frame.position = pos[j, i]
            if k + 1 < len(idx):
                rec.insert_sleep(float(t[idx[k + 1]] - t[j]) / speed)
        return rec.as_html(dark_mode=dark_mode)
    finally:
        with contextlib.redirect_stdout(io.StringIO()):
            server.stop()


def replay_simulation(doc: dict, *, seed: int, member: int = 0, disperse: bool = False) -> "Simulation":
    """Member ``member`` of a run of ``doc`` alone: each member draws from its own seeded
    streams, so this one-member simulation steps through exactly that member's run."""
    from sim_core.simulation import Simulation

    return Simulation.from_document(doc, members=1, seed=seed, member_offset=member, disperse=disperse, source="replay")


def lab_replay_html(doc: dict, *, seed: int, member: int = 0, disperse: bool = False, max_frames: int = 300,
                    speed: float = 1.0, dark_mode: bool = False) -> str:
    """The standalone HTML page of member ``member`` of a run of ``doc`` (``disperse``: a
    Monte Carlo member) replayed in the live lab's scene for its plant kind."""
    import viser

    from web.scenes import scene_for

    sim = replay_simulation(doc, seed=seed, member=member, disperse=disperse)
    per = max(1, -(-sim.n_steps // max(1, max_frames - 1)))  # steps between frames
    with contextlib.redirect_stdout(io.StringIO()):
        server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    try:
        scene = scene_for(sim)(server, sim)
        scene.build()
        scene.update(sim.signals_now(), 0.0)
        rec = server.get_scene_serializer()
        while sim.k < sim.n_steps:
            n = min(per, sim.n_steps - sim.k)
            sim.step(n)
            scene.update(sim.signals_now(), n * sim.h)
            rec.insert_sleep(n * sim.h / speed)
        return rec.as_html(dark_mode=dark_mode)
    finally:
        with contextlib.redirect_stdout(io.StringIO()):
            server.stop()


def _embed(page: str, height: int) -> Any:
    from IPython.display import HTML

    return HTML(f'<div><iframe srcdoc="{html.escape(page, quote=True)}" width="100%" height="{height}" '
                'style="border:1px solid #ddd"></iframe></div>')


def replay(ds: xr.Dataset, *, member: int = 0, max_frames: int = 300, speed: float = 1.0, height: int = 420) -> Any:
    """A recorded Dataset's replay as an ``IPython.display.HTML`` (an iframe holding
    :func:`replay_html`); displayed by Jupyter when it is a cell's value."""
    page = replay_html(ds, member=member, max_frames=max_frames, speed=speed)
    return _embed(page, height)

