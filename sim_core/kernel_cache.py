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
from typing import Iterator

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
        if f.is_file() and f.name != MANIFEST:
            out[f.relative_to(d).as_posix()] = hashlib.sha256(f.read_bytes()).hexdigest()
    return out


def _source_stamps() -> dict[str, list]:
    return {f.relative_to(_SOURCE_ROOT).as_posix(): [f.stat().st_mtime_ns, f.stat().st_size] for f in _sources()}


def problem(d: Path | None = None) -> str | None:
    """Why the cache in ``d`` must not be loaded (None: it matches its manifest)."""
    d = d or cache_dir()
    try:
        manifest = json.loads((d / MANIFEST).read_text())
    except FileNotFoundError:
        return "no manifest (never built, or a build was interrupted)"
    except (OSError, ValueError) as e:
        return f"unreadable manifest ({e})"
    if manifest.get("sources") != _source_stamps():
        return "source files changed since the cache was built"
    have = _file_hashes(d)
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


def _move_aside(d: Path, reason: str) -> None:
    if not d.exists():
        return
    if not any(d.iterdir()):
        return
    aside = d.with_name(f"{d.name}.aside-{int(time.time())}-{os.getpid()}")
    os.replace(d, aside)
    log.warning("kernel cache %s: %s; moved aside to %s and rebuilding", d, reason, aside.name)


def _write_manifest(d: Path) -> None:
    tmp = d / f"{MANIFEST}.{os.getpid()}.tmp"
    tmp.write_text(json.dumps({"files": _file_hashes(d), "sources": _source_stamps(),
                               "built": time.strftime("%Y-%m-%dT%H:%M:%S")}))
    os.replace(tmp, d / MANIFEST)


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
    """Compile what is compiled lazily (on first call), so it is on disk before the manifest."""
    from sim_core import compiled_loop

    compiled_loop.warm()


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
    from filelock import FileLock, Timeout

    lock = FileLock(str(d) + ".lock")
    try:
        lock.acquire(timeout=LOCK_TIMEOUT)
    except Timeout as e:
        raise RuntimeError(f"kernel cache {d}: another process has been compiling for over "
                           f"{LOCK_TIMEOUT:.0f} s (lock {lock.lock_file})") from e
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


def ensure() -> Path:
    """Load (or build, under the lock) every kernel in this process and return the cache
    folder. The server and ``attlab verify`` call it before they start worker processes, so
    workers only ever read a sealed cache."""
    import sim_core  # noqa: F401  (its import runs kernels_ready)

    return cache_dir()

