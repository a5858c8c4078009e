"""The gallery in a real browser: cards grouped by paper and by plant kind, each with its
picture (drawn once, then served from the cache), the claims counts of the paper cases (the
same as ``attlab claims``) and a filter that hides the cards that do not match."""

import re

from attlab import catalog
from attlab.claims import claim_counts
from sim_core.scenario import read_document, validate
from web.gallery_pictures import cache_dir

PLANT_KINDS = {"rigid_spacecraft", "quadrotor_attitude", "formation", "relative_pose"}


def _cards(page):
    return page.locator(".card.scenario").evaluate_all(
        "els => els.map(e => ({id: e.dataset.id, paper: e.dataset.paper, plant: e.dataset.plant, hidden: e.hidden,"
        " section: e.closest('section').dataset.key, by: e.closest('section').dataset.by}))")


def test_cards_are_grouped_by_paper_and_by_plant_kind(page, lab):
    page.goto(lab.url + "/")
    cards = _cards(page)
    assert sorted(c["id"] for c in cards) == sorted(e.id for e in catalog.entries())
    assert all(c["by"] == "paper" and c["section"] == c["id"].split("/")[0] for c in cards)
    assert page.locator("section.group[data-by=paper][data-key=hu2017] h2").inner_text().startswith("Hu & Niu 2017")
    page.click("#by-plant")
    cards = _cards(page)
    assert all(c["by"] == "plant" and c["section"] == c["plant"] for c in cards)
    assert {c["plant"] for c in cards} == PLANT_KINDS
    assert page.locator("section.group[data-by=paper]:visible").count() == 0
    assert page.locator("section.group[data-by=plant][data-key=quadrotor_attitude] h2").inner_text() == "Quadrotor attitude"
    page.click("#by-paper")
    assert all(c["by"] == "paper" for c in _cards(page))
    # the display names are on the cards
    card = page.locator(".card.scenario[data-id='hu2017/case_c']")
    assert "Proposed: finite-time output-feedback law (65)" in card.inner_text()
    assert "Proposed: finite-time velocity observer (19)-(20)" in card.inner_text()


def test_every_picture_loads_and_the_second_load_is_cached(page, lab):
    seen = {}
    page.on("response", lambda r: seen.setdefault(r.url.split("?")[0], r) if "/gallery/pictures/" in r.url else None)
    page.goto(lab.url + "/")
    page.evaluate("document.querySelectorAll('img.picture').forEach(i => { i.loading = 'eager'; })")
    page.wait_for_function("[...document.querySelectorAll('img.picture')].every(i => i.complete && i.naturalWidth > 0)")
    srcs = page.locator("img.picture").evaluate_all("els => els.map(e => e.getAttribute('src'))")
    assert len(srcs) == len(catalog.entries())
    for src in srcs:
        r = seen[lab.url + src.split("?")[0]]
        assert r.status == 200 and r.headers["content-type"] == "image/svg+xml"
        assert r.body().startswith(b"<svg") and b"<polyline" in r.body()
    # the second load comes from the cache: a header says so and the file is not written again
    src = srcs[0]
    key = re.search(r"v=([0-9a-f]+)", src).group(1)
    cached = cache_dir(lab.data) / f"{key}.svg"
    before = cached.stat().st_mtime_ns
    again = page.request.get(lab.url + src)
    assert again.status == 200 and again.headers["x-picture-cache"] == "hit"
    assert again.body() == seen[lab.url + src.split("?")[0]].body()
    assert cached.stat().st_mtime_ns == before


def test_claims_counts_are_those_of_attlab_claims(page, lab):
    page.goto(lab.url + "/")
    counts = page.locator("section.group[data-by=paper]").evaluate_all(
        "els => Object.fromEntries(els.map(s => [s.dataset.key, Object.fromEntries([...s.querySelectorAll("
        "'.group-claims .claim-kind')].map(k => [k.dataset.kind, parseInt(k.textContent)]))]))")
    for paper in catalog.papers():
        expected = {k: n for k, n in claim_counts(paper).items() if n}
        assert counts[paper] == expected, paper
        link = page.locator(f"section.group[data-key={paper}] .group-claims a.report")
        assert link.get_attribute("href") == f"/reports/{paper}/index.html"
    for e in catalog.entries():  # each paper case's own claims
        claims = validate(read_document(e.path)).claims
        shown = page.locator(f".card.scenario[data-id='{e.id}'] .claims .claim-kind").evaluate_all(
            "els => Object.fromEntries(els.map(k => [k.dataset.kind, parseInt(k.textContent)]))")
        expected = {}
        for c in claims:
            expected[c.kind] = expected.get(c.kind, 0) + 1
        assert shown == expected, e.id


def test_typing_in_the_filter_hides_cards_that_do_not_match(page, lab):
    page.goto(lab.url + "/")
    total = len(catalog.entries())
    page.fill("#filter", "quadrotor")
    cards = _cards(page)
    shown = [c for c in cards if not c["hidden"]]
    assert shown and len(shown) < total and all(c["plant"] == "quadrotor_attitude" for c in shown)
    assert page.locator(".card.scenario:visible").count() == len(shown)
    page.fill("#filter", "")
    page.type("#filter", "pd-like baseline", delay=10)  # a display name, typed key by key
    shown = [c for c in _cards(page) if not c["hidden"]]
    assert shown and all(c["paper"] == "hu2017" for c in shown)
    assert page.locator("section.group[data-key=hu2011]:visible").count() == 0
    page.fill("#filter", "no such scenario at all")
    assert page.locator(".card.scenario:visible").count() == 0 and page.locator("#no-match").is_visible()
    page.fill("#filter", "")
    assert page.locator(".card.scenario:visible").count() == total
    assert page.locator("#filter-count").inner_text() == f"{total} scenarios"
