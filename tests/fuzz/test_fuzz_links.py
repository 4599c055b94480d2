"""Hostile links through the workbench (AppTest): the address a user pastes, hand-edits or gets cut short.

A link (:mod:`workbench.link`) holds each sheet's draft as base64url of zlib-compressed JSON
(``?units=US&colm=...&pim=...``) and the input forms the drafts' fields do not tell (``forms=``, encoded the
same way). Drawn here: drafts broken the way no form writes them (:func:`tests.fuzz.strategies.hostile_case`'s
mutations, and wrong units, NaN and Infinity literals, integers of thousands of digits, deep nesting,
20,000-character names in any script), parts broken on the way (garbage, truncated compression, a zlib
bomb, the standard base64 alphabet, padding, a part over the length limit), and the address itself
(unknown parameters, repeated ones, units that are none, hostile ``forms``).

Whatever the link, the first run shows no exception and no traceback; each sheet the link names holds
either its draft, taken as written (a valid case with its input forms made uniform, as an opened file's),
with its input problems said, or the default example, with a message naming the part it could not read;
and the pages showing the sheets (each sheet's own, the comparison, and one of the analysis pages, the
Scenarios and the Cases page, drawn) render without the fault message.

Each example is four or five app runs (most under a second: a refused part shows the cached default),
so the CI profile runs 22 of each (derandomized: the same ones every run, about 40 s on the 2-core
machine); run long with ``pytest tests/fuzz/test_fuzz_links.py --hypothesis-profile nightly`` (750 of each,
about 15 minutes): its first runs found the drafts with a lone surrogate, with numbers a unit switch
overflows and with integers too large for a float that crashed the first run.
"""

from __future__ import annotations

import base64
import copy
import json
import zlib

import pytest
from hypothesis import given
from hypothesis import strategies as st

from crashcalc import case as cs
from tests.app.helpers import errors, new_app, warnings, workspace
from tests.fuzz.strategies import MUTATIONS, RAW_NUMBERS, SEEDS, TEXTS, Raw, dumps, json_values, wrong_types
from tests.helpers import examples as share
from workbench import examples, link
from workbench.workspace import SHEETS

pytestmark = pytest.mark.filterwarnings("ignore:Generating overly large repr")    # 20,000-character names

FAULT = "Something went wrong in "              # workbench.events._fault_box
UNREADABLE = "The link's cases could not all be read"  # workbench.session.init
#: The pages showing a sheet's case: its own, and those working on either sheet.
SHEET_PAGES = {"colm": "pages/colm.py", "pim": "pages/pim.py"}
OTHER_PAGES = ["pages/reconstruct.py", "pages/uncertainty.py", "pages/whatif.py",
               "pages/scenarios.py", "pages/cases.py"]


# ------------------------------------------------------------------ drafts --

def _seeds(sheet: str) -> list[str]:
    return sorted(name for name, case in SEEDS.items() if case.get("method") == sheet)


def _number_fields(case) -> list[tuple[dict, str]]:
    vehicles = case.get("vehicles") if isinstance(case, dict) else None
    out = [(case, k) for k, v in case.items() if cs.is_number(v)] if isinstance(case, dict) else []
    for veh in vehicles if isinstance(vehicles, list) else []:
        if isinstance(veh, dict):
            out += [(veh, k) for k, v in veh.items() if cs.is_number(v)]
    return out


def _raw_number(draw, case):
    """A number field written as NaN, Infinity, 1e999 or an integer of thousands of digits."""
    fields = _number_fields(case)
    if fields:
        where, key = draw(st.sampled_from(fields))
        where[key] = Raw(draw(st.sampled_from(RAW_NUMBERS)))


def _long_name(draw, case):
    case["name"] = draw(st.sampled_from(["x", "\u00fc", "\u0645", "\U0001f697", "\u202e", "\\", "\""])) * 20_000


def _deep(draw, case):
    depth = draw(st.sampled_from([3, 8, 9, 60, 5000]))
    key = draw(st.sampled_from(["notes", "reconstruct", "uncertainty", "name"]))
    case[key] = Raw("[" * depth + "1" + "]" * depth)


def _units(draw, case):
    case["units"] = draw(st.one_of(st.sampled_from(["US", "SI", "us", "si", "", "metric", "furlongs", None]),
                                   wrong_types))


