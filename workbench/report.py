"""The case report: a PDF of one solved case of a sheet (COLM, PIM) or of the Compare page.

:func:`report_pdf` solves the case with crashcalc, gathers what the page shows -- the inputs with their labels
and units (the field declarations of :mod:`crashcalc.case.model`), every results table of
:mod:`workbench.sheets` at the page's precision, the warnings with their explanations
(:data:`crashcalc.checks.CHECKS`), every diagram of the page (:mod:`workbench.plots`, as SVG) -- and the
method, its equations with the article's numbers and the references (:mod:`workbench.methods`, which the
Help page shows too), and typesets it with Typst.

Typst (the ``typst`` package: the Typst compiler and its fonts in one self-contained wheel, no system
library) fills a fixed template, ``report.typ`` beside this module, from one JSON document
(:func:`report_data`). Text from the case -- its name, notes, vehicle names and the messages quoting its
values -- reaches the template as strings and is printed as strings: Typst never reads it as markup. The only
evaluated text is the equations, translated from the Help page's LaTeX by :func:`typst_math`, which accepts
a fixed vocabulary and refuses anything else. Only fonts shipped with the packages are used (Typst's Libertinus
Serif, New Computer Modern Math and DejaVu Sans Mono, matplotlib's DejaVu Sans), never the system's, so a
report looks the same on every machine.

The diagrams are drawn with their legends and embedded as SVG: vector graphics, no raster image in the
PDF; their text stays text, in matplotlib's own DejaVu Sans. No Streamlit here; the CLI (``python -m crashcalc report``) imports this module
only when that command runs.
"""

from __future__ import annotations

import datetime as dt
import functools
import io
import json
import logging
import os
import re
import subprocess
import textwrap
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import crashcalc
from crashcalc import case as cs
from crashcalc.case.schema import fields_of
from crashcalc.checks import CHECKS
from crashcalc.validation import InputError

from . import methods, plots, sheets
from .sheets import Table, dims_of, unit_text, vehicle_names

ROOT = Path(__file__).resolve().parents[1]
TEMPLATE = Path(__file__).with_name("report.typ")
TITLE = "Collision reconstruction report"
#: Paper sizes: name -> Typst's name. Both fit every table and diagram (the text is 17 cm wide on A4).
PAPERS = {"a4": "a4", "letter": "us-letter"}
#: Text width of the narrower paper (A4, 2 cm margins) [in]: a diagram wider than this is scaled down.
TEXT_WIDTH_IN = 17.0 / 2.54
#: What the Compare page's two modes are called (as its radio buttons say).
COMPARE_MODES = {"colm": "PIM initial velocities from the COLM solution",
                 "sheet": "PIM initial velocities as entered on the PIM sheet"}
#: Environment variable naming the commit when the code is not a git checkout (an installed copy).
COMMIT_VARIABLE = "CRASHCALC_COMMIT"

#: The diagrams of each page, in the page's order (as :data:`workbench.diagrams.DIAGRAMS`, which a test
#: checks): (title, figure kind, the results it draws: "colm" and/or "pim").
FIGURES = {
    "colm": (("Impulse and PDOF", "impulse", ("colm",)),
             ("Velocities before and after", "velocity", ("colm",)),
             ("Momentum diagram", "momentum", ("colm",))),
    "pim": (("Collision configuration", "configuration", ("pim",)),
            ("Impulse and PDOF", "impulse", ("pim",)),
            ("Velocities before and after", "velocity", ("pim",))),
    "compare": (("Impulses and PDOF: COLM and PIM", "compare_impulse", ("colm", "pim")),
                ("Collision configuration (PIM)", "configuration", ("pim",)),
                ("Velocities, COLM", "velocity", ("colm",)),
                ("Velocities, PIM", "velocity", ("pim",))),
}

log = logging.getLogger(__name__)


# -------------------------------------------------------------------- solving --

@dataclass(frozen=True)
class Solved:
    """What a report is made of: the page, the case naming it, the results and the input sections.

    Attributes
    ----------
    page : {"colm", "pim", "compare"}
        The sheet (or the Compare page) the report shows.
    case : dict
        The case that names the report and gives the units, the outlines and the vehicle names (on the
        Compare page in "as entered" mode, the COLM sheet's case, as the page takes it).
    results : dict
        "colm" and/or "pim" -> the worksheet result.
    inputs : tuple
        (heading, case, method) per input section: one, or the COLM and the PIM sheet's cases.
    mode : str
        On the Compare page: "colm" (one compare case) or "sheet" (two cases); "" otherwise.
    """

    page: str
    case: dict
    results: dict
    inputs: tuple
    mode: str = ""

    @property
    def system(self) -> str:
        return next(iter(self.results.values())).system


