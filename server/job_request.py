"""Turn an API job request into validated work: the scenario document with overrides, and
the list of sweep points (each a set of overrides), or field errors."""

from __future__ import annotations

import copy
import itertools
from dataclasses import dataclass
from typing import Any

from pydantic import ValidationError

from attlab import catalog
from server.config import Limits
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
    return ResolvedJob(doc=doc, points=points, scenario=sc, members=req.members, seed=seed)
