"""Random use of the workbench in Chromium, checked step by step against a model of what the cases must be
(issue 15: nothing typed is ever lost).

A seeded random user works the COLM and PIM sheets at machine speed: a value typed without Enter and, at
once, a click on something else (another field, a Units option, New case, Duplicate, Load example, the page
menu); several fields filled back to back; a switch of units; New case; Duplicate; an example loaded over
the cases (Replace or Keep mine when the app asks); another case of the library chosen; Undo of a
replacement; a page change; a reload of the page. Values typed are realistic and hostile: empty, ".5", "-0",
"1e3", "1e308", "abc" typed into a number field, names empty, blank, long or marked up.

:class:`Model` holds, in plain Python, what the session must hold after each step: the library's cases (each
sheet's draft, as the app keeps it: what was typed, valid or not; an emptied or unreadable number field
removes its field, see :mod:`workbench.widgets`), the case each sheet shows, the units, the page. A unit
switch converts the model's cases with the workspace's own conversion
(:func:`workbench.workspace.converted_units`), or none of them when one cannot be written in the other units
(a number that would be infinite, weights with g = 0: the page must say the units were not switched); Undo
restores the cases an example replaced and keeps the cases added since; a reload keeps what the link holds
(the sheets' cases, as :func:`workbench.link.cases_from_query` reads them). After every step the page has
settled, shows no exception box, and the address bar holds the model's units, page and both sheets' cases
(numbers to 1e-9 relative); each field of the sheet shown shows the model's value at the precision it shows;
the sidebar's case choice shows the model's case (and whether it was edited); every few steps and at the end
the case file the sidebar downloads is the model's case. A mismatch fails with the seed, the step and the log
of every operation (and the time each took), so the run can be repeated exactly: a seed gives the same
operations as long as the app shows the same fields.

Grids (the sheets' grid entry, travel segments, analysis blocks) are left out: their cells are typed through
a canvas (:mod:`tests.browser.harness` grid helpers), and typing straight into a cell at machine speed can
still lose a key (a limitation of Streamlit's grid the grids' help names), which would make the runs flaky.

Steps: ``CRASHCALC_RANDOM_STEPS`` in all (default 201), split over seeded runs of at most 100 steps (at
least 3; each a test of its own, with a fresh browser session); ``CRASHCALC_RANDOM_SEED`` (default 15) chooses
the sequences. The long profile, by hand::

    CRASHCALC_RANDOM_STEPS=2000 .venv/bin/python -m pytest -q tests/browser/test_random_use.py -p no:cacheprovider

(20 runs of 100 steps; 1 to 2 s a step on the shared 2-core machine: 35 to 65 minutes). A failure prints the
command that repeats it: the seed and the number of steps. ``CRASHCALC_RANDOM_LOG=1`` (with ``-s``) prints the
log of a run that passed.

The last tests are focused reproductions of what the model found.
"""

from __future__ import annotations

import copy
import json
import math
import os
import random
import time
from dataclasses import dataclass
from urllib.parse import parse_qs, urlparse

import pytest
from playwright.sync_api import TimeoutError as PlaywrightTimeout

from crashcalc import case as cs
from crashcalc.case import convert
from tests.browser import harness
from workbench import examples as wb_examples
from workbench.navigation import PAGES
from workbench.widgets import spec_for
from workbench.workspace import SHEET_TITLES, canonical_json, converted_units

pytestmark = [pytest.mark.browser, pytest.mark.usefixtures("no_server_traceback")]