def solve(case: dict, pim_case: dict | None = None) -> Solved:
    """Validate and solve a case for a report (the first problem raised as an ``InputError``, a refused
    collision as a ``CollisionError``).

    Parameters
    ----------
    case : dict
        A raw case of method "colm", "pim" or "compare" (the Compare page with PIM starting from the COLM
        solution).
    pim_case : dict, optional
        With a "colm" case: the PIM sheet's case, for the Compare page in its "as entered" mode.
    """
    prep = cs.prepare(case)
    if prep.method not in FIGURES:
        raise InputError("method", f"a report shows a sheet: method colm, pim or compare; got {prep.method!r}")
    if pim_case is not None:
        return _solve_pair(case, prep, pim_case)
    result = cs.run(prep)
    if prep.method == "compare":
        return Solved("compare", case, dict(result), (("", case, "compare"),), mode="colm")
    return Solved(prep.method, case, {prep.method: result}, (("", case, prep.method),))


def _solve_pair(colm_case: dict, prep, pim_case: dict) -> Solved:
    """The Compare page's "as entered" mode: each sheet's case with its own inputs."""
    if prep.method != "colm":
        raise InputError("method", f"with a PIM sheet's case the first case must be method colm; got {prep.method!r}")
    pim_prep = cs.prepare(pim_case)
    if pim_prep.method != "pim":
        raise InputError("method", f"the PIM sheet's case must be method pim; got {pim_prep.method!r}")
    if pim_prep.system != prep.system:
        raise InputError("units", f"the COLM and PIM cases must use one unit system; got {prep.system} and "
                                  f"{pim_prep.system}")
    results = {"colm": cs.run(prep), "pim": cs.run(pim_prep)}
    return Solved("compare", colm_case, results, (("COLM sheet", colm_case, "colm"), ("PIM sheet", pim_case, "pim")),
                  mode="sheet")


def tables_of(solved: Solved) -> list[Table]:
    """The results tables the page shows (:mod:`workbench.sheets`), in its order."""
    if solved.page == "colm":
        return sheets.colm_tables(solved.results["colm"], solved.case)
    if solved.page == "pim":
        return sheets.pim_tables(solved.results["pim"], solved.case)
    return [sheets.compare_table(solved.results["colm"], solved.results["pim"])]


def warnings_of(solved: Solved) -> list[dict]:
    """The physical checks that fired: title and explanation from the registry, the case's message."""
    prefix = solved.page == "compare"
    out = []
    for part, result in solved.results.items():
        for w in result.warnings:
            info = CHECKS.get(w.code)
            title = info.title if info else w.code.replace("_", " ").capitalize()
            out.append({"code": w.code, "title": f"{part.upper()}: {title}" if prefix else title,
                        "message": breakable(w.message), "explanation": info.explanation if info else ""})
    return out


# --------------------------------------------------------------------- inputs --

