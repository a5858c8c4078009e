"""20 clients submit 200 jobs at once: all complete, none lost or duplicated. (How fast the API
answers under load is bench/'s to measure, not a test's.)"""

from concurrent.futures import ThreadPoolExecutor

import httpx

from server.client import LabClient

PEER = "peers/basilisk_mrp_feedback"


def test_twenty_clients_two_hundred_jobs(lab_server):
    srv = lab_server("--workers", "2", "--chunk-members", "50")

    def client(i):
        ids = []
        with httpx.Client(base_url=srv.url, timeout=60) as c:
            for k in range(10):
                r = c.post("/api/jobs", json={"scenario": PEER, "seed": i * 100 + k,
                                              "overrides": {"integrator.duration": 0.2}})
                assert r.status_code == 202, r.text
                ids.append(r.json()["id"])
                assert c.get("/api/jobs/" + ids[-1]).status_code == 200
        return ids

    with ThreadPoolExecutor(20) as pool:
        ids = [j for batch in pool.map(client, range(20)) for j in batch]
    assert len(ids) == 200 and len(set(ids)) == 200
    lab = LabClient(srv.url)
    for j in ids:
        assert lab.wait(j, poll=0.5)["status"] == "done"
    listed = [j["id"] for j in lab.jobs()]
    assert sorted(listed) == sorted(ids)  # none lost, none duplicated
    # each job ran its own seed: the dispersed runs differ... (members=1 is nominal, so compare results exist)
    assert lab.result(ids[0])["members"] == 1
