"""``attlab report PAPER --out DIR``: the paper's figures as PNG, every variant of a case
overlaid as in the paper, and an ``index.html`` with the claims table.

Figures are data in the scenario files (``figures:``); this module only draws them."""

from __future__ import annotations

import html
import re
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from attlab.claims import _run, claim_files, claim_test, row_json
from sim_core import kernel_cache
from sim_core.claims import evaluate
from sim_core.math import euler321_from_quat
from sim_core.scenario import ScenarioError, read_document, validate

LABELS = {"q": ["q0", "q1", "q2", "q3"], "euler321": ["yaw", "pitch", "roll"], "euler": ["roll", "pitch", "yaw"],
          "euler_rate": ["roll rate", "pitch rate", "yaw rate"], "euler_error": ["roll", "pitch", "yaw"]}


def _slug(s: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "_", s).strip("_").lower()


def _draw(fig_spec, results: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = fig_spec.variants or list(results)
    colors = ["tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange"]
    if fig_spec.path3d:
        # a quaternion signal: its 3-2-1 Euler angles in degrees; a 3-vector signal (a relative
        # position, say): the vector itself, start and end marked
        fig = plt.figure(figsize=(6.4, 5.2))
        ax = fig.add_subplot(projection="3d")
        quaternion = results[names[0]].signals[fig_spec.signal].shape[-1] == 4
        for c, n in zip(colors, names):
            x = results[n].signals[fig_spec.signal][0]
            if quaternion:
                e = np.degrees(np.unwrap(euler321_from_quat(x), axis=0))
                xyz = e[:, [2, 1, 0]]
            else:
                xyz = fig_spec.scale * x
            ax.plot(xyz[:, 0], xyz[:, 1], xyz[:, 2], color=c, label=n)
            if not quaternion:
                ax.scatter(*xyz[-1], color=c, marker="o", s=14)
        if quaternion:
            ax.set_xlabel("roll (deg)")
            ax.set_ylabel("pitch (deg)")
            ax.set_zlabel("yaw (deg)")
        else:
            ax.scatter(*(fig_spec.scale * results[names[0]].signals[fig_spec.signal][0, 0]), color="k", marker="x", s=30,
                       label="start")
            for set_label, axis in zip((ax.set_xlabel, ax.set_ylabel, ax.set_zlabel), "xyz"):
                set_label(f"{axis} ({fig_spec.ylabel})" if fig_spec.ylabel else axis)
        ax.legend(fontsize=8)
    else:
        first = results[names[0]].signals[fig_spec.signal][0]
        comps = 1 if (fig_spec.norm or fig_spec.cumulative_energy or first.ndim == 1 or fig_spec.component is not None) else first.shape[-1]
        fig, axes = plt.subplots(comps, 1, figsize=(6.4, 1.2 + 1.6 * comps), sharex=True, squeeze=False)
        for c, n in zip(colors, names):
            res = results[n]
            members = range(res.signals[fig_spec.signal].shape[0]) if fig_spec.all_members else [0]
            for m in members:
                _curves(fig_spec, axes, res.t, fig_spec.scale * res.signals[fig_spec.signal][m], c,
                        n if m == 0 else None, thin=fig_spec.all_members)
        for ax in axes[:, 0]:
            for b in fig_spec.bands:
                for v in (b, -b):
                    ax.axhline(v, color="k", ls="--", lw=0.8)
        if len(names) > 1:
            axes[0, 0].legend(fontsize=8)
        axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle(f"{fig_spec.id}: {fig_spec.title}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _curves(fig_spec, axes, t, x, color, label, thin=False) -> None:
    """One member's curves: the norm, one component, or every component in its own axes."""
    sel = t <= (fig_spec.t_max or t[-1]) + 1e-12
    if fig_spec.cumulative_energy:
        y = np.linalg.norm(x, axis=-1) ** 2
        series = [np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))])]
    elif fig_spec.norm:
        series = [np.linalg.norm(x, axis=-1) if x.ndim > 1 else np.abs(x)]
    elif fig_spec.component is not None:
        series = [x[:, fig_spec.component]]
    else:
        series = [x] if x.ndim == 1 else [x[:, i] for i in range(x.shape[-1])]
    for i, s in enumerate(series):
        ax = axes[i, 0]
        ax.plot(t[sel], s[sel], color=color, lw=0.4 if thin else 1.1, alpha=0.5 if thin else 1.0,
                label=label if i == 0 else None)
        if fig_spec.log:
            ax.set_yscale("log")
        lab = LABELS.get(fig_spec.signal, [f"{fig_spec.signal}[{j}]" for j in range(len(series))])
        ax.set_ylabel(fig_spec.ylabel if len(series) == 1 else lab[i] if i < len(lab) else str(i))
        ax.grid(alpha=0.3)


def write_report(paper: str, out: Path, jobs: int | None = None) -> Path:
    files = claim_files([paper])
    if not files:
        raise ScenarioError(f"{paper}: no scenarios with claims")
    out.mkdir(parents=True, exist_ok=True)
    tasks = []
    docs = {}
    for p in files:
        doc = read_document(p)
        sc = validate(doc, str(p))
        docs[str(p)] = (doc, sc)
        tasks += [(p, v) for v in (list(sc.variants) or [None])]
    results: dict[str, dict] = {str(p): {} for p in files}
    kernel_cache.ensure()  # workers only ever read a sealed kernel cache
    with ProcessPoolExecutor(max_workers=max(1, min(jobs or 2, len(tasks)))) as pool:
        for path, variant, res in pool.map(_run, tasks):
            results[path][variant] = res
    parts = [f"<!doctype html><meta charset='utf-8'><title>{html.escape(paper)} reproduction</title>",
             "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}td,th{padding:2px 8px;border-bottom:1px solid #ddd}"
             ".holds{color:#080}.FAILED{color:#c00;font-weight:bold}.mismatch{color:#a60}.NOW-HOLDS{color:#90c;font-weight:bold}"
             "img{max-width:48%}</style>",
             f"<h1>{html.escape(paper)}: reproduction report</h1>"]
    for p in files:
        doc, sc = docs[str(p)]
        res = results[str(p)]
        rows, _ = evaluate(doc, str(p), res)
        parts.append(f"<h2>{html.escape(sc.name)}</h2><p>{html.escape(sc.description)}</p>")
        parts.append("<table><tr><th>claim</th><th>kind</th><th>paper says</th><th>paper</th><th>measured</th><th>test</th>"
                     "<th>holds</th><th>status</th><th>reason</th></tr>")
        for r in rows:
            d = row_json(r)
            meas = d.get("measured_text") or ("-" if d["measured"] is None else f"{d['measured']:.4g}")
            parts.append(
                f"<tr><td>{html.escape(r.claim)}</td><td>{html.escape(r.kind)}</td><td>{html.escape(r.quote)}</td>"
                f"<td>{'-' if r.paper is None else r.paper}</td><td>{meas}</td><td>{html.escape(claim_test(r))}</td>"
                f"<td>{'yes' if r.holds else 'no'}</td><td class='{r.status}'>{r.status}</td>"
                f"<td>{html.escape(r.reason or '')}</td></tr>")
        parts.append("</table>")
        for f in sc.figures:
            key = list(res)[0] if None in res else None
            fres = res if key is None else {"run": res[None]}
            name = f"{_slug(sc.name)}_{_slug(f.id)}.png"
            _draw(f, fres, out / name)
            parts.append(f"<img src='{name}' alt='{html.escape(f.id)}'>")
    index = out / "index.html"
    index.write_text("\n".join(parts))
    return index
