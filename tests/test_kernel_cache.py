"""The kernel cache survives what a fresh machine does to it (sim_core/kernel_cache.py).

Real processes, real numba compilation, an empty cache folder of the test's own: several
``attlab run`` processes started at the same moment on a cold cache (what ``attlab serve``,
``attlab verify`` and two students' terminals do), and caches planted corrupt, foreign or
half-built. Every process must exit 0 with the Basilisk peer's numbers."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tests.conftest import ROOT
from tests.helpers import wait_until

PEER = "peers/basilisk_mrp_feedback"
# Basilisk's own final attitude for the peer scenario (tests/test_basilisk_crosscheck.py runs
# Basilisk and checks it still gives this)
Q_BASILISK = np.array([0.99699485, 0.02157983, -0.04219703, 0.06127802])


def _env(cache_home: Path, **extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("ATTLAB_CACHE_DIR", "NUMBA_CACHE_DIR")}
    env.update(XDG_CACHE_HOME=str(cache_home), **extra)
    return env


def _start(scenario: str, env: dict[str, str]) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "attlab.cli", "run", scenario, "--json"], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _finish(p: subprocess.Popen, what: str) -> dict:
    out, err = p.communicate(timeout=600)
    assert p.returncode == 0, f"{what}: exit {p.returncode} ({'signal ' + str(-p.returncode) if p.returncode < 0 else ''})\n{err[-2000:]}"
    return {"summary": json.loads(out), "stderr": err}


def _assert_peer(summary: dict, what: str) -> None:
    assert summary["status"] == "done", what
    np.testing.assert_allclose(summary["final"]["q"], Q_BASILISK, atol=1e-6, err_msg=what)


def _kernel_dirs(cache_home: Path) -> list[Path]:
    return [p for p in (cache_home / "attitude-lab" / "kernels").iterdir() if p.is_dir() and ".aside-" not in p.name]


@pytest.fixture(scope="module")
def cold_starts(tmp_path_factory):
    """Four ``attlab run`` processes started at the same moment on an empty cache: the cache
    folder they built in, and each one's exit code, output and error stream."""
    home = tmp_path_factory.mktemp("cold")
    procs = [_start(PEER, _env(home)) for _ in range(4)]
    runs = []
    for p in procs:
        out, err = p.communicate(timeout=600)
        runs.append((p.returncode, out, err))
    return home, runs


def _assert_ran(runs) -> None:
    for i, (rc, out, err) in enumerate(runs):
        assert rc == 0, f"process {i}: exit {rc}\n{err[-2000:]}"
        _assert_peer(json.loads(out), f"process {i}")


@pytest.fixture(scope="module")
def sealed_cache(cold_starts):
    """The cache the four cold starts built (the core and the rigid-spacecraft loop), copied
    fresh into each test that spoils it."""
    home, runs = cold_starts
    _assert_ran(runs)
    return home


def test_concurrent_cold_starts_all_succeed(cold_starts, tmp_path):
    """An empty cache, four processes at the same moment (:func:`cold_starts`), then two more
    (one of them a scenario of another loop) on a copy of what they built. Races of the same
    kind run in other tests: two processes building two loops at once
    (test_two_loops_built_at_once_leave_the_cache_sealed), and twenty jobs on a cold server
    (tests/server/test_cold_start.py)."""
    built, runs = cold_starts
    _assert_ran(runs)
    home = tmp_path / "home"
    shutil.copytree(built, home)
    env = _env(home)
    then = [_start(PEER, env), _start("hu2011/normal", env)]
    _assert_peer(_finish(then[0], "later peer")["summary"], "later peer")
    assert _finish(then[1], "fault-tolerant")["summary"]["status"] == "done"
    # the cache lives in the user's cache folder, sealed by its manifest, never in the tree
    (d,) = _kernel_dirs(home)
    assert (d / "MANIFEST.json").exists() and any(d.rglob("*.nbi"))
    assert not (ROOT / ".numba_cache").exists()



def _copy_of(sealed: Path, dest: Path) -> Path:
    shutil.copytree(sealed, dest)
    (d,) = _kernel_dirs(dest)
    return d


def _data_files(d: Path, part: str | None = None) -> list[Path]:
    """The machine-code files of the core (``part`` None) or of one compiled loop."""
    from sim_core.kernel_cache import _part_of

    return sorted((f for f in d.rglob("*.nbc") if _part_of(f.relative_to(d).as_posix()) == part),
                  key=lambda p: p.stat().st_size)


def _sealed_state(home: Path) -> list:
    code = "from sim_core import kernel_cache as k; print([k.problem()] + [k.part_problem(p) for p in k.PARTS])"
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=_env(home), capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return _last_list(out.stdout)


