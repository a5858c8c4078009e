"""The compiled closed loop of the quadrotor attitude plant (seed-001, Xuan-Mung et al. 2025):
a segment of steps, for every member, in machine code.

:mod:`sim_core.compiled_loop` hands this module the segments of a covered scenario;
:func:`quadrotor_attitude_segment` runs them. Per member and step it does what the Python
loop does, with the same kernels the components' batched functions call::

    Θ̇ = W(Θ) ω,  d̂ or d̃ from the observer's states       (meas, with the estimate when it is on)
    u     = law(Θ, ω, Θ̇, d̂; gains)         held over control_period (sampled mode) or per stage
    c     = sat(A u),  u_p = D c,  τ = M u_p  the actuator chain (no faults or lag), the rotor mixer
    ẋ     = [plant(τ, d), observer(meas, τ), the active law's filter state ν̂1]
    x⁺    = RK4(x, h), divergence check (the member freezes, as in Python)

Members step in blocks of :data:`MEMBER_BLOCK`, in lockstep: at each stage every member's
state and measurement, then the constrained law once for the whole block's axes (24 lanes,
which LLVM evaluates four at a time;
:func:`~sim_core.controllers.constrained_backstepping.constrained_backstepping_lanes`; a
member at a time when the block's members differ in the law's scalar gains), then every
member's derivative. The law's lanes are a C function of their own (:func:`law_lanes`),
which the segment kernel calls through its address: compiled once, not at each call site.
The sines and cosines of the block's angles are lanes too (:func:`_block_trig`). A member's
numbers do not depend on the members stepped with it. The
loop writes the state and the stage-1 command at every recording step; :func:`advance`
rebuilds the stage-1 signals of those steps from them with the components' own batched
functions (:func:`recorded_aux`). It samples the metrics itself (:func:`metric_row`: Θ, Θ̇,
ω, Θ - Θ_r, the body torque, the command, the constrained law's filter error and virtual
rate, the channels and rotor thrusts, at each metric step's stage 1; overshoot and crossing
too), so a run keeps only what it is asked to; a metric of another signal (the observer's
estimate error) makes the run feed every metric from the recorded blocks instead.

Covered: the quadrotor_attitude plant (rotors or torque input); the active law one of
:data:`LAWS`; the finite-time disturbance observer (exact or filtered η̇2, switched on or
off) or none; allocation, saturation and distribution; constant disturbance terms; RK4.
Anything else (or a live switch that turns it on) runs the Python loop, and
:func:`not_covered` says why: a sensor model, an enabled fault, an actuator lag, a
time-varying disturbance term, another integrator.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numba import carray, cfunc, njit
from numba import types as nbt

from sim_core.controllers._euler_torque import EXACT, INVERT, PLAIN, WITH_ESTIMATE, euler_torque_into
from sim_core.controllers.constrained_backstepping import (
    C1,
    C2,
    LANE_GROUP,
    N_LANE_ROWS,
    TERMS,
    constrained_backstepping_lanes,
    set_lanes,
)
from sim_core.controllers.fast_finite_time_filter import RULES
from sim_core.controllers.quadrotor_backstepping import quadrotor_backstepping_into
from sim_core.controllers.quadrotor_pd import quadrotor_pd_into
from sim_core.disturbances.time_functions import Constant
from sim_core.math.compiled import kernel
from sim_core.math.functions import clip_scalar
from sim_core.math.lane_elementary import sin_cos_lanes
from sim_core.observers.finite_time_disturbance import filtered_estimate_scalar, filtered_rates_scalar, rho_scalar
from sim_core.plants.quadrotor_attitude import (
    N_TRIG,
    euler_rate_matrix_of,
    euler_trig_ratios_into,
    gyroscopic_into,
    mat3vec_into,
    quadrotor_derivative_into,
)
from sim_core.loops import Segment
from sim_core.loops.loop_metrics import excursion_inputs, in_loop, sample_row, stream_inputs
from sim_core.loops.divergence import first_out_of_range
from sim_core.loops.member_split import run_split
from sim_core.streaming_metrics import N_ACC, N_EXC, N_PAR, MetricStream

if TYPE_CHECKING:
    from sim_core.simulation import Simulation

#: the plant kind this loop integrates (the dispatcher asks only this module about it)
PLANT = "quadrotor_attitude"
#: laws with a kernel, by the code the compiled loop dispatches on
LAWS: dict[str, int] = {"constrained_backstepping": 0, "quadrotor_pd": 1, "quadrotor_backstepping": 2}
CONSTRAINED, PD, BACKSTEPPING = 0, 1, 2
#: the observer's state blocks, in the order the kernel takes their offsets
OBSERVER_BLOCKS = {1: ("eta_e1", "eta_e2"), 2: ("xa", "xa_dot", "eta_hat1", "eta_hat2", "z")}
NO_OBSERVER, EXACT_OBSERVER, FILTERED_OBSERVER = 0, 1, 2
#: member-steps below which a segment runs in the calling thread only
_SPLIT_WORK = 4096


def not_covered(sim: "Simulation") -> str | None:
    """Why ``sim`` in its current switch state cannot run compiled (None: it can)."""
    law = sim.controllers[sim.active]
    if sim.method != "rk4":
        return f"integrator {sim.method}"
    if law.kind not in LAWS:
        return f"controller {law.kind}"
    for c in sim.controllers.values():
        if c.state_shapes() and c.kind != "constrained_backstepping":
            return f"controller {c.kind} with states"
    if sim.observer is not None and sim.observer.kind != "finite_time_disturbance":
        return f"observer {sim.observer.kind}"
    if sim.att_noise is not None or sim.gyro is not None:
        return "a sensor model"
    if any(sim.faults.enabled):
        return "an enabled fault"
    if sim.chain.T > 0:
        return "an actuator lag"
    if sim.disturbance.enabled:
        for term in sim.disturbance.terms:
            if not isinstance(term, Constant):
                return f"disturbance term {term.kind}"
    return None


def metric_row(sim: "Simulation") -> dict[str, tuple[int, int]]:
    """The signals the loop computes itself for in-loop metrics: where each sits in its
    signal row (:func:`_signal_row`), offset and length (the filter error and virtual rate
    only under the constrained law, the rotor thrusts only with a rotor mixer)."""
    n_ch = sim.chain.channel_shape[-1]
    row = {"euler": (0, 3), "euler_rate": (3, 3), "omega": (6, 3), "euler_error": (9, 3), "torque": (12, 3),
           "command": (15, 3), "actuator_output": (ROW_HEAD, n_ch), "actuator_before_faults": (ROW_HEAD, n_ch)}
    if sim.controllers[sim.active].kind == "constrained_backstepping":
        row["filter_error"], row["virtual_rate"] = (18, 3), (21, 3)
    if sim.plant.M is not None:
        row["rotor_thrust"] = (ROW_HEAD + n_ch, sim.plant.M.shape[1])
    return row


def metrics_in_loop(sim: "Simulation", stream: MetricStream) -> bool:
    """Whether every metric of ``stream`` is one this loop samples itself (overshoot and
    crossing included)."""
    return in_loop(stream, metric_row(sim), excursions=True)


def advance(sim: "Simulation", n: int, record: bool) -> Segment:
    """Run ``n`` steps of ``sim`` compiled; with ``record``, return the recording steps'
    indices and their stage-1 signals (:func:`recorded_aux`)."""
    return _advance(sim, n, sim.record_every if record else 0, None)


def advance_with_metrics(sim: "Simulation", n: int, keep_every: int, stream: MetricStream) -> Segment:
    """Run ``n`` steps, sampling ``stream``'s metrics every ``record_every``-th step inside the
    loop and keeping every ``keep_every``-th step's stage-1 signals."""
    return _advance(sim, n, keep_every, stream)


