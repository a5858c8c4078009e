"""The compiled closed loop of a rigid spacecraft with reaction wheels, a rate observer,
attitude noise and an actuator lag (the Hu & Niu 2017 compositions, seed-000): a segment of
steps, for every member, in machine code.

Per member, RK4 stage and step it does what :meth:`Simulation._deriv` does, with the same
kernels::

    q_m   = noise(q; u_k)                  cone or rotation model, uniforms drawn per sample period
    ω̂, a  = observer.estimate(x_obs, q_m)  finite_time_velocity (ω̂, injection) or ref23_standin_observer
    u     = law(q_m, ω̂ or ω, q_r, ω_r)     held over control_period (sampled mode) or per stage
    c     = sat(A u),  τ = lag or c,  u_p = D τ
    ẋ     = [wheeled body (eqs. 6-8, friction), (c - τ)/T, observer(q_m, G u_p), –]
    x⁺    = RK4(x, h), q⁺, q̂⁺ ← unit, divergence check (the member freezes, as in Python)

The sensor's uniforms are drawn in numpy before the kernel, by the sensor's own ``sample``
(the counter-based streams), one draw per sample period, exactly when ``Simulation._sample``
would draw them; the kernel only indexes them. At every recording step it writes the state,
the stage-1 command, measured attitude and disturbance; :func:`recorded_aux` rebuilds the
stage-1 signals from them with the components' batched functions. At every metric step it
samples the metrics itself from its stage-1 signals (:func:`metric_row`, the Euler-angle path
included; :mod:`sim_core.loops.loop_metrics`), so a run keeps only what it is asked to.
Members are cut over the cores (:mod:`sim_core.loops.member_split`) when a segment is long
enough; every per-member input, the noise draws and the disturbance included, has its member
axis first so that each range gets its own.

Covered: rigid spacecraft with reaction wheels (any axes, with or without friction); a law
in :data:`LAWS` without states (their ``kernel_gains`` name the gains in kernel order); an
observer in :data:`OBSERVERS` (on or switched off) or none; attitude noise (either model,
any period, on or off); allocation, saturation, lag and distribution; a disturbance of
terms with a kernel (``constant``, ``sinusoid``, ``step``, ``ramp``; on or off); RK4. Not covered (the Python loop runs it,
through the same kernels, and :func:`not_covered` says why): an enabled fault, a rate gyro,
laws with states, other observers or disturbance terms, other integrators.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from sim_core.controllers.finite_time_output_feedback import finite_time_output_feedback_into
from sim_core.controllers.mrp_feedback import mrp_feedback_into
from sim_core.controllers.quaternion_pd import quaternion_pd_into
from sim_core.controllers.ref23_standin import ref23_standin_into
from sim_core.disturbances.time_functions import disturbance_into
from sim_core.math.compiled import entry, kernel
from sim_core.math.functions import clip_scalar, matvec_into
from sim_core.math.euler import euler321_into
from sim_core.math.quaternion import quat_error_into, quat_normalize_into
from sim_core.observers.finite_time_velocity import injection_into, observer_derivative_into
from sim_core.observers.ref23_standin import ref23_observer_derivative_into, ref23_rate_into
from sim_core.plants.rigid_spacecraft import wheel_momentum_into, wheeled_body_derivative_into
from sim_core.loops import Segment
from sim_core.loops.divergence import first_out_of_range
from sim_core.loops.loop_metrics import attitude_row_into, in_loop, reduce_row, stream_inputs
from sim_core.loops.member_split import run_split
from sim_core.loops.rk4_steps import rk4_sum
from sim_core.loops.switch_state_inputs import per_switch_state
from sim_core.sensors.attitude_noise import attitude_noise_into
from sim_core.streaming_metrics import N_ACC, N_PAR, MetricStream, metric_sample, path_sample

if TYPE_CHECKING:
    from sim_core.simulation import Simulation

#: the plant kind this loop integrates (with wheels; sim_core.loops.rigid_spacecraft runs it without)
PLANT = "rigid_spacecraft"
#: laws with a kernel, by the index the kernel dispatches on
LAWS: dict[str, int] = {"quaternion_pd": 0, "mrp_feedback": 1, "finite_time_output_feedback": 2, "ref23_standin": 3}
#: observers with a kernel (index) and their state blocks in layout order
OBSERVERS: dict[str, tuple[int, tuple[str, ...]]] = {
    "finite_time_velocity": (1, ("q_hat", "omega_hat")),
    "ref23_standin_observer": (2, ("x1_hat", "x2_hat")),
}


#: member-steps below which a segment runs in the calling thread only (a live session's
#: frame, one member a few steps, never waits for a thread)
_SPLIT_WORK = 1024


def not_covered(sim: "Simulation") -> str | None:
    """Why ``sim`` in its current switch state cannot run compiled (None: it can)."""
    plant = sim.plant
    if not getattr(plant, "wheels", False):
        return f"plant {plant.kind} without wheels"
    if sim.method != "rk4":
        return f"integrator {sim.method}"
    law = sim.controllers[sim.active]
    if law.kind not in LAWS:
        return f"controller {law.kind}"
    if any(c.state_shapes() for c in sim.controllers.values()):
        return "a controller with states"
    if law.command_shape != (3,):
        return "a command that is not a body torque"
    if sim.observer is not None:
        if sim.observer.kind not in OBSERVERS:
            return f"observer {sim.observer.kind}"
        if getattr(sim.observer, "needs_true_disturbance", False):
            return "an observer that reads the true disturbance"
    if sim.gyro is not None:
        return "a rate gyro"
    if any(sim.faults.enabled):
        return "an enabled fault"
    if sim.disturbance.size != 3:
        return "a disturbance that is not a body torque"
    if sim.disturbance.kernel_terms() is None:
        return "a disturbance term without a kernel"
    if list(sim.layout.slices) != _blocks(sim):
        return "state blocks beyond the plant, lag and observer"
    return None


def _blocks(sim: "Simulation") -> list[str]:
    names = ["plant.q", "plant.omega", "plant.wheel_speed"]
    if sim.chain.T > 0:
        names.append("actuator.actuator_lag")
    if sim.observer is not None:
        names += [f"observer.{k}" for k in OBSERVERS[sim.observer.kind][1]]
    return names


def _noise_draws(sim: "Simulation", n: int, used: bool = True) -> tuple[np.ndarray, np.ndarray, dict, dict]:
    """The attitude sensor's uniforms (B, draws, 4) for steps ``sim.k .. sim.k + n - 1``, drawn as
    ``Simulation._sample`` draws them (same counters, same calls), the index of each step's
    draw (0: the one held before the segment), and the held draw and counter after it (for
    the segment's ``held`` and ``counters``). Not ``used`` (a sensor switched off: the kernel
    reads no draw), only the held draw after the segment is drawn: a draw is a function of
    its counter (:mod:`sim_core.sensors.random_streams`), so the sensor switched on later
    holds what the Python loop's draws would have left."""
    sensor = sim.att_noise
    B = sim.B
    if sensor is None:
        return np.zeros((B, 1, 4)), np.zeros(n, dtype=np.int64), {}, {}
    k = np.arange(sim.k, sim.k + n)
    if sensor.period is None:
        counters = k
    else:
        counters = np.floor(k * sim.h / sensor.period + 1e-9).astype(np.int64)
    held = sim._held["noise_q"]
    if not used:
        last = int(counters[-1])
        if last != sim._noise_counter["q"]:
            held = sensor.sample(sim.seed, sim.member_ids, last, (B, 4))
        return np.zeros((B, 1, 4)), np.zeros(n, dtype=np.int64), {"noise_q": held}, {"q": last}
    draws = [np.zeros((B, 4)) if held is None else held]
    idx = np.empty(n, dtype=np.int64)
    last = sim._noise_counter["q"]
    for j, c in enumerate(counters.tolist()):
        if c != last:
            last = c
            draws.append(sensor.sample(sim.seed, sim.member_ids, c, (B, 4)))
        idx[j] = len(draws) - 1
    return np.stack(draws, axis=1), idx, {"noise_q": draws[-1]}, {"q": last}  # (B, draws, 4): members first


