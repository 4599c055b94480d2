"""The workbench's few style rules and its one script, put on every page once per run by app.py.

The script (``assets/grid_keys.js``) keeps the keys typed into a grid cell before the cell's editor has
opened (Streamlit's grids lost them: "0.05" became 5); see its header.
"""

from __future__ import annotations

from pathlib import Path

import streamlit as st

#: The grids' key keeper (assets/grid_keys.js), sent with every page.
GRID_KEYS = "<script>" + (Path(__file__).parent / "assets" / "grid_keys.js").read_text(encoding="utf-8") + "</script>"

CSS = """<style>
/* value columns of every results table right-aligned, digits in columns (all but the first and last) */
[data-testid="stTable"] :is(td, th):not(:first-child):not(:last-child) {
  text-align: right !important; font-variant-numeric: tabular-nums;
}
/* the uploader's own size line counts megabytes of 10^6 bytes; the sidebar states the case limit */
[data-testid="stFileUploaderDropzoneInstructions"] { display: none; }
/* a number field is emptied with Delete or Backspace: its clear button only takes width from the value */
[data-testid="stNumberInputClearButton"] { display: none; }
/* a projector's 1024 px beside the open sidebar: Streamlit's 5rem of side padding left the paired number
   inputs too narrow for their values (1575.0 showed as "1575.(") and the tables cut at their unit column */
@media (min-width: 641px) and (max-width: 1280px) {
  [data-testid="stMainBlockContainer"] { padding-left: 1.5rem !important; padding-right: 1.5rem !important; }
  /* the Cases page's row of buttons (keys up-, down-, show-, dup-, del-): its arrows showed as empty boxes
     and Show, Duplicate, Delete as "Sh...", "Du...", "De..." */
  [data-testid="stHorizontalBlock"]:has([class*="st-key-dup-"]) { gap: 0.5rem; }
  :is([class*="st-key-up-"], [class*="st-key-down-"], [class*="st-key-show-"], [class*="st-key-dup-"],
      [class*="st-key-del-"]) button { padding-left: 0.25rem; padding-right: 0.25rem; min-width: 0; }
  :is([class*="st-key-show-"], [class*="st-key-dup-"], [class*="st-key-del-"]) button p { font-size: 0.8rem; }
}
/* a phone: a code name in a markdown table (Help's checks) may break anywhere, or it keeps its column so wide
   that the meaning column is cut at the screen's edge */
@media (max-width: 640px) {
  [data-testid="stMarkdownContainer"] td code { word-break: break-all; }
}
/* browser print: the case and its results, without the sidebar, the menu and the controls */
@media print {
  [data-testid="stSidebar"], [data-testid="stSidebarCollapsedControl"], [data-testid="stHeader"],
  [data-testid="stToolbar"], .st-key-page_menu, [data-testid="stDownloadButton"], [data-testid="stButton"],
  [data-testid="stFileUploader"], [data-testid="stNumberInputStepDown"], [data-testid="stNumberInputStepUp"],
  [data-testid="stPopover"], [data-testid="stDecoration"], [data-testid="stButtonGroup"],
  .st-key-seek_panel, [data-testid="stRadio"] { display: none !important; }
  [data-testid="stAppViewContainer"], [data-testid="stMain"] { margin: 0 !important; padding: 0 !important; }
  [data-testid="stMainBlockContainer"] { max-width: 100% !important; padding: 0.5cm !important; }
  [data-testid="stNumberInputField"], [data-testid="stTextInputRootElement"] input {
    color: #000 !important; -webkit-text-fill-color: #000 !important; min-width: 6em;
  }
  [data-testid="stTable"], [data-testid="stImage"], [data-testid="stAlert"] { break-inside: avoid; }
}
</style>"""


#: Presentation mode: larger type everywhere (Streamlit sizes its elements in rem), for a classroom projector.
PRESENTATION_CSS = "<style>html { font-size: 20px; }</style>"


def apply() -> None:
    st.html(CSS + (PRESENTATION_CSS if st.session_state.get("presentation") else ""))
    st.html(GRID_KEYS, unsafe_allow_javascript=True)