def _advance(sim: "Simulation", n: int, rec_every: int, stream: MetricStream | None) -> Segment:
    B = sim.B
    law = sim.controllers[sim.active]
    code = LAWS[law.kind]
    if code == CONSTRAINED:
        gains, rule = law.kernel_gains(), RULES[law.chi3_rule]
        nu_at = sim.layout.slices[f"controller.{sim.active}.nu_hat"].start
    else:
        gains, rule, nu_at = np.stack([law.gains[g] for g in law.kernel_gains], axis=1), 0, -1
    obs = sim.observer
    if obs is None:
        obs_kind, obs_at, obs_par = NO_OBSERVER, np.zeros(0, dtype=np.int64), np.zeros((B, 0))
    else:
        obs_kind = EXACT_OBSERVER if obs.exact else FILTERED_OBSERVER
        obs_at = np.array([sim.layout.slices[f"observer.{k}"].start for k in OBSERVER_BLOCKS[obs_kind]], dtype=np.int64)
        obs_par = np.concatenate([np.broadcast_to(v, (B, 1)) for v in obs.gains(np.zeros((B, 3)))], axis=1)
    chain = sim.chain
    n_ch = chain.channel_shape[-1]
    A = chain.A if chain.A is not None else np.zeros((0, 0))
    D = chain.D if chain.D is not None else np.zeros((0, 0))
    lim = np.broadcast_to(chain.limit, (n_ch,)).astype(float) if chain.limit is not None else np.zeros(0)
    M = sim.plant.M if sim.plant.M is not None else np.zeros((0, 0))
    d = np.array(sim.disturbance(sim.t), dtype=float)  # constant terms only (not_covered)
    inputs = (gains, sim.ref["euler"], sim.plant.Jd, d, obs_par)
    shared = (sim.k, sim.ctrl_every or 0, code, rule, nu_at, M, A, lim, D, n_ch, obs_kind, int(sim.observer_on),
              obs_at, sim.h, float(sim.limit), rec_every)
    row = metric_row(sim)
    acc, codes = stream_inputs(stream, B, row, sim.record_every)
    e_acc, e_off, e_len, e_base = excursion_inputs(stream, B, row)
    start = (acc.copy(), e_acc.copy())
    metrics = ((acc, e_acc), (*codes, e_off, e_len, e_base))
    run = _run(sim, n, inputs, shared, metrics)
    if run["frozen"].all() and run["div_step"].max() + 1 < sim.k + n:
        # the last running member diverged before the segment's end: the run loop stops
        # stepping there (its remaining recordings repeat the frozen signals), so the segment
        # ends there too; a rerun of that many steps is exact (nothing else changed), from
        # the metrics' accumulators as they were (it samples the same steps again)
        n = int(run["div_step"].max()) + 1 - sim.k
        acc[...], e_acc[...] = start
        run = _run(sim, n, inputs, shared, metrics)
    div_step, div_col = run["div_step"], run["div_col"]
    # a member diverges at the Python loop's t + h of the step that starts at t = k h
    diverged = [(int(b), int(div_col[b]), float(div_step[b] * sim.h + sim.h)) for b in np.flatnonzero(div_step >= 0)]
    steps = np.arange(sim.k, sim.k + n)
    if not rec_every:
        return Segment(n, run["x"], run["frozen"], {"u_cmd": run["u_held"]}, diverged)
    return Segment(n, run["x"], run["frozen"], {"u_cmd": run["u_held"]}, diverged,
                   steps[steps % rec_every == 0], recorded_aux(sim, run["rec_x"], run["rec_u"], d))


