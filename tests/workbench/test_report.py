"""workbench.report: the case report as a PDF, read back with pypdf (text, pages, vector diagrams)."""

from __future__ import annotations

import functools
import io
import json
import re
import subprocess
import sys

import pypdf
import pytest
from hypothesis import given
from hypothesis import strategies as st

import crashcalc
from crashcalc import case as cs
from crashcalc.checks import CHECKS, CollisionError
from crashcalc.validation import InputError
from tests.article import FIG3, FIG3_SCI, FIG10, TABLE1
from tests.helpers import EXAMPLES, ROOT, examples, matches_printed
from workbench import methods, report, sheets

DATE = "2025-01-31"
COMMIT = "0123456789ab"
NAMES = sorted(p.stem for p in EXAMPLES.glob("*.json"))
#: Sheet cells that are inputs (shown in the inputs table at full precision, not at the sheet's).
PIM_INPUTS = {"mass.0", "mass.1", "yaw_inertia.0", "yaw_inertia.1", "impact_distance.0", "impact_distance.1",
              "impact_angle.0", "impact_angle.1", "heading.1"}


def load(name: str, units: str = "US") -> dict:
    case = cs.load(EXAMPLES / f"{name}.json")
    return case if units == "US" else cs.convert_case(case, units)


@functools.cache
def data_of(name: str, units: str = "US", paper: str = "a4", pim: str | None = None) -> dict:
    """The report document of an example (cached, as :func:`built`)."""
    other = load(pim, units) if pim else None
    return report.report_data(load(name, units), other, date=DATE, paper=paper, commit=COMMIT)


@functools.cache
def built(name: str, units: str = "US", paper: str = "a4", pim: str | None = None) -> bytes:
    """The report of an example (cached: every test reads the same PDF), typeset without a Typst warning."""
    return report.typeset(data_of(name, units, paper, pim), strict=True)


@functools.cache
def pages_text(pdf: bytes) -> tuple[str, ...]:
    """Each page's text, whitespace collapsed. Typst's text layer repeats a letter that carries a combining
    mark (m + U+0304 reads back "mm̄"); the glyphs printed are right, so the duplicate is dropped."""
    texts = [p.extract_text() for p in pypdf.PdfReader(io.BytesIO(pdf)).pages]
    return tuple(re.sub(r"(\w)(?=\1\u0304)", "", " ".join(t.split())) for t in texts)


def flat(text: str) -> str:
    return " ".join(text.split())


def squeezed(text: str) -> str:
    """Text with no white space at all: a note compared across the line breaks the PDF's layout makes
    (pypdf reads a URL broken over two lines with a space in it)."""
    return "".join(text.split())


def row_lines(table: sheets.Table) -> list[str]:
    """Each row of a results table as the PDF's text has it: the shown cells in order, empty ones left out."""
    return [" ".join(str(c) for c in row if str(c)) for row in table.display().itertuples(index=False)]


def solved_tables(name: str, units: str = "US", pim: str | None = None):
    solved = report.solve(load(name, units), load(pim, units) if pim else None)
    return solved, report.tables_of(solved)


# ------------------------------------------------------------------ every example --

@pytest.mark.parametrize("name", NAMES)
def test_report_of_every_example_holds_the_page(name):
    pdf = built(name)
    pages = pages_text(pdf)
    text = " ".join(pages)
    case = load(name)
    solved, tables = solved_tables(name)
    assert pdf.startswith(b"%PDF-") and len(pages) > 0
    for needed in (report.TITLE, case["name"], DATE, f"crashcalc {crashcalc.__version__}", f"commit {COMMIT}",
                   f"Page 1 of {len(pages)}", methods.METHODS[solved.page].title):
        assert flat(needed) in text, needed
    assert squeezed(case["notes"]) in squeezed(text)           # a line may break inside a long URL
    for table in tables:
        assert flat(table.title) in text, table.title
        for line in row_lines(table):          # every row whole, on one page: no row breaks across pages
            assert any(line in page for page in pages), line
    for part in solved.results.values():
        for w in part.warnings:
            assert flat(CHECKS[w.code].title) in text and flat(w.message) in text
            assert flat(CHECKS[w.code].explanation) in text
    for ref in ("Vehicle Accident Analysis and Reconstruction Methods", "Mechanical Impact Dynamics",
                "PDOF, Principal Direction of Force", "Can we do better?"):
        assert ref in text, ref


