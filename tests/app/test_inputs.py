"""The workbench never loses, invents or ignores an input (issue 6), through AppTest.

Each finding of the issue has its test here, at the AppTest level (the browser tests in
tests/browser/test_inputs.py drive the same at a user's speed): an emptied field, out-of-range
values, absurd magnitudes in every field and in a link, a goal seek over the crush angle, asking
before an example replaces an edited case and undoing it, editable notes, stale messages. The last
test is a property: random sequences of edits, page, unit and form switches and example loads,
after each of which the inputs shown are the case in the session and the results shown are that
case's.
"""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from crashcalc import case as cs
from tests.app.helpers import (rendered, case_of, errors, form_choice, layout, load_example, open_page, result_tables, run,
                               set_units, shown, start, successes, text_widget, warnings, widget, workspace)
from tests.helpers import examples
from workbench import link, sheets, tables
from workbench.widgets import sae_value


def problems_shown(at) -> list[str]:
    return [e for e in errors(at) if "input problem" in e]


def red(at) -> list[str]:
    """The problems shown beside fields (red captions)."""
    return [rendered(c.value) for c in at.caption if c.value.startswith(":red[")]


# ------------------------------------------------------------------ findings 2 and 3 --

def test_an_emptied_field_is_required_not_its_minimum():
    """Finding 2: an emptied weight became 1.0 lb and the sheet reported 95,824 ft/s."""
    at = start()
    widget(at, "colm", "vehicles.1.weight").set_value(None)
    run(at)
    assert widget(at, "colm", "vehicles.1.weight").value is None          # shown empty, as the user left it
    assert "weight" not in case_of(at, "colm")["vehicles"][1]              # nothing invented in the case
    assert any("Required" in c for c in red(at))
    (msg,) = problems_shown(at)
    assert "vehicles.1.weight" in msg and not result_tables(at)            # no results of another case
    assert [b.label for b in at.get("download_button") if b.label.startswith("Download the COLM case")] == [
        "Download the COLM case (JSON, 1 input problem)"]                 # the draft, said to have a problem


@pytest.mark.parametrize("sheet, path, value, needle", [
    ("colm", "vehicles.0.weight", -3500.0, "greater than 0 lb; got -3500"),
    ("colm", "vehicles.1.weight", 0.0, "greater than 0 lb; got 0"),
    ("colm", "vehicles.0.drag_factor", 0.0, "in (0, 2]; got 0"),
    ("colm", "vehicles.1.drag_factor", 2.5, "in (0, 2]; got 2.5"),
    ("colm", "g", 0.0, "greater than 0 ft/s²; got 0"),
    ("pim", "restitution", 1.5, "in [0, 1]; got 1.5"),
    ("pim", "restitution", -0.5, "in [0, 1]; got -0.5"),
    ("pim", "vehicles.0.yaw_inertia", 0.0, "greater than 0 lb-ft-s²; got 0"),
], ids=["W-3500", "W0", "f0", "f2.5", "g0", "e1.5", "e-0.5", "I0"])
def test_an_out_of_range_value_is_kept_shown_and_marked(sheet, path, value, needle):
    """Finding 3: typed out-of-range values stayed in the box while results and downloads kept the old value."""
    at = start(None if sheet == "colm" else f"pages/{sheet}.py")
    widget(at, sheet, path).set_value(value)
    run(at)
    assert widget(at, sheet, path).value == value                          # the typed value, not a clamp
    assert cs.get_path(case_of(at, sheet), path) == value                  # in the case the session holds
    assert any(needle in c for c in red(at)), red(at)
    assert problems_shown(at) and not result_tables(at)
    title = "COLM" if sheet == "colm" else "PIM"
    assert [b.label for b in at.get("download_button") if b.label.startswith(f"Download the {title} case")] == [
        f"Download the {title} case (JSON, 1 input problem)"]
    # fixing it brings the results back, those of the fixed case
    good = cs.get_path(cs.load(f"examples/{'colm_example1_continued' if sheet == 'colm' else 'pim_example1'}.json"),
                       path) if path != "g" else 32.17404855643045
    widget(at, sheet, path).set_value(good)
    run(at)
    assert not problems_shown(at) and result_tables(at)


