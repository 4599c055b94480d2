"""COLM page (the article's Fig. 3) through AppTest: the sheet's printed values, Example 1's
negative restitution, goal seek, bounded widgets and refused cases."""

from __future__ import annotations

import io

import pytest
from PIL import Image

from crashcalc import case as cs
from tests.app.helpers import (successes, result_tables, form_choice, case_of, diagram_keys, diagram_selector, errors, layout, load_example, mismatches,
                                number, open_page, run, shown, start, warnings, widget)
from tests.article import COLM_CONTINUED_TEXT, COLM_EXAMPLE1, FIG3, FIG3_SCI
from tests.helpers import EXAMPLES, matches_printed
from workbench import diagrams, export, plots, sheets
from workbench.plots import helper


def test_brach2007_fig3_every_printed_value_on_the_page():
    at = start()                                   # default: Example 1 continued on the COLM page
    assert at.title[0].value == "Point mass (COLM)"
    tables = layout(at, "colm")
    expected = {**FIG3, **FIG3_SCI, **{k: COLM_CONTINUED_TEXT[k] for k in ("pdof.0", "pdof.1", "impulse.direction")}}
    assert not mismatches(at, tables, expected)
    assert not errors(at)


def test_brach2007_fig3_headline_values():
    at = start()
    tables = layout(at, "colm")
    for path, text in {"separation_speed.0": "49.25", "separation_speed.1": "46.58",
                       "impact_speed.0": "61.89", "impact_speed_mph.0": "42.2",
                       "impact_speed.1": "73.13", "impact_speed_mph.1": "49.9",
                       "restitution": "0.00", "impulse_ratio": "-1.24", "critical_impulse_ratio": "-1.18",
                       "energy.initial": "356,608.0", "energy.final": "178,542.4", "energy.loss": "178,065.6",
                       "energy.loss_pct": "49.9", "departure_angle.0": "51.1", "departure_angle.1": "48.4",
                       "delta_v.0": "49.25", "pdof.0": "51.1", "pdof.1": "-38.9"}.items():
        assert shown(at, tables, path) == text, path
    # e is -4.5e-05 here: shown as 0.00, never -0.00
    assert all("-0.00" not in str(t.value.to_numpy()) for t in at.table)


def test_brach2007_example1_negative_restitution_warned():
    at = load_example(start(), "Example 1")
    tables = layout(at, "colm")
    for path in ("impact_speed.0", "impact_speed.1", "separation_speed.0", "travel_distance.0"):
        assert matches_printed(number(shown(at, tables, path)), COLM_EXAMPLE1[path]), path
    assert shown(at, tables, "restitution") == "-0.05"
    assert any(w.startswith("**Negative restitution.**") and "e = -0.054" in w for w in warnings(at))
    assert any("Loaded Example 1" in s for s in successes(at))


def test_brach2007_goal_seek_f1_for_zero_restitution():
    at = load_example(start(), "Example 1")
    assert at.selectbox(key="seek_vary").value == "vehicles.0.drag_factor"
    assert at.selectbox(key="seek_target").value == "restitution"
    at.button(key="seek_solve").click()
    run(at)
    f1 = widget(at, "colm", "vehicles.0.drag_factor").value
    assert round(f1, 3) == 0.564
    assert case_of(at, "colm")["vehicles"][0]["drag_factor"] == f1
    assert shown(at, layout(at, "colm"), "restitution") == "0.00"
    assert not any("Negative restitution" in w for w in warnings(at))
    msg = [s for s in successes(at) if "Goal seek" in s]
    assert msg and "0.56391" in msg[0]


def test_goal_seek_without_solution_is_an_error_message():
    at = start()
    at.number_input(key="seek_value").set_value(5.0)        # e = 5 is out of reach
    at.button(key="seek_solve").click()
    run(at)
    (msg,) = [e for e in errors(at) if "Goal seek found no solution" in e]
    # worded for a web user (issue 6.6): the field's label, no command-line syntax or case path
    assert "No value of drag factor f, veh 1 in (0, 2] makes e = 5" in msg and "e ranges from" in msg, msg
    assert "--vary" not in msg and "vehicles.0" not in msg
    assert round(widget(at, "colm", "vehicles.0.drag_factor").value, 7) == 0.5640148   # input unchanged


def test_parallel_approach_directions_show_crashcalc_error():
    at = start()
    widget(at, "colm", "vehicles.1.approach_angle").set_value(0.0)
    run(at)
    assert any("parallel" in e and "approach_angle" in e for e in errors(at))
    assert not result_tables(at)                             # a refused case shows no table of NaN


