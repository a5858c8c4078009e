"""The metrics a compiled loop samples itself, inside its step loop: each metric's signal
found in the loop's signal row, reduced to one number per sample as
:func:`sim_core.metrics.scalar_series` reduces it, and fed to
:func:`~sim_core.streaming_metrics.metric_sample` (or, for an Euler-angle path, to
:func:`~sim_core.streaming_metrics.path_sample`). A loop lists the signals its row holds
(name → offset and length); :func:`in_loop` says whether every metric of a stream is one of
them, :func:`stream_inputs` and :func:`excursion_inputs` give the kernel each metric's
accumulators, place and reduction, and :func:`sample_row` is the sample a kernel takes at a
metric step (overshoot and crossing through
:func:`~sim_core.streaming_metrics.excursion_sample`, one component at a time)."""

from __future__ import annotations

from typing import Mapping

import numpy as np

from sim_core.math.compiled import kernel
from sim_core.math.quaternion import quat_angle_of, quat_error_into
from sim_core.streaming_metrics import (N_ACC, N_EXC, N_PAR, MetricStream, excursion_sample, metric_sample,
                                        path_sample)

#: how a metric reduces its signal to a number per sample: norm, max |c|, component, |component|
NORM, MAX_ABS, COMPONENT, ABS_COMPONENT = range(4)


def in_loop(stream: MetricStream, row: Mapping[str, tuple[int, int]], euler_paths: bool = False,
            excursions: bool = False, vector_paths: bool = False, agents: int | None = None) -> bool:
    """Whether a loop whose row holds the signals ``row`` samples every metric of ``stream``
    itself (nothing needing the whole series; an Euler-angle path of the attitude ``q`` when
    the loop takes ``euler_paths``, the path of a row signal when it takes ``vector_paths``
    (all of one length, :func:`path_inputs`); overshoot and crossing of a row signal when it
    takes ``excursions``, else the run feeds them from its recorded blocks). A streamed
    metric may pick an agent when the row's signals are ``agents`` blocks, one per agent
    (:func:`metric_codes`); a component then only of the agent it picks."""
    if stream.whole or (stream.excursions and not excursions):
        return False
    for m in stream.paths:
        if m.agent is not None:
            return False
        if m.kind == "euler_path_length" and not (euler_paths and m.signal == "q"):
            return False
        if m.kind == "path_length" and not (vector_paths and m.signal in row):
            return False
    if len({row[m.signal][1] for m in stream.paths if m.kind == "path_length"}) > 1:
        return False
    if not all(m.signal in row and m.agent is None and _component_in(m, row[m.signal][1])
               for m in stream.excursions):
        return False
    return all(m.signal in row and _agents_in_loop(m, row[m.signal][1], agents) for m in stream.streamed)


def _component_in(m, width: int) -> bool:
    """Whether a metric's component (if it picks one) is one of the ``width`` the loop's row
    holds for its signal: the kernels index the row unchecked, so any other (a negative one,
    one past the signal) goes to the block feed, whose numpy indexing checks it."""
    return m.component is None or 0 <= m.component < width


