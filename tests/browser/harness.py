"""Drive the workbench in a real browser: ``streamlit run app.py`` and Debian's Chromium via Playwright.

Shared by the browser tests (``tests/browser``) and ``scripts/screenshots.py``.
No pytest here. Playwright cannot download its own browser on this machine, so
Debian's ``chromium`` package is used (``scripts/test.sh`` installs it); when it
is missing, :func:`launch_chromium` raises with a message saying how to install it.

Streamlit notes (checked with Streamlit 1.68): after every interaction wait for
``[data-testid="stApp"][data-test-script-state="notRunning"]``; a full-page
screenshot does not scroll Streamlit's main area, so the viewport is made as tall
as the page; Material icons try to load fonts from the internet and the client
probes ``/<page>/_stcore/health`` (404) before it finds the server root -- console
errors are therefore recorded, not failed on.
"""

from __future__ import annotations

import math
import os
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path

from playwright.sync_api import TimeoutError as PlaywrightTimeout

from crashcalc import case as cs

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
IDLE = '[data-testid="stApp"][data-test-script-state="notRunning"]'
RUNNING = '[data-testid="stApp"][data-test-script-state="running"]'
#: Elements that mean a script raised: Streamlit's exception box (also shown, without details,
#: when client.showErrorDetails is "none").
EXCEPTION = '[data-testid="stException"]'
#: Placeholders Streamlit shows while an element's code is still loading (React Suspense). A fresh
#: browser cache on a busy machine may still show them after the script run has ended.
SKELETONS = ('[data-testid="stSkeleton"], [data-testid="stSkeletonElement"], [data-testid="stPendingSkeleton"], '
             '[data-testid="stLoadingBlockSkeleton"], [data-testid="stAppSkeleton"]')
SERVER_TIMEOUT = 60.0       # [s] until /_stcore/health answers "ok"
RUN_TIMEOUT = 60_000        # [ms] for one script run (2 shared cores; the diagrams are drawn too)


# ================================================================= server ==

def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class StreamlitServer:
    """``<this python> -m streamlit run app.py`` on a free port, its output kept in a temporary file.

    ``extra_args`` go to ``streamlit run`` after the fixed options.

    Use as a context manager, or call :meth:`start` and :meth:`stop`.
    """

    def __init__(self, root: Path = ROOT, port: int | None = None, app: str = "app.py",
                 extra_args: tuple[str, ...] = ()):
        self.root = Path(root)
        self.extra_args = tuple(extra_args)
        self.app = app
        self.port = port or free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.proc: subprocess.Popen | None = None
        self._log = None

    def command(self) -> list[str]:
        return [sys.executable, "-m", "streamlit", "run", self.app, "--server.headless", "true",
                "--server.address", "127.0.0.1", "--server.port", str(self.port),
                "--browser.gatherUsageStats", "false", *self.extra_args]

    def start(self, timeout: float = SERVER_TIMEOUT) -> "StreamlitServer":
        self._log = tempfile.NamedTemporaryFile(prefix="crashcalc_streamlit_", suffix=".log", delete=False)
        env = {**os.environ, "PYTHONUNBUFFERED": "1"}
        self.proc = subprocess.Popen(self.command(), cwd=self.root, stdout=self._log, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, env=env)
        try:
            self.wait_healthy(timeout)
        except BaseException:
            self.stop()
            raise
        return self

    def wait_healthy(self, timeout: float) -> None:
        deadline = time.monotonic() + timeout
        last = "no answer yet"
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"streamlit exited with code {self.proc.returncode} before "
                                   f"{self.url}/_stcore/health answered; its output:\n{self.output()}")
            try:
                with urllib.request.urlopen(f"{self.url}/_stcore/health", timeout=2) as resp:
                    body = resp.read().decode("utf-8", "replace").strip()
                if body == "ok":
                    return
                last = f"answered {body[:80]!r}"
            except (urllib.error.URLError, OSError) as exc:
                last = repr(exc)
            time.sleep(0.25)
        raise RuntimeError(f"{self.url}/_stcore/health did not answer \"ok\" within {timeout:.0f} s "
                           f"(last: {last}); command: {' '.join(self.command())}; output:\n{self.output()}")

    def output(self) -> str:
        """Everything the server printed so far."""
        if self._log is None:
            return ""
        try:
            return Path(self._log.name).read_text(encoding="utf-8", errors="replace")
        except OSError:
            return ""

    def tracebacks(self, since: int = 0) -> list[str]:
        """Python tracebacks the server printed after character ``since`` of its output."""
        text = self.output()[since:]
        marker = "Traceback (most recent call last)"
        return [marker + part[:3000] for part in text.split(marker)[1:]]

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=10)
        if self._log is not None:
            self._log.close()
            try:
                os.unlink(self._log.name)
            except OSError:
                pass
            self._log = None

    def __enter__(self) -> "StreamlitServer":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


