"""Where the compiled kernels are kept on disk, and how concurrent processes share them.

numba keeps machine code on disk (``cache=True``) so that a new process loads it in
milliseconds instead of compiling for about 15 s. Its cache is not safe against concurrent
writers: two processes compiling the same generalized ufunc at once can leave an index file
that points at another function's data file (numba issue 10128), and from then on every
process that loads it dies with SIGSEGV. This module makes the cache safe:

* **Location.** ``$ATTLAB_CACHE_DIR`` (``attlab serve --cache-dir``), else the user's cache
  folder (``$XDG_CACHE_HOME`` or ``~/.cache``; ``~/Library/Caches`` on macOS,
  ``%LOCALAPPDATA%`` on Windows), under ``attitude-lab/kernels/<key>``. Nothing is written
  into the source tree, so a read-only or site-packages install works and ``git clean``
  cannot half-delete a cache. The key digests the ``sim_core`` sources and their folder,
  the Python, numba and LLVM target: numba checks a cached function against its own file
  only, not against the kernels it inlined from other files, so an edit anywhere in
  ``sim_core`` (or another machine's cache copied in) gets a cache of its own.
* **One compiler at a time.** Compilation happens only while holding ``<key>.lock`` (a
  ``filelock`` lock, released by the OS if its holder dies). The first process imports every
  kernel module and calls the compiled loop once, so that every signature the lab uses is on
  disk, then writes ``MANIFEST.json``: the SHA-256 of every cache file and the stamp
  (mtime, size) of every source file numba compares against.
* **Compiled loops are built when first run.** Each closed loop of :mod:`sim_core.loops` is
  a *part* of the cache, compiled the first time a process runs it (:func:`part_ready`), under
  a lock of its own (``<key>.<part>.lock``), and sealed by its own manifest
  (``MANIFEST.<part>.json``): a cold start compiles only the kernels every run needs and the
  loop it runs, and two processes building two different loops use both cores. A part also
  holds the batched ufuncs of its plant family (the plant's, its laws' and observers':
  :data:`PART_UFUNCS`), compiled the first time either runs
  (:class:`sim_core.math.compiled.PartGufunc`). The core's
  manifest leaves the parts' files out; a part's leftovers from a killed build are never
  loaded (numba reads a loop's files only after :func:`part_ready` sealed them) and are
  removed before its next build.
* **A cache is used only if it matches its manifest.** A process that finds the manifest
  missing (a build killed half-way), a file changed or added (a corrupt or foreign cache, or
  one written outside the lock) or a source stamp changed (numba would recompile) takes the
  lock, moves the folder aside, rebuilds it and logs why. Reading a verified cache needs no
  lock, so warm starts stay concurrent.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import os
import platform
import shutil
import sys
import time
from pathlib import Path
from typing import Callable, Iterable, Iterator

log = logging.getLogger("attlab.kernels")

ENV_VAR = "ATTLAB_CACHE_DIR"
MANIFEST = "MANIFEST.json"
_SOURCE_ROOT = Path(__file__).resolve().parent
#: seconds a process waits for another one's compilation before giving up
LOCK_TIMEOUT = 900.0

_state: dict[str, object] = {"dir": None}


def user_cache_root() -> Path:
    """The folder kernel caches go under: ``$ATTLAB_CACHE_DIR`` or the platform's user cache."""
    env = os.environ.get(ENV_VAR)
    if env:
        return Path(env).expanduser()
    if sys.platform == "darwin":
        base = Path.home() / "Library" / "Caches"
    elif os.name == "nt":
        base = Path(os.environ.get("LOCALAPPDATA") or Path.home() / "AppData" / "Local")
    else:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "attitude-lab"


def _sources() -> list[Path]:
    return sorted(_SOURCE_ROOT.rglob("*.py"))


def _target() -> str:
    """What numba's cached code depends on besides the sources."""
    import llvmlite.binding as ll

    import numba

    return "|".join([sys.implementation.cache_tag, sys.version, platform.machine(), numba.__version__,
                     ll.get_host_cpu_name(), ll.get_host_cpu_features().flatten()])


def cache_key() -> str:
    digest = hashlib.sha256(str(_SOURCE_ROOT).encode())
    for f in _sources():
        digest.update(f.relative_to(_SOURCE_ROOT).as_posix().encode())
        digest.update(f.read_bytes())
    digest.update(_target().encode())
    return digest.hexdigest()[:20]


