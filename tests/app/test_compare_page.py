"""Compare page (the article's Table 1) through AppTest."""

from __future__ import annotations

import pytest

from crashcalc import case as cs
from tests.app.helpers import (diagram_keys, diagram_selector, errors, load_example, number, run, start, warnings,
                                widget)
from tests.article import TABLE1
from tests.helpers import EXAMPLES, matches_printed
from workbench import diagrams, sheets, tables
from workbench.plots import helper
from workbench.text import plain

COLM_COL, PIM_COL = sheets.COMPARE_COLUMNS[:2]


def shown_table1(at):
    """The displayed Table 1 (a frame of the shown strings)."""
    header = [plain(c) for c in ["Quantity", *sheets.COMPARE_COLUMNS, "Unit"]]
    hits = [t.value for t in at.table if list(t.value.columns) == header]
    assert len(hits) == 1
    frame = hits[0].reset_index(drop=True)
    frame.columns = ["Quantity", *sheets.COMPARE_COLUMNS, "Unit"]
    return frame


def expected_table1(res):
    """Table 1 of a solved compare case as the page shows it (labels escaped, headers plain)."""
    frame = tables.shown_frame(sheets.compare_table(res["colm"], res["pim"]))
    frame.columns = ["Quantity", *sheets.COMPARE_COLUMNS, "Unit"]
    return frame


def cell(frame, path: str, column: str) -> str:
    for k, (_, _, cpath, ppath, _) in enumerate(sheets.COMPARE_ROWS):
        if (cpath if column == COLM_COL else ppath) == path:
            return str(frame.loc[k, column])
    raise KeyError(path)


def set_mode(at, mode: str):
    at.radio(key="compare_mode_radio").set_value(mode)
    return run(at)


@pytest.mark.parametrize("example, pim_column", [("Example 1 continued", "pim1"), ("Example 2", "pim2")])
def test_brach2007_table1_with_the_sheets_inputs(example, pim_column):
    """'As entered on the PIM sheet' reproduces Table 1 (its PIM columns used v2 = 73.14, m = 77.71)."""
    at = set_mode(load_example(start("pages/compare.py"), example), "sheet")
    frame = shown_table1(at)
    bad = []
    for column, printed in ((COLM_COL, TABLE1["colm"]), (PIM_COL, TABLE1[pim_column])):
        for path, text in printed.items():
            got = cell(frame, path, column)
            if not matches_printed(number(got), text):
                bad.append(f"{column} {path}: page shows {got}, Table 1 prints {text}")
    assert not bad
    assert frame.loc[4, COLM_COL] == "\u2014" and frame.loc[5, COLM_COL] == "\u2014"   # COLM has no yaw rate
    assert not errors(at)


def test_table1_from_the_colm_solution_is_the_compare_case():
    """Default mode: PIM starts from the COLM impact velocities (method "compare"), as
    examples/compare_example1.json does."""
    at = start("pages/compare.py")
    assert at.radio(key="compare_mode_radio").value == "colm"
    res = cs.run(cs.prepare(cs.load(EXAMPLES / "compare_example1.json")))
    assert shown_table1(at).equals(expected_table1(res))
    # and it is close to Table 1 (which started PIM from 61.90 / 73.14 ft/s with m = 77.71)
    frame = shown_table1(at)
    assert abs(number(cell(frame, "yaw_rate.0", PIM_COL)) - 304.5) < 0.15
    assert any(w.startswith("**PIM: Significant rotation.**") for w in warnings(at))
    assert any(w.startswith("**COLM: Impulse ratio beyond critical.**") for w in warnings(at))


def test_example2_from_the_colm_solution_matches_compare_example2():
    at = load_example(start("pages/compare.py"), "Example 2")
    res = cs.run(cs.prepare(cs.load(EXAMPLES / "compare_example2.json")))
    assert shown_table1(at).equals(expected_table1(res))


def test_compare_mode_is_kept_across_pages():
    at = set_mode(start("pages/compare.py"), "sheet")
    at.switch_page("pages/pim.py")
    run(at)
    at.switch_page("pages/compare.py")
    run(at)
    assert at.radio(key="compare_mode_radio").value == "sheet"


def test_compare_page_follows_edits_on_the_pim_sheet():
    at = start("pages/pim.py")
    widget(at, "pim", "vehicles.1.impact_angle").set_value(159.4)
    widget(at, "pim", "vehicles.1.impact_distance").set_value(6.9)
    run(at)
    at.switch_page("pages/compare.py")
    run(at)
    res = cs.run(cs.prepare(cs.load(EXAMPLES / "compare_example2.json")))
    assert shown_table1(at).equals(expected_table1(res))


def test_compare_page_refused_case_is_an_error():
    at = start("pages/pim.py")
    widget(at, "pim", "crush_angle").set_value(180.0)
    run(at)
    at.switch_page("pages/compare.py")
    run(at)
    assert any("cannot be solved" in e for e in errors(at))
    assert not at.table