def test_a_problem_in_an_analysis_block_does_not_hide_the_sheet():
    """A half-filled reconstruct block is the Reconstruct page's problem: the sheet keeps its results and says so;
    the file and the link hold the draft as it is, said to have problems."""
    at = start()
    workspace(at).set_value(workspace(at).selected["colm"], "reconstruct", {"unknowns": [{"path": "bounce"}]})
    run(at)
    assert result_tables(at) and not problems_shown(at)
    assert any("reconstruct block has" in w and "Reconstruct page" in w for w in warnings(at))
    (label,) = [b.label for b in at.get("download_button") if b.label.startswith("Download the COLM case")]
    assert "input problem" in label


# ------------------------------------------------------------------ finding 4 --

def _numeric_paths(at, sheet):
    entry = workspace(at).entry(sheet)
    prefix = f"in:{entry.id}:{entry.revision}:"
    return [w.key[len(prefix):] for w in at.number_input if w.key and w.key.startswith(prefix)]


@pytest.mark.parametrize("sheet", ["colm", "pim"])
@pytest.mark.parametrize("magnitude", [1e308, -1e308, 1e50])
def test_absurd_magnitudes_in_every_field_never_raise(sheet, magnitude):
    """Finding 4: a displayed value of 1e30 or more raised decimal.InvalidOperation and the results vanished."""
    at = start(None if sheet == "colm" else f"pages/{sheet}.py")
    for path in _numeric_paths(at, sheet):
        fresh = start(None if sheet == "colm" else f"pages/{sheet}.py")
        widget(fresh, sheet, path).set_value(magnitude)
        run(fresh)                                              # no exception element (run() asserts it)
        assert widget(fresh, sheet, path).value == magnitude, path
        shown_any = result_tables(fresh) or problems_shown(fresh) or any("cannot be solved" in e for e in errors(fresh))
        assert shown_any, path
        for t in result_tables(fresh):                          # never a "nan" cell; n/a only with its warning
            cells = t.value.to_numpy().ravel().tolist()
            assert "nan" not in cells and "inf" not in cells, path
            if "n/a" in cells:
                assert any("Undefined value" in w for w in warnings(fresh)), path


def test_a_link_with_1e308_shows_the_case_and_its_refusal():
    case = cs.load("examples/pim_example2.json")
    case["vehicles"][1]["impact_distance"] = 1e308
    params, _ = link.query_params_for({"pim": case}, "US")
    at = start("pages/pim.py", query=params)
    assert widget(at, "pim", "vehicles.1.impact_distance").value == 1e308
    assert any("cannot be solved" in e or "input problem" in e for e in errors(at)) or result_tables(at)


def test_huge_values_show_in_scientific_notation():
    assert sheets.format_number(1e308, sheets.F2) == "1.000E+308"
    assert sheets.format_number(-1.5e30, sheets.E1) == "-1.500E+30"


# ------------------------------------------------------------------ finding 5 --

def test_goal_seek_over_the_crush_angle():
    """Finding 5: a goal seek on Γ always failed with a broadcast error."""
    at = load_example(start(), "Example 1")
    at.selectbox(key="seek_vary").select("crush_angle")
    at.selectbox(key="seek_target").select("restitution")
    at.number_input(key="seek_value").set_value(0.0)
    at.button(key="seek_solve").click()
    run(at)
    msgs = [s for s in successes(at) if "Goal seek" in s]
    assert msgs and "crush angle" in msgs[0], errors(at)
    gamma = case_of(at, "colm")["crush_angle"]
    assert widget(at, "colm", "crush_angle").value == gamma
    assert abs(float(shown(at, layout(at, "colm"), "restitution"))) < 0.005


# ------------------------------------------------------------------ finding 6 --

