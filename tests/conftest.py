import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

SCENARIOS = ROOT / "scenarios"


@pytest.fixture
def scenario_doc():
    from sim_core.scenario import read_document

    def load(sid: str) -> dict:
        return read_document(SCENARIOS / f"{sid}.yaml")

    return load