@per_switch_state
def _inputs(sim: "Simulation") -> tuple[tuple[tuple, tuple], bool]:
    """The kernel's inputs that derive from the switch state alone (:func:`_pack`), and
    whether the attitude sensor's draws are used."""
    B = sim.B
    plant, chain, obs = sim.plant, sim.chain, sim.observer
    law = sim.controllers[sim.active]
    gains = np.stack([law.gains[g] for g in law.kernel_gains], axis=1)
    law_h = 0 if law.kind == "finite_time_output_feedback" and not law.wheel_momentum_in_h else 1
    m = plant.G.shape[1]
    n_ch = chain.channel_shape[-1]
    A = chain.A if chain.A is not None else np.zeros((0, 0))
    D = chain.D if chain.D is not None else np.zeros((0, 0))
    lim = np.broadcast_to(chain.limit, (n_ch,)).astype(float) if chain.limit is not None else np.zeros(0)
    o_lag = 7 + m if chain.T > 0 else -1
    o_obs = 7 + m + (n_ch if chain.T > 0 else 0)
    obs_kind = OBSERVERS[obs.kind][0] if obs is not None else 0
    obs_gains = obs.kernel_gains if obs is not None else np.zeros((B, 1))
    noise = sim.att_noise
    noise_on = noise is not None and noise.enabled and noise.beta != 0.0
    noise_model = (2 if noise.model == "rotation" else 1) if noise_on else 0
    d_kind, d_par, d_time = sim.disturbance.kernel_terms()
    packed = _pack(sim.ctrl_every or 0, LAWS[law.kind], law_h, gains, sim.ref["q"], sim.ref["omega"], obs_kind,
                   sim.observer_on, obs_gains, o_lag, o_obs, noise_model, noise.beta if noise else 0.0, A, lim, D, n_ch,
                   chain.T, plant.G, plant.Jw, plant.friction_params, plant.J, plant.J_inv, d_kind, d_par, d_time, sim.h,
                   sim.limit)
    return packed, noise_on


