import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

SCENARIOS = ROOT / "scenarios"
#: the test files that take minutes (cold kernel builds, the browser), run first: with one
#: pytest worker per core (scripts/test), a worker given one of them last would run alone
LONGEST_FIRST = ("tests/test_kernel_cache.py", "tests/server/test_cold_start.py", "tests/e2e/test_live_lab.py",
                 "tests/e2e/test_compare_ensemble.py", "tests/e2e/test_live_layout.py")


def pytest_collection_modifyitems(config, items):
    rank = {ROOT / name: i for i, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(Path(str(item.fspath)), len(rank)))  # stable: the rest keep their order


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
