"""Batch scaling: throughput per member from 100 to 100,000 members, and memory per member.

The Basilisk peer scenario (``scenarios/peers/basilisk_mrp_feedback.yaml``) stepped for a fixed
number of RK4 steps at each batch size, in one process; the baseline is the 100-member rate
measured in the same run. Memory: the peak traced allocation of the stepping (state, stage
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
        rows.append((n, n * args.steps / wall, step_peak / n, run_peak / n))
    base = rows[0][1]
    print(f"{'members':>8}  {'traj-steps/s':>13}  {'per member vs ' + str(rows[0][0]):>18}  "
          f"{'step bytes/member':>17}  {'run bytes/member (' + str(args.steps) + ' steps recorded)':>36}")
    for n, rate, sb, rb in rows:
        print(f"{n:8d}  {rate:13.0f}  {rate / base:18.2f}  {sb:17.0f}  {rb:36.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
