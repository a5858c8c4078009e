"""The compiled closed loop of a formation of rigid spacecraft on a communication graph (the
Mehrabian & Khorasani 2015 compositions, seed-003): a segment of steps, for every member
(every formation of the batch), in machine code.

Per member, RK4 stage and step it does what :meth:`Simulation._deriv` does, with the same
kernels::

    u     = law(q_1..N, ω_1..N, q*, ω*, A, b, law states; gains)   per stage, or held (sampled mode)
    c     = sat(A_c u_j),  τ_f = F(c, t_k),  u_p,j = D τ_f,j          per agent, faults at the step's start
    ẋ     = [q̇_j, ω̇_j](u_p,j + d(t)) for every agent (seed-003 eqs. 1-2),  the active law's state rates
    x⁺    = RK4(x, h), q_j⁺ ← unit, divergence check (the member freezes, as in Python)

The graph (adjacency ``A`` and reference access ``b``) is read from the plant at the start of
every segment, so a link switched live acts from the next step, as in Python. At every
recording step the loop writes the state, the stage-1 command, the delivered channels and the
disturbance; :func:`sim_core.loops.segment_runs.recorded_aux` rebuilds the other stage-1
signals from them with the components' batched functions. It samples the metrics itself
(:func:`metric_row`: per agent the attitude error, ω, torque, command, synchronization errors
and channels, at each metric step's stage 1; a metric may pick an agent), so a run keeps only
what it is asked to. The plant-independent parts of the step are :mod:`sim_core.loops.rk4_steps`.

Covered: the formation plant; the active law one of :data:`LAWS` (with its states; an
inactive law's states stay where they are, as in Python); allocation, saturation and
distribution per agent; any faults (on or off, per agent or all); a body-torque disturbance
of terms with a kernel, the same on every agent; RK4. Not covered (the Python loop runs it,
through the same kernels, and :func:`not_covered` says why): an observer, a sensor model, an
actuator lag, another integrator.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from sim_core.actuators.chain import channels_into, to_plant_into
from sim_core.actuators.faults import faults_into
from sim_core.controllers.consensus_pd import consensus_pd_into
from sim_core.controllers.distributed_sync import distributed_sync_into
from sim_core.controllers.tayebi_standin import abdessameud_tayebi_into
from sim_core.disturbances.time_functions import disturbance_into
from sim_core.math.compiled import entry, kernel
from sim_core.math.quaternion import quat_angle_of, quat_error_into, quat_multiply_into, quat_rotate_into
from sim_core.plants.rigid_spacecraft import rigid_body_derivative_into
from sim_core.loops import Segment
from sim_core.loops.loop_metrics import in_loop, sample_row, stream_inputs
from sim_core.loops.rk4_steps import faults_on_into, record_into, stage_state_into, step_end
from sim_core.loops.segment_runs import composition_reason, run_kernel, segment_of
from sim_core.streaming_metrics import N_ACC, N_EXC, N_PAR, MetricStream

if TYPE_CHECKING:
    from sim_core.simulation import Simulation

#: the plant kind this loop integrates
PLANT = "formation"
#: laws with a kernel: kind -> (code, gains in kernel order, state blocks in kernel order)
LAWS: dict[str, tuple[int, tuple[str, ...], tuple[str, ...]]] = {
    "consensus_pd": (0, ("kp", "kd", "kw"), ()),
    "distributed_sync": (1, ("alpha", "lam", "beta", "slope", "gamma"), ("z", "z_pair")),
    "abdessameud_tayebi_standin": (2, ("kp", "k", "kd", "Gamma"), ("Q_p",)),
}
CONSENSUS, SYNC, TAYEBI = 0, 1, 2
#: member-steps below which a segment runs in the calling thread only
_SPLIT_WORK = 1024


def not_covered(sim: "Simulation") -> str | None:
    """Why ``sim`` in its current switch state cannot run compiled (None: it can)."""
    why = composition_reason(sim, LAWS)
    if why is not None:
        return why
    if sim.disturbance.size != 3:
        return "a disturbance that is not a body torque"
    return None


def _law(sim: "Simulation") -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """The active law's code, gains ``(B, G)``, option flags and where its state blocks start
    (-1: absent)."""
    law = sim.controllers[sim.active]
    code, names, blocks = LAWS[law.kind]
    gains = np.ascontiguousarray(np.stack([law.gains[g] for g in names], axis=1))
    flags = np.zeros(3, dtype=np.int64)
    if code == SYNC:
        flags[:] = (law.rate_feedback, law.leader_sign == "printed", law.coupling_form == "printed")
    at = [sim.layout.slices[f"controller.{sim.active}.{k}"].start for k in blocks
          if f"controller.{sim.active}.{k}" in sim.layout.slices]
    return code, gains, flags, np.array(at + [-1] * (2 - len(at)), dtype=np.int64)


def metric_row(N: int, n_ch: int) -> dict[str, tuple[int, int]]:
    """The signals the loop computes itself for in-loop metrics, each a block per agent of the
    ``N``: where each sits in its signal row (:func:`_signal_row`), offset and length."""
    return {"attitude_error_angle": (0, N), "attitude_error_vector": (N, 3 * N), "omega": (4 * N, 3 * N),
            "torque": (7 * N, 3 * N), "command": (10 * N, 3 * N), "sync_attitude_error": (13 * N, 3 * N),
            "sync_rate_error": (16 * N, 3 * N), "actuator_output": (19 * N, N * n_ch),
            "actuator_before_faults": (19 * N + N * n_ch, N * n_ch)}


def metrics_in_loop(sim: "Simulation", stream: MetricStream) -> bool:
    """Whether every metric of ``stream`` is one this loop samples itself (an agent's own
    included)."""
    N = sim.plant.n_agents
    return in_loop(stream, metric_row(N, sim.chain.channel_shape[-1]), agents=N)


def advance(sim: "Simulation", n: int, record: bool) -> Segment:
    """Run ``n`` steps of ``sim`` compiled; with ``record``, return the recording steps'
    indices and their stage-1 signals."""
    return _advance(sim, n, sim.record_every if record else 0, None)


def advance_with_metrics(sim: "Simulation", n: int, keep_every: int, stream: MetricStream) -> Segment:
    """Run ``n`` steps, sampling ``stream``'s metrics every ``record_every``-th step inside the
    loop and keeping every ``keep_every``-th step's stage-1 signals."""
    return _advance(sim, n, keep_every, stream)