def _block(draw, case):
    key = draw(st.sampled_from(["reconstruct", "uncertainty", "ranges"]))
    case[key] = draw(st.one_of(json_values, st.fixed_dictionaries(
        {}, optional={"unknowns": wrong_types, "evidence": wrong_types, "inputs": wrong_types, "n": json_values})))


LINK_MUTATIONS = [*MUTATIONS, _raw_number, _raw_number, _long_name, _deep, _units, _block]


@st.composite
def drafts(draw, sheet: str):
    """A draft of ``sheet`` as a hand-edited link holds it: one of the sheet's examples with 0 to 3 hostile
    edits (the method may be another's), as a JSON object that may hold NaN, Infinity and huge integers."""
    case = copy.deepcopy(SEEDS[draw(st.sampled_from(_seeds(sheet)))])
    for _ in range(draw(st.integers(0, 3))):
        draw(st.sampled_from(LINK_MUTATIONS))(draw, case)
    return case


# ------------------------------------------------------------------ link parts --

def encoded(data: bytes) -> str:
    """A link part as workbench.link writes one: base64url, no padding, of zlib-compressed bytes."""
    return base64.urlsafe_b64encode(zlib.compress(data, 9)).decode("ascii").rstrip("=")


B64URL = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_"
#: Text of a parameter as an address carries it (anything but lone surrogates, which no URL holds).
param_texts = st.one_of(st.sampled_from(TEXTS), st.text(max_size=30))


@st.composite
def broken_parts(draw, data: bytes) -> str:
    """The part of ``data`` broken on its way: cut short, padded, in the standard alphabet, garbage, a bomb."""
    good = encoded(data)
    how = draw(st.integers(0, 8))
    if how == 0:                                 # truncated compression (a mail client cut the link)
        raw = zlib.compress(data, 9)
        return base64.urlsafe_b64encode(raw[:draw(st.integers(0, max(0, len(raw) - 1)))]).decode().rstrip("=")
    if how == 1:                                 # the text cut anywhere
        return good[:draw(st.integers(0, max(0, len(good) - 1)))]
    if how == 2:                                 # padding kept, or too much of it
        return good + "=" * draw(st.integers(1, 3))
    if how == 3:                                 # the standard alphabet, as another tool writes base64
        return base64.b64encode(zlib.compress(data, 9)).decode()
    if how == 4:                                 # base64url of what is not zlib
        return base64.urlsafe_b64encode(data[:200] or b"x").decode().rstrip("=")
    if how == 5:                                 # a zlib bomb: small in the link, over the case limit inflated
        return encoded(b'{"method": "colm", "notes": "' + b" " * (cs.MAX_CASE_BYTES + 10) + b'"}')
    if how == 6:                                 # over the length limit
        return draw(st.sampled_from(["A", good[:1] or "A"])) * (link.MAX_LINK_CHARS + draw(st.integers(1, 50)))
    if how == 7:                                 # characters of the alphabet, no case behind them
        return draw(st.text(alphabet=B64URL, min_size=1, max_size=80))
    return draw(st.one_of(st.text(max_size=40), st.sampled_from(["", " ", "%", "null", "=", "==", *TEXTS])))


@st.composite
def parts(draw, sheet: str) -> str:
    """A link's part for ``sheet``: mostly a hostile draft well encoded, sometimes a part broken on its way."""
    text = dumps(draw(drafts(sheet)), ensure_ascii=draw(st.booleans()))
    data = text.encode("utf-8", "surrogatepass")
    return encoded(data) if draw(st.integers(0, 4)) else draw(broken_parts(data))


@st.composite
def forms_parts(draw) -> str:
    """``forms=``: the forms a link keeps (any kind, any form, known or not), hostile JSON, or garbage."""
    known = st.sampled_from(["size", "rest", "velocity", "inertia", "point", "heading", "object", "crush",
                             "separation.0", "separation.1", "axes", "ratio", "nonsense"])
    chosen = st.dictionaries(known, st.one_of(st.sampled_from(["mass", "weight", "polar", "xy", "fixed", "travel",
                                                               "speed", "measured", "sae", ""]), json_values),
                             max_size=4)
    value = draw(st.one_of(st.fixed_dictionaries({}, optional={"colm": chosen, "pim": chosen, "x": json_values}),
                           json_values))
    data = dumps(value).encode("utf-8", "surrogatepass")
    return encoded(data) if draw(st.booleans()) else draw(broken_parts(data))


