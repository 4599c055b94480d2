"""The analysis pages in Chromium: a Monte Carlo run shows a progress bar that moves, then its histograms;
Cancel stops a run; a typed grid cell reaches the reconstruction.

Slow (a run of millions of samples on the shared 2-core machine): run only these with
``pytest tests/browser/test_analysis_pages.py``.
"""

from __future__ import annotations

import re

import pytest

from crashcalc import case as cs
from crashcalc.reconstruct import reconstruct
from tests.browser import harness
from tests.helpers import EXAMPLES

pytestmark = [pytest.mark.browser, pytest.mark.usefixtures("no_server_traceback")]

UNCERTAINTY, RECONSTRUCT = "Uncertainty", "Reconstruct"
PROGRESS = '[data-testid="stProgress"]'
LONG = 240_000          # [ms] for a run of millions of samples on a busy machine


def press(page, name: str) -> None:
    page.get_by_role("button", name=name, exact=True).click()
    harness.settle(page)


def set_samples(page, n: int) -> None:
    box = page.get_by_role("spinbutton", name="Samples N", exact=True)
    box.fill(str(n))
    box.press("Enter")
    harness.settle(page)
    assert box.input_value() == str(n)


def progress_texts(page) -> list[str]:
    return [t.strip() for t in page.locator(PROGRESS).all_inner_texts()]


def samples_done(text: str) -> int:
    match = re.search(r"([\d,]+) of ([\d,]+) samples", text)
    assert match, text
    return int(match.group(1).replace(",", ""))


def open_uncertainty_example(page, server) -> None:
    harness.open_app(page, server.url)
    harness.go_to(page, UNCERTAINTY)
    press(page, "Example 1 continued, drag factors uncertain")


def test_montecarlo_shows_a_moving_progress_bar_then_its_histograms(page, jobs_server):
    open_uncertainty_example(page, jobs_server)        # (its page runs N up to 10^7)
    set_samples(page, 3_000_000)
    page.get_by_role("button", name="Run the Monte Carlo").click()
    bar = page.locator(PROGRESS)
    bar.wait_for(state="visible", timeout=harness.RUN_TIMEOUT)
    assert page.get_by_role("button", name="Cancel").is_visible()
    seen, texts = [], progress_texts(page)       # ("Monte Carlo: starting..." until the worker counts)
    while texts and len(seen) < 400:             # the bar moves while the run lasts
        if " of " in texts[0]:
            seen.append(samples_done(texts[0]))
        page.wait_for_timeout(500)
        texts = progress_texts(page)
    assert len(seen) >= 2 and seen == sorted(seen) and seen[-1] > seen[0], seen
    page.locator('[data-testid="stImage"] img').first.wait_for(state="visible", timeout=LONG)
    harness.settle(page)
    harness.wait_images(page)
    assert not page.locator(PROGRESS).count()
    tables = harness.tables(page)
    stats = next(t for t in tables if t[0][:3] == ["Quantity", "Mean", "sd"])
    assert [r[-2] for r in stats[1:]] == ["3,000,000"] * len(stats[1:])      # every sample a collision
    run = next(t for t in tables if t[0] == ["Quantity", "Value", "Unit"] and t[1][0] == "Samples N")
    assert run[1][1] == "3,000,000" and run[2][1] == "2007"


def test_cancel_stops_a_run(page, jobs_server):
    open_uncertainty_example(page, jobs_server)
    set_samples(page, 10_000_000)
    page.get_by_role("button", name="Run the Monte Carlo").click()
    page.locator(PROGRESS).wait_for(state="visible", timeout=harness.RUN_TIMEOUT)
    page.get_by_role("button", name="Cancel").click()
    page.locator('[data-testid="stAlert"]', has_text="Cancelled after").wait_for(timeout=harness.RUN_TIMEOUT)
    harness.settle(page)
    assert not page.locator(PROGRESS).count() and not page.locator('[data-testid="stImage"]').count()
    (text,) = [t for t in harness.alerts(page, "warning") if t.startswith("Cancelled after")]
    done = int(text.split()[2].replace(",", ""))
    assert 0 <= done < 10_000_000
    assert page.get_by_role("button", name="Run the Monte Carlo").is_visible()


def test_a_typed_evidence_value_reaches_the_reconstruction(page, server):
    harness.open_app(page, server.url)
    harness.go_to(page, RECONSTRUCT)
    press(page, "Example 2 reconstructed")
    harness.wait_images(page)
    editor = page.locator('[data-testid="stDataFrame"]').nth(1)          # unknowns, evidence, travel
    editor.scroll_into_view_if_needed()
    box = editor.bounding_box()
    # glide draws the grid on a canvas: double-click the first row (under the 35 px header) in the "Observed
    # value" column (about 72 % across the grid in this layout), put a new value in its editor, press Enter
    page.mouse.dblclick(box["x"] + box["width"] * 0.72, box["y"] + 35 + 17)
    cell = page.locator("input.gdg-input, textarea.gdg-input").first
    cell.wait_for(state="visible", timeout=10_000)
    assert cell.input_value() == "49.17"
    cell.fill("48")
    cell.press("Enter")
    page.locator('[data-testid="stTable"]', has_text="48.000").first.wait_for(timeout=harness.RUN_TIMEOUT)
    harness.settle(page)
    case = cs.load(EXAMPLES / "pim_example2_reconstruct.json")
    case["reconstruct"]["evidence"][0]["value"] = 48.0
    rec = reconstruct(case)
    tables = harness.tables(page)
    evidence = next(t for t in tables if t[0][:3] == ["Quantity", "Observed", "Standard deviation"])
    assert evidence[1][1] == "48.000" and evidence[1][3] == f"{rec.evidence[0].fitted:.3f}"
    unknowns = next(t for t in tables if t[0][:2] == ["Quantity", "Solved value"])
    assert unknowns[1][1] == f"{rec.unknowns[0].value:.3f}"
