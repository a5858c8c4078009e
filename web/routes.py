"""Pages and live-session endpoints: live and presenter views, share links ``/s/{id}``,
reproduction reports, ``/api/live/...`` and the WebSocket API ``/ws/live/{session}`` (JSON
commands in, state frames out). The gallery at ``/`` is :mod:`web.gallery`; the pages are the
templates of ``web/templates/`` (:mod:`web.pages`)."""

from __future__ import annotations

import asyncio
import copy
import json
import re
import html
from pathlib import Path
from typing import Any, Optional

from fastapi import APIRouter, Body, HTTPException, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, RedirectResponse, Response

from sim_core import catalog
from server.finite_json import NonFiniteNumber, loads_finite
from server.job_request import RequestError, resolve_document, validate_doc, validate_events
from server.origin import origin_allowed
from server.sharing import canonical_json, renumber, share_id
from web.commands import CommandError, parse_command, split_events, validate_lab_events
from web.report_builder import ReportBuilder
from web.pages import render
from web.session_manager import LabFull
from web.viser_proxy import cookie_name

router = APIRouter()


def _manager(request) -> Any:
    return request.app.state.live


# ------------------------------------------------------------------------------ sessions

def _check_origin(request: Request) -> None:
    """A session is opened by a POST from the lab's own pages: a page elsewhere cannot make a
    visitor's browser open sessions (the per-client cap counts them against the visitor)."""
    if not origin_allowed(request.headers, request.app.state.config.cors_origins):
        raise HTTPException(403, f"sessions are opened from the lab's own pages, not from {request.headers.get('origin')}")


def _start_page(title: str, action: str, fields: dict[str, str], text: str) -> HTMLResponse:
    return render("start.html", title=title, action=action, fields=fields, text=text)


def _start(request: Request, doc: dict, seed: Optional[int]):
    try:
        s = _manager(request).create(doc, seed, owner=request.client.host if request.client else "")
    except LabFull as e:
        return render("message.html", status_code=503, title="The lab is full", text=str(e))
    except ValueError as e:
        raise HTTPException(422, str(e)) from None
    return RedirectResponse(f"/live/{s.id}?token={s.token}", status_code=303)


@router.get("/live/new", response_class=HTMLResponse, include_in_schema=False)
def live_new_page(scenario: str, variant: Optional[str] = None, seed: Optional[int] = None) -> HTMLResponse:
    """A link opens a page with a button; only the button's POST starts a session."""
    resolve_document(scenario, variant, {})  # 422 for an unknown scenario or variant
    fields = {"scenario": scenario, **({"variant": variant} if variant else {}), **({"seed": str(seed)} if seed is not None else {})}
    return _start_page(scenario, "/live/new", fields, "Opens a live session of this scenario.")


async def _form(request: Request) -> dict[str, str]:
    """The fields of a small urlencoded form (the body is already bounded by BodyGuard)."""
    from urllib.parse import parse_qsl

    return dict(parse_qsl((await request.body()).decode("utf-8", "replace"), keep_blank_values=True))


@router.post("/live/new", include_in_schema=False)
async def live_new(request: Request):
    _check_origin(request)
    form = await _form(request)
    if not form.get("scenario"):
        raise RequestError(422, [{"path": "scenario", "message": "expected a bundled scenario id"}])
    seed = form.get("seed") or None
    if seed is not None and not (seed.isdigit() and int(seed) < 2**63):
        raise RequestError(422, [{"path": "seed", "message": f"expected a whole number from 0 to 2**63 - 1, got {seed!r}"}])
    doc = resolve_document(form["scenario"], form.get("variant") or None, {})
    validate_doc(doc)
    return await asyncio.to_thread(_start, request, doc, int(seed) if seed else None)