def typed(value) -> str:
    """An input as it was typed: the shortest text that gives back the number, no float noise added.

    >>> typed(0.5640148), typed(2500.0), typed(2500), typed(-0.0), typed(1e-20)
    ('0.5640148', '2500', '2500', '0', '1e-20')
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return str(value)
    if isinstance(value, int):
        return str(value)
    text = repr(float(value) + 0.0)
    return text[:-2] if text.endswith(".0") else text


def _uses(spec, method: str) -> bool:
    return method in spec.methods


def _unit(spec, system: str) -> str:
    return unit_text(spec.kind, system) if spec.numeric else ""


def described(value, spec, system: str) -> str:
    """An input of any kind as text: a number as typed, yes/no, a record as its fields with labels and units
    (a travel segment, a crush profile), a list of records one after the other."""
    if spec.kind == "bool":
        return "yes" if value else "no"
    if spec.kind in ("record", "records"):
        items = value if spec.kind == "records" else [value]
        parts = []
        for k, item in enumerate(items):
            if not isinstance(item, dict):
                continue
            fields = []
            for name, sub in fields_of(spec.record).items():
                v = item.get(name)
                if v is None:
                    continue
                unit = _unit(sub, system)
                shown = described(v, sub, system) if not sub.numeric else (
                    "[" + ", ".join(typed(x) for x in v) + "]" if isinstance(v, list) else typed(v))
                fields.append(f"{sub.label or name} {shown}{' ' + unit if unit else ''}")
            parts.append((f"{k + 1}: " if spec.kind == "records" else "") + "; ".join(fields))
        return " | ".join(parts) or sheets.DASH
    if isinstance(value, list):
        return "[" + ", ".join(typed(x) for x in value) + "]"
    return typed(value)


def _impact_rows(case: dict, method: str, system: str) -> list[list[str]]:
    """Rows of the case-wide inputs the method uses: given values, and the defaults it takes."""
    rows = [["Units", "US customary" if system == "US" else "SI", "", "units"]]
    for key, spec in cs.TOP_FIELDS.items():
        if spec.kind in ("text", "choice") or not _uses(spec, method) or key == "vehicles":
            continue
        value = case.get(key)
        unit = _unit(spec, system)
        if not spec.numeric:
            if value is not None:
                rows.append([spec.label, described(value, spec, system), unit, key])
            continue
        if value is not None:
            rows.append([spec.label, typed(value), unit, key])
        elif key == "g" and _uses_gravity(case, method):
            rows.append([spec.label, f"{cs.gravity(case):.6g} (standard gravity)", unit, key])
        elif key == "impulse_ratio_pct" and case.get("impulse_ratio") is None:
            rows.append([spec.label, "100 (default)", unit, key])
        elif spec.default is not None and key != "g":
            rows.append([spec.label, f"{typed(spec.default)} (default)", unit, key])
    return rows


def _uses_gravity(case: dict, method: str) -> bool:
    """Whether g enters the results: skid to stop (COLM), or a vehicle given by its weight."""
    vehicles = [v for v in case.get("vehicles") or [] if isinstance(v, dict)]
    return method in ("colm", "compare") or any(v.get("weight") is not None for v in vehicles)


def _vehicle_rows(case: dict, method: str, system: str) -> list[list[str]]:
    """Rows of the vehicles' inputs the method uses (a vector field gives an x and a y row); a field with a
    default shows it where a vehicle does not give the field."""
    vehicles = [v if isinstance(v, dict) else {} for v in (case.get("vehicles") or [{}, {}])[:2]]
    rows = []
    for key, spec in cs.VEHICLE_FIELDS.items():
        if key == "name" or not _uses(spec, method):
            continue
        values = [v.get(key) for v in vehicles]
        unit = _unit(spec, system)
        if not spec.numeric:
            if spec.kind != "text" and any(val is not None for val in values):
                rows.append([spec.label, *[sheets.DASH if val is None else described(val, spec, system)
                                           for val in values], unit, key])
            continue
        missing = sheets.DASH if spec.default is None else f"{typed(spec.default)} (default)"
        if spec.vector and any(val is not None for val in values):
            for k, axis in enumerate("xy"):
                rows.append([f"{spec.label}, {axis}", *[missing if val is None else typed(val[k]) for val in values],
                             unit, f"{key}.{k}"])
        elif any(val is not None for val in values) or spec.default is not None:
            rows.append([spec.label, *[missing if val is None else typed(val) for val in values], unit, key])
    return rows


def input_rows(case: dict, method: str) -> tuple[list[list[str]], list[list[str]]]:
    """The inputs ``method`` uses, as text rows: the case-wide ones (quantity, value, unit, case field) and
    the two vehicles' (quantity, vehicle 1, vehicle 2, unit, case field); values as typed, defaults marked."""
    system = case.get("units") or cs.DEFAULT_UNITS
    return _impact_rows(case, method, system), _vehicle_rows(case, method, system)


def input_tables(solved: Solved) -> list[dict]:
    """The inputs as report tables: per section, the case-wide inputs and the two vehicles'."""
    out = []
    for heading, case, method in solved.inputs:
        system = case.get("units") or cs.DEFAULT_UNITS
        lead = f"{heading}: " if heading else ""
        if heading and case.get("name"):
            lead = f"{heading} ({breakable(case['name'])}): "
        out.append(_table_data(f"{lead}Collision and impact", ["Quantity", "Value", "Unit", "Case field"],
                               _impact_rows(case, method, system), mono_last=True))
        names = vehicle_names(case)
        out.append(_table_data(f"{lead}Vehicles", ["Quantity", *[wrapped(n, COLUMN_CHARS) for n in names], "Unit",
                                                   "Case field"],
                               _vehicle_rows(case, method, system), mono_last=True,
                               caption="Values as typed. A dash: not given for that vehicle."))
    return out


# --------------------------------------------------------------------- tables --

