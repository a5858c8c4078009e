"""The public Python API (``import attlab``): labelled results checked against the core's own
arrays, NetCDF round trips, sweeps and claims."""

import json

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

import attlab
from sim_core.scenario import ScenarioError, apply_overrides, variant_document
from sim_core.simulation import Simulation

PEER = "peers/basilisk_mrp_feedback"
SHORT = {"integrator.duration": 2.0}


def _core(doc, members, seed):
    """The same run through the core directly (dispersions drawn for batches)."""
    return Simulation.from_document(doc, members=members, seed=seed).run()


def test_run_to_xarray_matches_the_core(scenario_doc):
    res = attlab.run(PEER, members=4, seed=7, overrides=SHORT)
    ds = res.to_xarray()
    ref = _core(apply_overrides(scenario_doc(PEER), SHORT), 4, 7)
    assert ds.sizes["member"] == 4 and ds.sizes["time"] == len(ref.t)
    assert ds["q"].dims == ("member", "time", "q_component")
    assert list(ds["q_component"].values) == ["w", "x", "y", "z"]
    np.testing.assert_array_equal(ds["time"].values, ref.t)
    for name in ("q", "omega", "torque", "attitude_error_angle"):
        np.testing.assert_array_equal(ds[name].values, ref.signals[name])
    assert ds["omega"].attrs["units"] == "rad/s" and ds["torque"].attrs["units"] == "N m"
    assert ds["time"].attrs["units"] == "s"
    assert ds["metric_energy"].attrs["units"] == "(N m)^2 s" and ds["metric_settling_time"].attrs["units"] == "s"
    # the members differ (dispersed), so a member mix-up would show
    assert np.ptp(ds["q"].isel(time=0, q_component=0).values) > 0


def test_metrics_frame_one_row_a_member(scenario_doc):
    res = attlab.run(PEER, members=3, seed=2, overrides=SHORT)
    ref = _core(apply_overrides(scenario_doc(PEER), SHORT), 3, 2)
    df = res.metrics
    assert isinstance(df, pd.DataFrame) and list(df.index) == [0, 1, 2] and df.index.name == "member"
    for k, v in ref.metrics.items():
        np.testing.assert_array_equal(df[k].to_numpy(), v)
    assert (df["status"] == "done").all()


def test_digest_follows_the_document():
    a = attlab.run(PEER, overrides=SHORT).to_xarray().attrs
    b = attlab.run(PEER, overrides=SHORT, seed=3).to_xarray().attrs
    c = attlab.run(PEER, overrides={**SHORT, "controller.P": 5.0}).to_xarray().attrs
    assert a["digest"] == b["digest"] != c["digest"]
    assert len(a["digest"]) == 64 and json.loads(a["scenario_document"])["integrator"]["duration"] == 2.0
    assert (a["seed"], b["seed"]) == ("0", "3")


def test_formation_has_an_agent_axis(scenario_doc):
    over = {"integrator.duration": 0.5}
    ds = attlab.run("demos/formation_sync", overrides=over).to_xarray()
    ref = _core(apply_overrides(scenario_doc("demos/formation_sync"), over), 1, None)
    n = len(scenario_doc("demos/formation_sync")["plant"]["agents"])
    assert ds["q"].dims == ("member", "time", "agent", "q_component") and ds.sizes["agent"] == n
    assert ds["attitude_error_angle"].dims == ("member", "time", "agent")
    assert "agent" not in ds["disturbance"].dims  # one disturbance for the formation
    np.testing.assert_array_equal(ds["q"].values, ref.signals["q"])


@pytest.mark.parametrize("sid", [PEER, "demos/formation_sync", "demos/chaser_approach"])
def test_netcdf_round_trip_is_identical(tmp_path, sid):
    ds = attlab.run(sid, members=2, overrides={"integrator.duration": 0.5}).to_xarray()
    path = attlab.run(sid, members=2, overrides={"integrator.duration": 0.5}).to_netcdf(tmp_path / "run.nc")
    back = attlab.load(path)
    xr.testing.assert_identical(ds, back)
    for k in ds.variables:
        assert back[k].dtype == ds[k].dtype, k


def test_variant_and_record(scenario_doc):
    doc = scenario_doc("hu2017/case_a")
    variant = sorted(doc["variants"])[0]
    over = {"integrator.duration": 0.2}
    res = attlab.run("hu2017/case_a", variant=variant, overrides=over, record=["q", "omega"])
    ref = _core(apply_overrides(variant_document(doc, variant), over), 1, None)
    ds = res.to_xarray()
    assert ds.attrs["variant"] == variant
    assert {"q", "omega"} <= set(ds.data_vars) and "wheel_speed" not in ds
    np.testing.assert_array_equal(ds["omega"].values, ref.signals["omega"])