@pytest.mark.parametrize("name", NAMES)
def test_report_header_names_the_case_and_date_on_every_later_page(name):
    pages = pages_text(built(name))
    for k, page in enumerate(pages[1:], start=2):
        assert page.startswith(f"{load(name)['name']} {DATE}"), k
        assert f"Page {k} of {len(pages)}" in page


@pytest.mark.parametrize("name", NAMES)
def test_report_inputs_have_labels_and_units(name):
    text = " ".join(pages_text(built(name)))
    case = load(name)
    assert "Collision and impact" in text and "Vehicles" in text
    gamma = case.get("crush_angle")
    assert f"Crush angle Γ {report.typed(gamma) if gamma is not None else '0 (default)'} deg crush_angle" in text
    veh, other = case["vehicles"]

    def cells(key):                        # both vehicles' cells as the report prints them
        return " ".join(report.typed(v[key]) if key in v else sheets.DASH for v in (veh, other))

    if "weight" in veh:
        assert f"Weight W {cells('weight')} lb weight" in text
    if "drag_factor" in veh:
        # typed precision: 0.5640148, not the 0.56 the results table shows
        assert f"Drag factor f {report.typed(veh['drag_factor'])} " in text
    if "yaw_inertia" in veh:
        unit = sheets.unit_text("inertia", case.get("units") or "US")
        assert f"Yaw inertia I {cells('yaw_inertia')} {unit} yaw_inertia" in text


# ------------------------------------------------------------- the article's numbers --

def test_brach2007_fig10_report_shows_every_printed_result():
    pages = pages_text(built("pim_example2"))
    _, tables = solved_tables("pim_example2")
    missing = []
    for path, printed in FIG10.items():
        if path in PIM_INPUTS:
            continue
        (table,) = [t for t in tables if t.locate(path) is not None][:1]
        k, column = table.locate(path)
        if table.text(path, column) != printed:
            missing.append(f"{path}: table shows {table.text(path, column)}, article prints {printed}")
        if not any(row_lines(table)[k] in page for page in pages):
            missing.append(f"{path}: row {row_lines(table)[k]!r} not in the PDF")
    assert not missing
    text = " ".join(pages)
    for line in ("Ω yaw rate (CCW +) 265.88 323.30 deg/s", "Loss (total) 68,256.7 19.1 ft-lb",
                 "Critical impulse ratio μ0 -1.041", "Impulse ratio μ -1.041", "q 0.411"):
        assert line in text, line


def test_brach2007_fig3_report_shows_every_printed_value():
    pages = pages_text(built("colm_example1_continued"))
    _, tables = solved_tables("colm_example1_continued")
    bad = []
    for path, printed in {**FIG3, **FIG3_SCI}.items():
        (table,) = [t for t in tables if t.locate(path) is not None][:1]
        k, column = table.locate(path)
        if table.text(path, column) != printed or not any(row_lines(table)[k] in p for p in pages):
            bad.append(path)
    assert not bad
    assert "Loss 178,065.6 ft-lb" in " ".join(pages)


@pytest.mark.parametrize("pim, column", [("pim_example1", "pim1"), ("pim_example2", "pim2")])
def test_brach2007_table1_report_in_the_compare_pages_as_entered_mode(pim, column):
    pages = pages_text(built("colm_example1_continued", pim=pim))
    text = " ".join(pages)
    _, (table,) = solved_tables("colm_example1_continued", pim=pim)
    for path, printed in TABLE1[column].items():
        shown = table.text(path, sheets.COMPARE_COLUMNS[1])
        assert matches_printed(float(shown.replace(",", "")), printed), path
    for line in row_lines(table):
        assert any(line in p for p in pages), line
    assert report.COMPARE_MODES["sheet"] in text
    assert "COLM sheet (Example 1 continued): Vehicles" in text and f"PIM sheet ({load(pim)['name']}): Vehicles" in text


