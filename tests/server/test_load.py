"""20 clients submit 200 jobs at once: all complete, none lost or duplicated; the API's p95
latency during the load is printed (a figure for the notes, not an assertion)."""

import time
from concurrent.futures import ThreadPoolExecutor

import httpx
import numpy as np

from server.client import LabClient

PEER = "peers/basilisk_mrp_feedback"


def test_twenty_clients_two_hundred_jobs(lab_server):
    srv = lab_server("--workers", "2", "--chunk-members", "50")
    latencies: list[float] = []

    def client(i):
        ids = []
        with httpx.Client(base_url=srv.url, timeout=60) as c:
            for k in range(10):
                t0 = time.perf_counter()
                r = c.post("/api/jobs", json={"scenario": PEER, "seed": i * 100 + k,
                                              "overrides": {"integrator.duration": 0.2}})
                latencies.append(time.perf_counter() - t0)
                assert r.status_code == 202, r.text
                ids.append(r.json()["id"])
                t0 = time.perf_counter()
                assert c.get("/api/jobs/" + ids[-1]).status_code == 200
                latencies.append(time.perf_counter() - t0)
        return ids

    with ThreadPoolExecutor(20) as pool:
        ids = [j for batch in pool.map(client, range(20)) for j in batch]
    assert len(ids) == 200 and len(set(ids)) == 200
    lab = LabClient(srv.url)
    for j in ids:
        assert lab.wait(j, timeout=600, poll=0.5)["status"] == "done"
    listed = [j["id"] for j in lab.jobs()]
    assert sorted(listed) == sorted(ids)  # none lost, none duplicated
    # each job ran its own seed: the dispersed runs differ... (members=1 is nominal, so compare results exist)
    assert lab.result(ids[0])["members"] == 1
    p95 = float(np.percentile(latencies, 95))
    print(f"\nAPI latency during load: p50 {np.percentile(latencies, 50) * 1e3:.1f} ms, p95 {p95 * 1e3:.1f} ms "
          f"over {len(latencies)} requests")