# ================================================================ browser ==

def launch_chromium(playwright, executable: str = CHROMIUM):
    """Debian's Chromium, headless (``RuntimeError`` saying how to install it when it is missing)."""
    if not os.access(executable, os.X_OK):
        raise RuntimeError(f"{executable} not found: the browser tests drive Debian's Chromium "
                           "(`apt-get install chromium`; `bash scripts/test.sh` installs it). "
                           "`playwright install` cannot download a browser on this machine.")
    return playwright.chromium.launch(executable_path=executable, args=CHROMIUM_ARGS)


class PageLog:
    """Console errors (recorded only) and uncaught JavaScript errors of a page."""

    def __init__(self, page):
        self.console_errors: list[str] = []
        self.page_errors: list[str] = []
        page.on("console", lambda m: m.type == "error" and self.console_errors.append(m.text))
        page.on("pageerror", lambda e: self.page_errors.append(str(e)))


def settle(page, timeout: int = RUN_TIMEOUT, quiet: int = 250) -> None:
    """Wait for the script run(s) an interaction started to end, then check that nothing raised.

    The run may start a moment after the click, or be over before the "running"
    state could be seen: wait briefly for it, then for "notRunning" to hold for
    ``quiet`` ms (a run may start another: st.rerun, a changed URL), then for every
    element to have rendered (no loading placeholder left).
    """
    try:
        page.wait_for_selector(RUNNING, timeout=1500)
    except PlaywrightTimeout:   # the run was over already, or never started
        pass
    deadline = time.monotonic() + timeout / 1000
    while True:
        page.wait_for_selector(IDLE, timeout=max(1000, int((deadline - time.monotonic()) * 1000)))
        page.wait_for_timeout(quiet)
        if page.locator(IDLE).count() or time.monotonic() > deadline:
            break
    page.wait_for_selector(IDLE, timeout=timeout)
    page.wait_for_function(f"() => !document.querySelector({SKELETONS!r})", timeout=timeout)
    assert_no_exception(page)


def assert_no_exception(page) -> None:
    boxes = page.locator(EXCEPTION)
    if boxes.count():
        texts = "\n---\n".join(boxes.all_inner_texts())
        raise AssertionError(f"the page shows {boxes.count()} exception box(es):\n{texts}")


def open_app(page, base_url: str, path: str = "") -> None:
    """Open ``base_url/path`` and wait for the first script run to end and a title to show."""
    page.goto(f"{base_url}/{path.lstrip('/')}", wait_until="domcontentloaded")
    page.wait_for_selector('[data-testid="stHeading"] h1', timeout=RUN_TIMEOUT)
    settle(page)


def sidebar(page):
    return page.locator('[data-testid="stSidebar"]')


def page_menu(page):
    """The workbench's page menu (a segmented control at the top of every page)."""
    return page.locator('[data-testid="stMain"] [data-testid="stButtonGroup"]').first


def menu_label(title: str) -> str:
    """The page menu's name of the page titled ``title`` (workbench.navigation.PAGES)."""
    from workbench.navigation import PAGES
    return next((p.menu or p.title for p in PAGES if p.title == title), title)


def go_to(page, title: str) -> None:
    """Open the page titled ``title`` with the page menu at the top of the page."""
    page_menu(page).get_by_role("radio", name=menu_label(title), exact=True).click()
    page.locator('[data-testid="stHeading"] h1', has_text=title).wait_for(timeout=RUN_TIMEOUT)
    settle(page)


def load_example(page, name: str) -> None:
    """Pick ``name`` in the sidebar's "Example to load" and press "Load example"."""
    bar = sidebar(page)
    bar.get_by_role("combobox", name="Example to load").click()
    page.get_by_role("option", name=name, exact=True).click()
    bar.get_by_role("button", name="Load example").click()
    page.locator('[data-testid="stAlert"]', has_text=f"Loaded {name}:").wait_for(timeout=RUN_TIMEOUT)
    settle(page)