def test_rest_as_distance_and_direction_keeps_the_physics():
    at = start()
    before = [t.value for t in result_tables(at)]
    form_choice(at, "colm", "rest").set_value("polar")
    run(at)
    assert round(widget(at, "colm", "vehicles.0.rest_distance").value, 2) == 66.84
    assert round(widget(at, "colm", "vehicles.1.departure_angle").value, 1) == 48.4
    after = [t.value for t in result_tables(at)]
    assert len(before) == len(after) and all(a.equals(b) for a, b in zip(after, before))


def test_mass_instead_of_weight_keeps_the_physics():
    at = start()
    before = [t.value for t in result_tables(at)]
    form_choice(at, "colm", "size").set_value("mass")
    run(at)
    assert round(widget(at, "colm", "vehicles.0.mass").value, 2) == 77.70
    assert all(a.equals(b) for a, b in zip([t.value for t in result_tables(at)], before))


def test_separate_headings_change_the_pdof():
    at = start()
    form_choice(at, "colm", "heading").set_value("given")
    run(at)
    widget(at, "colm", "vehicles.0.heading").set_value(10.0)
    run(at)
    assert shown(at, layout(at, "colm"), "pdof.0") == "61.1"     # 51.1 + 10 (PDOF is measured from the front)


def test_rotation_check_warns():
    at = start()
    widget(at, "colm", "vehicles.0.rotation").set_value(90.0)
    run(at)
    assert any(w.startswith("**Significant rotation.**") for w in warnings(at))


def test_colm_page_diagrams_and_downloads():
    at = start()
    labels = [b.label for b in at.get("download_button")]
    for text in ("PNG: Impulse and PDOF", "PNG: Velocities before and after", "PNG: Momentum diagram",
                 "Excel workbook (all tables)", "CSV: Coefficients"):
        assert text in labels
    selector = diagram_selector(at, "colm")
    assert selector.options == ["Impulse and PDOF", "Velocities before and after", "Momentum diagram"]
    assert selector.value == "impulse"
    assert len(at.image) == 1                                   # one diagram at a time
    (key,) = diagram_keys(at)                                   # its legend, as text beside it
    for text in ("PDOF 51.1°", "PDOF -38.9°", "ΔV 49.3 ft/s (33.6 mph)", "Veh 1 (eastbound)", "CG (centre of gravity)"):
        assert text in key


def test_each_diagram_chosen_in_turn_and_kept_across_pages():
    at = start()
    urls = {}
    for value, text in (("velocity", "pre-impact: 61.9 ft/s (42.2 mph)"), ("momentum", "total momentum"),
                        ("impulse", "PDOF 51.1°")):
        diagram_selector(at, "colm").set_value(value)
        run(at)
        assert len(at.image) == 1 and not errors(at)
        (key,) = diagram_keys(at)
        assert text in key, value
        urls[value] = at.image[0].value[0]
    assert len(set(urls.values())) == 3                         # three different pictures
    diagram_selector(at, "colm").set_value("momentum")
    run(at)
    at = open_page(open_page(at, "pages/pim.py"), "pages/colm.py")
    assert diagram_selector(at, "colm").value == "momentum"


def test_a_changed_input_draws_only_the_diagram_shown(drawn):
    at = start()
    widget(at, "colm", "vehicles.0.drag_factor").set_value(0.6137)      # a case no other test draws
    before = len(drawn)
    run(at)
    assert drawn[before:] == ["impulse"]
    run(at)                                                              # nothing changed: nothing drawn
    assert drawn[before:] == ["impulse"]
    diagram_selector(at, "colm").set_value("momentum")
    run(at)
    diagram_selector(at, "colm").set_value("impulse")                    # drawn already: from the cache
    run(at)
    assert drawn[before:] == ["impulse", "momentum"]
    assert len(at.image) == 1 and not at.exception


def test_the_helper_draws_the_new_diagram_while_the_page_shows_the_rest(drawn):
    """After an edit the page asks the drawing helper for its diagram before it shows its inputs and tables,
    and shows the helper's image: the one it would draw itself (a media URL is named by its content)."""
    h = helper.shared()
    assert h.start() and h.wait_ready(60), h.stopped_because
    at = start()
    widget(at, "colm", "vehicles.0.drag_factor").set_value(0.6071)      # a case no other test draws
    mark = len(drawn.here), len(drawn.helper)
    run(at)
    assert drawn.helper[mark[1]:] == ["impulse"] and drawn.here[mark[0]:] == []
    assert len(at.image) == 1 and not errors(at)
    from_helper = at.image[0].value[0]
    diagrams._PNGS.clear()
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(helper.SWITCH, "0")
        h.stop("the test draws without it")
        at = start()
        widget(at, "colm", "vehicles.0.drag_factor").set_value(0.6071)
        mark = len(drawn.here), len(drawn.helper)
        run(at)
        assert drawn.here[mark[0]:] == ["impulse"] and drawn.helper[mark[1]:] == []
        assert at.image[0].value[0] == from_helper
    assert h.start()


