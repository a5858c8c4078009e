import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

SCENARIOS = ROOT / "scenarios"


@pytest.fixture(scope="session", autouse=True)
def compiled_loops_built():
    """Every compiled loop built (or found built) in the kernel cache the suite shares, before
    the first test, as ``attlab serve`` does in the background: a test that opens a live session
    or times a run does not pay a loop's first compilation (tests/test_kernel_cache.py and
    tests/server/test_cold_start.py start from empty caches of their own). Two processes, one
    loop each at a time, so both cores compile."""
    from sim_core import compiled_loop, kernel_cache

    helper = kernel_cache.build_parts_in_background()
    for loops in reversed(list(compiled_loop.LOOPS.values())):
        for loop in reversed(loops):
            compiled_loop.ready(loop)
    if helper is not None:
        helper.wait()


@pytest.fixture
def scenario_doc():
    from sim_core.scenario import read_document

    def load(sid: str) -> dict:
        return read_document(SCENARIOS / f"{sid}.yaml")

    return load
