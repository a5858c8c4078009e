"""Metrics updated sample by sample as a run goes, so that their values do not depend on
what the run keeps.

A metric is sampled every ``integrator.record_every``-th step of its scenario (every step by
default) and at the final time, whatever the recording keeps (a Monte Carlo run keeps a
decimated recording, or only the final state). Each sample ``y(t)`` (the metric's scalar
series, :func:`sim_core.metrics.scalar_series`) updates a few accumulators per member; the
values equal :func:`sim_core.metrics.evaluate` on the same samples (up to summation order):

- settling time: the sample time after the last ``y > threshold`` (``t_first`` if none,
  ``inf`` if the last sample exceeds)
- energy ``Σ ½(y_k² + y_{k-1}²)(t_k - t_{k-1})``, effort the same with ``y`` (trapezoids, up
  to ``until``)
- mean (steady-state error, RMSE as ``sqrt(mean y²)``) and maximum (steady-state maximum,
  ``max``, ``max_abs``) over the final window ``t >= t_last - w`` (``w`` default 10 % of the
  run) or the whole run, and the final value.

The accumulator update is one kernel, :func:`metric_sample`, that a compiled loop calls in
its step loop (every compiled loop, through :mod:`sim_core.loops.loop_metrics`) and
:meth:`MetricStream.feed` calls on blocks of samples computed in numpy (a loop's recorded
blocks when a metric reads a signal its row does not hold, the Python-stepped loop).

The path lengths stream too, on the signal's vector samples instead of a scalar series
(:func:`path_sample`): ``Σ ‖x_k - x_{k-1}‖`` with the previous sample kept per member, the
Euler-angle path with each difference unwrapped as ``np.unwrap`` corrects it (a jump past π
taken modulo 2π). So a run's memory does not grow with its samples for them (hu2017's
``euler_path`` used to keep every member's quaternion at every step until the end).

Overshoot and crossing stream too (:func:`excursion_sample`), although the side a component
approaches zero from is that of its first sample beyond 1e-6 of its largest magnitude, which
is known only at the end. That first sample is a record of the running maximum ``max|x|``
(the first one above the final threshold), so each component keeps its records, merged into
runs of one sign, and drops a run once it is below 1e-6 of the running maximum (it can
never be the first departure then). At the end the side is that of the first run above
1e-6 of the largest magnitude, and the excursion past zero ``max(0, max_t(-s x))`` is
``max(0, -min x)`` or ``max(0, max x)``. Ours: at most :data:`RUNS` runs are kept; a
component whose running maximum changed sign more often than that within 1e-6 of its final
value (an oscillation growing to the end, not a response settling) drops its oldest runs,
and if one of those could still have been the first departure its value is ``nan``
instead of a guess. No bundled scenario comes near it.
The quadrotor and relative-pose loops sample them themselves
(:meth:`MetricStream.allocate_excursions`); the other loops feed them from their recorded
blocks.

A metric kind that fits none of these would keep its signal at the metric rate and be
evaluated at the end (:func:`whole_series_signals` names such signals, for the memory a run
reserves); no bundled kind does.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from sim_core.math import euler321_from_quat
from sim_core.math.compiled import entry, kernel
from sim_core.metrics import evaluate, scalar_series

SETTLING, MEAN, MAXIMUM, ENERGY, EFFORT, RMS, FINAL = range(7)
#: scenario metric kinds that stream, with their accumulator kind
STREAMED = {"settling_time": SETTLING, "steady_state_error": MEAN, "steady_state_max": MAXIMUM, "energy": ENERGY,
            "effort": EFFORT, "rmse": RMS, "final": FINAL, "max": MAXIMUM, "max_abs": MAXIMUM}
N_ACC = 6
#: metric kinds that stream as paths, with whether their differences are unwrapped (angles)
PATHS = {"path_length": False, "euler_path_length": True}
#: per-metric parameters: threshold, until (energy/effort), window start
N_PAR = 3
#: metric kinds that stream as excursions past zero, by their code
OVERSHOOT, CROSSING = range(2)
EXCURSIONS = {"overshoot": OVERSHOOT, "crossing": CROSSING}
#: sign runs of the running maximum an excursion keeps per component (:func:`excursion_sample`)
RUNS = 8
#: an excursion's accumulators per component: samples, |x(0)|, max x, min x, max |x|, runs
#: kept, largest run dropped for lack of room, a non-finite sample seen; then the runs'
#: magnitudes and their signs (RUNS each)
N_EXC = 8 + 2 * RUNS
_MAG, _SIGN = 8, 8 + RUNS


@kernel
def metric_sample(kind, pars, acc, m, y, t):
    """Update one member's accumulators ``acc[m]`` (of ``(M, N_ACC)``) of metric ``m`` (its
    parameters ``pars[m]``) with the sample ``y`` at time ``t``. ``acc[m, 5]`` counts
    samples; ``acc[m, 4]`` is the first sample's time. (Rows are indexed, not sliced: a
    view per sample costs more than the update.)"""
    n = acc[m, 5]
    if n == 0.0:
        acc[m, 4] = t
    if kind == SETTLING:  # acc: time after the last exceedance, pending, any exceedance
        if acc[m, 1] > 0.0:
            acc[m, 0] = t
            acc[m, 1] = 0.0
        if y > pars[m, 0]:
            acc[m, 1] = 1.0
            acc[m, 2] = 1.0
    elif kind == ENERGY or kind == EFFORT:  # acc: sum, previous sample, previous time
        if t <= pars[m, 1] + 1e-12:
            v = y * y if kind == ENERGY else y
            if n > 0.0:
                acc[m, 0] += 0.5 * (v + acc[m, 1]) * (t - acc[m, 2])
            acc[m, 1] = v
            acc[m, 2] = t
    elif kind == MEAN or kind == RMS:  # acc: sum, count in the window
        if t >= pars[m, 2]:
            acc[m, 0] += y if kind == MEAN else y * y
            acc[m, 1] += 1.0
    elif kind == MAXIMUM:  # acc: maximum in the window (nan once any sample is nan, as numpy)
        if t >= pars[m, 2]:
            if acc[m, 1] == 0.0 or y > acc[m, 0] or y != y:
                if acc[m, 0] == acc[m, 0]:
                    acc[m, 0] = y
            acc[m, 1] = 1.0
    else:  # FINAL
        acc[m, 0] = y
    acc[m, 5] = n + 1.0


@kernel
def metric_value(kind, acc) -> float:
    """The metric of one member from its accumulators."""
    if kind == SETTLING:
        if acc[2] == 0.0:
            return acc[4]
        return np.inf if acc[1] > 0.0 else acc[0]
    if kind == MEAN:
        return acc[0] / acc[1]
    if kind == RMS:
        return np.sqrt(acc[0] / acc[1])
    return acc[0]


@kernel
def unwrapped_difference(dd):
    """A difference of two angles as ``np.unwrap`` (period 2π) corrects it: unchanged below
    π in magnitude, else ``mod(dd + π, 2π) - π`` (``+π`` for a positive ``dd`` that lands on
    ``-π``), added to ``dd`` as numpy adds its correction."""
    if abs(dd) < np.pi:
        return dd
    period = 2.0 * np.pi
    m = np.fmod(dd + np.pi, period)  # numpy's mod: the sign of the divisor
    if m < 0.0:
        m += period
    elif m == 0.0:
        m = 0.0
    ddmod = m - np.pi
    if ddmod == -np.pi and dd > 0.0:
        ddmod = np.pi
    return dd + (ddmod - dd)


@kernel
def path_sample(wrap, a, x):
    """Update one path's accumulators ``a`` = [length, samples, previous sample (n)] with the
    sample ``x`` (n): the length grows by ``‖x - x_prev‖`` (each component's difference
    unwrapped when ``wrap``; :func:`unwrapped_difference`)."""
    n = x.shape[0]
    if a[1] > 0.0:
        s = 0.0
        for i in range(n):
            d = x[i] - a[2 + i]
            if wrap:
                d = unwrapped_difference(d)
            s += d * d
        a[0] += np.sqrt(s)
    for i in range(n):
        a[2 + i] = x[i]
    a[1] += 1.0


@kernel
def excursion_sample(a, x):
    """Update one component's excursion accumulators ``a`` (:data:`N_EXC`) with the sample
    ``x``: its extremes, and, when ``|x|`` is a new running maximum, the sign runs of those
    records (a record of the run's sign grows it; one of the other sign starts a run, after
    the runs below 1e-6 of the new maximum are dropped, and the oldest run when all
    :data:`RUNS` are in use)."""
    ax = abs(x)
    if a[0] == 0.0:
        a[1] = ax
        a[2] = x
        a[3] = x
    a[0] += 1.0
    if not np.isfinite(x):
        a[7] = 1.0
        return
    a[2] = max(a[2], x)
    a[3] = min(a[3], x)
    if ax > a[4]:
        a[4] = ax
        s = 1.0 if x > 0.0 else -1.0
        n = int(a[5])
        if n > 0 and a[_SIGN + n - 1] == s:
            a[_MAG + n - 1] = ax
            return
        floor = max(1e-6 * ax, 1e-300)
        drop = 0
        while drop < n and a[_MAG + drop] <= floor:
            drop += 1
        if drop == 0 and n == RUNS:
            a[6] = max(a[6], a[_MAG])
            drop = 1
        for i in range(n - drop):
            a[_MAG + i] = a[_MAG + i + drop]
            a[_SIGN + i] = a[_SIGN + i + drop]
        n -= drop
        a[_MAG + n] = ax
        a[_SIGN + n] = s
        a[5] = n + 1


@kernel
def excursion_of(a) -> float:
    """One component's excursion past zero against the side it approaches from
    (:func:`sim_core.metrics.crossing`'s per component), from its accumulators: the side of
    the first run above ``max(1e-6 max|x|, 1e-300)``; ``nan`` after a non-finite sample, or
    when a run dropped for lack of room could have been that first one."""
    if a[7] > 0.0:
        return np.nan
    thr = max(1e-6 * a[4], 1e-300)
    if a[6] > thr:
        return np.nan
    side = 0.0
    for i in range(int(a[5])):
        if a[_MAG + i] > thr:
            side = a[_SIGN + i]
            break
    if side > 0.0:
        return max(-a[3], 0.0)
    if side < 0.0:
        return max(a[2], 0.0)
    return 0.0


@entry
def _feed_excursion_block(acc, X):
    """Samples ``X`` (B, R, C) into ``acc`` (B, C, N_EXC)."""
    for b in range(X.shape[0]):
        for r in range(X.shape[1]):
            for c in range(X.shape[2]):
                excursion_sample(acc[b, c], X[b, r, c])


@entry
def _excursion_values(code, acc, out):
    """Each member's overshoot (``code`` :data:`OVERSHOOT`: the excursion over ``|x(0)|``,
    0 where ``|x(0)| <= 1e-12``) or crossing, worst component (``nan`` if any is)."""
    for b in range(acc.shape[0]):
        v = -np.inf
        for c in range(acc.shape[1]):
            e = excursion_of(acc[b, c])
            if code == OVERSHOOT:
                mag = acc[b, c, 1]
                e = e / mag if mag > 1e-12 else 0.0
            if e != e:
                v = e
                break
            v = max(v, e)
        out[b] = v


@entry
def _feed_path_block(wrap, acc, X):
    """Samples ``X`` (B, R, E, n) into ``acc`` (B, E, 2 + n), ``E`` paths a member."""
    for b in range(X.shape[0]):
        for r in range(X.shape[1]):
            for e in range(X.shape[2]):
                path_sample(wrap, acc[b, e], X[b, r, e])


@entry
def _feed_block(kinds, pars, acc, Y, T):
    """Samples ``Y`` (B, M, R) at times ``T`` (R) into ``acc`` (B, M, N_ACC)."""
    for b in range(Y.shape[0]):
        for m in range(Y.shape[1]):
            for r in range(Y.shape[2]):
                metric_sample(kinds[m], pars, acc[b], m, Y[b, m, r], T[r])


@entry
def _values(kinds, acc, out):
    for b in range(acc.shape[0]):
        for m in range(acc.shape[1]):
            out[b, m] = metric_value(kinds[m], acc[b, m])


def _feed(kinds, pars, acc, Y, T) -> None:
    """:func:`_feed_block` with its one signature (see :func:`warm`)."""
    f = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
    _feed_block(np.ascontiguousarray(kinds, dtype=np.int64), f(pars), acc, f(Y), f(T))


def _feed_path(wrap: bool, acc: np.ndarray, X: np.ndarray) -> None:
    """:func:`_feed_path_block` with its one signature (see :func:`warm`)."""
    _feed_path_block(int(wrap), acc, np.ascontiguousarray(X, dtype=np.float64))


def warm() -> None:
    """Compile (or load) the block kernels, under the kernel cache's lock."""
    kinds = np.zeros(1, dtype=np.int64)
    acc = np.zeros((1, 1, N_ACC))
    _feed(kinds, np.zeros((1, N_PAR)), acc, np.zeros((1, 1, 1)), np.zeros(1))
    _values(kinds, acc, np.zeros((1, 1)))
    _feed_path(True, np.zeros((1, 1, 5)), np.zeros((1, 1, 1, 3)))
    exc = np.zeros((1, 1, N_EXC))
    _feed_excursion_block(exc, np.zeros((1, 1, 1)))
    _excursion_values(OVERSHOOT, exc, np.zeros(1))


