"""The gate on a live session's Viser servers: only the lab server's proxy gets in.

A session process runs two Viser servers (the control view with the panel, the presenter
view). Viser has no authentication of its own: anyone who reaches its port can send GUI
updates, and the control panel turns those into simulation changes. So the servers bind
to loopback only, and every request they receive (the page or the websocket upgrade) must
carry ``?key=<session key>``, a random 128-bit secret that only this process and the lab
server know (it travels over the session's pipe, never to a browser). The lab server
serves the Viser client page itself and relays each browser websocket to the Viser server
with the key, after checking the session's control token (``web/viser_proxy.py``). A
direct connection to either port is answered 403 before Viser sees it.

Viser builds its websocket server with ``websockets.asyncio.server.serve(...,
process_request=...)``; :func:`install` wraps that call in this process so the gate runs
before Viser's own request handler.
"""

from __future__ import annotations

import hmac
import http
from urllib.parse import parse_qs, urlsplit

_installed: dict[str, str] = {}


def key_in(path: str) -> str:
    return (parse_qs(urlsplit(path).query).get("key") or [""])[0]


def install(key: str) -> None:
    """Refuse every Viser request of this process that lacks ``key`` (idempotent)."""
    import websockets.asyncio.server as ws_server

    _installed["key"] = key
    if getattr(ws_server.serve, "_attlab_gate", False):
        return
    original = ws_server.serve

    def gated_serve(*args, process_request=None, **kwargs):
        def gate(connection, request):
            if not hmac.compare_digest(key_in(request.path), _installed["key"]):
                return connection.respond(http.HTTPStatus.FORBIDDEN, "this port is private to the lab server\n")
            return process_request(connection, request) if process_request is not None else None

        return original(*args, process_request=gate, **kwargs)

    gated_serve._attlab_gate = True  # type: ignore[attr-defined]
    ws_server.serve = gated_serve
