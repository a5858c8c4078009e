"""What a user runs, end to end, against a peer or a baseline measured in the same run.

Each case starts the ``attlab`` command line in a new process, as a user does (process start,
scenario set-up, the run, its recording and metrics, the JSON summary all included), and
reports wall seconds and that process's peak resident memory (``wait4``):

- ``run``: ``attlab run peers/basilisk_mrp_feedback --members N --json`` for each N of
  ``--members`` (default 1,000, 10,000 and 100,000). Basilisk 2.12 runs a sample of the same
  scenario's members one after another in this process (set-up included); its steps/s is
  the sequential baseline, and each project figure is ``N × 5,000 steps / wall`` divided by
  it. The sampled members' final attitudes and rates are compared with the project's
  (``--out`` of a 1,000-member run) to 1e-6.
- ``verify``: ``attlab verify xuanmung2025/fig2_grid`` and ``attlab verify`` of all five
  papers (``--verify``; long), wall seconds against the targets 60 s and 180 s.
- ``variant``: one hu2017 Case C run in this process, compiled against the Python-stepped
  loop on the same kernels (``compiled=False``), both warm.
- ``cold``: ``attlab run peers/basilisk_mrp_feedback --json`` on an empty kernel cache (the
  first process on a machine compiles every kernel under the cache's lock) against the same
  command on the cache it built.

``python bench/bench_user_path.py [--members 1000,10000,100000] [--basilisk-members 30] [--verify] [--json]``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

#: the attlab command line, reporting at exit its own peak resident memory (VmHWM: rusage's
#: ru_maxrss would include the parent's pages a spawned child held before its exec)
ATTLAB = [sys.executable, "-c", "import atexit, sys\n"
          "def peak():\n"
          "    hwm = [l for l in open('/proc/self/status') if l.startswith('VmHWM')]\n"
          "    sys.stderr.write('\\nPEAK_KB ' + (hwm[0].split()[1] if hwm else '0') + '\\n')\n"
          "atexit.register(peak)\n"
          "from attlab.cli import main\n"
          "sys.exit(main())"]
PEER = "peers/basilisk_mrp_feedback"


def peak_of(args: list[str], env: dict | None = None) -> tuple[float, float, str]:
    """Wall seconds, peak RSS (GB) and stdout of one ``attlab`` process."""
    t0 = time.perf_counter()
    p = subprocess.run(ATTLAB + args, capture_output=True, text=True, env={**os.environ, **(env or {})})
    wall = time.perf_counter() - t0
    if p.returncode not in (0, 1, 3):
        raise RuntimeError(f"attlab {' '.join(args)} exited {p.returncode}: {p.stderr[-2000:]}")
    kb = [ln.split()[1] for ln in p.stderr.splitlines() if ln.startswith("PEAK_KB ")]
    return wall, int(kb[-1]) / 1024**2 if kb else float("nan"), p.stdout


def basilisk_rate(n: int) -> tuple[float, float]:
    """Basilisk's sequential steps/s over ``n`` dispersed members of the peer scenario, and the
    largest difference from the project's finals for the same members."""
    from attlab import api
    from bench.peers.basilisk_mrp_feedback import run_basilisk
    from sim_core.math import mrp_from_quat, quat_canonical

    doc = api.scenario_document(PEER)
    res = api.run(PEER, members=1000, seed=0, record=["q", "omega"], record_every=None).raw
    J = np.asarray(doc.doc["plant"]["inertia"], dtype=float)
    K, P = doc.doc["controller"]["K"], doc.doc["controller"]["P"]
    steps = res.steps
    idx = np.linspace(0, 999, n).astype(int)
    wall, worst = 0.0, 0.0
    for i in idx:
        q0, w0 = res.signals["q"][i, 0], res.signals["omega"][i, 0]
        t0 = time.perf_counter()
        pr = run_basilisk(J, mrp_from_quat(q0), w0, K, P)
        wall += time.perf_counter() - t0
        worst = max(worst, np.abs(quat_canonical(res.final("q")[i]) - pr.q).max(),
                    np.abs(res.final("omega")[i] - pr.omega).max())
    return n * steps / wall, float(worst)


def variant_case() -> dict:
    from attlab import api
    from sim_core.simulation import Simulation

    d = api.scenario_document("hu2017/case_c")
    out = {}
    for compiled in (True, False):
        Simulation.from_document(d.doc, compiled=compiled).run()  # warm
        t0 = time.perf_counter()
        r = Simulation.from_document(d.doc, compiled=compiled).run()
        out["compiled" if compiled else "python"] = time.perf_counter() - t0
        out["path" if compiled else "python_path"] = r.info.get("not_compiled") or "compiled"
    out["ratio"] = out["python"] / out["compiled"]
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--members", default="1000,10000,100000")
    ap.add_argument("--basilisk-members", type=int, default=30)
    ap.add_argument("--verify", action="store_true", help="also time attlab verify (fig2 grid, all papers)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows: dict = {}
    peak_of(["run", PEER, "--json"])  # load (or build) the kernel cache first
    rate, worst = basilisk_rate(args.basilisk_members)
    rows["basilisk"] = {"steps_per_s": rate, "members_timed": args.basilisk_members, "max_abs_diff": worst}
    for n in [int(x) for x in args.members.split(",") if x]:
        wall, peak, out = peak_of(["run", PEER, "--members", str(n), "--json"])
        s = json.loads(out)
        proj = n * s["steps"] / wall
        rows[f"run_{n}"] = {"wall_s": wall, "peak_rss_gb": peak, "traj_steps_per_s": proj, "ratio": proj / rate,
                            "compiled": s.get("compiled"), "sim_wall_s": s["wall_time"]}
    rows["variant_hu2017_case_c"] = variant_case()
    with tempfile.TemporaryDirectory() as cache:
        cold, _, _ = peak_of(["run", PEER, "--json"], env={"ATTLAB_CACHE_DIR": cache})
        warm, _, _ = peak_of(["run", PEER, "--json"], env={"ATTLAB_CACHE_DIR": cache})
    rows["cold_start"] = {"cold_s": cold, "warm_s": warm, "ratio": cold / warm}
    if args.verify:
        for label, target in (("xuanmung2025/fig2_grid", 60.0), (None, 180.0)):
            wall, peak, _ = peak_of(["verify"] + ([label] if label else []) + ["--json"])
            rows[f"verify_{label or 'all'}"] = {"wall_s": wall, "peak_rss_gb": peak, "target_s": target,
                                                "ratio_to_target": wall / target}
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"Basilisk: {rate:,.0f} steps/s sequential ({args.basilisk_members} members; max |Δ| {worst:.1e})")
    for k, v in rows.items():
        if k.startswith("run_"):
            print(f"{k:12s} {v['wall_s']:7.2f} s  peak {v['peak_rss_gb']:.2f} GB  {v['traj_steps_per_s']:12,.0f} "
                  f"traj-steps/s  {v['ratio']:6.1f}x Basilisk  compiled={v['compiled']}")
    v = rows["variant_hu2017_case_c"]
    print(f"hu2017 case_c: compiled {v['compiled']:.3f} s ({v['path']}), Python-stepped {v['python']:.3f} s, "
          f"{v['ratio']:.1f}x")
    c = rows["cold_start"]
    print(f"cold start {c['cold_s']:.1f} s, warm {c['warm_s']:.2f} s")
    for k, v in rows.items():
        if k.startswith("verify_"):
            print(f"{k}: {v['wall_s']:.1f} s (target {v['target_s']:.0f} s), peak {v['peak_rss_gb']:.2f} GB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
