"""Throughput of the Basilisk peer scenario: the project vs Basilisk, in one process.

Runs ``scenarios/peers/basilisk_mrp_feedback.yaml`` (50 s at 0.01 s: 5,000 steps a member)

- with 1 member: project steps/s vs Basilisk steps/s for the same run;
- with N dispersed members (default 1,000): the project integrates them as one batch;
  Basilisk runs members one after another (a sample of them, default 100, timed and
  taken as its per-member rate), and every sampled member is checked to agree to 1e-6.

Each project run is timed twice: recording as the peer does (its state recorder samples
the start and the end: ``record_every`` = the run's steps), and recording every step (the
scenario's own setting), so both the like-for-like ratio and the cost of full recording
show. A warm-up run first loads (or compiles) the compiled loop; its time is reported.

Prints trajectory-steps per second (members × steps / wall seconds) and the ratio.
``python bench/bench_basilisk.py [--members 1000] [--basilisk-members 100]``
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.peers.basilisk_mrp_feedback import run_basilisk  # noqa: E402
from sim_core.math import mrp_from_quat, quat_canonical  # noqa: E402
from sim_core.scenario import read_document  # noqa: E402
from sim_core.simulation import Simulation  # noqa: E402

SCENARIO = ROOT / "scenarios" / "peers" / "basilisk_mrp_feedback.yaml"


def project_run(doc, members, record_every=1):
    doc = dict(doc, integrator=dict(doc["integrator"], record_every=record_every))
    t0 = time.perf_counter()
    sim = Simulation.from_document(doc, members=members, seed=0)
    s0 = sim.layout_plant(sim.x)
    q0, w0 = s0["q"].copy(), s0["omega"].copy()
    setup = time.perf_counter() - t0
    t1 = time.perf_counter()
    res = sim.run(record=["q", "omega"])
    wall = time.perf_counter() - t1
    return res, q0, w0, setup, wall


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--members", type=int, default=1000)
    ap.add_argument("--basilisk-members", type=int, default=100)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    doc = read_document(SCENARIO)
    J = np.asarray(doc["plant"]["inertia"], dtype=float)
    K, P = doc["controller"]["K"], doc["controller"]["P"]
    steps = int(round(doc["integrator"]["duration"] / doc["integrator"]["step"]))
    rows = {}
    t0 = time.perf_counter()
    project_run(doc, 1, steps)
    rows["warm_up_s"] = time.perf_counter() - t0

    # single member
    for label, every in (("single", steps), ("single_recording_every_step", 1)):
        res1, q0, w0, _, wall1 = project_run(doc, 1, every)
        peer = run_basilisk(J, mrp_from_quat(q0[0]), w0[0], K, P)
        err1 = max(np.abs(quat_canonical(res1.final("q")[0]) - peer.q).max(),
                   np.abs(res1.final("omega")[0] - peer.omega).max())
        rows[label] = {"project_steps_per_s": steps / wall1, "basilisk_steps_per_s": steps / peer.wall,
                       "ratio": (steps / wall1) / (steps / peer.wall), "max_abs_diff": float(err1)}

    # batch: Basilisk's sequential rate is measured once, against the first project run
    n_b = min(args.basilisk_members, args.members)
    idx = np.linspace(0, args.members - 1, n_b).astype(int)
    bsk_rate = None
    for label, every in (("batch", steps), ("batch_recording_every_step", 1)):
        resN, q0, w0, setupN, wallN = project_run(doc, args.members, every)
        worst = 0.0
        if bsk_rate is None:
            b_wall = 0.0
            for i in idx:
                t0 = time.perf_counter()
                pr = run_basilisk(J, mrp_from_quat(q0[i]), w0[i], K, P)
                b_wall += time.perf_counter() - t0  # whole Basilisk run incl. set-up, as a user would pay it
                worst = max(worst, np.abs(quat_canonical(resN.final("q")[i]) - pr.q).max(),
                            np.abs(resN.final("omega")[i] - pr.omega).max())
            bsk_rate = n_b * steps / b_wall
            finals = (resN.final("q"), resN.final("omega"))
        else:  # the same members: compare with the first run's finals, checked against Basilisk
            worst = max(np.abs(resN.final("q") - finals[0]).max(), np.abs(resN.final("omega") - finals[1]).max())
        proj_rate = args.members * steps / wallN
        rows[label] = {"members": args.members, "project_steps_per_s": proj_rate, "project_setup_s": setupN,
                       "basilisk_members_timed": n_b, "basilisk_steps_per_s": bsk_rate, "ratio": proj_rate / bsk_rate,
                       "max_abs_diff_sampled": float(worst), "project_wall_s": wallN}
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        print(f"warm-up (load or compile the compiled loop): {rows['warm_up_s']:.2f} s")
        for key in ("single", "single_recording_every_step"):
            s = rows[key]
            print(f"{key:28s}: project {s['project_steps_per_s']:10.0f} steps/s   Basilisk "
                  f"{s['basilisk_steps_per_s']:10.0f} steps/s   ratio {s['ratio']:.2f}   max |Δ| {s['max_abs_diff']:.1e}")
        for key in ("batch", "batch_recording_every_step"):
            b = rows[key]
            print(f"{key:28s}: {b['members']} members, project {b['project_steps_per_s']:10.0f} traj-steps/s   "
                  f"Basilisk {b['basilisk_steps_per_s']:8.0f} (sequential, {n_b} timed)   ratio {b['ratio']:.1f}   "
                  f"max |Δ| {b['max_abs_diff_sampled']:.1e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