def test_brach2007_table1_report_of_the_compare_case():
    text = " ".join(pages_text(built("compare_example2")))
    assert report.COMPARE_MODES["colm"] in text
    assert "Ω1 (final yaw rate) — 265.8 — deg/s" in text      # COLM has no yaw: a dash, as on the page
    assert "COLM: Impulse ratio beyond critical" in text and "PIM: Significant rotation" in text


# ----------------------------------------------------------------------- diagrams --

def _xobjects(resources, seen=None) -> list:
    """Every XObject reachable from a resources dictionary (forms nest their own)."""
    seen = set() if seen is None else seen
    out = []
    xobjects = (resources or {}).get("/XObject") or {}
    for ref in xobjects.values():
        obj = ref.get_object()
        if id(obj) in seen:
            continue
        seen.add(id(obj))
        out.append(obj)
        if obj.get("/Subtype") == "/Form":
            out += _xobjects(obj.get("/Resources"), seen)
    return out


_PATH_OPS = {b"m", b"l", b"c", b"v", b"y", b"re"}


def operators(reader, page) -> list[bytes]:
    """The operators of a page's content and of the forms it draws."""
    from pypdf.generic import ContentStream

    streams = [page.get_contents()] + [o for o in _xobjects(page.get("/Resources")) if o.get("/Subtype") == "/Form"]
    return [op for s in streams if s is not None for _, op in ContentStream(s, reader).operations]


@pytest.mark.parametrize("name", NAMES)
def test_report_diagrams_are_vector_graphics(name):
    pdf = built(name)
    reader = pypdf.PdfReader(io.BytesIO(pdf))
    subtypes = {str(o.get("/Subtype")) for p in reader.pages for o in _xobjects(p.get("/Resources"))}
    assert "/Image" not in subtypes                     # nothing rasterized anywhere in the report
    assert not any(b"BI" in operators(reader, p) for p in reader.pages)     # nor inline
    page = report.solve(load(name)).page
    titles = [title for title, _, _ in report.FIGURES[page]]
    texts = pages_text(pdf)
    start = next(k for k, t in enumerate(texts) if " Diagrams " in t)    # the section's first page
    for title in titles:
        k = next(k for k in range(start, len(texts)) if title in texts[k].split(" Diagrams ", 1)[-1])
        paths = sum(op in _PATH_OPS for op in operators(reader, reader.pages[k]))
        assert paths > 100, title                       # the drawing itself, not a picture of it


@pytest.mark.parametrize("name", NAMES)
def test_report_diagram_text_is_text_in_the_pdf(name):
    """The diagrams' labels and legends are text in the PDF (searchable), as the figure says them."""
    from workbench import plots

    text = " ".join(pages_text(built(name))).split(" Diagrams ", 1)[1]
    solved = report.solve(load(name))
    for title, kind, parts in report.FIGURES[solved.page]:
        fig = report.draw(kind, [solved.results[p] for p in parts], sheets.dims_of(solved.case),
                          sheets.vehicle_names(solved.case), solved.system)
        for section in plots.legend_key(fig):
            for _, entry in section["entries"]:
                assert flat(entry) in text, (title, entry)
        plots.close(fig)


def test_brach2007_fig10_diagrams_show_the_pdofs():
    text = " ".join(pages_text(built("pim_example2"))).split(" Diagrams ", 1)[1]
    for piece in ("PDOF 46.1°", "PDOF -43.9°", "1,428 lb-s", "0.0 → 265.9 deg/s", "0.0 → 323.3 deg/s"):
        assert piece in text, piece


