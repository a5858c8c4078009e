"""Each paper's runs as a user pays them, compiled against the Python-stepped loop measured in
the same bench run.

- ``verify``: ``attlab verify <paper>`` in a new process for each of the five papers (process
  start, every case and variant, metrics and claims included), then ``attlab verify`` of all
  five (two worker processes), wall seconds; the target for all five is 180 s.
- ``case``: one full-length run of a representative scenario of each paper in this process,
  compiled (the path the lab picks) against ``compiled=False`` (the Python-stepped loop on the
  same kernels), both warm, and the largest difference between their recordings.

``python bench/bench_papers.py [--skip-verify] [--json]``
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

PAPERS = ("hu2017", "xuanmung2025", "dong2016", "mehrabian2015", "hu2011")
#: a representative scenario and variant of each paper
CASES = (("hu2017/case_c", None), ("hu2011/stuck_case_i", "aismc"), ("mehrabian2015/formation", "set1_rate"),
         ("mehrabian2015/single_sc", "velocity_free"), ("dong2016/dff", "dff"), ("dong2016/dff", "adt_standin"))


def verify_wall(*papers: str) -> tuple[float, int]:
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "attlab.cli", "verify", *papers], cwd=ROOT, capture_output=True,
                       text=True)
    return time.perf_counter() - t0, p.returncode


def case(sid: str, variant: str | None) -> dict:
    from sim_core import catalog
    from sim_core.scenario import read_document, variant_document
    from sim_core.simulation import Simulation

    doc = variant_document(read_document(catalog.resolve(sid)), variant)
    out: dict = {"case": f"{sid}[{variant}]"}
    runs = {}
    for compiled in (True, False):
        Simulation.from_document(doc, compiled=compiled).run()  # warm
        t0 = time.perf_counter()
        runs[compiled] = Simulation.from_document(doc, compiled=compiled).run()
        out["compiled" if compiled else "python"] = time.perf_counter() - t0
    out["path"] = runs[True].info.get("not_compiled") or "compiled"
    out["ratio"] = out["python"] / out["compiled"]
    out["max_abs_diff"] = max(float(np.nanmax(np.abs(runs[True].signals[k] - runs[False].signals[k])))
                              for k in runs[False].signals if runs[False].signals[k].size)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--skip-verify", action="store_true")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    report: dict = {"cases": [case(s, v) for s, v in CASES]}
    if not args.skip_verify:
        report["verify"] = {p: verify_wall(p) for p in PAPERS}
        report["verify"]["all five"] = verify_wall()
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"{'case':44s} {'compiled s':>11s} {'python s':>9s} {'ratio':>7s} {'max diff':>9s}")
    for c in report["cases"]:
        print(f"{c['case']:44s} {c['compiled']:11.3f} {c['python']:9.2f} {c['ratio']:7.0f} {c['max_abs_diff']:9.1e}"
              + ("" if c["path"] == "compiled" else f"  ({c['path']})"))
    for p, (wall, rc) in report.get("verify", {}).items():
        print(f"attlab verify {p:14s} {wall:7.1f} s  exit {rc}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
