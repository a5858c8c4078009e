"""Which origins may open a WebSocket or post a form to this server.

Browsers send ``Origin`` on every WebSocket handshake and cross-site POST, and a WebSocket
is not covered by CORS: without this check, any page a visitor opens could talk to the lab
in the visitor's name. Allowed: no ``Origin`` (a script, not a browser), the server's own
origin (scheme and ``Host`` of the request), and the origins given with ``--cors-origin``."""

from __future__ import annotations

from typing import Mapping


def origin_allowed(headers: Mapping[str, str], cors_origins: list[str]) -> bool:
    origin = headers.get("origin")
    if origin is None:
        return True
    host = headers.get("host", "")
    return origin in {f"http://{host}", f"https://{host}", *cors_origins}
