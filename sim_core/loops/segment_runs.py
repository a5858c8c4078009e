"""How a loop of the plants with faults and law states runs its segment kernel: the arrays the
kernel writes, the member ranges on every core, the rerun when every member froze early, and
the :class:`~sim_core.loops.Segment` made of the outputs. Shared by
:mod:`~sim_core.loops.fault_tolerant_spacecraft`, :mod:`~sim_core.loops.spacecraft_formation`
and :mod:`~sim_core.loops.relative_pose`, whose ``_segment`` wrappers take
``(x, *inputs, frozen, u_held, rec_x, rec_u, rec_c, rec_d, div_step, div_col, n, *shared)``
with the recording period last in ``shared``."""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import numpy as np

from sim_core.loops import Segment
from sim_core.loops.member_split import run_split

if TYPE_CHECKING:
    from sim_core.simulation import Simulation


def composition_reason(sim: "Simulation", laws) -> str | None:
    """Why ``sim``'s composition is outside what these loops compile, whatever the plant
    (None: nothing here stops it): another integrator, an active law not in ``laws``, an
    observer, a sensor model, an actuator lag, a disturbance term without a kernel."""
    if sim.method != "rk4":
        return f"integrator {sim.method}"
    law = sim.controllers[sim.active]
    if law.kind not in laws:
        return f"controller {law.kind}"
    if sim.observer is not None:
        return "an observer"
    if sim.att_noise is not None or sim.gyro is not None:
        return "a sensor model"
    if sim.chain.T > 0:
        return "an actuator lag"
    if sim.disturbance.kernel_terms() is None:
        return "a disturbance term without a kernel"
    return None


def run_kernel(sim: "Simulation", n: int, segment: Callable, inputs: tuple, shared: tuple, u_shape: tuple[int, ...],
               n_ch: int, n_d: int, split_work: int, metrics: tuple | None = None) -> dict:
    """``n`` steps of ``segment`` from ``sim``'s current state into new arrays (``sim`` is left
    as it was): the state, held command, frozen flags, divergences and the recordings (state,
    command ``u_shape``, ``n_ch`` delivered channels, ``n_d`` disturbance values a step).
    A loop that samples the metrics itself passes ``metrics``: a tuple of the accumulator
    arrays (members first, e.g. (B, M, N_ACC)) that it updates in place, cut with the
    members, then the codes the kernel reads (:func:`sim_core.loops.loop_metrics.stream_inputs`
    and the like); ``segment`` takes them after ``div_col`` and after the recording period."""
    B = sim.B
    rec_every = shared[-1]
    R = sum(1 for k in range(sim.k, sim.k + n) if k % rec_every == 0) if rec_every else 0
    held = sim._held["u_cmd"]
    out = {"x": np.array(sim.x, order="C"),  # a new array, as a Python step makes: callers may hold views of the old
           "u_held": np.zeros((B,) + u_shape) if held is None else np.array(held, dtype=float, order="C"),
           "frozen": sim.frozen.copy(), "div_step": np.full(B, -1, dtype=np.int64),
           "div_col": np.zeros(B, dtype=np.int64), "rec_x": np.empty((B, R, sim.x.shape[1])),
           "rec_u": np.empty((B, R, int(np.prod(u_shape)))), "rec_c": np.empty((B, R, n_ch)),
           "rec_d": np.empty((B, R, n_d))}
    per_member = (out["x"], *inputs, out["frozen"], out["u_held"], out["rec_x"], out["rec_u"], out["rec_c"],
                  out["rec_d"], out["div_step"], out["div_col"])
    if metrics is None:
        run_split(segment, B, B * n >= split_work, per_member, (n, *shared))
    else:
        run_split(segment, B, B * n >= split_work, per_member + tuple(metrics[0]), (n, *shared, metrics[1]))
    out["rec_u"] = out["rec_u"].reshape((B, R) + u_shape)  # the kernel writes commands flat
    return out


def segment_of(sim: "Simulation", n: int, record: bool, run: Callable[[int], dict], rec_every: int | None = None
               ) -> Segment:
    """The :class:`Segment` of ``run(n)`` (see :func:`run_kernel`); with ``record``, its
    recording steps (every ``rec_every``-th, by default the metrics' rate) and their stage-1
    signals (:func:`recorded_aux`)."""
    out = run(n)
    if out["frozen"].all() and out["div_step"].max() + 1 < sim.k + n:
        # the last running member diverged before the segment's end: the run loop stops
        # stepping there, so the segment ends there too; a rerun of that many steps is exact
        n = int(out["div_step"].max()) + 1 - sim.k
        out = run(n)
    div_step, div_col = out["div_step"], out["div_col"]
    # as Python: a member diverges at t + h of the step that starts at t = k h
    diverged = [(int(b), int(div_col[b]), float(div_step[b] * sim.h + sim.h)) for b in np.flatnonzero(div_step >= 0)]
    if not record:
        return Segment(n, out["x"], out["frozen"], {"u_cmd": out["u_held"]}, diverged)
    steps = np.arange(sim.k, sim.k + n)
    return Segment(n, out["x"], out["frozen"], {"u_cmd": out["u_held"]}, diverged,
                   steps[steps % (rec_every or sim.record_every) == 0], recorded_aux(sim, out))


def recorded_aux(sim: "Simulation", out: dict) -> dict:
    """The stage-1 signals of the recordings in ``out`` (:func:`run_kernel`), as
    :meth:`Simulation._deriv` builds them: states, commands, delivered channels (flat, shaped
    back to the chain's channels here) and disturbances on a time axis after the member axis;
    these loops run no observer, sensor model or lag."""
    plant_s, _, _, ctrl_s = sim._split(out["rec_x"])
    truth = sim.plant.truth(plant_s)
    U, C = out["rec_u"], out["rec_c"]
    C = C.reshape(C.shape[:2] + sim.chain.channel_shape)
    return {"truth": truth, "meas": dict(truth), "est": {}, "command": U, "delivered": C,
            "before_faults": sim.chain.channels(U), "u_plant": sim.chain.to_plant(C), "disturbance": out["rec_d"],
            "controller_states": ctrl_s[sim.active]}