def _share_document(request: Request, sid: str) -> tuple[dict, Optional[int]]:
    raw = request.app.state.storage.share(sid)
    if raw is None:
        raise HTTPException(404, f"no share {sid!r}")
    share = json.loads(raw)
    doc = resolve_document(share["scenario"], share.get("variant"), share.get("overrides") or {})
    doc = copy.deepcopy(doc)
    doc["events"] = share.get("events") or []
    validate_doc(doc)
    validate_timeline(doc, share.get("seed"))  # a stored timeline that no longer applies is a 422, not a dead session
    return doc, share.get("seed")


def validate_timeline(doc: dict, seed: Optional[int], prefix: str = "scenario.events") -> None:
    """The switch events of a timeline apply to the scenario and its lab events (comparison,
    ensemble) name what it has; the first problem is a 422 naming the event."""
    events = doc.get("events") or []
    sim_events, _ = split_events(events)
    try:
        validate_events(dict(doc, events=sim_events), seed, prefix=prefix)
    except RequestError as e:
        renumber(e, events, prefix)
        raise
    errors = validate_lab_events(events, ["main", *(doc.get("controller_options") or {})], prefix=prefix)
    if errors:
        raise RequestError(422, errors[:1])


@router.get("/s/{sid}", response_class=HTMLResponse, include_in_schema=False)
def open_share_page(sid: str, request: Request) -> HTMLResponse:
    doc, _ = _share_document(request, sid)
    return _start_page(f"shared run of {doc.get('name', 'a scenario')}", f"/s/{sid}", {},
                       f"Replays the shared run: the same scenario, seed and timeline of {len(doc['events'])} events.")


@router.post("/s/{sid}", include_in_schema=False)
def open_share(sid: str, request: Request):
    _check_origin(request)
    doc, seed = _share_document(request, sid)
    return _start(request, doc, seed)


def _page(request: Request, s, control: bool) -> HTMLResponse:
    return render("live.html", sid=s.id, control=control, token_query=f"&token={s.token}" if control else "",
                  viewer=f"/live/{s.id}/viser/{'control' if control else 'view'}/", presenter=f"/live/{s.id}/view",
                  scenario_name=s.doc.get("name", ""), description=s.doc.get("description", ""))


def _session(request_or_ws, sid: str):
    s = _manager(request_or_ws).get(sid)
    if s is None:
        raise HTTPException(404, f"no live session {sid!r}")
    return s


def _check_token(s, token: Optional[str]) -> None:
    if token != s.token:
        raise HTTPException(403, "this link watches the session; only the link that opened it can change it")


@router.get("/live/{sid}", response_class=HTMLResponse, include_in_schema=False)
def live_page(sid: str, request: Request, token: Optional[str] = None):
    s = _session(request, sid)
    if token != s.token:
        return RedirectResponse(f"/live/{sid}/view", status_code=303)
    page = _page(request, s, control=True)
    # the control view's websocket goes through the lab's proxy, which reads the token here
    page.set_cookie(cookie_name(sid), s.token, path=f"/live/{sid}/", httponly=True, samesite="strict")
    return page


@router.get("/live/{sid}/view", response_class=HTMLResponse, include_in_schema=False)
def presenter_page(sid: str, request: Request):
    s = _session(request, sid)
    return _page(request, s, control=False)


@router.get("/api/live/{sid}", tags=["live"])
def live_state(sid: str, request: Request) -> dict:
    s = _session(request, sid)
    f = s.frame or {}
    return {"id": s.id, "scenario": s.doc.get("name"), "alive": s.alive, "ended": s.ended,
            "status": f.get("status", "starting"), "t": f.get("t", 0.0), "step": f.get("step", 0),
            "compiled": f.get("compiled"), "playing": f.get("playing"),
            "speed": f.get("speed"), "events": f.get("events", []), "signals": f.get("signals", {}),
            "switches": f.get("switches", {}), "diverged": f.get("diverged"),
            "compare": f.get("compare"), "ensemble": f.get("ensemble"), "errors": f.get("errors", []),
            "presenter_url": f"/live/{s.id}/view"}


