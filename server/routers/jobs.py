"""``/api/jobs``: submit, list, inspect, cancel, follow and fetch batch jobs."""

from __future__ import annotations

import asyncio
import csv
import io
import json
from typing import Annotated, Optional

import numpy as np
from fastapi import APIRouter, HTTPException, Query, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import JSONResponse, Response, StreamingResponse
from pydantic import BaseModel, Field

from server.job_request import RequestError, resolve
from server.models import ErrorResponse, JobAccepted, JobInfo, JobRequest
from server.origin import origin_allowed
from server.storage import TERMINAL, npz_header

router = APIRouter(prefix="/api/jobs", tags=["jobs"])


def _info(request: Request, row) -> JobInfo:
    manager = request.app.state.manager
    req = json.loads(row["request"])
    progress, pids = manager.progress(row["id"])
    if row["status"] == "done" or row["status"] == "diverged":
        progress = 1.0
    n_points = 1
    for v in (req.get("sweep") or {}).values():
        n_points *= len(v)
    return JobInfo(id=row["id"], scenario=row["scenario"], status=row["status"], progress=progress,
                   created=row["created"], started=row["started"], finished=row["finished"], error=row["error"],
                   members=req.get("members", 1), sweep_points=n_points, chunks=row["n_chunks"], workers=pids,
                   result_sha256=row["result_sha256"])


def _row(request: Request, job_id: str):
    row = request.app.state.storage.job(job_id)
    if row is None:
        raise HTTPException(404, f"no job {job_id!r}")
    return row


@router.post("", status_code=202, response_model=JobAccepted, responses={413: {"model": ErrorResponse}, 422: {"model": ErrorResponse}})
def submit(body: JobRequest, request: Request) -> JobAccepted:
    cfg = request.app.state.config
    storage = request.app.state.storage
    if storage.count_active_jobs() >= cfg.limits.max_queued_jobs:
        raise RequestError(413, [{"path": "queue", "message": f"{cfg.limits.max_queued_jobs} jobs already waiting; try later"}])
    job = resolve(body, cfg.limits)
    job_id = request.app.state.manager.submit(job, body.model_dump())
    return JobAccepted(id=job_id, status="queued", url=f"/api/jobs/{job_id}")


@router.get("", response_model=list[JobInfo])
def list_jobs(request: Request, limit: int = Query(1000, ge=1, le=10000)) -> list[JobInfo]:
    return [_info(request, r) for r in request.app.state.storage.jobs(limit)]


@router.get("/{job_id}", response_model=JobInfo, responses={404: {"model": ErrorResponse}})
def get_job(job_id: str, request: Request) -> JobInfo:
    return _info(request, _row(request, job_id))


@router.delete("/{job_id}", response_model=JobInfo, responses={404: {"model": ErrorResponse}})
def cancel_job(job_id: str, request: Request) -> JobInfo:
    _row(request, job_id)
    request.app.state.manager.cancel(job_id)
    return _info(request, _row(request, job_id))


async def _follow(request: Request, job_id: str):
    last = None
    while True:
        info = _info(request, _row(request, job_id)).model_dump()
        msg = {k: info[k] for k in ("id", "status", "progress", "error")}
        if msg != last:
            yield msg
            last = msg
        if info["status"] in TERMINAL:
            return
        await asyncio.sleep(0.2)


@router.get("/{job_id}/events", responses={404: {"model": ErrorResponse}})
async def job_events(job_id: str, request: Request) -> StreamingResponse:
    """Server-sent events: ``data: {id, status, progress, error}`` on every change, until the job ends."""
    _row(request, job_id)

    async def stream():
        async for msg in _follow(request, job_id):
            yield f"data: {json.dumps(msg)}\n\n"

    return StreamingResponse(stream(), media_type="text/event-stream")


@router.websocket("/{job_id}/ws")
async def job_ws(websocket: WebSocket, job_id: str):
    if not origin_allowed(websocket.headers, websocket.app.state.config.cors_origins):
        await websocket.close(code=1008)  # before accept: the handshake is answered 403
        return
    await websocket.accept()
    if websocket.app.state.storage.job(job_id) is None:
        await websocket.send_json({"error": f"no job {job_id!r}"})
        await websocket.close(code=4404)
        return
    try:
        async for msg in _follow(websocket, job_id):
            await websocket.send_json(msg)
        await websocket.close()
    except WebSocketDisconnect:
        pass


# bytes one recorded float takes in each format (CSV: repr of a float64 and a comma)
_BYTES_PER_VALUE = {"npz": 8, "json": 24, "csv": 25}


