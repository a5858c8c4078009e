"""The compiled closed loop of the chaser-target relative pose in dual quaternions (the Dong,
Hu & Ma 2016 compositions, seed-002): a segment of steps, for every member, in machine code.

Per member, RK4 stage and step it does what :meth:`Simulation._deriv` does, with the same
kernels::

    u     = law(q, p, ω, v, ν, q_d, p_d, law states; gains)   the wrench [f, τ], per stage or held
    c     = sat(A u),  τ_f = F(c, t_k),  u_p = D τ_f            faults at the step's start
    ẋ     = [q̇, ṗ, ω̇, v̇, ν̇](u_p, d(t))  (eq. 22),  the active law's state rates
    x⁺    = RK4(x, h), q⁺ ← unit, divergence check (the member freezes, as in Python)

At every recording step the loop writes the state, the stage-1 command, the delivered
channels and the disturbance; :func:`sim_core.loops.segment_runs.recorded_aux` rebuilds the
other stage-1 signals from them with the components' batched functions. It samples the
metrics itself (:func:`metric_row`: the attitude error, p and its error, the dual-part error,
ω, v, the force and torque, the command, the sliding variables, the channels delivered and
before the faults, at each metric step's stage 1; overshoot, crossing and the path of a row
signal too), so a run keeps only what it is asked to. The plant-independent parts of the
step are :mod:`sim_core.loops.rk4_steps`.

Covered: the relative_pose plant; the active law one of :data:`LAWS` (DFF with its adaptive
estimates, the ADF stand-in, the ADT stand-in with its estimates, the pose PD; an inactive
law's states stay where they are, as in Python); allocation, saturation and distribution;
any faults (on or off); a wrench disturbance of terms with a kernel; RK4. Not covered (the
Python loop runs it, and :func:`not_covered` says why): an observer, a sensor model, an
actuator lag, another integrator.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from sim_core.actuators.chain import channels_into, to_plant_into
from sim_core.actuators.faults import faults_into
from sim_core.controllers.adt_standin import adt_into
from sim_core.controllers.dual_quaternion_fault_tolerant import dff_into
from sim_core.controllers.pose_pd import pose_pd_into
from sim_core.disturbances.time_functions import disturbance_into
from sim_core.math.compiled import entry, kernel
from sim_core.math.quaternion import quat_angle_of, quat_error_into, quat_multiply_into
from sim_core.plants.relative_pose import relative_pose_derivative_into
from sim_core.streaming_metrics import N_ACC, N_EXC, N_PAR, MetricStream
from sim_core.loops import Segment
from sim_core.loops.loop_metrics import excursion_inputs, in_loop, path_inputs, sample_paths, sample_row, stream_inputs
from sim_core.loops.rk4_steps import faults_on_into, record_into, stage_state_into, step_end
from sim_core.loops.segment_runs import composition_reason, run_kernel, segment_of

if TYPE_CHECKING:
    from sim_core.simulation import Simulation

#: the plant kind this loop integrates
PLANT = "relative_pose"
#: laws with a kernel, by code
LAWS: dict[str, int] = {"dual_quaternion_fault_tolerant": 0, "adf_standin": 0, "adt_standin": 1, "pose_pd": 2}
DFF, ADT, POSE_PD = 0, 1, 2
#: the state blocks of each law code, in kernel order
STATES = {DFF: ("rho_hat",), ADT: ("theta_hat", "d_hat"), POSE_PD: ()}
#: member-steps below which a segment runs in the calling thread only
_SPLIT_WORK = 2048
#: where the signal row's channels start (:func:`metric_row`): after the attitude error (4),
#: p, p - p_d, the dual-part error (4), ω, v, force, torque, the command (6) and s, s'
ROW_HEAD = 38


def not_covered(sim: "Simulation") -> str | None:
    """Why ``sim`` in its current switch state cannot run compiled (None: it can)."""
    return composition_reason(sim, LAWS)


def _law(sim: "Simulation") -> tuple[int, np.ndarray, np.ndarray]:
    """The active law's code, its gains ``(B, G)`` in kernel order and where its state blocks
    start (-1: absent, e.g. the ADF stand-in's)."""
    law = sim.controllers[sim.active]
    code = LAWS[law.kind]
    B = sim.B
    if code == DFF:
        g, J0 = law.kernel_parameters()
        gains = np.concatenate([g, J0.reshape(B, 9)], axis=1)
    elif code == ADT:
        G = law.gains
        gains = np.concatenate([np.stack([G[k] for k in ("K_r", "K_q", "K_v", "K_omega", "K_f", "K_tau")], axis=1),
                                G["K_i"], G["disturbance_bound"]], axis=1)
    else:
        gains = np.stack([law.gains[k] for k in law.kernel_gains], axis=1)
    at = [sim.layout.slices[p].start if (p := f"controller.{sim.active}.{k}") in sim.layout.slices else -1
          for k in STATES[code]]
    return code, np.ascontiguousarray(gains), np.array(at + [-1] * (2 - len(at)), dtype=np.int64)


def metric_row(sim: "Simulation") -> dict[str, tuple[int, int]]:
    """The signals the loop computes itself for in-loop metrics: where each sits in its
    signal row (:func:`_signal_row`), offset and length (the sliding variables only under
    the laws that have them)."""
    n_ch = sim.chain.channel_shape[-1]
    row = {"attitude_error_angle": (0, 1), "attitude_error_vector": (1, 3), "p": (4, 3), "position_error": (7, 3),
           "dual_part_error": (10, 4), "omega": (14, 3), "v": (17, 3), "force": (20, 3), "torque": (23, 3),
           "command": (26, 6), "actuator_output": (ROW_HEAD, n_ch), "actuator_before_faults": (ROW_HEAD + n_ch, n_ch)}
    if LAWS[sim.controllers[sim.active].kind] != POSE_PD:
        row["sliding_s"], row["sliding_s_dual"] = (32, 3), (35, 3)
    return row


def metrics_in_loop(sim: "Simulation", stream: MetricStream) -> bool:
    """Whether every metric of ``stream`` is one this loop samples itself (overshoot,
    crossing and the paths of its row signals included)."""
    return in_loop(stream, metric_row(sim), excursions=True, vector_paths=True)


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
    code, gains, c_at = _law(sim)
    orbit = np.stack([plant.a, plant.e, plant.mu[:, 0], plant.m[:, 0]], axis=1)
    inputs = (gains, sim.ref["q"], sim.ref["p"], orbit, plant.J, plant.J_inv, f_value, d_par)
    shared = (sim.k, sim.ctrl_every or 0, code, c_at, A, lim, D, n_ch, f_kind, f_on, f_onset, f_end, f_mask, d_kind,
              d_time, sim.h, float(sim.limit), rec_every)
    row = metric_row(sim)
    acc, codes = stream_inputs(stream, B, row, sim.record_every)
    e_acc, e_off, e_len, e_base = excursion_inputs(stream, B, row)
    p_acc, p_off, p_len = path_inputs(stream, B, row)
    accs = (acc, e_acc, p_acc)
    start = tuple(a.copy() for a in accs)

    def run(m: int) -> dict:
        for a, a0 in zip(accs, start):
            a[...] = a0  # a rerun (every member froze early) samples the same steps again
        return run_kernel(sim, m, _segment, inputs, shared, (6,), n_ch, sim.disturbance.size, _SPLIT_WORK,
                          (accs, (*codes, e_off, e_len, e_base, p_off, p_len)))

    return segment_of(sim, n, rec_every > 0, run, rec_every)


def _segment(x, gains, q_ref, p_ref, orbit, J, J_inv, f_value, d_par, frozen, u_held, rec_x, rec_u, rec_c, rec_d,
             div_step, div_col, acc, e_acc, p_acc, n, k0, ctrl_every, law, c_at, A, lim, D, n_ch, f_kind, f_on,
             f_onset, f_end, f_mask, d_kind, d_time, h, limit, rec_every, metrics) -> None:
    """Call :func:`relative_pose_segment` with its one signature: C-contiguous float64 arrays
    (the outputs and the metrics' accumulators are written in place and made so by the
    caller), boolean ``frozen``, int64 index arrays, Python ints and floats (see
    :func:`sim_core.loops.rigid_spacecraft._segment` for why one signature)."""
    m_every, kinds, pars, m_off, m_len, m_mode, m_comp, e_off, e_len, e_base, p_off, p_len = metrics
    f = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
    i64 = lambda a: np.ascontiguousarray(a, dtype=np.int64)  # noqa: E731
    relative_pose_segment(
        x, int(n), int(k0), int(ctrl_every), int(law), i64(c_at), f(gains), f(q_ref), f(p_ref), f(orbit), f(A), f(lim),
        f(D), int(n_ch), f(J), f(J_inv), f(f_kind), f(f_on), f(f_onset), f(f_end), f(f_mask), f(f_value), i64(d_kind),
        f(d_par), f(d_time), float(h), float(limit), frozen, u_held, int(rec_every), rec_x, rec_u, rec_c, rec_d,
        div_step, div_col, int(m_every), i64(kinds), f(pars), i64(m_off), i64(m_len), i64(m_mode), i64(m_comp),
        i64(e_off), i64(e_len), i64(e_base), i64(p_off), i64(p_len), acc, e_acc, p_acc)


def warm() -> None:
    """Compile (or load) the segment kernel by calling it once on one member near the leader."""
    x = np.zeros((1, 20))
    x[0, 0] = 1.0
    x[0, 4] = 10.0
    e3 = np.eye(3)[None]
    none = np.zeros(0, dtype=np.int64)
    g = np.concatenate([[0.7, 0.01, 0.03, 3, 3, 2, 2, 0.5, 1e-3, 1e-3, 0.01, 1e-6, 300.0], np.eye(3).ravel()])[None]
    _segment(x, g, x[:, :4].copy(), np.zeros((1, 3)), np.array([[7e6, 0.01, 3.986e14, 300.0]]), e3, e3,
             np.zeros((1, 0, 6)), np.zeros((1, 0, 3, 6)), np.zeros(1, dtype=bool), np.zeros((1, 6)), np.empty((1, 1, 20)),
             np.empty((1, 1, 6)), np.empty((1, 1, 6)), np.empty((1, 1, 6)), np.full(1, -1, dtype=np.int64),
             np.zeros(1, dtype=np.int64), np.zeros((1, 0, N_ACC)), np.zeros((1, 0, N_EXC)), np.zeros((1, 0, 5)), 1, 0,
             0, DFF, np.array([14, -1]), np.zeros((0, 0)), np.ones(6), np.zeros((0, 0)), 6, np.zeros(0), np.zeros(0),
             np.zeros(0), np.zeros(0), np.zeros((0, 6)), np.zeros(0, dtype=np.int64), np.zeros((0, 2)), 0.05, 1e12, 1,
             (1, none, np.zeros((0, N_PAR)), *(none,) * 9))


@kernel
def _law_into(law, xs, dx, c_at, cmd, qr, pr, g, orb, out, S):
    """The active law at state ``xs``: its command into ``out`` when ``cmd``, its state rates
    into the derivative ``dx`` (the laws with states compute both in one call)."""
    s1, s2, zero6, W, Y, C = S
    q, p, w, v, nu = xs[0:4], xs[4:7], xs[7:10], xs[10:13], xs[13]
    a, e, mu = orb[0], orb[1], orb[2]
    if law == POSE_PD:
        if cmd:
            pose_pd_into(q, p, w, v, qr, pr, g[0], g[1], g[2], g[3], out, W[0], W[1])
    elif law == DFF:
        rho = xs[c_at[0]:c_at[0] + 6] if c_at[0] >= 0 else zero6
        drho = dx[c_at[0]:c_at[0] + 6] if c_at[0] >= 0 else W[5]  # W[0:5] is dff_into's scratch
        dff_into(q, p, w, v, nu, qr, pr, rho, g[0:13], g[13:22].reshape((3, 3)), a, e, mu, out, s1, s2, drho,
                 W[0:5, 0:4], C)
    else:
        adt_into(q, p, w, v, nu, qr, pr, xs[c_at[0]:c_at[0] + 7], xs[c_at[1]:c_at[1] + 6], g[0:13], g[13:19], a, e,
                 mu, out, s1, s2, dx[c_at[0]:c_at[0] + 7], dx[c_at[1]:c_at[1] + 6], W[0:4, 0:4], Y, C)


@kernel
def _signal_row(law, xs, qr, pr, u, ch, dem, n_ch, up, s1, s2, qe, dq, dq_r, pq, row):
    """The signals the metrics may sample, at the step's start (stage 1, state ``xs``, after
    :func:`_derivative` filled ``ch``, ``dem``, ``up`` and the law's sliding variables ``s1``,
    ``s2``), into ``row`` (laid out as :func:`metric_row`): the attitude error's angle and
    vector, p and p - p_d, the dual part ½ q ∘ p (eq. 19) less the reference's, ω, v, the
    force and torque the plant takes, the command, the sliding variables s and s' (the DFF
    law's (28) are ``s1``, ``s2``; the ADT stand-in's come the other way round), the channels
    delivered and before the faults (``qe``, ``dq``, ``dq_r``, ``pq``: scratch)."""
    q, p = xs[0:4], xs[4:7]
    quat_error_into(q, qr, qe)
    row[0] = quat_angle_of(qe)
    pq[0] = 0.0
    for i in range(3):
        pq[1 + i] = p[i]
    quat_multiply_into(q, pq, dq)
    for i in range(3):
        pq[1 + i] = pr[i]
    quat_multiply_into(qr, pq, dq_r)
    for i in range(4):
        row[10 + i] = 0.5 * dq[i] - 0.5 * dq_r[i]
    for i in range(3):
        row[1 + i] = qe[1 + i]
        row[4 + i] = p[i]
        row[7 + i] = p[i] - pr[i]
        row[14 + i] = xs[7 + i]
        row[17 + i] = xs[10 + i]
        row[20 + i] = up[i]
        row[23 + i] = up[3 + i]
        row[32 + i] = s2[i] if law == ADT else s1[i]
        row[35 + i] = s1[i] if law == ADT else s2[i]
    for i in range(6):
        row[26 + i] = u[i]
    for i in range(n_ch):
        row[ROW_HEAD + i] = ch[i]
        row[ROW_HEAD + n_ch + i] = dem[i]


@kernel
def _derivative(xs, dx, u, t, cmd, cfg, P, Wk):
    """ẋ of one member at state ``xs`` into ``dx`` under the wrench ``u`` (computed into ``u``
    first when ``cmd``), the delivered channels into ``Wk[0]`` and the disturbance into
    ``Wk[1]``. Mirrors :meth:`Simulation._deriv`; the arguments come grouped in tuples (an
    inlined call with more than 30 arguments does not compile)."""
    law, c_at, n_ch = cfg
    g, qr, pr, orb, J, Ji, A, lim, D, on, f_kind, f_mask, f_val, d_kind, d_par, d_time, S = P
    ch, d, v6, dem, up, u_scr, F, T, C = Wk
    for i in range(dx.shape[0]):
        dx[i] = 0.0  # states of an inactive law stay where they are
    _law_into(law, xs, dx, c_at, cmd, qr, pr, g, orb, u if cmd else u_scr, S)
    channels_into(u, A, lim, dem[0:n_ch])
    faults_into(dem[0:n_ch], f_kind, on, f_mask, f_val, ch[0:n_ch])
    disturbance_into(d_kind, d_par, d_time, t, d, v6)
    to_plant_into(ch[0:n_ch], D, up)
    dx[13] = relative_pose_derivative_into(xs[0:4], xs[4:7], xs[7:10], xs[10:13], xs[13], up, d, orb[0], orb[1],
                                           orb[2], orb[3], J, Ji, dx[0:4], dx[4:7], dx[7:10], dx[10:13], F, T, C)


@entry
def relative_pose_segment(x, n, k0, ctrl_every, law, c_at, gains, q_ref, p_ref, orbit, A, lim, D, n_ch, J, J_inv,
                          f_kind, f_on, f_onset, f_end, f_mask, f_value, d_kind, d_par, d_time, h, limit, frozen,
                          u_held, rec_every, rec_x, rec_u, rec_c, rec_d, div_step, div_col, m_every, kinds, pars,
                          m_off, m_len, m_mode, m_comp, e_off, e_len, e_base, p_off, p_len, acc, e_acc, p_acc):
    """``n`` RK4 steps from step ``k0`` for every member of ``x`` (B, n_x), in place; every
    ``m_every``-th step (0: never) the metrics take their stage-1 sample of the signal row
    (:func:`~sim_core.loops.loop_metrics.sample_row`, ``sample_paths``) into ``acc``,
    ``e_acc`` (overshoot, crossing) and ``p_acc`` (paths). Views are taken outside the step
    loop: a slice in the loop costs more than the step's math."""
    B, NX = x.shape[0], x.shape[1]
    n_d = rec_d.shape[2]
    xs = np.empty(NX)
    xn = np.empty(NX)
    ks = np.empty((4, NX))
    u = np.empty(6)
    on = np.zeros(max(f_kind.shape[0], 1))
    S = (np.empty(3), np.empty(3), np.zeros(6), np.empty((6, 6)), np.empty((10, 3)), np.empty((3, 3)))
    Wk = (np.empty(max(n_ch, 1)), np.empty(n_d), np.empty(n_d), np.empty(max(n_ch, 1)), np.empty(6), np.empty(6),
          np.empty(3), np.empty(3), np.empty((3, 3)))
    ch, d = Wk[0], Wk[1]
    q_at = np.zeros(1, dtype=np.int64)
    cfg = (law, c_at, n_ch)
    sampled = ctrl_every > 0
    row = np.empty(ROW_HEAD + 2 * max(n_ch, 1))
    qe, dq, dq_r, pq = np.empty(4), np.empty(4), np.empty(4), np.empty(4)
    dem, up = Wk[3], Wk[4]
    s1, s2 = S[0], S[1]
    for b in range(B):
        xb = x[b]
        acc_b, e_b, p_b = acc[b], e_acc[b], p_acc[b]
        P = (gains[b], q_ref[b], p_ref[b], orbit[b], J[b], J_inv[b], A, lim, D, on, f_kind, f_mask, f_value[b], d_kind,
             d_par[b], d_time, S)
        us = u_held[b] if sampled else u
        r = 0
        for j in range(n):
            k = k0 + j
            t = k * h
            faults_on_into(on, f_on, f_onset, f_end, t)
            for s in range(4):
                ts = t + stage_state_into(xs, xb, ks, s, h)
                _derivative(xs, ks[s], us, ts, not sampled or (s == 0 and k % ctrl_every == 0), cfg, P, Wk)
                if s == 0:
                    if m_every > 0 and k % m_every == 0:
                        _signal_row(law, xb, q_ref[b], p_ref[b], us, ch, dem, n_ch, up, s1, s2, qe, dq, dq_r, pq, row)
                        sample_row(row, t, kinds, pars, acc_b, m_off, m_len, m_mode, m_comp, e_b, e_off, e_len, e_base)
                        sample_paths(row, p_b, p_off, p_len)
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
