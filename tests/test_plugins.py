"""Components from another package: the example package ``examples/plugin_controller`` is
installed into a fresh virtual environment (on top of this one, nothing downloaded) and its
controller and disturbance term are used through that environment's command line and API."""

import json
import shutil
import site
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "plugin_controller"
SCENARIO = EXAMPLE / "scenarios" / "saturated_slew.yaml"


def _run(py: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    out = subprocess.run([str(py), *args], capture_output=True, text=True, timeout=300)
    if check and out.returncode != 0:
        raise AssertionError(f"{args} exited {out.returncode}:\n{out.stdout}\n{out.stderr}")
    return out


@pytest.fixture(scope="module")
def plugin_python(tmp_path_factory) -> Path:
    """The python of a new virtual environment that sees this one's packages and has the
    example package installed."""
    env = tmp_path_factory.mktemp("plugin-env") / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(env)], check=True)
    py = env / "bin" / "python"
    purelib = Path(_run(py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])").stdout.strip())
    if sys.prefix != sys.base_prefix:  # this environment is itself a venv: --system-site-packages does not reach it
        lines = [f"import site; site.addsitedir({p!r})" for p in site.getsitepackages()]
        (purelib / "_attlab_parent_env.pth").write_text("\n".join(lines) + "\n")
    # the build backend (setuptools, and wheel for its bdist_wheel), pip and the lab are all there
    _run(py, "-c", "import setuptools, wheel, pip, attlab, sim_core.registry")
    src = tmp_path_factory.mktemp("plugin-src") / "plugin_controller"
    shutil.copytree(EXAMPLE, src)  # build files land in the copy, not in the checkout
    _run(py, "-m", "pip", "install", "--no-deps", "--no-build-isolation", "--no-index", "--quiet", str(src))
    return py


def test_the_example_package_registers_its_components(plugin_python):
    out = _run(plugin_python, "-c", "from importlib.metadata import entry_points; "
               "print(sorted(e.name for e in entry_points(group='attlab.components')))").stdout
    assert "saturated_pd" in out and "square_wave" in out
    schema = json.loads(_run(plugin_python, "-m", "attlab.cli", "schema").stdout)
    assert "SaturatedPDParams" in schema["$defs"] and "SquareWaveParams" in schema["$defs"]
    assert schema["$defs"]["SaturatedPDParams"]["properties"]["u_max"]["exclusiveMinimum"] == 0


def test_a_scenario_using_the_plugin_runs_in_the_cli(plugin_python):
    s = json.loads(_run(plugin_python, "-m", "attlab.cli", "run", str(SCENARIO), "--json").stdout)
    assert s["status"] == "done" and s["scenario"] == "saturated_slew"
    assert s["metrics"]["peak_torque"] <= 0.05 + 1e-12  # the law's saturation: its own limit, not a PD's
    assert s["metrics"]["peak_torque"] > 0.049  # a 60° slew does saturate
    assert s["metrics"]["settling_time"] < 60.0
    assert s["final"]["disturbance"] == pytest.approx([0.001, 0.0, 0.0])  # the square wave at t = 60 s = 3 periods


def test_the_plugin_validates_and_runs_from_python(plugin_python):
    bad = _run(plugin_python, "-m", "attlab.cli", "run", str(SCENARIO), "--set", "controller.u_max=-1", check=False)
    assert bad.returncode == 2 and "controller.saturated_pd.u_max" in bad.stderr
    code = ("import attlab; ds = attlab.run(%r, members=2, overrides={'integrator.duration': 5.0}).to_xarray(); "
            "print(ds.sizes['member'], float(abs(ds.torque).max()))" % str(SCENARIO))
    members, peak = _run(plugin_python, "-c", code).stdout.split()
    assert members == "2" and float(peak) <= 0.05 + 1e-12


def test_the_example_package_tests_pass(plugin_python):
    _run(plugin_python, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--pyargs", "attlab_saturated_pd")


def test_without_the_package_the_kind_is_unknown():
    out = subprocess.run([sys.executable, "-m", "attlab.cli", "run", str(SCENARIO)], capture_output=True, text=True)
    assert out.returncode == 2 and "saturated_pd" in out.stderr
