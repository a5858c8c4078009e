"""``/api/scenarios``: the bundled scenarios, and validation of a document."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Body, HTTPException

from sim_core import catalog
from server.job_request import validate_doc
from server.models import ErrorResponse, ScenarioSummary, ValidationOK
from sim_core.scenario import ScenarioError, read_document

router = APIRouter(prefix="/api/scenarios", tags=["scenarios"])


def _summary(e) -> ScenarioSummary:
    doc = read_document(e.path)
    return ScenarioSummary(id=e.id, name=e.name, description=e.description,
                           plant=str((doc.get("plant") or {}).get("kind", "")),
                           variants=list((doc.get("variants") or {}).keys()), claims=len(doc.get("claims") or []))


@router.get("", response_model=list[ScenarioSummary])
def list_scenarios() -> list[ScenarioSummary]:
    return [_summary(e) for e in catalog.entries()]


@router.post("/validate", response_model=ValidationOK, responses={422: {"model": ErrorResponse}})
def validate_scenario(document: dict[str, Any] = Body(..., description="a scenario document")) -> ValidationOK:
    sc = validate_doc(document, prefix="scenario")
    return ValidationOK(name=sc.name)


@router.get("/{scenario_id:path}", responses={404: {"model": ErrorResponse}})
def get_scenario(scenario_id: str) -> dict[str, Any]:
    for e in catalog.entries():
        if e.id == scenario_id:
            try:
                doc = read_document(e.path)
            except ScenarioError as err:
                raise HTTPException(500, str(err)) from None
            return {"id": e.id, "document": doc, "claims": doc.get("claims", []), "description": e.description}
    raise HTTPException(404, f"no bundled scenario {scenario_id!r}")
