"""Figures of a run for notebooks (matplotlib): a signal against time with the band of the
Monte Carlo members, and a histogram of a metric over the members.

Both take the labelled data of :mod:`attlab.dataset` and return the matplotlib ``Axes`` they
drew on (a new figure unless ``ax`` is given)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
import xarray as xr

if TYPE_CHECKING:  # pragma: no cover
    import matplotlib.axes


def _axes(ax: Any) -> "matplotlib.axes.Axes":
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=(7, 3.5))[1]


def scalar_signal(ds: xr.Dataset, signal: str, component: int | str | None = None, agent: int | None = None) -> xr.DataArray:
    """``signal`` reduced to ``(member, time)``: one component (by index or label) or the
    Euclidean norm over the components; in a formation one agent, or the largest over agents."""
    da = ds[signal]
    if "agent" in da.dims and agent is not None:
        da = da.isel(agent=agent)
    comp = [d for d in da.dims if d not in ("member", "time", "agent", "point")]
    if component is not None:
        if not comp:
            raise ValueError(f"{signal} has no components")
        da = da.sel({comp[0]: component}) if isinstance(component, str) else da.isel({comp[0]: component})
    elif comp:
        da = np.sqrt((da ** 2).sum(comp))
    if "agent" in da.dims:
        da = da.max("agent")
    return da


def plot_signal(ds: xr.Dataset, signal: str | None = None, *, component: int | str | None = None,
                agent: int | None = None, band: tuple[float, float] = (5.0, 95.0), scale: float = 1.0,
                label: str | None = None, ax: Any = None, **line: Any) -> "matplotlib.axes.Axes":
    """``signal`` (default ``attitude_error_angle``) against time: the median over members and,
    for a batch, the band between the ``band`` percentiles (default 5-95 %), times ``scale``
    (e.g. ``180/π`` for degrees). Extra keywords go to the median's ``plot``."""
    signal = signal or ("attitude_error_angle" if "attitude_error_angle" in ds else next(iter(ds.data_vars)))
    y = scalar_signal(ds, signal, component, agent) * scale
    t = ds["time"].values
    ax = _axes(ax)
    vals = y.transpose("member", "time").values
    name = label or signal + ("" if component is None else f"[{component}]")
    (ln,) = ax.plot(t, np.nanmedian(vals, axis=0), label=name, **line)
    if vals.shape[0] > 1:
        lo, hi = np.nanpercentile(vals, band, axis=0)
        ax.fill_between(t, lo, hi, color=ln.get_color(), alpha=0.25, linewidth=0,
                        label=f"{band[0]:g}-{band[1]:g} % of {vals.shape[0]} members")
    units = ds[signal].attrs.get("units", "")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(name + (f" [{units}]" if units and scale == 1.0 else ""))
    ax.legend(loc="best", fontsize="small")
    ax.grid(True, alpha=0.3)
    return ax


def plot_metric(metrics: pd.DataFrame, metric: str | None = None, *, bins: int = 20, ax: Any = None,
                **hist: Any) -> "matplotlib.axes.Axes":
    """A histogram of ``metric`` (default: the first) over the members; members where it is
    not finite (``inf``: never settled) are counted in the title."""
    numeric = [c for c in metrics.columns if pd.api.types.is_numeric_dtype(metrics[c])]
    metric = metric or numeric[0]
    v = metrics[metric].to_numpy(dtype=float)
    fin = v[np.isfinite(v)]
    ax = _axes(ax)
    ax.hist(fin, bins=bins, **hist)
    ax.set_xlabel(metric)
    ax.set_ylabel("members")
    ax.set_title(f"{metric}: {fin.size} members" + (f", {v.size - fin.size} not finite" if fin.size < v.size else ""))
    return ax
