"""Text from cases is data in every export (issue 7.5): no formula in Excel, none in CSV.

A case name ``=HYPERLINK("http://evil.example/?leak="&A1,"Click")`` or a vehicle name
``=cmd|' /C calc'!A0`` became a formula cell of the workbook (Inputs sheet, results headers) and
a verbatim CSV header, and it arrives by a shared link. Every text cell and header now starts with
a single quote when it starts with ``= + - @``, tab or CR (the OWASP CSV-injection rule); numbers stay
numbers (a negative impulse is still a number), and file names keep to letters, digits and ``._-``.
The workbooks are read back with openpyxl, the CSV files with the csv module.
"""

from __future__ import annotations

import copy
import csv
import io
import re

import openpyxl
from hypothesis import given
from hypothesis import strategies as st

from crashcalc import case as cs
from tests.helpers import EXAMPLES, examples
from workbench import export, sheets

#: The OWASP CSV-injection list, written here again: the test does not take the module's word for it.
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")

#: The issue's payloads, and the other OWASP starts.
PAYLOADS = [
    '=HYPERLINK("http://evil.example/?leak="&A1,"Click")',
    "=cmd|' /C calc'!A0",
    "+1+cmd|' /C calc'!A0",
    "-2+3+cmd|' /C calc'!A0",
    "@SUM(1+9)*cmd|' /C calc'!A0",
    "\t=1+1",
    "\r=1+1",
    '=1+1,"=2+2"\n=3+3',
]


def hostile(name: str, payloads=PAYLOADS) -> dict:
    """An example case with a payload as its name, its notes and each vehicle's name."""
    case = copy.deepcopy(cs.load(EXAMPLES / f"{name}.json"))
    case["name"], case["notes"] = payloads[0], payloads[-1]
    for k, veh in enumerate(case["vehicles"]):
        veh["name"] = payloads[1 + k]
    return case


def tables_of(case: dict):
    res = cs.run(cs.prepare(case))
    if case["method"] == "colm":
        return res, sheets.colm_tables(res, case)
    return res, sheets.pim_tables(res, case)


def safe_text(text: str) -> bool:
    return not text.startswith(FORMULA_STARTS)


def assert_no_formula_in(data: bytes) -> list:
    """Every cell of the workbook: no formula, no text that a spreadsheet would run; the cells."""
    wb = openpyxl.load_workbook(io.BytesIO(data))
    cells = [c for ws in wb.worksheets for row in ws.iter_rows() for c in row if c.value is not None]
    assert cells
    for c in cells:
        assert c.data_type != "f", (c.parent.title, c.coordinate, c.value)
        if isinstance(c.value, str):
            assert safe_text(c.value), (c.parent.title, c.coordinate, c.value)
    return cells


def test_issue_payloads_in_the_workbook_are_text_with_a_quote_in_front():
    case = hostile("colm_example1_continued")
    res, tables = tables_of(case)
    cells = assert_no_formula_in(export.workbook_bytes(case, tables, res.warnings))
    texts = {c.value for c in cells if isinstance(c.value, str)}
    assert "'" + PAYLOADS[0] in texts                     # the case name (Case sheet)
    assert "'" + PAYLOADS[1] in texts and "'" + PAYLOADS[2] in texts     # vehicle names: inputs and headers
    assert "'" + PAYLOADS[-1] in texts                    # the notes
    wb = openpyxl.load_workbook(io.BytesIO(export.workbook_bytes(case, tables, res.warnings)))
    ws = wb["Post-impact"]
    header = next(r for r in ws.iter_rows(values_only=True) if r[0] == "Quantity")
    assert header == ("Quantity", "'" + PAYLOADS[1], "'" + PAYLOADS[2], "Unit")


def test_numbers_stay_numbers_negative_ones_too():
    case = hostile("pim_example2")
    res, tables = tables_of(case)
    wb = openpyxl.load_workbook(io.BytesIO(export.workbook_bytes(case, tables, res.warnings)))
    inputs = {r[0]: r for r in wb["Inputs"].iter_rows(values_only=True) if r and r[0]}
    assert inputs["Angle \u03c6 to C"][1:3] == (0, 159.4) and inputs["Restitution e"][1] == 0.0
    values = [c.value for ws in wb.worksheets[1:] for row in ws.iter_rows() for c in row[1:]
              if isinstance(c.value, (int, float))]
    assert any(v < 0 for v in values)                     # lever arm d_a = -6.459, P_t, ...
    ws = wb["Constants"]
    row = next(r for r in ws.iter_rows() if r[0].value == "da")
    assert row[1].data_type == "n" and row[1].value == float(res.lever_arms.a)


def test_compare_workbook_with_two_input_sections_is_safe():
    colm_case, pim_case = hostile("colm_example1_continued"), hostile("pim_example1", PAYLOADS[3:] + PAYLOADS[:3])
    colm, pim = cs.run(cs.prepare(colm_case)), cs.run(cs.prepare(pim_case))
    data = export.workbook_bytes(colm_case, [sheets.compare_table(colm, pim)], (*colm.warnings, *pim.warnings),
                                 inputs=[(PAYLOADS[0], colm_case), (PAYLOADS[4], pim_case)])
    texts = {c.value for c in assert_no_formula_in(data) if isinstance(c.value, str)}
    assert {"'" + PAYLOADS[0], "'" + PAYLOADS[4]} <= texts


def read_csv(text: str) -> list[list[str]]:
    return list(csv.reader(io.StringIO(text)))