def metric_row(n_ch: int, observer: bool) -> dict[str, tuple[int, int]]:
    """The signals the loop computes itself for in-loop metrics: where each sits in its
    signal row (:func:`_signal_row`), offset and length (the rate estimate's error only with
    an observer)."""
    row = {"attitude_error_angle": (0, 1), "attitude_error_vector": (1, 3), "torque": (4, 3), "command": (7, 3),
           "omega": (10, 3), "actuator_output": (13, n_ch), "actuator_before_faults": (13, n_ch)}
    if observer:
        row["omega_error"] = (13 + n_ch, 3)
    return row


def metrics_in_loop(sim: "Simulation", stream: MetricStream) -> bool:
    """Whether every metric of ``stream`` is one this loop samples itself (the Euler-angle
    path of the attitude included)."""
    return in_loop(stream, metric_row(sim.chain.channel_shape[-1], sim.observer is not None), euler_paths=True)


def advance(sim: "Simulation", n: int, record: bool) -> Segment:
    """Run ``n`` steps of ``sim`` compiled; with ``record``, return the recording steps'
    indices and their stage-1 signals (:func:`recorded_aux`)."""
    return _advance(sim, n, sim.record_every if record else 0, None)


def advance_with_metrics(sim: "Simulation", n: int, keep_every: int, stream: MetricStream) -> Segment:
    """Run ``n`` steps, sampling ``stream``'s metrics every ``record_every``-th step inside the
    loop and keeping every ``keep_every``-th step's stage-1 signals."""
    return _advance(sim, n, keep_every, stream)


