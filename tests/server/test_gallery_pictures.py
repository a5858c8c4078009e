"""The gallery's picture cache: drawn once however many threads or server processes ask at
once, written whole (a temporary file, then ``os.replace``), and a temporary file left by a
process killed half-way is never served."""

import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import httpx

from attlab import catalog
from sim_core.scenario import read_document
from tests.helpers import LabServer
from web import gallery_pictures as gp

SCENARIO = "peers/basilisk_mrp_feedback"  # the cheapest picture
SLOW = "dong2016/dff"  # the dearest (seconds): a server can be killed while it draws


def _key(sid: str) -> str:
    return gp.picture_key(read_document(catalog.resolve(sid)))


def test_threads_draw_a_picture_once(tmp_path, monkeypatch):
    drawn = []
    real = gp.draw

    def counting(doc, plant_kind=""):
        drawn.append(1)
        time.sleep(0.3)  # widen the window in which the others ask
        return real(doc, plant_kind)

    monkeypatch.setattr(gp, "draw", counting)
    path = catalog.resolve(SCENARIO)
    out = []
    threads = [threading.Thread(target=lambda: out.append(gp.picture(path, tmp_path))) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(drawn) == 1
    assert sorted(cached for _, cached in out) == [False, True, True, True]
    assert len({data for data, _ in out}) == 1 and out[0][0].startswith(b"<svg")
    folder = gp.cache_dir(tmp_path)
    assert [p.name for p in folder.glob("*.svg")] == [f"{_key(SCENARIO)}.svg"]
    assert not list(folder.glob(".*.tmp"))


def test_processes_draw_a_picture_once(tmp_path):
    log = tmp_path / "draws.log"
    code = f"""
import time
from pathlib import Path
from attlab import catalog
from web import gallery_pictures as gp
real = gp.draw
def counting(doc, plant_kind=""):
    with open({str(log)!r}, "a") as f:
        f.write("draw\\n")
    time.sleep(0.5)
    return real(doc, plant_kind)
gp.draw = counting
path = catalog.resolve({SCENARIO!r})
import os, sys
open(os.path.join({str(tmp_path)!r}, f"ready.{{os.getpid()}}"), "w").close()
while len(list(Path({str(tmp_path)!r}).glob("ready.*"))) < 2:  # both imported: go
    time.sleep(0.002)
data, cached = gp.picture(path, Path({str(tmp_path)!r}))
print("hit" if cached else "miss", len(data))
"""
    procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=60)[0].split() for p in procs]
    assert all(p.returncode == 0 for p in procs)
    assert sorted(o[0] for o in outs) == ["hit", "miss"] and outs[0][1] == outs[1][1]
    assert log.read_text().count("draw") == 1


def test_half_written_files_are_ignored(tmp_path):
    key = _key(SCENARIO)
    folder = gp.cache_dir(tmp_path)
    folder.mkdir(parents=True)
    young = folder / f".{key}.99999.1.tmp"  # a process killed while it wrote
    young.write_bytes(b'<svg xmlns="http://www.w3.org/2000/svg"><polyline points="0,0 1,')
    old = folder / f".{key}.99998.1.tmp"
    old.write_bytes(b"<svg")
    os.utime(old, (time.time() - 3600, time.time() - 3600))
    (folder / f"{key}.svg").write_bytes(b"<svg xmlns=")  # not a whole picture: drawn anew
    data, cached = gp.picture(catalog.resolve(SCENARIO), tmp_path)
    assert not cached and data.startswith(b"<svg") and data.rstrip().endswith(b"</svg>")
    assert (folder / f"{key}.svg").read_bytes() == data
    assert not old.exists()  # a stale leftover is removed; a young one may still be written
    assert gp.picture(catalog.resolve(SCENARIO), tmp_path) == (data, True)


def test_a_server_killed_while_drawing_leaves_no_picture_behind(tmp_path):
    data = tmp_path / "data"
    s = LabServer(data).start()
    try:
        with httpx.Client(timeout=60) as c:
            def ask():
                try:
                    c.get(f"{s.url}/gallery/pictures/{SLOW}.svg")
                except httpx.HTTPError:
                    pass
            t = threading.Thread(target=ask)
            t.start()
            time.sleep(1.0)  # drawing (the picture takes seconds)
            s.kill()
            t.join(timeout=30)
    finally:
        s.stop()
    final = gp.cache_dir(data) / f"{_key(SLOW)}.svg"
    assert not final.exists() or final.read_bytes().rstrip().endswith(b"</svg>")
    s2 = LabServer(data).start()
    try:
        with httpx.Client(timeout=60) as c:
            urls = [f"{s2.url}/gallery/pictures/{SCENARIO}.svg"] * 2
            out = []
            threads = [threading.Thread(target=lambda u=u: out.append(c.get(u))) for u in urls]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            assert [r.status_code for r in out] == [200, 200]
            assert all(r.headers["content-type"] == "image/svg+xml" for r in out)
            assert sorted(r.headers["x-picture-cache"] for r in out) == ["hit", "miss"]
            r = c.get(f"{s2.url}/gallery/pictures/{SLOW}.svg")
            assert r.status_code == 200 and r.content.rstrip().endswith(b"</svg>")
    finally:
        s2.stop()
