"""The gallery's pictures: a small SVG per scenario, drawn server-side from a short nominal
run (Euler angles over time, or each spacecraft's attitude error for a formation) with a
sketch of the vehicle kind in a corner.

A picture is drawn once and kept under ``<data dir>/cache/gallery/``, named by the hash of
the scenario's resolved document and of this module's drawing version, so an edited
scenario gets a new picture and an unchanged one is never drawn again. Several server
processes may ask for the same picture at once: each takes an exclusive lock on the
picture's lock file, looks again, and only the first draws it; the SVG is written to a
temporary file and moved into place with ``os.replace``, so a reader sees a whole picture
or none, and a temporary file left by a process killed half-way is never read (and is
removed once it is old). The cost is bounded: one member, at most :data:`MAX_STEPS`
integration steps (the step made coarser, up to :data:`MAX_COARSEN` times, for long runs;
back to the scenario's own step if the coarser run diverges)."""

from __future__ import annotations

import copy
import fcntl
import hashlib
import json
import math
import os
import threading
import time
from pathlib import Path
from typing import Optional

import numpy as np

from sim_core.math import euler321_from_quat, quat_angle, quat_error
from sim_core.scenario import read_document, validate

#: bump when the drawing changes, so that cached pictures are drawn anew
VERSION = "2"
MAX_STEPS = 300
MAX_COARSEN = 10
SAMPLES = 100
WIDTH, HEIGHT = 320, 150
#: a temporary file older than this is a leftover of a killed process
STALE_TEMP_SECONDS = 600.0
_COLORS = ["#d62728", "#2ca02c", "#1f77b4", "#9467bd", "#ff7f0e", "#8c564b"]

_local_locks: dict[str, threading.Lock] = {}
_local_guard = threading.Lock()


def picture_key(doc: dict) -> str:
    """The cache name of a scenario's picture: the hash of its resolved document (``extends``
    merged) and of the drawing version."""
    text = json.dumps(doc, sort_keys=True, default=str, separators=(",", ":"))
    return hashlib.sha256(f"{VERSION}\n{text}".encode()).hexdigest()[:24]


def cache_dir(data_dir: Path) -> Path:
    return Path(data_dir) / "cache" / "gallery"


def _local_lock(key: str) -> threading.Lock:
    with _local_guard:
        return _local_locks.setdefault(key, threading.Lock())


def cached_by_key(key: str, data_dir: Path) -> Optional[bytes]:
    """The cached SVG named ``key`` (:func:`picture_key`), or None."""
    return _read(cache_dir(data_dir) / f"{key}.svg")


def picture(path: Path, data_dir: Path) -> tuple[bytes, bool]:
    """The SVG of the scenario file ``path`` and whether it came from the cache."""
    doc = read_document(path)
    key = picture_key(doc)
    folder = cache_dir(data_dir)
    final = folder / f"{key}.svg"
    data = _read(final)
    if data is not None:
        return data, True
    folder.mkdir(parents=True, exist_ok=True)
    with _local_lock(key):  # threads of this process; the file lock below is per process
        with open(folder / f"{key}.lock", "a+b") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            try:
                data = _read(final)
                if data is not None:
                    return data, True
                data = draw(doc, plant_kind=str(doc.get("plant", {}).get("kind", ""))).encode()
                tmp = folder / f".{key}.{os.getpid()}.{threading.get_ident()}.tmp"
                with open(tmp, "wb") as f:
                    f.write(data)
                    f.flush()
                    os.fsync(f.fileno())
                os.replace(tmp, final)
            finally:
                fcntl.flock(lock, fcntl.LOCK_UN)
    _remove_stale_temps(folder)
    return data, False


def _read(final: Path) -> Optional[bytes]:
    try:
        data = final.read_bytes()
    except FileNotFoundError:
        return None
    # written whole by os.replace; anything else (a file put there by hand) is drawn anew
    return data if data.startswith(b"<svg") and data.rstrip().endswith(b"</svg>") else None