def test_loading_an_example_over_an_edited_case_asks_and_can_be_undone():
    at = start()
    widget(at, "colm", "vehicles.0.drag_factor").set_value(0.6543)
    run(at)
    load_example(at, "Example 2", confirm=False)
    assert any("Replace your edited" in w for w in warnings(at))
    assert case_of(at, "colm")["vehicles"][0]["drag_factor"] == 0.6543      # nothing replaced yet
    at.button(key="pending_keep").click()
    run(at)
    assert case_of(at, "colm")["vehicles"][0]["drag_factor"] == 0.6543
    load_example(at, "Example 2")                                          # ... and this time "Replace"
    assert case_of(at, "pim")["name"] == "Example 2 (planar)"
    assert case_of(at, "colm")["vehicles"][0]["drag_factor"] != 0.6543
    undo = [b for b in at.button if b.key == "undo"]
    assert undo and "Example 2" in undo[0].label
    undo[0].click()
    run(at)
    assert case_of(at, "colm")["vehicles"][0]["drag_factor"] == 0.6543
    assert widget(at, "colm", "vehicles.0.drag_factor").value == 0.6543
    assert not [b for b in at.button if b.key == "undo"]                    # one level


def test_an_unedited_case_is_replaced_without_asking_and_undo_still_works():
    at = load_example(start(), "Example 1", confirm=False)
    assert not any("Replace your edited" in w for w in warnings(at))
    assert case_of(at, "colm")["vehicles"][0]["drag_factor"] == 0.7
    at.button(key="undo").click()
    run(at)
    assert case_of(at, "colm")["vehicles"][0]["drag_factor"] == pytest.approx(0.5640148)


def test_an_upload_over_an_edited_case_asks_first():
    at = start()
    widget(at, "colm", "vehicles.1.drag_factor").set_value(0.61)
    run(at)
    data = open("examples/colm_example1.json", "rb").read()
    at.file_uploader[0].set_value(("ex1.json", data, "application/json"))
    run(at)
    assert any("Replace your edited COLM case with ex1.json" in w for w in warnings(at))
    at.button(key="pending_replace").click()
    run(at)
    assert case_of(at, "colm")["vehicles"][1]["drag_factor"] == 0.7
    assert any("Opened ex1.json" in s for s in successes(at))


def test_an_upload_over_the_limit_is_refused_by_the_one_limit():
    case = json.loads(open("examples/colm_example1.json").read())
    case["notes"] = "x" * cs.MAX_CASE_BYTES
    at = start()
    at.file_uploader[0].set_value(("big.json", json.dumps(case).encode(), "application/json"))
    run(at)
    assert any("big.json was not loaded" in e and cs.LIMIT_TEXT in e for e in errors(at))


def test_notes_are_editable_plain_text_and_a_new_case_starts_empty():
    at = start()
    notes = text_widget(at, "colm", "notes")
    notes.input("Measured on site, 2026-12-01. ![t](http://host/track.png)")
    run(at)
    assert case_of(at, "colm")["notes"].startswith("Measured on site")
    text_widget(at, "colm", "notes").input("")
    run(at)
    assert "notes" not in case_of(at, "colm")                               # cleared
    at.button(key="new_case").click()
    run(at)
    if any(b.key == "pending_replace" for b in at.button):
        at.button(key="pending_replace").click()
        run(at)
    case = case_of(at, "colm")
    assert case["vehicles"] == [{}, {}] and "notes" not in case
    assert widget(at, "colm", "vehicles.0.drag_factor").value is None
    assert problems_shown(at) and not result_tables(at)


def test_a_message_is_shown_once():
    at = load_example(start(), "Example 1")
    assert any("Loaded Example 1" in s for s in successes(at))
    widget(at, "colm", "vehicles.0.drag_factor").set_value(0.69)
    run(at)
    assert not any("Loaded Example 1" in s for s in successes(at))


# ------------------------------------------------------------------ the property --

PATHS = {
    "colm": ["vehicles.0.weight", "vehicles.1.drag_factor", "vehicles.0.rest.1", "vehicles.1.approach_angle",
             "crush_angle", "vehicles.0.mass", "vehicles.1.rest_distance"],
    "pim": ["vehicles.0.yaw_inertia", "vehicles.1.impact_angle", "vehicles.0.velocity.0", "restitution",
            "impulse_ratio_pct", "vehicles.1.yaw_rate", "vehicles.1.speed"],
}
VALUES = st.one_of(st.none(), st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False),
                   st.sampled_from([0.0, 0.5, 2500.0, 1e308, -3500.0]))