@router.get("/api/live/{sid}/switches", tags=["live"])
def live_switches(sid: str, request: Request) -> list[dict]:
    """The session's switch table (:class:`sim_core.switches.SwitchSpec` fields and ``value``):
    the paths a ``set`` command takes, their kind, range or choices, as the panel shows them."""
    s = _session(request, sid)
    reply = _manager(request).command(s, {"cmd": "switch_table"})
    if not reply.get("ok"):
        raise RequestError(409, [{"path": "session", "message": str(reply.get("error"))}])
    return reply["data"]


_DOWNLOADS = {"history.csv": ("csv", "text/csv; charset=utf-8"), "plots.png": ("png", "image/png")}


@router.get("/api/live/{sid}/{name}", tags=["live"])
def live_download(sid: str, name: str, request: Request):
    """The session's history since its start or last reset (:mod:`web.session_history`):
    ``history.csv``, a row per frame and a column per signal component, or ``plots.png``,
    its charts. Read-only, like the state: the presenter view downloads them too."""
    if name not in _DOWNLOADS:
        raise HTTPException(404, f"no download {name!r}; expected one of {sorted(_DOWNLOADS)}")
    s = _session(request, sid)
    fmt, media = _DOWNLOADS[name]
    reply = _manager(request).command(s, {"cmd": "export", "format": fmt}, timeout=30.0)
    if not reply.get("ok"):
        raise RequestError(409, [{"path": "session", "message": str(reply.get("error"))}])
    stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", str(s.doc.get("name") or "session"))
    return Response(reply["data"], media_type=media,
                    headers={"content-disposition": f'attachment; filename="{stem}-{s.id}-{name}"'})


@router.post("/api/live/{sid}/command", tags=["live"])
def live_command(sid: str, request: Request, token: Optional[str] = None,
                 command: Any = Body(..., description="a session command (web.commands): "
                                                      "{\"cmd\": \"set\" | \"play\" | ... | \"compare\" | \"ensemble\", ...}")):
    """One command; an invalid one is a 422 whose ``field`` names the offending field."""
    s = _session(request, sid)
    _check_token(s, token)
    try:
        c = parse_command(command)
    except CommandError as e:
        return JSONResponse(e.reply(), status_code=422)
    return _manager(request).command(s, c.model_dump())


def _timeline(s) -> list:
    return list((s.frame or {}).get("events", []))


@router.post("/api/live/{sid}/share", tags=["live"])
def live_share(sid: str, request: Request, token: Optional[str] = None) -> dict:
    s = _session(request, sid)
    _check_token(s, token)
    reply = _manager(request).command(s, {"cmd": "snapshot"}) if s.alive else {"ok": False}
    events = reply["frame"]["events"] if reply.get("ok") else _timeline(s)
    base = copy.deepcopy(s.doc)
    base.pop("events", None)
    canonical = canonical_json({"scenario": base, "variant": None, "overrides": {}, "seed": s.seed, "events": events})
    shid = share_id(canonical)
    request.app.state.storage.put_share(shid, canonical)
    return {"id": shid, "url": f"/s/{shid}"}


@router.post("/api/live/{sid}/restart", tags=["live"])
def live_restart(sid: str, request: Request, token: Optional[str] = None) -> dict:
    """A new session from this one's scenario and event timeline (after its worker died)."""
    s = _session(request, sid)
    _check_token(s, token)
    doc = copy.deepcopy(s.doc)
    doc["events"] = _timeline(s)
    try:
        new = _manager(request).create(doc, s.seed, owner=s.owner)
    except LabFull as e:
        raise RequestError(503, [{"path": "session", "message": str(e)}]) from None
    return {"id": new.id, "url": f"/live/{new.id}?token={new.token}"}