def _remove_stale_temps(folder: Path) -> None:
    now = time.time()
    for p in folder.glob(".*.tmp"):
        try:
            if now - p.stat().st_mtime > STALE_TEMP_SECONDS:
                p.unlink()
        except FileNotFoundError:
            pass


# ------------------------------------------------------------------------------ the run

def _short_document(doc: dict, coarsen: int) -> dict:
    d = copy.deepcopy(doc)
    d["dispersions"], d["events"], d["claims"], d["figures"], d["metrics"], d["variants"] = [], [], [], [], [], {}
    integ = d["integrator"]
    h, duration = float(integ["step"]), float(integ["duration"])
    n = int(round(duration / h))
    factor = 1
    if coarsen > 1 and n > MAX_STEPS:
        factor = min(coarsen, n // MAX_STEPS)
        cp = integ.get("control_period")
        while factor > 1 and cp is not None and abs(cp / (h * factor) - round(cp / (h * factor))) > 1e-6:
            factor -= 1
    step = h * factor
    steps = min(MAX_STEPS, n // factor)
    integ.update(step=step, duration=steps * step, record_every=1)
    integ.pop("method", None)
    return d


def trace(doc: dict) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Times, traces (``(samples, lines)``, degrees) and line names of a short nominal run."""
    from sim_core.simulation import Simulation

    for coarsen in (MAX_COARSEN, 3, 1):  # coarser steps first; the scenario's own if they diverge
        d = _short_document(doc, coarsen)
        sim = Simulation(validate(d, "gallery picture"), compiled=False)
        formation = hasattr(sim.plant, "n_agents")
        every = max(1, sim.n_steps // SAMPLES)
        ts, ys = [], []
        while True:
            q = sim.plant.truth(sim.layout_plant(sim.x))["q"]
            with np.errstate(all="ignore"):
                if formation:
                    y = np.rad2deg(quat_angle(quat_error(q, sim.ref["q"][:, None, :])))[0]
                else:
                    y = np.rad2deg(euler321_from_quat(q))[0]
            ts.append(sim.t)
            ys.append(np.atleast_1d(y))
            if sim.k >= sim.n_steps or sim.frozen.any():
                break
            sim.step(every)
        if not sim.frozen.any() or coarsen == 1:
            break
    names = [f"SC{i + 1}" for i in range(len(ys[0]))] if formation else ["yaw", "pitch", "roll"]
    return np.array(ts), np.array(ys), names


# ------------------------------------------------------------------------------ drawing

def _esc(s: str) -> str:
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


def _num(v: float) -> str:
    if v == 0 or not math.isfinite(v):
        return "0"
    a = abs(v)
    return f"{v:.0f}" if a >= 10 else (f"{v:.1f}" if a >= 1 else f"{v:.2g}")


def sketch(kind: str, x: float, y: float) -> str:
    """A 36×36 sketch of the vehicle kind with its top-left corner at (x, y)."""
    g = f'<g class="vehicle" transform="translate({x},{y})" fill="none" stroke="#444" stroke-width="1.2">'
    if kind == "quadrotor_attitude":
        body = ('<line x1="8" y1="8" x2="28" y2="28"/><line x1="28" y1="8" x2="8" y2="28"/>'
                + "".join(f'<circle cx="{cx}" cy="{cy}" r="6"/>' for cx, cy in ((8, 8), (28, 8), (8, 28), (28, 28)))
                + '<rect x="15" y="15" width="6" height="6" fill="#444"/>')
    elif kind == "formation":
        pts = [(18, 5), (31, 18), (18, 31), (5, 18)]
        body = ('<polygon points="' + " ".join(f"{a},{b}" for a, b in pts) + '" stroke-dasharray="2 2"/>'
                + "".join(f'<rect x="{a - 3}" y="{b - 3}" width="6" height="6" fill="#ddd"/>' for a, b in pts))
    elif kind == "relative_pose":
        body = ('<rect x="2" y="20" width="10" height="10" fill="#ddd"/><line x1="0" y1="25" x2="2" y2="25"/>'
                '<line x1="12" y1="25" x2="14" y2="25"/><line x1="13" y1="22" x2="23" y2="12" stroke-dasharray="2 2"/>'
                '<rect x="23" y="4" width="11" height="11" fill="#bbb"/>')
    else:  # a rigid spacecraft: a bus with two solar panels
        body = ('<rect x="13" y="12" width="10" height="12" fill="#ddd"/>'
                '<rect x="1" y="14" width="10" height="8" fill="#cde"/><rect x="25" y="14" width="10" height="8" fill="#cde"/>'
                '<line x1="11" y1="18" x2="13" y2="18"/><line x1="23" y1="18" x2="25" y2="18"/>')
    return g + body + "</g>"


def draw(doc: dict, plant_kind: str = "") -> str:
    """The SVG of one scenario's picture (a run that fails draws the sketch and a note)."""
    try:
        t, y, names = trace(doc)
        note = None
    except Exception as e:  # a scenario that cannot run still gets a picture
        t, y, names, note = np.zeros(0), np.zeros((0, 0)), [], f"no preview: {type(e).__name__}"
    left, right, top, bottom = 34, 8, 8, 20
    pw, ph = WIDTH - left - right, HEIGHT - top - bottom
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
             f'viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="9">',
             f'<rect width="{WIDTH}" height="{HEIGHT}" fill="#fff"/>',
             f'<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="#fafafa" stroke="#ccc"/>']
    finite = y[np.isfinite(y)] if y.size else y
    if t.size > 1 and finite.size:
        lo, hi = float(finite.min()), float(finite.max())
        if hi - lo < 1e-9:
            lo, hi = lo - 1, hi + 1
        pad = 0.05 * (hi - lo)
        lo, hi = lo - pad, hi + pad
        t0, t1 = float(t[0]), float(t[-1]) or 1.0

        def px(tv):
            return left + pw * (tv - t0) / (t1 - t0)

        def py(v):
            return top + ph * (hi - v) / (hi - lo)

        if lo < 0 < hi:
            parts.append(f'<line x1="{left}" y1="{py(0):.1f}" x2="{left + pw}" y2="{py(0):.1f}" stroke="#ddd"/>')
        for j in range(y.shape[1]):
            pts = " ".join(f"{px(a):.1f},{py(b):.1f}" for a, b in zip(t, y[:, j]) if math.isfinite(b))
            parts.append(f'<polyline fill="none" stroke="{_COLORS[j % len(_COLORS)]}" stroke-width="1.3" points="{pts}"/>')
        parts.append(f'<text x="{left - 3}" y="{top + 8}" text-anchor="end">{_num(hi)}</text>')
        parts.append(f'<text x="{left - 3}" y="{top + ph}" text-anchor="end">{_num(lo)}</text>')
        parts.append(f'<text x="{left}" y="{HEIGHT - 6}">0</text>')
        parts.append(f'<text x="{left + pw}" y="{HEIGHT - 6}" text-anchor="end">{_num(t1)} s</text>')
        what = "attitude error, deg" if names and names[0].startswith("SC") else "Euler 3-2-1, deg"
        parts.append(f'<text x="{left + pw / 2}" y="{HEIGHT - 6}" text-anchor="middle" fill="#666">{what}</text>')
        for j, n in enumerate(names[:6]):
            parts.append(f'<text x="{left + 4 + 34 * j}" y="{top + 10}" fill="{_COLORS[j % len(_COLORS)]}">{_esc(n)}</text>')
    else:
        parts.append(f'<text x="{left + 8}" y="{top + ph / 2}" fill="#888">{_esc(note or "no preview")}</text>')
    parts.append(f'<rect x="{WIDTH - right - 42}" y="{top + 2}" width="40" height="40" fill="#fff" fill-opacity="0.85"/>')
    parts.append(sketch(plant_kind, WIDTH - right - 40, top + 4))
    parts.append("</svg>")
    return "".join(parts)
