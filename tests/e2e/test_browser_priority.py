"""The browser the tests drive runs below the rest of the suite (conftest.low_priority_chromium):
every thread of every Chromium process this worker started is at nice 10 or lower priority,
including the GPU process's, which Chromium raises to nice -8 when it is allowed to."""

import os
import re
from pathlib import Path

DRAW = """<canvas id="c" width="64" height="64"></canvas><script>
const gl = document.getElementById("c").getContext("webgl");
gl.clearColor(1, 0, 0, 1); gl.clear(gl.COLOR_BUFFER_BIT);
</script>"""


def _stat(path: Path) -> list[str]:
    """The fields of a /proc stat file after the command name (state, ppid, ...)."""
    return path.read_text().rsplit(")", 1)[1].split()


def _descends_from(pid: int, ancestor: int) -> bool:
    while pid > 1:
        if pid == ancestor:
            return True
        try:
            pid = int(_stat(Path(f"/proc/{pid}/stat"))[1])
        except OSError:
            return False
    return False


def _chromium_threads() -> dict[str, int]:
    """``{"pid/tid (process type)": nice}`` of the Chromium processes under this process.
    Chromium rewrites its child processes' command lines into one string, so the type is
    read with a pattern, not from the arguments."""
    me, out = os.getpid(), {}
    for p in Path("/proc").iterdir():
        if not p.name.isdigit():
            continue
        try:
            cmd = (p / "cmdline").read_bytes()
            if b"chromium" not in cmd.split(b"\0")[0] or not _descends_from(int(p.name), me):
                continue
            kind = re.search(rb"--type=([\w-]+)", cmd)
            kind = kind.group(1).decode() if kind else "browser"
            for t in (p / "task").iterdir():
                out[f"{p.name}/{t.name} ({kind})"] = int(_stat(t / "stat")[16])
        except (OSError, ValueError, IndexError):
            continue
    return out


def test_chromium_draws_at_low_priority(page):
    page.set_content(DRAW)
    assert page.evaluate("() => !!document.getElementById('c').getContext('webgl')")
    page.wait_for_timeout(500)  # the GPU process has drawn (and set its threads' priorities)
    threads = _chromium_threads()
    assert any("(gpu-process)" in k for k in threads), sorted(threads)
    assert all(n >= 10 for n in threads.values()), {k: n for k, n in threads.items() if n < 10}