@router.delete("/api/live/{sid}", tags=["live"])
def live_close(sid: str, request: Request, token: Optional[str] = None) -> dict:
    s = _session(request, sid)
    _check_token(s, token)
    _manager(request).close(sid)
    return {"id": sid, "alive": False}


@router.websocket("/ws/live/{sid}")
async def live_ws(websocket: WebSocket, sid: str, token: Optional[str] = None):
    """Frames out (``{"type": "frame", ...}``, ``{"type": "ended"}``); JSON commands in,
    each answered by ``{"type": "reply", ok, error?}``. Without the token commands are refused."""
    if not origin_allowed(websocket.headers, websocket.app.state.config.cors_origins):
        await websocket.close(code=1008)  # before accept: the handshake is answered 403
        return
    await websocket.accept()
    manager = websocket.app.state.live
    s = manager.get(sid)
    if s is None:
        await websocket.send_json({"type": "error", "error": f"no live session {sid!r}"})
        await websocket.close(code=4404)
        return
    control = token == s.token
    q = manager.subscribe(s)

    async def pump():
        while True:
            msg = await q.get()
            if isinstance(msg, str):  # a frame, as its session encoded it
                await websocket.send_text(msg)
                continue
            await websocket.send_json(msg)
            if msg.get("type") == "ended":
                return

    sender = asyncio.create_task(pump())
    try:
        while True:
            try:
                cmd = loads_finite(await websocket.receive_text())
            except NonFiniteNumber as e:
                await websocket.send_json({"type": "reply", "ok": False, "error": str(e)})
                continue
            except (ValueError, KeyError, RecursionError):
                await websocket.send_json({"type": "reply", "ok": False, "error": "expected a JSON object"})
                continue
            if not isinstance(cmd, dict):
                await websocket.send_json({"type": "reply", "ok": False, "error": "expected a JSON object"})
                continue
            if not control:
                await websocket.send_json({"type": "reply", "ok": False, "error": "presenter view: read-only"})
                continue
            try:
                typed = parse_command(cmd)
            except CommandError as e:
                await websocket.send_json(e.reply() | {"type": "reply"})
                continue
            reply = await asyncio.to_thread(manager.command, s, typed.model_dump())
            reply = {k: v for k, v in reply.items() if k != "frame"} | {"type": "reply", "t": (reply.get("frame") or {}).get("t")}
            await websocket.send_json(reply)
    except WebSocketDisconnect:
        pass
    finally:
        sender.cancel()
        manager.unsubscribe(s, q)


# ------------------------------------------------------------------------------ reports

_REPORT_FILE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,120}")


def _reports(request: Request) -> ReportBuilder:
    st = request.app.state
    if getattr(st, "reports", None) is None:
        st.reports = ReportBuilder(Path(st.config.data_dir) / "reports")
    return st.reports


@router.get("/reports/{paper}/{name}", include_in_schema=False)
def report_file(paper: str, name: str, request: Request):
    """A file of the paper's report; while the report is being built (in the background,
    :mod:`web.report_builder`), its index says so and refreshes itself."""
    if paper not in catalog.papers() or not _REPORT_FILE.fullmatch(name):
        raise HTTPException(404, "no such report")
    builder = _reports(request)
    state = builder.status(paper)
    if state != "ready":
        if name != "index.html":
            raise HTTPException(404, "the report is not built yet")
        failed = state.startswith("failed")
        body = (f"<!doctype html><meta charset='utf-8'>{'' if failed else '<meta http-equiv=refresh content=5>'}"
                f"<title>{html.escape(paper)} report</title><p id=report-status>{html.escape(paper)}: "
                + (html.escape(state) + " (reload to try again)" if failed else
                   "the reproduction report is being built (every claim is run); this page reloads itself")
                + "</p>")
        return HTMLResponse(body, status_code=500 if failed else 202)
    path = builder.folder(paper) / name
    if not path.is_file():
        raise HTTPException(404, "no such file")
    return FileResponse(path)
