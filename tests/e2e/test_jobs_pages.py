"""Batch jobs in a real browser: submit from the /jobs form, follow the progress bar, open
/jobs/{id} and check what it draws (histograms, envelopes, a sweep curve, a paper case's
claims) and what its download links give. Saves the README's screenshot of a job's result."""

import csv
import io

import httpx
import numpy as np

from tests.e2e.conftest import ARTIFACTS
from tests.e2e.test_compare_ensemble import SCREENSHOTS

PEER = "peers/basilisk_mrp_feedback"


def submit_from_form(page, lab, scenario, members, overrides="", seed=None, sweep_path="", sweep_values="", variant=None):
    page.goto(lab.url + "/jobs")
    page.select_option("#f-scenario", scenario)
    if variant:
        page.select_option("#f-variant", variant)
    page.fill("#f-members", str(members))
    if seed is not None:
        page.fill("#f-seed", str(seed))
    page.fill("#f-overrides", overrides)
    page.fill("#f-sweep-path", sweep_path)
    page.fill("#f-sweep-values", sweep_values)
    page.click("#f-submit")
    page.wait_for_selector("#submitted-link")
    return page.locator("#submitted").get_attribute("data-id")


def open_finished(page, lab, job_id):
    page.goto(f"{lab.url}/jobs/{job_id}")
    page.wait_for_selector("#results[data-drawn='1']")
    assert page.locator("#job-status").get_attribute("data-status") == "done"


def test_gallery_links_the_jobs_page(page, lab):
    page.goto(lab.url + "/")
    page.click("#jobs-link")
    page.wait_for_url("**/jobs")
    assert page.locator("#job-form").count() == 1
    # the scenario list is the catalog's
    options = page.locator("#f-scenario option").evaluate_all("os => os.map(o => o.value)")
    assert PEER in options and "hu2017/literal_gains" in options


def test_form_submits_a_job_that_is_followed_drawn_and_downloaded(page, lab, tmp_path):
    job_id = submit_from_form(page, lab, PEER, 6, overrides="integrator.duration=2\ncontroller.K=1.5", seed=3)
    # the same REST API as `attlab submit`: the job carries the form's fields
    info = httpx.get(f"{lab.url}/api/jobs/{job_id}").json()
    assert info["members"] == 6 and info["sweep_points"] == 1 and info["scenario"] == "basilisk_mrp_feedback"
    row = page.locator(f"tr.job[data-id='{job_id}']")
    row.and_(page.locator("[data-status='done']")).wait_for()
    assert row.locator(".bar").get_attribute("aria-valuenow") == "100"
    assert row.locator(".bar .fill").evaluate("e => e.getBoundingClientRect().width") > 100
    summary = httpx.get(f"{lab.url}/api/jobs/{job_id}/result").json()
    assert summary["seed"] == 3 and summary["members"] == 6 and summary["t_final"] == 2.0

    row.locator("a").click()
    page.wait_for_url(f"**/jobs/{job_id}")
    page.wait_for_selector("#results[data-drawn='1']")
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "job_page.png"), full_page=True)
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SCREENSHOTS / "job_result.png"))

    # a histogram per metric; energy's bins hold the 6 members
    names = page.locator("figure.histogram").evaluate_all("fs => fs.map(f => f.dataset.name)")
    assert sorted(names) == sorted(summary["metrics"])
    counts = page.locator("figure.histogram[data-name='energy'] rect.bin").evaluate_all(
        "rs => rs.map(r => +r.dataset.count)")
    assert len(counts) == 20 and sum(counts) == 6
    heights = page.locator("figure.histogram[data-name='energy'] rect.bin").evaluate_all(
        "rs => rs.map(r => +r.getAttribute('height'))")
    assert max(heights) > 50
    # an envelope per recorded signal, one median line and band per component
    assert sorted(page.locator("figure.envelope").evaluate_all("fs => fs.map(f => f.dataset.name)")) == \
        sorted(summary["signals"])
    q = page.locator("figure.envelope[data-name='q']")
    assert q.locator("path.median").count() == 4 and q.locator("path.band").count() == 4
    points = q.locator("path.median").evaluate_all("ps => ps.map(p => +p.dataset.points)")
    assert min(points) > 100
    band = q.locator("path.band").first.get_attribute("d")
    assert band.count("L") > 200 and "NaN" not in band

    # the downloads are real files with the job's data
    with page.expect_download() as dl:
        page.click("#download-npz")
    npz_path = tmp_path / "job.npz"
    dl.value.save_as(npz_path)
    with np.load(npz_path) as z:
        assert list(z["members"]) == list(range(6))
        qs, t = z["q"], z["t"]
        assert qs.shape == (6, len(t), 4)
        np.testing.assert_allclose(np.linalg.norm(qs, axis=-1), 1.0, atol=1e-9)
    with page.expect_download() as dl:
        page.click("#download-csv")
    csv_path = tmp_path / "job.csv"
    dl.value.save_as(csv_path)
    rows = list(csv.DictReader(io.StringIO(csv_path.read_text())))
    assert len(rows) == 6 * len(t)
    assert {r["member"] for r in rows} == {str(i) for i in range(6)}
    last = [r for r in rows if r["member"] == "5"][-1]
    assert float(last["t"]) == t[-1] and float(last["q_2"]) == qs[5, -1, 2]


