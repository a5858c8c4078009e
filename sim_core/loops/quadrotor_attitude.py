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

Members step in blocks of :data:`MEMBER_BLOCK`, in lockstep, a member a lane: the block's
state, its stage states and derivatives are arrays of (value, member) (``XR``), its members'
parameters and stage signals rows of one array (``S``), and each piece of a stage (the
measurement, the command, the actuators, the derivative, the RK4 sum) is a loop over the
block's members on those rows, which LLVM evaluates four members at a time where the math
has no library call. The math inside is the components' own scalar kernels (the plant's
W(Θ), g(ω) and eq. 37 as tuples, :func:`~sim_core.controllers._euler_torque.euler_torque_of`,
the observer's scalar rates), the same operations as the batched functions, so the same
numbers. The constrained law runs once a stage for the whole block's axes (three lanes a
member;
:func:`~sim_core.controllers.constrained_backstepping.constrained_backstepping_lanes`; a
member at a time when the block's members differ in the law's scalar gains), as a C
function of its own (:func:`law_lanes`), which the segment kernel calls through its
address: compiled once, not at each call site. The sines and cosines of the block's angles
are lanes too (:func:`_measure`). A member's numbers do not depend on the members stepped
with it (tests/test_compiled_quadrotor.py). The loop writes the state and the stage-1 command at every recording step; :func:`advance`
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

