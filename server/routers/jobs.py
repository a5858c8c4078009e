"""``/api/jobs``: submit, list, inspect, cancel, follow and fetch batch jobs."""

from __future__ import annotations

import asyncio
import csv
import io
import json
from typing import Optional

import numpy as np
from fastapi import APIRouter, HTTPException, Query, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import JSONResponse, Response, StreamingResponse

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