def cache_dir() -> Path:
    """This checkout's kernel cache folder (created if missing)."""
    if _state["dir"] is None:
        root = user_cache_root()
        try:
            (root / "kernels").mkdir(parents=True, exist_ok=True)
        except OSError as e:
            if os.environ.get(ENV_VAR):
                raise OSError(f"{ENV_VAR}={root}: cannot create the kernel cache there: {e.strerror or e}") from e
            import tempfile

            fallback = Path(tempfile.gettempdir()) / f"attitude-lab-{os.getuid() if hasattr(os, 'getuid') else 'user'}"
            log.warning("kernel cache: %s is not writable (%s); using %s", root, e.strerror or e, fallback)
            root = fallback
            (root / "kernels").mkdir(parents=True, exist_ok=True)
        _state["dir"] = root / "kernels" / cache_key()
    return _state["dir"]  # type: ignore[return-value]


def _configure_numba(d: Path) -> None:
    # numba reads NUMBA_CACHE_DIR when it is first imported; a session that imported numba
    # before us (a notebook) is pointed there through its config instead.
    os.environ["NUMBA_CACHE_DIR"] = str(d)
    if "numba" in sys.modules:
        sys.modules["numba"].config.CACHE_DIR = str(d)


def _file_hashes(d: Path) -> dict[str, str]:
    out = {}
    for f in sorted(d.rglob("*")):
        if f.is_file() and not f.name.startswith("MANIFEST."):  # the manifests (core, parts, temporary)
            out[f.relative_to(d).as_posix()] = hashlib.sha256(f.read_bytes()).hexdigest()
    return out


def _source_stamps() -> dict[str, list]:
    return {f.relative_to(_SOURCE_ROOT).as_posix(): [f.stat().st_mtime_ns, f.stat().st_size] for f in _sources()}


#: the lazily built parts (:mod:`sim_core.loops` modules; :mod:`sim_core.compiled_loop` names them)
PARTS: tuple[str, ...] = ("rigid_spacecraft", "wheeled_spacecraft", "fault_tolerant_spacecraft", "quadrotor_attitude",
                          "spacecraft_formation", "relative_pose")


#: the batched (Python-path) ufuncs compiled with a part instead of the core, by module and
#: name: each serves one plant family only (its plant, laws, observers and filters), whose loop
#: the part is, and compiling them with the core cost every first start about 20 s (the
#: relative-pose, formation and fault-tolerant families' laws), then 14 s more (the
#: quadrotor's plant, torque mapping, filter, observer and laws)
#: (:func:`sim_core.math.compiled.part_gufunc`)
PART_UFUNCS: dict[tuple[str, str], str] = {
    **{("adt_standin", "_adt"): "relative_pose", ("dual_quaternion_fault_tolerant", "_dff"): "relative_pose",
       ("pose_pd", "_pose_pd"): "relative_pose", ("relative_pose", "_relative_pose_derivative"): "relative_pose",
       ("relative_pose", "_natural_wrench"): "relative_pose", ("relative_pose", "_hill_leader"): "relative_pose"},
    **{("distributed_sync", "_distributed_sync"): "spacecraft_formation",
       ("consensus_pd", "_consensus_pd"): "spacecraft_formation",
       ("tayebi_standin", "_abdessameud_tayebi"): "spacecraft_formation"},
    **{(m, f): "quadrotor_attitude" for m, fs in (
        ("constrained_backstepping", ("_constrained_backstepping",)),
        ("quadrotor_pd", ("quadrotor_pd",)), ("quadrotor_backstepping", ("quadrotor_backstepping_accel",)),
        ("_euler_torque", ("_euler_torque",)), ("fast_finite_time_filter", ("_filter_rate", "_chi3")),
        ("finite_time_disturbance", ("_rho", "_filtered_rates", "_filtered_estimate")),
        ("quadrotor_attitude", ("_euler_rate_matrix", "_euler_rate_matrix_inverse", "_euler_rate_matrix_dot",
                                "mat3vec", "_gyroscopic", "_quadrotor_derivative"))) for f in fs},
    **{("adaptive_integral_sliding_mode", "_aismc_command"): "fault_tolerant_spacecraft",
       ("adaptive_integral_sliding_mode", "_aismc_rates"): "fault_tolerant_spacecraft",
       ("quaternion_pid", "_quaternion_pid"): "fault_tolerant_spacecraft",
       ("bounded_attitude", "_bounded_attitude"): "fault_tolerant_spacecraft"},
}


