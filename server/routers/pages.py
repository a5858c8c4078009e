"""Plain pages: the scenario list at ``/`` and share links at ``/s/{id}``."""

from __future__ import annotations

import html
import json

from fastapi import APIRouter, HTTPException, Request
from fastapi.responses import HTMLResponse

from attlab import catalog

router = APIRouter(tags=["pages"])


@router.get("/", response_class=HTMLResponse, include_in_schema=False)
def index() -> str:
    rows = "".join(f"<li><b>{html.escape(e.id)}</b>: {html.escape(e.description)}</li>" for e in catalog.entries())
    return (f"<!doctype html><meta charset='utf-8'><title>Attitude Lab</title><h1>Attitude Lab</h1>"
            f"<p>REST API: <a href='/docs'>/docs</a></p><ul>{rows}</ul>")


@router.get("/s/{sid}", response_class=HTMLResponse, include_in_schema=False)
def share_page(sid: str, request: Request) -> str:
    doc = request.app.state.storage.share(sid)
    if doc is None:
        raise HTTPException(404, f"no share {sid!r}")
    pretty = html.escape(json.dumps(json.loads(doc), indent=2))
    return f"<!doctype html><meta charset='utf-8'><title>Shared scenario {sid}</title><pre>{pretty}</pre>"
