"""The job executor in Chromium, on a server that runs one job at a time (conftest.JOB_SETTINGS): a Monte
Carlo's progress; a second tab's run waiting in the queue, its place shown, while the first holds the slot;
Cancel; and a closed tab whose job the server stops (the job waiting behind it starts within 10 s, and the
closed tab's run left no result).

Slow (runs of 10^7 samples on the shared 2-core machine): run only these with
``pytest tests/browser/test_jobs.py``.
"""

from __future__ import annotations

import re
import time

import pytest

from tests.browser import harness

pytestmark = [pytest.mark.browser, pytest.mark.usefixtures("no_jobs_server_traceback")]

PROGRESS = '[data-testid="stProgress"]'
EXAMPLE = "Example 1 continued, drag factors uncertain"


def press(page, name: str) -> None:
    page.get_by_role("button", name=name, exact=True).click()
    harness.settle(page)


def open_case(context, server, n: int):
    """A new tab on the Uncertainty page with Example 1 continued at N = ``n``."""
    page = context.new_page()
    page.log = harness.PageLog(page)
    harness.open_app(page, server.url)
    harness.go_to(page, "Uncertainty")
    press(page, EXAMPLE)
    box = page.get_by_role("spinbutton", name="Samples N", exact=True)
    box.fill(str(n))
    box.press("Enter")
    harness.settle(page)
    assert box.input_value() == str(n)
    return page


def run(page) -> None:
    page.get_by_role("button", name="Run the Monte Carlo").click()
    page.locator(PROGRESS).wait_for(state="visible", timeout=harness.RUN_TIMEOUT)


def bar_text(page) -> str:
    texts = [t.strip() for t in page.locator(PROGRESS).all_inner_texts()]
    return texts[0] if texts else ""


def samples_done(text: str, n: int) -> int | None:
    match = re.fullmatch(rf"Monte Carlo: ([\d,]+) of {n:,} samples evaluated", text)
    return int(match.group(1).replace(",", "")) if match else None


def wait_text(page, pattern: str, timeout: float = 60.0) -> str:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        text = bar_text(page)
        if re.search(pattern, text):
            return text
        page.wait_for_timeout(200)
    raise AssertionError(f"the progress bar never said {pattern!r}; last: {bar_text(page)!r}")


def test_progress_queue_cancel_and_a_closed_tab(browser, jobs_server):
    first_ctx, second_ctx, third_ctx = (browser.new_context(viewport={"width": 1400, "height": 3000})
                                        for _ in range(3))
    try:
        second = open_case(second_ctx, jobs_server, 9_999_999)         # ready before the first run starts
        first = open_case(first_ctx, jobs_server, 10_000_000)
        run(first)
        wait_text(first, r"^Monte Carlo: [\d,]+ of 10,000,000 samples evaluated$")
        seen = [samples_done(bar_text(first), 10_000_000)]
        while len(seen) < 3:
            first.wait_for_timeout(600)
            done = samples_done(bar_text(first), 10_000_000)
            if done is not None and done > seen[-1]:
                seen.append(done)
        assert seen == sorted(seen) and seen[-1] < 10_000_000, seen     # the bar moves, counting N, not 2 N

        run(second)                                                      # another tab: the slot is taken
        assert bar_text(second) == ("Waiting for a free worker: next to run (this server runs 1 job at a time: "
                                    "1 running, 1 waiting)")
        assert second.get_by_role("button", name="Cancel").is_visible()

        first.get_by_role("button", name="Cancel").click()               # the first run stops; the second starts
        first.locator('[data-testid="stAlert"]', has_text="Cancelled after").wait_for(timeout=harness.RUN_TIMEOUT)
        (warning,) = [t for t in harness.alerts(first, "warning") if t.startswith("Cancelled after")]
        assert re.fullmatch(r"Cancelled after [\d,]+ of 10,000,000 samples: no results\.", warning), warning
        wait_text(second, r"^Monte Carlo: [\d,]+ of 9,999,999 samples evaluated$")

        press(first, "Run the Monte Carlo")                             # the first tab waits behind the second
        wait_text(first, r"^Waiting for a free worker: next to run")
        t0 = time.monotonic()
        second.close()                                                   # its websocket goes
        wait_text(first, r"^Monte Carlo: [\d,]+ of 10,000,000 samples evaluated$", timeout=30)
        freed = time.monotonic() - t0
        print(f"the closed tab's job left the slot {freed:.1f} s after the tab closed")
        assert freed < 10.0, f"the closed tab's job held the slot for {freed:.1f} s"
        press(first, "Cancel")

        third = open_case(third_ctx, jobs_server, 9_999_999)            # the closed tab's run left no result
        assert third.get_by_role("button", name="Run the Monte Carlo").is_visible()
        assert not third.locator('[data-testid="stImage"]').count()
        for page in (first, third):
            assert not page.log.page_errors, page.log.page_errors
    finally:
        for ctx in (first_ctx, second_ctx, third_ctx):
            ctx.close()