def _table_data(title: str, columns: list[str], rows: list[list[str]], shade=None, caption: str = "",
                mono_last: bool = False) -> dict:
    """One table for the template: headers, text rows, alignment, widths, shading, monospace columns."""
    n = len(columns)
    values = n - 2 - (1 if mono_last else 0)             # Quantity, values..., Unit[, Case field]
    align = ["l", *["r"] * values, "l"] + (["l"] if mono_last else [])
    widths = [1, *[0] * (n - 1)]                          # the quantity takes the room the others leave
    mono = [False] * (n - 1) + [True] if mono_last else []
    return {"title": title, "columns": columns, "rows": rows, "align": align, "widths": widths,
            "shade": shade or [], "mono": mono, "caption": caption}


def results_table(table: Table) -> dict:
    """A results table as the page shows it: :meth:`Table.display` texts, the Compare table's shading."""
    frame = table.display()
    rows = [[str(cell) for cell in row] for row in frame.itertuples(index=False)]
    shade = None
    if hasattr(table, "highlight"):
        shade = (table.highlight() != "").values.tolist()
    columns = [wrapped(str(c), COLUMN_CHARS) for c in frame.columns]
    return _table_data(table.title, columns, rows, shade, table.caption)


# ------------------------------------------------------------------- diagrams --

def draw(kind: str, results: list, dims: tuple, names: tuple, system: str):
    """A new matplotlib Figure of ``kind`` with its legend (the kinds of :data:`FIGURES`)."""
    return plots.figure(kind, results, dims, names, system)


literal_text = plots.literal_text


#: The typeface of the diagrams' text (matplotlib's default, shipped with matplotlib): the SVG names it and
#: Typst takes it from matplotlib's own font folder, so the figure text stays text (searchable, selectable).
FIGURE_FONT = "DejaVu Sans"


def svg_text(fig) -> str:
    """The figure as SVG text: vector, nothing rasterized. Text in :data:`FIGURE_FONT` stays text (Typst
    finds the font in matplotlib's folder, :func:`_fonts`); a figure in any other font has its text drawn
    as paths, so that it shows without that font."""
    import matplotlib
    from matplotlib.text import Text

    fonts = {t.get_fontname() for t in fig.findobj(Text) if t.get_text()}
    fonttype = "none" if fonts <= {FIGURE_FONT} else "path"
    buf = io.BytesIO()
    with matplotlib.rc_context({"svg.fonttype": fonttype, "svg.hashsalt": "crashcalc-report"}):
        fig.savefig(buf, format="svg", facecolor="white", metadata={"Date": None})
    return buf.getvalue().decode("utf-8")


def figures_of(solved: Solved) -> list[dict]:
    """Every diagram of the page as SVG (or, where one cannot be drawn, why: the rest of the report stays)."""
    dims = dims_of(solved.case)
    names = tuple(wrapped(n, LEGEND_CHARS) for n in vehicle_names(solved.case))
    out = []
    for title, kind, parts in FIGURES[solved.page]:
        entry = {"title": title, "svg": "", "width": 1.0, "error": "", "caption": ""}
        try:
            with np.errstate(all="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore")
                fig = literal_text(draw(kind, [solved.results[p] for p in parts], dims, names, solved.system))
                try:
                    entry["svg"] = svg_text(fig)
                    entry["width"] = min(1.0, float(fig.get_size_inches()[0]) / TEXT_WIDTH_IN)
                finally:
                    plots.close(fig)
        except Exception as exc:        # a diagram must never take the report (and its tables) down
            log.info("report diagram %s not drawn: %r", kind, exc)
            entry["error"] = breakable(f"The diagram could not be drawn: {exc}")
        out.append(entry)
    return out


# ---------------------------------------------------------------- method text --

_MARK = re.compile(r"\*\*(.+?)\*\*|\*(.+?)\*")


def runs(markdown: str) -> list[list[str]]:
    """The ``**bold**`` / ``*italic*`` markdown of :mod:`workbench.methods` as [text, style] runs.

    >>> runs("the **range** of *Collision* 2(1)")
    [['the ', ''], ['range', 'b'], [' of ', ''], ['Collision', 'i'], [' 2(1)', '']]
    """
    out, pos = [], 0
    for m in _MARK.finditer(markdown):
        if m.start() > pos:
            out.append([markdown[pos:m.start()], ""])
        out.append([m.group(1), "b"] if m.group(1) is not None else [m.group(2), "i"])
        pos = m.end()
    if pos < len(markdown):
        out.append([markdown[pos:], ""])
    return out