SHEETS = ("colm", "pim")
STEPS = int(os.environ.get("CRASHCALC_RANDOM_STEPS") or 201)
SEED = int(os.environ.get("CRASHCALC_RANDOM_SEED") or 15)
MAX_RUN_STEPS = 100          # steps of one test at most (a test has 600 s, pyproject's timeout: 2.3 s a step seen)
RUNS = max(3, -(-STEPS // MAX_RUN_STEPS))
DOWNLOAD_EVERY = 12          # steps between two checks of the downloaded case
TITLES = {p.url_path: p.title for p in PAGES}
#: Where the mouse rests between two steps (the tall test viewport's bottom right: nothing there to hover).
VIEWPORT_CORNER = (1490, 3990)
#: Pages the random user goes to (the sheets far more often than the rest), by url_path.
PAGE_WEIGHTS = {"colm": 6, "pim": 6, "compare": 1, "reconstruct": 1, "uncertainty": 1}
#: The analysis pages: they work on the PIM sheet's case until "Works on" says otherwise (the random user never
#: changes it), and the sidebar offers that case.
ANALYSIS = ("reconstruct", "uncertainty", "whatif")


def run_plan() -> list[tuple[int, int]]:
    """(seed, steps) of each seeded run: STEPS split evenly over RUNS runs."""
    base, extra = divmod(STEPS, RUNS)
    return [(SEED * 1000 + k, base + (k < extra)) for k in range(RUNS)]


# ============================================================ the model ==

@dataclass
class Case:
    """A library case as the session must hold it: its draft, its draft as opened (``base``, canonical
    JSON: an edit is a draft that differs from it), and how it gives its vehicles' size: ``size`` (weight or
    mass, its input form) and ``us_size`` (the form a switch back to US restores)."""

    draft: dict
    base: str = ""
    size: str = "weight"
    us_size: str = "weight"

    @property
    def units(self) -> str:
        return self.draft.get("units") or cs.DEFAULT_UNITS

    @property
    def name(self) -> str:
        name = self.draft.get("name")
        return name if isinstance(name, str) and name.strip() else "Untitled case"

    @property
    def edited(self) -> bool:
        return canonical_json(self.draft) != self.base

    @property
    def label(self) -> str:
        """How the sidebar's case choice names it (numbered when another reads the same: Model.labels)."""
        return f"{self.name}{' (edited)' if self.edited else ''}"

    def set_draft(self, draft: dict, size: str | None = None, opened: bool = False) -> None:
        self.draft = draft
        self.size = size if size is not None else convert.size_form(draft)
        if self.units == "SI":
            self.size = "mass"
        elif opened:
            self.us_size = self.size
        if opened:
            self.base = canonical_json(draft)

    def conversion(self, units: str) -> tuple[str, dict, dict]:
        """(US size form, draft, draft as opened) in ``units``, through the workspace's conversion; ValueError
        when the case cannot be written in ``units`` (a number that would be infinite, weights with g = 0)."""
        us_size = self.size if units == "SI" else self.us_size
        return us_size, converted_units(self.draft, units, us_size), converted_units(json.loads(self.base), units,
                                                                                     us_size)

    def convert(self, units: str, conversion: tuple | None = None) -> None:
        """The case (and the case as opened) in ``units``."""
        if self.units == units:
            return
        unedited = not self.edited
        self.us_size, draft, base = conversion or self.conversion(units)
        self.set_draft(draft, "mass" if units == "SI" else self.us_size)
        self.base = canonical_json(draft if unedited else base)


def get_value(draft: dict, path: str):
    cur = draft
    for part in path.split("."):
        if isinstance(cur, list) and part.isdigit() and int(part) < len(cur):
            cur = cur[int(part)]
        elif isinstance(cur, dict) and part in cur:
            cur = cur[part]
        else:
            return None
    return cur


def put(draft: dict, path: str, value) -> None:
    """``value`` at ``path`` (None removes the field; a vector whose both parts are None is removed)."""
    parts = path.split(".")
    holder = draft
    if parts[0] == "vehicles":
        holder, parts = draft["vehicles"][int(parts[1])], parts[2:]
    if len(parts) == 2 and parts[1] in ("0", "1"):           # a vector's component
        vec = holder.get(parts[0])
        vec = vec if isinstance(vec, list) and len(vec) == 2 else [None, None]
        vec[int(parts[1])] = value
        if all(v is None for v in vec):
            holder.pop(parts[0], None)
        else:
            holder[parts[0]] = vec
        return
    for part in parts[:-1]:                                  # a nested record (a crush block)
        holder = holder.setdefault(part, {})
    if value is None:
        holder.pop(parts[-1], None)
    else:
        holder[parts[-1]] = value


class Model:
    """What the session must hold (see the module docstring): the library, the sheets' cases, the units,
    the page, the pending question of a replacement and the one level of undo."""

    def __init__(self):
        self.cases: list[Case] = []
        self.selected: dict[str, Case] = {}
        self.page = "colm"
        self.example = wb_examples.DEFAULT_EXAMPLE          # the sidebar's "Example to load"
        self.undo: tuple | None = None                      # (cases, selected, units, what)
        cases = wb_examples.load_example(wb_examples.DEFAULT_EXAMPLE)
        self.units = cases["colm"].get("units") or cs.DEFAULT_UNITS
        for sheet in SHEETS:
            self.selected[sheet] = self.add(cases[sheet])
        for c in self.cases:
            c.convert(self.units)

    # ---------------------------------------------------------------- reading --

    @property
    def sheet(self) -> str | None:
        """The sheet whose case the page shows (and the sidebar offers)."""
        return self.page if self.page in SHEETS else "pim" if self.page in ANALYSIS else None

    def shown(self) -> Case:
        return self.selected[self.sheet]

    def labels(self, sheet: str) -> list[tuple[Case, str]]:
        """The sheet's cases in library order, each with the text the case choice shows for it: its label,
        numbered (" #2") when an earlier case's reads the same (each text must name one case)."""
        out, used = [], set()
        for c in self.cases:
            if c.draft.get("method") != sheet:
                continue
            text, n = c.label, 1
            while text in used:
                n += 1
                text = f"{c.label} #{n}"
            used.add(text)
            out.append((c, text))
        return out

    def label(self, sheet: str) -> str:
        """The text of the case the sheet shows in its case choice."""
        return next(text for c, text in self.labels(sheet) if c is self.selected[sheet])

    # ---------------------------------------------------------------- what the user does --

    def add(self, draft: dict) -> Case:
        case = Case({})
        case.set_draft(copy.deepcopy(draft), opened=True)
        self.cases.append(case)
        return case

    def type(self, sheet: str, path: str, value) -> None:
        """A value typed into a field (None: emptied): written when it differs from the draft's."""
        draft = self.selected[sheet].draft
        if value != get_value(draft, path):
            put(draft, path, value)

    def switch_units(self, units: str) -> bool:
        """Every case in ``units`` (those an undo restores too), or none when one cannot be written in them:
        then False (the app refuses the switch and says why)."""
        try:
            conversions = [(c, c.conversion(units)) for c in self.cases + (self.undo[0] if self.undo else [])
                           if c.units != units]
        except ValueError:
            return False
        for c, conversion in conversions:
            c.convert(units, conversion)
        if self.undo:
            self.undo = (*self.undo[:2], units, *self.undo[3:])
        self.units = units
        return True

    def unique(self, name: str) -> str:
        names = {c.name for c in self.cases}
        n = 2
        out = name
        while out in names:
            out = f"{name} {n}"
            n += 1
        return out

    def new_case(self, sheet: str) -> None:
        old = self.selected[sheet]
        case = self.add({"method": sheet, "units": self.units, "name": self.unique("New case"),
                         "vehicles": [{}, {}]})
        case.size = "mass" if self.units == "SI" else old.size
        case.us_size = "weight" if self.units == "SI" else case.size
        self.selected[sheet] = case

    def duplicate(self, sheet: str) -> None:
        src = self.selected[sheet]
        draft = copy.deepcopy(src.draft)
        draft["name"] = self.unique(f"{src.name} (copy)")
        case = self.add(draft)
        case.size, case.us_size = src.size, src.us_size
        self.cases.remove(case)
        self.cases.insert(self.cases.index(src) + 1, case)
        self.selected[sheet] = case

    def asks(self, name: str) -> bool:
        """Whether loading example ``name`` asks first (a case it replaces was edited)."""
        return any(self.selected[s].edited for s in wb_examples.load_example(name))

    def replace(self, name: str) -> None:
        """Example ``name`` on the sheets it fills, in the session's units; one level of undo kept (the cases
        before, and the cases there are right after: any other was added since)."""
        self.undo = (*copy.deepcopy((self.cases, self.selected)), self.units, name, list(self.cases))
        for sheet, case in wb_examples.load_example(name).items():
            entry = self.selected[sheet]
            entry.set_draft(copy.deepcopy(case), opened=True)
            entry.convert(self.units)

    def undo_replacement(self) -> None:
        """The cases before the replacement back, and the cases added since kept (after them)."""
        cases, selected, units, _, made = self.undo
        added = [c for c in self.cases if not any(c is m for m in made)]
        self.cases, self.selected, self.units = cases + added, selected, units
        self.undo = None

    def reload(self) -> None:
        """A new session from the link: the sheets' cases only, each as opened (a valid one with its vehicles'
        input forms made uniform, as :func:`workbench.link.cases_from_query` reads it)."""
        self.cases, selected = [], {}
        for sheet in SHEETS:
            old = self.selected[sheet]
            draft = copy.deepcopy(old.draft)
            try:
                draft = cs.normalize_forms(cs.check_sheet(draft, sheet))
            except Exception:                   # noqa: BLE001 -- a draft with problems: as it was
                pass
            case = self.add(draft)
            case.size = old.size                # the link keeps a form the draft does not tell
            selected[sheet] = case
        self.selected = selected
        self.undo = None
        self.example = wb_examples.DEFAULT_EXAMPLE


# ============================================================ what is typed ==

#: Realistic magnitudes by unit kind and system: (low, high).
REALISTIC = {
    "US": {"weight": (1500, 9000), "mass": (40, 300), "length": (0.5, 150), "speed": (5, 150), "angle": (-180, 360),
           "dimensionless": (0, 1.2), "inertia": (400, 6000), "yaw_rate": (-200, 200), "acceleration": (31.5, 32.5),
           "percent": (0, 100)},
    "SI": {"mass": (600, 4000), "length": (0.2, 45), "speed": (2, 45), "angle": (-180, 360), "dimensionless": (0, 1.2),
           "inertia": (500, 8000), "yaw_rate": (-200, 200), "acceleration": (9.6, 9.9), "percent": (0, 100)},
}
#: Hostile texts for a number field: (text, what the field commits; None: the field is emptied). "abc" is
#: typed key by key (Playwright cannot fill text into a number input); Chromium's number input reads it as
#: no number, so the field is emptied, as the HTML standard says.
HOSTILE = [("", None), (".5", 0.5), ("-0", -0.0), ("1e3", 1000.0), ("1e308", 1e308), ("abc", None),
           ("-2.5e-3", -0.0025), ("000123.4500", 123.45)]
NAMES = ["Sedan", "Pickup 2", "Veh 1 (eastbound)", "abc", "", "   ", "<b>bold</b> & 'quotes'", "Ünïcødé 💥 name",
         "x" * 120, "  padded  ", "#1; DROP TABLE cases", "1e308"]


def number_text(rng: random.Random, path: str, units: str) -> tuple[str, float | None]:
    """What the random user types into the number field at ``path``, and the value the field commits."""
    if rng.random() < 0.3:
        return rng.choice(HOSTILE)
    try:
        kind = spec_for(path).kind
    except ValueError:
        kind = "dimensionless"
    low, high = REALISTIC[units].get(kind, (0, 100))
    text = f"{rng.uniform(low, high):.{rng.choice((0, 1, 2, 3, 5))}f}"
    return text, float(text)


def name_text(rng: random.Random) -> tuple[str, str | None]:
    text = rng.choice(NAMES) if rng.random() < 0.6 else f"Case {rng.randrange(1000)}"
    return text, text if text.strip() else None


# ============================================================ the page ==

#: Counts the script runs the browser sees start (the app's data-test-script-state turning "running"), so
#: that :func:`settle` knows a run began even when it was over before anyone looked.
_RUN_COUNTER = """(() => {
  window.__ccRuns = 0;
  const seen = new MutationObserver(changes => {
    for (const c of changes)
      if (c.target.getAttribute && c.target.getAttribute('data-test-script-state') === 'running') window.__ccRuns++;
  });
  seen.observe(document, {attributes: true, subtree: true, attributeFilter: ['data-test-script-state']});
})();"""


def runs(page) -> int:
    return page.evaluate("() => window.__ccRuns || 0")


def settle(page, before: int, timeout: int = harness.RUN_TIMEOUT, quiet: int = 250) -> None:
    """:func:`harness.settle`, but a run seen starting since the count ``before`` (:data:`_RUN_COUNTER`) need not
    be waited for: wait up to 1.5 s for a run to start (none may: a click on a field), then for "notRunning"
    to hold ``quiet`` ms, every element rendered, no exception box."""
    try:
        page.wait_for_function(f"n => (window.__ccRuns || 0) > n || !!document.querySelector({harness.RUNNING!r})",
                               arg=before, timeout=1500)
    except PlaywrightTimeout:
        pass
    deadline = time.monotonic() + timeout / 1000
    while True:
        page.wait_for_selector(harness.IDLE, timeout=max(1000, int((deadline - time.monotonic()) * 1000)))
        page.wait_for_timeout(quiet)
        if page.locator(harness.IDLE).count() or time.monotonic() > deadline:
            break
    page.wait_for_selector(harness.IDLE, timeout=timeout)
    page.wait_for_function(f"() => !document.querySelector({harness.SKELETONS!r})", timeout=timeout)
    harness.assert_no_exception(page)


def units_option(page, system: str):
    group = harness.sidebar(page).get_by_role("radiogroup", name="Units")
    return group.locator('[data-testid="stRadioOption"]', has_text=system)


def menu_item(page, url_path: str):
    return harness.page_menu(page).get_by_role("radio", name=harness.menu_label(TITLES[url_path]), exact=True)


def sidebar_button(page, name: str):
    return harness.sidebar(page).get_by_role("button", name=name, exact=True)


def wait_title(page, url_path: str) -> None:
    page.locator('[data-testid="stHeading"] h1', has_text=TITLES[url_path]).wait_for(timeout=harness.RUN_TIMEOUT)


_FIELDS_JS = """() => {
  const out = {};
  for (const el of document.querySelectorAll('[class*="st-key-in-"]')) {
    for (const c of el.classList) {
      const m = /^st-key-in-c[0-9]+-[0-9]+-(.+)$/.exec(c);
      if (!m) continue;
      const input = el.querySelector('input, textarea');
      if (input) out[m[1].replace(/-/g, '.')] = [input.type, input.value,
                                                 input.checkVisibility({visibilityProperty: true})];
    }
  }
  return out;
}"""


def page_fields(page) -> dict[str, tuple[str, str, bool]]:
    """Every input of the form shown: case path -> (input type, text shown, whether it is in view: not in a
    closed expander)."""
    return {k: tuple(v) for k, v in page.evaluate(_FIELDS_JS).items()}


def number_fields(page) -> list[str]:
    """The number fields in view, by case path, sorted."""
    return sorted(p for p, (kind, _, seen) in page_fields(page).items() if kind == "number" and seen)


TEXT_FIELDS = ("name", "vehicles.0.name", "vehicles.1.name")


# ============================================================ comparing ==

def flat(value, path: str = "") -> dict:
    if isinstance(value, dict):
        return {k: v for key, item in value.items() for k, v in flat(item, f"{path}.{key}" if path else key).items()}
    if isinstance(value, list) and value and any(isinstance(v, (dict, list)) for v in value):
        return {k: v for i, item in enumerate(value) for k, v in flat(item, f"{path}.{i}").items()}
    return {path: value}


def difference(got, want) -> str:
    """The paths where ``got`` differs from ``want``, one a line."""
    if not isinstance(got, dict) or not isinstance(want, dict):
        return f"got {got!r}, expected {want!r}"
    g, w = flat(got), flat(want)
    lines = [f"  {p}: got {g.get(p, '<absent>')!r}, expected {w.get(p, '<absent>')!r}"
             for p in sorted(set(g) | set(w)) if not harness.same(g.get(p, "<absent>"), w.get(p, "<absent>"))]
    return "\n".join(lines) or "  (no path differs: the structure does)"


def shows(text: str, value) -> bool:
    """Whether a number field's text ``text`` shows ``value`` at the precision it shows it."""
    if value is None or not cs.is_number(value) or not math.isfinite(value):
        return text == ""
    try:
        shown = float(text)
    except ValueError:
        return False
    mantissa, _, exp = text.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    step = 10.0 ** (int(exp or 0) - decimals)
    return abs(shown - value) <= 0.51 * step + 1e-12 * abs(value)


def check(page, model: Model, tmp_path, download: bool) -> None:
    """The page, the address bar and (``download``) the downloaded file hold what the model holds."""
    url = urlparse(page.url)
    query = parse_qs(url.query)
    assert query.get("units") == [model.units], f"the link's units are {query.get('units')}, expected {model.units}"
    here = url.path.strip("/") or "colm"
    assert here == model.page, f"the page shown is {here!r}, expected {model.page!r}"
    held = harness.url_cases(page)
    for sheet in SHEETS:
        want = model.selected[sheet].draft
        assert sheet in held, f"the link holds no {sheet} case"
        assert harness.same(held[sheet], want), f"the link's {sheet} case differs from the model:\n" + difference(
            held[sheet], want)
    sheet = model.sheet
    if model.page in SHEETS:
        want = model.shown().draft
        wrong = []
        for path, (kind, text, _) in page_fields(page).items():
            value = get_value(want, path)
            if kind == "number":
                ok = shows(text, value)
            elif path in TEXT_FIELDS or path == "notes":     # a blank text typed shows as typed, the field removed
                ok = text == value if isinstance(value, str) else not text.strip()
            else:
                continue            # a crush profile's numbers as text, a choice shown by its label
            if not ok:
                wrong.append(f"  {path}: shows {text!r}, the case holds {value!r}")
        assert not wrong, "fields show other values than the case:\n" + "\n".join(wrong)
    if sheet is not None:
        shown = harness.sidebar(page).get_by_role("combobox", name=f"{SHEET_TITLES[sheet]} case shown").input_value()
        assert shown == model.label(sheet), f"the case choice shows {shown!r}, expected {model.label(sheet)!r}"
    if download and model.page in SHEETS:
        got = harness.download_case(page, tmp_path)
        assert harness.same(got, model.shown().draft), "the downloaded case differs from the model:\n" + difference(
            got, model.shown().draft)


# ============================================================ the random user ==

class User:
    """Chooses and performs operations at random (``rng``), keeping :class:`Model` in step."""

    def __init__(self, page, model: Model, rng: random.Random, log: list[str]):
        self.page, self.model, self.rng, self.log = page, model, rng, log
        self.reloaded = False           # the page was reloaded: its run counter started again
        self.says: str | None = None    # what an error message of the page must say after the step
        self.op = ""                    # the operation chosen (op_<name>)

    # ---------------------------------------------------------------- typing --

    def type_number(self, path: str, text: str) -> None:
        box = harness.field(self.page, path)
        if text == "abc":                       # keys, as a user types them (fill refuses text in a number input)
            box.focus()                         # (a click may land on the "Press Enter to apply" of a field typed into)
            box.press("Control+a")
            self.page.keyboard.type(text)
        else:
            box.fill(text)

    def fill_one(self, fields: list[str]) -> tuple[str, str, object]:
        """Type into one field of the sheet shown (a name, or one of the number fields ``fields``), without
        Enter: (path, text, value committed)."""
        m, rng = self.model, self.rng
        if rng.random() < 0.2:
            path = rng.choice(TEXT_FIELDS)
            text, value = name_text(rng)
            harness.field(self.page, path).fill(text)
        else:
            path = rng.choice(fields)
            text, value = number_text(rng, path, m.units)
            self.type_number(path, text)
        return path, text, value

    # ---------------------------------------------------------------- operations --

    def op_fill_click(self) -> str:
        """One field typed into, then at once a click on something else."""
        m, rng, page = self.model, self.rng, self.page
        fields = number_fields(page)
        path, text, value = self.fill_one(fields)
        sheet = m.sheet
        then = rng.choices(["field", "tab", "units", "new", "duplicate", "page", "example"],
                           [8, 2, 3, 2, 1, 3, 1])[0]
        if then == "field":
            other = rng.choice([p for p in fields + list(TEXT_FIELDS) if p != path])
            harness.field(page, other).click()
            m.type(sheet, path, value)
            what = f"click on {other}"
        elif then == "tab":
            page.keyboard.press("Tab")
            m.type(sheet, path, value)
            what = "Tab"
        elif then == "units":
            system = "SI" if m.units == "US" else "US"
            units_option(page, system).click()
            m.type(sheet, path, value)
            what = f"click on {system}" + self.switch(system)
        elif then == "new":
            sidebar_button(page, "New case").click()
            m.type(sheet, path, value)
            m.new_case(sheet)
            what = "click on New case"
        elif then == "duplicate":
            sidebar_button(page, "Duplicate").click()
            m.type(sheet, path, value)
            m.duplicate(sheet)
            what = "click on Duplicate"
        elif then == "page":
            target = rng.choices(list(PAGE_WEIGHTS), list(PAGE_WEIGHTS.values()))[0]
            menu_item(page, target).click()
            m.type(sheet, path, value)
            if target != m.page:
                wait_title(page, target)
            m.page = target
            what = f"click on page {target}"
        else:
            sidebar_button(page, "Load example").click()
            m.type(sheet, path, value)
            what = "click on Load example (" + self.answer(m.example) + ")"
        return f"type {text!r} into {path}, {what}"

    def op_fill_many(self) -> str:
        """Two to four fields filled back to back, the last one left with Tab or a click. The fields are chosen
        among those shown before the first is typed into (each value sent starts a run, which may be drawing
        the page while the next is chosen: the choice stays the seed's)."""
        m, page = self.model, self.page
        fields = number_fields(page)
        done, filled = [], set()
        for _ in range(self.rng.randint(2, 4)):
            path, text, value = self.fill_one(fields)
            m.type(m.sheet, path, value)
            done.append(f"{text!r} into {path}")
            filled.add(path)
        if self.rng.random() < 0.5:
            page.keyboard.press("Tab")
            end = "Tab"
        else:
            other = self.rng.choice([p for p in fields if p not in filled])
            harness.field(page, other).click()
            end = f"click on {other}"
        return "type " + ", ".join(done) + f", {end}"

    def switch(self, system: str) -> str:
        """The model's unit switch after a click on ``system``; a refused switch must be said."""
        if self.model.switch_units(system):
            return ""
        self.says = "The units were not switched"
        return " (refused)"

    def op_units(self) -> str:
        system = "SI" if self.model.units == "US" else "US"
        units_option(self.page, system).click()
        return f"units {system}" + self.switch(system)

    def op_new(self) -> str:
        sidebar_button(self.page, "New case").click()
        self.model.new_case(self.model.sheet)
        return "New case"

    def op_duplicate(self) -> str:
        sidebar_button(self.page, "Duplicate").click()
        self.model.duplicate(self.model.sheet)
        return "Duplicate"

    def op_example(self) -> str:
        """Choose an example in "Example to load" (its own run), press Load example, answer the question."""
        m, page = self.model, self.page
        name = self.rng.choice(list(wb_examples.EXAMPLES))
        if name != m.example:
            before = runs(page)
            harness.sidebar(page).get_by_role("combobox", name="Example to load").click()
            page.get_by_role("option", name=name, exact=True).click()
            settle(page, before)
            m.example = name
        sidebar_button(page, "Load example").click()
        return f"Load example {name!r} ({self.answer(name)})"

    def answer(self, name: str) -> str:
        """After a click on Load example: the question answered when the model says it is asked."""
        m, page = self.model, self.page
        if not m.asks(name):
            m.replace(name)
            return "not asked"
        before = runs(page)
        settle(page, before)
        replace = self.rng.random() < 0.6
        button = sidebar_button(page, "Replace" if replace else "Keep mine")
        try:
            button.wait_for(timeout=5000)
        except PlaywrightTimeout:
            raise AssertionError(f"loading {name!r} over an edited case did not ask first") from None
        button.click()
        if replace:
            m.replace(name)
        return "asked: Replace" if replace else "asked: Keep mine"

    def op_choose(self) -> str:
        """Another case of the library shown on the sheet, chosen by its text in the case choice."""
        m, page = self.model, self.page
        sheet = m.sheet
        case, text = self.rng.choice([(c, t) for c, t in m.labels(sheet) if c is not m.selected[sheet]])
        harness.sidebar(page).get_by_role("combobox", name=f"{SHEET_TITLES[sheet]} case shown").click()
        page.get_by_role("option", name=text, exact=True).click()
        m.selected[sheet] = case
        return f"show the case {text!r}"

    def op_undo(self) -> str:
        what = self.model.undo[3]
        sidebar_button(self.page, f"Undo: restore the cases before {what}").click()
        self.model.undo_replacement()
        return f"Undo ({what})"

    def op_page(self) -> str:
        m = self.model
        target = self.rng.choices([p for p in PAGE_WEIGHTS if p != m.page],
                                  [w for p, w in PAGE_WEIGHTS.items() if p != m.page])[0]
        menu_item(self.page, target).click()
        wait_title(self.page, target)
        m.page = target
        return f"page {target}"

    def op_reload(self) -> str:
        self.reloaded = True
        self.page.reload(wait_until="domcontentloaded")
        wait_title(self.page, self.model.page)
        self.model.reload()
        return "reload"

    def choose(self) -> str:
        m = self.model
        ops = {"units": 8, "page": 8, "reload": 2, "example": 4}
        if m.page in SHEETS:
            ops.update(fill_click=34, fill_many=10, new=5, duplicate=4)
        if m.sheet is not None and sum(c.draft.get("method") == m.sheet for c in m.cases) > 1:
            ops["choose"] = 4
        if m.undo is not None:
            ops["undo"] = 2
        self.op = self.rng.choices(list(ops), list(ops.values()))[0]
        return getattr(self, f"op_{self.op}")()


@pytest.mark.parametrize("seed, steps", run_plan(), ids=[f"seed{s}" for s, _ in run_plan()])
def test_random_use_keeps_every_value_typed(page, server, tmp_path, seed, steps):
    """A seeded random user's ``steps`` operations; after each, the page, the link and now and then the
    downloaded file hold the model's cases (see the module docstring)."""
    page.add_init_script(_RUN_COUNTER)
    rng = random.Random(seed)
    model = Model()
    log: list[str] = []
    started = time.monotonic()
    harness.open_app(page, server.url)
    check(page, model, tmp_path, download=True)
    for k in range(1, steps + 1):
        user = User(page, model, rng, log)
        try:
            t0, before = time.monotonic(), runs(page)
            log.append(f"{k:4d}: " + user.choose())
            page.mouse.move(VIEWPORT_CORNER[0], VIEWPORT_CORNER[1])     # no tooltip left over the next target
            settle(page, -1 if user.reloaded else before)
            if user.says is not None:
                errors = " ".join(harness.alerts(page, "error"))
                assert user.says in errors, f"the page does not say {user.says!r}; its errors: {errors!r}"
            check(page, model, tmp_path, download=k % DOWNLOAD_EVERY == 0 or k == steps)
            log[-1] += f" [{time.monotonic() - t0:.1f} s]"
        except Exception as exc:        # noqa: BLE001 -- any failure is reported with what led to it
            if len(log) < k:
                log.append(f"{k:4d}: {user.op or 'choosing an operation'}: failed before it was done")
            raise AssertionError(
                f"seed {seed}, step {k} of {steps}: {exc}\n"
                f"repeat: CRASHCALC_RANDOM_SEED={SEED} CRASHCALC_RANDOM_STEPS={STEPS} .venv/bin/python -m pytest -q "
                f"tests/browser/test_random_use.py -k seed{seed} -p no:cacheprovider\n"
                f"operations:\n" + "\n".join(log)) from exc
    print(f"seed {seed}: {steps} steps in {time.monotonic() - started:.0f} s")
    if os.environ.get("CRASHCALC_RANDOM_LOG"):
        print("\n".join(log))


# ============================================================ what the model found ==
#
# Each of these failed on the main of its day (606dcf2): a unit switch that could not write the case in the
# other units, an Undo that removed a case added after the example it undid, two cases of one name.

def _switch_after_typing(page, server, start: str, path: str, text: str, system: str) -> None:
    """Open the app in ``start`` units, type ``text`` into ``path`` and, at once, click ``system``."""
    harness.open_app(page, server.url)
    if start != "US":
        harness.set_units(page, start)
    harness.field(page, path).fill(text)
    units_option(page, system).click()
    harness.settle(page)


def _refused(page, start: str, path: str, value, field_name: str) -> dict:
    """The switch was refused with a message naming the field, and the value typed is kept as typed."""
    assert parse_qs(urlparse(page.url).query)["units"] == [start]
    assert harness.sidebar(page).get_by_role("radiogroup", name="Units").get_by_role("radio", name=start).is_checked()
    errors = " ".join(harness.alerts(page, "error"))
    assert "The units were not switched" in errors and field_name in errors, errors
    held = harness.url_cases(page)["colm"]
    assert get_value(held, path) == value
    return held


def test_a_huge_mass_and_a_switch_to_us_keep_the_mass_and_the_page(page, server, tmp_path):
    """1e308 kg typed in SI, then US clicked: the weight overflowed to infinity, the sidebar raised on it, and the
    page became Streamlit's "This app has encountered an error" on every run after: the case and the session were
    lost (a reload brought back the case before the value). The switch is refused, naming the field."""
    _switch_after_typing(page, server, "SI", "vehicles.0.mass", "1e308", "US")
    held = _refused(page, "SI", "vehicles.0.mass", 1e308, "vehicles.0.mass")
    assert harness.field(page, "vehicles.0.mass").input_value() == "1.00e+308"
    assert harness.same(harness.download_case(page, tmp_path), held)
    harness.field(page, "vehicles.0.mass").fill("1200")             # corrected, the switch goes through
    units_option(page, "US").click()
    harness.settle(page)
    assert get_value(harness.url_cases(page)["colm"], "vehicles.0.weight") == pytest.approx(
        1200 / 0.45359237, rel=1e-9)


def test_g_zero_and_a_switch_to_si_say_why_the_units_stay(page, server):
    """g = 0 typed in US (weights given), then SI clicked: the conversion divided by zero; the page showed
    "Something went wrong in switching the units" and the server logged a traceback. The switch is refused,
    naming g."""
    _switch_after_typing(page, server, "US", "g", "0", "SI")
    assert get_value(_refused(page, "US", "g", 0.0, "g"), "vehicles.0.weight") == 2500
    assert not page.get_by_text("Something went wrong", exact=False).count()


def test_g_zero_and_a_switch_to_us_keep_the_masses(page, server):
    """g = 0 typed in SI (masses given), then US clicked: every weight became 0 lb (m g with g = 0), and the masses
    typed were lost without a word; switching back divided by zero. The switch is refused, naming g."""
    _switch_after_typing(page, server, "SI", "g", "0", "US")
    held = _refused(page, "SI", "g", 0.0, "g")
    assert get_value(held, "vehicles.0.mass") == pytest.approx(2500 * 0.45359237, rel=1e-9)


def test_undo_of_an_example_keeps_a_case_added_after_it(page, server, tmp_path):
    """An example loaded, then New case and a case typed into it, then Undo (to have the cases before the example
    back): the new case and everything typed into it were gone from the library, with no undo of that (Undo put
    back the library as it stood before the example). Undo restores the cases the example replaced, and keeps
    the cases added since."""
    harness.open_app(page, server.url)
    harness.load_example(page, "Example 1")
    sidebar_button(page, "New case").click()
    harness.settle(page)
    harness.field(page, "name").fill("Mine")
    harness.field(page, "vehicles.0.weight").fill("3100")
    sidebar_button(page, "Undo: restore the cases before Example 1").click()     # the weight blurred by the click
    harness.settle(page)
    assert harness.url_cases(page)["colm"]["name"] == "Example 1 continued"
    harness.sidebar(page).get_by_role("combobox", name="COLM case shown").click()
    page.get_by_role("option", name="Mine (edited)", exact=True).click()
    harness.settle(page)
    mine = {"method": "colm", "units": "US", "name": "Mine", "vehicles": [{"weight": 3100.0}, {}]}
    assert harness.url_cases(page)["colm"] == mine
    assert harness.download_case(page, tmp_path) == mine


def test_two_cases_of_one_name_keep_the_sheet_on_the_case_shown(page, server, tmp_path):
    """Two COLM cases named alike ("Twin", both edited), the first one shown: the next value typed went into it,
    and then the sheet showed the other one (Streamlit's selectbox sends a choice back as the text it shows, and
    reads a text two options share as the last of them): the value typed vanished from the screen, and what was
    typed next went into the other case. The random user met it after an Undo (seed 16000, step 65)."""
    harness.open_app(page, server.url)
    sidebar_button(page, "Duplicate").click()
    harness.settle(page)
    harness.field(page, "name").fill("Twin")
    harness.field(page, "name").press("Tab")
    harness.settle(page)
    harness.sidebar(page).get_by_role("combobox", name="COLM case shown").click()
    page.get_by_role("option", name="Example 1 continued", exact=True).click()
    harness.settle(page)
    harness.field(page, "name").fill("Twin")
    harness.field(page, "name").press("Tab")
    harness.settle(page)
    for k, weight in enumerate(("2600", "2700")):
        harness.field(page, "vehicles.0.weight").fill(weight)
        harness.field(page, "vehicles.0.weight").press("Tab")
        harness.settle(page)
        held = harness.url_cases(page)["colm"]
        assert held["name"] == "Twin" and held["vehicles"][0]["weight"] == float(weight), k
        assert harness.field(page, "vehicles.0.weight").input_value() == f"{weight}.0", k