def _advance(sim: "Simulation", n: int, rec_every: int, stream: MetricStream | None) -> Segment:
    record = rec_every > 0
    B = sim.B
    packed, noise_on = _inputs(sim)
    noise_u, noise_idx, held_noise, counters = _noise_draws(sim, n, used=noise_on)
    held = sim._held["u_cmd"]
    u_held = np.zeros((B, 3)) if held is None else np.array(held, dtype=float, order="C")
    rec_steps = np.arange(sim.k, sim.k + n)
    if record:
        rec_steps = rec_steps[rec_steps % rec_every == 0]
    R = len(rec_steps) if record else 0
    rec_x = np.empty((B, R, sim.x.shape[1]))
    rec_u = np.empty((B, R, 3))
    rec_q = np.empty((B, R, 4))
    rec_d = np.empty((B, R, 3))
    div_step = np.full(B, -1, dtype=np.int64)
    div_col = np.zeros(B, dtype=np.int64)
    x = np.array(sim.x, order="C")  # a new array, as a Python step makes: callers may hold views of the old
    frozen = sim.frozen.copy()
    members, shared = packed
    n_ch = sim.chain.channel_shape[-1]
    acc, codes = stream_inputs(stream, B, metric_row(n_ch, sim.observer is not None), sim.record_every)
    p_acc = stream.allocate_paths(B, 3) if stream is not None else np.zeros((B, 0, 5))
    run_split(_segment, B, B * n >= _SPLIT_WORK,
              (x, *members, np.ascontiguousarray(noise_u, dtype=np.float64), frozen, u_held, rec_x, rec_u, rec_q, rec_d,
               div_step, div_col, acc, p_acc),
              (n, sim.k, np.ascontiguousarray(noise_idx, dtype=np.int64), rec_every, shared,
               codes))
    # as Python: a member diverges at t + h of the step that starts at t = k h
    diverged = [(int(b), int(div_col[b]), float(div_step[b]) * sim.h + sim.h) for b in np.flatnonzero(div_step >= 0)]
    return Segment(n, x, frozen, {"u_cmd": u_held, **held_noise}, diverged,
                   rec_steps if record else None,
                   recorded_aux(sim, rec_x, rec_u, rec_q, rec_d) if record else None, counters)


def recorded_aux(sim: "Simulation", X: np.ndarray, U: np.ndarray, Qm: np.ndarray, Dist: np.ndarray) -> dict:
    """The stage-1 signals of compiled recordings, as :meth:`Simulation._deriv` builds them:
    states ``X`` (B, R, n_x), commands ``U``, measured attitudes ``Qm`` and disturbances
    ``Dist`` on a time axis after the member axis (no fault is active in a covered run)."""
    plant_s, lag, obs_s, ctrl_s = sim._split(X)
    truth = sim.plant.truth(plant_s)
    meas = dict(truth)
    if sim.att_noise is not None:
        meas["q"] = Qm
    est = {}
    if sim.observer is not None:
        est = sim.observer.estimate(obs_s, meas)
        if sim.observer_on:
            meas.update(est)
    demand = sim.chain.channels(U)
    delivered = lag if lag is not None else demand
    return {"truth": truth, "meas": meas, "est": est, "command": U, "delivered": delivered,
            "before_faults": delivered, "u_plant": sim.chain.to_plant(delivered), "disturbance": Dist,
            "controller_states": ctrl_s[sim.active]}


