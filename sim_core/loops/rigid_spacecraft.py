"""The compiled closed loop of a rigid spacecraft without wheels: a segment of steps, for
every member, in machine code.

:mod:`sim_core.compiled_loop` hands this module the segments of a covered scenario (the
steps up to the next timed event, a block of recordings, or the ``n`` of a live
``step(n)``); :func:`rigid_spacecraft_segment` runs them. Per member and step it does what
the Python loop does, with the same kernels::

    u     = law(q, ω, q_r, ω_r; gains)      held over control_period (sampled mode) or per stage
    c     = sat(A u),  u_p = D c            the actuator chain without faults or lag
    ẋ     = rigid_body_derivative(x, u_p)   (seed-000 eqs. 7-8, no wheels)
    x⁺    = RK4(x, h), q⁺ ← q⁺/|q⁺|, divergence check (the member freezes, as in Python)

and writes the state and the stage-1 command at every recording step. :func:`advance`
returns them as the stage-1 signals of those steps (:func:`recorded_aux`), from which
:meth:`Simulation.signals_now` computes the recorded signals in one batched call over
members × recordings, so recording costs no Python per step.

Covered: rigid spacecraft without wheels; a law in :data:`LAWS` (``mrp_feedback``,
``quaternion_pd``: its ``kernel_gains`` name the gains in kernel order); allocation,
saturation and distribution; no active fault, lag, observer, sensor noise or disturbance;
RK4. Anything else (or a live switch that turns one of these on) runs the Python loop,
which calls the same kernels through their generalized ufuncs; :func:`not_covered` says
why. Members are independent, so the member loop is outermost and the state stays in
registers.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from sim_core.controllers.mrp_feedback import mrp_feedback_into
from sim_core.controllers.quaternion_pd import quaternion_pd_into
from sim_core.math.compiled import entry, kernel
from sim_core.math.functions import clip_scalar
from sim_core.math.quaternion import quat_normalize_into
from sim_core.plants.rigid_spacecraft import rigid_body_derivative_into
from sim_core.loops import Segment
from sim_core.loops.divergence import first_out_of_range
from sim_core.loops.loop_metrics import attitude_row_into, in_loop, reduce_row, stream_inputs
from sim_core.loops.member_split import run_split
from sim_core.loops.rk4_steps import rk4_sum
from sim_core.streaming_metrics import N_ACC, N_PAR, MetricStream, metric_sample

if TYPE_CHECKING:
    from sim_core.simulation import Simulation

#: laws with a kernel, by the index the compiled loop dispatches on
LAWS: dict[str, int] = {"mrp_feedback": 0, "quaternion_pd": 1}
#: the plant kind this loop integrates (the dispatcher asks only this module about it)
PLANT = "rigid_spacecraft"


def not_covered(sim: "Simulation") -> str | None:
    """Why ``sim`` in its current switch state cannot run compiled (None: it can)."""
    law = sim.controllers[sim.active]
    if sim.method != "rk4":
        return f"integrator {sim.method}"
    if sim.plant.kind != "rigid_spacecraft" or sim.plant.wheels:
        return f"plant {sim.plant.kind}" + (" with wheels" if getattr(sim.plant, "wheels", False) else "")
    if law.kind not in LAWS or law.state_shapes():
        return f"controller {law.kind}"
    if any(c.state_shapes() for c in sim.controllers.values()):
        return "a controller with states"
    if sim.observer is not None:
        return "an observer"
    if sim.att_noise is not None or sim.gyro is not None:
        return "a sensor model"
    if any(sim.faults.enabled):
        return "an enabled fault"
    if sim.chain.T > 0:
        return "an actuator lag"
    if sim.disturbance.enabled and sim.disturbance.terms:
        return "a disturbance"
    if sim.x.shape[1] != 7:  # what the checks above leave: q and ω only
        return "state blocks beyond q and ω"
    return None


def metric_row(n_ch: int) -> dict[str, tuple[int, int]]:
    """The signals the loop computes itself for in-loop metrics: where each sits in its
    signal row (:func:`~sim_core.loops.loop_metrics.attitude_row_into`), offset and length."""
    return {"attitude_error_angle": (0, 1), "attitude_error_vector": (1, 3), "torque": (4, 3), "command": (7, 3),
            "omega": (10, 3), "actuator_output": (13, n_ch), "actuator_before_faults": (13, n_ch)}

#: members below which a segment runs in the calling thread only
_SPLIT_MEMBERS = 256


def metrics_in_loop(sim: "Simulation", stream: MetricStream) -> bool:
    """Whether every metric of ``stream`` is one this loop samples itself."""
    return in_loop(stream, metric_row(sim.chain.channel_shape[-1]))


def advance(sim: "Simulation", n: int, record: bool) -> Segment:
    """Run ``n`` steps of ``sim`` compiled; with ``record``, the segment carries the recording
    steps' indices and their stage-1 signals (:func:`recorded_aux`)."""
    return _advance(sim, n, sim.record_every if record else 0, None)


