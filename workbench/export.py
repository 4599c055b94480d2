"""Downloads: each results table as CSV, and one Excel workbook per case (openpyxl).

The workbook opens on a **Case** sheet (the case, its sheet, date, crashcalc version and commit, unit system,
method, notes and a list of the other sheets), then **Inputs** (every input the sheet uses, labelled as on
the page, with its unit and the case field it is stored in), one sheet per results table with the numbers
stored at full precision and *shown* at the sheet's precision (an Excel number format per cell),
**Diagrams** (the page's diagrams as images) and **Warnings** (the physical checks that fired, with their
explanations). Each CSV file starts with comment lines naming the case, the table, the unit system and the
software, then the table with full-precision numbers. No Streamlit here.

Float noise: a computed value that is exactly zero in theory can come out of the arithmetic as 1e-17 (a
velocity component along an axis the motion is square to, the normal velocity of C after a plastic impact).
Such a value is written as 0: a value is round-off about zero when it is below :data:`NOISE` times the
largest value of the same unit in its table -- the inputs carry at most 12 significant digits, so no
computed difference can be that much smaller than the quantities it comes from and still mean anything.
Every other value is written at full precision, unrounded (:func:`denoised`).

Text from a case (its name, notes and vehicle names, which may come from a shared link) is data:
every text cell and header of the workbook and of the CSV files starts with a single quote when it
would start with ``= + - @``, tab or CR (:func:`workbench.sheets.neutralise`, the OWASP
CSV-injection rule), so no spreadsheet runs it; numbers stay numbers; file names keep to letters,
digits and ``._-`` (:func:`file_stem`).
"""

from __future__ import annotations

import csv
import datetime as dt
import io
import logging
import math
import re
import warnings as _warnings

from openpyxl import Workbook
from openpyxl.cell.cell import ILLEGAL_CHARACTERS_RE
from openpyxl.styles import Alignment, Font, PatternFill
from openpyxl.utils import get_column_letter

from crashcalc import case as cs
from crashcalc.checks import CHECKS

from .sheets import HIGHLIGHT_CSS, CompareTable, Fmt, Table, dims_of, neutralise, vehicle_names

log = logging.getLogger(__name__)

#: Excel sheet names of the results tables (Excel allows 31 characters and no []:*?/\).
SHEET_NAMES = {
    "post_impact": "Post-impact", "pre_impact": "Pre-impact", "n_t": "n-t components",
    "coefficients": "Coefficients", "energy": "Energy", "impulse": "Impulse",
    "delta_v": "Delta-V, PDOF, EDR", "intermediate": "Intermediate",
    "constants": "Constants", "initial": "Initial velocity", "final": "Final velocity",
    "speeds": "Speeds, Delta-V, PDOF", "table1": "Table 1 COLM vs PIM",
}
#: The sheets every workbook has besides its tables (a table never takes one of these names).
FIXED_SHEETS = ("Case", "Inputs", "Diagrams", "Warnings")
XLSX_MIME = "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet"
CSV_MIME = "text/csv"
_BAD_SHEET_CHARS = re.compile(r"[\[\]:*?/\\]")
_HIGHLIGHT_FILL = PatternFill("solid", fgColor=HIGHLIGHT_CSS.split("#")[1].upper())
#: Most characters an Excel cell holds; longer text (case notes of up to 1 MiB) is cut.
EXCEL_CELL_CHARS = 32_767
#: A value below this fraction of the largest value of its unit in its table is round-off about an exact zero.
NOISE = 1e-12
#: Resolution of the workbook's diagram images [dpi]: sharp when printed at their size.
DIAGRAM_DPI = 150
#: Lines of comments a CSV file starts with (:func:`csv_text`); the table's header is the line after them.
CSV_COMMENT_LINES = 5


def file_stem(case: dict, fallback: str = "crashcalc_case") -> str:
    """A safe file name from the case name: letters, digits, '.', '-', '_' only.

    >>> file_stem({"name": "Example 1 (planar)"}), file_stem({"name": "../../etc"}), file_stem({})
    ('Example_1_planar', 'etc', 'crashcalc_case')
    """
    name = str(case.get("name") or "")
    stem = re.sub(r"[^A-Za-z0-9._-]+", "_", name)
    stem = re.sub(r"_+", "_", stem).strip("._-")[:60].strip("._-")
    return stem or fallback


