"""The caches a rerun relies on (benchmarks/README.md, "Load"): the sheets' tables kept on the case, the
shown frames kept on the table. A cached value must never outlive a
change of its case, and a page must always show the tables of the inputs on screen."""

from __future__ import annotations

import copy
import json

import pytest

from crashcalc import case as cs
from tests.app.helpers import case_of, layout, open_page, result_tables, run, shown, start, widget
from tests.helpers import EXAMPLES
from workbench import session, sheets, tables


def fresh(kind: str, case: dict, axes: str = "crashcalc") -> list:
    res = cs.run(cs.prepare(case))
    return (sheets.colm_tables if kind == "colm" else sheets.pim_tables)(res, case, axes)


def test_sheet_tables_are_the_tables_built_from_the_case():
    for kind, name in (("colm", "colm_example1_continued.json"), ("pim", "pim_example2.json")):
        case = cs.load(EXAMPLES / name)
        for axes in ("crashcalc", "sae"):
            assert session.sheet_tables(kind, case, axes) == fresh(kind, case, axes), (kind, axes)


def test_sheet_tables_follow_every_change_of_the_case():
    case = cs.load(EXAMPLES / "colm_example1_continued.json")
    before = session.sheet_tables("colm", case)
    changed = copy.deepcopy(case)
    changed["vehicles"][0]["drag_factor"] = 0.61
    after = session.sheet_tables("colm", changed)
    assert after == fresh("colm", changed) and after != before
    assert session.sheet_tables("colm", case) == before          # the first case's tables, still its own
    case["vehicles"][0]["drag_factor"] = 0.61                     # the same dict edited in place (set_value)
    assert session.sheet_tables("colm", case) == after


def test_sheet_tables_are_built_once_per_case(monkeypatch):
    case = cs.load(EXAMPLES / "pim_example2.json")
    case["restitution"] = 0.1234                                  # a case no other test has built
    built = []
    real = session._TABLE_BUILDERS["pim"]
    monkeypatch.setitem(session._TABLE_BUILDERS, "pim", lambda *a: built.append(1) or real(*a))
    first = session.sheet_tables("pim", case)
    assert session.sheet_tables("pim", copy.deepcopy(case)) == first
    assert len(built) == 1
    case["restitution"] = 0.1235
    assert session.sheet_tables("pim", case) != first and len(built) == 2


def test_shown_frame_is_the_frame_of_its_own_table():
    case = cs.load(EXAMPLES / "colm_example1_continued.json")
    one = fresh("colm", case)
    case["vehicles"][0]["drag_factor"] = 0.75
    other = fresh("colm", case)
    for a, b in zip(one, other):
        assert tables.shown_frame(a).equals(tables.shown_frame(copy.deepcopy(a)))
        if a != b:
            assert not tables.shown_frame(a).equals(tables.shown_frame(b)), a.key
    assert any(a != b for a, b in zip(one, other))


def expected_text(table_list: list, path: str) -> str:
    return next(t.text(path) for t in table_list if t.locate(path))


def test_colm_page_shows_the_tables_of_the_value_typed_and_of_the_value_typed_back():
    at = start()
    original = case_of(at, "colm")["vehicles"][0]["drag_factor"]
    speed = shown(at, layout(at, "colm"), "impact_speed.0")
    widget(at, "colm", "vehicles.0.drag_factor").set_value(0.8123)
    run(at)
    assert case_of(at, "colm")["vehicles"][0]["drag_factor"] == 0.8123
    expected = fresh("colm", case_of(at, "colm"))
    assert shown(at, expected, "impact_speed.0") == expected_text(expected, "impact_speed.0") != speed
    widget(at, "colm", "vehicles.0.drag_factor").set_value(original)    # back: the cached tables of the first case
    run(at)
    assert shown(at, layout(at, "colm"), "impact_speed.0") == speed


def test_pim_page_tables_follow_an_edit_in_another_session_on_the_same_case():
    first, second = open_page(start(), "pages/pim.py"), open_page(start(), "pages/pim.py")
    assert [t.value.to_dict() for t in result_tables(first)] == [t.value.to_dict() for t in result_tables(second)]
    widget(second, "pim", "vehicles.1.impact_distance").set_value(3.1)
    run(second)
    run(first)                                                     # the first session's case did not change
    assert case_of(first, "pim")["vehicles"][1]["impact_distance"] != 3.1
    expected_first, expected_second = fresh("pim", case_of(first, "pim")), fresh("pim", case_of(second, "pim"))
    assert shown(first, expected_first, "energy.loss") == expected_text(expected_first, "energy.loss")
    assert shown(second, expected_second, "energy.loss") == expected_text(expected_second, "energy.loss")
    assert expected_text(expected_first, "energy.loss") != expected_text(expected_second, "energy.loss")


def test_two_sessions_share_one_read_only_result(monkeypatch):
    """Issue 15: the solutions are cached across sessions (st.cache_resource), so the result one session
    gets is the object every other session on the same case gets: an in-place write by one of them must
    be refused, not shown to the others."""
    got = []
    real = session._solve_json

    def spy(text):
        solution = real(text)
        got.append((json.loads(text), solution))
        return solution

    monkeypatch.setattr(session, "_solve_json", spy)
    first, second = start(), start()                     # two sessions, each on the default COLM example
    speed = shown(first, layout(first, "colm"), "impact_speed.0")

    def colm_solution(at):
        case = case_of(at, "colm")
        return next(sol for raw, sol in got if raw == case and sol.ok)

    one, other = colm_solution(first), colm_solution(second)
    assert one is other and one.result is other.result
    result = one.result
    for arr in (result.impact_speed, result.separation_velocity, result.energy.loss, result.impulse.magnitude):
        assert not arr.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        result.impact_speed[0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        result.impact_speed *= 2
    with pytest.raises(TypeError, match="read-only"):
        result.flags["negative_restitution"] = True
    run(second)                                           # the other session, rerun: still the true result
    assert shown(second, layout(second, "colm"), "impact_speed.0") == speed