def _select(request: Request, job_id: str, members: Optional[str], signals: Optional[str], fmt: str):
    row = _row(request, job_id)
    if row["status"] not in ("done", "diverged"):
        raise HTTPException(409, f"job {job_id} is {row['status']}; results exist once it is done")
    storage = request.app.state.storage
    z = storage.open_result(job_id, row["result_sha256"])
    names = sorted(k[len("signal__"):] for k in z.files if k.startswith("signal__"))
    chosen = names if not signals else [s.strip() for s in signals.split(",") if s.strip()]
    unknown = [s for s in chosen if s not in names]
    if unknown:
        raise RequestError(422, [{"path": "signals", "message": f"unknown signals {unknown}; recorded: {names}"}])
    n = z["point"].shape[0]
    if members:
        try:
            idx = list(dict.fromkeys(int(m) for m in members.split(",") if m.strip()))  # each member once, in order
        except ValueError:
            raise RequestError(422, [{"path": "members", "message": "expected comma-separated member indices"}]) from None
        bad = [i for i in idx if not 0 <= i < n]
        if bad:
            raise RequestError(422, [{"path": "members", "message": f"members {bad[:10]} not in [0, {n - 1}]"}])
    else:
        idx = list(range(n))
    # what the answer would weigh, from the arrays' headers, before any data is read
    per_member = sum(int(np.prod(npz_header(z, f"signal__{s}")[0][1:], dtype=np.int64)) for s in chosen)
    size = per_member * len(idx) * _BYTES_PER_VALUE[fmt]
    limit = request.app.state.config.limits.max_response_bytes
    if size > limit:
        raise RequestError(413, [{"path": "members", "message":
                                  f"the response would be about {size / 1e6:.3g} MB ({len(idx)} members × {per_member} values "
                                  f"as {fmt}); at most {limit / 1e6:.3g} MB: ask for fewer members or signals"}])
    return z, chosen, idx


@router.get("/{job_id}/result", responses={404: {"model": ErrorResponse}, 409: {"model": ErrorResponse}})
def job_result(job_id: str, request: Request, format: Optional[str] = Query(None, pattern="^(json|csv|npz)$"),
               members: Optional[str] = Query(None, description="comma-separated member indices"),
               signals: Optional[str] = Query(None, description="comma-separated signal names")):
    """Without ``format``: the summary (metrics per member, statistics). With it: the signals."""
    row = _row(request, job_id)
    if format is None:
        if row["status"] not in ("done", "diverged"):
            raise HTTPException(409, f"job {job_id} is {row['status']}; results exist once it is done")
        return JSONResponse(json.loads((request.app.state.storage.job_dir(job_id) / "summary.json").read_text()))
    z, chosen, idx = _select(request, job_id, members, signals, format)
    t = z["t"]
    if format == "npz":
        buf = io.BytesIO()
        np.savez_compressed(buf, t=t, members=np.asarray(idx), **{s: z[f"signal__{s}"][idx] for s in chosen})
        return Response(buf.getvalue(), media_type="application/octet-stream",
                        headers={"Content-Disposition": f"attachment; filename={job_id}.npz"})
    if format == "json":
        def clean(a):
            a = np.asarray(a, dtype=float)
            return np.where(np.isfinite(a), a, np.nan).tolist()
        return JSONResponse({"t": t.tolist(), "members": idx,
                             "signals": {s: clean(z[f"signal__{s}"][idx]) for s in chosen}})
    out = io.StringIO()
    w = csv.writer(out)
    cols = []
    for s in chosen:
        shape = z[f"signal__{s}"].shape[2:]
        cols += [(s, ix, f"{s}_{'_'.join(map(str, ix))}" if ix else s) for ix in (np.ndindex(shape) if shape else [()])]
    w.writerow(["member", "t"] + [c[2] for c in cols])
    arrays = {s: z[f"signal__{s}"] for s in chosen}
    for m in idx:
        for k in range(len(t)):
            w.writerow([m, repr(float(t[k]))] + [repr(float(arrays[s][(m, k) + ix])) for s, ix, _ in cols])
    return Response(out.getvalue(), media_type="text/csv")


# ------------------------------------------------------------------------------ digest
# What the job page draws, summarised on the server: a histogram per metric, the p5/p50/p95
# envelope of each recorded signal component over time, the sweep curve and the claims. Its
# cost is bounded before any data is read: the time axis is sampled (the merged result is an
# uncompressed NPZ, so only the sampled rows are read), and the values read and the answer's
# size are checked against ``max_response_bytes`` first.

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
MAX_COMPONENTS = 16  # envelopes per signal (a formation's many agents: the first 16)
MAX_SERIES = 96  # envelopes in one digest