def csv_name(case: dict, table: Table) -> str:
    return f"{file_stem(case)}_{table.key}.csv"


def xlsx_name(case: dict) -> str:
    return f"{file_stem(case)}.xlsx"


def pdf_name(case: dict) -> str:
    return f"{file_stem(case)}_report.pdf"


def excel_format(fmt: Fmt) -> str:
    """Excel number format showing a value like :func:`workbench.sheets.format_number`.

    >>> excel_format(Fmt(1, thousands=True)), excel_format(Fmt(2, sci=True)), excel_format(Fmt(0))
    ('#,##0.0', '0.00E+00', '0')
    """
    frac = "." + "0" * fmt.decimals if fmt.decimals else ""
    if fmt.sci:
        return f"0{frac}E+00"
    return f"#,##0{frac}" if fmt.thousands else f"0{frac}"


def sheet_name(table: Table, taken: set[str], prefix: str = "") -> str:
    base = prefix + SHEET_NAMES.get(table.key, table.title)
    base = _BAD_SHEET_CHARS.sub("-", base)[:31].strip() or "Table"
    name, n = base, 2
    while name.lower() in taken or name.lower() in {s.lower() for s in FIXED_SHEETS}:
        suffix = f" ({n})"
        name, n = base[:31 - len(suffix)] + suffix, n + 1
    taken.add(name.lower())
    return name


# ------------------------------------------------------------------ float noise --

def denoised(table: Table) -> list[list[float | None]]:
    """The table's values as files store them: full precision, except round-off about an exact zero
    (below :data:`NOISE` of the largest value of the same unit in the table), which is 0; -0.0 is 0.

    >>> from workbench.sheets import F2, Row
    >>> t = Table("x", "X", ("a", "b"), (Row("vx", "ft/s", (61.9, -5.7e-17), (F2, F2), ("", "")),
    ...                                  Row("e", "", (1e-20, None), (F2, F2), ("", ""))))
    >>> denoised(t)
    [[61.9, 0.0], [1e-20, None]]
    """
    scale: dict[str, float] = {}
    for row in table.rows:
        for v in row.values:
            if v is not None and math.isfinite(float(v)):
                scale[row.unit] = max(scale.get(row.unit, 0.0), abs(float(v)))
    out = []
    for row in table.rows:
        cells = []
        for v in row.values:
            if v is None:
                cells.append(None)
                continue
            x = float(v)
            if math.isfinite(x) and abs(x) < NOISE * scale.get(row.unit, 0.0):
                x = 0.0
            cells.append(x + 0.0)                   # -0.0 -> 0.0
        out.append(cells)
    return out


# ------------------------------------------------------------------ provenance --

def _made(when: dt.datetime | None) -> str:
    """When a file was made, in UTC to the minute ("2026-12-15 03:50 UTC")."""
    when = when or dt.datetime.now(dt.timezone.utc)
    if when.tzinfo is not None:
        when = when.astimezone(dt.timezone.utc)
    return when.strftime("%Y-%m-%d %H:%M UTC")


def _software(commit: str | None) -> str:
    from .report import software_text

    return software_text(commit)


def _system(case: dict) -> str:
    system = case.get("units") or cs.DEFAULT_UNITS
    return system if system in ("US", "SI") else cs.DEFAULT_UNITS


# ------------------------------------------------------------------ CSV --

def one_line(text) -> str:
    """Text from a case for a comment line: control characters and line breaks as spaces, runs of spaces
    as one, cut at 200 characters."""
    text = "".join(ch if ch.isprintable() else " " for ch in str(text))
    text = re.sub(r"\s+", " ", text).strip()
    return text if len(text) <= 200 else text[:199] + "\u2026"


def csv_comments(case: dict, title: str, *, when: dt.datetime | None = None, commit: str | None = None) -> str:
    """The :data:`CSV_COMMENT_LINES` lines a CSV file starts with, each starting with ``#``: the case, what the
    file holds, the unit system, when and with what it was made, and how to read the rest.

    Each line is one quoted CSV field, so that a spreadsheet shows it in one cell whatever its list separator
    (comma or semicolon) and nothing of a case's name lands in a cell of its own.
    """
    from .report import units_text

    name = one_line(case.get("name") or "") or "Unnamed case"
    lines = [f"# Case: {name}", f"# Table: {one_line(title)}", f"# Units: {units_text(_system(case))}",
             f"# Made: {_made(when)} with {_software(commit)}",
             f"# Full-precision numbers; the table starts on line {CSV_COMMENT_LINES + 1} "
             f"(pandas: read_csv(path, skiprows={CSV_COMMENT_LINES}))"]
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n", quoting=csv.QUOTE_ALL)
    for line in lines:
        writer.writerow([line])
    return buf.getvalue()


