"""Heavy batches: the seed-001 Fig. 2 grid (345 members at a 1e-5 s step) and the hu2017
cases, against the Basilisk peer scenario at the same member count in the same process.

- grid: ``--grid-steps`` steps of ``scenarios/xuanmung2025/fig2_grid.yaml`` (345 members, the
  exact-derivative observer, law and filter: 21 states a member), timed, and the wall time of
  the whole 3 s (300,000 steps) extrapolated; ``--full`` runs all of it;
- hu2017: each case's variants run as ``attlab verify`` runs them (one member, 5,000 steps);
- baseline: the peer scenario (7 states a member) with 345 members for the same steps.

Reports trajectory-steps per second, and state-steps per second (members × states × steps /
s) so that state sizes compare.

``python bench/bench_heavy.py [--grid-steps 2000] [--full]``
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sim_core.claims import run_variant  # noqa: E402
from sim_core.scenario import read_document, validate  # noqa: E402
from sim_core.simulation import Simulation  # noqa: E402

GRID = ROOT / "scenarios" / "xuanmung2025" / "fig2_grid.yaml"
PEER = ROOT / "scenarios" / "peers" / "basilisk_mrp_feedback.yaml"


def stepping(doc, members, steps):
    sim = Simulation.from_document(doc, members=members, seed=0)
    sim.step(3)
    t0 = time.perf_counter()
    sim.step(steps)
    wall = time.perf_counter() - t0
    return wall, sim.layout.size, sim.n_steps


def law_lanes_vectorised() -> bool:
    """Whether LLVM vectorised the quadrotor loop's law lanes (packed divisions in their IR):
    they stayed scalar while they started at a lane known only at run time (numba's
    negative-index wrap hid that the lanes' addresses are consecutive), and the grid then ran
    at the scalar law's speed. Compiles them once more, in memory (about 20 s)."""
    import re

    from sim_core.loops import quadrotor_attitude

    ir = quadrotor_attitude.law_lanes(cache=False).inspect_llvm()
    return re.search(r"fdiv (\w+ )*<\d+ x double>", ir) is not None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid-steps", type=int, default=2000)
    ap.add_argument("--full", action="store_true", help="run the whole grid (about 12 minutes)")
    args = ap.parse_args()
    grid = read_document(GRID)
    B = int(grid["verify_members"])
    if args.full:
        t0 = time.perf_counter()
        Simulation.from_document(grid, members=B).run()
        wall = time.perf_counter() - t0
        n_states, total, steps = Simulation.from_document(grid, members=1).layout.size, 300_000, 300_000
        print(f"fig2 grid, full run: {wall:.0f} s")
    else:
        wall, n_states, total = stepping(grid, B, args.grid_steps)
        steps = args.grid_steps
    g_rate = B * steps / wall
    print(f"fig2 grid: {B} members x {n_states} states, {g_rate:,.0f} traj-steps/s, {g_rate * n_states:,.0f} state-steps/s; "
          f"whole 3 s ({total:,} steps): {total * B / g_rate / 60:.1f} min")
    print(f"the constrained law's lanes vectorised: {law_lanes_vectorised()}")
    p_wall, p_states, _ = stepping(read_document(PEER), B, args.grid_steps)
    p_rate = B * args.grid_steps / p_wall
    print(f"peer scenario at {B} members x {p_states} states: {p_rate:,.0f} traj-steps/s, {p_rate * p_states:,.0f} state-steps/s")
    print(f"grid / peer per member-step: {g_rate / p_rate:.2f}; per state-step: {g_rate * n_states / (p_rate * p_states):.2f}")
    for case in ("case_a", "case_b", "case_c"):
        path = ROOT / "scenarios" / "hu2017" / f"{case}.yaml"
        doc = read_document(path)
        for v in (validate(doc).variants or [None]):
            t0 = time.perf_counter()
            res = run_variant(doc, v, str(path))
            wall = time.perf_counter() - t0
            print(f"hu2017 {case} [{v}]: {res.steps} steps in {wall:.2f} s, {res.steps / wall:,.0f} traj-steps/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