class MetricHistogram(BaseModel):
    name: str
    edges: list[FiniteFloat] = Field(description="bin edges, one more than counts (empty when no value is finite)")
    counts: list[int]
    non_finite: int = Field(description="members whose value is NaN or infinite (not in any bin)")
    p5: Optional[FiniteFloat]
    p50: Optional[FiniteFloat]
    p95: Optional[FiniteFloat]


class SignalEnvelope(BaseModel):
    signal: str
    component: str = Field(description="the component's index, e.g. '2' or '1_0' ('' for a scalar signal)")
    p5: list[Optional[FiniteFloat]] = Field(description="per sample of t; null where no member is finite")
    p50: list[Optional[FiniteFloat]]
    p95: list[Optional[FiniteFloat]]


class SweepMetric(BaseModel):
    mean: list[Optional[FiniteFloat]]
    p5: list[Optional[FiniteFloat]]
    p50: list[Optional[FiniteFloat]]
    p95: list[Optional[FiniteFloat]]


class SweepCurve(BaseModel):
    paths: list[str]
    x: Optional[list[FiniteFloat]] = Field(description="the swept value of each point, for a sweep over one numeric path")
    labels: list[str] = Field(description="each point's values, as text")
    metrics: dict[str, SweepMetric]


class ClaimDigest(BaseModel):
    id: str
    kind: str
    quote: str
    metric: str
    test: str
    measured: Optional[FiniteFloat]
    measured_text: Optional[str] = Field(description="'never' / '-inf' for an infinite measurement")
    status: str = Field(description="holds | FAILED | mismatch | NOW-HOLDS, or not-run when this job cannot tell")
    note: Optional[str] = None


class JobDigest(BaseModel):
    id: str
    scenario: str
    status: str
    members: int
    t: list[FiniteFloat] = Field(description="the sampled times of the envelopes")
    histograms: list[MetricHistogram]
    envelopes: list[SignalEnvelope]
    components_omitted: dict[str, int] = Field(default={}, description="signal -> components left out (too many)")
    sweep: Optional[SweepCurve] = None
    claims: list[ClaimDigest] = []
    claims_note: Optional[str] = None


def _opt(v) -> Optional[float]:
    v = float(v)
    return v if np.isfinite(v) else None


def _opts(a) -> list[Optional[float]]:
    return [_opt(v) for v in np.asarray(a, dtype=float).ravel()]


def _stored_array(z, key: str):
    """A read-only memory map of array ``key`` of an NPZ written uncompressed (the merged
    result is), so that reading a few time samples reads only those; None otherwise."""
    import struct
    import zipfile

    fmt = np.lib.format
    info = z.zip.getinfo(f"{key}.npy")
    path = getattr(z.zip, "filename", None)
    if info.compress_type != zipfile.ZIP_STORED or not path:
        return None
    with open(path, "rb") as fh:
        fh.seek(info.header_offset)
        local = fh.read(30)
        if local[:4] != b"PK\x03\x04":
            return None
        name_len, extra_len = struct.unpack("<HH", local[26:30])
        fh.seek(info.header_offset + 30 + name_len + extra_len)
        version = fmt.read_magic(fh)
        shape, fortran, dtype = (fmt.read_array_header_1_0 if version == (1, 0) else fmt.read_array_header_2_0)(fh)
        offset = fh.tell()
    if dtype.hasobject or int(np.prod(shape, dtype=np.int64)) == 0:
        return None
    return np.memmap(path, dtype=dtype, mode="r", offset=offset, shape=shape, order="F" if fortran else "C")


def _percentiles(a: np.ndarray, axis: int = 0) -> np.ndarray:
    """p5, p50, p95 along ``axis`` over the finite values (NaN where there are none)."""
    import warnings

    a = np.asarray(a, dtype=float)
    a = np.where(np.isfinite(a), a, np.nan)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN slices give NaN, reported as null
        return np.nanpercentile(a, [5, 50, 95], axis=axis)