def test_compare_page_diagrams_and_downloads():
    at = start("pages/compare.py")
    labels = [b.label for b in at.get("download_button")]
    for text in ("PNG: Impulses and PDOF: COLM and PIM", "PNG: Collision configuration (PIM)",
                 "PNG: Velocities, COLM", "PNG: Velocities, PIM", "Excel workbook (all tables)",
                 "CSV: Table 1 COLM vs PIM", "Download the compare case (JSON)"):
        assert text in labels
    selector = diagram_selector(at, "compare")
    assert selector.options == ["Impulses and PDOF: COLM and PIM", "Collision configuration (PIM)",
                                "Velocities, COLM", "Velocities, PIM"]
    assert selector.value == "compare_impulse" and len(at.image) == 2        # the COLM and the PIM panel
    keys = diagram_keys(at)                      # one key per panel, headed by the panel's title
    assert len(keys) == 2
    assert "COLM (point mass): |P| = 3,827 lb-s" in keys[0] and "acting at the CG" in keys[0]
    assert "PIM (planar)" in keys[1] and "acting at C" in keys[1]
    urls = set()
    for value in ("configuration", "velocity_colm", "velocity_pim"):
        diagram_selector(at, "compare").set_value(value)
        run(at)
        assert len(at.image) == 1 and len(diagram_keys(at)) == 1 and not errors(at)
        urls.add(at.image[0].value[0])
    assert len(urls) == 3


def test_a_pim_sheet_change_draws_only_the_pim_panel(drawn):
    at = start("pages/pim.py")
    widget(at, "pim", "vehicles.1.impact_distance").set_value(2.5432)       # a case no other test draws
    run(at)
    at.switch_page("pages/compare.py")
    before = len(drawn)
    run(at)
    assert drawn[before:] in (["compare_panel"], ["compare_panel"] * 2)       # the COLM one may be cached
    assert len(at.image) == 2
    urls = [i.value[0] for i in at.image]
    at.switch_page("pages/pim.py")
    run(at)
    widget(at, "pim", "vehicles.1.impact_distance").set_value(2.5321)       # moves C: the PIM panel only
    run(at)
    at.switch_page("pages/compare.py")
    before = len(drawn)
    run(at)
    assert drawn[before:] == ["compare_panel"]
    new = [i.value[0] for i in at.image]
    assert new[0] == urls[0] and new[1] != urls[1]                          # COLM panel kept, PIM redrawn
    assert not errors(at)


def _colm_edit_on_compare(value: float):
    """A new session whose COLM sheet's f1 is ``value``, on the Compare page: both panels are new."""
    at = start("pages/colm.py")
    widget(at, "colm", "vehicles.0.drag_factor").set_value(value)
    run(at)
    at.switch_page("pages/compare.py")
    return at


def test_a_colm_change_draws_the_pim_panel_in_the_helper_the_same_as_here(drawn):
    """Both panels are new: the helper draws the PIM one while the page draws the COLM one. The images are
    the ones a page without the helper shows (a media URL is named by its file's content)."""
    h = helper.shared()
    assert h.start() and h.wait_ready(60), h.stopped_because
    at = _colm_edit_on_compare(0.5173)                        # a case no other test draws
    mark = len(drawn.here), len(drawn.helper)
    run(at)
    assert drawn.helper[mark[1]:] == ["compare_panel"] and drawn.here[mark[0]:] == ["compare_panel"]
    assert len(at.image) == 2 and not errors(at)
    with_helper = [i.value[0] for i in at.image]
    diagrams._PNGS.clear()
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(helper.SWITCH, "0")           # not restarted by the next request either
        h.stop("the test draws without it")
        at = _colm_edit_on_compare(0.5173)
        mark = len(drawn.here), len(drawn.helper)
        run(at)
        assert drawn.here[mark[0]:] == ["compare_panel"] * 2 and drawn.helper[mark[1]:] == []   # both drawn here
        assert [i.value[0] for i in at.image] == with_helper and not errors(at)
    assert h.start()


def test_a_helper_that_stops_during_its_job_leaves_the_panel_drawn_here(drawn, monkeypatch):
    h = helper.shared()
    assert h.start() and h.wait_ready(60), h.stopped_because
    submit = helper.Helper.submit

    def submit_then_stop(self, *args, **kwargs):
        job = submit(self, *args, **kwargs)
        self.stop("a test stops it")             # the job fails: its panel must be drawn by the page
        return job

    at = _colm_edit_on_compare(0.5191)
    assert h.wait_ready(60)                  # free again after the COLM page's diagram
    monkeypatch.setattr(helper.Helper, "submit", submit_then_stop)
    try:
        mark = len(drawn.here), len(drawn.helper)
        run(at)
        assert drawn.helper[mark[1]:] == ["compare_panel"] and drawn.here[mark[0]:] == ["compare_panel"] * 2
        assert len(at.image) == 2 and not errors(at)
    finally:
        monkeypatch.undo()
        assert h.start()


def test_different_crush_angles_are_explained():
    at = start("pages/pim.py")
    widget(at, "pim", "crush_angle").set_value(10.0)
    run(at)
    at.switch_page("pages/compare.py")
    run(at)
    assert any("different crush angles" in i.value and "PIM \u0393 = 10" in i.value for i in at.info)
    assert not errors(at)