def _run(sim: "Simulation", n: int, inputs: tuple, shared: tuple, metrics: tuple) -> dict:
    """``n`` steps of the segment from ``sim``'s current state into new arrays (``sim`` is
    left as it was): the state, held command, frozen flags, divergences and recordings; the
    metrics' accumulators ``metrics[0]`` are updated in place."""
    B = sim.B
    rec_every = shared[-1]
    R = sum(1 for k in range(sim.k, sim.k + n) if k % rec_every == 0) if rec_every else 0
    out = {"x": np.array(sim.x, order="C"),  # a new array, as a Python step makes: callers may hold views of the old
           "u_held": (np.zeros((B, 3)) if sim._held["u_cmd"] is None
                      else np.array(sim._held["u_cmd"], dtype=float, order="C")), "frozen": sim.frozen.copy(),
           "div_step": np.full(B, -1, dtype=np.int64), "div_col": np.zeros(B, dtype=np.int64),
           "rec_x": np.empty((B, R, sim.x.shape[1])), "rec_u": np.empty((B, R, 3))}
    per_member = (out["x"], *inputs, out["frozen"], out["u_held"], out["rec_x"], out["rec_u"], out["div_step"],
                  out["div_col"], *metrics[0])
    run_split(_segment, B, B * n >= _SPLIT_WORK, per_member, (n, *shared, metrics[1]))
    return out