def _part_of(name: str) -> str | None:
    """The part a cache file belongs to, None for the core's: numba keeps a source folder's
    files in ``<folder>_<digest>/`` and names them ``<module>.<function>-<line>...``
    (``guf-<module>...`` for generalized ufuncs); the loops are modules of ``sim_core/loops``,
    and :data:`PART_UFUNCS` the ufuncs built with them."""
    folder, _, base = name.rpartition("/")
    base = base[4:] if base.startswith("guf-") else base  # a ufunc's loop; its kernel has no prefix
    stem, _, rest = base.partition(".")
    if not folder.rsplit("/", 1)[-1].startswith("loops_"):
        return PART_UFUNCS.get((stem, rest.split("-", 1)[0]))
    return stem if stem in PARTS else None


def _part_manifest(d: Path, part: str) -> Path:
    return d / f"MANIFEST.{part}.json"


def _read_manifest(path: Path) -> tuple[dict | None, str | None]:
    try:
        return json.loads(path.read_text()), None
    except FileNotFoundError:
        return None, "no manifest (never built, or a build was interrupted)"
    except (OSError, ValueError) as e:
        return None, f"unreadable manifest ({e})"


def _compare(manifest: dict, have: dict[str, str]) -> str | None:
    if manifest.get("sources") != _source_stamps():
        return "source files changed since the cache was built"
    want = manifest.get("files", {})
    for name, sha in want.items():
        if name not in have:
            return f"missing cache file {name}"
        if have[name] != sha:
            return f"cache file {name} differs from its manifest"
    extra = sorted(set(have) - set(want))
    if extra:
        return f"cache file {extra[0]} was written outside a build"
    return None


def problem(d: Path | None = None) -> str | None:
    """Why the core of the cache in ``d`` must not be loaded (None: it matches its manifest)."""
    d = d or cache_dir()
    manifest, why = _read_manifest(d / MANIFEST)
    if manifest is None:
        return why
    return _compare(manifest, {k: v for k, v in _file_hashes(d).items() if _part_of(k) is None})


def part_problem(part: str, d: Path | None = None) -> str | None:
    """Why the compiled loop ``part`` in ``d`` must not be loaded (None: sealed and intact)."""
    d = d or cache_dir()
    manifest, why = _read_manifest(_part_manifest(d, part))
    if manifest is None:
        return why
    return _compare(manifest, {k: v for k, v in _file_hashes(d).items() if _part_of(k) == part})


def _move_aside(d: Path, reason: str) -> None:
    if not d.exists():
        return
    if not any(d.iterdir()):
        return
    aside = d.with_name(f"{d.name}.aside-{int(time.time())}-{os.getpid()}")
    os.replace(d, aside)
    log.warning("kernel cache %s: %s; moved aside to %s and rebuilding", d, reason, aside.name)


def _write_manifest(d: Path, part: str | None = None) -> None:
    """Seal the core (``part`` None) or one part: the SHA-256 of each of its files."""
    target = d / MANIFEST if part is None else _part_manifest(d, part)
    files = {k: v for k, v in _file_hashes(d).items() if _part_of(k) == part}
    tmp = target.with_name(f"{target.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps({"files": files, "sources": _source_stamps(),
                               "built": time.strftime("%Y-%m-%dT%H:%M:%S")}))
    os.replace(tmp, target)


#: a cache of other sources (an older checkout) unused this long is removed at the next build
UNUSED_DAYS = 30


def _prune(d: Path) -> None:
    """Keep the newest moved-aside folder (to look at), drop older ones, and drop the caches of
    other sources that no process has used for :data:`UNUSED_DAYS` (their manifest's mtime is
    touched at every start that loads them)."""
    asides = sorted(d.parent.glob(f"{d.name}.aside-*"), key=lambda p: p.stat().st_mtime)
    for p in asides[:-1]:
        shutil.rmtree(p, ignore_errors=True)
    cutoff = time.time() - UNUSED_DAYS * 86400
    for other in d.parent.iterdir():
        m = other / MANIFEST
        try:
            if other != d and other.is_dir() and ".aside-" not in other.name and m.stat().st_mtime < cutoff:
                shutil.rmtree(other, ignore_errors=True)
        except OSError:
            continue


def _warm() -> None:
    """Compile the core's kernels that compile on first call, so they are on disk before the
    manifest (the loops are parts, built by :func:`part_ready`)."""
    from sim_core import streaming_metrics

    streaming_metrics.warm()


def _lock(path: str):
    from filelock import FileLock, Timeout

    lock = FileLock(path)
    try:
        lock.acquire(timeout=LOCK_TIMEOUT)
    except Timeout as e:
        raise RuntimeError(f"kernel cache: another process has been compiling for over "
                           f"{LOCK_TIMEOUT:.0f} s (lock {lock.lock_file})") from e
    return lock


