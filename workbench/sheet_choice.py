"""The sheet whose case the analysis pages (Reconstruct, Uncertainty, What-if) work on.

An analysis page works on the case that the COLM or the PIM sheet shows, chosen
on the page (:func:`choice`). The sidebar, drawn before the page, must follow
that choice (its "case shown" box and its download are those of the chosen
sheet), so the pages' entries in :data:`workbench.navigation.PAGES` are
:class:`AnalysisPage` records whose ``sheet`` is the choice kept in the session,
read when the sidebar asks for it. The choice is one for the three pages: a case
reconstructed on one page is the case whose uncertainty the next page samples.

This module imports no other workbench module at import time but :mod:`workbench.events`, because
:mod:`workbench.navigation` imports it to declare its pages.
"""

from __future__ import annotations

from dataclasses import dataclass

import streamlit as st

from . import events

#: The sheets an analysis page can work on, the titles of the choice and the sheet used until one is chosen.
SHEETS = {"pim": "PIM sheet's case", "colm": "COLM sheet's case"}
DEFAULT = "pim"
_KEPT = "_analysis_sheet"          # the choice, kept while no analysis page is shown


def chosen() -> str:
    """The sheet ("colm" or "pim") whose case the analysis pages work on."""
    value = st.session_state.get(_KEPT)
    return value if value in SHEETS else DEFAULT


@dataclass(frozen=True)
class AnalysisPage:
    """A page of :data:`workbench.navigation.PAGES` (the fields of its ``PageSpec``) whose sheet is the
    one chosen on the page (:func:`chosen`) instead of a fixed one."""

    url_path: str
    script: str
    title: str
    default: bool = False
    menu: str = ""

    @property
    def sheet(self) -> str:
        return chosen()


def choice(page: str) -> str:
    """The page's choice of sheet (a segmented control under the title); returns the sheet chosen."""
    key = f"analysis_sheet:{page}"
    st.session_state[key] = chosen()
    st.segmented_control("Works on", tuple(SHEETS), format_func=SHEETS.get, key=key, required=True,
                         on_change=_keep, args=(key, page),
                         help="The case the COLM or the PIM sheet shows (the sidebar chooses which library case "
                              "that is). Its analysis block is saved in that case.")
    return chosen()


@events.safe
def _keep(key: str, page: str) -> None:
    from . import navigation

    navigation.note_commit(page)
    st.session_state[_KEPT] = st.session_state[key]


def choose(sheet: str) -> None:
    """From a callback: the analysis pages work on ``sheet``'s case next."""
    if sheet not in SHEETS:
        raise ValueError(f"sheet: must be one of {', '.join(SHEETS)}; got {sheet!r}")
    st.session_state[_KEPT] = sheet
