"""The compiled closed loop of a rigid spacecraft under actuator faults and disturbances,
with laws that carry states (the Hu et al. 2011 compositions, seed-004, and the single
spacecraft of Mehrabian & Khorasani 2015, seed-003): a segment of steps, for every member, in
machine code.

Per member, RK4 stage and step it does what :meth:`Simulation._deriv` does, with the same
kernels::

    u     = law(q, ω, q_r, ω_r, law states; gains)   held over control_period (sampled mode) or per stage
    c     = sat(A u)                                 allocation and saturation
    τ_f   = F(c, t_k)                                the faults active at the step's start (faults_into)
    ẋ     = [q̇, ω̇](D τ_f + d(t)),  the active law's state rates   (seed-000 eqs. 7-8 without wheels)
    x⁺    = RK4(x, h), q⁺ ← q⁺/|q⁺|, divergence check (the member freezes, as in Python)

and writes the state, the stage-1 command, the delivered channels and the disturbance at
every recording step; :func:`sim_core.loops.segment_runs.recorded_aux` rebuilds the other
stage-1 signals from them with the components' batched functions. It samples the metrics
itself (:func:`metric_row`: attitude error angle and vector, body torque D τ_f, command, ω,
the channels delivered and before the faults, at each metric step's stage 1), so a run keeps
only what it is asked to. The plant-independent parts of the step are
:mod:`sim_core.loops.rk4_steps`.

Covered: rigid spacecraft without wheels; the active law one of :data:`LAWS` (with its
states: the PID's integral, the AISMC's z, α̂, β, the bounded law's filter (34), the Tayebi
stand-in's auxiliary quaternion; an inactive law's states stay where they are, as in Python); allocation, saturation and distribution; any faults (enabled or not,
with onsets and ends); a disturbance of terms with a kernel (on or off); RK4. Not covered
(the Python loop runs it, through the same kernels, and :func:`not_covered` says why): an
observer, a sensor model, an actuator lag, another integrator. The rigid spacecraft without
faults, disturbance or law states runs :mod:`sim_core.loops.rigid_spacecraft` first, whose
loop is smaller and faster; this one is tried after it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from sim_core.actuators.chain import channels_into, to_plant_into
from sim_core.actuators.faults import faults_into
from sim_core.controllers.adaptive_integral_sliding_mode import aismc_command_into, aismc_rates_into
from sim_core.controllers.bounded_attitude import bounded_attitude_into
from sim_core.controllers.mrp_feedback import mrp_feedback_into
from sim_core.controllers.quaternion_pd import quaternion_pd_into
from sim_core.controllers.quaternion_pid import quaternion_pid_into
from sim_core.controllers.tayebi_standin import abdessameud_tayebi_into
from sim_core.disturbances.time_functions import disturbance_into
from sim_core.math.compiled import entry, kernel
from sim_core.plants.rigid_spacecraft import rigid_body_derivative_into
from sim_core.loops import Segment
from sim_core.loops.loop_metrics import attitude_row_into, in_loop, reduce_row, stream_inputs
from sim_core.loops.rk4_steps import faults_on_into, record_into, stage_state_into, step_end
from sim_core.loops.segment_runs import composition_reason, run_kernel, segment_of
from sim_core.streaming_metrics import N_ACC, N_PAR, MetricStream, metric_sample

if TYPE_CHECKING:
    from sim_core.simulation import Simulation

#: the plant kind this loop integrates (without wheels)
PLANT = "rigid_spacecraft"
#: laws with a kernel: kind -> (code, gains in kernel order, state blocks in kernel order)
LAWS: dict[str, tuple[int, tuple[str, ...], tuple[str, ...]]] = {
    "quaternion_pd": (0, ("kp", "kd"), ()),
    "mrp_feedback": (1, ("K", "P"), ()),
    "quaternion_pid": (2, ("kp", "ki", "kd"), ("z",)),
    "adaptive_integral_sliding_mode": (3, ("KP", "KI", "K", "lam", "eps", "gamma", "eta"), ("z", "alpha_hat", "beta")),
    "bounded_attitude": (4, ("alpha", "beta", "slope", "gamma"), ("z",)),
    "tayebi_standin": (5, ("kp", "kd", "Gamma"), ("Q_p",)),
}
PD, MRP, PID, AISMC, BOUNDED, TAYEBI = 0, 1, 2, 3, 4, 5
#: member-steps below which a segment runs in the calling thread only
_SPLIT_WORK = 4096


def not_covered(sim: "Simulation") -> str | None:
    """Why ``sim`` in its current switch state cannot run compiled (None: it can)."""
    plant = sim.plant
    if plant.kind != PLANT or plant.wheels:
        return f"plant {plant.kind}" + (" with wheels" if getattr(plant, "wheels", False) else "")
    why = composition_reason(sim, LAWS)
    if why is not None:
        return why
    if len(sim.chain.channel_shape) != 1:
        return "channels on more than one axis"
    if sim.disturbance.size != 3:
        return "a disturbance that is not a body torque"
    return None


def _gains(law, B: int) -> np.ndarray:
    """The active law's gains ``(B, G)`` in kernel order (vector gains flattened), then 1.0
    for a law with rate feedback (bounded_attitude's (29)) or 0.0."""
    names = LAWS[law.kind][1]
    flag = np.full((B, 1), float(bool(getattr(law, "rate_feedback", False))))
    return np.ascontiguousarray(np.concatenate([np.reshape(law.gains[g], (B, -1)) for g in names] + [flag], axis=1))


def _state_at(sim: "Simulation") -> np.ndarray:
    """Where the active law's state blocks start in the state vector (-1: absent, e.g. the
    filter of a bounded law with rate feedback)."""
    blocks = LAWS[sim.controllers[sim.active].kind][2]
    at = [sim.layout.slices[p].start for k in blocks if (p := f"controller.{sim.active}.{k}") in sim.layout.slices]
    return np.array(at + [-1] * (3 - len(at)), dtype=np.int64)


def metric_row(sim: "Simulation") -> dict[str, tuple[int, int]]:
    """The signals the loop computes itself for in-loop metrics: where each sits in its
    signal row (:func:`_signal_row`), offset and length. The row ends with the state, so the
    active law's states (``controller_<block>``, e.g. the AISMC's α̂) are in it too."""
    n_ch = sim.chain.channel_shape[-1]
    row = {"attitude_error_angle": (0, 1), "attitude_error_vector": (1, 3), "torque": (4, 3), "command": (7, 3),
           "omega": (10, 3), "actuator_output": (13, n_ch), "actuator_before_faults": (13 + n_ch, n_ch)}
    prefix = f"controller.{sim.active}."
    for path, sl in sim.layout.slices.items():
        if path.startswith(prefix):
            row[f"controller_{path[len(prefix):]}"] = (13 + 2 * n_ch + sl.start, sl.stop - sl.start)
    return row


def metrics_in_loop(sim: "Simulation", stream: MetricStream) -> bool:
    """Whether every metric of ``stream`` is one this loop samples itself."""
    return in_loop(stream, metric_row(sim))


def advance(sim: "Simulation", n: int, record: bool) -> Segment:
    """Run ``n`` steps of ``sim`` compiled; with ``record``, return the recording steps'
    indices and their stage-1 signals."""
    return _advance(sim, n, sim.record_every if record else 0, None)


def advance_with_metrics(sim: "Simulation", n: int, keep_every: int, stream: MetricStream) -> Segment:
    """Run ``n`` steps, sampling ``stream``'s metrics every ``record_every``-th step inside the
    loop and keeping every ``keep_every``-th step's stage-1 signals."""
    return _advance(sim, n, keep_every, stream)


def _advance(sim: "Simulation", n: int, rec_every: int, stream: MetricStream | None) -> Segment:
    B = sim.B
    law = sim.controllers[sim.active]
    chain = sim.chain
    n_ch = chain.channel_shape[-1]
    A = chain.A if chain.A is not None else np.zeros((0, 0))
    D = chain.D if chain.D is not None else np.zeros((0, 0))
    lim = np.broadcast_to(chain.limit, (n_ch,)).astype(float) if chain.limit is not None else np.zeros(0)
    f_kind, f_on, f_onset, f_end, f_mask, f_value = chain.faults.kernel_arrays(B)
    d_kind, d_par, d_time = sim.disturbance.kernel_terms()
    n_D = float(law._dnorm()) if law.kind == "adaptive_integral_sliding_mode" else 1.0
    inputs = (_gains(law, B), sim.ref["q"], sim.ref["omega"], sim.plant.J, sim.plant.J_inv, f_value, d_par)
    shared = (sim.k, sim.ctrl_every or 0, LAWS[law.kind][0], _state_at(sim), n_D, A, lim, D, n_ch, f_kind, f_on,
              f_onset, f_end, f_mask, d_kind, d_time, sim.h, float(sim.limit), rec_every)
    acc, codes = stream_inputs(stream, B, metric_row(sim), sim.record_every)
    acc0 = acc.copy()

    def run(m: int) -> dict:
        acc[...] = acc0  # a rerun (every member froze early) samples the same steps again
        return run_kernel(sim, m, _segment, inputs, shared, (3,), n_ch, 3, _SPLIT_WORK, ((acc,), codes))

    return segment_of(sim, n, rec_every > 0, run, rec_every)


def _segment(x, gains, q_ref, w_ref, J, J_inv, f_value, d_par, frozen, u_held, rec_x, rec_u, rec_c, rec_d, div_step,
             div_col, acc, n, k0, ctrl_every, law, c_at, n_D, A, lim, D, n_ch, f_kind, f_on, f_onset, f_end, f_mask,
             d_kind, d_time, h, limit, rec_every, metrics) -> None:
    """Call :func:`fault_tolerant_spacecraft_segment` with its one signature: C-contiguous
    float64 arrays (the outputs and the metrics' accumulators ``acc`` are written in place
    and made so by the caller), boolean ``frozen``, int64 index arrays, Python ints and
    floats (see :func:`sim_core.loops.rigid_spacecraft._segment` for why one signature)."""
    m_every, kinds, pars, m_off, m_len, m_mode, m_comp = metrics
    f = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
    i64 = lambda a: np.ascontiguousarray(a, dtype=np.int64)  # noqa: E731
    fault_tolerant_spacecraft_segment(
        x, int(n), int(k0), int(ctrl_every), int(law), i64(c_at), float(n_D), f(gains), f(q_ref), f(w_ref), f(A),
        f(lim), f(D), int(n_ch), f(J), f(J_inv), f(f_kind), f(f_on), f(f_onset), f(f_end), f(f_mask), f(f_value),
        i64(d_kind), f(d_par), f(d_time), float(h), float(limit), frozen, u_held, int(rec_every), rec_x, rec_u, rec_c,
        rec_d, div_step, div_col, int(m_every), i64(kinds), f(pars), i64(m_off), i64(m_len), i64(m_mode), i64(m_comp),
        acc)


def warm() -> None:
    """Compile (or load) the segment kernel by calling it once on one member at rest."""
    x = np.zeros((1, 14))
    x[0, 0] = 1.0
    e3 = np.eye(3)[None]
    _segment(x, np.ones((1, 10)), x[:, :4], np.zeros((1, 3)), e3, e3, np.zeros((1, 1, 3)), np.zeros((1, 1, 3, 3)),
             np.zeros(1, dtype=bool), np.zeros((1, 3)), np.empty((1, 1, 14)), np.empty((1, 1, 3)), np.empty((1, 1, 3)), np.empty((1, 1, 3)),
             np.full(1, -1, dtype=np.int64), np.zeros(1, dtype=np.int64), np.zeros((1, 1, N_ACC)), 1, 0, 0, AISMC,
             np.array([7, 10, 12]), 1.0, np.eye(3), np.ones(3), np.eye(3), 3, np.zeros(1), np.zeros(1), np.zeros(1),
             np.ones(1), np.ones((1, 3)), np.zeros(1, dtype=np.int64), np.zeros((1, 2)), 0.01,
             1e6, 1, (1, np.zeros(1, dtype=np.int64), np.zeros((1, N_PAR)), *(np.zeros(1, dtype=np.int64),) * 4))


@kernel
def _signal_row(xs, qr, u, ch, dem, n_ch, D, tq, qe, row):
    """The signals the metrics may sample, at the step's start (stage 1, state ``xs``), into
    ``row`` (laid out as :func:`metric_row`): the head of
    :func:`~sim_core.loops.loop_metrics.attitude_row_into` with the body torque ``D τ_f`` the
    plant takes from the actuators (``control_signals``' torque, without the disturbance) and
    the delivered channels, then the channels before the faults and the state."""
    to_plant_into(ch, D, tq)
    attitude_row_into(xs[0:4], xs[4:7], qr, u, ch, n_ch, tq, qe, row)
    for i in range(n_ch):
        row[13 + n_ch + i] = dem[i]
    for i in range(xs.shape[0]):
        row[13 + 2 * n_ch + i] = xs[i]


@kernel
def _command(law, q, w, qr, wr, z, alpha, g, n_D, J, out, S, qe):
    """One member's command into ``out`` (``z``, ``alpha``: the law's state blocks) for the
    laws whose rates :func:`_derivative` computes apart (the others: :func:`_law_with_rates`)."""
    if law == PD:
        quaternion_pd_into(q, w, qr, wr, g[0], g[1], out, qe)
    elif law == MRP:
        mrp_feedback_into(q, w, qr, wr, g[0], g[1], out, qe)
    elif law == PID:
        quaternion_pid_into(q, w, qr, wr, z, g[0], g[1], g[2], out, S, qe)
    else:
        aismc_command_into(q, w, qr, wr, z, alpha, g[0], g[1], g[2], g[3], g[4], n_D, out, S, qe)


@kernel
def _law_with_rates(law, xs, dx, c_at, q, w, qr, wr, g, J, out, T):
    """The bounded law or the Tayebi stand-in: its command into ``out`` and its state's rate
    into ``dx`` in one call (``T``: scratch)."""
    q4a, q4b, q4c, v3, A0, b1, z3 = T
    if law == BOUNDED:
        rate_fb = g[4] != 0.0  # (29): no filter state
        z = xs[c_at[0]:c_at[0] + 3] if not rate_fb else z3
        dz = dx[c_at[0]:c_at[0] + 3] if not rate_fb else z3
        bounded_attitude_into(q, w, qr, wr, z, J, g[0], g[1], g[2], g[3], rate_fb, out, dz, q4a, v3)
    else:  # the formation kernel on a formation of one, as TayebiStandin
        abdessameud_tayebi_into(q.reshape((1, 4)), qr, xs[c_at[0]:c_at[0] + 4].reshape((1, 4)), A0, b1, g[0], 0.0,
                                g[1], g[2], out.reshape((1, 3)), dx[c_at[0]:c_at[0] + 4].reshape((1, 4)), q4a, q4b,
                                q4c, v3)


@kernel
def _derivative(xs, dx, u, t, cmd, cfg, P, W):
    """ẋ of one member at state ``xs`` into ``dx`` under command ``u`` (computed into ``u``
    first when ``cmd``), the delivered channels into ``W[0]`` and the disturbance into
    ``W[3]``. Mirrors :meth:`Simulation._deriv`; the arguments come grouped in tuples (an
    inlined call with more than 30 arguments does not compile)."""
    law, c_at, n_D, n_ch = cfg
    g, qr, wr, J, Ji, A, lim, D, on, f_kind, f_mask, f_val, d_kind, d_par, d_time = P
    ch, dem, tau, d, v3, S, qe, zero3, no_state, u_scr, T = W
    q, w = xs[0:4], xs[4:7]
    z = xs[c_at[0]:c_at[0] + 3] if c_at[0] >= 0 else no_state
    alpha = xs[c_at[1]:c_at[1] + 2] if c_at[1] >= 0 else no_state
    for i in range(dx.shape[0]):
        dx[i] = 0.0  # states of an inactive law stay where they are
    if law >= BOUNDED:  # command (when asked for) and state rates in one call
        _law_with_rates(law, xs, dx, c_at, q, w, qr, wr, g, J, u if cmd else u_scr, T)
    elif cmd:
        _command(law, q, w, qr, wr, z, alpha, g, n_D, J, u, S, qe)
    channels_into(u, A, lim, dem[0:n_ch])
    faults_into(dem[0:n_ch], f_kind, on, f_mask, f_val, ch[0:n_ch])
    disturbance_into(d_kind, d_par, d_time, t, d, v3)
    to_plant_into(ch[0:n_ch], D, tau)
    for i in range(3):  # the body torque d + D τ_f (RigidSpacecraft.derivative)
        tau[i] = d[i] + tau[i]
    rigid_body_derivative_into(q, w, tau, zero3, J, Ji, dx[0:4], dx[4:7])
    if law == PID:
        quaternion_pid_into(q, w, qr, wr, z, g[0], g[1], g[2], v3, dx[c_at[0]:c_at[0] + 3], qe)
    elif law == AISMC:
        beta = xs[c_at[2]:c_at[2] + 2]
        aismc_rates_into(q, w, qr, wr, z, alpha, beta, g[0], g[1], g[3], g[5:7], g[7:9], n_D,
                         dx[c_at[0]:c_at[0] + 3], dx[c_at[1]:c_at[1] + 2], dx[c_at[2]:c_at[2] + 2], S, qe)


@entry
def fault_tolerant_spacecraft_segment(x, n, k0, ctrl_every, law, c_at, n_D, gains, q_ref, w_ref, A, lim, D, n_ch, J,
                                      J_inv, f_kind, f_on, f_onset, f_end, f_mask, f_value, d_kind, d_par, d_time, h,
                                      limit, frozen, u_held, rec_every, rec_x, rec_u, rec_c, rec_d, div_step,
                                      div_col, m_every, kinds, pars, m_off, m_len, m_mode, m_comp, acc):
    """``n`` RK4 steps from step ``k0`` for every member of ``x`` (B, n_x), in place; every
    ``m_every``-th step (0: never) each metric of ``kinds`` takes its stage-1 sample into
    ``acc`` (:func:`sim_core.streaming_metrics.metric_sample`). Views are taken outside the
    step loop: a slice in the loop costs more than the step's math."""
    B, NX = x.shape[0], x.shape[1]
    xs = np.empty(NX)
    xn = np.empty(NX)
    ks = np.empty((4, NX))
    u = np.empty(3)
    on = np.zeros(max(f_kind.shape[0], 1))
    T = (np.empty(4), np.empty(4), np.empty(4), np.empty(3), np.zeros((1, 1)), np.ones(1), np.zeros(3))
    W = (np.empty(max(n_ch, 1)), np.empty(max(n_ch, 1)), np.empty(3), np.empty(3), np.empty(3), np.empty(3),
         np.empty(4), np.zeros(3), np.zeros(3), np.empty(3), T)
    ch, dem, d = W[0], W[1], W[3]
    M_m = kinds.shape[0]
    row = np.empty(13 + 2 * max(n_ch, 1) + NX)
    qe, tq = np.empty(4), np.empty(3)
    q_at = np.zeros(1, dtype=np.int64)
    cfg = (law, c_at, n_D, n_ch)
    sampled = ctrl_every > 0
    for b in range(B):
        xb = x[b]
        P = (gains[b], q_ref[b], w_ref[b], J[b], J_inv[b], A, lim, D, on, f_kind, f_mask, f_value[b], d_kind,
             d_par[b], d_time)
        us = u_held[b] if sampled else u
        r = 0
        for j in range(n):
            k = k0 + j
            t = k * h
            faults_on_into(on, f_on, f_onset, f_end, t)
            for s in range(4):
                ts = t + stage_state_into(xs, xb, ks, s, h)
                _derivative(xs, ks[s], us, ts, not sampled or (s == 0 and k % ctrl_every == 0), cfg, P, W)
                if s == 0:
                    if m_every > 0 and k % m_every == 0:
                        _signal_row(xs, q_ref[b], us, ch[0:n_ch], dem[0:n_ch], n_ch, D, tq, qe, row)
                        for mm in range(M_m):
                            y = reduce_row(row, m_off[mm], m_len[mm], m_mode[mm], m_comp[mm])
                            metric_sample(kinds[mm], pars, acc[b], mm, y, t)
                    if rec_every > 0 and k % rec_every == 0:
                        record_into(rec_x[b, r], rec_u[b, r], rec_c[b, r], rec_d[b, r], xb, us, ch, d)
                        r += 1
                    if frozen[b]:
                        break
            if frozen[b]:
                continue
            bad = step_end(xb, xn, ks, h, q_at, limit)
            if bad >= 0:
                frozen[b] = True
                div_step[b] = k
                div_col[b] = bad