@st.composite
def links(draw, hostile_parts: bool) -> dict:
    """Query parameters of a hostile link (lists: a repeated parameter; the last is the one read)."""
    params: dict = {}
    for sheet in SHEETS:
        if draw(st.booleans()):
            params[sheet] = draw(parts(sheet)) if hostile_parts else encoded(
                dumps(draw(drafts(sheet))).encode("utf-8", "surrogatepass"))
    if not params:
        sheet = draw(st.sampled_from(SHEETS))
        params[sheet] = draw(parts(sheet))
    units = draw(st.one_of(st.none(), st.sampled_from(["US", "SI"]), param_texts))
    if units is not None:
        params["units"] = units
    if draw(st.integers(0, 3)) == 0:
        params["forms"] = draw(forms_parts())
    if hostile_parts:
        for key in draw(st.lists(st.sampled_from(["page", "embed", "colm ", "COLM", "units[]", "x" * 300, "", "_"]),
                                 max_size=2)):
            params[key] = draw(param_texts)
        for key in draw(st.lists(st.sampled_from(sorted(params)), max_size=2, unique=True)):
            extra = draw(st.one_of(st.sampled_from(["", "x", "US"]), parts(draw(st.sampled_from(SHEETS)))))
            params[key] = [extra, params[key]]   # repeated: Streamlit reads the last
    return params


# ------------------------------------------------------------------ what the page must show --

def last(value):
    return value[-1] if isinstance(value, list) else value


def read_back(part: str, sheet: str):
    """What the link's part holds for the form, read as a case file is (None: nothing a form can show)."""
    try:
        draft = link.decode_case(part)
    except ValueError:
        return None
    return draft if link.draft_shape_problem(draft, sheet) is None else None


def as_kept(draft: dict, sheet: str) -> dict:
    """The draft as the sheet keeps it: a valid case with its input forms made uniform, anything else as is."""
    try:
        return cs.normalize_forms(cs.check_sheet(draft, sheet))
    except (ValueError, TypeError, KeyError, AttributeError):
        return draft


def texts_of(at) -> list[str]:
    return [x.value for x in (*at.markdown, *at.caption, *at.error, *at.warning, *at.info, *at.success, *at.code)]


def assert_clean(at, where: str) -> None:
    assert not at.exception, (where, [e.value for e in at.exception])
    assert not [t for t in texts_of(at) if "Traceback" in t], where
    assert not [e for e in errors(at) if e.startswith(f"**{FAULT}")], (where, errors(at))


def check_link(params: dict, other: str) -> None:
    at = new_app(params)
    at.run()
    assert_clean(at, "the first run")
    ws = workspace(at)
    said = [e for e in errors(at) if e.startswith(UNREADABLE)]
    assert len(said) <= 1
    defaults = examples.load_example(examples.DEFAULT_EXAMPLE)
    for sheet in SHEETS:
        if sheet not in params:
            continue
        linked = read_back(last(params[sheet]), sheet)
        shown = ws.draft(sheet)
        if linked is None:                        # unreadable: the default example, and a word naming the part
            assert said and f" {sheet}: " in said[0], (sheet, errors(at))
            assert shown["name"] == defaults[sheet]["name"]
            continue
        units = linked.get("units") or cs.DEFAULT_UNITS
        if units == ws.units:                    # not converted: the draft exactly as written
            assert json.loads(json.dumps(shown)) == json.loads(json.dumps(as_kept(linked, sheet))), sheet
        else:                                    # converted to the session's units: still the link's case
            assert shown.get("name") == linked.get("name") and shown["units"] == ws.units, sheet
    problems = [s for s in SHEETS if s in params and read_back(last(params[s]), s) is not None
                and cs.check(workspace(at).draft(s)).errors]
    if problems:
        assert [w for w in warnings(at) if "with input problems" in w], (problems, warnings(at))
    for page in [SHEET_PAGES[s] for s in SHEETS if s in params] + ["pages/compare.py", other]:
        at = open_page_clean(at, page)


def open_page_clean(at, page: str):
    at.switch_page(page)
    at.run()
    assert_clean(at, page)
    assert at.title, page
    return at


@share(0.15)
@given(params=links(hostile_parts=False), other=st.sampled_from(OTHER_PAGES))
def test_a_link_holding_any_draft_opens_it_as_written_or_says_which_part_it_could_not_read(params, other):
    check_link(params, other)


@share(0.15)
@given(params=links(hostile_parts=True), other=st.sampled_from(OTHER_PAGES))
def test_a_link_broken_on_its_way_opens_with_a_word_never_a_traceback(params, other):
    check_link(params, other)