def _histogram(name: str, v: np.ndarray, bins: int) -> MetricHistogram:
    v = np.asarray(v, dtype=float).ravel()
    fin = v[np.isfinite(v)]
    if not fin.size:
        return MetricHistogram(name=name, edges=[], counts=[], non_finite=int(v.size), p5=None, p50=None, p95=None)
    lo, hi = float(fin.min()), float(fin.max())
    with np.errstate(over="ignore", invalid="ignore"):
        counts, edges = np.histogram(fin, bins=bins if hi > lo else 1)
    if not np.all(np.isfinite(edges)):  # a span past the float range: one bin
        counts, edges = np.asarray([fin.size]), np.asarray([lo, hi])
    p = np.percentile(fin, [5, 50, 95])
    return MetricHistogram(name=name, edges=edges.tolist(), counts=counts.astype(int).tolist(),
                           non_finite=int(v.size - fin.size), p5=_opt(p[0]), p50=_opt(p[1]), p95=_opt(p[2]))


def _sweep_curve(points: list[dict], metrics: dict[str, np.ndarray], point_of: np.ndarray) -> SweepCurve:
    paths = list(dict.fromkeys(k for p in points for k in p))
    if len(paths) == 1 and all(isinstance(p[paths[0]], (int, float)) and not isinstance(p[paths[0]], bool)
                               and np.isfinite(p[paths[0]]) for p in points):
        x = [float(p[paths[0]]) for p in points]
    else:
        x = None
    labels = [", ".join(f"{k}={json.dumps(v)}" for k, v in p.items()) for p in points]
    out = {}
    for name, v in metrics.items():
        v = np.asarray(v, dtype=float)
        cols = {"mean": [], "p5": [], "p50": [], "p95": []}
        for i in range(len(points)):
            fin = v[(point_of == i) & np.isfinite(v)]
            if fin.size:
                p = np.percentile(fin, [5, 50, 95])
                vals = (fin.mean(), *p)
            else:
                vals = (np.nan,) * 4
            for k, val in zip(cols, vals):
                cols[k].append(_opt(val))
        out[name] = SweepMetric(**cols)
    return SweepCurve(paths=paths, x=x, labels=labels, metrics=out)


def _claims(doc: dict, variant: Optional[str], metrics: dict[str, np.ndarray], sweep: bool):
    """The scenario's claims, measured on this job's members where the job ran every variant
    a claim names (a claim comparing two variants needs a job of each: ``attlab verify``)."""
    import math
    from types import SimpleNamespace

    from attlab.claims import claim_test
    from sim_core.claims import holds, parse_metric, status_of, value
    from sim_core.scenario import ScenarioError, validate

    if not doc.get("claims"):
        return [], None
    try:
        sc = validate(doc, "job")
    except ScenarioError:
        return [], None
    results = {variant: SimpleNamespace(metrics=metrics)}
    rows = []
    for c in sc.claims:
        row = dict(id=c.id, kind=c.kind, quote=c.quote, metric=c.metric, test=claim_test(c), measured=None,
                   measured_text=None, status="not-run")
        try:
            needed = list(dict.fromkeys(v for v, _ in parse_metric(c.metric)[0]))
        except ScenarioError as e:
            rows.append(ClaimDigest(**row, note=str(e)))
            continue
        missing = [v for v in needed if v != variant]
        if sweep:
            row["note"] = "not measured on a sweep: submit one job without a sweep"
        elif missing:
            row["note"] = "needs a run of variant " + ", ".join(repr(v) if v else "(base)" for v in missing)
        else:
            try:
                m = value(results, c.metric, c.member, c.aggregate)
            except (ScenarioError, IndexError, KeyError, ZeroDivisionError) as e:
                row["note"] = f"cannot be measured on this job: {type(e).__name__}: {e}"
            else:
                held = bool(holds(c.relation, m, c.reference, c.tolerance))
                row["status"] = status_of(c.kind, held)
                if math.isinf(m):
                    row["measured_text"] = "never" if m > 0 else "-inf"
                else:
                    row["measured"] = _opt(m)
        rows.append(ClaimDigest(**row))
    note = ("measured on this job's run (its members, seed, overrides and dispersions as submitted); "
            "`attlab verify` runs each claim under the paper's conditions")
    return rows, note


@router.get("/{job_id}/digest", response_model=JobDigest,
            responses={404: {"model": ErrorResponse}, 409: {"model": ErrorResponse}, 413: {"model": ErrorResponse}})