def test_a_case_that_cannot_be_solved_asks_the_helper_for_nothing(drawn):
    at = start()
    widget(at, "colm", "vehicles.0.weight").set_value(None)              # emptied: the sheet has a problem
    mark = len(drawn)
    run(at)
    assert drawn[mark:] == [] and not at.exception and len(at.image) == 0 and errors(at)


def test_downloads_are_made_when_clicked(deferred):
    at = start()
    case = case_of(at, "colm")
    stem = export.file_stem(case)
    pngs = {name: make for name, make in deferred.items() if name.endswith(".png")}
    assert sorted(pngs) == sorted(f"{stem}_{tag}.png" for tag in ("impulse", "velocities", "momentum"))
    res = cs.run(cs.prepare(case))
    dims, names = diagrams.dims_of(case), sheets.vehicle_names(case)
    for tag, kind in (("impulse", "impulse"), ("momentum", "momentum")):
        data = pngs[f"{stem}_{tag}.png"]()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        width, height = Image.open(io.BytesIO(data)).size
        screen = diagrams.draw_figure(kind, [res], dims, names, "US", legend=False).get_size_inches()
        assert width == round(screen[0] * plots.PRINT_DPI)          # 200 dpi, for a report
        assert height > round(screen[1] * plots.PRINT_DPI)          # with the legend under the diagram
    tables = layout(at, "colm")
    csv = deferred[export.csv_name(case, tables[0])]().decode("utf-8-sig")
    head = csv.splitlines()[:export.CSV_COMMENT_LINES]
    assert head[0] == '"# Case: Example 1 continued"' and head[2].startswith('"# Units: US customary')
    assert csv.split("\n", export.CSV_COMMENT_LINES)[-1] == tables[0].to_csv(values=export.denoised(tables[0]))
    assert tables[0].to_csv().startswith("Quantity,Unit,")
    assert export.pdf_name(case) in deferred and export.xlsx_name(case) in deferred, sorted(deferred)


def test_colm_page_survives_switching_pages():
    at = start()
    widget(at, "colm", "vehicles.0.drag_factor").set_value(0.7)
    run(at)
    at = open_page(open_page(at, "pages/pim.py"), "pages/colm.py")
    assert widget(at, "colm", "vehicles.0.drag_factor").value == 0.7
    assert shown(at, layout(at, "colm"), "restitution") == "-0.05"


@pytest.mark.parametrize("example, offered, not_offered", [
    ("colm_tree_impact", {"separation speed V, veh 1", "direction \u03c6, veh 1", "mass m, veh 1"},
     {"drag factor f, veh 1", "mass m, veh 2", "approach angle \u03b8, veh 2", "travel x, veh 1"}),
    ("colm_example1_travel_segments", {"direction \u03c6, veh 1", "drag factor f, veh 2", "travel x, veh 2"},
     {"drag factor f, veh 1", "travel x, veh 1", "separation speed V, veh 1"}),
])
def test_goal_seek_offers_only_the_numbers_the_form_shows(example, offered, not_offered):
    """A vehicle whose separation is a speed or a list of segments has no drag factor to seek, and a fixed
    object none of its numbers: offering them made a seek that could only fail."""
    at = start()
    at.file_uploader[0].set_value((f"{example}.json", (EXAMPLES / f"{example}.json").read_bytes(), "application/json"))
    run(at)
    assert not errors(at) and any(s.startswith("Opened") for s in successes(at))
    options = set(at.selectbox(key="seek_vary").options)
    assert offered <= options and not (not_offered & options), sorted(options)
    targets = at.selectbox(key="seek_target").options
    assert any("veh 1 [" in t for t in targets)
    assert any("veh 2 [" in t for t in targets) == (example != "colm_tree_impact")
    paths = {"colm_tree_impact": ["vehicles.0.separation_speed", "vehicles.0.departure_angle", "vehicles.0.mass",
                                  "vehicles.0.approach_angle", "crush_angle"],
             "colm_example1_travel_segments": ["vehicles.0.departure_angle", "vehicles.1.drag_factor",
                                               "vehicles.1.rest.0", "vehicles.0.weight"]}[example]
    for label in paths:                                  # every offered input can be sought without a crash
        at.selectbox(key="seek_vary").select(label)
        at.number_input(key="seek_value").set_value(0.0)
        at.button(key="seek_solve").click()
        run(at)
        assert not any("fix the case" in e for e in errors(at)), (label, errors(at))