def test_report_draws_every_diagram_of_the_page():
    import workbench.diagrams as diagrams      # the page's list (imports Streamlit: tests only)

    for page, figures in report.FIGURES.items():
        assert [(t, k) for t, k, _ in figures] == [(t, k) for t, k, _ in diagrams.DIAGRAMS[page].values()]
    for name in NAMES:
        data = data_of(name)
        assert len(data["figures"]) == len(report.FIGURES[report.solve(load(name)).page])
        assert all(f["svg"].startswith("<?xml") and not f["error"] for f in data["figures"]), name


def test_report_diagram_text_is_literal():
    """matplotlib would typeset $...$ in a vehicle name as math; the report's figures print it as typed."""
    case = load("pim_example2")
    case["vehicles"][0]["name"] = r"$\alpha$ car"
    solved = report.solve(case)
    fig = report.literal_text(report.draw("configuration", [solved.results["pim"]], sheets.dims_of(case),
                                          sheets.vehicle_names(case), "US"))
    texts = [t for t in fig.findobj(lambda a: hasattr(a, "get_parse_math"))]
    assert texts and not any(t.get_parse_math() for t in texts)
    assert any(r"$\alpha$ car" in t.get_text() for t in texts)


# ------------------------------------------------------------------ hostile text --

HOSTILE_NAME = '=HYPERLINK("http://evil.example/x","click") #panic("name")'
HOSTILE_NOTES = ('#pagebreak() #pagebreak() #panic("boom") $x^2$ #set page(fill: red) ] ) } [ '
                 '<para fontSize="40">big</para> <b>bold</b> @label <lbl> // not a comment /* nor this */ '
                 '`raw` *strong* _emph_ #read("/etc/passwd") #image("x.png") \\ #{1 + 1}\n= not a heading')


def test_report_prints_hostile_text_as_text():
    plain_case = load("pim_example2")
    case = json.loads(json.dumps(plain_case))
    case["name"], case["notes"] = HOSTILE_NAME, HOSTILE_NOTES
    case["vehicles"][1]["name"] = '</para> #strong[V2] $y$'
    pdf = report.typeset(report.report_data(case, date=DATE, commit=COMMIT), strict=True)
    pages = pages_text(pdf)
    text = " ".join(pages)
    assert len(pages) == len(pages_text(built("pim_example2")))      # no #pagebreak() ran
    squeezed = "".join(text.split())                  # a line may break inside a piece (after "/", say)
    for piece in (HOSTILE_NAME, *HOSTILE_NOTES.split("\n"), "</para> #strong[V2] $y$"):
        assert "".join(piece.split()) in squeezed, piece
    assert pages[1].startswith(flat(HOSTILE_NAME))                   # the header too
    meta = pypdf.PdfReader(io.BytesIO(pdf)).metadata
    assert meta.title.startswith(HOSTILE_NAME)


@examples(0.05)
@given(name=st.text(st.characters(codec="utf-8"), min_size=1, max_size=80),
       notes=st.text(st.characters(codec="utf-8"), max_size=300))
def test_report_typesets_any_text(name, notes):
    """Any name and notes typeset (no markup is read from them) and print as their characters."""
    data = dict(_base_data())
    clean_name = report.plain_text(name).strip() or "Unnamed case"
    data.update(name=clean_name, header_name=clean_name[:70], facts=[["Case", report.breakable(clean_name)]],
                notes=report._paragraphs(notes))
    text = "".join("".join(pages_text(report.typeset(data))).split()).replace("\u200b", "")
    printable = "".join(ch for ch in clean_name if ch.isalnum())
    assert "".join(printable.split()) in re.sub(r"\W", "", text) or not printable.isascii()


@functools.cache
def _base_data() -> dict:
    data = report.report_data(load("colm_example1"), date=DATE, commit=COMMIT)
    return {**data, "figures": [], "method": {**data["method"], "equations": []}}


