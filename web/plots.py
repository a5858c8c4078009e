"""Rolling uPlot charts of the signals that matter for each plant kind (the kind's view,
:mod:`web.scenes`, says which), and the live metric readout (settling time so far, energy so
far). With a comparison on, every chart also draws the compare run's traces (dashed) and the
readout shows both runs side by side; with a Monte Carlo ensemble on, every chart draws the
members' median and their 5-95 % band."""

from __future__ import annotations

import warnings
from collections import deque

import numpy as np

WINDOW = 400
COLORS = ["#d62728", "#2ca02c", "#1f77b4", "#9467bd", "#ff7f0e", "#8c564b"]
PERCENTILES = (5.0, 50.0, 95.0)
ASPECT = 2.8  # width / height of a chart: two fit under the run controls at 1366x768


def chart_specs(sim) -> list:
    """(title, signal, extractor: batched signal → (members, series)) for this plant."""
    from web.scenes import view_for

    return view_for(sim).charts(sim)


def percentiles(values: np.ndarray) -> np.ndarray:
    """p5, median and p95 over the members (axis 0) of finite values: (3, ...)."""
    v = np.asarray(values, dtype=float)
    v = np.where(np.isfinite(v), v, np.nan)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a signal on which every member diverged
        out = np.nanpercentile(v, PERCENTILES, axis=0)
    return np.where(np.isfinite(out), out, 0.0)


class _Run:
    """The readout's accumulators of one run (main or compare)."""

    def __init__(self):
        self.energy, self.last_t, self.last_above = 0.0, 0.0, 0.0

    def push(self, t: float, sig: dict) -> None:
        dt = max(0.0, t - self.last_t)
        self.last_t = t
        if "torque" in sig:
            self.energy += float(np.sum(sig["torque"][0] ** 2)) * dt
        if "attitude_error_angle" in sig and np.max(sig["attitude_error_angle"][0]) > np.radians(1.0):
            self.last_above = t

    def settle(self) -> str:
        return f"{self.last_above:.2f} s" if self.last_above is not None else "-"


