"""Fixtures of the real-browser tests: a ``streamlit run app.py`` server, Chromium, a fresh page.

Every test here is marked ``browser`` (the test module's ``pytestmark``), so
``pytest -m "not browser"`` leaves them out.
A missing /usr/bin/chromium fails them (never a skip): ``bash scripts/test.sh``
installs Debian's chromium package.
"""

from __future__ import annotations

import pytest
from playwright.sync_api import sync_playwright

from tests.browser import harness

VIEWPORT = {"width": 1500, "height": 4000}     # tall: a full-page screenshot does not scroll the main area


@pytest.fixture(scope="session")
def server():
    """One app server for the whole session."""
    with harness.StreamlitServer() as srv:
        yield srv


#: The job settings of :func:`jobs_server`: one job at a time (a second session waits in the queue), the
#: page's cap on N raised to the case format's 10^7 (a run long enough to be watched and cancelled).
JOB_SETTINGS = {"CRASHCALC_JOB_WORKERS": "1", "CRASHCALC_JOBS_RUNNING": "1", "CRASHCALC_JOB_QUEUE": "4",
                "CRASHCALC_MAX_SAMPLES": "10000000"}


@pytest.fixture(scope="session")
def jobs_server():
    """An app server of its own whose job executor runs one job at a time (:data:`JOB_SETTINGS`)."""
    srv = harness.StreamlitServer()
    with pytest.MonkeyPatch.context() as mp:        # the server's environment only, not this process's
        for name, value in JOB_SETTINGS.items():
            mp.setenv(name, value)
        srv.start()
    try:
        yield srv
    finally:
        srv.stop()


@pytest.fixture
def fresh_server():
    """An app server of its own (for what only happens on a server's first run)."""
    with harness.StreamlitServer() as srv:
        yield srv


@pytest.fixture(scope="session")
def browser():
    with sync_playwright() as pw:
        try:
            chromium = harness.launch_chromium(pw)
        except RuntimeError as exc:     # no browser: the tests fail (never skip)
            pytest.fail(str(exc), pytrace=False)
        yield chromium
        chromium.close()


@pytest.fixture
def context(browser):
    ctx = browser.new_context(viewport=VIEWPORT, accept_downloads=True)
    ctx.set_default_timeout(harness.RUN_TIMEOUT)
    yield ctx
    ctx.close()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    setattr(item, f"report_{report.when}", report)


@pytest.fixture
def page(context, request, tmp_path):
    """A new tab; after the test, no uncaught JavaScript error may have happened in it.
    When the test failed, a screenshot of the tab is saved and its path printed."""
    pg = context.new_page()
    pg.log = harness.PageLog(pg)
    yield pg
    report = getattr(request.node, "report_call", None)
    if report is not None and report.failed:
        shot = tmp_path / "failure.png"
        try:
            pg.screenshot(path=str(shot), full_page=True)
            state = pg.locator('[data-testid="stApp"]').get_attribute("data-test-script-state", timeout=2000)
            print(f"failure screenshot: {shot}; script state: {state}; url: {pg.url[:120]}")
            print(f"console errors: {pg.log.console_errors}")
        except Exception as exc:        # the page may be gone
            print(f"no failure screenshot: {exc!r}")
    assert not pg.log.page_errors, f"uncaught JavaScript errors: {pg.log.page_errors}"


@pytest.fixture
def no_server_traceback(server):
    """Fail the test when the shared server printed a Python traceback while it ran."""
    start = len(server.output())
    yield
    found = server.tracebacks(since=start)
    assert not found, "the app server printed a traceback:\n" + "\n".join(found)


@pytest.fixture
def no_jobs_server_traceback(jobs_server):
    """Fail the test when :func:`jobs_server` printed a Python traceback while it ran."""
    start = len(jobs_server.output())
    yield
    found = jobs_server.tracebacks(since=start)
    assert not found, "the jobs server printed a traceback:\n" + "\n".join(found)
