"""The lab's HTML pages are Jinja2 templates in ``web/templates/`` (autoescaped), with their
stylesheet and scripts in ``web/static/``, served by the lab itself (nothing from elsewhere)."""

from __future__ import annotations

import re
from pathlib import Path

from fastapi import APIRouter, HTTPException
from fastapi.responses import FileResponse, HTMLResponse
from jinja2 import Environment, PackageLoader, StrictUndefined

STATIC = Path(__file__).parent / "static"
_STATIC_FILE = re.compile(r"[a-z0-9_-]{1,60}\.(css|js)")
_MEDIA = {"css": "text/css", "js": "text/javascript"}

env = Environment(loader=PackageLoader("web", "templates"), autoescape=True, undefined=StrictUndefined,
                  trim_blocks=True, lstrip_blocks=True)

router = APIRouter(include_in_schema=False)


def render(name: str, status_code: int = 200, **context) -> HTMLResponse:
    return HTMLResponse(env.get_template(name).render(**context), status_code=status_code)


@router.get("/static/{name}")
def static_file(name: str) -> FileResponse:
    path = STATIC / name
    if not _STATIC_FILE.fullmatch(name) or not path.is_file():
        raise HTTPException(404, "no such file")
    return FileResponse(path, media_type=_MEDIA[name.rsplit(".", 1)[1]], headers={"Cache-Control": "no-cache"})