_TOKEN = re.compile(r"\\[A-Za-z]+|\\.|[0-9]+(?:\.[0-9]+)?|\s+|.")
_GREEK = {"alpha", "beta", "gamma", "delta", "epsilon", "theta", "lambda", "mu", "nu", "pi", "rho", "sigma",
          "tau", "phi", "psi", "omega", "Gamma", "Delta", "Theta", "Lambda", "Pi", "Sigma", "Phi", "Psi", "Omega"}
_FUNCTIONS = {"cos", "sin", "tan", "exp", "ln", "log"}
_SPACES = {r"\,": "thin", r"\ ": "med", r"\quad": "quad", r"\qquad": "wide"}
_SYMBOLS = {"+": "+", "-": "-", "=": "=", "(": "(", ")": ")", "[": "[", "]": "]", ",": ",", ".": ".",
            "/": "slash", "'": "'"}
_WORD = re.compile(r"[A-Za-z0-9 ]+")


class _TexReader:
    """Reads the LaTeX of :mod:`workbench.methods` into Typst math, one atom at a time."""

    def __init__(self, tex: str):
        self.tokens = [t for t in _TOKEN.findall(tex) if not t.isspace()]
        self.tex, self.pos = tex, 0

    def fail(self, what: str):
        raise ValueError(f"equation: {what} in {self.tex!r} (the report's Typst translation knows only the "
                         "LaTeX the Help page uses)")

    def next(self) -> str:
        if self.pos >= len(self.tokens):
            self.fail("unexpected end")
        self.pos += 1
        return self.tokens[self.pos - 1]

    def group(self, arg: bool) -> str:
        """Atoms up to the closing brace (or the end at the top level), joined by spaces."""
        atoms = []
        while self.pos < len(self.tokens) and self.tokens[self.pos] != "}":
            token = self.next()
            if token in ("^", "_"):
                if not atoms:
                    self.fail(f"{token} with nothing before it")
                atoms[-1] += self.attachment(token)
            else:
                atoms.append(self.atom(token, arg))
        return " ".join(atoms)

    def braced(self) -> str:
        """A braced argument ({...}) or a single token, as Typst math."""
        if self.next() != "{":
            self.pos -= 1
            return self.atom(self.next(), True)
        body = self.group(True)
        if self.next() != "}":
            self.fail("unclosed brace")
        return body

    def attachment(self, mark: str) -> str:
        """A sub- or superscript: ``_1``, ``_(r n)``; ``^\\circ`` is the degree sign."""
        if mark == "^" and self.tokens[self.pos:self.pos + 1] == [r"\circ"]:
            self.pos += 1
            return " degree"
        body = self.braced()
        return f"{mark}{body}" if re.fullmatch(r"[0-9]+|[A-Za-z]", body) else f"{mark}({body})"

    def word(self) -> str:
        """The letters of \\mathrm{...} or \\text{...}, quoted (only letters, digits and spaces)."""
        if self.next() != "{":
            self.fail("\\mathrm or \\text without braces")
        start = self.pos
        while self.next() != "}":
            pass
        text = "".join(self.tokens[start:self.pos - 1])
        if not _WORD.fullmatch(text):
            self.fail(f"text {text!r}")
        return f'"{text}"'

    def atom(self, token: str, arg: bool) -> str:
        if token[0].isdigit() or (len(token) == 1 and token.isalpha()):
            return token
        if token in _SYMBOLS:
            return '","' if token == "," and arg else _SYMBOLS[token]
        if token == "{":
            body = self.group(arg)
            if self.next() != "}":
                self.fail("unclosed brace")
            return f"({body})" if body else '""'
        name = token[1:]
        if name in _GREEK or name in _FUNCTIONS:
            return name
        if token in _SPACES:
            return _SPACES[token]
        if name in ("frac", "tfrac"):
            body = f"frac({self.braced()}, {self.braced()})"
            return f"inline({body})" if name == "tfrac" else body
        if name == "sqrt":
            return f"sqrt({self.braced()})"
        if name == "bar":
            return f"macron({self.braced()})"
        if name == "mathrm":
            return f"upright({self.word()})"
        if name == "text":
            return self.word()
        if name in ("left", "right"):
            delim = self.next()
            if delim not in "()[]":
                self.fail(f"delimiter {delim!r}")
            return delim
        self.fail(f"unknown token {token!r}")


