"""The papers' claims (``attlab verify``, ``attlab claims``): run every claim of the chosen
scenarios and compare with the paper.

Each (scenario, variant) run is independent, so they are spread over worker processes."""

from __future__ import annotations

import math
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from sim_core import catalog
from sim_core import kernel_cache
from sim_core.claims import ClaimRow, evaluate, needed_variants, run_variant
from sim_core.scenario import ScenarioError, read_document, validate


def claim_files(refs: list[str]) -> list[Path]:
    """Scenario files with claims: all bundled ones, a paper folder, or given files/ids."""
    root = catalog.scenarios_root()
    if not refs:
        paths = [e.path for e in catalog.entries()]
    else:
        paths = []
        for r in refs:
            folder = root / r
            if folder.is_dir():
                paths += sorted(p for p in folder.glob("*.yaml") if not p.name.startswith("_"))
            else:
                paths.append(catalog.resolve(r))
    return [p for p in paths if read_document(p).get("claims")]


def _run(args):
    path, variant = args
    return str(path), variant, run_variant(read_document(path), variant, str(path))


def verify(refs: list[str], jobs: int | None = None) -> list[ClaimRow]:
    files = claim_files(refs)
    if not files:
        raise ScenarioError(f"no scenarios with claims in {refs or 'the bundled set'}")
    tasks = []
    for p in files:
        sc = validate(read_document(p), str(p))
        tasks += [(p, v) for v in needed_variants(sc)]
    jobs = max(1, min(jobs or os.cpu_count() or 1, len(tasks)))
    kernel_cache.ensure()  # workers only ever read a sealed kernel cache
    results: dict[str, dict] = {str(p): {} for p in files}
    if jobs == 1:
        done = map(_run, tasks)
    else:
        pool = ProcessPoolExecutor(max_workers=jobs)
        done = pool.map(_run, tasks)
    for path, variant, res in done:
        results[path][variant] = res
    if jobs > 1:
        pool.shutdown()
    rows: list[ClaimRow] = []
    for p in files:
        r, _ = evaluate(read_document(p), str(p), results[str(p)])
        rows += r
    return rows


def row_json(r: ClaimRow) -> dict:
    d = r.as_dict()
    d["ok"] = r.ok
    d["test"] = claim_test(r)
    m = d["measured"]
    if isinstance(m, float) and math.isinf(m):
        d["measured"] = None
        d["measured_text"] = "never" if m > 0 else "-inf"
    return d


def _num(v) -> str:
    if v == float("inf"):
        return "never"
    return f"{v:.4g}"


def claim_test(r) -> str:
    """The test a claim row applies, e.g. ``17 ± 3``, ``< 400``, ``≤ 1.5 (ours)``."""
    ref = r.bound if r.bound is not None else (r.paper if r.paper is not None else 0.0)
    ours = " (ours)" if r.bound is not None else ""
    tol = _num(float(r.tolerance))
    if r.relation == "approx":
        return f"{_num(ref)} ± {tol}{ours}"
    if r.relation == "within_factor":
        return f"{_num(ref)} ×÷ {tol}{ours}"
    sym = {"less_than": "<", "greater_than": ">", "at_most": "≤"}[r.relation]
    margin = "" if not r.tolerance else (f" - {tol}" if r.relation == "less_than" else f" + {tol}")
    return f"{sym} {_num(ref)}{margin}{ours}"


PAPERS = {  # folder: the paper, as the README's claims table names it
    "hu2017": "Hu & Niu 2017, finite-time velocity-free control with wheel friction",
    "hu2011": "Hu et al. 2011, adaptive integral sliding mode under stuck thrusters",
    "mehrabian2015": "Mehrabian & Khorasani 2015, distributed bounded attitude synchronization",
    "dong2016": "Dong, Hu & Ma 2016, dual-quaternion fault-tolerant chaser-target control",
    "xuanmung2025": "Xuan-Mung et al. 2025, constrained quadrotor attitude with a finite-time disturbance observer",
}


def claim_counts(paper: str) -> dict[str, int]:
    """Claims of a paper folder by kind, read from the scenario files (nothing is run)."""
    from sim_core.scenario import CLAIM_KINDS

    counts = dict.fromkeys(CLAIM_KINDS, 0)
    for p in claim_files([paper]):
        for c in validate(read_document(p), str(p)).claims:
            counts[c.kind] += 1
    return counts


def claims_table() -> str:
    """The README's table of claims by kind (``attlab claims`` prints it)."""
    from sim_core.scenario import CLAIM_KINDS

    lines = ["| paper | folder | " + " | ".join(CLAIM_KINDS) + " | total |",
             "|---|---|" + "---:|" * (len(CLAIM_KINDS) + 1)]
    for folder, title in PAPERS.items():
        c = claim_counts(folder)
        lines.append(f"| {title} | `scenarios/{folder}/` | " + " | ".join(str(c[k]) for k in CLAIM_KINDS)
                     + f" | {sum(c.values())} |")
    return "\n".join(lines)