def commented(case: dict, title: str, body: str | bytes, **kw) -> bytes:
    """A CSV file: :func:`csv_comments`, then ``body`` (a header line and rows), as UTF-8 with a byte-order
    mark (so that Excel reads ΔV and μ as such)."""
    text = body.decode("utf-8") if isinstance(body, bytes) else body
    return (csv_comments(case, title, **kw) + text).encode("utf-8-sig")


def csv_text(case: dict, table: Table, **kw) -> str:
    """One results table as CSV: :func:`csv_comments`, then the header and the rows with full-precision
    numbers (:meth:`workbench.sheets.Table.to_csv`, float noise about zero as 0: :func:`denoised`)."""
    return csv_comments(case, table.title, **kw) + table.to_csv(values=denoised(table))


def csv_bytes(case: dict, table: Table, **kw) -> bytes:
    """:func:`csv_text` as UTF-8 with a byte-order mark."""
    return csv_text(case, table, **kw).encode("utf-8-sig")


# ------------------------------------------------------------------ diagrams --

def diagram_images(case: dict, pim_case: dict | None = None, dpi: int = DIAGRAM_DPI) -> list[tuple[str, bytes | None, str]]:
    """The page's diagrams as PNG images: (title, PNG bytes, "") per diagram, or (title, None, why) for one
    that cannot be drawn. ``case`` and ``pim_case`` as :func:`workbench.report.report_pdf` takes them."""
    import numpy as np

    from . import plots, report

    solved = report.solve(case, pim_case)
    dims, names = dims_of(solved.case), vehicle_names(solved.case)
    out = []
    for title, kind, parts in report.FIGURES[solved.page]:
        try:
            with np.errstate(all="ignore"), _warnings.catch_warnings():
                _warnings.simplefilter("ignore")
                fig = report.literal_text(report.draw(kind, [solved.results[p] for p in parts], dims, names,
                                                      solved.system))
                try:
                    out.append((title, plots.png_bytes(fig, dpi=dpi), ""))
                finally:
                    plots.close(fig)
        except Exception as exc:      # a diagram must never take the workbook (and its tables) down
            log.info("workbook diagram %s not drawn: %r", kind, exc)
            out.append((title, None, f"The diagram could not be drawn: {exc}"))
    return out


# ------------------------------------------------------------------ the workbook --

def workbook_bytes(case: dict, tables: list[Table], warnings=(), inputs: list[tuple[str, dict]] | None = None, *,
                   images: list[tuple[str, bytes | None, str]] | None = None, page: str | None = None,
                   when: dt.datetime | None = None, commit: str | None = None) -> bytes:
    """One .xlsx: Case, Inputs, one sheet per table, Diagrams (when ``images`` are given) and Warnings
    (when there are any).

    Parameters
    ----------
    case : dict
        The case the tables are of (a compare case on the Compare page).
    tables : list of Table
        The results tables, as the page shows them.
    warnings : sequence
        The physical checks that fired (``code`` and ``message`` each).
    inputs : list of (heading, case), optional
        The cases whose inputs the Inputs sheet lists, when the results come from more than one (the
        Compare page as entered); default ``case`` alone.
    images : list, optional
        The diagrams (:func:`diagram_images`).
    page : str, optional
        "colm", "pim" or "compare"; default from the case's method (two input sections: "compare").
    when, commit : optional
        When it was made (default now) and the code's commit (default :func:`workbench.report.source_commit`).
    """
    sections = inputs or [("", case)]
    page = page or ("compare" if len(sections) > 1 else str(case.get("method") or "colm"))
    wb = Workbook()
    cover = wb.active
    cover.title = "Case"
    contents: list[tuple[str, str]] = []
    ws = wb.create_sheet("Inputs")
    _write_inputs(ws, sections, page)
    contents.append(("Inputs", "every input the sheet uses, with its unit and the case field it is stored in"))
    taken: set[str] = set()
    for table in tables:
        name = sheet_name(table, taken)
        _write_table(wb.create_sheet(name), table)
        contents.append((name, table.title))
    if images:
        _write_images(wb.create_sheet("Diagrams"), images)
        contents.append(("Diagrams", ", ".join(title for title, _, _ in images)))
    if warnings:
        _write_warnings(wb.create_sheet("Warnings"), warnings)
        contents.append(("Warnings", f"{len(warnings)} physical check{'s' if len(warnings) != 1 else ''} "
                                     "fired, each with what it means"))
    _write_cover(cover, case, sections, page, contents, len(warnings), when, commit)
    buf = io.BytesIO()
    wb.save(buf)
    return buf.getvalue()


