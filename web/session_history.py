"""What a live session keeps of its run for download: one row per rendered frame (30 Hz of
wall time) since the start or the last reset, of the main run's frame signals (member 0),
the comparison's (with a comparison on) and the ensemble's median and 5-95 % band of each
charted series (with an ensemble on).

Memory is bounded whatever the run's length or speed: past :data:`MAX_ROWS` rows every other
row is dropped and only every second frame is kept from then on, so the history always
spans the whole run at a coarser spacing (at most :data:`MAX_ROWS` rows of a few dozen
numbers each, a few MB).

:meth:`SessionHistory.csv` writes the rows as CSV, a column per signal component
(``omega[0]``, ``compare.omega[0]``, ``ensemble.p50.attitude_error_angle[0]``), a cell left
empty where a row has no value (before a comparison started, say);
:meth:`SessionHistory.png` draws the charts of the plant kind's view (:mod:`web.scenes`) over
the whole history: main solid, comparison dashed, ensemble median dotted inside its band.
"""

from __future__ import annotations

import csv
import io

import numpy as np

MAX_ROWS = 20_000
PNG_POINTS = 2_000  # points a trace of the PNG draws at most


class SessionHistory:
    def __init__(self, charts: list, frame_signals: tuple[str, ...]):
        self.charts = charts  # (title, signal, extractor) of the plant kind's view
        # the frame's signals and those the charts draw
        self.frame_signals = tuple(dict.fromkeys(tuple(frame_signals) + tuple(c[1] for c in charts)))
        self.clear()

    def clear(self) -> None:
        self.rows: list[dict[str, np.ndarray]] = []
        self.stride, self._skip = 1, 0

    def push(self, t: float, sig: dict, compare: dict | None = None, ensemble: dict | None = None) -> None:
        """One frame of batched signals: the main run's and the comparison's (member 0 kept),
        the ensemble's (kept as the p5 / median / p95 of each charted series)."""
        self._skip = (self._skip + 1) % self.stride
        if self._skip:
            return
        ensemble_bands = None
        if ensemble is not None:
            from web.plots import percentiles

            ensemble_bands = {name: percentiles(fn(ensemble[name])) for _, name, fn in self.charts if name in ensemble}
        row: dict[str, np.ndarray] = {"t": np.array([t])}
        for k in self.frame_signals:
            if k in sig:
                row[k] = np.array(sig[k][0], dtype=float)
            if compare is not None and k in compare:
                row["compare." + k] = np.array(compare[k][0], dtype=float)
        for k, band in (ensemble_bands or {}).items():
            for name, b in zip(("p5", "p50", "p95"), band):
                row[f"ensemble.{name}.{k}"] = np.array(b, dtype=float)
        self.rows.append(row)
        if len(self.rows) > MAX_ROWS:
            self.rows = self.rows[::2]
            self.stride *= 2

    # ------------------------------------------------------------ downloads

    def columns(self) -> list[tuple[str, tuple[int, ...]]]:
        """(key, shape) of every column group, in first-seen order."""
        seen: dict[str, tuple[int, ...]] = {}
        for r in self.rows:
            for k, v in r.items():
                seen.setdefault(k, v.shape)
        return list(seen.items())

    def csv(self) -> str:
        cols = self.columns()
        out = io.StringIO()
        w = csv.writer(out, lineterminator="\n")
        head = []
        for k, shape in cols:
            head += [k] if k == "t" or not shape else [f"{k}[{','.join(map(str, i))}]" for i in np.ndindex(*shape)]
        w.writerow(head)
        for r in self.rows:
            line: list[str] = []
            for k, shape in cols:
                v = r.get(k)
                n = int(np.prod(shape))
                line += [""] * n if v is None or v.shape != shape else \
                    [repr(float(x)) if np.isfinite(x) else "" for x in v.ravel()]
            w.writerow(line)
        return out.getvalue()

    def _series(self, key: str, fn) -> tuple[np.ndarray, np.ndarray] | None:
        """Times and extracted chart series (T, n) of the rows that carry ``key``."""
        rows = [r for r in self.rows if key in r]
        rows = rows[::max(1, -(-len(rows) // PNG_POINTS))]
        if not rows:
            return None
        t = np.array([r["t"][0] for r in rows])
        raw = np.stack([r[key] for r in rows])  # the time axis stands for the member axis
        return t, np.asarray(fn(raw), dtype=float).reshape(len(rows), -1)

    def png(self, title: str) -> bytes:
        """The view's charts over the whole history, as one PNG (bounded size: 4 charts at most
        per column, 100 dpi)."""
        import matplotlib

        matplotlib.use("Agg")
        from matplotlib.figure import Figure

        from web.plots import COLORS

        charts = [c for c in self.charts if any(c[1] in r for r in self.rows)] or self.charts[:1]
        fig = Figure(figsize=(8.0, 2.2 * max(1, len(charts))), dpi=100)
        fig.suptitle(title)
        for i, (name, signal, fn) in enumerate(charts):
            ax = fig.add_subplot(len(charts), 1, i + 1)
            ax.set_title(name, fontsize=9, loc="left")
            for key, style in ((signal, "-"), ("compare." + signal, "--")):
                s = self._series(key, fn)
                if s is None:
                    continue
                for j in range(s[1].shape[1]):
                    ax.plot(s[0], s[1][:, j], style, color=COLORS[j % len(COLORS)], lw=1.2,
                            label=f"{j}" + (" compare" if key.startswith("compare.") else ""))
            lo, mid, hi = (self._series(f"ensemble.{p}.{signal}", lambda a: a) for p in ("p5", "p50", "p95"))
            if mid is not None:
                for j in range(mid[1].shape[1]):
                    c = COLORS[j % len(COLORS)]
                    ax.fill_between(lo[0], lo[1][:, j], hi[1][:, j], color=c, alpha=0.15, lw=0)
                    ax.plot(mid[0], mid[1][:, j], ":", color=c, lw=1.0)
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=8)
        if charts:
            fig.axes[-1].set_xlabel("t [s]")
        fig.tight_layout()
        buf = io.BytesIO()
        fig.savefig(buf, format="png")
        return buf.getvalue()
