"""Every bundled demo validates, runs in seconds and does what its description says."""

import numpy as np
import pytest

from sim_core.catalog import entries
from sim_core.scenario import read_document, validate, variant_document
from sim_core.simulation import Simulation


def test_every_bundled_scenario_validates():
    ids = [e.id for e in entries()]
    assert len(ids) >= 5
    for e in entries():
        doc = read_document(e.path)
        sc = validate(doc, str(e.path))
        for v in sc.variants:
            validate(variant_document(doc, v), f"{e.path} [{v}]")


@pytest.mark.parametrize("sid, metric, bound", [
    ("demos/spacecraft_slew", "settling_time", 30.0),
    ("demos/quadrotor_step", "settling_time", 2.0),
    ("demos/formation_sync", "settling_time", 145.0),
    ("demos/chaser_approach", "position_settling", 180.0),
])
def test_demo_converges(scenario_doc, sid, metric, bound):
    res = Simulation.from_document(scenario_doc(sid)).run()
    assert res.status == "done"
    assert res.metrics[metric][0] < bound
    assert all(np.isfinite(v).all() for v in res.signals.values())
