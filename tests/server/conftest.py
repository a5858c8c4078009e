"""A real lab server per test (`attlab serve` on a free loopback port)."""

import pytest

from tests.helpers import LabServer


@pytest.fixture
def lab_server(tmp_path):
    servers = []

    def start(*args, data=None):
        s = LabServer(data or tmp_path / "data", *args).start()
        servers.append(s)
        return s

    yield start
    for s in servers:
        s.stop()
