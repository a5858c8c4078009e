"""Pages and live-session endpoints: the gallery at ``/``, live and presenter views,
share links ``/s/{id}``, reproduction reports, ``/api/live/...`` and the WebSocket API
``/ws/live/{session}`` (JSON commands in, state frames out)."""

from __future__ import annotations

import asyncio
import copy
import html
import json
import threading
from pathlib import Path
from typing import Any, Optional

from fastapi import APIRouter, Body, HTTPException, Query, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import FileResponse, HTMLResponse, RedirectResponse

from attlab import catalog
from server.job_request import RequestError, resolve_document, validate_doc
from server.sharing import canonical_json, share_id
from sim_core.scenario import read_document
from web.session_manager import LabFull

router = APIRouter()
STYLE = ("<style>body{font-family:system-ui,sans-serif;margin:0;background:#f6f7f9}header{padding:8px 16px;background:#1d2b3a;"
         "color:#fff}a{color:#2463b8}main{padding:12px 16px}.card{background:#fff;border:1px solid #dde;border-radius:6px;"
         "padding:10px 14px;margin:8px 0}.live{display:flex;height:calc(100vh - 48px)}iframe{flex:1;border:0}"
         "aside{width:300px;overflow:auto;padding:8px 12px;background:#fff;border-left:1px solid #dde;font-size:13px}"
         "code{word-break:break-all}</style>")


def _manager(request) -> Any:
    return request.app.state.live


# ------------------------------------------------------------------------------ gallery

@router.get("/", response_class=HTMLResponse, include_in_schema=False)
def gallery() -> str:
    groups: dict[str, list] = {}
    for e in catalog.entries():
        groups.setdefault(e.id.split("/")[0], []).append(e)
    parts = [f"<!doctype html><meta charset='utf-8'><title>Attitude Lab</title>{STYLE}",
             "<header><b>Attitude Lab</b> · spacecraft and quadrotor attitude control, live · "
             "<a style='color:#9cf' href='/docs'>REST API</a></header><main>"]
    for group, items in groups.items():
        parts.append(f"<h2>{html.escape(group)}</h2>")
        for e in items:
            doc = read_document(e.path)
            report = (f" · <a href='/reports/{html.escape(group)}/index.html'>reproduction report</a>"
                      if doc.get("claims") else "")
            parts.append(f"<div class='card scenario' data-id='{html.escape(e.id)}'><b>{html.escape(e.id)}</b> "
                         f"<span>{html.escape(e.description)}</span><br>"
                         f"<a class='open' href='/live/new?scenario={html.escape(e.id)}'>open live</a>{report}</div>")
    parts.append("</main>")
    return "\n".join(parts)


# ------------------------------------------------------------------------------ sessions

def _start(request: Request, doc: dict, seed: Optional[int]):
    try:
        s = _manager(request).create(doc, seed, owner=request.client.host if request.client else "")
    except LabFull as e:
        return HTMLResponse(f"<!doctype html><meta charset='utf-8'>{STYLE}<main><h1>The lab is full</h1>"
                            f"<p>{html.escape(str(e))}</p><p><a href='/'>back to the gallery</a></p></main>",
                            status_code=503)
    except ValueError as e:
        raise HTTPException(422, str(e)) from None
    return RedirectResponse(f"/live/{s.id}?token={s.token}", status_code=303)


@router.get("/live/new", include_in_schema=False)
def live_new(request: Request, scenario: str, variant: Optional[str] = None, seed: Optional[int] = None):
    doc = resolve_document(scenario, variant, {})
    validate_doc(doc)
    return _start(request, doc, seed)


@router.get("/s/{sid}", include_in_schema=False)
def open_share(sid: str, request: Request):
    raw = request.app.state.storage.share(sid)
    if raw is None:
        raise HTTPException(404, f"no share {sid!r}")
    share = json.loads(raw)
    doc = resolve_document(share["scenario"], share.get("variant"), share.get("overrides") or {})
    doc = copy.deepcopy(doc)
    doc["events"] = share.get("events") or []
    validate_doc(doc)
    return _start(request, doc, share.get("seed"))