def test_report_breaks_long_words():
    text = "x" * 200
    assert max(len(w) for w in report.breakable(text).split("\u200b")) <= 16
    assert report.breakable(text).replace("\u200b", "") == text
    assert report.plain_text("a\x00b\x1bc\r\nd") == "a b c\nd"


# ------------------------------------------------------------------ text too long to print (issue 15) --

def huge_text_case() -> dict:
    """Issue 15: Example 2 with 20,000-character vehicle names (it took Typst 40 s and made a 1.4 MB PDF
    pypdf could not read), a 20,000-character name and 100,000 characters of notes, none with a space."""
    case = load("pim_example2")
    case["vehicles"][0]["name"] = "W" * 20_000
    case["vehicles"][1]["name"] = "Veh 2 " + "B" * 19_994
    case["name"] = "Case " + "N" * 19_995
    case["notes"] = "x" * 100_000
    return case


@functools.cache
def huge_report() -> bytes:
    return report.typeset(report.report_data(huge_text_case(), date=DATE, commit=COMMIT), strict=True)


def test_report_cuts_every_long_text_field_with_a_visible_mark():
    pages = pages_text(huge_report())                 # pypdf reads every page (it gave up on one before)
    text = squeezed(" ".join(pages)).replace("\u200b", "")
    limits = report.TEXT_LIMITS
    for start, size, limit in (("W", 20_000, limits["vehicle name"]),
                               ("Veh2" + "B" * 20, 20_000, limits["vehicle name"]),
                               ("Case" + "N" * 20, 20_000, limits["name"]), ("x" * 40, 100_000, limits["notes"])):
        assert start in text, start
        assert f"(cut:{size - limit:,}characters)" in text, (start, size - limit)
    assert "W" * (limits["vehicle name"] + 1) not in text and "x" * (limits["notes"] + 1) not in text
    assert len(huge_report()) < 2 * len(built("pim_example2"))
    assert len(pages) <= len(pages_text(built("pim_example2"))) + 12


def test_a_long_unbroken_text_wraps_inside_the_right_margin():
    """No line runs into the right margin: rendered pages are blank beyond the text width (2 cm margins),
    whatever the case's names and notes."""
    import typst
    from PIL import Image

    data = report.report_data(huge_text_case(), date=DATE, commit=COMMIT)
    ppi = 36
    pages = typst.compile(report.TEMPLATE.read_bytes(), format="png", ppi=ppi, font_paths=report._fonts(),
                          ignore_system_fonts=True, sys_inputs={"data": json.dumps(data)},
                          root=str(report.TEMPLATE.parent))
    for k, png in enumerate(pages):
        image = Image.open(io.BytesIO(png)).convert("L")
        margin = int((2.0 - 0.1) / 2.54 * ppi)             # the right margin, less a rendering pixel
        band = image.crop((image.width - margin, 0, image.width, image.height))
        assert band.getextrema()[0] > 250, f"page {k + 1}: something is printed in the right margin"


def test_report_cut_marks_what_it_cuts():
    assert report.cut("Veh 1 (eastbound)", 60) == "Veh 1 (eastbound)"
    assert report.cut("x" * 61, 60) == "x" * 60 + "\u2026 (cut: 1 characters)"
    assert report.cut("a b " + "c" * 30, 4) == "a b\u2026 (cut: 30 characters)"          # no space before the mark
    case = huge_text_case()
    shown = report.printable_case(case)
    assert shown["vehicles"][0]["name"].startswith("W" * 60 + "\u2026 (cut: 19,940 characters)")
    assert shown["vehicles"][1]["mass"] == case["vehicles"][1]["mass"] and case["name"].startswith("Case NNN")
    assert len(case["name"]) == 20_000                                               # the case itself is left
    assert report.printable_case(load("pim_example2")) == load("pim_example2")      # short text is not cut
    for odd in (None, [], {"vehicles": "x"}, {"vehicles": [None, {"name": 3}]}, {"name": 5}):
        assert report.printable_case(odd) == odd                                   # validation says why