def advance_with_metrics(sim: "Simulation", n: int, keep_every: int, stream: MetricStream) -> Segment:
    """Run ``n`` steps, sampling ``stream``'s metrics every ``record_every``-th step inside the
    loop and keeping every ``keep_every``-th step's stage-1 signals."""
    return _advance(sim, n, keep_every, stream)


def _advance(sim: "Simulation", n: int, rec_every: int, stream: MetricStream | None):
    B = sim.B
    law = sim.controllers[sim.active]
    gains = np.stack([law.gains[g] for g in law.kernel_gains], axis=1)
    chain = sim.chain
    n_ch = chain.channel_shape[-1]
    A = chain.A if chain.A is not None else np.zeros((0, 0))
    D = chain.D if chain.D is not None else np.zeros((0, 0))
    lim = np.broadcast_to(chain.limit, (n_ch,)).astype(float) if chain.limit is not None else np.zeros(0)
    held = sim._held["u_cmd"]
    u_held = np.zeros((B, 3)) if held is None else np.array(held, dtype=float, order="C")
    rec_steps = np.arange(sim.k, sim.k + n)
    if rec_every:
        rec_steps = rec_steps[rec_steps % rec_every == 0]
    R = len(rec_steps) if rec_every else 0
    rec_x = np.empty((B, R, sim.x.shape[1]))
    rec_u = np.empty((B, R, 3))
    div_step = np.full(B, -1, dtype=np.int64)
    div_col = np.zeros(B, dtype=np.int64)
    x = np.array(sim.x, order="C")  # a new array, as a Python step makes: callers may hold views of the old
    frozen = sim.frozen.copy()
    acc, codes = stream_inputs(stream, B, metric_row(n_ch), sim.record_every)
    per_member = (x, gains, sim.ref["q"], sim.ref["omega"], sim.plant.J, sim.plant.J_inv, frozen, u_held,
                  rec_x, rec_u, div_step, div_col, acc)
    shared = (n, sim.k, sim.ctrl_every or 0, LAWS[law.kind], A, lim, D, n_ch, sim.h, float(sim.limit), rec_every,
              *codes)
    run_split(_segment, B, B >= _SPLIT_MEMBERS, per_member, shared)
    diverged = [(int(b), int(div_col[b]), float((div_step[b] + 1) * sim.h)) for b in np.flatnonzero(div_step >= 0)]
    return Segment(n, x, frozen, {"u_cmd": u_held}, diverged,
                   rec_steps if rec_every else None, recorded_aux(sim, rec_x, rec_u) if rec_every else None)


def recorded_aux(sim: "Simulation", X: np.ndarray, U: np.ndarray) -> dict:
    """The stage-1 signals of compiled recordings: states ``X`` (B, R, n_x) and commands
    ``U`` (B, R, 3) on a time axis after the member axis (a covered scenario has no
    observer, sensor model, lag, active fault or disturbance, so the rest follows)."""
    plant_s = sim._split(X)[0]
    truth = sim.plant.truth(plant_s)
    demand = sim.chain.channels(U)
    return {"truth": truth, "meas": dict(truth), "est": {}, "command": U, "delivered": demand,
            "before_faults": demand, "u_plant": sim.chain.to_plant(demand),
            "disturbance": np.zeros(X.shape[:2] + sim.plant.disturbance_shape), "controller_states": {}}


