"""The only way into a live session's Viser servers: through the lab server, token first.

``GET /live/{sid}/viser/{role}/`` serves Viser's client page (from the installed viser
package, as Viser itself would); the page opens its websocket on the same path,
``/live/{sid}/viser/{role}``, which this module relays to the session's Viser server on
loopback with the session key (:mod:`web.viser_gate`). ``role`` is ``control`` (the panel:
needs the session's control token, from the cookie the control page sets or ``?token=``)
or ``view`` (the presenter view, open to anyone with the link: its GUI holds no control).
The browser's ``Origin`` must be the lab's own (or a ``--cors-origin``)."""

from __future__ import annotations

import asyncio
import hmac
from pathlib import Path
from typing import Optional

from fastapi import APIRouter, HTTPException, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import FileResponse

from server.origin import origin_allowed

router = APIRouter(include_in_schema=False)
ROLES = ("control", "view")


def cookie_name(sid: str) -> str:
    return f"attlab_ctl_{sid}"


def _client_page() -> Path:
    import viser

    return Path(viser.__file__).parent / "client" / "build" / "index.html"


def _authorized(s, role: str, token: Optional[str], cookies) -> bool:
    if role == "view":
        return True
    given = token or cookies.get(cookie_name(s.id)) or ""
    return hmac.compare_digest(given, s.token)


def _lookup(app, sid: str, role: str):
    s = app.state.live.get(sid)
    if s is None or role not in ROLES:
        return None
    return s


@router.get("/live/{sid}/viser/{role}/")
def viser_page(sid: str, role: str, request: Request, token: Optional[str] = None):
    s = _lookup(request.app, sid, role)
    if s is None:
        raise HTTPException(404, "no such live view")
    if not _authorized(s, role, token, request.cookies):
        raise HTTPException(403, "this view needs the session's control link")
    return FileResponse(_client_page(), media_type="text/html; charset=utf-8", headers={"Cache-Control": "no-store"})


@router.websocket("/live/{sid}/viser/{role}")
async def viser_socket(websocket: WebSocket, sid: str, role: str, token: Optional[str] = None):
    import websockets

    app = websocket.app
    s = _lookup(app, sid, role)
    if (s is None or not s.alive or not origin_allowed(websocket.headers, app.state.config.cors_origins)
            or not _authorized(s, role, token, websocket.cookies)):
        await websocket.close(code=1008)  # before accept: the handshake is answered 403
        return
    offered = [p.strip() for p in websocket.headers.get("sec-websocket-protocol", "").split(",") if p.strip()]
    proto = next((p for p in offered if p.startswith("viser-v")), None)
    port = s.ports[ROLES.index(role)]
    try:
        upstream = await websockets.connect(f"ws://127.0.0.1:{port}/?key={s.viser_key}", subprotocols=[proto] if proto else None,
                                            max_size=None, compression=None, open_timeout=10)
    except (OSError, websockets.InvalidHandshake, asyncio.TimeoutError):
        await websocket.close(code=1011)
        return
    await websocket.accept(subprotocol=proto)

    async def down():
        async for msg in upstream:
            if isinstance(msg, bytes):
                await websocket.send_bytes(msg)
            else:
                await websocket.send_text(msg)

    async def up():
        while True:
            m = await websocket.receive()
            if m["type"] == "websocket.disconnect":
                return
            if m.get("bytes") is not None:
                await upstream.send(m["bytes"])
            elif m.get("text") is not None:
                await upstream.send(m["text"])

    tasks = [asyncio.create_task(down()), asyncio.create_task(up())]
    try:
        await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
    except (WebSocketDisconnect, websockets.ConnectionClosed):
        pass
    finally:
        for t in tasks:
            t.cancel()
        await asyncio.gather(*tasks, return_exceptions=True)
        await upstream.close()
        try:
            await websocket.close()
        except RuntimeError:
            pass