def _pack(ctrl_every, law, law_h, gains, q_ref, w_ref, obs, obs_on, obs_gains, o_lag, o_obs, noise_model, beta, A,
          lim, D, n_ch, T, G, Jw, friction, J, J_inv, d_kind, d_par, d_time, h, limit) -> tuple[tuple, tuple]:
    """The kernel's inputs that stay put between switch changes, in its types: the
    per-member arrays (members first, cut with the state when a segment runs on every core)
    and the rest (:func:`_segment`)."""
    f = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
    i64 = lambda a: np.ascontiguousarray(a, dtype=np.int64)  # noqa: E731
    return ((f(gains), f(q_ref), f(w_ref), f(obs_gains), f(Jw), f(friction), f(J), f(J_inv), f(d_par)),
            (int(ctrl_every), int(law), int(law_h), int(obs), int(obs_on), int(o_lag), int(o_obs), int(noise_model),
             float(beta), f(A), f(lim), f(D), int(n_ch), float(T), f(G), i64(d_kind), f(d_time), float(h),
             float(limit)))


def _segment(x, gains, q_ref, w_ref, obs_gains, Jw, friction, J, J_inv, d_par, noise_u, frozen, u_held, rec_x, rec_u,
             rec_q, rec_d, div_step, div_col, acc, p_acc, n, k0, noise_idx, rec_every, shared, metrics) -> None:
    """Call :func:`wheeled_spacecraft_segment` with its one signature: the per-member arrays
    and ``shared`` from :func:`_pack`, the noise draws (B, draws, 4) and the outputs
    C-contiguous float64 (``x``, ``u_held`` and the recordings are written in place and made
    so by the caller), boolean ``frozen``, int64 index arrays, Python ints and floats (see
    :func:`sim_core.loops.rigid_spacecraft._segment` for why one signature)."""
    (ctrl_every, law, law_h, obs, obs_on, o_lag, o_obs, noise_model, beta, A, lim, D, n_ch, T, G, d_kind, d_time, h,
     limit) = shared
    m_every, kinds, pars, m_off, m_len, m_mode, m_comp = metrics
    f = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
    i = lambda a: np.ascontiguousarray(a, dtype=np.int64)  # noqa: E731
    wheeled_spacecraft_segment(x, int(n), int(k0), ctrl_every, law, law_h, gains, q_ref, w_ref, obs, obs_on,
                               obs_gains, o_lag, o_obs, noise_model, beta, noise_u, noise_idx, A, lim, D, n_ch, T, G,
                               Jw, friction, J, J_inv, d_kind, d_par, d_time, h, limit, frozen, u_held, int(rec_every),
                               rec_x, rec_u, rec_q, rec_d, div_step, div_col, int(m_every), i(kinds), f(pars), i(m_off),
                               i(m_len), i(m_mode), i(m_comp), acc, p_acc)


def warm() -> None:
    """Compile (or load) the segment kernel by calling it once on one member at rest."""
    x = np.zeros((1, 20))
    x[0, 0] = x[0, 13] = 1.0
    e3 = np.eye(3)[None]
    packed = _pack(0, 2, 1, np.ones((1, 3)), x[:, :4], np.zeros((1, 3)), 1, 1, np.ones((1, 5)), 10, 13, 1, 0.01,
                   np.eye(3), np.ones(3), np.zeros((0, 0)), 3, 0.05, np.eye(3), np.ones((1, 3)), np.ones((1, 4)), e3,
                   e3, np.ones(1, dtype=np.int64), np.zeros((1, 1, 3, 3)), np.zeros((1, 2)), 0.01, 1e6)
    members, shared = packed
    z = np.zeros(1, dtype=np.int64)
    _segment(x, *members, np.full((1, 1, 4), 0.5), np.zeros(1, dtype=bool), np.zeros((1, 3)), np.empty((1, 1, 20)),
             np.empty((1, 1, 3)), np.empty((1, 1, 4)), np.empty((1, 1, 3)), np.full(1, -1, dtype=np.int64),
             np.zeros(1, dtype=np.int64), np.zeros((1, 1, N_ACC)), np.zeros((1, 1, 5)), 1, 0, np.zeros(1, dtype=np.int64),
             1, shared, (1, z, np.zeros((1, N_PAR)), z, z, z, z))


