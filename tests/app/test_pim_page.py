"""PIM page (the article's Figs. 8 and 10) through AppTest: every printed value, refused cases,
and the alternative input forms."""

from __future__ import annotations

import pytest

from tests.app.conftest import errors, layout, load_example, mismatches, run, shown, start, warnings, widget
from tests.article import FIG8, FIG10
from tests.conftest import matches_printed

#: Printed sheet cells that are inputs (widgets on the page), by result path -> case path.
INPUTS = {"mass.0": "vehicles.0.mass", "mass.1": "vehicles.1.mass",
          "yaw_inertia.0": "vehicles.0.yaw_inertia", "yaw_inertia.1": "vehicles.1.yaw_inertia",
          "impact_distance.0": "vehicles.0.impact_distance", "impact_distance.1": "vehicles.1.impact_distance",
          "impact_angle.0": "vehicles.0.impact_angle", "impact_angle.1": "vehicles.1.impact_angle",
          "heading.1": "vehicles.1.heading"}


def check_sheet(at, printed: dict[str, str]) -> None:
    tables = layout(at, "pim")
    results = {k: v for k, v in printed.items() if k not in INPUTS}
    assert not mismatches(at, tables, results)
    for path, text in printed.items():
        if path in INPUTS:
            assert matches_printed(widget(at, "pim", INPUTS[path]).value, text), path


@pytest.mark.parametrize("example, printed", [("Example 1 continued", FIG8), ("Example 2", FIG10)],
                         ids=["fig8", "fig10"])
def test_brach2007_pim_sheet_every_printed_value_on_the_page(example, printed):
    at = load_example(start("pages/pim.py"), example)
    assert at.title[0].value == "Planar impact (PIM)"
    check_sheet(at, printed)
    assert not errors(at)


def test_brach2007_fig8_headline_values():
    at = start("pages/pim.py")
    tables = layout(at, "pim")
    for path, text in {"yaw_rate.0": "304.52", "yaw_rate.1": "111.51", "energy.loss": "117,555.0",
                       "energy.loss_pct": "33.0", "energy.normal": "74,438.6", "energy.tangential": "43,116.4",
                       "q": "1.000", "critical_impulse_ratio": "-0.490", "C": "1.410", "D": "2.410"}.items():
        assert shown(at, tables, path) == text, path
    assert any(w.startswith("**Significant rotation.**") for w in warnings(at))


def test_brach2007_fig10_headline_values():
    at = load_example(start("pages/pim.py"), "Example 2")
    tables = layout(at, "pim")
    for path, text in {"yaw_rate.0": "265.88", "yaw_rate.1": "323.30", "energy.loss": "68,256.7",
                       "energy.loss_pct": "19.1", "energy.normal": "30,611.2", "energy.tangential": "37,645.5",
                       "impulse.x": "-989.1", "impulse.y": "1029.4", "impulse.magnitude": "1427.6",
                       "pdof.0": "46.1", "pdof.1": "-43.9", "q": "0.411", "A": "2.029",
                       "lever_arms.a": "-6.459", "lever_arms.f": "-8.986"}.items():
        assert shown(at, tables, path) == text, path


def test_crush_angle_180_is_not_closing_error():
    at = start("pages/pim.py")
    widget(at, "pim", "crush_angle").set_value(180.0)
    run(at)
    assert any("cannot be solved" in e and "clos" in e for e in errors(at))
    assert not at.table


def test_restitution_widget_bounded_to_its_range():
    at = start("pages/pim.py")
    e = widget(at, "pim", "restitution")
    assert (e.min, e.max) == (0.0, 1.0)
    assert widget(at, "pim", "vehicles.0.yaw_inertia").min == 0.01


@pytest.mark.parametrize("control, option, field, value, tol", [
    ("ratio", "absolute", "impulse_ratio", -0.490, 5e-4),
    ("velocity", "polar", "vehicles.1.speed", 73.14, 5e-3),
    ("inertia", "radius", "vehicles.0.radius_of_gyration", 4.502, 5e-4),   # sqrt(1575 / 77.71)
    ("size", "weight", "vehicles.0.weight", 2500.2, 0.05),                  # 77.71 x 32.174
])
def test_other_input_forms_keep_the_physics(control, option, field, value, tol):
    at = start("pages/pim.py")
    before = [t.value for t in at.table]
    at.radio(key=f"c{at.session_state['gen']}:pim:{control}").set_value(option)
    run(at)
    assert widget(at, "pim", field).value == pytest.approx(value, abs=tol)
    after = [t.value for t in at.table]
    assert len(after) == len(before) and all(a.equals(b) for a, b in zip(after, before))
    assert not errors(at)


def test_impulse_ratio_below_critical_changes_results():
    at = start("pages/pim.py")
    widget(at, "pim", "impulse_ratio_pct").set_value(50.0)
    run(at)
    tables = layout(at, "pim")
    assert shown(at, tables, "impulse_ratio") == "-0.245"
    assert shown(at, tables, "impulse_ratio_pct") == "50.0"


def test_pim_page_diagrams_and_downloads():
    at = start("pages/pim.py")
    labels = [b.label for b in at.get("download_button")]
    for text in ("PNG: Collision configuration", "PNG: Impulse and PDOF", "PNG: Velocities before and after",
                 "Excel workbook (all tables)", "CSV: Constants"):
        assert text in labels
    assert len(at.get("image")) == 3
