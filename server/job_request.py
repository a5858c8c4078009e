"""Turn an API job request into validated work: the scenario document with overrides, and
the list of sweep points (each a set of overrides), or field errors."""

from __future__ import annotations

import copy
import itertools
from dataclasses import dataclass
from typing import Any

from pydantic import ValidationError

from sim_core import catalog
from server.config import Limits
from sim_core.batch import check_record_size
from sim_core.scenario import (
    Scenario,
    ScenarioError,
    apply_overrides,
    field_errors,
    read_document,
    variant_document,
)


class RequestError(Exception):
    """An invalid request: ``status`` (413/422) and a list of ``{path, message}``."""

    def __init__(self, status: int, errors: list[dict[str, str]]):
        super().__init__(errors)
        self.status = status
        self.errors = errors


@dataclass
class ResolvedJob:
    doc: dict
    points: list[dict[str, Any]]
    scenario: Scenario
    members: int
    seed: int
    record_bytes_per_member: int = 1  # the estimate the job is chunked by


def _probe(doc: dict, seed: int | None, disperse: bool = False):
    from sim_core.simulation import Simulation

    return Simulation.from_document(doc, members=1, seed=seed, source="request", disperse=disperse)


def validate_events(doc: dict, seed: int | None, prefix: str = "scenario.events") -> None:
    """Every event of the timeline names a switch of this scenario and a value it takes:
    applied in order to a one-member build of it; the first that fails is a 422 naming it."""
    events = doc.get("events") or []
    if not events:
        return
    sim = _probe(doc, seed)
    for idx, ev in sorted(enumerate(events), key=lambda ie: ie[1].get("t", 0.0)):
        try:
            sim.set_switch(str(ev["path"]), ev.get("value"))
        except ValueError as err:
            raise RequestError(422, [{"path": f"{prefix}.{idx}", "message": str(err)}]) from None


def resolve_document(scenario: str | dict, variant: str | None, overrides: dict[str, Any]) -> dict:
    if isinstance(scenario, str):
        try:
            doc = read_document(catalog.resolve(scenario, files=False))
        except ScenarioError as e:
            raise RequestError(422, [{"path": "scenario", "message": str(e)}]) from None
    else:
        doc = copy.deepcopy(scenario)
    try:
        doc = variant_document(doc, variant)
        return apply_overrides(doc, overrides)
    except ScenarioError as e:
        raise RequestError(422, [{"path": "overrides" if overrides else "variant", "message": str(e)}]) from None


def validate_doc(doc: dict, prefix: str = "scenario") -> Scenario:
    try:
        return Scenario.model_validate(doc)
    except ValidationError as e:
        raise RequestError(422, [{"path": f"{prefix}.{x['path']}" if x["path"] else prefix, "message": x["message"]}
                                 for x in field_errors(e)]) from None


def resolve(req, limits: Limits) -> ResolvedJob:
    doc = resolve_document(req.scenario, req.variant, req.overrides)
    sc = validate_doc(doc)
    if req.members > limits.max_members:
        raise RequestError(422, [{"path": "members", "message": f"at most {limits.max_members} members, got {req.members}"}])
    n_points = 1
    for path, values in req.sweep.items():
        if not values:
            raise RequestError(422, [{"path": f"sweep.{path}", "message": "expected a non-empty list of values"}])
        n_points *= len(values)
    if n_points > limits.max_sweep_points:
        raise RequestError(422, [{"path": "sweep", "message": f"{n_points} sweep points; at most {limits.max_sweep_points}"}])
    paths = list(req.sweep)
    points = [dict(zip(paths, combo)) for combo in itertools.product(*(req.sweep[p] for p in paths))] or [{}]
    max_steps = 0
    for i, point in enumerate(points):
        try:
            pdoc = apply_overrides(doc, point)
        except ScenarioError as e:
            raise RequestError(422, [{"path": f"sweep.{next(iter(point))}", "message": str(e)}]) from None
        psc = validate_doc(pdoc, prefix=f"sweep[{i}]") if point else sc
        max_steps = max(max_steps, psc.integrator.n_steps)
    if max_steps > limits.max_steps:
        raise RequestError(422, [{"path": "scenario.integrator", "message": f"{max_steps} steps per member; at most {limits.max_steps}"}])
    total = float(max_steps) * req.members * len(points)
    if total > limits.max_member_steps:
        raise RequestError(422, [{"path": "members", "message": f"{total:.3g} member-steps in this job; at most {limits.max_member_steps:.3g}"}])
    seed = sc.seed if req.seed is None else req.seed
    try:
        probe = _probe(doc, seed, disperse=req.members > 1)
        per_member, samples = _record_estimate(probe, req, doc, points)
    except (ValueError, TypeError, KeyError, IndexError, ScenarioError) as e:  # valid fields, but no simulation
        raise RequestError(422, [{"path": "scenario", "message": f"cannot be built: {e}"}]) from None
    validate_events(doc, seed)
    try:
        check_record_size(per_member, req.members * len(points), samples, int(limits.max_record_bytes))
    except ScenarioError as e:
        which = "record" if req.record else "scenario.integrator.record_every"
        raise RequestError(422, [{"path": which, "message": str(e)}]) from None
    return ResolvedJob(doc=doc, points=points, scenario=sc, members=req.members, seed=seed,
                       record_bytes_per_member=per_member)


def _record_estimate(probe, req, doc: dict, points: list[dict]) -> tuple[int, int]:
    """Recorded bytes per member (the largest over the sweep points) and samples per member."""
    from server.worker import default_record
    from sim_core.batch import record_bytes_per_member

    names = req.record or probe.scenario.record or default_record(probe)
    per_member = record_bytes_per_member(probe, names)
    samples = probe.n_steps // probe.record_every + 2
    for point in points:
        if point and any(k.startswith("integrator.") for k in point):  # only these change the sample count
            p = _probe(apply_overrides(doc, point), None)
            n = p.n_steps // p.record_every + 2
            if n > samples:
                per_member, samples = record_bytes_per_member(p, names), n
    return per_member, samples