def test_issue_payloads_in_every_csv_are_text_with_a_quote_in_front():
    for name in ("colm_example1", "pim_example2"):
        case = hostile(name)
        res, tables = tables_of(case)
        for table in tables:
            rows = read_csv(table.to_csv())
            assert rows[0] == ["Quantity", "Unit", *("'" * c.startswith(FORMULA_STARTS) + c for c in table.columns)]
            assert all(safe_text(cell) for row in rows for cell in row if not number(cell)), rows
        speeds = read_csv(next(t for t in tables if t.columns != ("Value",)).to_csv())
        assert speeds[0][2:] == ["'" + PAYLOADS[1], "'" + PAYLOADS[2]]
        downloaded = read_csv(export.csv_text(case, tables[0]))      # the file a user gets: comments first
        assert downloaded[0] == ["# Case: '" + PAYLOADS[0]] or downloaded[0][0].startswith("# Case: ")
        assert all(safe_text(cell) for row in downloaded for cell in row if not number(cell)), downloaded[:6]


def number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def test_csv_numbers_stay_full_precision_numbers():
    case = hostile("pim_example2")
    res, tables = tables_of(case)
    constants = next(t for t in tables if t.key == "constants")
    rows = {r[0]: r for r in read_csv(constants.to_csv())}
    assert float(rows["da"][2]) == float(res.lever_arms.a) < 0 and rows["da"][2] == repr(float(res.lever_arms.a))


def test_file_names_of_payloads_are_safe():
    for payload in PAYLOADS + ["../../etc/passwd", ".hidden", "-rf", "~/x", "a\x00b", "\u202etxt.exe"]:
        case = {"name": payload}
        for name in (export.xlsx_name(case), export.csv_name(case, sheets.Table("energy", "Energy", (), ()))):
            assert re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._-]*\.(xlsx|csv)", name), (payload, name)


def test_control_characters_and_huge_notes_make_a_workbook_excel_opens():
    """openpyxl refuses control characters (a name "\\x07" was an IllegalCharacterError on download)
    and Excel holds at most 32,767 characters a cell (notes may be 1 MiB)."""
    case = hostile("colm_example1", ["bell\x07 \x00 nul", "\x1b[31mred", "-\x0b", "x" * (cs.MAX_CASE_BYTES // 2)])
    res, tables = tables_of(case)
    cells = assert_no_formula_in(export.workbook_bytes(case, tables, res.warnings))
    texts = [c.value for c in cells if isinstance(c.value, str)]
    assert "bell\ufffd \ufffd nul" in texts and "'-" in texts    # a name's trailing \x0b is stripped
    assert max(len(t) for t in texts) == export.EXCEL_CELL_CHARS


TEXT = st.text(st.characters(codec="utf-8"), max_size=40) | st.sampled_from(PAYLOADS) | st.builds(
    lambda a, b: a + b, st.sampled_from(list(FORMULA_STARTS) + ["'", '"', ",", "\n"]), st.text(max_size=10))


@examples(0.2)
@given(case_name=TEXT, notes=TEXT, v1=TEXT, v2=TEXT, method=st.sampled_from(["colm_example1", "pim_example2"]))
def test_any_text_from_a_case_is_data_in_the_workbook_and_in_csv(case_name, notes, v1, v2, method):
    case = hostile(method, [case_name, v1, v2, notes])
    if not cs.check(case).ok:           # text the case reader refuses (a lone surrogate) never gets here
        return
    res, tables = tables_of(case)
    assert_no_formula_in(export.workbook_bytes(case, tables, res.warnings))
    for table in tables[:2]:
        rows = read_csv(table.to_csv())
        assert len({len(r) for r in rows}) == 1           # the cells stay in their columns
        assert all(safe_text(cell) for row in rows for cell in row if not number(cell))
        downloaded = read_csv(export.csv_text(case, table))
        assert len(downloaded) == export.CSV_COMMENT_LINES + len(rows)     # no comment runs onto two lines
        assert all(safe_text(cell) for row in downloaded for cell in row if not number(cell))


def test_a_carriage_return_in_a_name_stays_in_its_cell():
    """Python's csv writer leaves a field with a lone \\r unquoted, and a reader ends the row there (a
    vehicle named "0\\r0" split the header in two); it is written as a line break, inside quotes."""
    case = hostile("colm_example1", ["", "", "0\r0", ""])
    res, tables = tables_of(case)
    rows = read_csv(tables[0].to_csv())
    assert len({len(r) for r in rows}) == 1
    assert rows[0][-1] == "0\n0"
    assert '"0\n0"' in tables[0].to_csv()


def test_scenario_csv_names_are_data():
    """The Scenarios tables' columns are the cases' names: a formula there is text in the CSV too."""
    from workbench import scenarios

    drafts = [hostile("colm_example1", [PAYLOADS[0], "a", "b", ""]), hostile("colm_example1", ["x\ry", "a", "b", ""])]
    drafts[1]["vehicles"][0]["drag_factor"] = 0.65
    results = [cs.run(cs.prepare(d)) for d in drafts]
    for table in (scenarios.input_table(drafts, "US"), scenarios.result_table("colm", results, drafts)):
        rows = read_csv(table.to_csv())
        assert len({len(r) for r in rows}) == 1
        assert rows[0][2:] == ["'" + PAYLOADS[0], "x\ny"]
        assert all(safe_text(cell) for row in rows for cell in row if not number(cell)), rows