def typst_math(tex: str) -> str:
    """Typst math for the LaTeX of :mod:`workbench.methods` (a fixed vocabulary; anything else raises).

    >>> typst_math(r"\\bar m = \\frac{m_1 m_2}{m_1 + m_2}")
    'macron(m) = frac(m_1 m_2, m_1 + m_2)'
    >>> typst_math(r"KE_{loss} = \\tfrac{1}{2} P_n (v_{rn} + V_{rn})")
    'K E_(l o s s) = inline(frac(1, 2)) P_n ( v_(r n) + V_(r n) )'
    >>> typst_math(r"\\theta_i + 180^\\circ"), typst_math(r"\\mu = P_t / P_n")
    ('theta_i + 180 degree', 'mu = P_t slash P_n')
    """
    reader = _TexReader(tex)
    out = reader.group(False)
    if reader.pos != len(reader.tokens):
        reader.fail("unbalanced braces")
    return out


def method_data(page: str, system: str) -> dict:
    """The method of a page for the template: summary, assumptions, conventions, equations, departures."""
    method = methods.METHODS[page]
    return {
        "summary": runs(method.summary),
        "assumptions": [[head, [runs(a) for a in items], runs(closing)] for head, items, closing in method.assumptions],
        "conventions": [runs(c) for c in methods.conventions(system)],
        "equations": [{"heading": head, "rows": [{"number": number, "math": typst_math(tex), "note": note}
                                                 for number, tex, note in rows]}
                      for head, rows in method.equations],
        "departures": [runs(item) for item in methods.DEPARTURES],
    }


# ------------------------------------------------------------------ provenance --

@functools.lru_cache(maxsize=1)
def source_commit() -> str:
    """The git commit of this code ("abc123def456", "+ local changes" when the checkout differs from it),
    :data:`COMMIT_VARIABLE` when set, or "unknown" (never an error)."""
    given = os.environ.get(COMMIT_VARIABLE, "").strip()
    if given:
        return plain_text(given)[:64]
    try:
        top = _git("rev-parse", "--show-toplevel")
        if top is None or Path(top).resolve() != ROOT:
            return "unknown"                 # not this project's checkout (an installed copy inside another repo)
        commit = _git("rev-parse", "--short=12", "HEAD")
        if not commit:
            return "unknown"
        changed = _git("status", "--porcelain", "--untracked-files=no")
        return commit + (" + local changes" if changed else "")
    except (OSError, subprocess.SubprocessError, ValueError):
        return "unknown"


def _git(*args) -> str | None:
    done = subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True, timeout=10,
                          stdin=subprocess.DEVNULL)
    return done.stdout.strip() if done.returncode == 0 else None


def software_text(commit: str | None = None) -> str:
    """"crashcalc 0.1.0, commit abc123def456" (the commit "unknown" when it cannot be told)."""
    return f"crashcalc {crashcalc.__version__}, commit {commit or source_commit()}"


# ----------------------------------------------------------------------- text --

#: Runs of this many characters without a space get break opportunities (a pasted URL must not run off
#: the page); U+200B marks them and is not part of the PDF's text.
LONG_WORD = 24
_LONG = re.compile(r"\S{%d,}" % LONG_WORD)

#: Longest text a report prints of each text field of a case [characters]; the rest is cut with a visible
#: mark (:func:`cut`). A vehicle name heads table columns and labels the diagrams' legends, a case name
#: titles the report; notes are prose of a few pages at most. Beyond these, a pasted file (a 20,000-character
#: name) took Typst 40 s and made a PDF readers refuse.
TEXT_LIMITS = {"name": 200, "notes": 20_000, "vehicle name": 60}
#: Characters of the case name in the running header of each page (cut with an ellipsis).
HEADER_NAME_CHARS = 70
#: Longest line of a table's column header (a vehicle name) and of a vehicle name in a diagram's legend
#: [characters]: a longer one is wrapped (:func:`wrapped`), so that the columns leave the quantities their
#: room and a legend stays inside its figure.
COLUMN_CHARS = 24
LEGEND_CHARS = 32


def cut(text: str, limit: int) -> str:
    """``text`` at most ``limit`` characters long and its mark: the start of a longer text, an ellipsis and
    how many characters were cut.

    >>> cut("Veh 1 (eastbound)", 60)
    'Veh 1 (eastbound)'
    >>> cut("A" * 100, 10)
    'AAAAAAAAAA… (cut: 90 characters)'
    """
    if len(text) <= limit:
        return text
    return f"{text[:limit].rstrip()}\u2026 (cut: {len(text) - limit:,} characters)"


