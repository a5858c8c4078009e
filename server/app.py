"""The FastAPI application: routers by resource, storage and the job manager shared through
``app.state``, a body-size guard, and error responses that name the bad field."""

from __future__ import annotations

import logging
from contextlib import asynccontextmanager

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse

from server.body_guard import BodyGuard
from server.config import ServerConfig
from server.job_manager import JobManager
from server.job_request import RequestError
from server.routers import jobs, scenarios, share
from server.storage import CorruptResult, Storage

log = logging.getLogger("attlab.server")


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
    if config.cors_origins:  # closed unless configured
        from fastapi.middleware.cors import CORSMiddleware

        app.add_middleware(CORSMiddleware, allow_origins=config.cors_origins, allow_methods=["GET", "POST", "DELETE"],
                           allow_headers=["content-type"])

    app.add_middleware(BodyGuard, limit=config.limits.max_body_bytes)

    @app.exception_handler(RequestValidationError)
    async def validation_error(request: Request, exc: RequestValidationError):
        errs = [{"path": ".".join(str(x) for x in e["loc"] if x != "body") or "body", "message": e["msg"]}
                for e in exc.errors()]
        return JSONResponse({"detail": errs}, status_code=422)

    @app.exception_handler(RequestError)
    async def request_error(request: Request, exc: RequestError):
        return JSONResponse({"detail": exc.errors}, status_code=exc.status)

    @app.exception_handler(CorruptResult)
    async def corrupt_result(request: Request, exc: CorruptResult):
        log.error("%s", exc)
        return JSONResponse({"detail": str(exc)}, status_code=500)

    app.include_router(scenarios.router)
    app.include_router(jobs.router)
    app.include_router(share.router)
    _document_errors(app)
    return app


def _document_errors(app: FastAPI) -> None:
    """Make the OpenAPI schema say what the error handlers really send: every 4xx/5xx body is
    ``{"detail": str | [{path, message}]}`` (ErrorResponse), and every route may answer 413
    (body too large) and 422."""
    from fastapi.openapi.utils import get_openapi

    from server.models import ErrorResponse

    def openapi():
        if app.openapi_schema:
            return app.openapi_schema
        schema = get_openapi(title=app.title, version=app.version, description=app.description, routes=app.routes)
        comps = schema.setdefault("components", {}).setdefault("schemas", {})
        err = ErrorResponse.model_json_schema(ref_template="#/components/schemas/{model}")
        for name, sub in err.pop("$defs", {}).items():
            comps.setdefault(name, sub)
        comps["ErrorResponse"] = err
        ref = {"$ref": "#/components/schemas/ErrorResponse"}
        body = {"content": {"application/json": {"schema": ref}}}
        for path, ops in schema.get("paths", {}).items():
            for method, op in ops.items():
                responses = op.setdefault("responses", {})
                codes = ["404", "413", "422"]
                if path.startswith("/api/jobs/{job_id}/result"):
                    codes.append("409")
                if "/api/live/" in path:
                    codes += ["403", "503"]
                for code in codes:
                    responses[code] = {"description": "error", **body}
        comps.pop("HTTPValidationError", None)
        comps.pop("ValidationError", None)
        app.openapi_schema = schema
        return schema

    app.openapi = openapi