def test_run_takes_a_document_and_a_path(tmp_path, scenario_doc):
    doc = apply_overrides(scenario_doc(PEER), SHORT)
    f = tmp_path / "mine.yaml"
    f.write_text(yaml.safe_dump(doc))
    a, b = attlab.run(doc).to_xarray(), attlab.run(str(f)).to_xarray()
    np.testing.assert_array_equal(a["q"].values, b["q"].values)
    assert a.attrs["digest"] == b.attrs["digest"]


def test_errors_name_the_problem():
    with pytest.raises(ScenarioError, match="no such file or bundled scenario"):
        attlab.run("no/such/scenario")
    with pytest.raises(ScenarioError, match="members"):
        attlab.run(PEER, members=0)
    with pytest.raises(ScenarioError, match="controller.mrp_feedback.K"):
        attlab.run(PEER, overrides={"controller.K": "high"})


def test_sweep_has_a_coordinate_per_path(tmp_path, scenario_doc):
    values = {"controller.K": [0.5, 2.0], "plant.initial.omega": [[0.0, 0, 0], [0.02, 0, 0]]}
    sw = attlab.sweep(PEER, values, overrides=SHORT)
    ds = sw.to_xarray()
    assert ds.sizes["point"] == 4
    np.testing.assert_array_equal(ds["controller.K"].values, [0.5, 0.5, 2.0, 2.0])
    assert ds["plant.initial.omega"].dims == ("point", "plant.initial.omega_component")
    base = apply_overrides(scenario_doc(PEER), SHORT)
    for i, (k, w) in enumerate([(0.5, [0.0, 0, 0]), (0.5, [0.02, 0, 0]), (2.0, [0.0, 0, 0]), (2.0, [0.02, 0, 0])]):
        ref = _core(apply_overrides(base, {"controller.K": k, "plant.initial.omega": w}), 1, None)
        np.testing.assert_array_equal(ds["q"].isel(point=i).values, ref.signals["q"])
        np.testing.assert_array_equal(sw.metrics.loc[(i, 0), "energy"], ref.metrics["energy"][0])
    xr.testing.assert_identical(ds, attlab.load(sw.to_netcdf(tmp_path / "sweep.nc")))


def test_verify_returns_the_claims_as_a_frame(tmp_path, scenario_doc):
    doc = apply_overrides(scenario_doc(PEER), SHORT)
    doc["claims"] = [
        {"id": "E", "quote": "small effort", "metric": "energy", "paper": 0.0, "bound": 1e6, "relation": "less_than",
         "kind": "check", "reason": "a loose bound"},
        {"id": "T", "quote": "settles at once", "metric": "settling_time", "paper": 0.0, "tolerance": 0.01,
         "kind": "reproduces"},
    ]
    f = tmp_path / "claimed.yaml"
    f.write_text(yaml.safe_dump(doc))
    df = attlab.verify([str(f)], jobs=1)
    ref = _core(doc, 1, None)
    assert list(df["claim"]) == ["E", "T"]
    assert df.loc[0, "measured"] == pytest.approx(ref.metrics["energy"][0])
    assert bool(df.loc[0, "holds"]) and df.loc[0, "status"] == "holds"
    assert not bool(df.loc[1, "holds"]) and df.loc[1, "status"] == "FAILED"
    assert {"paper", "test", "kind", "quote"} <= set(df.columns)


def test_replay_shows_the_member_in_the_lab_scene_of_its_plant():
    """The replay re-runs the chosen Monte Carlo member alone and draws it with the live lab's
    scene: the member it steps through ends where the batch's member ended."""
    import numpy as np

    from attlab.replay import lab_replay_html, replay_simulation
    from web.scenes import scene_for

    res = attlab.run("demos/spacecraft_slew", members=3, seed=5, overrides={"integrator.duration": 3.0})
    sim = replay_simulation(res.document.doc, seed=res.seed, member=2, disperse=True)
    sim.step(sim.n_steps)
    np.testing.assert_array_equal(sim.signals_now()["q"][0], res.raw.final("q")[2])
    assert not np.array_equal(res.raw.final("q")[1], res.raw.final("q")[2])  # the members differ
    assert scene_for(sim).__name__ == "SpacecraftScene"
    page = lab_replay_html(res.document.doc, seed=res.seed, member=2, disperse=True, max_frames=10)
    assert "__VISER_EMBED_DATA__" in page
    html = res.replay(member=2, max_frames=10).data
    assert html.startswith("<div><iframe srcdoc=")