def test_long_vehicle_names_wrap_in_the_table_headers_and_legends():
    data = report.report_data(huge_text_case(), date=DATE, commit=COMMIT)
    for table in data["inputs"] + data["tables"]:
        assert all(len(line) <= report.COLUMN_CHARS for c in table["columns"] for line in c.split("\n")), table["title"]
    assert report.wrapped("Veh 1 (eastbound)", 24) == "Veh 1 (eastbound)"
    assert report.wrapped("2015 Ford F-150 SuperCrew, white", 24) == "2015 Ford F-150\nSuperCrew, white"
    assert [len(x) for x in report.wrapped("A" * 60, 24).split("\n")] == [24, 24, 12]
    assert data["header_name"].replace("\u200b", "") == "Case " + "N" * 64 + "\u2026"


# ----------------------------------------------------------------- units, paper --

@pytest.mark.parametrize("name", ["colm_example1_continued", "pim_example2", "compare_example1"])
def test_report_in_si_units(name):
    pages = pages_text(built(name, "SI"))
    text = " ".join(pages)
    _, tables = solved_tables(name, "SI")
    assert "SI: m, kg, s" in text
    for table in tables:
        for line in row_lines(table):
            assert any(line in p for p in pages), line
    units = {r.unit for t in tables for r in t.rows}
    assert {"m/s", "J"} <= units and not units & {"ft/s", "mph", "ft-lb", "lb-s"}
    assert "Mass m" in text and " kg mass" in text


@pytest.mark.parametrize("paper, size", [("a4", (595.28, 841.89)), ("letter", (612.0, 792.0))])
def test_report_paper_sizes(paper, size):
    for name in ("pim_example2", "compare_example2"):
        reader = pypdf.PdfReader(io.BytesIO(built(name, paper=paper)))
        for page in reader.pages:
            assert (float(page.mediabox.width), float(page.mediabox.height)) == pytest.approx(size, abs=0.1)
        assert "Page 1 of" in pages_text(built(name, paper=paper))[0]


def test_report_without_notes_or_name():
    case = load("pim_example1")
    del case["notes"], case["name"]
    text = " ".join(pages_text(report.report_pdf(case, date=DATE, commit=COMMIT)))
    assert "The case has no notes." in text and "Unnamed case" in text


def test_report_defaults_shown():
    text = " ".join(pages_text(built("colm_example1")))
    assert "Gravity g 32.174 (standard gravity) ft/s² g" in text
    assert "Rotation, separation to rest 0 (default) 0 (default) deg rotation" in text


# ----------------------------------------------------------------- refusals --

def test_report_refuses_a_bad_case_naming_the_field():
    case = load("colm_example1")
    case["vehicles"][1]["drag_factor"] = 0
    with pytest.raises(InputError, match=r"^vehicles\.1\.drag_factor: must be in \(0, 2\]"):
        report.report_pdf(case)


def test_report_refuses_what_no_sheet_shows():
    case = {"method": "point_mass", "restitution": 0.2, "vehicles": [
        {"mass": 80, "velocity": [60, 0]}, {"mass": 80, "velocity": [0, 0]}]}
    with pytest.raises(InputError, match="^method: a report shows a sheet"):
        report.report_pdf(case)
    with pytest.raises(InputError, match="^paper: must be one of a4, letter"):
        report.report_pdf(load("colm_example1"), paper="A3")
    with pytest.raises(InputError, match="^date: must be a date as YYYY-MM-DD"):
        report.report_pdf(load("colm_example1"), date="31/01/2025")


def test_report_refuses_mismatched_compare_sheets():
    with pytest.raises(InputError, match="^method: with a PIM sheet's case the first case must be method colm"):
        report.report_pdf(load("pim_example1"), load("pim_example2"))
    with pytest.raises(InputError, match="^method: the PIM sheet's case must be method pim"):
        report.report_pdf(load("colm_example1"), load("colm_example1"))
    with pytest.raises(InputError, match="^units: the COLM and PIM cases must use one unit system"):
        report.report_pdf(load("colm_example1"), load("pim_example1", "SI"))