def _sealed_by_part(home: Path) -> dict[str, str | None]:
    """:func:`_sealed_state` by name: "core" and each loop, None where sealed."""
    from sim_core.kernel_cache import PARTS

    return dict(zip(("core",) + PARTS, _sealed_state(home)))


def _last_list(text: str) -> list:
    import ast

    return ast.literal_eval(text.strip().splitlines()[-1])


def test_a_cold_run_builds_only_the_loop_it_runs(sealed_cache):
    """The peer run built the core and the rigid-spacecraft loop, not the other loops."""
    (d,) = _kernel_dirs(sealed_cache)
    assert _data_files(d, "rigid_spacecraft") and (d / "MANIFEST.rigid_spacecraft.json").exists()
    for other in ("wheeled_spacecraft", "fault_tolerant_spacecraft", "quadrotor_attitude", "spacecraft_formation",
                  "relative_pose"):
        assert not _data_files(d, other) and not (d / f"MANIFEST.{other}.json").exists()
    state = _sealed_state(sealed_cache)
    assert state[:2] == [None, None] and all("no manifest" in w for w in state[2:])


def test_flipped_byte_in_a_loop_rebuilds_that_loop_only(sealed_cache, tmp_path):
    d = _copy_of(sealed_cache, tmp_path / "home")
    victim = _data_files(d, "rigid_spacecraft")[-1]
    raw = bytearray(victim.read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    victim.write_bytes(bytes(raw))
    core = (d / "MANIFEST.json").read_bytes()
    r = _finish(_start(PEER, _env(tmp_path / "home")), "run on a corrupted loop")
    _assert_peer(r["summary"], "run on a corrupted loop")
    assert "rigid_spacecraft loop" in r["stderr"] and "differs from its manifest" in r["stderr"]
    assert "moved aside" not in r["stderr"] and (d / "MANIFEST.json").read_bytes() == core
    assert _sealed_state(tmp_path / "home")[:2] == [None, None]


def test_leftovers_of_a_killed_loop_build_are_never_loaded(sealed_cache, tmp_path):
    """A loop's files without their manifest (its build was killed after numba wrote them):
    here another function's machine code under the fault-tolerant loop's names, which would
    crash a process that loaded it. The run removes them and builds the loop."""
    d = _copy_of(sealed_cache, tmp_path / "home")
    rigid = _data_files(d, "rigid_spacecraft")[-1]
    index = rigid.with_name(rigid.name.replace(".1.nbc", ".nbi"))
    for f in (rigid, index):
        (f.parent / f.name.replace("rigid_spacecraft", "fault_tolerant_spacecraft")).write_bytes(f.read_bytes())
    assert _data_files(d, "fault_tolerant_spacecraft")  # planted where the fault-tolerant loop's files go
    core = (d / "MANIFEST.json").read_bytes()
    r = _finish(_start("hu2011/normal", _env(tmp_path / "home")), "run over a killed loop build")
    assert r["summary"]["status"] == "done" and r["summary"]["compiled"] is True
    assert "moved aside" not in r["stderr"] and (d / "MANIFEST.json").read_bytes() == core
    state = _sealed_by_part(tmp_path / "home")
    assert [state[k] for k in ("core", "rigid_spacecraft", "fault_tolerant_spacecraft")] == [None] * 3, state


def test_flipped_byte_in_cache_is_rebuilt(sealed_cache, tmp_path):
    d = _copy_of(sealed_cache, tmp_path / "home")
    victim = _data_files(d)[-1]
    raw = bytearray(victim.read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    victim.write_bytes(bytes(raw))
    # beside it, the caches of older sources: one unused for 40 days, one used yesterday
    old, recent = d.parent / ("0" * 20), d.parent / ("1" * 20)
    for p, days in ((old, 40), (recent, 1)):
        p.mkdir()
        (p / "MANIFEST.json").write_text("{}")
        os.utime(p / "MANIFEST.json", (time.time() - days * 86400,) * 2)
    r = _finish(_start(PEER, _env(tmp_path / "home")), "run on a corrupted cache")
    _assert_peer(r["summary"], "run on a corrupted cache")
    assert "differs from its manifest" in r["stderr"] and "moved aside" in r["stderr"]
    assert not old.exists() and recent.exists()  # the rebuild pruned what nobody used for 30 days
    assert _finish(_start(PEER, _env(tmp_path / "home")), "next run")["stderr"].count("moved aside") == 0


def test_mismatched_index_and_data_files_are_rebuilt(sealed_cache, tmp_path):
    """numba issue 10128's state: each index points at another function's machine code. Loaded
    as it is, this kills every process with a signal; the manifest catches it first."""
    d = _copy_of(sealed_cache, tmp_path / "home")
    a, b = _data_files(d)[-2:]
    da, db = a.read_bytes(), b.read_bytes()
    a.write_bytes(db)
    b.write_bytes(da)
    (d / "MANIFEST.json").unlink()  # and no manifest to go by: it must not be trusted either
    r = _finish(_start(PEER, _env(tmp_path / "home")), "run on a swapped cache")
    _assert_peer(r["summary"], "run on a swapped cache")
    assert "build was interrupted" in r["stderr"] and "moved aside" in r["stderr"]


def test_foreign_cache_file_is_rebuilt(sealed_cache, tmp_path):
    """A file the build did not write (another numba, another machine, or a write outside the
    lock), here among the rigid-spacecraft loop's files: the core and the loops compare their
    files with their manifests alike (kernel_cache._compare), and a loop's rebuild is the
    shorter one (the core's own rebuild on a spoilt file: test_flipped_byte_in_cache_is_rebuilt)."""
    d = _copy_of(sealed_cache, tmp_path / "home")
    from sim_core.kernel_cache import _part_of

    # the loop's own index (sim_core/plants/rigid_spacecraft.py's kernels are the core's)
    nbi = next(f for f in d.rglob("*.nbi") if _part_of(f.relative_to(d).as_posix()) == "rigid_spacecraft")
    stray = nbi.parent / nbi.name.replace("rigid_spacecraft.", "rigid_spacecraft.stray_", 1)
    stray.write_bytes(nbi.read_bytes())
    core = (d / "MANIFEST.json").read_bytes()
    r = _finish(_start(PEER, _env(tmp_path / "home")), "run on a foreign cache")
    _assert_peer(r["summary"], "run on a foreign cache")
    assert "rigid_spacecraft loop" in r["stderr"] and "written outside a build" in r["stderr"]
    assert not stray.exists() and "moved aside" not in r["stderr"] and (d / "MANIFEST.json").read_bytes() == core
    assert _sealed_state(tmp_path / "home")[:2] == [None, None]


def test_build_killed_half_way_is_rebuilt(tmp_path):
    home = tmp_path / "home"
    p = _start(PEER, _env(home))
    # kill it once it has started writing the cache
    wait_until(lambda: list((home / "attitude-lab" / "kernels").glob("*/*/*.nbi")), "the build to write the cache",
               poll=0.05, give_up=lambda: p.poll() is not None)
    p.send_signal(signal.SIGKILL)
    p.wait(timeout=30)
    (d,) = _kernel_dirs(home)
    assert not (d / "MANIFEST.json").exists()
    r = _finish(_start(PEER, _env(home)), "run after a killed build")
    _assert_peer(r["summary"], "run after a killed build")


def _file_digests(d: Path) -> dict[str, str]:
    import hashlib

    return {f.relative_to(d).as_posix(): hashlib.sha256(f.read_bytes()).hexdigest() for f in sorted(d.rglob("*"))
            if f.is_file()}


def test_every_bundled_plant_and_law_runs_without_writing_to_a_sealed_cache(tmp_path):
    """No kernel is compiled outside a build: on a copy of the suite's cache (the core and
    every loop sealed, tests/conftest.py), runs of every plant kind, observer, sensor model and
    compiled law, seven processes at once, leave every file of it as it was. (A kernel compiled
    on first use at run time would add its machine code to the cache, unlocked.)"""
    from sim_core import kernel_cache
    from sim_core.kernel_cache import PARTS

    home = tmp_path / "home"
    d = home / "attitude-lab" / "kernels" / kernel_cache.cache_dir().name
    shutil.copytree(kernel_cache.cache_dir(), d)
    before = _file_digests(d)
    assert _sealed_state(home) == [None] * (1 + len(PARTS))  # the core and every loop
    # dong2016/dff's recorded sliding variables call the DFF law's batched ufunc, which is
    # built with the relative-pose loop (kernel_cache.PART_UFUNCS), not with the core
    procs = [_start(s, _env(home)) for s in ("demos/quadrotor_step", "demos/formation_sync", "demos/chaser_approach",
                                             "hu2017/noise", "hu2011/normal", "peers/basilisk_mrp_feedback",
                                             "dong2016/dff")]
    for p in procs:
        r = _finish(p, "a bundled run")
        assert r["summary"]["status"] in ("done", "diverged") and r["summary"]["compiled"] is True, r["summary"]
    after = _file_digests(d)
    assert sorted(set(after) ^ set(before)) == [] and [f for f in before if before[f] != after[f]] == []


#: run in a process of its own on a sealed cache: every bundled scenario briefly (compiled and
#: Python-stepped, two members, recorded, with its metrics), then the building-block kernels
#: no lab path should have compiled on their own, then a notebook's direct kernel calls
_DIRECT_CALLS = """
import numpy as np
from sim_core.catalog import entries
from sim_core.math.compiled import KERNELS
from sim_core.scenario import read_document
from sim_core.simulation import Simulation

runs = 0
for e in entries():
    doc = read_document(e.path)
    doc["integrator"]["duration"] = 12 * doc["integrator"]["step"]
    for compiled in (True, False):
        sim = Simulation.from_document(doc, members=2, compiled=compiled)
        sim.run()
        sim.signals_now()
        runs += sim.k > 0
alone = sorted(k.py_func.__module__ + "." + k.__name__ for k in KERNELS if k.overloads)
from sim_core.math import functions, quaternion
from sim_core.observers.finite_time_disturbance import rho_scalar
functions.sig_pair(0.3, 0.7, 1.5)
functions.clip_scalar(2.0, 1.0)  # also the scalar kernel of a cached element-wise ufunc
rho_scalar(0.1, -0.2, 0.5, 0.7, 1.3, 5.0, 1.0, 2.0)
quaternion.quat_normalize_into(np.array([2.0, 0, 0, 0]), np.empty(4))
print(runs)
print(alone)
"""


def test_kernels_called_from_python_leave_a_sealed_cache_sealed(tmp_path):
    """A notebook may call a building-block kernel straight from Python: that compiles it in
    memory (sim_core/math/compiled.py) and writes nothing, so the cache stays sealed and the
    next process loads it instead of moving it aside and rebuilding it. And no path of the lab
    (every bundled scenario, compiled and Python-stepped, with its recording and metrics)
    compiles a building block on its own, which would cost every process that compilation."""
    from sim_core import kernel_cache
    from sim_core.catalog import entries
    from sim_core.kernel_cache import PARTS

    home = tmp_path / "home"
    d = home / "attitude-lab" / "kernels" / kernel_cache.cache_dir().name
    shutil.copytree(kernel_cache.cache_dir(), d)
    before = _file_digests(d)
    assert _sealed_state(home) == [None] * (1 + len(PARTS))
    out = subprocess.run([sys.executable, "-c", _DIRECT_CALLS], cwd=ROOT, env=_env(home), capture_output=True,
                         text=True, timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    runs = int(out.stdout.strip().splitlines()[-2])
    assert runs == 2 * len(entries()), runs  # every scenario stepped, both ways
    assert _last_list(out.stdout) == [], "building-block kernels compiled on their own by a lab path"
    after = _file_digests(d)
    assert sorted(set(after) ^ set(before)) == [] and [f for f in before if before[f] != after[f]] == []
    assert _sealed_state(home) == [None] * (1 + len(PARTS))


def test_two_loops_built_at_once_leave_the_cache_sealed(sealed_cache, tmp_path):
    """Two processes building two loops at the same moment, each under its own lock, on a core
    that is sealed already: the core still matches its manifest, and each loop its own."""
    home = tmp_path / "home"
    d = _copy_of(sealed_cache, home)
    before = (d / "MANIFEST.json").read_bytes()
    procs = [_start(s, _env(home)) for s in ("hu2011/normal", "demos/formation_sync")]
    for p in procs:
        assert _finish(p, "a run building its loop")["summary"]["compiled"] is True
    state = _sealed_by_part(home)
    sealed = ("core", "rigid_spacecraft", "fault_tolerant_spacecraft", "spacecraft_formation")
    assert [state[k] for k in sealed] == [None] * len(sealed), state
    assert (d / "MANIFEST.json").read_bytes() == before


def test_cache_dir_option(sealed_cache, tmp_path):
    """``--cache-dir`` is where the run looks for its kernels: a sealed cache planted there is
    used as it is (its manifest's last-used stamp, planted at 2000-01-01, is renewed; no file
    is rebuilt), and nothing is written to the user's cache."""
    target = tmp_path / "elsewhere"
    shutil.copytree(sealed_cache / "attitude-lab", target)
    (manifest,) = target.glob("kernels/*/MANIFEST.json")
    planted = 946684800  # 2000-01-01 00:00 UTC
    os.utime(manifest, (planted, planted))
    files = _file_digests(manifest.parent)
    r = subprocess.run([sys.executable, "-m", "attlab.cli", "run", PEER, "--json", "--cache-dir", str(target)],
                       cwd=ROOT, env=_env(tmp_path / "home"), capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    _assert_peer(json.loads(r.stdout), "run with --cache-dir")
    assert manifest.stat().st_mtime != planted  # read and stamped as used by this run
    assert _file_digests(manifest.parent) == files
    assert list(target.glob("kernels/*/MANIFEST.rigid_spacecraft.json")) == [manifest.with_name("MANIFEST.rigid_spacecraft.json")]
    assert not (tmp_path / "home").exists()
