"""``attlab verify``: run every claim of the chosen scenarios and compare with the paper.

Each (scenario, variant) run is independent, so they are spread over worker processes."""

from __future__ import annotations

import math
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from attlab import catalog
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
    m = d["measured"]
    if isinstance(m, float) and math.isinf(m):
        d["measured"] = None
        d["measured_text"] = "never" if m > 0 else "-inf"
    return d
