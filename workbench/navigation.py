"""The workbench's pages and the routing around two behaviours of Streamlit's multipage apps.

Pages are keyed by their ``url_path`` ("colm", "pim", "compare", "help"), never
by their titles.

1. **Typing then changing pages at once must keep both.** A number or text field
   commits its value when it loses focus, and Streamlit's page links send the
   page change at once: clicking a link while a field is being left sends the
   page change *first* and the value after it, stamped with the old page. When
   both requests reach the server before a run starts, Streamlit folds them into
   one, keeping the newer request's page: the click is lost and the user stays on
   the old page (seen 3 times in 25 clicks on the 2-core test machine). So the
   pages are chosen with a widget (:func:`menu`, a segmented control at the top of
   every page) instead of links: widget events reach the server in the order the
   user made them, the field's value first, and :func:`route` switches to the page
   chosen. The sidebar list of links is hidden; every page keeps its address.
   Should a late commit still arrive after a page change (the browser's Back
   button while a field commits), the run that carries it switches back to the
   page the user had gone to (:func:`note_commit`).
2. **A deep link to a fresh server.** The project keeps its pages in ``pages/``
   (its published layout). Streamlit treats an app with that folder as a legacy
   multipage app until ``st.navigation`` is first called in the process, so the
   very first request after a server start that opens a page's address directly
   runs that page file alone, without ``app.py``: no sidebar, no session.
   :func:`ensure_routed`, a page's first call, notices that ``app.py`` did not
   route this run and calls the public ``st.navigation`` itself (which ends the
   legacy mode for the process) and reruns, so ``app.py`` routes the same address.
   Only public API is used; ``tests/browser`` proves it on a fresh server.
3. **A phone's sidebar closes after a page change.** On a phone the sidebar lies over most of the
   screen, and the menu's page buttons that still show beside it change the page without closing it
   (the menu is a widget, not one of Streamlit's page links). Streamlit has no API to close it, so the run
   right after a page change made with the menu, in a browser whose user agent says "Mobi" (a phone, as
   :mod:`workbench.diagrams` tells it), ends the sidebar with a two-line script (:func:`close_sidebar_on_phone`)
   that presses the sidebar's own "Collapse sidebar" button if it is open.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass

import streamlit as st

from . import events
from .sheet_choice import AnalysisPage

_ROUTED = "_nav_routed"         # set while app.py runs this run (see routed())
_LAST = "_nav_last_page"        # url_path of the page the previous run showed
_COMMIT = "_nav_commit_page"    # url_path of the page whose input committed in this run
_GOTO = "_nav_goto"             # url_path chosen in the page menu in this run
_MOVED = "_nav_moved"           # (url_path, count) of the last page change made with the menu (see 3.)
MENU = "page_menu"


@dataclass(frozen=True)
class PageSpec:
    url_path: str
    script: str
    title: str
    sheet: str | None = None        # the sheet whose case the page shows and the sidebar offers
    default: bool = False
    menu: str = ""                  # its short name in the page menu (the title when empty)


PAGES = (
    PageSpec("colm", "pages/colm.py", "Point mass (COLM)", "colm", default=True, menu="COLM"),
    PageSpec("pim", "pages/pim.py", "Planar impact (PIM)", "pim", menu="PIM"),
    PageSpec("compare", "pages/compare.py", "Compare COLM vs PIM", menu="COLM vs PIM"),
    AnalysisPage("reconstruct", "pages/reconstruct.py", "Reconstruct"),
    AnalysisPage("uncertainty", "pages/uncertainty.py", "Uncertainty"),
    AnalysisPage("whatif", "pages/whatif.py", "What-if"),
    PageSpec("scenarios", "pages/scenarios.py", "Scenarios"),
    PageSpec("cases", "pages/cases.py", "Cases"),
    PageSpec("help", "pages/help.py", "Help"),
)
BY_PATH = {p.url_path: p for p in PAGES}


DEFAULT = next(p.url_path for p in PAGES if p.default)


def _pages() -> dict:
    """url_path -> st.Page (the default page is served at the app's root address)."""
    return {p.url_path: st.Page(p.script, title=p.title, default=True) if p.default
            else st.Page(p.script, title=p.title, url_path=p.url_path) for p in PAGES}


def route():
    """``st.navigation`` over the workbench's pages; returns the page to run (see the module docstring, 1)."""
    pages = _pages()
    page = st.navigation(list(pages.values()), position="hidden")
    ss = st.session_state
    last, committed, goto = ss.get(_LAST), ss.pop(_COMMIT, None), ss.pop(_GOTO, None)
    here = page.url_path or DEFAULT
    if goto in pages and goto != here:
        ss[_LAST] = goto
        ss[_MOVED] = (goto, ss.get(_MOVED, ("", 0))[1] + 1)
        st.switch_page(pages[goto])
    if committed == here and last is not None and last != here and last in pages:
        st.switch_page(pages[last])
    ss[_LAST] = here
    return page


def menu() -> None:
    """The page menu at the top of every page: a widget, so a page change follows the values being typed
    (see the module docstring, 1)."""
    here = current().url_path
    st.session_state[MENU] = here
    st.segmented_control("Page", [p.url_path for p in PAGES], format_func=lambda k: BY_PATH[k].menu or BY_PATH[k].title, key=MENU,
                         required=True, on_change=_go, label_visibility="collapsed", width="stretch")


@events.safe
def _go() -> None:
    st.session_state[_GOTO] = st.session_state[MENU]


def go(url_path: str) -> None:
    """From a callback: show page ``url_path`` next (as the page menu does)."""
    st.session_state[_GOTO] = url_path


@contextmanager
def routed():
    """The body of app.py: while it runs, a page knows it was routed through app.py (the marker is
    cleared however the run ends, so a later run of a page alone is told apart)."""
    st.session_state[_ROUTED] = True
    try:
        yield
    finally:
        st.session_state[_ROUTED] = False


def current() -> PageSpec:
    """The page this run shows."""
    return BY_PATH.get(st.session_state.get(_LAST), PAGES[0])


@events.safe
def note_commit(url_path: str) -> None:
    """Called by every input's callback: this run carries a value committed on page ``url_path``."""
    st.session_state[_COMMIT] = url_path


#: Presses the sidebar's own collapse button when the sidebar is open (st.html runs it once per new body:
#: the count makes each page change's body new). A block of its own: every run shares the page's scope.
_CLOSE_JS = """<script data-page-change="%d">{
  const button = document.querySelector('[data-testid="stSidebarCollapseButton"] button[aria-expanded="true"]');
  if (button) button.click();
}</script>"""


def on_phone() -> bool:
    """Does this browser say it is a phone ("Mobi" in its user agent, as MDN recommends testing)?"""
    return "Mobi" in (st.context.headers or {}).get("User-Agent", "")


def close_sidebar_on_phone() -> None:
    """In the sidebar, last: on a phone, in the run right after a page change made with the menu, close the
    sidebar (see the module docstring, 3). The script is sent in that one run only, so a later run (the
    user reopened the sidebar and works in it) never closes it."""
    moved = st.session_state.get(_MOVED)
    if not moved or not moved[0]:
        return
    st.session_state[_MOVED] = ("", moved[1])       # done; the count goes on, so the next change's body is new
    if moved[0] == current().url_path and on_phone():
        st.html(_CLOSE_JS % moved[1], unsafe_allow_javascript=True)


def ensure_routed() -> None:
    """A page's first call: route this run through ``app.py`` if Streamlit ran the page alone
    (see the module docstring, 2)."""
    if not st.session_state.get(_ROUTED):
        st.navigation(list(_pages().values()), position="hidden")
        st.rerun()