def set_units(page, system: str) -> None:
    """Choose US or SI with the sidebar's Units radio."""
    group = sidebar(page).get_by_role("radiogroup", name="Units")
    group.locator('[data-testid="stRadioOption"]', has_text=system).click()
    settle(page)
    if not sidebar(page).get_by_role("radiogroup", name="Units").get_by_role("radio", name=system).is_checked():
        raise AssertionError(f"the Units radio did not switch to {system}")


def upload_case(page, path: Path) -> None:
    """Give a file to the sidebar's "Open a case file (JSON)" uploader."""
    sidebar(page).locator('[data-testid="stFileUploader"] input[type="file"]').set_input_files(str(path))
    settle(page)


_TABLES_JS = """() => Array.from(document.querySelectorAll('[data-testid="stTable"] table')).map(
    t => Array.from(t.querySelectorAll('tr')).map(
        r => Array.from(r.querySelectorAll('th, td')).map(c => c.innerText.trim())))"""


def tables(page) -> list[list[list[str]]]:
    """Every ``st.table`` on the page: rows of cell texts, the header row first."""
    return page.evaluate(_TABLES_JS)


def alerts(page, kind: str | None = None) -> list[str]:
    """Texts of the alerts shown (kind: "error", "warning", "info", "success" or None for all)."""
    sel = '[data-testid="stAlert"]'
    if kind is not None:
        sel = f'[data-testid="stAlertContent{kind.capitalize()}"]'
    return [t.strip() for t in page.locator(sel).all_inner_texts()]


def wait_images(page, timeout: int = RUN_TIMEOUT) -> None:
    """Wait until every image of the page has loaded (the diagrams are PNGs)."""
    page.wait_for_function("() => Array.from(document.images).every(i => i.complete)", timeout=timeout)


def content_height(page) -> int:
    """Height [px] the main area needs to show everything without scrolling."""
    return int(page.evaluate("""() => {
        const main = document.querySelector('[data-testid="stMain"]');
        const block = document.querySelector('[data-testid="stMainBlockContainer"]');
        return Math.max(main ? main.scrollHeight : 0, block ? block.scrollHeight : 0,
                        document.documentElement.scrollHeight);
    }"""))


def fit_height(page, width: int, extra: int = 40, max_height: int = 16_000) -> int:
    """Make the viewport as tall as the page (a full-page screenshot then shows it all)."""
    page.set_viewport_size({"width": width, "height": 900})    # measure from a short viewport: never shrinks else
    page.wait_for_timeout(300)
    height = min(max_height, content_height(page) + extra)
    page.set_viewport_size({"width": width, "height": height})
    page.wait_for_timeout(300)                          # layout after the resize
    for _ in range(3):                                  # images loading may grow the page
        wait_images(page)
        grown = min(max_height, content_height(page) + extra)
        if grown <= height:
            break
        height = grown
        page.set_viewport_size({"width": width, "height": height})
        page.wait_for_timeout(300)
    return height


def scroll_to_top(page) -> None:
    page.evaluate("""() => { const m = document.querySelector('[data-testid="stMain"]');
                             if (m) m.scrollTo(0, 0); window.scrollTo(0, 0); }""")


def screenshot(page, path, width: int | None = None, until=None, margin: int | None = None) -> Path:
    """A PNG of the page from its top, the viewport made as tall as the page first.

    The picture ends ``margin`` px (default 48) below the page's last element
    (Streamlit's 160 px of bottom padding left out), or ``margin`` px (default 0)
    below the Playwright locator ``until`` if given.
    """
    width = width or page.viewport_size["width"]
    page.mouse.move(width - 2, 2)       # no tooltip of the last control clicked
    page.wait_for_timeout(300)
    scroll_to_top(page)
    fit_height(page, width)
    scroll_to_top(page)
    page.wait_for_timeout(200)
    if until is None:
        bottom = page.evaluate("""() => { const b = document.querySelector(
            '[data-testid="stMainBlockContainer"] > [data-testid="stVerticalBlock"]');
            return b ? b.getBoundingClientRect().bottom : document.documentElement.scrollHeight; }""")
    else:
        box = until.last.bounding_box()
        if box is None:
            raise AssertionError(f"{until} is not on the page")
        bottom = box["y"] + box["height"]
    margin = margin if margin is not None else (48 if until is None else 0)
    height = min(page.viewport_size["height"], int(bottom + margin))
    page.screenshot(path=str(path), animations="disabled", caret="hide",
                    clip={"x": 0, "y": 0, "width": width, "height": height})
    return Path(path)