def _write_cover(ws, case: dict, sections, page: str, contents, n_warnings: int, when, commit) -> None:
    from . import methods, report

    system = _system(case)
    append(ws, ["crashcalc case workbook"])
    ws.cell(1, 1).font = Font(bold=True, size=14)
    append(ws, [])
    name = str(case.get("name") or "").strip() or "Unnamed case"
    sheet = methods.METHODS[page].title if page in methods.METHODS else page
    facts = [("Case", name)]
    if len(sections) > 1 and sections[1][1].get("name"):
        facts.append(("PIM case", str(sections[1][1]["name"])))
    facts += [("Sheet", sheet + (": as entered on each sheet" if len(sections) > 1 else
                                 ": PIM from the COLM solution" if page == "compare" else "")),
              ("Units", report.units_text(system)), ("Date", _made(when)), ("Software", _software(commit)),
              ("Method", methods.ARTICLE.replace("*", "")),
              ("Warnings", f"{n_warnings} (see the Warnings sheet)" if n_warnings else "none")]
    for label, text in facts:
        append(ws, [label, text])
        ws.cell(ws.max_row, 1).font = Font(bold=True)
    notes = [(heading, str(part.get("notes") or "").strip()) for heading, part in sections]
    for heading, text in notes:
        if text:
            append(ws, [f"Notes{f' ({heading})' if heading else ''}", text])
            ws.cell(ws.max_row, 1).font = Font(bold=True)
            ws.cell(ws.max_row, 2).alignment = Alignment(wrap_text=True, vertical="top")
    append(ws, [])
    append(ws, ["Sheets"])
    ws.cell(ws.max_row, 1).font = Font(bold=True, size=12)
    for sheet_name_, what in contents:
        append(ws, [sheet_name_, what])
    append(ws, [])
    append(ws, ["Numbers are stored at full precision and shown at the article's sheet precision; a value that "
                "is round-off about an exact zero (below 1e-12 of the largest of its unit in its table) is "
                "stored as 0."])
    ws.column_dimensions["A"].width = 16
    ws.column_dimensions["B"].width = 100


def _number(text: str):
    """A typed number back as a number ("0.5640148" -> 0.5640148); any other text as it is."""
    try:
        x = float(text)
    except (TypeError, ValueError):
        return text
    return x if math.isfinite(x) else text


def _write_inputs(ws, sections: list[tuple[str, dict]], page: str) -> None:
    from .report import input_rows

    append(ws, ["Inputs"])
    ws.cell(1, 1).font = Font(bold=True, size=12)
    append(ws, ["Values as typed; \u201c(default)\u201d: not given, the value the method takes. The last column "
                "names the field of the case file."])
    widths = [30, 18, 18, 14, 24]
    for heading, part in sections:
        method = str(part.get("method") or page)
        method = method if method in ("colm", "pim", "compare") else page
        impact, vehicles = input_rows(part, method)
        lead = f"{heading}: " if heading else ""
        append(ws, [])
        append(ws, [f"{lead}Collision and impact"])
        ws.cell(ws.max_row, 1).font = Font(bold=True, size=12)
        append(ws, ["Quantity", "Value", "Unit", "Case field"])
        _bold_row(ws, ws.max_row)
        for label, value, unit, field in impact:
            append(ws, [label, _number(value), unit, field])
        append(ws, [])
        append(ws, [f"{lead}Vehicles"])
        ws.cell(ws.max_row, 1).font = Font(bold=True, size=12)
        names = vehicle_names(part)
        append(ws, ["Quantity", *names, "Unit", "Case field"])
        _bold_row(ws, ws.max_row)
        for label, *values, unit, field in vehicles:
            append(ws, [label, *[_number(v) for v in values], unit, field])
            for j, v in enumerate(values):
                if len(v) > widths[1 + j]:
                    ws.cell(ws.max_row, 2 + j).alignment = Alignment(wrap_text=True, vertical="top")
        widths[0] = max(widths[0], *(len(r[0]) + 2 for r in impact + vehicles)) if impact or vehicles else widths[0]
    for k, width in enumerate(widths):
        ws.column_dimensions[get_column_letter(1 + k)].width = min(width, 60)