@kernel
def _measure_estimate(q, ob1, ob2, nu, noise_model, beta, obs, og, qm, w_est, inj, qt, v3, M, LU):
    """The stage's measured attitude ``qm`` and, with an observer, its rate estimate ``w_est``
    and (finite_time_velocity) injection ``inj`` (``Simulation._measure``)."""
    if noise_model > 0:
        attitude_noise_into(1.0 if noise_model == 2 else 0.0, beta, q, nu, qm, v3, qt)
    else:
        for i in range(4):
            qm[i] = q[i]
    if obs == 1:  # ob1, ob2 = q̂, ω̂
        quat_error_into(qm, ob1, qt)
        injection_into(qt, og[3], og[1], 2.0 * og[4] - 1.0, inj)
        for i in range(3):
            w_est[i] = ob2[i]
    elif obs == 2:  # ob1, ob2 = x̂1, x̂2
        ref23_rate_into(qm, ob2, w_est, M, LU)


@kernel
def _command(law, law_h, qm, w, qr, wr, g, J, h_w, inj, zero3, out, qe, V, Ms):
    if law == 0:
        quaternion_pd_into(qm, w, qr, wr, g[0], g[1], out, qe)
    elif law == 1:
        mrp_feedback_into(qm, w, qr, wr, g[0], g[1], out, qe)
    elif law == 2:
        finite_time_output_feedback_into(qm, w, qr, wr, g[0], g[1], g[2], J, h_w if law_h else zero3, inj, out, qe,
                                         V[0], V[1])
    else:
        ref23_standin_into(qm, w, qr, wr, g[0], g[1], g[2], J, h_w, out, qe, V, Ms)


@kernel
def _derivative(X, K, qm, u, t, cfg, P, S):
    """ẋ of one member (state blocks ``X``, derivative blocks ``K``) under command ``u`` at
    time ``t``: the actuator chain (allocation, saturation, lag, distribution; as
    ``ActuatorChain``), the disturbance, the wheeled body and the observer on the measured
    attitude ``qm`` and the delivered body torque. Calls take the arguments grouped in
    tuples: an inlined call with more than 30 arguments does not compile."""
    q, w, Om, lag, ob1, ob2 = X
    dq, dw, dOm, dlag, dob1, dob2 = K
    noise_model, beta, obs, law, law_h, n_ch, T = cfg
    A, lim, D, G, Jw, fr, J, J_inv, d_kind, d_par, d_time, og, g, qr, wr = P
    w_est, inj, zero3, dem, tau, u_p, d, tb, h_w, qt, v3, V, Ms, LU = S
    for i in range(n_ch):
        if A.shape[0] > 0:
            c = 0.0
            for j in range(3):
                c += A[i, j] * u[j]
        else:
            c = u[i]
        dem[i] = clip_scalar(c, lim[i]) if lim.shape[0] > 0 else c
    for i in range(n_ch):
        tau[i] = lag[i] if T > 0.0 else dem[i]
    if D.shape[0] > 0:
        matvec_into(D, tau, u_p)
    else:
        for i in range(n_ch):
            u_p[i] = tau[i]
    disturbance_into(d_kind, d_par, d_time, t, d, v3)
    wheeled_body_derivative_into(q, w, Om, u_p, d, G, Jw, fr, J, J_inv, dq, dw, dOm, h_w, v3)
    if T > 0.0:
        for i in range(n_ch):
            dlag[i] = (dem[i] - lag[i]) / T  # ActuatorChain.lag_derivative
    if obs > 0:
        matvec_into(G, u_p, tb)  # the delivered body torque (control_signals' "torque")
        if obs == 1:
            observer_derivative_into(ob1, ob2, qm, tb, h_w, J, J_inv, og, dob1, dob2, qt, v3)
        else:
            ref23_observer_derivative_into(qm, ob1, ob2, tb, h_w, J, J_inv, og, dob1, dob2, V, Ms)


