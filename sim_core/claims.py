"""Paper claims as data: run a case's variants and compare each claim's metric with the
paper's value.

A claim's ``metric`` names a metric of the scenario, qualified by variant when the case has
variants (``pd.settling_time``), or the difference or ratio of two (``pd.energy -
proposed.energy``, ``a.x / b.y``): a fixed two-operand grammar, never evaluated as code.
Relations: ``approx`` (|measured - paper| <= tolerance), ``less_than`` /
``greater_than`` (measured below / above the paper value, 0 when the paper gives none),
``within_factor`` (paper / tolerance <= measured <= paper × tolerance, order-of-magnitude bands).
"""

from __future__ import annotations

import math
import re
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from sim_core.batch import run_batch
from sim_core.result import Result
from sim_core.scenario import Scenario, ScenarioError, validate, variant_document

_TERM = r"[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)?"
_EXPR = re.compile(rf"^\s*({_TERM})\s*(?:([-/])\s*({_TERM}))?\s*$")


@dataclass
class ClaimRow:
    scenario: str
    claim: str
    paper: float | None
    measured: float | None
    tolerance: float
    status: str  # reproduces | FAILED | known-mismatch
    relation: str
    metric: str
    holds: bool
    quote: str
    reason: str | None

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def parse_metric(expr: str) -> tuple[list[tuple[str | None, str]], str | None]:
    m = _EXPR.match(expr)
    if not m:
        raise ScenarioError(f"claim metric {expr!r}: expected 'metric', 'variant.metric' or 'a - b' / 'a / b'")
    terms = [t for t in (m.group(1), m.group(3)) if t]
    out = []
    for t in terms:
        v, _, name = t.rpartition(".")
        out.append((v or None, name))
    return out, m.group(2)


def needed_variants(sc: Scenario) -> list[str | None]:
    seen: list[str | None] = []
    for c in sc.claims:
        for v, _ in parse_metric(c.metric)[0]:
            if v not in seen:
                seen.append(v)
    return seen


def run_variant(doc: dict, variant: str | None, source: str = "scenario", progress=None) -> Result:
    vdoc = variant_document(doc, variant)
    label = source if variant is None else f"{source} [{variant}]"
    n = int(vdoc.get("verify_members", 1))
    return run_batch(vdoc, n, source=label, progress=progress)


def value(results: dict[str | None, Result], expr: str, member: int = 0, aggregate: str = "member") -> float:
    terms, op = parse_metric(expr)
    vals = []
    for v, name in terms:
        res = results[v]
        if name not in res.metrics:
            raise ScenarioError(f"claim metric {expr!r}: variant {v!r} has no metric {name!r}; has {sorted(res.metrics)}")
        m = res.metrics[name]
        if aggregate == "member":
            vals.append(float(m[member]))
        else:
            vals.append(float({"mean": np.mean, "max": np.max, "min": np.min, "median": np.median}[aggregate](m)))
    if op is None:
        return vals[0]
    return vals[0] - vals[1] if op == "-" else vals[0] / vals[1]


def evaluate(doc: dict, source: str = "scenario", results: dict | None = None) -> tuple[list[ClaimRow], dict]:
    """Run what the claims need and return one row per claim (and the results)."""
    sc = validate(doc, source)
    results = dict(results or {})
    for v in needed_variants(sc):
        if v not in results:
            results[v] = run_variant(doc, v, source)
    rows = []
    for c in sc.claims:
        measured = value(results, c.metric, c.member, c.aggregate)
        ref = c.paper if c.paper is not None else 0.0
        finite = math.isfinite(measured)
        if c.relation == "approx":
            holds = finite and abs(measured - ref) <= c.tolerance
        elif c.relation == "at_most":
            holds = finite and measured <= ref + c.tolerance
        elif c.relation == "within_factor":
            holds = finite and ref > 0 and measured > 0 and ref / c.tolerance <= measured <= ref * c.tolerance
        elif c.relation == "less_than":
            holds = measured < ref - c.tolerance if finite or measured == -math.inf else False
        else:
            holds = measured > ref + c.tolerance if finite or measured == math.inf else False
        if c.status == "reproduces":
            status = "reproduces" if holds else "FAILED"
        else:
            status = "known-mismatch"
        rows.append(ClaimRow(sc.name, c.id, c.paper, measured if finite else (None if math.isnan(measured) else measured),
                             c.tolerance, status, c.relation, c.metric, bool(holds), c.quote, c.reason))
    return rows, results