def test_report_refuses_a_collision_that_is_not_one():
    case = load("pim_example1")
    case["vehicles"][0]["velocity"] = [-61.9, 0.0]          # moving apart: the vehicles do not close at C
    with pytest.raises(CollisionError) as err:
        report.report_pdf(case)
    assert err.value.code == "not_closing"


# ---------------------------------------------------------------- provenance --

def test_report_commit_from_git_or_variable_or_unknown(monkeypatch, tmp_path):
    report.source_commit.cache_clear()
    try:
        head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short=12", "HEAD"], capture_output=True,
                              text=True).stdout.strip()
        assert report.source_commit().startswith(head) and len(head) == 12
        report.source_commit.cache_clear()
        monkeypatch.setenv(report.COMMIT_VARIABLE, "v1.2 build 7\x1b")
        assert report.source_commit() == "v1.2 build 7 "
        report.source_commit.cache_clear()
        monkeypatch.delenv(report.COMMIT_VARIABLE)
        monkeypatch.setattr(report, "ROOT", tmp_path)        # not a checkout: no commit to tell
        assert report.source_commit() == "unknown"
        report.source_commit.cache_clear()
        monkeypatch.setenv("PATH", str(tmp_path))            # no git at all
        assert report.source_commit() == "unknown"
    finally:
        report.source_commit.cache_clear()
    assert report.software_text("unknown") == f"crashcalc {crashcalc.__version__}, commit unknown"


def test_report_is_reproducible():
    a = report.report_pdf(load("colm_example1"), date=DATE, commit=COMMIT)
    assert a == built("colm_example1")
    assert pypdf.PdfReader(io.BytesIO(a)).metadata.creation_date.date().isoformat() == DATE


# ------------------------------------------------------------------ equations --

def test_every_equation_of_the_methods_translates():
    for _, rows in methods.EQUATION_GROUPS.values():
        for number, tex, _ in rows:
            out = report.typst_math(tex)
            assert out and not set(out) & set("#$\\@<>&;"), (number, out)
    text = " ".join(pages_text(built("compare_example1")))
    for k in range(1, 34):                                    # Eq 1-33 all numbered in the compare report
        assert re.search(rf"\((?:\d+, )?{k}(?:, \d+)?\)", text), k


@pytest.mark.parametrize("tex, out", [
    (r"\frac{a}{b}", "frac(a, b)"), (r"\sqrt{2 g f_i d_i}", "sqrt(2 g f_i d_i)"),
    (r"v_{rn}", "v_(r n)"), (r"\tan^{-1}(x)", "tan^(- 1) ( x )"), (r"\Delta V_{EDR}", "Delta V_(E D R)"),
    (r"\mathrm{wrap}_{180}", 'upright("wrap")_180'), (r"\left[a\right]", "[ a ]"), (r"a\quad b\,c", "a quad b thin c"),
])
def test_typst_math(tex, out):
    assert report.typst_math(tex) == out


@pytest.mark.parametrize("tex", [r"\unknown x", r"\frac{a}", "a # b", r"\text{#panic()}", "{a", "a}", r"\left< a"])
def test_typst_math_refuses_what_it_does_not_know(tex):
    with pytest.raises(ValueError, match="^equation: "):
        report.typst_math(tex)


def test_help_page_and_report_share_the_method_text():
    source = (ROOT / "pages" / "help.py").read_text()
    assert "workbench.methods import" in source and "POINT_MASS_EQUATIONS = (" not in source
    text = " ".join(pages_text(built("compare_example1")))
    for item in methods.DEPARTURES[:3] + methods.PLANAR_ASSUMPTIONS[:2]:
        assert flat(item.replace("*", "")) in text


# ------------------------------------------------------------------------ CLI --