def _write_warnings(ws, warnings) -> None:
    append(ws, ["Check", "Message", "What it means"])
    _bold_row(ws, 1)
    for w in warnings:
        info = CHECKS.get(w.code)
        append(ws, [info.title if info else w.code, w.message, info.explanation if info else ""])
        for col in (2, 3):
            ws.cell(ws.max_row, col).alignment = Alignment(wrap_text=True, vertical="top")
        ws.cell(ws.max_row, 1).alignment = Alignment(wrap_text=True, vertical="top")
    ws.column_dimensions["A"].width = 34
    ws.column_dimensions["B"].width = 80
    ws.column_dimensions["C"].width = 80


def _write_images(ws, images) -> None:
    """Each diagram under its title, one below the other (rows of the default 20 px height)."""
    from openpyxl.drawing.image import Image as XLImage

    row = 1
    for title, png, why in images:
        ws.cell(row, 1, excel_text(title)).font = Font(bold=True, size=12)
        row += 1
        if png is None:
            ws.cell(row, 1, excel_text(why))
            row += 2
            continue
        img = XLImage(io.BytesIO(png))
        scale = min(1.0, 900 / img.width)            # at most 900 px wide on the sheet
        img.width, img.height = int(img.width * scale), int(img.height * scale)
        ws.add_image(img, f"A{row}")
        row += int(math.ceil(img.height / 20)) + 2
    ws.column_dimensions["A"].width = 20


def excel_text(text) -> str:
    """Text from a case as an Excel cell: :func:`workbench.sheets.neutralise`, then the control
    characters a workbook cannot hold shown as U+FFFD, cut at :data:`EXCEL_CELL_CHARS`.

    >>> print(excel_text("=cmd|' /C calc'!A0"), excel_text("bell\x07"), len(excel_text("x" * 40_000)))
    '=cmd|' /C calc'!A0 bell� 32767
    """
    text = ILLEGAL_CHARACTERS_RE.sub("\ufffd", neutralise(text))
    return text if len(text) <= EXCEL_CELL_CHARS else text[:EXCEL_CELL_CHARS - 1] + "\u2026"


def append(ws, values) -> None:
    """``ws.append(values)`` with every text cell through :func:`excel_text` (numbers stay numbers)."""
    ws.append([excel_text(v) if isinstance(v, str) else v for v in values])


def _write_table(ws, table: Table) -> None:
    append(ws, [table.title])
    ws.cell(1, 1).font = Font(bold=True, size=12)
    if table.caption:
        append(ws, [table.caption])
        ws.cell(ws.max_row, 1).alignment = Alignment(wrap_text=False)
    append(ws, [])
    append(ws, ["Quantity", *table.columns, "Unit"])
    header = ws.max_row
    _bold_row(ws, header)
    flagged = table.flagged if isinstance(table, CompareTable) else ()
    for k, (row, values) in enumerate(zip(table.rows, denoised(table))):
        blank = row.blank or (False,) * len(values)
        cells = ["\u2014" if b else v for v, b in zip(values, blank)]
        append(ws, [row.label, *cells, row.unit])
        r = ws.max_row
        for j, fmt in enumerate(row.fmts):
            cell = ws.cell(r, 2 + j)
            if isinstance(cell.value, float):
                cell.number_format = excel_format(fmt)
                if not math.isfinite(cell.value):
                    cell.value = "n/a"
        if k < len(flagged) and flagged[k]:
            ws.cell(r, 1 + len(table.columns)).fill = _HIGHLIGHT_FILL
    ws.column_dimensions["A"].width = max(12, min(60, max((len(r.label) for r in table.rows), default=10) + 2))
    for j, col in enumerate(table.columns):
        ws.column_dimensions[get_column_letter(2 + j)].width = max(12, len(col) + 2)
    ws.column_dimensions[get_column_letter(2 + len(table.columns))].width = 12
    ws.freeze_panes = ws.cell(header + 1, 2)


def _bold_row(ws, r: int) -> None:
    for cell in ws[r]:
        cell.font = Font(bold=True)