def job_digest(job_id: str, request: Request,
               bins: int = Query(20, ge=1, le=200, description="histogram bins per metric"),
               samples: int = Query(200, ge=2, le=1000, description="time samples of each envelope"),
               signals: Optional[str] = Query(None, description="comma-separated signal names (default: all)")) -> JobDigest:
    """A bounded summary of a finished job for drawing: histograms of its metrics, p5/p50/p95
    envelopes of its signals over time, its sweep curve, and its scenario's claims."""
    row = _row(request, job_id)
    if row["status"] not in ("done", "diverged"):
        raise HTTPException(409, f"job {job_id} is {row['status']}; results exist once it is done")
    storage = request.app.state.storage
    with storage.open_result(job_id, row["result_sha256"]) as z:
        return _digest(request, row, z, bins, samples, signals)


def _digest(request: Request, row, z, bins: int, samples: int, signals: Optional[str]) -> JobDigest:
    job_id = row["id"]
    storage = request.app.state.storage
    limit = request.app.state.config.limits.max_response_bytes
    names = sorted(k[len("signal__"):] for k in z.files if k.startswith("signal__"))
    chosen = names if not signals else list(dict.fromkeys(s.strip() for s in signals.split(",") if s.strip()))
    unknown = [s for s in chosen if s not in names]
    if unknown:
        raise RequestError(422, [{"path": "signals", "message": f"unknown signals {unknown}; recorded: {names}"}])
    t_all = z["t"]
    n_t = len(t_all)
    t_idx = np.unique(np.linspace(0, n_t - 1, min(samples, n_t)).round().astype(np.int64)) if n_t else np.zeros(0, np.int64)
    n_members = int(z["point"].shape[0])
    # the plan and its cost, from the arrays' headers only
    plan, omitted, series, read = [], {}, 0, 0
    for s in chosen:
        shape, _ = npz_header(z, f"signal__{s}")
        comps = list(np.ndindex(*shape[2:])) if len(shape) > 2 else [()]
        if len(shape) < 2 or shape[0] != n_members or shape[1] != n_t:  # not (members, time, ...): not drawn
            omitted[s] = len(comps)
            continue
        room = max(0, min(MAX_COMPONENTS, MAX_SERIES - series))
        if len(comps) > room:
            omitted[s] = len(comps) - room
            comps = comps[:room]
        if not comps:
            continue
        series += len(comps)
        stored = _stored_array(z, f"signal__{s}") is not None
        per_member = int(np.prod(shape[2:], dtype=np.int64)) if len(shape) > 2 else 1
        read += n_members * per_member * (len(t_idx) if stored else n_t) * 8
        plan.append((s, comps))
    metric_keys = sorted(k for k in z.files if k.startswith("metric__"))
    read += n_members * len(metric_keys) * 8
    answer = 24 * (series * 3 * len(t_idx) + len(t_idx) + len(metric_keys) * (2 * bins + 8))
    if read > limit or answer > limit:
        raise RequestError(413, [{"path": "samples", "message":
                                  f"the digest would read about {read / 1e6:.3g} MB and answer {answer / 1e6:.3g} MB "
                                  f"({n_members} members); at most {limit / 1e6:.3g} MB: ask for fewer samples or signals"}])
    metrics = {k[len("metric__"):]: np.asarray(z[k], dtype=float) for k in metric_keys}
    envelopes = []
    for s, comps in plan:
        arr = _stored_array(z, f"signal__{s}")
        sampled = (arr[:, t_idx] if arr is not None else z[f"signal__{s}"][:, t_idx]) if len(t_idx) else np.zeros((n_members, 0))
        pct = _percentiles(sampled, axis=0)  # (3, samples, ...)
        for ix in comps:
            sel = (slice(None), slice(None)) + ix
            envelopes.append(SignalEnvelope(signal=s, component="_".join(map(str, ix)),
                                            p5=_opts(pct[sel][0]), p50=_opts(pct[sel][1]), p95=_opts(pct[sel][2])))
        del arr, sampled
    spec = json.loads((storage.job_dir(job_id) / "spec.json").read_text())
    points = spec.get("points") or [{}]
    is_sweep = len(points) > 1 or points != [{}]
    point_of = np.asarray(z["point"], dtype=np.int64)
    req = json.loads(row["request"])
    claims, note = _claims(spec["doc"], req.get("variant"), metrics, is_sweep)
    return JobDigest(id=job_id, scenario=row["scenario"], status=row["status"], members=n_members,
                     t=[float(v) for v in t_all[t_idx]],
                     histograms=[_histogram(k, v, bins) for k, v in metrics.items()], envelopes=envelopes,
                     components_omitted=omitted, sweep=_sweep_curve(points, metrics, point_of) if is_sweep else None,
                     claims=claims, claims_note=note)