def test_cli_report_writes_the_pdf(tmp_path, capsys):
    from crashcalc import cli

    out = tmp_path / "case.pdf"
    assert cli.main(["report", str(EXAMPLES / "pim_example2.json"), "-o", str(out), "--date", DATE,
                     "--paper", "letter"]) == 0
    pages = pages_text(out.read_bytes())
    assert "Example 2 (planar)" in pages[0] and DATE in pages[0]
    assert capsys.readouterr().out == ""


def test_cli_report_to_stdout(capsysbinary):
    from crashcalc import cli

    assert cli.main(["report", str(EXAMPLES / "colm_example1.json"), "-o", "-", "--date", DATE]) == 0
    out = capsysbinary.readouterr().out
    assert out.startswith(b"%PDF-") and "Example 1" in pages_text(out)[0]


@pytest.mark.parametrize("args, message", [
    (["--date", "yesterday"], "crashcalc: error: argument --date: must be a date as YYYY-MM-DD; got 'yesterday'"),
    (["--paper", "A3"], "crashcalc: error: argument --paper: invalid choice: 'A3'"),
])
def test_cli_report_bad_options(tmp_path, capsys, args, message):
    from crashcalc import cli

    assert cli.main(["report", str(EXAMPLES / "colm_example1.json"), "-o", str(tmp_path / "x.pdf"), *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith(message) and err.count("\n") == 1
    assert not (tmp_path / "x.pdf").exists()


def test_cli_report_bad_case_one_line_exit_2(tmp_path, capsys):
    from crashcalc import cli

    bad = tmp_path / "bad.json"
    case = load("colm_example1")
    case["vehicles"][0]["drag_factor"] = -1
    bad.write_text(json.dumps(case))
    assert cli.main(["report", str(bad), "-o", str(tmp_path / "x.pdf")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("crashcalc: error: vehicles.0.drag_factor: must be in (0, 2]") and err.count("\n") == 1
    assert not (tmp_path / "x.pdf").exists()


def test_cli_report_into_a_missing_folder_is_one_line_exit_1(tmp_path, capsys):
    """The case and the options are good; the PDF cannot be written: status 1 (docs/cli.md), not 2."""
    from crashcalc import cli

    assert cli.main(["report", str(EXAMPLES / "colm_example1.json"), "-o", str(tmp_path / "no" / "x.pdf")]) == 1
    err = capsys.readouterr().err
    assert err == f"crashcalc: error: -o {tmp_path / 'no' / 'x.pdf'}: cannot write the PDF: No such file or directory\n"


def test_crashcalc_and_the_report_never_import_streamlit():
    code = ("import sys, crashcalc.cli, crashcalc.case; assert 'workbench' not in sys.modules; "
            "import workbench.report; assert 'streamlit' not in sys.modules, 'streamlit'")
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr


def test_report_inputs_show_a_default_where_a_vehicle_gives_none():
    case = load("pim_example2")
    case["vehicles"][1]["yaw_rate"] = 12.5
    del case["vehicles"][0]["yaw_rate"], case["vehicles"][1]["length"]
    rows = {r[-1]: r for t in report.input_tables(report.solve(case)) for r in t["rows"]}
    assert rows["yaw_rate"] == ["Initial yaw rate ω", "0 (default)", "12.5", "deg/s", "yaw_rate"]
    assert rows["length"] == ["Length", "15", sheets.DASH, "ft", "length"]     # no default: a dash
    assert rows["velocity.1"] == ["Initial velocity, y", "0", "73.14", "ft/s", "velocity.1"]


def test_report_as_entered_holds_both_sheets_notes():
    text = " ".join(pages_text(built("colm_example1_continued", pim="pim_example2")))
    for name in ("colm_example1_continued", "pim_example2"):
        assert squeezed(load(name)["notes"]) in squeezed(text)
    assert "COLM sheet: Brach & Brach" in text and "PIM sheet: Brach & Brach" in text
