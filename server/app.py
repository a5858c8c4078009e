"""The FastAPI application: routers by resource, storage and the job manager shared through
``app.state``, a body-size guard, and error responses that name the bad field."""

from __future__ import annotations

from contextlib import asynccontextmanager

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse

from server.config import ServerConfig
from server.job_manager import JobManager
from server.job_request import RequestError
from server.routers import jobs, scenarios, share
from server.storage import Storage


def create_app(config: ServerConfig | None = None, on_startup=(), on_shutdown=()) -> FastAPI:
    """The REST app. ``on_startup``/``on_shutdown`` callables (given the app) let a front end
    (the live lab in ``web/``) add its own services without this package importing it."""
    config = config or ServerConfig()
    storage = Storage(config.db_path, config.jobs_dir)

    @asynccontextmanager
    async def lifespan(app: FastAPI):
        manager = JobManager(storage, config)
        manager.start()
        app.state.manager = manager
        for fn in on_startup:
            fn(app)
        try:
            yield
        finally:
            for fn in on_shutdown:
                fn(app)
            manager.stop()
            storage.close()

    app = FastAPI(title="Attitude Lab", version="0.1.0", lifespan=lifespan,
                  description="Batch jobs, scenarios and share links for the Attitude Lab simulation core.")
    app.state.config = config
    app.state.storage = storage

    @app.middleware("http")
    async def limit_body(request: Request, call_next):
        length = request.headers.get("content-length")
        limit = config.limits.max_body_bytes
        if length is not None and length.isdigit() and int(length) > limit:
            return JSONResponse({"detail": f"request body is {length} bytes; at most {limit}"}, status_code=413)
        return await call_next(request)

    @app.exception_handler(RequestValidationError)
    async def validation_error(request: Request, exc: RequestValidationError):
        errs = [{"path": ".".join(str(x) for x in e["loc"] if x != "body") or "body", "message": e["msg"]}
                for e in exc.errors()]
        return JSONResponse({"detail": errs}, status_code=422)

    @app.exception_handler(RequestError)
    async def request_error(request: Request, exc: RequestError):
        return JSONResponse({"detail": exc.errors}, status_code=exc.status)

    app.include_router(scenarios.router)
    app.include_router(jobs.router)
    app.include_router(share.router)
    return app
