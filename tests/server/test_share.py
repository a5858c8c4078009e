"""Share links: content-addressed, canonical, never overwritten."""

import httpx

PEER = "peers/basilisk_mrp_feedback"


def test_share_ids_stable_and_canonical(lab_server, scenario_doc):
    srv = lab_server()
    body = {"scenario": PEER, "overrides": {"controller.K": 2.0, "controller.P": 5.0}, "seed": 3,
            "events": [{"t": 1.5, "path": "controller.K", "value": 0.5}]}
    a = httpx.post(f"{srv.url}/api/share", json=body).json()
    reordered = {"events": body["events"], "seed": 3, "overrides": {"controller.P": 5.0, "controller.K": 2.0},
                 "scenario": PEER}
    b = httpx.post(f"{srv.url}/api/share", json=reordered).json()
    assert a["id"] == b["id"] and a["url"] == f"/s/{a['id']}"
    inline = httpx.post(f"{srv.url}/api/share", json=dict(body, scenario=scenario_doc(PEER))).json()
    assert inline["id"] == a["id"]  # a bundled id is stored as its document
    c = httpx.post(f"{srv.url}/api/share", json=dict(body, seed=4)).json()
    assert c["id"] != a["id"]
    doc = httpx.get(f"{srv.url}/api/share/{a['id']}")
    assert doc.status_code == 200
    got = doc.json()
    assert got["seed"] == 3 and got["scenario"]["name"] == "basilisk_mrp_feedback" and got["events"] == body["events"]
    # canonical text: keys sorted, no whitespace
    from server.sharing import canonical_json, share_id

    assert share_id(canonical_json(got)) == a["id"]
    again = httpx.post(f"{srv.url}/api/share", json=body).json()
    assert again["id"] == a["id"] and httpx.get(f"{srv.url}/api/share/{a['id']}").json() == got
    assert httpx.get(f"{srv.url}/s/{a['id']}").status_code == 200  # a page with a start button
    opened = httpx.post(f"{srv.url}/s/{a['id']}", timeout=None)  # opens a live session replaying it
    assert opened.status_code == 303 and opened.headers["location"].startswith("/live/")
    assert httpx.get(f"{srv.url}/api/share/0000").status_code == 404


def test_share_rejects_invalid_content(lab_server):
    srv = lab_server()
    r = httpx.post(f"{srv.url}/api/share", json={"scenario": PEER, "overrides": {"controller.K": "big"}})
    assert r.status_code == 422 and r.json()["detail"][0]["path"] == "scenario.controller.mrp_feedback.K"
    r = httpx.post(f"{srv.url}/api/share", json={"scenario": PEER, "events": [{"t": -1, "path": "x", "value": 1}]})
    assert r.status_code == 422 and r.json()["detail"][0]["path"] == "events.0"
