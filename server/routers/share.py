"""``/api/share``: content-addressed, immutable share documents."""

from __future__ import annotations

import json
from typing import Any

from fastapi import APIRouter, HTTPException, Request

from server.job_request import RequestError, resolve_document, validate_doc, validate_events
from server.models import ErrorResponse, ShareAccepted, ShareRequest
from server.sharing import canonical_json, renumber, share_id, split_events
from sim_core.scenario import Event

router = APIRouter(prefix="/api/share", tags=["share"])


@router.post("", response_model=ShareAccepted, responses={422: {"model": ErrorResponse}})
def create_share(body: ShareRequest, request: Request) -> ShareAccepted:
    base = resolve_document(body.scenario, None, {})
    doc = resolve_document(base, body.variant, body.overrides)
    validate_doc(doc)
    for i, e in enumerate(body.events):
        try:
            Event.model_validate(e)
        except Exception as err:
            raise RequestError(422, [{"path": f"events.{i}", "message": str(err).splitlines()[-1]}]) from None
    # the live lab's own events (comparison, ensemble) are checked when the share is opened
    sim_events, _ = split_events(body.events)
    try:
        validate_events(dict(doc, events=sim_events), body.seed, prefix="events")
    except RequestError as e:
        renumber(e, body.events, "events")
        raise
    canonical = canonical_json({"scenario": base, "variant": body.variant, "overrides": body.overrides,
                                "seed": body.seed, "events": body.events})
    sid = share_id(canonical)
    request.app.state.storage.put_share(sid, canonical)
    return ShareAccepted(id=sid, url=f"/s/{sid}")


@router.get("/{sid}", responses={404: {"model": ErrorResponse}})
def get_share(sid: str, request: Request) -> dict[str, Any]:
    doc = request.app.state.storage.share(sid)
    if doc is None:
        raise HTTPException(404, f"no share {sid!r}")
    return json.loads(doc)
