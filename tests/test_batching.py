"""A batch equals its members run one by one, with dispersions and noise."""

import json

import numpy as np
import pytest

from sim_core.scenario import apply_overrides
from sim_core.simulation import Simulation


@pytest.mark.parametrize(
    "sid, extra",
    [
        ("demos/spacecraft_slew", {"sensors.attitude_noise.enabled": True, "integrator.duration": 4.0}),
        ("peers/basilisk_mrp_feedback", {"integrator.duration": 5.0}),
        ("demos/formation_sync", {"integrator.duration": 10.0}),
        ("demos/quadrotor_step", {"integrator.duration": 0.5}),
    ],
)
def test_batch_equals_members_alone(scenario_doc, sid, extra):
    doc = apply_overrides(scenario_doc(sid), extra)
    batch = Simulation.from_document(doc, members=4, seed=11).run()
    for i in (0, 3):
        alone = Simulation.from_document(doc, members=1, seed=11, member_offset=i, disperse=True).run()
        for name, sig in batch.signals.items():
            np.testing.assert_allclose(sig[i], alone.signals[name][0], rtol=0, atol=1e-12, err_msg=name)
    # members really differ (the dispersions are drawn)
    q = batch.signals["q"][:, 0]
    assert np.abs(q[0] - q[1]).max() > 1e-3


def test_seed_changes_draws(scenario_doc):
    doc = scenario_doc("peers/basilisk_mrp_feedback")
    a = Simulation.from_document(doc, members=2, seed=1)
    b = Simulation.from_document(doc, members=2, seed=2)
    assert np.abs(a.x - b.x).max() > 1e-3
    c = Simulation.from_document(doc, members=2, seed=1)
    np.testing.assert_array_equal(a.x, c.x)


def test_single_run_is_nominal(scenario_doc):
    doc = scenario_doc("peers/basilisk_mrp_feedback")
    sim = Simulation.from_document(doc)
    np.testing.assert_allclose(sim.layout_plant(sim.x)["omega"][0], [0.01, -0.01, 0.005])


def test_chunked_batch_is_the_same_as_one_batch(scenario_doc):
    """sim_core.batch runs big batches in member chunks; members draw their own dispersions,
    so chunks of 3 give exactly what one batch of 8 gives."""
    from sim_core.batch import run_batch

    doc = apply_overrides(scenario_doc("demos/quadrotor_step"), {"integrator.duration": 0.5})
    whole = Simulation.from_document(doc, members=8).run()
    chunked = run_batch(doc, 8, chunk_members=3)
    assert chunked.n_members == 8
    for k, v in whole.signals.items():
        np.testing.assert_array_equal(chunked.signals[k], v)
    for k, v in whole.metrics.items():
        np.testing.assert_array_equal(chunked.metrics[k], v)


def test_chunks_written_to_disk_as_they_complete(scenario_doc, tmp_path):
    """--out writes each chunk's recording and keeps only its final sample in memory; the
    files are those of the run kept whole."""
    from attlab.output import ChunkWriter, write_all
    from sim_core.batch import run_batch

    doc = apply_overrides(scenario_doc("demos/quadrotor_step"), {"integrator.duration": 0.5})
    whole = run_batch(doc, 8)
    kept = []
    writer = ChunkWriter(tmp_path / "streamed")

    def add(part):
        kept.append(writer.add(part))
        return kept[-1]

    streamed = run_batch(doc, 8, chunk_members=3, on_chunk=add)
    assert len(kept) == 3 and all(r.t.shape == (1,) for r in kept)  # memory held one sample a chunk
    files = writer.finish(streamed)
    ref = write_all(whole, tmp_path / "whole")
    with np.load(files["npz"]) as a, np.load(ref["npz"]) as b:
        assert sorted(a.files) == sorted(b.files) and b["q"].shape[1] > 10
        for k in b.files:
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    assert open(files["csv"]).read() == open(ref["csv"]).read()
    sa, sb = (json.loads(open(f["summary"]).read()) for f in (files, ref))
    assert sa["final"] == sb["final"] and sa["metrics"] == sb["metrics"]
    assert not (tmp_path / "streamed" / ".parts").exists()
