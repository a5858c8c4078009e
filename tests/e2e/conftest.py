"""Browser tests: Playwright for Python driving Debian's Chromium (never a downloaded
browser) against a real lab server on loopback."""

import os
import shutil
from pathlib import Path

import pytest

from tests.helpers import LabServer

ARTIFACTS = Path(__file__).parent / "artifacts"
CHROMIUM = os.environ.get("ATTLAB_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
ARGS = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--disable-background-networking",
        "--disable-component-update", "--no-first-run", "--disable-sync"]
#: how long an action or a wait (a click, a fill, an element shown) may take: 0, no limit, as
#: every wait of the suite (pytest's timeout is the hang guard). With software GL drawing a
#: scene on a busy two-core machine, scrolling a button into view has taken over 60 s
ACTION_TIMEOUT = 0


def pytest_collection_modifyitems(config, items):
    if Path(CHROMIUM).exists():
        return
    here = Path(__file__).parent
    skip = pytest.mark.skip(reason=f"browser tests need Debian's chromium at {CHROMIUM}: apt-get install chromium "
                                   "(scripts/test installs it when run as root), or set ATTLAB_CHROMIUM")
    for item in items:
        if here in Path(item.fspath).parents:
            item.add_marker(skip)


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    s = LabServer(tmp_path_factory.mktemp("lab"), "--workers", "1").start()
    yield s
    s.stop()


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    assert Path(CHROMIUM).exists(), f"Debian's chromium is needed at {CHROMIUM} (apt-get install chromium)"
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser):
    ctx = browser.new_context(viewport={"width": 1400, "height": 850})
    ctx.set_default_timeout(ACTION_TIMEOUT)
    pg = ctx.new_page()
    yield pg
    ctx.close()