from sim_core.controllers._euler_torque import EXACT, INVERT, PLAIN, WITH_ESTIMATE, euler_torque_of
from sim_core.controllers.constrained_backstepping import (
    C1,
    C2,
    LANE_GROUP,
    N_LANE_ROWS,
    N_TERM_ROWS,
    T_ACCEL,
    T_E_F,
    T_NU1,
    T_NU_HAT_DOT,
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
    body_acceleration,
    euler_rate_matrix_entries,
    euler_trig_ratios,
    gyroscopic_of,
    mat3vec_of,
)
from sim_core.loops import Segment
from sim_core.loops.loop_metrics import excursion_inputs, in_loop, sample_row, stream_inputs
from sim_core.loops.divergence import first_out_of_range
from sim_core.loops.member_split import run_split
from sim_core.loops.rk4_steps import rk4_sum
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
    if obs_par.shape[1] > N_OBS_PAR:
        raise ValueError(f"observer gains: at most {N_OBS_PAR} per member, got {obs_par.shape[1]}")
    opts = np.array([n, k0, ctrl_every, law, rule, nu_at, n_ch, obs_kind, obs_on, rec_every, m_every], dtype=np.int64)
    n_in = D.shape[0] if D.shape[0] > 0 else n_ch
    nb = MEMBER_BLOCK
    lanes = np.zeros((N_LANE_ROWS, 3 * nb))
    lanes[C1], lanes[C2] = 1.0, 1.0  # lanes no member fills compute on harmless values
    from numba.core.caching import NullCache

    lanes_f = law_lanes(not isinstance(getattr(quadrotor_attitude_segment, "_cache", None), NullCache))
    quadrotor_attitude_segment(lanes_f, x, opts, f(gains), f(ref), f(Jd), f(M), f(A), f(lim), f(D), f(d), i64(obs_at),
                               f(obs_par), float(h), float(limit), frozen, u_held, rec_x, rec_u, div_step, div_col,
                               np.zeros((N_XR, x.shape[1], nb)), np.zeros((N_S, nb)),
                               np.zeros((2, max(n_ch, n_in, 1), nb)), np.zeros(ROW_HEAD + n_ch + n_in), lanes,
                               np.zeros((N_TERM_ROWS, 3 * nb)), np.zeros((3, 2 * nb)), i64(kinds), f(pars), acc,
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


#: members stepped together, a member a lane (their law's lanes are their axes, three each):
#: at 8, LLVM's vectorised loops over the members (four lanes, unrolled) mostly fell to their
#: scalar remainder, and the grid took as long as stepping a member at a time; at 32 it takes
#: about a quarter less CPU (16 was as fast in some runs, slower in others)
MEMBER_BLOCK = 32
#: the block's state arrays ``XR`` (:data:`N_XR`, n_x, members): the state, the four stage
#: derivatives, the stage state and the new state
XR_X, XR_STAGE, XR_NEW = 0, 5, 6
N_XR = 7
#: the rows of the block's member lanes ``S`` (rows, members): the members' parameters
#: (copied in once a block), then the signals of a stage, 3 values each unless said
S_REF, S_JD, S_D, S_OBS = 0, 3, 6, 9  # Θ_r, J, d, the observer's gains (N_OBS_PAR)
N_OBS_PAR = 8
S_TRIG = S_OBS + N_OBS_PAR  # the N_TRIG values of euler_trig_into
S_X2 = S_TRIG + N_TRIG  # Θ̇ = W(Θ) ω
S_GYRO = S_X2 + 3  # g(ω)
S_EST = S_GYRO + 3  # the observer's d̂ or d̃
S_U = S_EST + 3  # the stage's command (computed at each stage)
S_UH = S_U + 3  # the held command (sampled mode)
S_TAU = S_UH + 3  # the body torque
S_OK = S_TAU + 3  # 1.0 where the member takes its new state (one value)
N_S = S_OK + 1
#: where the signal row's channels start (:func:`metric_row`, :func:`_signal_row`): after Θ,
#: Θ̇, ω, Θ - Θ_r, τ, the command, the filter error and the virtual rate (3 values each)
ROW_HEAD = 24

#: the segment kernel is compiled without numba's reference counting (NRT): every array it
#: touches comes from its caller, and the views it passes to the inlined kernels then cost
#: nothing (with NRT, their atomic reference counts took most of a step's time)
segment_kernel = njit(cache=True, error_model="numpy", nogil=True, _nrt=False)


def _law_lanes_c(n, Lp, w, gp, n_gains, rule, Tp):  # pragma: no cover (compiled)
    # lanes from 0: with a first lane known only at run time, numba's negative-index wrap
    # made the lanes' addresses look non-consecutive to LLVM, which left the loop scalar
    constrained_backstepping_lanes(0, n, carray(Lp, (N_LANE_ROWS, w)), carray(gp, n_gains), rule,
                                   carray(Tp, (N_TERM_ROWS, w)))


#: the C signature of the law's lanes: ``n`` lanes from the address of the first in a lanes
#: array of row length ``w``, the scalar gains (address, count), the χ3 rule, and the address
#: of the same first lane in the terms' array (:data:`N_TERM_ROWS` rows of length ``w`` too)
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




# Each kernel below runs one piece of a stage for the block's nb members, a member a lane:
# loops over the members innermost, on rows of the block's arrays (XR, S, CH), so that LLVM
# evaluates four members at a time where the math has no library call.


@kernel
def _load_block(x, ref, Jd, d, obs_par, u_held, b0, nb, XR, S):
    """Members ``b0`` … ``b0 + nb - 1``'s state, parameters and held command into the block."""
    for m in range(nb):
        b = b0 + m
        for i in range(x.shape[1]):
            XR[XR_X, i, m] = x[b, i]
        for i in range(3):
            S[S_REF + i, m], S[S_JD + i, m], S[S_D + i, m], S[S_UH + i, m] = ref[b, i], Jd[b, i], d[b, i], u_held[b, i]
        for i in range(obs_par.shape[1]):
            S[S_OBS + i, m] = obs_par[b, i]


@kernel
def _store_block(XR, S, b0, nb, x, u_held):
    """The block's state and held command back to members ``b0`` … ``b0 + nb - 1``."""
    for m in range(nb):
        for i in range(x.shape[1]):
            x[b0 + m, i] = XR[XR_X, i, m]
        for i in range(3):
            u_held[b0 + m, i] = S[S_UH + i, m]


@kernel
def _stage_state(XR, s, c, nb):
    """Stage ``s``'s state: x (s = 0) or x + c k_s (the same sums as
    :mod:`sim_core.integrators.rk4`)."""
    for i in range(XR.shape[1]):
        if s == 0:
            for m in range(nb):
                XR[XR_STAGE, i, m] = XR[XR_X, i, m]
        else:
            for m in range(nb):
                XR[XR_STAGE, i, m] = XR[XR_X, i, m] + c * XR[s, i, m]


@kernel
def _measure(XS, S, AN, nb, obs_kind, obs_at):
    """The stage's sines and cosines of φ and θ (:func:`sin_cos_lanes`) and their ratios,
    Θ̇ = W(Θ) ω, g(ω) and the observer's estimate (d̂ for the filtered η̇2, d̃ = γ1 η_e2 for the
    exact one) of every member at stage state ``XS``."""
    for m in range(nb):
        AN[0, m], AN[0, nb + m] = XS[0, m], XS[1, m]
    sin_cos_lanes(2 * nb, AN[0], AN[1], AN[2])
    for m in range(nb):
        sp, cp, st, ct = AN[1, m], AN[2, m], AN[1, nb + m], AN[2, nb + m]
        tt, spc, cpc, sec2 = euler_trig_ratios(sp, cp, st, ct)
        S[S_TRIG, m], S[S_TRIG + 1, m], S[S_TRIG + 2, m], S[S_TRIG + 3, m] = sp, cp, st, ct
        S[S_TRIG + 4, m], S[S_TRIG + 5, m], S[S_TRIG + 6, m], S[S_TRIG + 7, m] = tt, spc, cpc, sec2
        p, q, r = XS[3, m], XS[4, m], XS[5, m]
        S[S_X2, m], S[S_X2 + 1, m], S[S_X2 + 2, m] = mat3vec_of(euler_rate_matrix_entries(sp, cp, tt, spc, cpc), p, q, r)
        S[S_GYRO, m], S[S_GYRO + 1, m], S[S_GYRO + 2, m] = gyroscopic_of(p, q, r, S[S_JD, m], S[S_JD + 1, m],
                                                                     S[S_JD + 2, m])
    if obs_kind == FILTERED_OBSERVER:
        xa_dot, eta_hat2, z = obs_at[1], obs_at[3], obs_at[4]
        for i in range(3):
            for m in range(nb):
                S[S_EST + i, m] = filtered_estimate_scalar(S[S_X2 + i, m], XS[xa_dot + i, m], XS[z + i, m],
                                                           XS[eta_hat2 + i, m], S[S_GYRO + i, m], S[S_OBS, m],
                                                           S[S_OBS + 1, m])
    elif obs_kind == EXACT_OBSERVER:
        e2 = obs_at[1]
        for i in range(3):
            for m in range(nb):
                S[S_EST + i, m] = S[S_OBS, m] * XS[e2 + i, m]


@kernel
def _command(law, mode, XS, S, TL, gains, b0, nb, to):
    """Every member's command into rows ``to`` … ``to + 2`` of ``S``, after :func:`_measure`
    and (for the constrained law) the law's lanes ``TL``, whose Euler acceleration row the
    backstepping baseline fills here."""
    if law == PD:
        for m in range(nb):
            quadrotor_pd_into(XS[0:3, m], XS[3:6, m], S[S_REF:S_REF + 3, m], S[S_JD:S_JD + 3, m], gains[b0 + m, 0],
                              gains[b0 + m, 1], S[to:to + 3, m])
        return
    if law == BACKSTEPPING:
        for m in range(nb):
            quadrotor_backstepping_into(XS[0:3, m], S[S_X2:S_X2 + 3, m], S[S_REF:S_REF + 3, m], gains[b0 + m, 0],
                                        gains[b0 + m, 1], TL[T_ACCEL, 3 * m:3 * m + 3])
    for m in range(nb):
        t = (S[S_TRIG, m], S[S_TRIG + 1, m], S[S_TRIG + 2, m], S[S_TRIG + 3, m], S[S_TRIG + 4, m], S[S_TRIG + 5, m],
             S[S_TRIG + 6, m], S[S_TRIG + 7, m])
        est = (S[S_EST, m], S[S_EST + 1, m], S[S_EST + 2, m])
        S[to, m], S[to + 1, m], S[to + 2, m] = euler_torque_of(
            mode, (XS[3, m], XS[4, m], XS[5, m]), (S[S_JD, m], S[S_JD + 1, m], S[S_JD + 2, m]),
            (TL[T_ACCEL, 3 * m], TL[T_ACCEL, 3 * m + 1], TL[T_ACCEL, 3 * m + 2]), t,
            (S[S_X2, m], S[S_X2 + 1, m], S[S_X2 + 2, m]),
            est, est, (S[S_D, m], S[S_D + 1, m], S[S_D + 2, m]))


@kernel
def _actuators(S, u, M, A, lim, D, n_ch, n_in, CH, nb):
    """The actuator chain of every member's command (rows ``u`` … ``u + 2`` of ``S``):
    channels ``c = sat(A u)`` into ``CH[0]``, the plant input ``D c`` into ``CH[1]``, the body
    torque ``M u_p`` into ``S``'s torque rows."""
    for i in range(n_ch):
        for m in range(nb):
            if A.shape[0] > 0:
                c = 0.0
                for j in range(3):
                    c += A[i, j] * S[u + j, m]
            else:
                c = S[u + i, m]
            CH[0, i, m] = clip_scalar(c, lim[i]) if lim.shape[0] > 0 else c
    for i in range(n_in):
        for m in range(nb):
            if D.shape[0] > 0:
                s = 0.0
                for j in range(n_ch):
                    s += D[i, j] * CH[0, j, m]
                CH[1, i, m] = s
            else:
                CH[1, i, m] = CH[0, i, m]
    for i in range(3):
        for m in range(nb):
            if M.shape[0] > 0:
                s = 0.0
                for j in range(M.shape[1]):
                    s += M[i, j] * CH[1, j, m]
                S[S_TAU + i, m] = s
            else:
                S[S_TAU + i, m] = CH[1, i, m]


@kernel
def _derivative(XS, S, TL, K, law, nu_at, obs_kind, obs_at, nb):
    """ẋ of every member into ``K`` (n_x, members), after :func:`_measure` and
    :func:`_actuators`: the plant's eqs. (37)-(38) (Θ̇ is :func:`_measure`'s, the same
    product), the observer's states and the constrained law's filter state ν̂1. Mirrors
    :meth:`Simulation._deriv`."""
    for i in range(K.shape[0]):
        for m in range(nb):
            K[i, m] = 0.0  # states of an inactive law stay where they are
    for i in range(3):
        for m in range(nb):
            K[i, m] = S[S_X2 + i, m]
            K[3 + i, m] = body_acceleration(S[S_GYRO + i, m], S[S_TAU + i, m], S[S_JD + i, m], S[S_D + i, m])
    if obs_kind == EXACT_OBSERVER:
        e1, e2 = obs_at[0], obs_at[1]
        for i in range(3):
            for m in range(nb):
                K[e1 + i, m] = XS[e2 + i, m]
                K[e2 + i, m] = -rho_scalar(XS[e1 + i, m], XS[e2 + i, m], S[S_OBS + 2, m], S[S_OBS + 3, m],
                                           S[S_OBS + 4, m], S[S_OBS + 5, m], S[S_OBS + 6, m], S[S_OBS + 7, m])
    elif obs_kind == FILTERED_OBSERVER:
        xa, xa_dot, eta_hat1, eta_hat2, z = obs_at[0], obs_at[1], obs_at[2], obs_at[3], obs_at[4]
        for i in range(3):
            for m in range(nb):
                xa_ddot, eta_hat2_dot, z_dot = filtered_rates_scalar(
                    XS[i, m], S[S_X2 + i, m], XS[xa + i, m], XS[xa_dot + i, m], XS[eta_hat1 + i, m],
                    XS[eta_hat2 + i, m], XS[z + i, m], S[S_TAU + i, m], S[S_JD + i, m], S[S_OBS, m], S[S_OBS + 1, m],
                    S[S_OBS + 2, m], S[S_OBS + 3, m], S[S_OBS + 4, m], S[S_OBS + 5, m], S[S_OBS + 6, m],
                    S[S_OBS + 7, m])
                K[xa + i, m] = XS[xa_dot + i, m]
                K[xa_dot + i, m] = xa_ddot
                K[eta_hat1 + i, m] = XS[eta_hat2 + i, m]
                K[eta_hat2 + i, m] = eta_hat2_dot
                K[z + i, m] = z_dot
    if law == CONSTRAINED:
        for i in range(3):
            for m in range(nb):
                K[nu_at + i, m] = TL[T_NU_HAT_DOT, 3 * m + i]


@kernel
def _signal_row(XS, S, TL, CH, m, u, n_ch, n_in, row):
    """Member ``m``'s signals the metrics may sample, at the step's start (stage 1, after
    :func:`_derivative`), into ``row`` (laid out as :func:`metric_row`): Θ, Θ̇, ω, Θ - Θ_r, the
    body torque, the command (rows ``u`` of ``S``), the constrained law's e_f and ν1, the
    channels and the plant input."""
    for i in range(3):
        row[i] = XS[i, m]
        row[3 + i] = S[S_X2 + i, m]
        row[6 + i] = XS[3 + i, m]
        row[9 + i] = XS[i, m] - S[S_REF + i, m]
        row[12 + i] = S[S_TAU + i, m]
        row[15 + i] = S[u + i, m]
        row[18 + i] = TL[T_E_F, 3 * m + i]
        row[21 + i] = TL[T_NU1, 3 * m + i]
    for i in range(n_ch):
        row[ROW_HEAD + i] = CH[0, i, m]
    for i in range(n_in):
        row[ROW_HEAD + n_ch + i] = CH[1, i, m]


@kernel
def _rk4_step(XR, S, frozen, b0, nb, k, sixth, limit, div_step, div_col):
    """The new state x + h/6 (k1 + 2 (k2 + k3) + k4) of every member; a member whose new
    state leaves the range freezes where it was (:func:`first_out_of_range`, as in Python),
    the others take it."""
    for i in range(XR.shape[1]):
        for m in range(nb):
            XR[XR_NEW, i, m] = rk4_sum(XR[XR_X, i, m], XR[1, i, m], XR[2, i, m], XR[3, i, m], XR[4, i, m], sixth)
    for m in range(nb):
        b = b0 + m
        S[S_OK, m] = 0.0
        if frozen[b]:
            continue
        bad = first_out_of_range(XR[XR_NEW, :, m], XR.shape[1], limit)
        if bad >= 0:
            frozen[b] = True
            div_step[b] = k
            div_col[b] = bad
        else:
            S[S_OK, m] = 1.0
    for i in range(XR.shape[1]):
        for m in range(nb):
            if S[S_OK, m] > 0.0:
                XR[XR_X, i, m] = XR[XR_NEW, i, m]


@kernel
def _measure_and_law(lanes, XS, S, L, TL, AN, law, rule, nu_at, gains, b0, nb, same_gains, obs_kind, obs_at):
    """:func:`_measure` of every member at state ``XS`` and, under the constrained law, their
    axes into the lanes ``L`` and the law's terms into ``TL`` (:func:`_block_law`): what a
    stage and a new sample of the held command both start with."""
    _measure(XS, S, AN, nb, obs_kind, obs_at)
    if law == CONSTRAINED:
        for m in range(nb):
            set_lanes(XS[0:3, m], S[S_X2:S_X2 + 3, m], S[S_REF:S_REF + 3, m], XS[nu_at:nu_at + 3, m], gains[b0 + m], L,
                      3 * m)
        _block_law(lanes, L, TL, gains, b0, nb, same_gains, rule)


@kernel
def _stage(lanes, XR, S, CH, L, TL, AN, s, law, mode, command, u, rule, nu_at, gains, b0, nb, same_gains, M, A, lim,
           D, n_ch, n_in, obs_kind, obs_at):
    """One RK4 stage ``s`` of the block (its state from :func:`_stage_state`): the
    measurement, the law's lanes, the command (when ``command``: into rows ``u`` of ``S``),
    the actuators and the derivative into ``XR[1 + s]``."""
    XS = XR[XR_STAGE]
    _measure_and_law(lanes, XS, S, L, TL, AN, law, rule, nu_at, gains, b0, nb, same_gains, obs_kind, obs_at)
    if command:
        _command(law, mode, XS, S, TL, gains, b0, nb, u)
    _actuators(S, u, M, A, lim, D, n_ch, n_in, CH, nb)
    _derivative(XS, S, TL, XR[1 + s], law, nu_at, obs_kind, obs_at, nb)


@segment_kernel
def quadrotor_attitude_segment(lanes, x, opts, gains, ref, Jd, M, A, lim, D, d, obs_at, obs_par, h, limit, frozen,
                               u_held, rec_x, rec_u, div_step, div_col, XR, S, CH, row, L, TL, AN, kinds, pars, acc,
                               m_off, m_len, m_mode, m_comp, e_acc, e_off, e_len, e_base):
    """``opts[0]`` RK4 steps from step ``opts[1]`` for every member of ``x`` (B, n_x), in
    place (``opts``: the integers of :func:`_segment`; ``XR``, ``S``, ``CH``: a block's state
    arrays, member lanes and actuator channels, ``row``: the signal row, ``L`` and ``TL``: the
    block's law lanes and their terms, ``AN``: its angles' lanes and their sines and
    cosines). Every ``opts[10]``-th step (0: never) the metrics take their stage-1 sample of
    the signal row (:func:`~sim_core.loops.loop_metrics.sample_row`) into ``acc`` and, for
    overshoot and crossing, ``e_acc``."""
    n, k0, ctrl_every, law, rule, nu_at, n_ch, obs_kind, obs_on, rec_every, m_every = (
        opts[0], opts[1], opts[2], opts[3], opts[4], opts[5], opts[6], opts[7], opts[8], opts[9], opts[10])
    B = x.shape[0]
    NX = x.shape[1]
    NB = XR.shape[2]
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
    u = S_UH if sampled else S_U  # the rows of the command the stages use
    half = 0.5 * h
    sixth = h / 6.0
    for b0 in range(0, B, NB):
        nb = min(NB, B - b0)
        same_gains = True  # the block's members share the law's scalar gains
        for m in range(1, nb):
            for i in range(6, gains.shape[1]):
                same_gains = same_gains and gains[b0 + m, i] == gains[b0, i]
        _load_block(x, ref, Jd, d, obs_par, u_held, b0, nb, XR, S)
        r = 0
        for j in range(n):
            k = k0 + j
            rec = rec_every > 0 and k % rec_every == 0
            met = m_every > 0 and k % m_every == 0
            if sampled and k % ctrl_every == 0:  # a new sample of the held command, at the step's state
                _stage_state(XR, 0, 0.0, nb)
                XS = XR[XR_STAGE]
                _measure_and_law(lanes, XS, S, L, TL, AN, law, rule, nu_at, gains, b0, nb, same_gains, obs_kind, obs_at)
                _command(law, mode, XS, S, TL, gains, b0, nb, S_UH)
            # RK4, the block's members in lockstep. Every member takes every stage (a frozen
            # one too: its state stays, and its stage-1 signals are what its metric and
            # recording steps repeat).
            for s in range(4):
                _stage_state(XR, s, h if s == 3 else half, nb)
                _stage(lanes, XR, S, CH, L, TL, AN, s, law, mode, not sampled, u, rule, nu_at, gains, b0, nb,
                       same_gains, M, A, lim, D, n_ch, n_in, obs_kind, obs_at)
                if s == 0 and (met or rec):
                    for m in range(nb):
                        b = b0 + m
                        if met:
                            _signal_row(XR[XR_STAGE], S, TL, CH, m, u, n_ch, n_in, row)
                            sample_row(row, k * h, kinds, pars, acc[b], m_off, m_len, m_mode, m_comp, e_acc[b], e_off,
                                       e_len, e_base)
                        if rec:
                            for i in range(NX):
                                rec_x[b, r, i] = XR[XR_X, i, m]
                            for i in range(3):
                                rec_u[b, r, i] = S[u + i, m]
            if rec:
                r += 1
            _rk4_step(XR, S, frozen, b0, nb, k, sixth, limit, div_step, div_col)
        _store_block(XR, S, b0, nb, x, u_held)
