"""Batch scaling: throughput per member from 100 to 100,000 members, and memory per member.

The Basilisk peer scenario (``scenarios/peers/basilisk_mrp_feedback.yaml``) stepped for a fixed
number of RK4 steps at each batch size, in one process; the baseline is the 100-member rate
measured in the same run. "one batch" integrates all members together; "run_batch" is what
``attlab run``/``verify`` and the server do, members in chunks of at most 10,000
(``sim_core/batch.py``). Memory: the peak traced allocation of the stepping (state, stage
derivatives, temporaries) and of a run that records q and ω every step, divided by members.

``python bench/bench_scaling.py [--steps 200] [--sizes 100,1000,10000,100000]``
"""

from __future__ import annotations

import argparse
import sys
import time
import tracemalloc
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sim_core.batch import run_batch  # noqa: E402
from sim_core.scenario import apply_overrides, read_document  # noqa: E402
from sim_core.simulation import Simulation  # noqa: E402

SCENARIO = ROOT / "scenarios" / "peers" / "basilisk_mrp_feedback.yaml"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--sizes", default="100,1000,10000,100000")
    args = ap.parse_args()
    doc = read_document(SCENARIO)
    rows = []
    for n in [int(x) for x in args.sizes.split(",")]:
        sim = Simulation.from_document(doc, members=n, seed=0)
        sim.step(5)  # warm caches
        t0 = time.perf_counter()
        sim.step(args.steps)
        wall = time.perf_counter() - t0
        tracemalloc.start()
        sim.step(5)
        step_peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        short = apply_overrides(doc, {"integrator.duration": args.steps * doc["integrator"]["step"]})
        rec = Simulation.from_document(short, members=n, seed=0)
        tracemalloc.start()
        rec.run(record=["q", "omega"])
        run_peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        del rec
        t0 = time.perf_counter()
        res = run_batch(apply_overrides(short, {"record": ["q"]}), n, seed=0)
        total = time.perf_counter() - t0
        chunked = n * res.steps / res.wall_time  # the chunks' runs (stepping, recording, metrics)
        setup_us = (total - res.wall_time) / n * 1e6  # building each member (dispersions, validation)
        rows.append((n, n * args.steps / wall, chunked, setup_us, step_peak / n, run_peak / n))
    base = rows[0][1]
    print(f"{'members':>8}  {'one batch traj-steps/s':>22}  {'vs ' + str(rows[0][0]):>8}  {'run_batch traj-steps/s':>22}  "
          f"{'vs ' + str(rows[0][0]):>8}  {'set-up us/member':>16}  {'step B/member':>13}  "
          f"{'run B/member (' + str(args.steps) + ' steps)':>24}")
    for n, rate, ch, su, sb, rb in rows:
        print(f"{n:8d}  {rate:22.0f}  {rate / base:8.2f}  {ch:22.0f}  {ch / rows[0][2]:8.2f}  {su:16.0f}  {sb:13.0f}  "
              f"{rb:24.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
