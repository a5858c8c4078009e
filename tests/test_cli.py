"""The attlab command line, end to end in a subprocess."""

import csv
import json
import subprocess
import sys

import numpy as np


def attlab(*args, check=True):
    return subprocess.run([sys.executable, "-m", "attlab.cli", *args], capture_output=True, text=True, check=check)


def test_list_shows_every_bundled_scenario():
    out = attlab("list").stdout
    for sid in ("demos/spacecraft_slew", "demos/quadrotor_step", "demos/formation_sync", "demos/chaser_approach",
                "peers/basilisk_mrp_feedback"):
        assert sid in out


def test_schema_is_json_schema():
    schema = json.loads(attlab("schema").stdout)
    assert schema["title"] == "Scenario"
    for key in ("plant", "controller", "integrator", "claims", "dispersions"):
        assert key in schema["properties"]
    assert "integrator" in schema["required"]


def test_run_round_trip(tmp_path):
    out = attlab("run", "demos/quadrotor_step", "--set", "integrator.duration=1.0", "--set", "controller.kp=49",
                 "--out", str(tmp_path), "--json")
    summary = json.loads(out.stdout)
    assert summary["scenario"] == "quadrotor_step" and summary["status"] == "done"
    assert summary["t_final"] == 1.0
    assert set(summary["metrics"]) == {"settling_time", "overshoot"}
    for key in ("q", "omega", "torque", "euler"):
        assert key in summary["final"]
    npz = np.load(tmp_path / "signals.npz")
    assert npz["t"][-1] == 1.0
    np.testing.assert_allclose(npz["q"][0, -1], summary["final"]["q"])
    with open(tmp_path / "signals.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == len(npz["t"])
    assert float(rows[-1]["omega_2"]) == npz["omega"][0, -1, 2]
    saved = json.loads((tmp_path / "summary.json").read_text())
    assert saved["final"] == summary["final"]
    assert summary["events"] == []


def test_override_changes_the_run():
    a = json.loads(attlab("run", "demos/quadrotor_step", "--set", "integrator.duration=0.5", "--json").stdout)
    b = json.loads(attlab("run", "demos/quadrotor_step", "--set", "integrator.duration=0.5", "--set",
                          "controller.kp=4", "--json").stdout)
    assert abs(a["final"]["euler"][0] - b["final"]["euler"][0]) > 0.01


def test_monte_carlo_members(tmp_path):
    out = attlab("run", "peers/basilisk_mrp_feedback", "--members", "8", "--seed", "5", "--set",
                 "integrator.duration=2.0", "--json", "--out", str(tmp_path))
    s = json.loads(out.stdout)
    assert s["members"] == 8
    assert len(s["metrics"]["energy"]) == 8
    st = s["statistics"]["energy"]
    assert st["min"] <= st["p50"] <= st["max"] and st["std"] > 0
    assert np.load(tmp_path / "signals.npz")["q"].shape[0] == 8


def test_invalid_file_names_file_and_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nplant: {kind: rigid_spacecraft, inertia: [[1,0,0],[0,1,0],[0,0,-1]]}\n"
                   "controller: {kind: quaternion_pd}\nintegrator: {step: 0.1, duration: 1}\n")
    r = attlab("run", str(bad), "--out", str(tmp_path / "o"), check=False)
    assert r.returncode == 2
    assert "bad.yaml" in r.stderr and "plant.rigid_spacecraft.inertia" in r.stderr and "positive definite" in r.stderr
    assert not (tmp_path / "o").exists()  # nothing ran
    r = attlab("run", "demos/quadrotor_step", "--set", "controller.kp=-3", check=False)
    assert r.returncode == 2 and "controller.quadrotor_pd.kp" in r.stderr
    r = attlab("run", "no/such/scenario", check=False)
    assert r.returncode == 2 and "no such file or bundled scenario" in r.stderr