def recorded_aux(sim: "Simulation", X: np.ndarray, U: np.ndarray, d: np.ndarray) -> dict:
    """The stage-1 signals of compiled recordings, as :meth:`Simulation._deriv` builds them:
    states ``X`` (B, R, n_x) and commands ``U`` (B, R, 3) on a time axis after the member
    axis, the (constant) disturbance ``d`` (B, 3); no sensor model, lag or active fault."""
    plant_s, _, obs_s, ctrl_s = sim._split(X)
    truth = sim.plant.truth(plant_s)
    meas = dict(truth)
    d_rec = np.broadcast_to(d[:, None, :], X.shape[:2] + d.shape[1:])
    est = {}
    if sim.observer is not None:
        est = sim.observer.estimate(obs_s, meas)
        if sim.observer_on:
            meas.update(est)
            if sim.observer.needs_true_disturbance:
                meas["disturbance_true"] = d_rec
    demand = sim.chain.channels(U)
    return {"truth": truth, "meas": meas, "est": est, "command": U, "delivered": demand, "before_faults": demand,
            "u_plant": sim.chain.to_plant(demand), "disturbance": d_rec, "controller_states": ctrl_s[sim.active]}


def _segment(x, gains, ref, Jd, d, obs_par, frozen, u_held, rec_x, rec_u, div_step, div_col, acc, e_acc,
             n, k0, ctrl_every, law, rule, nu_at, M, A, lim, D, n_ch, obs_kind, obs_on, obs_at, h, limit,
             rec_every, metrics) -> None:
    """Call :func:`quadrotor_attitude_segment` with its one signature: C-contiguous float64
    arrays (``x``, ``u_held``, the recordings and the metrics' accumulators ``acc`` and
    ``e_acc`` are written in place and made so by the caller), boolean ``frozen``, int64
    index arrays, Python floats, and the segment's scratch arrays, allocated here (the kernel
    runs without numba's reference counting, so it allocates nothing). One signature means
    the kernel cache holds every version the lab calls, compiled once under its lock
    (:func:`warm`), and no process ever compiles it outside that lock."""
    m_every, kinds, pars, m_off, m_len, m_mode, m_comp, e_off, e_len, e_base = metrics
    f = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
    i64 = lambda a: np.ascontiguousarray(a, dtype=np.int64)  # noqa: E731
    opts = np.array([n, k0, ctrl_every, law, rule, nu_at, n_ch, obs_kind, obs_on, rec_every, m_every], dtype=np.int64)
    width = max(x.shape[1], n_ch, D.shape[0], 1)
    n_in = D.shape[0] if D.shape[0] > 0 else n_ch
    nb = MEMBER_BLOCK
    lanes = np.zeros((N_LANE_ROWS, 3 * nb))
    lanes[C1], lanes[C2] = 1.0, 1.0  # lanes no member fills compute on harmless values
    from numba.core.caching import NullCache

    lanes_f = law_lanes(not isinstance(getattr(quadrotor_attitude_segment, "_cache", None), NullCache))
    quadrotor_attitude_segment(lanes_f, x, opts, f(gains), f(ref), f(Jd), f(M), f(A), f(lim), f(D), f(d), i64(obs_at),
                               f(obs_par), float(h), float(limit), frozen, u_held, rec_x, rec_u, div_step, div_col,
                               np.zeros((nb, 2, 3, 3)), np.zeros((nb, N_VEC3, N_TRIG)), np.zeros((nb, N_ROWS, width)),
                               np.zeros(ROW_HEAD + n_ch + n_in), lanes,
                               np.zeros((len(TERMS), 3 * nb)), np.zeros((3, 2 * nb)), i64(kinds), f(pars), acc,
                               i64(m_off), i64(m_len),
                               i64(m_mode), i64(m_comp), e_acc, i64(e_off), i64(e_len), i64(e_base))


def warm() -> None:
    """Compile (or load) the segment kernel by calling it once on one member at rest."""
    x = np.zeros((1, 9))
    none = np.zeros(0, dtype=np.int64)
    _segment(x, np.ones((1, 14)), np.zeros((1, 3)), np.ones((1, 3)), np.zeros((1, 3)), np.ones((1, 8)),
             np.zeros(1, dtype=bool), np.zeros((1, 3)), np.empty((1, 1, 9)), np.empty((1, 1, 3)),
             np.full(1, -1, dtype=np.int64), np.zeros(1, dtype=np.int64), np.zeros((1, 0, N_ACC)),
             np.zeros((1, 0, N_EXC)), 1, 0, 0, CONSTRAINED, 0, 6, np.zeros((0, 0)), np.zeros((0, 0)), np.zeros(0),
             np.zeros((0, 0)), 3, NO_OBSERVER, 0, none, 1e-3, 1e6, 1,
             (1, none, np.zeros((0, N_PAR)), none, none, none, none, none, none, none))