def _segment(x, gains, q_ref, w_ref, J, J_inv, frozen, u_held, rec_x, rec_u, div_step, div_col, acc,
             n, k0, ctrl_every, law, A, lim, D, n_ch, h, limit, rec_every, m_every, kinds, pars, m_off, m_len, m_mode,
             m_comp) -> None:
    """Call :func:`rigid_spacecraft_segment` with its one signature: C-contiguous float64
    arrays (``x``, ``u_held``, the recordings and ``acc`` are written in place and made so by
    the caller), boolean ``frozen``, int64 index arrays, Python ints and floats. One
    signature means the kernel cache holds every version the lab calls, compiled once under
    its lock (:func:`warm`), and no process ever compiles it outside that lock."""
    f = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
    i = lambda a: np.ascontiguousarray(a, dtype=np.int64)  # noqa: E731
    rigid_spacecraft_segment(x, int(n), int(k0), int(ctrl_every), int(law), f(gains), f(q_ref), f(w_ref),
                             f(A), f(lim), f(D), int(n_ch), f(J), f(J_inv), float(h), float(limit), frozen,
                             u_held, int(rec_every), rec_x, rec_u, div_step, div_col, int(m_every), i(kinds),
                             f(pars), i(m_off), i(m_len), i(m_mode), i(m_comp), acc)


def warm() -> None:
    """Compile (or load) the segment kernel by calling it once on one member at rest."""
    x = np.zeros((1, 7))
    x[0, 0] = 1.0
    e3 = np.eye(3)[None]
    z = np.zeros(1, dtype=np.int64)
    _segment(x, np.ones((1, 3)), x[:, :4], np.zeros((1, 3)), e3, e3, np.zeros(1, dtype=bool), np.zeros((1, 3)),
             np.empty((1, 1, 7)), np.empty((1, 1, 3)), np.full(1, -1, dtype=np.int64), z.copy(),
             np.zeros((1, 1, N_ACC)), 1, 0, 0, 0, np.eye(3), np.ones(3), np.eye(3), 3, 0.1, 1e6, 1, 1, z,
             np.zeros((1, N_PAR)), z, z, z, z)


@kernel
def _command(law, q, w, q_ref, w_ref, g, out, work):
    if law == 0:
        mrp_feedback_into(q, w, q_ref, w_ref, g[0], g[1], out, work)
    else:
        quaternion_pd_into(q, w, q_ref, w_ref, g[0], g[1], out, work)


@kernel
def _derivative(q, w, u, A, lim, D, n_ch, J, J_inv, ch, tau, zero3, dq, dw):
    """ẋ of one member under command ``u``: channels ``sat(A u)``, torque ``D c`` (the
    chain's ``channels`` and ``to_plant`` without faults or lag). The products are written
    out rather than calling ``matvec_into``: under a branch, an inlined kernel's array
    arguments keep reference counts numba cannot prune, which made a step 5x slower."""
    for i in range(n_ch):
        if A.shape[0] > 0:
            c = 0.0
            for j in range(3):
                c += A[i, j] * u[j]
        else:
            c = u[i]
        ch[i] = clip_scalar(c, lim[i]) if lim.shape[0] > 0 else c
    for i in range(3):
        if D.shape[0] > 0:
            s = 0.0
            for j in range(n_ch):
                s += D[i, j] * ch[j]
            tau[i] = s
        else:
            tau[i] = ch[i]
    rigid_body_derivative_into(q, w, tau, zero3, J, J_inv, dq, dw)


