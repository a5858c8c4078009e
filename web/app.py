"""The whole lab: the server's REST app plus the live 3-D lab (pages, sessions, WebSocket) and the
batch-job pages."""

from __future__ import annotations

from fastapi import FastAPI

from server.app import create_app
from server.config import ServerConfig
from web import gallery, jobs_pages, pages, routes, viser_proxy
from web.session_manager import SessionManager


def create_lab_app(config: ServerConfig | None = None, max_sessions: int = 40,
                   idle_timeout: float = 120.0, max_per_client: int = 5) -> FastAPI:
    holder: dict = {}

    def start(app: FastAPI) -> None:
        holder["live"] = app.state.live = SessionManager(max_sessions=max_sessions, idle_timeout=idle_timeout,
                                                       max_per_client=max_per_client)

    def stop(app: FastAPI) -> None:
        if "live" in holder:
            holder["live"].shutdown()

    app = create_app(config, on_startup=[start], on_shutdown=[stop])
    app.include_router(viser_proxy.router)
    app.include_router(gallery.router)
    app.include_router(routes.router)
    app.include_router(jobs_pages.router)
    app.include_router(pages.router)
    return app
