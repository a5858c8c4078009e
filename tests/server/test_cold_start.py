"""A lab server started on an empty kernel cache, with 20 jobs submitted at once the moment
it answers: the server builds the cache once, in its own process, before any worker starts,
and every job completes; the undispersed ones give the Basilisk peer's numbers."""

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from server.client import LabClient
from tests.helpers import LabServer
from tests.test_kernel_cache import PEER, Q_BASILISK


def test_cold_cache_server_completes_twenty_concurrent_jobs(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("ATTLAB_CACHE_DIR", "NUMBA_CACHE_DIR")}
    cache = tmp_path / "cache"
    srv = LabServer(tmp_path / "data", "--workers", "2", "--cache-dir", str(cache), env=env, start_timeout=300).start()
    try:
        lab = LabClient(srv.url)
        members = [1 + i % 3 for i in range(20)]
        with ThreadPoolExecutor(8) as pool:
            jobs = list(pool.map(lambda i: LabClient(srv.url).submit(PEER, members=members[i], seed=i), range(20)))
        for job, m in zip(jobs, members):
            info = lab.wait(job, timeout=300)
            assert info["status"] == "done", info
            q = np.asarray(lab.signals(job, signals=["q"])["q"])
            assert q.shape[0] == m and np.isfinite(q).all()
            if m == 1:  # a single run is the nominal scenario: Basilisk's
                np.testing.assert_allclose(q[0, -1], Q_BASILISK, atol=1e-6)
        assert len(list(cache.glob("kernels/*/MANIFEST.json"))) == 1
    finally:
        srv.stop()