@entry
def rigid_spacecraft_segment(x, n, k0, ctrl_every, law, gains, q_ref, w_ref, A, lim, D, n_ch, J, J_inv, h,
                             limit, frozen, u_held, rec_every, rec_x, rec_u, div_step, div_col, m_every, kinds,
                             pars, m_off, m_len, m_mode, m_comp, acc):
    """``n`` RK4 steps from step ``k0`` for every member of ``x`` (B, 7), in place; every
    ``m_every``-th step (0: never) each metric of ``kinds`` takes its sample into ``acc``
    (:func:`sim_core.streaming_metrics.metric_sample`). Views are taken outside the step
    loop: a slice in the loop costs more than the step's math."""
    B = x.shape[0]
    NX = 7
    M = kinds.shape[0]
    ch = np.empty(max(n_ch, 1))
    tau = np.empty(3)
    zero3 = np.zeros(3)
    work = np.empty(4)
    qe = np.empty(4)
    row = np.empty(13 + n_ch)
    u = np.empty(3)
    xs = np.empty(NX)
    xn = np.empty(NX)
    ks = np.empty((4, NX))
    k1, k2, k3, k4 = ks[0], ks[1], ks[2], ks[3]
    k1q, k1w, k2q, k2w = k1[0:4], k1[4:7], k2[0:4], k2[4:7]
    k3q, k3w, k4q, k4w = k3[0:4], k3[4:7], k4[0:4], k4[4:7]
    q_s, w_s, q_n = xs[0:4], xs[4:7], xn[0:4]
    sampled = ctrl_every > 0
    half = 0.5 * h
    sixth = h / 6.0
    for b in range(B):
        xb = x[b]
        g = gains[b]
        qr = q_ref[b]
        wr = w_ref[b]
        Jb = J[b]
        Jib = J_inv[b]
        ub = u_held[b]
        accb = acc[b]
        u_stage = ub if sampled else u
        q_b, w_b = xb[0:4], xb[4:7]
        r = 0
        for j in range(n):
            k = k0 + j
            if not sampled or k % ctrl_every == 0:
                _command(law, q_b, w_b, qr, wr, g, ub, work)
            if rec_every > 0 and k % rec_every == 0:
                for i in range(NX):
                    rec_x[b, r, i] = xb[i]
                for i in range(3):
                    rec_u[b, r, i] = ub[i]
                r += 1
            sample = M > 0 and k % m_every == 0
            if frozen[b] and not sample:
                continue
            # RK4 (same stage order and sums as sim_core.integrators.rk4); stage 1 also gives
            # the channels and torque the metrics sample
            _derivative(q_b, w_b, ub, A, lim, D, n_ch, Jb, Jib, ch, tau, zero3, k1q, k1w)
            if sample:
                attitude_row_into(q_b, w_b, qr, ub, ch, n_ch, tau, qe, row)
                for m in range(M):
                    y = reduce_row(row, m_off[m], m_len[m], m_mode[m], m_comp[m])
                    metric_sample(kinds[m], pars, accb, m, y, k * h)
            if frozen[b]:
                continue
            for i in range(NX):
                xs[i] = xb[i] + half * k1[i]
            if not sampled:
                _command(law, q_s, w_s, qr, wr, g, u, work)
            _derivative(q_s, w_s, u_stage, A, lim, D, n_ch, Jb, Jib, ch, tau, zero3, k2q, k2w)
            for i in range(NX):
                xs[i] = xb[i] + half * k2[i]
            if not sampled:
                _command(law, q_s, w_s, qr, wr, g, u, work)
            _derivative(q_s, w_s, u_stage, A, lim, D, n_ch, Jb, Jib, ch, tau, zero3, k3q, k3w)
            for i in range(NX):
                xs[i] = xb[i] + h * k3[i]
            if not sampled:
                _command(law, q_s, w_s, qr, wr, g, u, work)
            _derivative(q_s, w_s, u_stage, A, lim, D, n_ch, Jb, Jib, ch, tau, zero3, k4q, k4w)
            for i in range(NX):
                xn[i] = rk4_sum(xb[i], k1[i], k2[i], k3[i], k4[i], sixth)
            quat_normalize_into(q_n, q_n)
            bad = first_out_of_range(xn, NX, limit)
            if bad >= 0:
                frozen[b] = True
                div_step[b] = k
                div_col[b] = bad
                continue
            for i in range(NX):
                xb[i] = xn[i]