def whole_series_signals(metrics: Sequence) -> set[str]:
    """The signals that a run keeps at the metrics' rate to the end, for metrics that need
    the whole series (none of the sampled, path or excursion kinds; no bundled kind)."""
    return {m.signal for m in metrics if m.kind not in STREAMED and m.kind not in PATHS and m.kind not in EXCURSIONS}


class MetricStream:
    """The metrics of a run from ``t_first`` to ``t_last``, fed sample blocks as it goes."""

    def __init__(self, metrics: Sequence, t_first: float, t_last: float):
        self.metrics = list(metrics)
        self.streamed = [m for m in self.metrics if m.kind in STREAMED]
        self.paths = [m for m in self.metrics if m.kind in PATHS]
        self.excursions = [m for m in self.metrics if m.kind in EXCURSIONS]
        self.whole = [m for m in self.metrics
                      if m.kind not in STREAMED and m.kind not in PATHS and m.kind not in EXCURSIONS]
        self.kinds = np.array([STREAMED[m.kind] for m in self.streamed], dtype=np.int64)
        self.pars = np.zeros((len(self.streamed), N_PAR))
        span = t_last - t_first
        for i, m in enumerate(self.streamed):
            self.pars[i, 0] = m.threshold if m.threshold is not None else np.inf
            self.pars[i, 1] = m.until if m.until is not None else np.inf
            if m.kind in ("steady_state_error", "steady_state_max") or (m.kind == "rmse" and m.window is not None):
                w = m.window if m.window is not None else 0.1 * span
                self.pars[i, 2] = t_last - w - 1e-12
            else:
                self.pars[i, 2] = -np.inf
        self.acc: np.ndarray | None = None
        #: per path metric: its accumulators (B, E, 2 + n) and the shape of its value
        self._paths: dict[str, tuple[np.ndarray, tuple[int, ...]]] = {}
        self._path_block: np.ndarray | None = None
        #: per excursion metric: its accumulators (B, C, N_EXC), one row per component
        self._excursions: dict[str, np.ndarray] = {}
        self._excursion_block: np.ndarray | None = None
        self._series: dict[str, list[np.ndarray]] = {m.signal: [] for m in self.whole}
        self._t: list[np.ndarray] = []

    def allocate(self, members: int) -> np.ndarray:
        """The accumulators ``(B, M, N_ACC)``, zeroed on first use (a compiled loop updates them)."""
        if self.acc is None:
            self.acc = np.zeros((members, len(self.streamed), N_ACC))
        return self.acc

    def allocate_paths(self, members: int, n: int) -> np.ndarray:
        """The accumulators ``(B, P, 2 + n)`` of every path metric (one path of ``n``
        components each), for a compiled loop that updates them; each metric's own are
        views of it (those a block fed already are carried over)."""
        if self._path_block is None:
            block = np.zeros((members, len(self.paths), 2 + n))
            for i, m in enumerate(self.paths):
                if m.name in self._paths:
                    block[:, i:i + 1] = self._paths[m.name][0]
                self._paths[m.name] = (block[:, i:i + 1], (members,))
            self._path_block = block
        return self._path_block

    def allocate_excursions(self, members: int, widths: Sequence[int]) -> np.ndarray:
        """The accumulators ``(B, C, N_EXC)`` of every excursion metric (``widths[i]``
        components for metric ``i``, in order), for a compiled loop that updates them; each
        metric's own are views of it (those a block fed already are carried over)."""
        if self._excursion_block is None:
            block = np.zeros((members, int(sum(widths)), N_EXC))
            at = 0
            for m, c in zip(self.excursions, widths):
                if m.name in self._excursions:
                    block[:, at:at + c] = self._excursions[m.name]
                self._excursions[m.name] = block[:, at:at + c]
                at += c
            self._excursion_block = block
        return self._excursion_block

    def signals(self) -> set[str]:
        return {m.signal for m in self.metrics}

    def feed(self, t: np.ndarray, signals: dict[str, np.ndarray]) -> None:
        """Samples at times ``t`` (R,) of signals shaped (B, R, ...)."""
        missing = [m for m in self.metrics if m.signal not in signals]
        if missing:
            m = missing[0]
            raise KeyError(f"metric {m.name!r}: signal {m.signal!r} is not recorded; recorded: {sorted(signals)}")
        for m in self.metrics:
            check_pick(m, signals[m.signal].shape[2:])
        if self.streamed:
            B = next(iter(signals.values())).shape[0]
            Y = np.stack([_series(m, signals[m.signal]) for m in self.streamed], axis=1)
            _feed(self.kinds, self.pars, self.allocate(B), Y, t)
        for m in self.paths:
            self._feed_one_path(m, signals[m.signal])
        for m in self.excursions:
            self._feed_one_excursion(m, signals[m.signal])
        for name in self._series:
            self._series[name].append(signals[name])
        if self.whole:
            self._t.append(np.asarray(t, dtype=float))

    def values(self) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {}
        if self.streamed and self.acc is not None:
            v = np.empty(self.acc.shape[:2])
            _values(self.kinds, self.acc, v)
            out.update({m.name: v[:, i] for i, m in enumerate(self.streamed)})
        for m in self.paths:
            acc, shape = self._paths[m.name]
            out[m.name] = acc[..., 0].reshape(shape)
        for m in self.excursions:
            acc = self._excursions[m.name]
            v = np.empty(acc.shape[0])
            _excursion_values(EXCURSIONS[m.kind], acc, v)
            out[m.name] = v
        if self.whole:
            t = np.concatenate(self._t)
            sig = {k: np.concatenate(v, axis=1) for k, v in self._series.items()}
            out.update({m.name: evaluate(m, t, sig) for m in self.whole})
        return {m.name: out[m.name] for m in self.metrics}

    def _feed_one_path(self, m, x: np.ndarray) -> None:
        """A block of a path metric's signal (B, R, ..., n): as :func:`sim_core.metrics.evaluate`
        takes it (the agents chosen, a quaternion turned into its 3-2-1 angles), one path per
        member and leading component, along the last axis."""
        if m.agent is not None:
            x = x[:, :, m.agent]
        if m.kind == "euler_path_length":
            x = euler321_from_quat(x)
        if x.ndim == 2:
            x = x[..., None]
        B, R, n = x.shape[0], x.shape[1], x.shape[-1]
        X = x.reshape(B, R, -1, n)
        if m.name not in self._paths:
            self._paths[m.name] = (np.zeros((B, X.shape[2], 2 + n)), (B,) + x.shape[2:-1])
        acc = self._paths[m.name][0]
        work = np.ascontiguousarray(acc)  # a view of a compiled loop's block is not
        _feed_path(PATHS[m.kind], work, X)
        if work is not acc:
            acc[...] = work

    def _feed_one_excursion(self, m, x: np.ndarray) -> None:
        """A block of an excursion metric's signal (B, R, ...), its agent and component chosen
        as :func:`sim_core.metrics.evaluate` chooses them, each remaining component apart."""
        if m.agent is not None:
            x = x[:, :, m.agent]
        if m.component is not None:
            x = x[..., m.component]
        X = np.ascontiguousarray(x.reshape(x.shape[0], x.shape[1], -1), dtype=np.float64)
        if m.name not in self._excursions:
            self._excursions[m.name] = np.zeros((X.shape[0], X.shape[2], N_EXC))
        acc = self._excursions[m.name]
        work = np.ascontiguousarray(acc)  # a view of a compiled loop's block is not
        _feed_excursion_block(work, X)
        if work is not acc:
            acc[...] = work