@kernel
def _signal_row(q, w, qr, us, tau, n_ch, u_p, G, w_est, qe, tb, row):
    """The signals the metrics may sample, at the step's start (stage 1), into ``row`` (laid
    out as :func:`metric_row`): the head of
    :func:`~sim_core.loops.loop_metrics.attitude_row_into` with the body torque ``G u_p``
    (into ``tb``) and the delivered channels ``tau``, then ω - ω̂."""
    matvec_into(G, u_p, tb)
    attitude_row_into(q, w, qr, us, tau, n_ch, tb, qe, row)
    for i in range(3):
        row[13 + n_ch + i] = w[i] - w_est[i]


@kernel
def _views(v, m, o_lag, n_ch, o_obs, n_ob1, n_ob, nolag):
    """The blocks of a state-sized vector: q, ω, Ω, lag (or ``nolag``), observer 1 and 2."""
    lag = v[o_lag:o_lag + n_ch] if o_lag >= 0 else nolag
    return v[0:4], v[4:7], v[7:7 + m], lag, v[o_obs:o_obs + n_ob1], v[o_obs + n_ob1:o_obs + n_ob]


@kernel
def _stage(X, K, t, cmd, nu, us, w_c, inj_c, qm, cfg, P, S):
    """One RK4 stage at the state viewed as ``X`` and time ``t``: measure, estimate, the
    command when ``cmd`` (into ``us``), the derivative into ``K``."""
    q, w, Om, lag, ob1, ob2 = X
    noise_model, beta, obs, law, law_h, n_ch, T = cfg
    A, lim, D, G, Jw, fr, J, J_inv, d_kind, d_par, d_time, og, g, qr, wr = P
    w_est, inj, zero3, dem, tau, u_p, d, tb, h_w, qt, v3, V, Ms, LU = S
    _measure_estimate(q, ob1, ob2, nu, noise_model, beta, obs, og, qm, w_est, inj, qt, v3, Ms[0], LU)
    if cmd:
        wheel_momentum_into(G, Jw, Om, h_w)
        _command(law, law_h, qm, w_c, qr, wr, g, J, h_w, inj_c, zero3, us, qt, V, Ms)
    _derivative(X, K, qm, us, t, cfg, P, S)


