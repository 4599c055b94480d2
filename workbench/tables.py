"""Results on a page: tables, warnings, the problems that stand in for results, the downloads.

``st.table`` renders markdown in its cells and headers, so every header and
label goes through :func:`workbench.text.plain` (a vehicle named
``![x](http://host/y.png)`` shows as those characters); the numbers are the
texts :mod:`workbench.sheets` formats.
"""

from __future__ import annotations

import functools
import logging
from functools import partial

import pandas as pd
import streamlit as st

from crashcalc import checks

from . import export, session
from .sheets import Table
from .text import plain

log = logging.getLogger(__name__)


def shown_frame(table: Table) -> pd.DataFrame:
    """What the page shows of a table: :meth:`Table.display`, with its headers and labels escaped (a new
    frame the caller may change). Formatted once per table (:func:`_shown_frame`)."""
    return _shown_frame(table).copy()


@functools.lru_cache(maxsize=256)
def _shown_frame(table: Table) -> pd.DataFrame:
    """:func:`shown_frame`, kept per table (a frozen record: equal tables show equal frames). The tables of
    a case are built once (:func:`workbench.session.sheet_tables`), so a rerun that leaves the case alone
    formats nothing again."""
    frame = table.display().copy()
    frame.columns = [plain(c) for c in frame.columns]
    for col in (frame.columns[0], frame.columns[-1]):
        frame[col] = [plain(v) for v in frame[col]]
    return frame


def show_table(table: Table) -> None:
    st.markdown(f"**{plain(table.title)}**")
    if hasattr(table, "highlight"):
        css = table.highlight()
        css.columns = [plain(c) for c in css.columns]
        st.table(shown_frame(table).style.apply(lambda _: css, axis=None), hide_index=True)
    else:
        st.table(shown_frame(table), hide_index=True)
    if table.caption:
        st.caption(plain(table.caption))


def show_tables(tables: list[Table], per_row: int = 2) -> None:
    for start in range(0, len(tables), per_row):
        cols = st.columns(per_row)
        for col, table in zip(cols, tables[start:start + per_row]):
            with col:
                show_table(table)


def show_warnings(warnings, prefix: str = "") -> None:
    """The physical checks that fired, each titled from the registry (crashcalc.checks.CHECKS)."""
    for w in warnings:
        info = checks.CHECKS.get(w.code)
        title = info.title if info else w.code.replace("_", " ").capitalize()
        st.warning(f"**{plain(prefix)}{plain(title)}.** {plain(w.message)}", icon=":material/warning:")


def show_problems(problems, what: str = "This case") -> None:
    """The input problems that stand in for the results until they are fixed."""
    lines = [f"**{plain(what)} has {len(problems)} input problem{'s' if len(problems) != 1 else ''}; "
             "the results are shown again once every field is valid.**"]
    lines += [f"- {plain(str(e))}" for e in problems]
    st.error("\n".join(lines))


def downloads(case: dict, tables: list[Table], warnings=(), inputs=None, page: str = "") -> None:
    """The case report (PDF), the Excel workbook and every table as CSV, each made when clicked.

    ``inputs``: the (heading, case) pairs of the Compare page as entered (its report is then of the two
    sheets' cases); ``page``: the page's name ("colm", "pim", "compare").
    """
    st.subheader("Downloads")
    frozen = (list(tables), tuple(warnings), inputs)
    pim_case = sheet_only(inputs[1][1]) if inputs and len(inputs) > 1 else None
    report_case = sheet_only(inputs[0][1] if pim_case is not None else case)
    row = st.container(horizontal=True)         # wraps in order on a narrow screen
    row.download_button("Report (PDF)", data=partial(_made, "report", _report_pdf, report_case, pim_case),
                        file_name=export.pdf_name(case), mime="application/pdf", on_click="ignore",
                        key=f"download_pdf:{page}", type="primary", icon=":material/picture_as_pdf:",
                        help="The case as a report: inputs, every table, the warnings explained, the diagrams, "
                             "the method and its equations, references; dated, with crashcalc's version.")
    row.download_button("Excel workbook (all tables)",
                        data=partial(_made, "workbook", _workbook, case, frozen, report_case, pim_case, page),
                        file_name=export.xlsx_name(case), mime=export.XLSX_MIME, on_click="ignore",
                        key=f"download_xlsx:{page}", icon=":material/table_view:",
                        help="A cover sheet (case, date, version, units), the inputs with labels and units, "
                             "every table at full precision, the diagrams and the warnings.")
    for table in tables:
        row.download_button(f"CSV: {export.SHEET_NAMES.get(table.key, table.title)}",
                            data=partial(export.csv_bytes, case, table), help=plain(table.title),
                            file_name=export.csv_name(case, table), mime=export.CSV_MIME,
                            on_click="ignore", key=f"csv:{page}:{table.key}")


def sheet_only(case: dict) -> dict:
    """The case without its analysis blocks (:data:`workbench.session.BLOCKS`): a report and a workbook are of
    the sheet, whose results a half-filled reconstruction does not stop."""
    return {k: v for k, v in case.items() if k not in session.BLOCKS} if isinstance(case, dict) else case


def _report_pdf(case: dict, pim_case: dict | None) -> bytes:
    from .report import report_pdf           # Typst is loaded when a report is asked for, not with the page

    return report_pdf(case, pim_case)


def _workbook(case: dict, frozen: tuple, report_case: dict, pim_case: dict | None, page: str) -> bytes:
    images = export.diagram_images(report_case, pim_case)
    return export.workbook_bytes(case, *frozen, images=images, page=page or None)


def _made(what: str, make, *args) -> bytes:
    """``make(*args)``, a download made when clicked; a failure is logged and reaches the browser as one line
    (Streamlit shows a download's error message, not its traceback)."""
    try:
        return make(*args)
    except Exception as exc:
        log.exception("the %s could not be made", what)
        raise RuntimeError(f"The {what} could not be made: {exc}") from None
