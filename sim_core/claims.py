"""Paper claims as data: run a case's variants and compare each claim's metric with the
paper's value.

A claim's ``metric`` names a metric of the scenario, qualified by variant when the case has
variants (``pd.settling_time``), or the difference or ratio of two (``pd.energy -
proposed.energy``, ``a.x / b.y``): a fixed two-operand grammar, never evaluated as code.
Relations compare with the claim's reference (our ``bound`` if it has one, else the paper's
value, else 0): ``approx`` (|measured - reference| <= tolerance), ``less_than`` /
``greater_than`` (measured below / above the reference by more than the tolerance),
``at_most`` (measured <= reference + tolerance), ``within_factor`` (reference / tolerance <=
measured <= reference × tolerance).

Every claim is evaluated, whatever its kind, and its row says whether it holds. The row's
``status`` is what ``verify`` acts on: ``holds`` (a reproduces / calibrated / modified / check
claim that holds), ``FAILED`` (one that does not), ``mismatch`` (a known mismatch that still
does not hold) or ``NOW-HOLDS`` (a known mismatch that holds: a fix or a regression, and the
file must say which). ``FAILED`` and ``NOW-HOLDS`` make ``verify`` exit non-zero.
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
    kind: str  # reproduces | calibrated | modified | check | known-mismatch
    paper: float | None
    bound: float | None
    measured: float | None
    tolerance: float
    status: str  # holds | FAILED | mismatch | NOW-HOLDS
    relation: str
    metric: str
    holds: bool
    quote: str
    figure: str | None
    reason: str | None

    @property
    def ok(self) -> bool:
        """True when the row is as the scenario file declares it."""
        return self.status in ("holds", "mismatch")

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


def holds(relation: str, measured: float, ref: float, tolerance: float) -> bool:
    """Whether ``measured`` satisfies ``relation`` against ``ref`` (see the module docstring)."""
    finite = math.isfinite(measured)
    if relation == "approx":
        return finite and abs(measured - ref) <= tolerance
    if relation == "at_most":
        return finite and measured <= ref + tolerance
    if relation == "within_factor":
        return finite and ref > 0 and measured > 0 and ref / tolerance <= measured <= ref * tolerance
    if relation == "less_than":
        return measured < ref - tolerance if finite or measured == -math.inf else False
    return measured > ref + tolerance if finite or measured == math.inf else False


def status_of(kind: str, held: bool) -> str:
    if kind == "known-mismatch":
        return "NOW-HOLDS" if held else "mismatch"
    return "holds" if held else "FAILED"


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
        finite = math.isfinite(measured)
        held = bool(holds(c.relation, measured, c.reference, c.tolerance))
        rows.append(ClaimRow(sc.name, c.id, c.kind, c.paper, c.bound,
                             measured if finite else (None if math.isnan(measured) else measured),
                             c.tolerance, status_of(c.kind, held), c.relation, c.metric, held, c.quote,
                             c.figure, c.reason))
    return rows, results
