"""The gallery at ``/``: a card per bundled scenario, grouped by paper or by plant kind, each
with its picture (``/gallery/pictures/{id}.svg``, :mod:`web.gallery_pictures`), the display
names of its laws, observer and faults (:mod:`web.display`), and for paper cases its claims
counted by kind with a link to the paper's reproduction report."""

from __future__ import annotations

import asyncio
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from fastapi import APIRouter, HTTPException, Request
from fastapi.responses import HTMLResponse, Response

from attlab import catalog
from attlab.claims import PAPERS
from sim_core.scenario import CLAIM_KINDS, ScenarioError, read_document, validate
from web import gallery_pictures
from web.display import labels
from web.pages import render

router = APIRouter(include_in_schema=False)

PLANTS = {  # plant kind: its section title
    "rigid_spacecraft": "Rigid spacecraft",
    "quadrotor_attitude": "Quadrotor attitude",
    "formation": "Spacecraft formation",
    "relative_pose": "Chaser and target (relative pose)",
}
OTHER_GROUPS = {"demos": "Demos", "peers": "Cross-checks with other tools"}

#: pictures are drawn one at a time per process, off the request threads
_drawer = ThreadPoolExecutor(max_workers=1, thread_name_prefix="gallery-picture")
_pending: dict[str, "asyncio.Future"] = {}
_pending_lock = threading.Lock()


def _card(sid: str, path: Path) -> dict:
    folder = sid.split("/")[0] if "/" in sid else ""
    card = {"id": sid, "path": path, "name": sid, "description": "", "paper": folder, "plant": "",
            "picture": f"/gallery/pictures/{sid}.svg", "key": "", "claims": {}, "laws": [], "observer": None,
            "faults": [], "report": None}
    try:
        doc = read_document(path)
        card.update(name=str(doc.get("name", sid)), description=" ".join(str(doc.get("description", "")).split()),
                    key=gallery_pictures.picture_key(doc), plant=str((doc.get("plant") or {}).get("kind", "")))
        sc = validate(doc, str(path))
    except ScenarioError as e:
        card["description"] = card["description"] or f"(unreadable: {e})"
        return card
    names = labels(sc)
    laws = [names.get(p) for p in ["controller", *(f"controller_options.{n}" for n in sc.controller_options)]]
    card["laws"] = [lab for lab in laws if lab is not None]
    card["observer"] = names.get("observer")
    card["faults"] = [names[f"faults.{f.name}"] for f in sc.faults if f"faults.{f.name}" in names]
    if sc.claims:
        counts = dict.fromkeys(CLAIM_KINDS, 0)
        for c in sc.claims:
            counts[c.kind] += 1
        card["claims"] = counts
        card["report"] = f"/reports/{folder}/index.html"
    return card


_memo: dict = {"signature": None, "cards": {}}
_memo_lock = threading.Lock()


def cards() -> dict[str, dict]:
    """The cards by scenario id, read once per change of the scenario files (each file is
    read once: the gallery page is not held up by reading every file several times)."""
    root = catalog.scenarios_root()
    files = sorted(root.rglob("*.yaml"))
    signature = tuple((str(p), *_stat(p)) for p in files)
    with _memo_lock:
        if _memo["signature"] != signature:
            found = {}
            for p in files:
                if p.name.startswith("_"):  # shared blocks for `extends:`, not scenarios
                    continue
                sid = p.relative_to(root).with_suffix("").as_posix()
                found[sid] = _card(sid, p)
            _memo.update(signature=signature, cards=found)
        return _memo["cards"]


def _stat(p: Path) -> tuple[int, int]:
    try:
        st = p.stat()
    except OSError:
        return (0, 0)
    return (st.st_mtime_ns, st.st_size)


def _paper_groups(all_cards: list[dict]) -> list[dict]:
    order = [*PAPERS, *sorted({c["paper"] for c in all_cards} - set(PAPERS))]
    groups = []
    for folder in order:
        items = [c for c in all_cards if c["paper"] == folder]
        if not items:
            continue
        counts = dict.fromkeys(CLAIM_KINDS, 0)
        for c in items:  # as attlab.claims.claim_counts: every claim of the folder's scenarios, by kind
            for k, n in c["claims"].items():
                counts[k] += n
        paper = bool(folder) and sum(counts.values()) > 0
        groups.append({"key": folder or "(top)", "title": PAPERS.get(folder) or OTHER_GROUPS.get(folder, folder or "Scenarios"),
                       "claims": {k: n for k, n in counts.items() if n}, "total": sum(counts.values()),
                       "report": f"/reports/{folder}/index.html" if paper else None, "cards": items})
    return groups


@router.get("/", response_class=HTMLResponse)
def gallery() -> HTMLResponse:
    all_cards = list(cards().values())
    plants = [{"key": k, "title": PLANTS.get(k, k)} for k in [*PLANTS, *sorted({c["plant"] for c in all_cards} - set(PLANTS))]
              if any(c["plant"] == k for c in all_cards)]
    return render("gallery.html", groups=_paper_groups(all_cards), plants=plants, kinds=CLAIM_KINDS,
                  default=catalog.DEFAULT_SCENARIO)


@router.get("/gallery/pictures/{sid:path}")
async def gallery_picture(sid: str, request: Request) -> Response:
    """The scenario's picture, drawn on the first request and then read from the cache
    (``X-Picture-Cache: miss`` or ``hit``)."""
    card = (await asyncio.to_thread(cards)).get(sid[: -len(".svg")]) if sid.endswith(".svg") else None
    if card is None or not card["key"]:
        raise HTTPException(404, "no such picture")
    data_dir = Path(request.app.state.config.data_dir)
    data = await asyncio.to_thread(gallery_pictures.cached_by_key, card["key"], data_dir)
    drew = False
    if data is None:
        loop = asyncio.get_running_loop()
        with _pending_lock:  # one drawing per picture in this process; the others wait for it
            fut = _pending.get(card["id"])
            if fut is None or fut.done():
                fut = _pending[card["id"]] = loop.run_in_executor(_drawer, gallery_pictures.picture, card["path"], data_dir)
                mine = True
            else:
                mine = False
        data, was_cached = await asyncio.shield(fut)
        drew = mine and not was_cached
    return Response(data, media_type="image/svg+xml",
                    headers={"X-Picture-Cache": "miss" if drew else "hit", "Cache-Control": "max-age=3600"})