def _advance(sim: "Simulation", n: int, rec_every: int, stream: MetricStream | None) -> Segment:
    B, plant, chain = sim.B, sim.plant, sim.chain
    n_ch = chain.channel_shape[-1]
    A = chain.A if chain.A is not None else np.zeros((0, 0))
    D = chain.D if chain.D is not None else np.zeros((0, 0))
    lim = np.broadcast_to(chain.limit, (n_ch,)).astype(float) if chain.limit is not None else np.zeros(0)
    f_kind, f_on, f_onset, f_end, f_mask, f_value = chain.faults.kernel_arrays(B)
    d_kind, d_par, d_time = sim.disturbance.kernel_terms()
    code, gains, flags, c_at = _law(sim)
    inputs = (gains, sim.ref["q"], sim.ref["omega"], plant.J, plant.J_inv, plant.adjacency, plant.reference_gain,
              f_value, d_par)
    shared = (sim.k, sim.ctrl_every or 0, code, flags, c_at, A, lim, D, n_ch, f_kind, f_on, f_onset, f_end, f_mask,
              d_kind, d_time, sim.h, float(sim.limit), rec_every)
    N = plant.n_agents
    acc, codes = stream_inputs(stream, B, metric_row(N, n_ch), sim.record_every, N)
    acc0 = acc.copy()

    def run(m: int) -> dict:
        acc[...] = acc0  # a rerun (every member froze early) samples the same steps again
        return run_kernel(sim, m, _segment, inputs, shared, (N, 3), N * n_ch, 3, _SPLIT_WORK // N, ((acc,), codes))

    return segment_of(sim, n, rec_every > 0, run, rec_every)


def _segment(x, gains, q_ref, w_ref, J, J_inv, adj, b_ref, f_value, d_par, frozen, u_held, rec_x, rec_u, rec_c,
             rec_d, div_step, div_col, acc, n, k0, ctrl_every, law, flags, c_at, A, lim, D, n_ch, f_kind, f_on,
             f_onset, f_end, f_mask, d_kind, d_time, h, limit, rec_every, metrics) -> None:
    """Call :func:`spacecraft_formation_segment` with its one signature: C-contiguous float64
    arrays (the outputs and the metrics' accumulators ``acc`` are written in place and made
    so by the caller), boolean ``frozen``, int64 index arrays, Python ints and floats (see
    :func:`sim_core.loops.rigid_spacecraft._segment` for why one signature)."""
    m_every, kinds, pars, m_off, m_len, m_mode, m_comp = metrics
    f = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
    i64 = lambda a: np.ascontiguousarray(a, dtype=np.int64)  # noqa: E731
    spacecraft_formation_segment(
        x, int(n), int(k0), int(ctrl_every), int(law), i64(flags), i64(c_at), f(gains), f(q_ref), f(w_ref), f(adj),
        f(b_ref), f(A), f(lim), f(D), int(n_ch), f(J), f(J_inv), f(f_kind), f(f_on), f(f_onset), f(f_end), f(f_mask),
        f(f_value), i64(d_kind), f(d_par), f(d_time), float(h), float(limit), frozen, u_held, int(rec_every), rec_x,
        rec_u, rec_c, rec_d, div_step, div_col, int(m_every), i64(kinds), f(pars), i64(m_off), i64(m_len),
        i64(m_mode), i64(m_comp), acc)


def warm() -> None:
    """Compile (or load) the segment kernel by calling it once on one member (two agents) at rest."""
    N = 2
    x = np.zeros((1, 7 * N + 3 * N + 3 * N * N))
    x[0, 0] = x[0, 4] = 1.0
    J = np.broadcast_to(np.eye(3), (1, N, 3, 3)).copy()
    _segment(x, np.ones((1, 5)), x[:, :4].copy(), np.zeros((1, 3)), J, J, np.ones((1, N, N)), np.ones((1, N)),
             np.zeros((1, 0, 3 * N)), np.zeros((1, 0, 3, 3)), np.zeros(1, dtype=bool), np.zeros((1, N, 3)), np.empty((1, 1, x.shape[1])),
             np.empty((1, 1, 3 * N)), np.empty((1, 1, 3 * N)), np.empty((1, 1, 3)), np.full(1, -1, dtype=np.int64),
             np.zeros(1, dtype=np.int64), np.zeros((1, 0, N_ACC)), 1, 0, 0, SYNC, np.zeros(3, dtype=np.int64),
             np.array([7 * N, 10 * N]), np.zeros((0, 0)), np.ones(3), np.zeros((0, 0)), 3, np.zeros(0), np.zeros(0),
             np.zeros(0), np.zeros(0), np.zeros((0, 3 * N)), np.zeros(0, dtype=np.int64), np.zeros((0, 2)), 0.05, 1e6,
             1, (1, np.zeros(0, dtype=np.int64), np.zeros((0, N_PAR)), *(np.zeros(0, dtype=np.int64),) * 4))


@kernel
def _command(law, flags, c_at, xs, q, w, qr, wr, adj, bb, J, g, out, dxs, S):
    """The active law's command for every agent into ``out`` (N, 3); its state rates into the
    derivative ``dxs`` when ``dxs`` has rows (else the rates are not needed)."""
    N = q.shape[0]
    dq, qjn, Qe, v3, c3, w3, zN3, zNN3 = S
    if law == CONSENSUS:
        consensus_pd_into(q, w, qr, adj, bb, g[0], g[1], g[2], out, dq)
    elif law == SYNC:
        rate_fb = flags[0] != 0
        if rate_fb:  # no filters: placeholders the law never reads or writes
            z, zp, dz, dzp = zN3, zNN3, zN3, zNN3
        else:
            z = xs[c_at[0]:c_at[0] + 3 * N].reshape((N, 3))
            zp = xs[c_at[1]:c_at[1] + 3 * N * N].reshape((N, N, 3))
            dz = dxs[c_at[0]:c_at[0] + 3 * N].reshape((N, 3))
            dzp = dxs[c_at[1]:c_at[1] + 3 * N * N].reshape((N, N, 3))
        distributed_sync_into(q, w, qr, wr, adj, bb, z, zp, J, g[0], g[1], g[2], g[3], g[4], rate_fb, flags[1] != 0,
                              flags[2] != 0, out, dz, dzp, dq, qjn, v3, c3, w3)
    else:
        Qp = xs[c_at[0]:c_at[0] + 4 * N].reshape((N, 4))
        dQp = dxs[c_at[0]:c_at[0] + 4 * N].reshape((N, 4))
        abdessameud_tayebi_into(q, qr, Qp, adj, bb, g[0], g[1], g[2], g[3], out, dQp, dq, qjn, Qe, v3)


@kernel
def _signal_row(xs, N, qr, u, ch, dem, n_ch, D, tq, qe, c0, qjn, r3, row):
    """The signals the metrics may sample, at the step's start (stage 1, state ``xs``, after
    :func:`_derivative` filled the channels ``ch`` and ``dem``), into ``row`` (laid out as
    :func:`metric_row`, a block per agent in agent order): each agent's attitude error angle
    and vector against ``qr``, ω, the torque ``D τ_f`` it takes from its actuators (without
    the disturbance), its command, its synchronization errors against spacecraft 1 (seed-003
    P3-P4: ``vec(q_1* ∘ q_j)`` and ``ω_j - R(q_j1)ᵀ ω_1``, as ``Formation.derived_signals``),
    then the channels delivered and before the faults (``tq``, ``qe``, ``c0``, ``qjn``,
    ``r3``: scratch)."""
    q = xs[0:4 * N].reshape((N, 4))
    w = xs[4 * N:7 * N].reshape((N, 3))
    c0[0], c0[1], c0[2], c0[3] = q[0, 0], -q[0, 1], -q[0, 2], -q[0, 3]
    for j in range(N):
        quat_error_into(q[j], qr, qe)
        row[j] = quat_angle_of(qe)
        to_plant_into(ch[j * n_ch:(j + 1) * n_ch], D, tq)
        quat_multiply_into(c0, q[j], qjn)
        for i in range(3):
            row[N + 3 * j + i] = qe[1 + i]
            row[4 * N + 3 * j + i] = w[j, i]
            row[7 * N + 3 * j + i] = tq[i]
            row[10 * N + 3 * j + i] = u[j, i]
            row[13 * N + 3 * j + i] = qjn[1 + i]
        qjn[1], qjn[2], qjn[3] = -qjn[1], -qjn[2], -qjn[3]
        quat_rotate_into(qjn, w[0], r3)
        for i in range(3):
            row[16 * N + 3 * j + i] = w[j, i] - r3[i]
    for i in range(N * n_ch):
        row[19 * N + i] = ch[i]
        row[19 * N + N * n_ch + i] = dem[i]


@kernel
def _derivative(xs, dx, u, t, cmd, cfg, P, W):
    """ẋ of one member at state ``xs`` into ``dx`` under the command ``u`` (N, 3) (computed
    into ``u`` first when ``cmd``; the law's state rates are computed in every stage), the
    delivered channels into ``W[0]`` and the disturbance into ``W[1]``. Mirrors
    :meth:`Simulation._deriv`; the arguments come grouped in tuples (an inlined call with
    more than 30 arguments does not compile)."""
    law, flags, c_at, n_ch, N = cfg
    g, qr, wr, J, Ji, adj, bb, A, lim, D, on, f_kind, f_mask, f_val, d_kind, d_par, d_time, scratch = P
    ch, d, v3, dem, tau, u_rates, zero3 = W
    q = xs[0:4 * N].reshape((N, 4))
    w = xs[4 * N:7 * N].reshape((N, 3))
    for i in range(dx.shape[0]):
        dx[i] = 0.0  # states of an inactive law stay where they are
    # the law: its command when asked for, its state rates always (into dx)
    _command(law, flags, c_at, xs, q, w, qr, wr, adj, bb, J, g, u if cmd else u_rates, dx, scratch)
    for j in range(N):  # ActuatorChain.channels per agent: sat(A u_j)
        channels_into(u[j], A, lim, dem[j * n_ch:(j + 1) * n_ch])
    faults_into(dem[0:N * n_ch], f_kind, on, f_mask, f_val, ch[0:N * n_ch])
    disturbance_into(d_kind, d_par, d_time, t, d, v3)
    dq = dx[0:4 * N].reshape((N, 4))
    dw = dx[4 * N:7 * N].reshape((N, 3))
    for j in range(N):  # every agent: u_p,j + d (Formation.derivative)
        to_plant_into(ch[j * n_ch:(j + 1) * n_ch], D, tau)
        for i in range(3):
            tau[i] = tau[i] + d[i]
        rigid_body_derivative_into(q[j], w[j], tau, zero3, J[j], Ji[j], dq[j], dw[j])


@entry
def spacecraft_formation_segment(x, n, k0, ctrl_every, law, flags, c_at, gains, q_ref, w_ref, adj, b_ref, A, lim, D,
                                 n_ch, J, J_inv, f_kind, f_on, f_onset, f_end, f_mask, f_value, d_kind, d_par, d_time,
                                 h, limit, frozen, u_held, rec_every, rec_x, rec_u, rec_c, rec_d, div_step, div_col,
                                 m_every, kinds, pars, m_off, m_len, m_mode, m_comp, acc):
    """``n`` RK4 steps from step ``k0`` for every member of ``x`` (B, n_x), in place; every
    ``m_every``-th step (0: never) the metrics take their stage-1 sample of the signal row
    (:func:`~sim_core.loops.loop_metrics.sample_row`) into ``acc``. Views are taken outside
    the step loop: a slice in the loop costs more than the step's math."""
    B, NX = x.shape[0], x.shape[1]
    N = J.shape[1]
    xs = np.empty(NX)
    xn = np.empty(NX)
    ks = np.empty((4, NX))
    u = np.empty((N, 3))
    on = np.zeros(max(f_kind.shape[0], 1))
    W = (np.empty(max(N * n_ch, 1)), np.empty(3), np.empty(3), np.empty(max(N * n_ch, 1)), np.empty(3),
         np.empty((N, 3)), np.zeros(3))
    ch, d = W[0], W[1]
    scratch = (np.empty(4), np.empty(4), np.empty(4), np.empty(3), np.empty(3), np.empty(3), np.empty((N, 3)),
               np.empty((N, N, 3)))
    q_at = np.arange(0, 4 * N, 4)
    cfg = (law, flags, c_at, n_ch, N)
    sampled = ctrl_every > 0
    row = np.empty(19 * N + 2 * N * max(n_ch, 1))
    tq, qe, c0, qjn, r3 = np.empty(3), np.empty(4), np.empty(4), np.empty(4), np.empty(3)
    dem = W[3]
    no_exc, none = np.zeros((0, N_EXC)), np.zeros(0, dtype=np.int64)  # the formation samples no excursion
    for b in range(B):
        xb = x[b]
        acc_b = acc[b]
        P = (gains[b], q_ref[b], w_ref[b], J[b], J_inv[b], adj[b], b_ref[b], A, lim, D, on, f_kind, f_mask, f_value[b],
             d_kind, d_par[b], d_time, scratch)
        us = u_held[b] if sampled else u
        us_flat = us.reshape(us.shape[0] * 3)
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
                        _signal_row(xb, N, q_ref[b], us, ch, dem, n_ch, D, tq, qe, c0, qjn, r3, row)
                        sample_row(row, t, kinds, pars, acc_b, m_off, m_len, m_mode, m_comp, no_exc, none, none, none)
                    if rec_every > 0 and k % rec_every == 0:
                        record_into(rec_x[b, r], rec_u[b, r], rec_c[b, r], rec_d[b, r], xb, us_flat, ch, d)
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