class LivePlots:
    def __init__(self, gui, sim, order: float | None = None):
        """``order``: where in the panel the readout and the charts go (Viser's order; after
        everything else when None)."""
        import viser.uplot as up

        self.up = up
        self.gui = gui
        self.sim = sim
        self.t = deque(maxlen=WINDOW)
        self.charts = []
        self.compare: str | None = None  # the compare run's controller
        self.members = 0  # Monte Carlo members
        sig = sim.signals_now()
        step = 0.001  # between ``order`` and the next element's order (Viser numbers them 1, 2, ...)
        self.metrics = gui.add_markdown("", order=order)
        for i, (title, name, fn) in enumerate(chart_specs(sim)):
            if name not in sig:
                continue
            n = np.asarray(fn(sig[name])).shape[-1]
            at = None if order is None else order + step * (i + 1)
            self.charts.append({"h": self._chart(title, n, order=at), "title": title, "name": name, "fn": fn, "n": n,
                                "main": deque(maxlen=WINDOW),
                                "compare": deque(maxlen=WINDOW), "ensemble": deque(maxlen=WINDOW)})
        self._relayout = False
        self.reset()

    @property
    def energy(self) -> float:
        return self.main.energy

    @property
    def last_above(self):
        return self.main.last_above

    @property
    def last_t(self) -> float:
        return self.main.last_t

    # ------------------------------------------------------------ layout

    def _chart(self, title: str, n: int, order: float | None = None):
        # x is the simulated time in seconds (not a date)
        return self.gui.add_uplot(self._data(n, 2), self._series(n), bands=self._bands(n), title=title, aspect=ASPECT,
                                  scales={"x": self.up.Scale(time=False)}, order=order)

    def _series(self, n: int) -> tuple:
        up = self.up
        out = [up.Series(label="t")]
        out += [up.Series(label=f"{i}", stroke=COLORS[i % len(COLORS)], width=1.5) for i in range(n)]
        if self.compare:
            out += [up.Series(label=f"{i} {self.compare}", stroke=COLORS[i % len(COLORS)] + "aa", width=1.5,
                              dash=(6.0, 4.0)) for i in range(n)]
        if self.members:
            for i in range(n):
                c = COLORS[i % len(COLORS)]
                out += [up.Series(label=f"{i} p95", stroke=c + "40", width=0.5),
                        up.Series(label=f"{i} median", stroke=c + "99", width=1.0, dash=(2.0, 2.0)),
                        up.Series(label=f"{i} p5", stroke=c + "40", width=0.5)]
        return tuple(out)

    def _bands(self, n: int):
        if not self.members:
            return None
        first = 1 + n + (n if self.compare else 0)
        return tuple(self.up.Band(series=(first + 3 * i, first + 3 * i + 2), fill=COLORS[i % len(COLORS)] + "26")
                     for i in range(n))

    def _data(self, n: int, length: int) -> tuple:
        k = 1 + n * (1 + (1 if self.compare else 0) + (3 if self.members else 0))
        return tuple(np.zeros(length) for _ in range(k))

    def set_mode(self, compare: str | None, members: int) -> None:
        """Draw the compare run (its controller's name) and / or ``members`` ensemble members
        from now on; the history restarts so that every trace covers the same window."""
        if compare == self.compare and members == self.members:
            return
        self.compare, self.members = compare, members
        self.reset()
        self._relayout = True

    def reset(self) -> None:
        self.t.clear()
        for c in self.charts:
            c["main"].clear()
            c["compare"].clear()
            c["ensemble"].clear()
        self.main, self.other = _Run(), _Run()

    # ------------------------------------------------------------ data

    def rows(self, sig: dict, compare: dict | None = None, ensemble: dict | None = None) -> dict:
        """One frame's chart rows (main, compare, ensemble bands per chart, as this panel's mode
        draws them) from batched signals; :meth:`push` takes them, and a second panel of the same
        run and mode (the presenter view's) takes the same rows instead of computing them again."""
        out = {"key": (tuple(c["name"] for c in self.charts), self.compare, self.members), "charts": []}
        for c in self.charts:
            fn, name = c["fn"], c["name"]
            main = np.asarray(fn(sig[name][:1]), dtype=float)[0]
            cmp_ = ens = None
            if self.compare:
                cmp_ = (np.asarray(fn(compare[name][:1]), dtype=float)[0] if compare and name in compare
                        else np.zeros(c["n"]))
            if self.members:
                ens = percentiles(fn(ensemble[name])) if ensemble and name in ensemble else np.zeros((3, c["n"]))
            out["charts"].append((main, cmp_, ens))
        return out

    def push(self, t: float, sig: dict, compare: dict | None = None, ensemble: dict | None = None,
             rows: dict | None = None) -> dict:
        """Append one frame (``rows`` from :meth:`rows` of a panel in the same mode, or computed
        here); returns the rows taken."""
        if rows is None or rows["key"] != (tuple(c["name"] for c in self.charts), self.compare, self.members):
            rows = self.rows(sig, compare, ensemble)
        self.t.append(t)
        for c, (main, cmp_, ens) in zip(self.charts, rows["charts"]):
            c["main"].append(main)
            if self.compare:
                c["compare"].append(cmp_)
            if self.members:
                c["ensemble"].append(ens)
        self.main.push(t, sig)
        if self.compare and compare:
            self.other.push(t, compare)
        return rows

    def draw(self, status: str) -> None:
        if self._relayout:
            for c in self.charts:  # a new chart in the old one's place: its scales start afresh
                old = c["h"]
                c["h"] = self._chart(c["title"], c["n"], order=old.order)
                old.remove()
            self._relayout = False
        if len(self.t) >= 2:
            tt = np.asarray(self.t)
            for c in self.charts:
                arr = np.asarray(c["main"])
                cols = [arr[:, i] for i in range(c["n"])]
                if self.compare:
                    cmp_ = np.asarray(c["compare"])
                    cols += [cmp_[:, i] for i in range(c["n"])]
                if self.members:
                    ens = np.asarray(c["ensemble"])  # (time, 3, n): p5, median, p95
                    for i in range(c["n"]):
                        cols += [ens[:, 2, i], ens[:, 1, i], ens[:, 0, i]]
                c["h"].data = (tt,) + tuple(cols)
        self.metrics.content = self.readout(status)

    def readout(self, status: str) -> str:
        head = f"**t = {self.main.last_t:.2f} s** · status: {status}"
        if not self.compare:
            text = (f"{head}  \nlast time error > 1°: {self.main.settle()} · energy ∫‖τ‖² dt = {self.main.energy:.3f}")
        else:
            main = self.sim.switches().get("controller", "main")
            text = (f"{head}\n\n| | main ({main}) | compare ({self.compare}) |\n|---|---|---|\n"
                    f"| last time error > 1° | {self.main.settle()} | {self.other.settle()} |\n"
                    f"| energy ∫‖τ‖² dt | {self.main.energy:.3f} | {self.other.energy:.3f} |")
        if self.members:
            text += f"\n\nMonte Carlo: {self.members} members (median and 5-95 % band in every chart)"
        return text