def wrapped(text: str, width: int) -> str:
    """``text`` in lines of at most ``width`` characters (at spaces, or inside a longer word), joined by line
    breaks: a vehicle name heading a narrow table column or a diagram's legend entry. Short text is itself.

    >>> wrapped("Veh 1 (eastbound)", 24), wrapped("A" * 30, 24)
    ('Veh 1 (eastbound)', 'AAAAAAAAAAAAAAAAAAAAAAAA\\nAAAAAA')
    """
    text = plain_text(text)
    if len(text) <= width:
        return text
    return "\n".join(textwrap.wrap(text, width, break_long_words=True, break_on_hyphens=False)) or text


def printable_case(case):
    """A copy of a raw case whose text fields (name, notes, the vehicles' names) are :func:`cut` to
    :data:`TEXT_LIMITS`, as the report prints them; everything else is the case's own (``case`` itself when
    nothing is cut, or when it is not a case at all: the validation then says why)."""
    if not isinstance(case, dict):
        return case
    out = dict(case)
    for key in ("name", "notes"):
        if isinstance(case.get(key), str):
            out[key] = cut(case[key], TEXT_LIMITS[key])
    vehicles = case.get("vehicles")
    if isinstance(vehicles, list):
        out["vehicles"] = [dict(v, name=cut(v["name"], TEXT_LIMITS["vehicle name"]))
                           if isinstance(v, dict) and isinstance(v.get("name"), str) else v for v in vehicles]
    return out


def plain_text(text) -> str:
    """Text from a case as the report prints it: control characters (not line breaks) become spaces."""
    return "".join(ch if ch.isprintable() or ch == "\n" else " " for ch in str(text).replace("\r\n", "\n"))


def breakable(text) -> str:
    """:func:`plain_text` with break opportunities in long runs without spaces (after every 16 characters).

    >>> breakable("=HYPERLINK(http://example.com/averyveryverylongpath)").count("\\u200b")
    3
    """
    def cut(m):
        word = m.group(0)
        return "\u200b".join(word[k:k + 16] for k in range(0, len(word), 16))
    return _LONG.sub(cut, plain_text(text))


def _paragraphs(notes) -> list[str]:
    text = plain_text(notes or "").strip()
    return [breakable(p.strip()) for p in re.split(r"\n\s*\n", text) if p.strip()]


def _notes(solved: Solved) -> list[str]:
    """The case's notes as paragraphs; in the Compare page's "as entered" mode each sheet's, labelled."""
    if solved.mode != "sheet":
        return _paragraphs(solved.case.get("notes"))
    out = []
    for heading, case, _ in solved.inputs:
        paragraphs = _paragraphs(case.get("notes"))
        out += [f"{heading}: {paragraphs[0]}", *paragraphs[1:]] if paragraphs else []
    return out


# --------------------------------------------------------------------- report --

def sheet_title(solved: Solved) -> str:
    """The sheet a report or workbook is of, as the page's title says ("Planar impact (PIM)", the Compare
    page with its mode)."""
    sheet = methods.METHODS[solved.page].title
    return f"{sheet}: {COMPARE_MODES[solved.mode]}" if solved.mode else sheet


def facts_of(solved: Solved, when: str, software: str) -> list[list[str]]:
    """The facts a report's title block and a workbook's cover sheet start with: case, sheet, units, date,
    software and method (text from the case as :func:`plain_text`)."""
    name = plain_text(solved.case.get("name") or "").strip() or "Unnamed case"
    facts = [["Case", name], ["Sheet", sheet_title(solved)], ["Units", units_text(solved.system)],
             ["Date", when], ["Software", software], ["Method", methods.ARTICLE.replace("*", "")]]
    if solved.mode == "sheet" and solved.inputs[1][1].get("name"):
        facts.insert(1, ["PIM case", plain_text(solved.inputs[1][1]["name"]).strip()])
    return facts


def units_text(system: str) -> str:
    """The unit system in words, as a report and a workbook state it."""
    if system == "US":
        return "US customary: ft, lb, s (lb-s²/ft for mass, ft-lb for energy); speeds also in mph"
    return "SI: m, kg, s (J for energy, N-s for impulse); speeds also in km/h"


def _date(date) -> dt.date:
    if date is None:
        return dt.date.today()
    if isinstance(date, dt.datetime):
        return date.date()
    if isinstance(date, dt.date):
        return date
    try:
        return dt.date.fromisoformat(str(date))
    except ValueError:
        raise InputError("date", f"must be a date as YYYY-MM-DD; got {str(date)[:40]!r}") from None