@entry
def wheeled_spacecraft_segment(x, n, k0, ctrl_every, law, law_h, gains, q_ref, w_ref, obs, obs_on, obs_gains, o_lag,
                               o_obs, noise_model, beta, noise_u, noise_idx, A, lim, D, n_ch, T, G, Jw, friction, J,
                               J_inv, d_kind, d_par, d_time, h, limit, frozen, u_held, rec_every, rec_x, rec_u, rec_q,
                               rec_d, div_step, div_col, m_every, kinds, pars, m_off, m_len, m_mode, m_comp, acc, p_acc):
    """``n`` RK4 steps from step ``k0`` for every member of ``x`` (B, n_x), in place; every
    ``m_every``-th step (0: never) each metric of ``kinds`` takes its stage-1 sample into
    ``acc`` (:func:`sim_core.streaming_metrics.metric_sample`) and each Euler-angle path of
    ``p_acc`` its angles (:func:`~sim_core.streaming_metrics.path_sample`). Views are taken
    outside the step loop: a slice in the loop costs more than the step's math."""
    B, NX = x.shape[0], x.shape[1]
    m = G.shape[1]
    n_ob = 7 if obs == 1 else (6 if obs == 2 else 0)
    n_ob1 = 4 if obs == 1 else (3 if obs == 2 else 0)
    xs = np.empty(NX)  # the stage's state
    xn = np.empty(NX)
    ks = np.empty((4, NX))
    qm, w_est, inj, zero3, u = np.empty(4), np.empty(3), np.zeros(3), np.zeros(3), np.empty(3)
    S = (w_est, inj, zero3, np.empty(max(n_ch, 1)), np.empty(max(n_ch, 1)), np.empty(max(m, n_ch, 1)), np.empty(3),
         np.empty(3), np.empty(3), np.empty(4), np.empty(3), np.empty((5, 3)), np.empty((3, 3, 3)), np.empty((3, 3)))
    d = S[6]
    tau_s, u_p = S[4], S[5]
    M_m, P_m = kinds.shape[0], p_acc.shape[1]
    row = np.empty(16 + max(n_ch, 1))
    tb_m = np.empty(3)
    qe = np.empty(4)
    e3 = np.empty(3)
    nolag = np.empty(0)
    X = _views(xs, m, o_lag, n_ch, o_obs, n_ob1, n_ob, nolag)
    k1, k2, k3, k4 = ks[0], ks[1], ks[2], ks[3]
    KS = (_views(k1, m, o_lag, n_ch, o_obs, n_ob1, n_ob, nolag), _views(k2, m, o_lag, n_ch, o_obs, n_ob1, n_ob, nolag),
          _views(k3, m, o_lag, n_ch, o_obs, n_ob1, n_ob, nolag), _views(k4, m, o_lag, n_ch, o_obs, n_ob1, n_ob, nolag))
    qn, qhn = xn[0:4], xn[o_obs:o_obs + 4]
    sampled = ctrl_every > 0
    cont = not sampled
    inj_c = inj if obs == 1 and obs_on != 0 else zero3
    w_c = w_est if obs > 0 and obs_on != 0 else X[1]
    half = 0.5 * h
    sixth = h / 6.0
    for b in range(B):
        xb = x[b]
        cfg = (noise_model, beta, obs, law, law_h, n_ch, T)
        P = (A, lim, D, G, Jw[b], friction[b], J[b], J_inv[b], d_kind, d_par[b], d_time, obs_gains[b], gains[b], q_ref[b],
             w_ref[b])
        us = u_held[b] if sampled else u
        r = 0
        for j in range(n):
            k = k0 + j
            t = k * h
            nu = noise_u[b, noise_idx[j]]
            for s in range(4):  # RK4 (same stage order and sums as sim_core.integrators.rk4)
                if s == 0:
                    for i in range(NX):
                        xs[i] = xb[i]
                elif s < 3:
                    kp = ks[s - 1]
                    for i in range(NX):
                        xs[i] = xb[i] + half * kp[i]
                else:
                    for i in range(NX):
                        xs[i] = xb[i] + h * k3[i]
                ts = t if s == 0 else (t + half if s < 3 else t + h)
                _stage(X, KS[s], ts, cont or (s == 0 and k % ctrl_every == 0), nu, us, w_c, inj_c, qm, cfg, P, S)
                if s == 0 and m_every > 0 and k % m_every == 0:
                    _signal_row(X[0], X[1], q_ref[b], us, tau_s, n_ch, u_p, G, w_est, qe, tb_m, row)
                    for mm in range(M_m):
                        y = reduce_row(row, m_off[mm], m_len[mm], m_mode[mm], m_comp[mm])
                        metric_sample(kinds[mm], pars, acc[b], mm, y, t)
                    if P_m > 0:
                        euler321_into(X[0], e3)
                        for pp in range(P_m):
                            path_sample(True, p_acc[b, pp], e3)
                if s == 0:
                    if rec_every > 0 and k % rec_every == 0:
                        for i in range(NX):
                            rec_x[b, r, i] = xb[i]
                        for i in range(3):
                            rec_u[b, r, i] = us[i]
                            rec_d[b, r, i] = d[i]
                        for i in range(4):
                            rec_q[b, r, i] = qm[i]
                        r += 1
                    if frozen[b]:
                        break
            if frozen[b]:
                continue
            for i in range(NX):
                xn[i] = rk4_sum(xb[i], k1[i], k2[i], k3[i], k4[i], sixth)
            quat_normalize_into(qn, qn)
            if obs == 1:
                quat_normalize_into(qhn, qhn)
            bad = first_out_of_range(xn, NX, limit)
            if bad >= 0:
                frozen[b] = True
                div_step[b] = k
                div_col[b] = bad
                continue
            for i in range(NX):
                xb[i] = xn[i]
