"""Documentation screenshots: one PNG per workbench page, with the article's examples loaded.

Starts ``streamlit run app.py`` on a free port (as the browser tests do, see
tests/browser/harness.py), drives Debian's Chromium with Playwright and writes

    docs/colm.png                   COLM page, Example 1 continued (Fig. 3)
    docs/pim.png                    PIM page, Example 2 (Fig. 10)
    docs/compare.png                Compare page, Example 2 (laid out as Table 1)
    docs/help.png                   Help page
    docs/colm_example1_warning.png  COLM page, Example 1 (f = 0.70): the negative-restitution warning

then prints the Markdown to put in README.md. Run from anywhere:

    .venv/bin/python scripts/screenshots.py [--out docs] [--width 1400]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from playwright.sync_api import sync_playwright  # noqa: E402

from tests.browser import harness  # noqa: E402

COLM, PIM, COMPARE, HELP = "Point mass (COLM)", "Planar impact (PIM)", "Compare COLM vs PIM", "Help"

#: (file, alt text / caption) in the order README shows them.
SHOTS = {
    "colm.png": "Point mass (COLM) page with Example 1 continued: the sheet of Fig. 3",
    "pim.png": "Planar impact (PIM) page with Example 2: the sheet of Fig. 10",
    "compare.png": "COLM and PIM side by side on Example 2, laid out as Table 1 (PIM from the COLM impact velocities)",
    "help.png": "Help page: assumptions, conventions, equations and the departures from the article",
    "colm_example1_warning.png": "Example 1 (f = 0.70 for both vehicles): the negative-restitution warning",
}


def check(page, title: str, case_name: str | None = None) -> None:
    """The page is the one meant, shows no exception and no error."""
    shown = page.locator('[data-testid="stHeading"] h1').first.inner_text().strip()
    if shown != title:
        raise SystemExit(f"expected the page {title!r}, the browser shows {shown!r}")
    harness.assert_no_exception(page)
    errors = harness.alerts(page, "error")
    if errors:
        raise SystemExit(f"{title}: the page shows errors: {errors}")
    if case_name is not None:
        name = page.get_by_role("textbox", name="Case name").input_value()
        if name != case_name:
            raise SystemExit(f"{title}: expected the case {case_name!r}, the page shows {name!r}")


def take(page, out: Path, name: str, width: int, until=None) -> Path:
    path = harness.screenshot(page, out / name, width=width, until=until)
    print(f"wrote {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path} "
          f"({page.viewport_size['width']} x {page.viewport_size['height']} viewport)")
    return path


def shoot(base_url: str, browser, out: Path, width: int) -> None:
    ctx = browser.new_context(viewport={"width": width, "height": 3000}, device_scale_factor=1)
    ctx.set_default_timeout(harness.RUN_TIMEOUT)
    page = ctx.new_page()
    try:
        # a new session opens the COLM page with the default example, Example 1 continued
        harness.open_app(page, base_url)
        check(page, COLM, example_name("colm_example1_continued"))
        take(page, out, "colm.png", width)

        # Example 2, loaded on the COLM page; the other pages open from the sidebar (no "Loaded" message)
        harness.load_example(page, "Example 2")
        harness.go_to(page, PIM)
        check(page, PIM, example_name("pim_example2"))
        take(page, out, "pim.png", width)
        harness.go_to(page, COMPARE)
        check(page, COMPARE)
        take(page, out, "compare.png", width)
        harness.go_to(page, HELP)
        check(page, HELP)
        take(page, out, "help.png", width)

        # Example 1 (f = 0.70): e < 0, the warning, and the results below it
        harness.go_to(page, COLM)
        harness.load_example(page, "Example 1")
        check(page, COLM, example_name("colm_example1"))
        warning = page.locator('[data-testid="stAlertContentWarning"]', has_text="Negative restitution")
        if warning.count() != 1:
            raise SystemExit(f"Example 1: expected one negative-restitution warning; alerts: {harness.alerts(page)}")
        # the inputs, the warning and the first two rows of results (restitution among them)
        take(page, out, "colm_example1_warning.png", width,
             until=page.locator('[data-testid="stCaptionContainer"]', has_text="A realistic collision has"))
    finally:
        ctx.close()


def example_name(stem: str) -> str:
    """The case name the page shows for examples/<stem>.json."""
    from crashcalc import case as cs

    return str(cs.load(ROOT / "examples" / f"{stem}.json").get("name") or "")


def markdown(out: Path) -> str:
    rel = out.relative_to(ROOT) if out.is_relative_to(ROOT) else out
    lines = []
    for name, alt in SHOTS.items():
        lines.append(f"![{alt}]({rel.as_posix()}/{name})")
        lines.append(f"*{alt}.*")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs", help="folder of the PNGs (default: docs/)")
    parser.add_argument("--width", type=int, default=1400, help="browser width [px] (default: 1400)")
    args = parser.parse_args(argv)
    out = args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    # no file watcher: a file saved meanwhile must not put "File change. Rerun" on a picture
    with harness.StreamlitServer(extra_args=("--server.fileWatcherType", "none")) as server, \
            sync_playwright() as pw:
        browser = harness.launch_chromium(pw)
        try:
            shoot(server.url, browser, out, args.width)
        finally:
            browser.close()
        found = server.tracebacks()
        if found:
            print("the app server printed tracebacks:\n" + "\n".join(found), file=sys.stderr)
            return 1
    print(f"done in {time.monotonic() - t0:.0f} s\n\nMarkdown for README.md:\n")
    print(markdown(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