ACTIONS = st.one_of(
    st.tuples(st.just("edit"), st.sampled_from(["colm", "pim"]), st.integers(0, 6), VALUES),
    st.tuples(st.just("page"), st.sampled_from(["pages/colm.py", "pages/pim.py", "pages/compare.py"])),
    st.tuples(st.just("units"), st.sampled_from(["US", "SI"])),
    st.tuples(st.just("form"), st.sampled_from(["size", "rest", "velocity", "inertia", "object", "separation.0",
                                                 "point", "ratio", "axes", "crush"]),
              st.integers(0, 2)),
    st.tuples(st.just("example"), st.sampled_from(["Example 1", "Example 2"])),
)
FORM_OPTIONS = {"size": ("weight", "mass"), "rest": ("xy", "polar"), "velocity": ("xy", "polar"),
                "inertia": ("inertia", "radius"), "object": ("vehicle", "fixed"), "separation.0": ("rest", "speed", "travel"),
                "point": ("polar", "frame"), "ratio": ("percent", "absolute", "friction"), "axes": ("crashcalc", "sae"),
                "crush": ("none", "measured")}


def _page_sheet(at):
    title = at.title[0].value
    return {"Point mass (COLM)": "colm", "Planar impact (PIM)": "pim"}.get(title)


def _check_inputs_and_results(at):
    sheet = _page_sheet(at)
    if sheet is None:
        return
    draft = case_of(at, sheet)
    entry = workspace(at).entry(sheet)
    prefix = f"in:{entry.id}:{entry.revision}:"
    for w in at.number_input:
        if not (w.key and w.key.startswith(prefix)):
            continue
        try:
            expected = cs.get_path(draft, w.key[len(prefix):])
        except KeyError:
            expected = None
        expected = float(expected) if cs.is_number(expected) else None
        if entry.forms.get("axes") == "sae":                       # shown in SAE axes, kept in crashcalc's
            expected = sae_value(w.key[len(prefix):], expected)
        assert w.value == expected or (w.value is not None and expected is not None and math.isclose(
            w.value, expected, rel_tol=1e-12)), (w.key, w.value, expected)
    checked = cs.check(draft)
    if not checked.ok:
        assert not result_tables(at)
        assert any("input problem" in e for e in errors(at))
        return
    try:
        result = cs.run(checked.prepared)
    except ValueError:
        assert not result_tables(at)
        return
    shown_tables = [t.value for t in result_tables(at)]
    axes = entry.forms.get("axes", "crashcalc")
    expected_tables = (sheets.colm_tables(result, draft, axes) if sheet == "colm"
                       else sheets.pim_tables(result, draft, axes))
    expected_frames = [tables.shown_frame(t) for t in expected_tables]
    assert len(shown_tables) == len(expected_frames)
    for got in shown_tables:
        assert any(got.reset_index(drop=True).equals(e) for e in expected_frames)


@examples(0.08)
@given(st.lists(ACTIONS, min_size=1, max_size=7))
def test_inputs_shown_are_the_case_and_results_are_its_own(actions):
    at = start()
    for action in actions:
        kind = action[0]
        sheet = _page_sheet(at)
        if kind == "edit":
            _, want, k, value = action
            if sheet != want:
                continue
            path = PATHS[sheet][k]
            entry = workspace(at).entry(sheet)
            key = f"in:{entry.id}:{entry.revision}:{path}"
            hits = [w for w in at.number_input if w.key == key]
            if not hits:
                continue
            hits[0].set_value(value)
            run(at)
        elif kind == "page":
            at = open_page(at, action[1])
        elif kind == "units":
            at = set_units(at, action[1])
        elif kind == "form":
            _, form_kind, k = action
            if sheet is None:
                continue
            entry = workspace(at).entry(sheet)
            key = f"form:{entry.id}:{entry.revision}:{form_kind}"
            if not [r for r in at.radio if r.key == key]:
                continue
            options = FORM_OPTIONS[form_kind]
            form_choice(at, sheet, form_kind).set_value(options[k % len(options)])
            run(at)
        else:
            at = load_example(at, action[1])
        _check_inputs_and_results(at)
