"""Batched performance metrics over recorded signals ``x`` of shape ``(B, T, ...)`` at times
``t`` (``(T,)``). Each reduces the signal to a scalar series ``y(t)`` first: its Euclidean
norm over the components, its largest |component| (``reduce: max_abs``), or one component.

- settling time: the first recorded time after the last sample with ``y > threshold``
  (``t[0]`` if it never exceeds, ``inf`` if it still exceeds at the end)
- steady-state error: mean (``steady_state_error``) or maximum (``steady_state_max``) of ``y``
  over the final ``window`` seconds (default: last 10 %)
- overshoot: ``max(0, max_t(-sgn(x_c(0)) x_c(t))) / |x_c(0)|`` per component, worst component;
  ``crossing`` is the same excursion in the signal's own units (not divided by ``|x_c(0)|``),
  and for a component that starts at zero it is measured against the side of its first departure
- energy ``∫ ‖u‖² dt`` and effort ``∫ ‖u‖ dt`` (trapezoidal rule; up to ``until`` when given)
- largest absolute component (``max_abs``, for per-axis bounds)
- RMSE ``sqrt(mean y²)`` (over the final ``window`` when given), final value, maximum
- Euler-angle path length: ``Σ ‖Θ_{k+1} - Θ_k‖`` of the unwrapped 3-2-1 angles of a quaternion
  signal (seed-000 Fig. 13)
- path length of a vector signal: ``Σ ‖x_{k+1} - x_k‖`` over the recorded samples, e.g. the
  length of a relative-position trajectory (a polygon through the samples: a lower bound of
  the true length that converges as the record gets finer)
"""

from __future__ import annotations

import numpy as np

from sim_core.math import euler321_from_quat


def _trapz(y: np.ndarray, t: np.ndarray) -> np.ndarray:
    if len(t) < 2:
        return np.zeros(y.shape[0])
    dt = np.diff(t)
    return np.sum(0.5 * (y[:, 1:] + y[:, :-1]) * dt, axis=1)


def scalar_series(x: np.ndarray, component: int | None = None, agent: int | None = None, reduce: str = "norm") -> np.ndarray:
    """``(B, T)`` norm, largest |component| (``reduce="max_abs"``) or one component of a
    ``(B, T, ...)`` signal."""
    if agent is not None:
        x = x[:, :, agent]
    if component is not None:
        return x[..., component] if x.ndim >= 3 else x
    if x.ndim == 2:
        return np.abs(x)
    flat = x.reshape(x.shape[0], x.shape[1], -1)
    if reduce == "max_abs":
        return np.abs(flat).max(axis=-1)
    return np.sqrt(np.sum(flat**2, axis=-1))


def _excursion(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per component ``(B, C)``: ``max(0, max_t(-s_c x_c(t)))`` and ``|x_c(0)|``.

    ``s_c`` is the side the component approaches zero from: ``sgn(x_c(0))``, or, for a
    component that starts at zero (a regulated axis the others' motion pushes off its set
    point), the sign of its first departure beyond ``1e-6`` of its largest magnitude. A
    component that never leaves zero has no excursion."""
    x = x.reshape(x.shape[0], x.shape[1], -1)
    ax = np.abs(x)
    thr = np.maximum(1e-6 * ax.max(axis=1, keepdims=True), 1e-300)
    away = ax > thr
    first = np.argmax(away, axis=1)[:, None, :]                       # first sample off zero
    side = np.sign(np.take_along_axis(x, first, axis=1)) * away.any(axis=1, keepdims=True)
    return np.maximum(np.max(-side * x, axis=1), 0.0), ax[:, 0, :]


def crossing(x: np.ndarray) -> np.ndarray:
    """Largest excursion past zero against the side it approaches from, in the signal's units,
    worst component (a component that starts at zero: against its first departure)."""
    return _excursion(x)[0].max(axis=1)


def settling_time(y: np.ndarray, t: np.ndarray, threshold: float) -> np.ndarray:
    above = y > threshold
    T = len(t)
    idx_rev = np.argmax(above[:, ::-1], axis=1)
    any_above = above.any(axis=1)
    last = T - 1 - idx_rev
    out = np.where(last + 1 < T, t[np.minimum(last + 1, T - 1)], np.inf)
    return np.where(any_above, out, t[0])


def steady_state_error(y: np.ndarray, t: np.ndarray, window: float | None) -> np.ndarray:
    return y[:, final_window(t, window)].mean(axis=1)


def final_window(t: np.ndarray, window: float | None) -> np.ndarray:
    w = window if window is not None else 0.1 * (t[-1] - t[0])
    return t >= t[-1] - w - 1e-12


def overshoot(x: np.ndarray) -> np.ndarray:
    over, mag = _excursion(x)
    ratio = np.where(mag > 1e-12, over / np.where(mag > 1e-12, mag, 1.0), 0.0)
    return ratio.max(axis=1)


def energy(y: np.ndarray, t: np.ndarray) -> np.ndarray:
    return _trapz(y**2, t)


def effort(y: np.ndarray, t: np.ndarray) -> np.ndarray:
    return _trapz(y, t)


def rmse(y: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean(y**2, axis=1))


def euler_path_length(q: np.ndarray) -> np.ndarray:
    e = np.unwrap(euler321_from_quat(q), axis=1)
    return np.sum(np.linalg.norm(np.diff(e, axis=1), axis=-1), axis=1)


def path_length(x: np.ndarray) -> np.ndarray:
    """``Σ_k ‖x_{k+1} - x_k‖`` of a ``(B, T, n)`` signal: ``(B,)``."""
    return np.sum(np.linalg.norm(np.diff(x, axis=1), axis=-1), axis=1)


def evaluate(metric, t: np.ndarray, signals: dict[str, np.ndarray]) -> np.ndarray:
    """Evaluate one :class:`~sim_core.scenario.Metric` for every member: ``(B,)``."""
    if metric.signal not in signals:
        raise KeyError(f"metric {metric.name!r}: signal {metric.signal!r} is not recorded; recorded: {sorted(signals)}")
    x = signals[metric.signal]
    if metric.kind == "euler_path_length":
        return euler_path_length(x if metric.agent is None else x[:, :, metric.agent])
    if metric.kind == "path_length":
        return path_length(x if metric.agent is None else x[:, :, metric.agent])
    if metric.kind == "max_abs":  # largest |component| (per-axis actuator bounds)
        xx = np.abs(x if metric.agent is None else x[:, :, metric.agent])
        if metric.component is not None:
            xx = xx[..., metric.component]
        return xx.reshape(xx.shape[0], -1).max(axis=1)
    if metric.kind in ("overshoot", "crossing"):
        xx = x if metric.agent is None else x[:, :, metric.agent]
        xx = xx[..., metric.component] if metric.component is not None else xx
        return overshoot(xx) if metric.kind == "overshoot" else crossing(xx)
    y = scalar_series(x, metric.component, metric.agent, metric.reduce)
    k = metric.kind
    if k == "settling_time":
        return settling_time(y, t, metric.threshold)
    if k == "steady_state_error":
        return steady_state_error(y, t, metric.window)
    if k == "steady_state_max":
        return y[:, final_window(t, metric.window)].max(axis=1)
    if k in ("energy", "effort"):
        sel = t <= metric.until + 1e-12 if metric.until is not None else slice(None)
        return (energy if k == "energy" else effort)(y[:, sel], t[sel])
    if k == "rmse":
        return rmse(y if metric.window is None else y[:, final_window(t, metric.window)])
    if k == "final":
        return y[:, -1]
    if k == "max":
        return y.max(axis=1)
    raise ValueError(f"unknown metric kind {k!r}")