def report_data(case: dict, pim_case: dict | None = None, *, date=None, paper: str = "a4",
                commit: str | None = None) -> dict:
    """Everything a report prints, as one JSON-ready document for the template (see :func:`report_pdf`): the
    case's text fields cut to :data:`TEXT_LIMITS` (:func:`printable_case`), long words made breakable."""
    if paper not in PAPERS:
        raise InputError("paper", f"must be one of {', '.join(PAPERS)}; got {str(paper)[:40]!r}")
    solved = solve(printable_case(case), None if pim_case is None else printable_case(pim_case))
    day, system = _date(date), solved.system
    name = plain_text(solved.case.get("name") or "").strip() or "Unnamed case"
    software = software_text(commit)
    sheet = sheet_title(solved)
    facts = [[label, breakable(text) if label.endswith("case") or label == "Case" else text]
             for label, text in facts_of(solved, day.isoformat(), software)]
    return {
        "title": TITLE, "name": name,
        "header_name": breakable(name if len(name) <= HEADER_NAME_CHARS else name[:HEADER_NAME_CHARS - 1] + "\u2026"),
        "sheet": sheet, "date": day.isoformat(), "date_parts": [day.year, day.month, day.day],
        "paper": PAPERS[paper], "software": software, "facts": facts,
        "notes": _notes(solved),
        "inputs": input_tables(solved),
        "warnings": warnings_of(solved),
        "results_intro": ("Each quantity is shown at the precision the article's sheets print it (Fig. 3 for "
                          "COLM, Figs. 8 and 10 for PIM, Table 1 for the comparison); angles in degrees, "
                          f"counter-clockwise from +x unless the row says otherwise. Units: {units_text(system)}."),
        "tables": [results_table(t) for t in tables_of(solved)],
        "figures": figures_of(solved),
        "method": method_data(solved.page, system),
        "references": [runs(r) for r in methods.REFERENCES],
        "colophon": (f"Made on {day.isoformat()} with {software}, after {methods.ARTICLE.replace('*', '')}. "
                     "The inputs are shown as typed; every result is computed from them by the equations above."),
    }


@functools.lru_cache(maxsize=1)
def _fonts():
    """Typst's embedded fonts and matplotlib's (for the diagrams' text); never the system's."""
    import matplotlib
    import typst

    folder = Path(matplotlib.get_data_path()) / "fonts" / "ttf"
    return typst.Fonts(include_system_fonts=False, include_embedded_fonts=True, font_paths=[str(folder)])


def typeset(data: dict, strict: bool = False) -> bytes:
    """The PDF of a :func:`report_data` document. Typst's warnings are logged, or raised with ``strict``."""
    import typst

    pdf, found = typst.compile_with_warnings(TEMPLATE.read_bytes(), format="pdf", font_paths=_fonts(),
                                             ignore_system_fonts=True, sys_inputs={"data": json.dumps(data)},
                                             root=str(TEMPLATE.parent))
    for w in found:
        if strict:
            raise RuntimeError(f"report: Typst warned: {w.message}")
        log.warning("report: Typst warned: %s", w.message)
    return pdf


def report_pdf(case: dict, pim_case: dict | None = None, *, date=None, paper: str = "a4",
               commit: str | None = None) -> bytes:
    """The case report as PDF bytes.

    Parameters
    ----------
    case : dict
        A raw case (a parsed case file, or a page's draft) of method "colm", "pim" or "compare".
    pim_case : dict, optional
        With a "colm" case: the PIM sheet's case; the report is then the Compare page in its "as entered"
        mode (each sheet's own inputs). Without it a "compare" case is the Compare page with PIM starting
        from the COLM solution.
    date : datetime.date or str, optional
        The report's date (ISO text accepted) [-]; today when not given.
    paper : {"a4", "letter"}
        Paper size.
    commit : str, optional
        The code's commit as printed; by default :func:`source_commit` (git, or "unknown").

    Returns
    -------
    bytes
        The PDF: title, case name, date, version and commit, notes, inputs with units, every results table
        of the page, the warnings with their explanations, every diagram (vector), the method with the
        article's equation numbers, and references; page numbers and a header with the case name and date.

    Raises
    ------
    InputError
        The case is not valid (the first problem, naming the field), or ``paper`` / ``date`` is not.
    crashcalc.CollisionError
        The case breaks a hard rule (the vehicles do not close, ...): there is nothing to report.
    """
    return typeset(report_data(case, pim_case, date=date, paper=paper, commit=commit))