def part_loaded(part: str) -> bool:
    """Whether this process has made the loop ``part`` loadable already (:func:`part_ready`)."""
    return part in _state.get("parts", ())  # type: ignore[operator]


def part_ready(part: str, warm: Callable[[], None], dispatchers: Iterable = ()) -> None:
    """Make the compiled loop ``part`` loadable in this process: sealed already, or built now
    under its lock by calling ``warm`` (which compiles it once), then sealed. Should the core
    no longer match its manifest (the sources were edited under a running process), the loop
    compiles in memory only (``dispatchers``' disk cache off) and nothing is written."""
    done = _state.setdefault("parts", set())
    if part in done:  # type: ignore[operator]
        return
    d = cache_dir()
    if part_problem(part, d) is None:
        done.add(part)  # type: ignore[attr-defined]
        return
    lock = _lock(str(d) + f".{part}.lock")
    try:
        why = part_problem(part, d)
        if why is None:  # another process built it while this one waited
            done.add(part)  # type: ignore[attr-defined]
            return
        core = problem(d)
        if core is not None:
            from numba.core.caching import NullCache

            log.warning("kernel cache %s: %s; the %s loop compiles in memory for this process", d, core, part)
            for f in dispatchers:
                f._cache = NullCache()
            warm()
            done.add(part)  # type: ignore[attr-defined]
            return
        if not why.startswith("no manifest"):  # a sealed loop spoilt since: said, then rebuilt
            log.warning("kernel cache %s: %s loop: %s; rebuilding it", d, part, why)
        for f in d.rglob("*"):  # a killed build's leftovers, or the spoilt files
            if f.is_file() and _part_of(f.relative_to(d).as_posix()) == part:
                f.unlink()
        if sys.stderr.isatty():
            print(f"compiling the {part} loop (first run of it on this machine)...", file=sys.stderr, flush=True)
        t0 = time.perf_counter()
        warm()
        _write_manifest(d, part)
        log.info("kernel cache %s: %s loop built in %.1f s (%s)", d, part, time.perf_counter() - t0, why)
        done.add(part)  # type: ignore[attr-defined]
    finally:
        lock.release()


@contextlib.contextmanager
def kernels_ready() -> Iterator[None]:
    """Wrap the import of every kernel module: a verified cache is loaded as it is; otherwise
    the block runs under the lock, on a fresh folder, and the cache is warmed and sealed."""
    d = cache_dir()
    _configure_numba(d)
    if problem(d) is None:
        with contextlib.suppress(OSError):
            os.utime(d / MANIFEST)  # last used (see _prune)
        yield
        return
    lock = _lock(str(d) + ".lock")
    try:
        why = problem(d)
        if why is None:  # another process built it while this one waited
            yield
            return
        _move_aside(d, why)  # (nothing to move on a first build)
        d.mkdir(parents=True, exist_ok=True)
        if sys.stderr.isatty():
            print("compiling the lab's kernels (first start on this machine, about 15 s)...", file=sys.stderr, flush=True)
        t0 = time.perf_counter()
        yield
        _warm()
        _write_manifest(d)
        _prune(d)
        log.info("kernel cache %s built in %.1f s", d, time.perf_counter() - t0)
    finally:
        lock.release()


def build_parts_in_background(first: tuple[str, ...] = ("wheeled_spacecraft",)) -> "subprocess.Popen | None":
    """On a machine where some compiled loop is not built yet, start a low-priority process
    that builds each of them (under their locks; ``first``, the lab's default scenario's loop,
    first), so that the lab's first live sessions find their loop ready or being built; None
    when every loop is built already. ``attlab serve`` calls it once its own kernels are loaded."""
    import subprocess

    d = cache_dir()
    if all(part_problem(p, d) is None for p in PARTS):
        return None
    env = dict(os.environ, **{ENV_VAR: str(d.parent.parent)})
    code = ("import os; os.nice(10); from sim_core import compiled_loop; "
            f"compiled_loop.warm(first={tuple(first)!r})")
    return subprocess.Popen([sys.executable, "-c", code], env=env, stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def ensure() -> Path:
    """Load (or build, under the lock) the core's kernels in this process and return the cache
    folder. The server and ``attlab verify`` call it before they start worker processes, so
    workers only ever read a sealed core (a loop is built by the first process that runs it,
    under its own lock: :func:`part_ready`)."""
    import sim_core  # noqa: F401  (its import runs kernels_ready)

    return cache_dir()