def _agents_in_loop(m, width: int, agents: int | None) -> bool:
    """Whether the loop reads what a streamed metric picks of its signal (``width`` values in
    the row): every agent (or a signal without agents) whole, or one run of agents
    (:func:`_agent_run`), a component only of a single agent."""
    if agents is None:
        return m.agent is None and _component_in(m, width)
    if m.agent is None:
        return m.component is None
    run = _agent_run(m.agent, agents)
    return run is not None and (m.component is None or (run[1] == 1 and _component_in(m, width // agents)))


def _agent_run(agent: int | list[int], agents: int) -> tuple[int, int] | None:
    """The first agent and the number of agents a metric picks (one, or a list of
    consecutive agents in order), or None for any other choice (the block feed takes it)."""
    picked = [agent] if isinstance(agent, int) else list(agent)
    if not picked or picked != list(range(picked[0], picked[0] + len(picked))):
        return None
    if picked[0] < 0 or picked[-1] >= agents:
        return None
    return picked[0], len(picked)


def metric_codes(stream: MetricStream | None, row: Mapping[str, tuple[int, int]], agents: int | None = None
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Offset and length in the row, reduction and component of each streamed metric (a
    metric that picks an agent reads that agent's block of its signal: one of ``agents``)."""
    ms = stream.streamed if stream is not None else []

    def place(m) -> tuple[int, int]:
        off, length = row[m.signal]
        if m.agent is None:
            return off, length
        first, count = _agent_run(m.agent, agents)
        width = length // agents
        return off + first * width, count * width

    off = np.array([place(m)[0] for m in ms], dtype=np.int64)
    length = np.array([place(m)[1] for m in ms], dtype=np.int64)
    mode = np.array([(ABS_COMPONENT if m.kind == "max_abs" else COMPONENT) if m.component is not None
                     else (MAX_ABS if m.kind == "max_abs" or m.reduce == "max_abs" else NORM) for m in ms],
                    dtype=np.int64)
    comp = np.array([m.component or 0 for m in ms], dtype=np.int64)
    return off, length, mode, comp


def stream_inputs(stream: MetricStream | None, members: int, row: Mapping[str, tuple[int, int]], every: int,
                  agents: int | None = None) -> tuple[np.ndarray, tuple]:
    """What a loop's kernel takes to sample ``stream``'s metrics every ``every``-th step: the
    accumulators (B, M, N_ACC), then the sampling period, the kinds, parameters and
    :func:`metric_codes`; without a stream, none and a period of 0 (never)."""
    off, length, mode, comp = metric_codes(stream, row, agents)
    if stream is None:
        return np.zeros((members, 0, N_ACC)), (0, off, np.zeros((0, N_PAR)), off, length, mode, comp)
    return stream.allocate(members), (every, stream.kinds, stream.pars, off, length, mode, comp)


def excursion_inputs(stream: MetricStream | None, members: int, row: Mapping[str, tuple[int, int]]
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The overshoot and crossing metrics' accumulators (B, C, N_EXC), a row per component
    (:meth:`MetricStream.allocate_excursions`), and per metric the offset in the row of its
    first component, its number of components, and its first accumulator row (the metric's
    one component, or every component of its signal, as the block feed takes them)."""
    ms = stream.excursions if stream is not None else []
    off = np.array([row[m.signal][0] + (m.component or 0) for m in ms], dtype=np.int64)
    width = np.array([1 if m.component is not None else row[m.signal][1] for m in ms], dtype=np.int64)
    base = np.concatenate([[0], np.cumsum(width)[:-1]]).astype(np.int64) if len(ms) else width.copy()
    acc = stream.allocate_excursions(members, width.tolist()) if stream is not None else np.zeros((members, 0, N_EXC))
    return acc, off, width, base


@kernel
def reduce_row(row, off, m, mode, comp) -> float:
    """``row[off:off+m]`` reduced by ``mode`` (:data:`NORM` ...) to one sample."""
    if mode == COMPONENT:
        return row[off + comp]
    if mode == ABS_COMPONENT:
        return abs(row[off + comp])
    y = 0.0
    for i in range(m):
        a = abs(row[off + i])
        if mode == MAX_ABS:
            if a != a:
                return a  # nan, as numpy's max
            y = max(y, a)
        else:
            y += a * a
    return y if mode == MAX_ABS else np.sqrt(y)


def path_inputs(stream: MetricStream | None, members: int, row: Mapping[str, tuple[int, int]]
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The path metrics' accumulators (B, P, 2 + n) (:meth:`MetricStream.allocate_paths`; a
    path of ``n`` components each) and each one's offset and length in the row, for a loop
    that takes the paths of its row signals (:func:`in_loop`'s ``vector_paths``)."""
    ms = stream.paths if stream is not None else []
    off = np.array([row[m.signal][0] for m in ms], dtype=np.int64)
    length = np.array([row[m.signal][1] for m in ms], dtype=np.int64)
    n = int(length[0]) if len(ms) else 3
    acc = stream.allocate_paths(members, n) if ms else np.zeros((members, 0, 2 + n))
    return acc, off, length


@kernel
def sample_row(row, t, kinds, pars, acc, m_off, m_len, m_mode, m_comp, e_acc, e_off, e_len, e_base) -> None:
    """One member's metric sample at time ``t`` from its signal row: each streamed metric's
    reduction of its signal (:func:`reduce_row`) into ``acc`` (M, N_ACC), each component of
    each excursion metric into its row of ``e_acc`` (C, N_EXC)."""
    for m in range(kinds.shape[0]):
        metric_sample(kinds[m], pars, acc, m, reduce_row(row, m_off[m], m_len[m], m_mode[m], m_comp[m]), t)
    for e in range(e_off.shape[0]):
        for c in range(e_len[e]):
            excursion_sample(e_acc[e_base[e] + c], row[e_off[e] + c])


@kernel
def sample_paths(row, p_acc, p_off, p_len) -> None:
    """One member's sample of each path of a row signal (:func:`path_inputs`) into its
    accumulators ``p_acc`` (P, 2 + n) (:func:`~sim_core.streaming_metrics.path_sample`,
    differences not unwrapped)."""
    for i in range(p_off.shape[0]):
        path_sample(False, p_acc[i], row[p_off[i]:p_off[i] + p_len[i]])


@kernel
def attitude_row_into(q, w, qr, u, ch, n_ch, tau, qe, row) -> None:
    """The head of a spacecraft loop's signal row, at a step's start: the attitude error's
    angle (``row[0]``) and vector part (1-3) against ``qr`` (``qe``: scratch), the body
    torque ``tau`` (4-6), the command ``u`` (7-9), ω (10-12) and the ``n_ch`` channels ``ch``
    (13 on). Straight-line code: picking arrays under branches makes numba keep reference
    counts on every use, which cost more than computing all of them."""
    quat_error_into(q, qr, qe)
    row[0] = quat_angle_of(qe)
    for i in range(3):
        row[1 + i] = qe[1 + i]
        row[4 + i] = tau[i]
        row[7 + i] = u[i]
        row[10 + i] = w[i]
    for i in range(n_ch):
        row[13 + i] = ch[i]
