"""Batch jobs in the browser: ``/jobs`` lists the jobs with their progress and submits new
ones, ``/jobs/{id}`` follows one and draws its result. Both pages are thin: their script
(``web/static/jobs.js``) talks to the same REST API as ``attlab submit`` (``POST /api/jobs``,
``GET /api/jobs[/{id}]``) and draws the job's digest (``GET /api/jobs/{id}/digest``)."""

from __future__ import annotations

from typing import Optional

from fastapi import APIRouter, HTTPException, Request
from fastapi.responses import HTMLResponse

from sim_core import catalog
from sim_core.scenario import ScenarioError, read_document
from web.pages import render

router = APIRouter(include_in_schema=False)


def _scenarios() -> list[dict]:
    out = []
    for e in catalog.entries():
        try:
            doc = read_document(e.path)
        except ScenarioError:
            continue
        out.append({"id": e.id, "variants": list((doc.get("variants") or {}).keys()),
                    "claims": len(doc.get("claims") or []), "description": e.description})
    return out


@router.get("/jobs", response_class=HTMLResponse)
def jobs_page(scenario: Optional[str] = None) -> HTMLResponse:
    scenarios = _scenarios()
    ids = [s["id"] for s in scenarios]
    chosen = scenario if scenario in ids else (catalog.DEFAULT_SCENARIO if catalog.DEFAULT_SCENARIO in ids else ids[0])
    return render("jobs.html", scenarios=scenarios, chosen=chosen)


@router.get("/jobs/{job_id}", response_class=HTMLResponse)
def job_page(job_id: str, request: Request) -> HTMLResponse:
    row = request.app.state.storage.job(job_id)
    if row is None:
        raise HTTPException(404, f"no job {job_id!r}")
    return render("job.html", job_id=job_id, scenario=row["scenario"])