def _page(request: Request, s, port: int, control: bool) -> str:
    host = request.url.hostname or "127.0.0.1"
    token = f"&token={s.token}" if control else ""
    presenter = f"/live/{s.id}/view"
    extra = ("<p><button id='share-btn'>Share this run</button> <code id='share-url'></code></p>"
             f"<p>Presenter link (watch only): <a id='presenter' href='{presenter}'>{presenter}</a></p>") if control else \
        "<p><i>Presenter view: watching only.</i></p>"
    return f"""<!doctype html><meta charset='utf-8'><title>Attitude Lab · live</title>{STYLE}
<header><a style='color:#9cf' href='/'>Attitude Lab</a> · live session <code>{s.id}</code> · <span id='status'>starting</span></header>
<div class='live'><iframe id='viewer' src='http://{host}:{port}/'></iframe><aside>{extra}
<p id='ended' style='color:#b00'></p><h4>Event timeline</h4><ol id='timeline'></ol></aside></div>
<script>
const sid = {json.dumps(s.id)}, q = {json.dumps(token)};
async function poll() {{
  try {{
    const r = await fetch('/api/live/' + sid); const j = await r.json();
    document.getElementById('status').textContent = j.alive ? `${{j.status}} · t = ${{j.t.toFixed(2)}} s` : 'ended';
    document.getElementById('ended').textContent = j.alive ? '' : ('Session ended: ' + j.ended);
    const ol = document.getElementById('timeline'); ol.innerHTML = '';
    for (const e of j.events) {{ const li = document.createElement('li'); li.className = 'event';
      li.textContent = `t=${{e.t.toFixed(2)}} ${{e.path}} = ${{JSON.stringify(e.value)}}`; ol.appendChild(li); }}
  }} catch (e) {{}}
  setTimeout(poll, 500);
}}
poll();
const b = document.getElementById('share-btn');
if (b) b.onclick = async () => {{
  const r = await fetch('/api/live/' + sid + '/share?' + q.slice(1), {{method: 'POST'}}); const j = await r.json();
  document.getElementById('share-url').textContent = location.origin + j.url;
}};
</script>"""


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
    return _page(request, s, s.ports[0], control=True)


@router.get("/live/{sid}/view", response_class=HTMLResponse, include_in_schema=False)
def presenter_page(sid: str, request: Request):
    s = _session(request, sid)
    return _page(request, s, s.ports[1], control=False)


@router.get("/api/live/{sid}", tags=["live"])
def live_state(sid: str, request: Request) -> dict:
    s = _session(request, sid)
    f = s.frame or {}
    return {"id": s.id, "scenario": s.doc.get("name"), "alive": s.alive, "ended": s.ended,
            "status": f.get("status", "starting"), "t": f.get("t", 0.0), "playing": f.get("playing"),
            "speed": f.get("speed"), "events": f.get("events", []), "signals": f.get("signals", {}),
            "switches": f.get("switches", {}), "diverged": f.get("diverged"),
            "presenter_url": f"/live/{s.id}/view", "pid": s.proc.pid}


@router.post("/api/live/{sid}/command", tags=["live"])
def live_command(sid: str, request: Request, token: Optional[str] = None,
                 command: dict[str, Any] = Body(...)) -> dict:
    s = _session(request, sid)
    _check_token(s, token)
    return _manager(request).command(s, command)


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
            await websocket.send_json(msg)
            if msg.get("type") == "ended":
                return

    sender = asyncio.create_task(pump())
    try:
        while True:
            try:
                cmd = await websocket.receive_json()
            except (ValueError, json.JSONDecodeError):
                await websocket.send_json({"type": "reply", "ok": False, "error": "expected a JSON object"})
                continue
            if not isinstance(cmd, dict):
                await websocket.send_json({"type": "reply", "ok": False, "error": "expected a JSON object"})
                continue
            if not control:
                await websocket.send_json({"type": "reply", "ok": False, "error": "presenter view: read-only"})
                continue
            reply = await asyncio.to_thread(manager.command, s, cmd)
            reply = {k: v for k, v in reply.items() if k != "frame"} | {"type": "reply", "t": (reply.get("frame") or {}).get("t")}
            await websocket.send_json(reply)
    except WebSocketDisconnect:
        pass
    finally:
        sender.cancel()
        manager.unsubscribe(s, q)


# ------------------------------------------------------------------------------ reports

_report_lock = threading.Lock()


@router.get("/reports/{paper}/{name}", include_in_schema=False)
def report_file(paper: str, name: str, request: Request):
    from attlab.report import write_report

    root = catalog.scenarios_root()
    if not (root / paper).is_dir() or "/" in name or name.startswith("."):
        raise HTTPException(404, "no such report")
    out = Path(request.app.state.config.data_dir) / "reports" / paper
    with _report_lock:
        if not (out / "index.html").exists():
            write_report(paper, out)
    path = out / name
    if not path.is_file():
        raise HTTPException(404, "no such file")
    return FileResponse(path)