def check_pick(metric, shape: tuple[int, ...]) -> None:
    """Raise ``KeyError`` naming the metric, its field and the signal's shape when it picks an
    agent or a component that a signal of per-sample shape ``shape`` does not have (numpy's
    indexing, so counting from the end is allowed)."""
    dims = list(shape)
    if metric.agent is not None:
        picked = [metric.agent] if isinstance(metric.agent, int) else list(metric.agent)
        n = dims[0] if dims else 0
        if not picked or any(not -n <= a < n for a in picked):
            raise KeyError(f"metric {metric.name!r}: agent {metric.agent} is out of range; signal "
                           f"{metric.signal!r} has {n} agents (shape {tuple(shape)})")
        dims = dims[1:] if isinstance(metric.agent, int) else [len(picked)] + dims[1:]
    if metric.component is not None and dims:
        n = dims[-1]
        if not -n <= metric.component < n:
            raise KeyError(f"metric {metric.name!r}: component {metric.component} is out of range; signal "
                           f"{metric.signal!r} has {n} components (shape {tuple(shape)})")


def _series(metric, x: np.ndarray) -> np.ndarray:
    """The scalar series ``(B, R)`` a streamed metric samples (as :func:`evaluate` reduces)."""
    if metric.kind == "max_abs":
        xx = np.abs(x if metric.agent is None else x[:, :, metric.agent])
        if metric.component is not None:
            xx = xx[..., metric.component]
        return xx.reshape(xx.shape[0], xx.shape[1], -1).max(axis=-1)
    return scalar_series(x, metric.component, metric.agent, metric.reduce)