#: members stepped together: the constrained law's lanes are their axes (three each), so a
#: block of eight fills three passes of the vectorised loop (LANE_GROUP lanes each)
MEMBER_BLOCK = 8
#: rows of a member's vector scratch (:data:`N_TRIG` values each): 11 unused (the law's terms
#: are in the block's lanes array), then Θ̇, g(ω), the estimate, two for the torque mapping,
#: the body torque, the stage command (3 values each) and the sines and cosines of Θ with
#: their ratios (:func:`euler_trig_into`)
N_VEC3 = 19
#: rows of the state-sized scratch: the 4 stage derivatives, the stage state, the new
#: state, the channels and the plant input
N_ROWS = 8
#: where the signal row's channels start (:func:`metric_row`, :func:`_signal_row`): after Θ,
#: Θ̇, ω, Θ - Θ_r, τ, the command, the filter error and the virtual rate (3 values each)
ROW_HEAD = 24

#: the segment kernel is compiled without numba's reference counting (NRT): every array it
#: touches comes from its caller, and the views it passes to the inlined kernels then cost
#: nothing (with NRT, their atomic reference counts took most of a step's time)
segment_kernel = njit(cache=True, error_model="numpy", nogil=True, _nrt=False)


@kernel
def _command(law, mode, theta, w, trig, x2, g, ref, Jd, d, est, T, out, M3, rhs, wdot):
    """One member's command into ``out`` (``est``: the observer's d̂ or d̃, read as
    ``mode`` says; ``T``: the member's columns of the law's terms, which the constrained law's
    lanes filled, and whose last row receives the backstepping baseline's Euler
    acceleration)."""
    if law == PD:
        quadrotor_pd_into(theta, w, ref, Jd, g[0], g[1], out)
        return
    accel = T[10]
    if law == BACKSTEPPING:
        quadrotor_backstepping_into(theta, x2, ref, g[0], g[1], accel)
    euler_torque_into(mode, w, Jd, accel, trig, x2, est, est, d, out, M3, rhs, wdot)


def _law_lanes_c(n, Lp, w, gp, n_gains, rule, Tp):  # pragma: no cover (compiled)
    # lanes from 0: with a first lane known only at run time, numba's negative-index wrap
    # made the lanes' addresses look non-consecutive to LLVM, which left the loop scalar
    constrained_backstepping_lanes(0, n, carray(Lp, (N_LANE_ROWS, w)), carray(gp, n_gains), rule,
                                   carray(Tp, (len(TERMS), w)))


#: the C signature of the law's lanes: ``n`` lanes from the address of the first in a lanes
#: array of row length ``w``, the scalar gains (address, count), the χ3 rule, and the address
#: of the same first lane in the terms' array (row length ``w`` too)
LAW_LANES_SIG = nbt.void(nbt.int64, nbt.CPointer(nbt.float64), nbt.int64, nbt.CPointer(nbt.float64), nbt.int64,
                         nbt.int64, nbt.CPointer(nbt.float64))
_law_lanes: dict[bool, object] = {}


def law_lanes(cache: bool = True):
    """The constrained law's lanes as a C function of their own, which the segment kernel calls
    through its address: LLVM compiles (and vectorises) them once, instead of once at each of
    the loop's call sites, which took the loop's build from 34-54 s to 335 s. Compiled the
    first time it is asked for (under the loop's build lock, :func:`warm`), in memory only
    when ``cache`` is false."""
    if cache not in _law_lanes:
        _law_lanes[cache] = cfunc(LAW_LANES_SIG, cache=cache, error_model="numpy", nogil=True)(_law_lanes_c)
    return _law_lanes[cache]


