"""``/api/scenarios``: the bundled scenarios, and validation of a document."""

from __future__ import annotations

from functools import lru_cache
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


@lru_cache(maxsize=256)  # one per bundled scenario: a one-member Simulation is built once
def _switches(scenario_id: str) -> list[dict]:
    """The nominal scenario's switch table, as a live session of it would have at t = 0."""
    from attlab import api
    from sim_core.switches import table_rows

    return table_rows(api.simulation(api.scenario_document(scenario_id).doc))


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
            return {"id": e.id, "document": doc, "claims": doc.get("claims", []), "description": e.description,
                    "switches": _switches(e.id)}
    raise HTTPException(404, f"no bundled scenario {scenario_id!r}")