def test_sweep_draws_one_point_per_value(page, lab):
    values = [2.0, 4.0, 8.0, 16.0]
    job_id = submit_from_form(page, lab, PEER, 2, overrides="integrator.duration=2", seed=1,
                              sweep_path="controller.P", sweep_values=", ".join(str(v) for v in values))
    open_finished(page, lab, job_id)
    curve = page.locator("figure.sweep[data-name='energy']")
    xs = curve.locator("circle.point").evaluate_all("cs => cs.map(c => +c.dataset.x)")
    ys = curve.locator("circle.point").evaluate_all("cs => cs.map(c => +c.dataset.y)")
    assert xs == values
    summary = httpx.get(f"{lab.url}/api/jobs/{job_id}/result").json()
    means = [p["statistics"]["energy"]["mean"] for p in summary["sweep"]]
    np.testing.assert_allclose(ys, means, rtol=1e-12)
    assert len(set(ys)) == len(values)  # each point ran its own gain
    cy = curve.locator("circle.point").evaluate_all("cs => cs.map(c => +c.getAttribute('cy'))")
    assert len(set(round(v) for v in cy)) > 1  # drawn at different heights
    assert curve.locator("path.curve").count() == 1


def test_paper_case_shows_its_claims(page, lab):
    job_id = submit_from_form(page, lab, "hu2017/literal_gains", 1)
    open_finished(page, lab, job_id)
    assert page.locator("#claims-section").is_visible()
    rows = page.locator("#claims tr.claim")
    ids = rows.evaluate_all("rs => rs.map(r => r.dataset.id)")
    assert ids == ["L1", "L1-guard"]
    # as `attlab verify` finds them: the printed gains never settle (a known mismatch) and the guard holds
    statuses = rows.evaluate_all("rs => rs.map(r => r.dataset.status)")
    assert statuses == ["mismatch", "holds"]
    assert rows.nth(0).locator("td.measured").text_content() == "never"
    assert float(rows.nth(1).locator("td.measured").text_content()) > 0.1


def test_form_shows_the_servers_field_errors(page, lab):
    page.goto(lab.url + "/jobs")
    page.select_option("#f-scenario", PEER)
    page.fill("#f-members", "2")
    page.fill("#f-overrides", "controller.nope=1")
    page.click("#f-submit")
    page.locator("#form-errors").filter(has_text="scenario.controller.mrp_feedback.nope").wait_for()
    assert page.locator("#submitted-link").count() == 0
    page.fill("#f-overrides", "")
    page.fill("#f-sweep-path", "controller.K")
    page.fill("#f-sweep-values", "")
    page.click("#f-submit")
    page.locator("#form-errors").filter(has_text="sweep.controller.K").wait_for()