@kernel
def _block_law(lanes, L, TL, gains, b0, nb, same_gains, rule):
    """The constrained law for the ``nb`` members from ``b0`` whose axes are in ``L``, by the
    C function ``lanes`` (:func:`law_lanes`): one call over all their lanes (rounded up to a
    whole :data:`LANE_GROUP`) when they share their scalar gains, else one call a member."""
    w = L.shape[1]
    if same_gains:
        n = min(w, (3 * nb + LANE_GROUP - 1) // LANE_GROUP * LANE_GROUP)
        lanes(n, L.ctypes, w, gains[b0].ctypes, gains.shape[1], rule, TL.ctypes)
    else:
        for m in range(nb):
            lanes(3, L[:, 3 * m:].ctypes, w, gains[b0 + m].ctypes, gains.shape[1], rule, TL[:, 3 * m:].ctypes)


@kernel
def _block_trig(AN, nb, vecs):
    """The sines and cosines of the ``nb`` block members' φ and θ (row 0 of ``AN``, lanes 2m
    and 2m + 1 for member m) in one vectorised pass (:func:`sin_cos_lanes`), and their
    ratios, into each member's trig scratch ``vecs[m, 18]``: the values of
    :func:`euler_trig_into`. The members' divisions are independent of each other here,
    off the chains of dependent operations that follow."""
    sin_cos_lanes(2 * nb, AN[0], AN[1], AN[2])
    for m in range(nb):
        t = vecs[m, 18]
        t[0], t[1], t[2], t[3] = AN[1, 2 * m], AN[2, 2 * m], AN[1, 2 * m + 1], AN[2, 2 * m + 1]
        euler_trig_ratios_into(t)


@kernel
def _measure(xs, Jd, obs_kind, obs_at, par, trig, W, x2, gyro, est):
    """W(Θ), Θ̇ and the observer's estimate (d̂ for the filtered η̇2, d̃ for the exact one) of
    one member at state ``xs``, from the sines and cosines of its Θ in ``trig``
    (:func:`_block_trig`)."""
    euler_rate_matrix_of(trig, W)
    mat3vec_into(W, xs[3:6], x2)
    if obs_kind == FILTERED_OBSERVER:
        gyroscopic_into(xs[3:6], Jd, gyro)
        xa_dot, eta_hat2, z = obs_at[1], obs_at[3], obs_at[4]
        for i in range(3):
            est[i] = filtered_estimate_scalar(x2[i], xs[xa_dot + i], xs[z + i], xs[eta_hat2 + i], gyro[i], par[0],
                                              par[1])
    elif obs_kind == EXACT_OBSERVER:
        for i in range(3):
            est[i] = par[0] * xs[obs_at[1] + i]


@kernel
def _measure_into_lanes(xs, law, nu_at, g, ref, Jd, obs_kind, obs_at, par, mats, vecs, L, at):
    """:func:`_measure` of one member at ``xs`` into its scratch, and, under the constrained
    law, its three axes into lanes ``at`` … ``at + 2`` of ``L``."""
    _measure(xs, Jd, obs_kind, obs_at, par, vecs[18], mats[0], vecs[11], vecs[12], vecs[13])
    if law == CONSTRAINED:
        set_lanes(xs[0:3], vecs[11], ref, xs[nu_at:nu_at + 3], g, L, at)


@kernel
def _derivative(xs, u, law, nu_at, mode, sampled, g, ref, Jd, d, M, A, lim, D, n_ch, obs_kind, obs_at, par, T,
                mats, vecs, rows, dx):
    """ẋ of one member at state ``xs`` into ``dx``, after :func:`_measure_into_lanes` and the
    law's lanes (``T``: the member's columns of their terms); the command (computed here
    unless ``sampled``, else ``u`` as given) into ``u``. Mirrors :meth:`Simulation._deriv`."""
    W, M3 = mats[0], mats[1]
    x2, gyro, est, rhs, wdot, tau = vecs[11], vecs[12], vecs[13], vecs[14], vecs[15], vecs[16]
    trig = vecs[18]
    ch, up = rows[6], rows[7]
    if not sampled:
        _command(law, mode, xs[0:3], xs[3:6], trig, x2, g, ref, Jd, d, est, T, u, M3, rhs, wdot)
    # the actuator chain: channels sat(A u), plant input D c, body torque M u_p
    for i in range(n_ch):
        if A.shape[0] > 0:
            c = 0.0
            for j in range(3):
                c += A[i, j] * u[j]
        else:
            c = u[i]
        ch[i] = clip_scalar(c, lim[i]) if lim.shape[0] > 0 else c
    n_in = D.shape[0] if D.shape[0] > 0 else n_ch
    for i in range(n_in):
        if D.shape[0] > 0:
            s = 0.0
            for j in range(n_ch):
                s += D[i, j] * ch[j]
            up[i] = s
        else:
            up[i] = ch[i]
    for i in range(3):
        if M.shape[0] > 0:
            s = 0.0
            for j in range(M.shape[1]):
                s += M[i, j] * up[j]
            tau[i] = s
        else:
            tau[i] = up[i]
    for i in range(dx.shape[0]):
        dx[i] = 0.0  # states of an inactive law stay where they are
    quadrotor_derivative_into(W, xs[3:6], tau, Jd, d, dx[0:3], dx[3:6])
    if obs_kind == EXACT_OBSERVER:
        e1, e2 = obs_at[0], obs_at[1]
        for i in range(3):
            dx[e1 + i] = xs[e2 + i]
            dx[e2 + i] = -rho_scalar(xs[e1 + i], xs[e2 + i], par[2], par[3], par[4], par[5], par[6], par[7])
    elif obs_kind == FILTERED_OBSERVER:
        xa, xa_dot, eta_hat1, eta_hat2, z = obs_at[0], obs_at[1], obs_at[2], obs_at[3], obs_at[4]
        for i in range(3):
            xa_ddot, eta_hat2_dot, z_dot = filtered_rates_scalar(
                xs[i], x2[i], xs[xa + i], xs[xa_dot + i], xs[eta_hat1 + i], xs[eta_hat2 + i], xs[z + i], tau[i], Jd[i],
                par[0], par[1], par[2], par[3], par[4], par[5], par[6], par[7])
            dx[xa + i] = xs[xa_dot + i]
            dx[xa_dot + i] = xa_ddot
            dx[eta_hat1 + i] = xs[eta_hat2 + i]
            dx[eta_hat2 + i] = eta_hat2_dot
            dx[z + i] = z_dot
    if law == CONSTRAINED:
        for i in range(3):
            dx[nu_at + i] = T[8, i]


@kernel
def _signal_row(xs, x2, ref, tau, u, T, ch, up, n_ch, n_in, row):
    """The signals the metrics may sample, at the step's start (stage 1, state ``xs``, after
    :func:`_derivative` filled its scratch), into ``row`` (laid out as :func:`metric_row`):
    Θ, Θ̇, ω, Θ - Θ_r, the body torque, the command, the constrained law's e_f and ν1, the
    channels and the plant input."""
    for i in range(3):
        row[i] = xs[i]
        row[3 + i] = x2[i]
        row[6 + i] = xs[3 + i]
        row[9 + i] = xs[i] - ref[i]
        row[12 + i] = tau[i]
        row[15 + i] = u[i]
        row[18 + i] = T[7, i]
        row[21 + i] = T[1, i]
    for i in range(n_ch):
        row[ROW_HEAD + i] = ch[i]
    for i in range(n_in):
        row[ROW_HEAD + n_ch + i] = up[i]


@segment_kernel
def quadrotor_attitude_segment(lanes, x, opts, gains, ref, Jd, M, A, lim, D, d, obs_at, obs_par, h, limit, frozen, u_held,
                               rec_x, rec_u, div_step, div_col, mats, vecs, rows, row, L, TL, AN, kinds, pars, acc, m_off,
                               m_len, m_mode, m_comp, e_acc, e_off, e_len, e_base):
    """``opts[0]`` RK4 steps from step ``opts[1]`` for every member of ``x`` (B, n_x), in
    place (``opts``: the integers of :func:`_segment`; ``mats``, ``vecs``, ``rows``: scratch
    per member of a block, ``row``: the signal row, ``L`` and ``TL``: the block's law lanes
    and their terms, ``AN``: its angles' lanes and their sines and cosines). Every
    ``opts[10]``-th step (0: never) the metrics take their stage-1 sample of the signal row
    (:func:`~sim_core.loops.loop_metrics.sample_row`) into ``acc`` and, for overshoot and
    crossing, ``e_acc``."""
    n, k0, ctrl_every, law, rule, nu_at, n_ch, obs_kind, obs_on, rec_every, m_every = (
        opts[0], opts[1], opts[2], opts[3], opts[4], opts[5], opts[6], opts[7], opts[8], opts[9], opts[10])
    B = x.shape[0]
    NX = x.shape[1]
    NB = mats.shape[0]
    sampled = ctrl_every > 0
    if obs_on and obs_kind == FILTERED_OBSERVER:
        mode = WITH_ESTIMATE
    elif obs_on and obs_kind == EXACT_OBSERVER:
        mode = EXACT
    elif law == BACKSTEPPING:
        mode = INVERT
    else:
        mode = PLAIN
    n_in = D.shape[0] if D.shape[0] > 0 else n_ch
    half = 0.5 * h
    sixth = h / 6.0
    for b0 in range(0, B, NB):
        nb = min(NB, B - b0)
        same_gains = True  # the block's members share the law's scalar gains
        for m in range(1, nb):
            for i in range(6, gains.shape[1]):
                same_gains = same_gains and gains[b0 + m, i] == gains[b0, i]
        r = 0
        for j in range(n):
            k = k0 + j
            rec = rec_every > 0 and k % rec_every == 0
            met = m_every > 0 and k % m_every == 0
            if sampled and k % ctrl_every == 0:  # a new sample of the held command
                for m in range(nb):
                    AN[0, 2 * m], AN[0, 2 * m + 1] = x[b0 + m, 0], x[b0 + m, 1]
                _block_trig(AN, nb, vecs)
                for m in range(nb):
                    b = b0 + m
                    _measure_into_lanes(x[b], law, nu_at, gains[b], ref[b], Jd[b], obs_kind, obs_at, obs_par[b],
                                        mats[m], vecs[m], L, 3 * m)
                if law == CONSTRAINED:
                    _block_law(lanes, L, TL, gains, b0, nb, same_gains, rule)
                for m in range(nb):
                    b = b0 + m
                    V = vecs[m]
                    _command(law, mode, x[b, 0:3], x[b, 3:6], V[18], V[11], gains[b], ref[b], Jd[b], d[b], V[13],
                             TL[:, 3 * m:3 * m + 3], u_held[b], mats[m, 1], V[14], V[15])
            # RK4 (same stage order and sums as sim_core.integrators.rk4), the block's members
            # in lockstep: each one's state and measurement, the law's lanes for all of them,
            # then each one's derivative. A frozen member takes only stage 1, for the signals
            # its metric and recording steps repeat.
            for s in range(4):
                c = h if s == 3 else half
                for m in range(nb):
                    b = b0 + m
                    if frozen[b] and (s > 0 or not (rec or met)):
                        continue
                    xb = x[b]
                    xs = rows[m, 4]
                    if s == 0:
                        for i in range(NX):
                            xs[i] = xb[i]
                    else:
                        for i in range(NX):
                            xs[i] = xb[i] + c * rows[m, s - 1, i]
                    AN[0, 2 * m], AN[0, 2 * m + 1] = xs[0], xs[1]
                _block_trig(AN, nb, vecs)
                for m in range(nb):
                    b = b0 + m
                    if frozen[b] and (s > 0 or not (rec or met)):
                        continue
                    _measure_into_lanes(rows[m, 4], law, nu_at, gains[b], ref[b], Jd[b], obs_kind, obs_at, obs_par[b],
                                        mats[m], vecs[m], L, 3 * m)
                if law == CONSTRAINED:
                    _block_law(lanes, L, TL, gains, b0, nb, same_gains, rule)
                for m in range(nb):
                    b = b0 + m
                    if frozen[b] and (s > 0 or not (rec or met)):
                        continue
                    V = vecs[m]
                    T = TL[:, 3 * m:3 * m + 3]
                    xs = rows[m, 4]
                    u_stage = u_held[b] if sampled else V[17]
                    _derivative(xs, u_stage, law, nu_at, mode, sampled, gains[b], ref[b], Jd[b], d[b], M, A, lim, D,
                                n_ch, obs_kind, obs_at, obs_par[b], T, mats[m], V, rows[m], rows[m, s])
                    if s == 0:
                        if met:
                            _signal_row(xs, V[11], ref[b], V[16], u_stage, T, rows[m, 6], rows[m, 7], n_ch, n_in, row)
                            sample_row(row, k * h, kinds, pars, acc[b], m_off, m_len, m_mode, m_comp, e_acc[b], e_off,
                                       e_len, e_base)
                        if rec:
                            for i in range(NX):
                                rec_x[b, r, i] = x[b, i]
                            for i in range(3):
                                rec_u[b, r, i] = u_stage[i]
            if rec:
                r += 1
            for m in range(nb):
                b = b0 + m
                if frozen[b]:
                    continue
                xb = x[b]
                k1, k2, k3, k4, xn = rows[m, 0], rows[m, 1], rows[m, 2], rows[m, 3], rows[m, 5]
                for i in range(NX):
                    xn[i] = xb[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])
                bad = first_out_of_range(xn, NX, limit)
                if bad >= 0:
                    frozen[b] = True
                    div_step[b] = k
                    div_col[b] = bad
                    continue
                for i in range(NX):
                    xb[i] = xn[i]