# ============================================================ what the session holds ==

def url_cases(page) -> dict[str, dict]:
    """The sheet cases the address bar holds (decoded as the app decodes a link), by sheet."""
    from urllib.parse import parse_qs, urlparse

    from workbench import link

    query = parse_qs(urlparse(page.url).query)
    return {sheet: link.decode_case(query[sheet][0]) for sheet in ("colm", "pim") if sheet in query}


def download_case(page, tmp_path, name: str = "case.json") -> dict:
    """Click the sidebar's "Download the ... case" button and read the file it gives."""
    import json

    button = sidebar(page).get_by_role("button", name="Download the ")
    with page.expect_download(timeout=RUN_TIMEOUT) as info:
        button.first.click()
    path = Path(tmp_path) / name
    info.value.save_as(path)
    return json.loads(path.read_text(encoding="utf-8"))


_FIELD_CLASS_JS = """(path) => {
    const want = new RegExp('^st-key-in-c[0-9]+-[0-9]+-' + path.replace(/[.]/g, '-') + '$');
    for (const el of document.querySelectorAll('[class*="st-key-in-"]')) {
        for (const c of el.classList) { if (want.test(c)) return c; }
    }
    return null;
}"""


def field(page, path: str):
    """The input of the form field bound to case path ``path`` (Streamlit gives a keyed widget the class
    ``st-key-<key>``; the workbench keys a field ``in:<entry>:<revision>:<path>``)."""
    cls = page.evaluate(_FIELD_CLASS_JS, path)
    if cls is None:
        raise AssertionError(f"no field of {path} on the page")
    return page.locator(f".{cls}").locator("input, textarea").first


def fields(page) -> dict[str, object]:
    """Every number field on the page: case path -> its input."""
    classes = page.evaluate("""() => Array.from(document.querySelectorAll('[class*="st-key-in-"]'))
        .filter(el => el.querySelector('input[type="number"]'))
        .flatMap(el => Array.from(el.classList).filter(c => /^st-key-in-c[0-9]+-[0-9]+-/.test(c)))""")
    out = {}
    for cls in classes:
        path = cls.split("-", 5)[-1].replace("-", ".")
        out[path] = page.locator(f".{cls}").locator("input").first
    return out


def grid_rows(editor) -> list[list[str]]:
    """The cells of a data editor as its accessibility table holds them (glide draws the grid on a canvas)."""
    return [[td.inner_text() for td in tr.locator('td[role="gridcell"]').all()]
            for tr in editor.locator('tbody tr[role="row"]').all()]


GRID_ROW = 35       # [px] a data editor's row (its header too)


def _selected(editor) -> tuple[int, int] | None:
    """The (row, column) of the cell the grid has selected, from its accessibility table (rows and columns
    counted from 0, the header and the row markers left out)."""
    cell = editor.locator('td[aria-selected="true"]').first
    if not cell.count():
        return None
    row = cell.locator("xpath=..").get_attribute("aria-rowindex")
    return int(row) - 2, int(cell.get_attribute("aria-colindex")) - 1


_EDITING = 'input.gdg-input, textarea.gdg-input, [role="option"]'


def _close_editor(page) -> None:
    if page.locator(_EDITING).count():
        page.keyboard.press("Escape")
        page.wait_for_timeout(80)


def add_row(page, editor) -> None:
    """Add an empty row to a data editor with its toolbar's "Add row" (the editor it opens is closed)."""
    editor.scroll_into_view_if_needed()
    editor.hover()
    editor.get_by_role("button", name="Add row").click()
    page.keyboard.press("Escape")
    settle(page)


def column_centres(page, editor, step: int = 16) -> list[float]:
    """Where each column of a data editor is: the x [px, from the grid's left edge] of the middle of each
    column, found by clicking along the grid (its first two rows in turn: a click on the cell already
    selected would open its editor) and reading which cell the grid selected (glide draws the grid on a
    canvas, and a column's width depends on the layout). The grid needs two rows."""
    if len(grid_rows(editor)) < 2:
        raise AssertionError("column_centres needs a grid of two rows or more")
    editor.scroll_into_view_if_needed()
    box = editor.bounding_box()
    spans: dict[int, list[float]] = {}
    for k, x in enumerate(range(4, int(box["width"]) - 4, step)):
        row = k % 2
        page.mouse.click(box["x"] + x, box["y"] + GRID_ROW * (row + 1) + GRID_ROW / 2)
        for _ in range(12):
            page.wait_for_timeout(25)
            at = _selected(editor)
            if at is not None and at[0] == row:
                spans.setdefault(at[1], []).append(x)
                break
        _close_editor(page)
    page.keyboard.press("Escape")
    settle(page)
    if not spans:
        raise AssertionError("no cell of the grid could be selected")
    return [(min(spans[c]) + max(spans[c])) / 2 for c in sorted(spans)]


def _open(page, editor, row: int, col: int, centres: list[float]) -> None:
    """Open the editor of cell (``row``, ``col``) as a user does: a click on the cell (``centres``: see
    :func:`column_centres`), then Enter when the click only selected it (a click on a cell already selected
    opens its editor). A new row (``row`` one past the last) is added first with the grid's toolbar."""
    editor.scroll_into_view_if_needed()
    if row == len(grid_rows(editor)):
        add_row(page, editor)
    box = editor.bounding_box()
    x, y = box["x"] + centres[col], box["y"] + GRID_ROW * (row + 1) + GRID_ROW / 2
    for _ in range(3):      # the first click after a cell's editor closed may only take the focus back
        page.mouse.click(x, y)
        for _ in range(20):                         # the accessibility table follows the canvas a moment later
            page.wait_for_timeout(25)
            if page.locator(_EDITING).count() or _selected(editor) == (row, col):
                break
        if page.locator(_EDITING).count():
            return
        if _selected(editor) == (row, col):
            page.keyboard.press("Enter")
            page.locator(_EDITING).first.wait_for(state="visible", timeout=10_000)
            return
    raise AssertionError(f"three clicks on cell {(row, col)} left {_selected(editor)} selected")


def grid_type(page, editor, row: int, col: int, text: str, centres: list[float]) -> None:
    """Type ``text`` into cell (``row``, ``col``) of a data editor as a quick user does: open the cell's editor
    (:func:`_open`) and, as soon as it shows, type at full speed and press Enter."""
    _open(page, editor, row, col, centres)
    cell = page.locator("input.gdg-input, textarea.gdg-input").first
    cell.wait_for(state="visible", timeout=10_000)
    cell.fill(text)
    page.keyboard.press("Enter")


def grid_click_type(page, editor, row: int, col: int, text: str, centres: list[float], look_ms: int = 1000,
                    key_ms: int = 0) -> None:
    """A spreadsheet user's way into a cell: one click on cell (``row``, ``col``), a look that the grid shows it
    selected (at most ``look_ms``: a user who sees nothing happen types anyway), then ``text`` typed straight
    into the cell (which opens its editor) at full speed, and Enter."""
    editor.scroll_into_view_if_needed()
    box = editor.bounding_box()
    page.mouse.click(box["x"] + centres[col], box["y"] + GRID_ROW * (row + 1) + GRID_ROW / 2)
    for _ in range(look_ms // 25):
        if _selected(editor) == (row, col) or page.locator(_EDITING).count():
            break
        page.wait_for_timeout(25)
    page.keyboard.type(text, delay=key_ms)
    page.keyboard.press("Enter")


def grid_choose(page, editor, row: int, col: int, option: str, centres: list[float]) -> None:
    """Choose ``option`` in the choice cell (``row``, ``col``) of a data editor: its list opened
    (:func:`_open`), a click on the option."""
    _open(page, editor, row, col, centres)
    page.get_by_role("option", name=option, exact=True).click()


def active_label(page) -> str:
    """What has the keyboard focus: its accessible label (or its text), shortened."""
    return page.evaluate("""() => { const a = document.activeElement;
        return a ? (a.getAttribute('aria-label') || a.innerText || a.tagName).slice(0, 60) : ''; }""")


def same(a, b) -> bool:
    """Equal cases, numbers to 1e-9 relative (a unit switch keeps twelve digits)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if cs.is_number(a) and cs.is_number(b):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-300)
    return type(a) is type(b) and a == b
