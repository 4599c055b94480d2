"""The COLM, PIM, Compare and Help pages for issue 9 through AppTest: each new capability entered on the page,
its published numbers shown, every switch of form keeping the physics, and bad inputs marked beside their
fields.

Sources: Brach & Brach (2007) Fig. 3, Example 1 and Fig. 10 (tests/article.py); Jiskha, a car into a tree
(-162000 J); The Physics Classroom, a truck rear-ends a car (600 000 J before, 450 000 J after); Campbell's
barrier identity (EES = the 35 mph test speed). The cases are the files in examples/ that name them.
"""

from __future__ import annotations

import pytest

from crashcalc import case as cs
from tests import article
from tests.app.helpers import (case_of, errors, form_choice, layout, mismatches, open_page, rendered, result_tables,
                               run, shown, start, warnings, widget, widget_key, workspace)
from tests.helpers import EXAMPLES
from workbench import capabilities, sheets, tables
from workbench.text import plain
from workbench.widgets import sae_value

#: Printed cells of Fig. 10 that are inputs (fields on the page, not table cells).
FIG10_INPUTS = ("mass.", "yaw_inertia.", "impact_distance.", "impact_angle.", "heading.")

PIM_PAGE, COMPARE_PAGE, HELP_PAGE = "pages/pim.py", "pages/compare.py", "pages/help.py"


def opened(sheet: str, name: str, units: str | None = None, page: str | None = None):
    """A session showing examples/<name>.json on ``sheet`` (as opening the file does), on its page."""
    at = start()
    case = cs.load(EXAMPLES / f"{name}.json")
    workspace(at).replace({sheet: case}, f"{name}.json", units=units or case.get("units"))
    return open_page(at, page or f"pages/{sheet}.py") if sheet != "colm" or page else run(at)


def red(at) -> list[str]:
    """The problems shown beside fields, as a reader sees them."""
    return [rendered(c.value)[len(":red["):-1] for c in at.caption if c.value.startswith(":red[")]


def infos(at) -> list[str]:
    return [rendered(i.value) for i in at.info]


def keys(at) -> set[str]:
    return {w.key for w in at.number_input if w.key}


def has_widget(at, sheet: str, path: str) -> bool:
    return widget_key(at, sheet, path) in keys(at)


def shown_frames(at) -> list:
    return [t.value.reset_index(drop=True) for t in result_tables(at)]


# ------------------------------------------------------------------ 1. fixed objects --

@pytest.mark.parametrize("sheet, name", [("colm", "colm_tree_impact"), ("pim", "pim_tree_impact")])
def test_jiskha_tree_impact_on_the_page(sheet, name):
    """Jiskha: the car's kinetic energy changes by -162000 J; the tree does not move."""
    at = opened(sheet, name)
    tabs = layout(at, sheet)
    assert shown(at, tabs, "energy.loss") == "162,000.0"
    assert shown(at, tabs, "delta_v.1") in ("0.00", "0.0") and shown(at, tabs, "fixed.1") == "yes"
    assert form_choice(at, sheet, "object").value == "fixed"
    assert has_widget(at, sheet, "vehicles.1.width") and not has_widget(at, sheet, "vehicles.1.mass")
    assert not errors(at)


def test_fixed_object_toggle_sets_vehicle_2_aside_and_restores_it():
    at = start(PIM_PAGE)
    before, draft = shown_frames(at), case_of(at, "pim")
    form_choice(at, "pim", "object").set_value("fixed")
    run(at)
    v2 = case_of(at, "pim")["vehicles"][1]
    assert v2 == {"name": draft["vehicles"][1]["name"], "fixed": True}
    for path in ("weight", "yaw_inertia", "heading", "velocity.0", "yaw_rate"):
        assert not has_widget(at, "pim", f"vehicles.1.{path}"), path
    assert any("were set aside" in i and "switching back to a vehicle restores them" in i for i in infos(at))
    tabs = layout(at, "pim")
    assert shown(at, tabs, "delta_v.1") == "0.0" and shown(at, tabs, "fixed.1") == "yes"
    form_choice(at, "pim", "object").set_value("vehicle")
    run(at)
    assert case_of(at, "pim") == draft
    assert all(a.equals(b) for a, b in zip(shown_frames(at), before)) and len(shown_frames(at)) == len(before)


def test_a_fixed_object_with_a_velocity_is_marked_beside_its_toggle():
    at = start()
    case = cs.load(EXAMPLES / "colm_tree_impact.json")
    case["vehicles"][1]["velocity"] = [3.0, 0.0]
    workspace(at).replace({"colm": case}, "a file", units="SI")
    run(at)
    assert "A fixed object has no velocity." in red(at)
    assert any("vehicles.1.velocity: a fixed object has no velocity" in e for e in errors(at))
    assert not result_tables(at)


def test_colm_against_a_fixed_object_needs_gamma_and_e_or_a_speed():
    at = start()
    form_choice(at, "colm", "object").set_value("fixed")
    run(at)
    assert has_widget(at, "colm", "restitution") and has_widget(at, "colm", "vehicles.0.impact_speed")
    assert any("Against a fixed object: give Γ" in c.value for c in at.caption)
    widget(at, "colm", "restitution").set_value(0.0)
    run(at)
    assert any("restitution_needed" in e or "cannot be solved" in e for e in errors(at)) or result_tables(at)
    widget(at, "colm", "restitution").set_value(None)
    widget(at, "colm", "vehicles.0.impact_speed").set_value(50.0)
    run(at)
    tabs = layout(at, "colm")
    assert shown(at, tabs, "impact_speed.0") == "50.00" and shown(at, tabs, "delta_v.1") == "0.00"


# ------------------------------------------------------------------ 2. friction --

def test_small_overlap_barrier_contact_mu_and_mu0_on_the_page():
    at = opened("pim", "pim_small_overlap_barrier")
    tabs = layout(at, "pim")
    assert shown(at, tabs, "sliding") == "sliding" and shown(at, tabs, "available_friction") == "0.500"
    assert shown(at, tabs, "impulse_ratio") == "-0.500" and shown(at, tabs, "critical_impulse_ratio") == "-1.874"
    assert form_choice(at, "pim", "ratio").value == "friction"
    assert widget(at, "pim", "available_friction").value == 0.5
    assert not any("Low closing speed" in w for w in warnings(at))


def test_negative_available_friction_is_marked_beside_the_field():
    at = opened("pim", "pim_small_overlap_barrier")
    widget(at, "pim", "available_friction").set_value(-0.1)
    run(at)
    assert "Must be at least 0; got -0.1." in red(at) and not result_tables(at)
    widget(at, "pim", "available_friction").set_value(2.5)
    run(at)
    assert shown(at, layout(at, "pim"), "sliding") == "sticking"


def test_friction_form_switches_keep_the_results():
    at = opened("pim", "pim_small_overlap_barrier")
    before = shown_frames(at)
    form_choice(at, "pim", "ratio").set_value("percent")
    run(at)
    assert widget(at, "pim", "impulse_ratio_pct").value == pytest.approx(26.68, abs=0.01)
    after = shown_frames(at)
    energy = next(k for k, f in enumerate(before) if plain("Loss (total)") in set(f["Quantity"]))
    assert after[energy].equals(before[energy])                     # the physics, whatever the ratio's form
    form_choice(at, "pim", "ratio").set_value("friction")
    run(at)
    assert widget(at, "pim", "available_friction").value == pytest.approx(0.5)
    assert all(a.equals(b) for a, b in zip(shown_frames(at), before))


def test_a_ratio_no_friction_gives_is_not_switched_and_says_why():
    at = start(PIM_PAGE)
    widget(at, "pim", "impulse_ratio_pct").set_value(150.0)
    run(at)
    form_choice(at, "pim", "ratio").set_value("friction")
    run(at)
    assert any("The input form was not switched" in e and "within 0 to 100 % of μ0" in e for e in errors(at))
    assert form_choice(at, "pim", "ratio").value == "percent"


# ------------------------------------------------------------------ 3. COLM ways in --

def test_brach2007_fig3_from_separation_speeds_on_the_page():
    at = opened("colm", "colm_example1_continued_separation_speed")
    expected = {k: v for k, v in article.FIG3.items()
                if k.startswith(("separation_speed", "impact_speed", "impact_velocity", "restitution", "impulse_ratio",
                                 "critical", "delta_v", "departure_angle", "approach_angle"))}
    assert not mismatches(at, layout(at, "colm"), expected)
    assert shown(at, layout(at, "colm"), "drag_factor.0") == sheets.DASH


def test_brach2007_example1_travel_segments_on_the_page():
    at = opened("colm", "colm_example1_travel_segments")
    tabs = layout(at, "colm")
    for path, text in article.COLM_EXAMPLE1.items():
        if path == "restitution":
            continue
        assert float(shown(at, tabs, path)) == pytest.approx(float(text), abs=0.5 * 10 ** -len(text.split(".")[1])), path
    (table,) = [d for d in at.dataframe if d.key == widget_key(at, "colm", "segments:0")]
    assert table.value["distance"].tolist()[:2] == ["40", "26.8431"]       # text cells, six digits shown
    assert table.value["distance"].iloc[2:].isna().all()
    assert table.value["drag_factor"].tolist()[:2] == ["0.7", "0.7"]
    assert len(table.value) == 10                       # always ten rows: a table that grew would be a new widget


def test_separation_forms_keep_fig3_and_come_back_as_typed():
    at = start()
    draft = case_of(at, "colm")
    expected = {k: v for k, v in article.FIG3.items() if k.startswith(("impact_speed", "restitution", "delta_v"))}
    form_choice(at, "colm", "separation.0").set_value("speed")
    run(at)
    assert round(widget(at, "colm", "vehicles.0.separation_speed").value, 2) == 49.25
    assert not mismatches(at, layout(at, "colm"), expected)
    form_choice(at, "colm", "separation.0").set_value("travel")
    run(at)
    assert "vehicles.0.travel" not in keys(at)
    assert case_of(at, "colm")["vehicles"][0]["travel"][0]["drag_factor"] == pytest.approx(0.5640148)
    assert not mismatches(at, layout(at, "colm"), expected)
    form_choice(at, "colm", "separation.0").set_value("rest")
    run(at)
    assert case_of(at, "colm") == draft


def test_physics_classroom_truck_rear_ends_car_on_the_page():
    """The Physics Classroom: 600 000 J before, 450 000 J after; the truck at 20 m/s, the car at rest."""
    at = opened("colm", "colm_rear_end_truck_car")
    tabs = layout(at, "colm")
    assert shown(at, tabs, "energy.initial") == "600,000.0" and shown(at, tabs, "energy.final") == "450,000.0"
    assert shown(at, tabs, "impact_speed.0") == "20.00"
    assert widget(at, "colm", "vehicles.1.impact_speed").value == 0.0 and has_widget(at, "colm", "restitution")
    widget(at, "colm", "restitution").set_value(0.2)
    run(at)
    assert any(c.startswith("Give restitution or vehicles.1.impact_speed, not both") for c in red(at)), red(at)


def test_a_collinear_case_asks_for_an_assumed_e_or_a_known_speed():
    at = start()
    assert not has_widget(at, "colm", "restitution")                # Fig. 3 is solved by momentum alone
    widget(at, "colm", "vehicles.1.approach_angle").set_value(0.0)
    run(at)
    assert has_widget(at, "colm", "restitution") and has_widget(at, "colm", "vehicles.1.impact_speed")
    assert any("parallel" in e for e in errors(at))
    assert any("Collinear approach (rear-end, head-on)" in c.value for c in at.caption)


def test_gamma_not_given_is_said_on_the_page():
    at = start()
    widget(at, "colm", "crush_angle").set_value(None)
    run(at)
    assert any(w.startswith("**Crush angle assumed.**") for w in warnings(at))
    assert any("assume Γ = 0" in c.value for c in at.caption)


# ------------------------------------------------------------------ 4. impact point, SAE axes --

def test_brach2007_fig10_with_c_forward_and_left():
    at = start(PIM_PAGE)
    from tests.app.helpers import load_example
    at = load_example(at, "Example 2")
    form_choice(at, "pim", "point").set_value("frame")
    run(at)
    assert round(widget(at, "pim", "vehicles.1.impact_point.0").value, 3) == -6.459
    assert round(widget(at, "pim", "vehicles.1.impact_point.1").value, 3) == 2.428
    assert not mismatches(at, layout(at, "pim"), {k: v for k, v in article.FIG10.items()
                                                  if not k.startswith(FIG10_INPUTS)})


def test_brach2007_fig10_in_sae_axes_on_the_page():
    """Fig. 10 in SAE axes: vehicle 2 heads -90 deg, its C is 2.428 ft to the right (SAE lateral -2.428), the yaw
    rates read -265.88 and -323.30 deg/s; the case itself stays in crashcalc's axes."""
    from tests.app.helpers import load_example
    at = load_example(start(PIM_PAGE), "Example 2")
    draft = case_of(at, "pim")
    form_choice(at, "pim", "point").set_value("frame")
    run(at)
    form_choice(at, "pim", "axes").set_value("sae")
    run(at)
    assert widget(at, "pim", "vehicles.1.heading").value == -90.0
    assert widget(at, "pim", "vehicles.1.heading").label == "Heading θ (front) (SAE) [deg]"
    assert round(widget(at, "pim", "vehicles.1.impact_point.1").value, 3) == -2.428
    assert any("SAE axes:" in i for i in infos(at))
    label = plain("Ω yaw rate (CW +) (SAE)")
    (frame,) = [f for f in shown_frames(at) if label in set(f["Quantity"])]
    row = frame[frame["Quantity"] == label].iloc[0].tolist()
    assert row[1:3] == ["-265.88", "-323.30"]
    widget(at, "pim", "vehicles.0.yaw_rate").set_value(10.0)                 # typed in SAE: clockwise
    run(at)
    assert case_of(at, "pim")["vehicles"][0]["yaw_rate"] == -10.0
    assert case_of(at, "pim")["vehicles"][1]["heading"] == draft["vehicles"][1]["heading"] == 90.0
    form_choice(at, "pim", "axes").set_value("crashcalc")
    run(at)
    assert widget(at, "pim", "vehicles.0.yaw_rate").value == -10.0


def test_sae_widgets_show_the_case_mirrored_and_nothing_else():
    from tests.app.helpers import load_example
    at = load_example(start(PIM_PAGE), "Example 2")
    form_choice(at, "pim", "axes").set_value("sae")
    run(at)
    draft = case_of(at, "pim")
    entry = workspace(at).entry("pim")
    prefix = f"in:{entry.id}:{entry.revision}:"
    checked = 0
    for w in at.number_input:
        if w.key and w.key.startswith(prefix):
            path = w.key[len(prefix):]
            try:
                value = cs.get_path(draft, path)
            except KeyError:
                continue
            assert w.value == sae_value(path, float(value)), path
            checked += 1
    assert checked >= 15


# ------------------------------------------------------------------ 5. crush --

def test_campbell1974_barrier_ees_and_crush_energy_on_the_page():
    at = opened("colm", "colm_barrier_crush_energy")
    tabs = layout(at, "colm")
    assert shown(at, tabs, "energy_equivalent_speed_mph.0") == "35.0"
    assert shown(at, tabs, "crush_energy.0") == shown(at, tabs, "energy.loss") == "122,852.6"
    assert form_choice(at, "colm", "crush").value == "measured"
    assert widget(at, "colm", "vehicles.0.crush.A").label == "Stiffness A [lb/in]"
    assert widget(at, "colm", "vehicles.0.crush.B").label == "Stiffness B [lb/in²]"
    (profile,) = [t for t in at.text_input if t.key == widget_key(at, "colm", "vehicles.0.crush.profile")]
    assert profile.value == "20, 20, 20, 20, 20, 20" and profile.label == "Crush profile C1..Ck [in]"


def test_crush_inputs_in_si_are_in_centimetres_and_newtons():
    at = opened("colm", "colm_barrier_crush_energy", units="SI")
    assert widget(at, "colm", "vehicles.0.crush.A").label == "Stiffness A [N/cm]"
    assert widget(at, "colm", "vehicles.0.crush.width").label == "Damage width L [cm]"
    assert shown(at, layout(at, "colm"), "energy_equivalent_speed_kmh.0") == "56.3"      # 35 mph


@pytest.mark.parametrize("edit, needle", [
    (("number", "vehicles.0.crush.A", -3.0), "Must be at least 0 lb/in; got -3."),
    (("number", "vehicles.0.crush.B", 0.0), "Must be greater than 0 lb/in²; got 0."),
    (("text", "vehicles.0.crush.profile", "20, 20, 20"),
     "Must hold 2, 4 or 6 numbers (residual crush depths at equal spacing across the width); got 3."),
    (("text", "vehicles.0.crush.profile", "20, x"), 'Must be a number (at least 0 in); got "x".'),
], ids=["A<0", "B=0", "profile3", "profile-x"])
def test_bad_crush_inputs_are_marked_beside_their_fields(edit, needle):
    at = opened("colm", "colm_barrier_crush_energy")
    kind, path, value = edit
    if kind == "number":
        widget(at, "colm", path).set_value(value)
    else:
        (box,) = [t for t in at.text_input if t.key == widget_key(at, "colm", path)]
        box.input(value)
    run(at)
    assert needle in red(at), red(at)
    assert not result_tables(at)


def test_crush_switched_on_asks_for_both_vehicles():
    at = start(PIM_PAGE)
    form_choice(at, "pim", "crush").set_value("measured")
    run(at)
    assert has_widget(at, "pim", "vehicles.0.crush.A") and has_widget(at, "pim", "vehicles.1.crush.A")
    assert result_tables(at)                                      # nothing typed yet: nothing missing
    widget(at, "pim", "vehicles.0.crush.A").set_value(300.0)
    run(at)
    assert "Required: enter a value." in red(at) and not result_tables(at)


# ------------------------------------------------------------------ 6. outputs, grid, compare, help --

def test_brach2007_fig10_yaw_rate_change_and_direction_on_the_page():
    from tests.app.helpers import load_example
    at = load_example(start(PIM_PAGE), "Example 2")
    tabs = layout(at, "pim")
    assert shown(at, tabs, "delta_yaw_rate.0") == "265.9" and shown(at, tabs, "delta_yaw_rate.1") == "323.3"
    assert shown(at, tabs, "direction.0") == "15.1"


def test_the_grid_shows_the_case_values():
    at = start()
    at.session_state["entry_mode"] = "grid"
    run(at)
    grid = next(d for d in at.dataframe if d.key == widget_key(at, "colm", "grid:vehicles"))
    assert grid.value.loc["Weight W [lb]"].tolist() == ["2500", "2500"]          # text cells, six digits shown
    assert grid.value.loc["Drag factor f"].tolist() == ["0.564015", "0.7"]


def test_the_grid_of_a_fixed_object_and_a_separation_speed():
    at = opened("colm", "colm_barrier_crush_energy")
    at.session_state["entry_mode"] = "grid"
    run(at)
    grid = next(d for d in at.dataframe if d.key == widget_key(at, "colm", "grid:vehicles"))
    assert grid.value.loc["Separation speed V [ft/s]"].tolist()[0] == "0"
    assert grid.value.loc["Stiffness A [lb/in]"].tolist()[0] == "300.864"             # 300.8636... to six digits
    assert grid.value.loc["Pole or tree diameter [ft]"].isna().all()


def test_compare_page_with_a_fixed_object_on_both_sheets():
    at = start()
    ws = workspace(at)
    ws.replace({"colm": cs.load(EXAMPLES / "colm_tree_impact.json"), "pim": cs.load(EXAMPLES / "pim_tree_impact.json")},
               "files", units="SI")
    at = open_page(at, COMPARE_PAGE)
    (table,) = result_tables(at)
    loss = table.value[table.value["Quantity"] == "KE loss"].iloc[0].tolist()
    assert loss[1:3] == ["162,000", "162,000"]
    assert any("Vehicle 2 is a fixed object" in c.value for c in at.caption)
    ws.replace({"pim": cs.load(EXAMPLES / "pim_example1.json")}, "another", units="SI")
    run(at)
    assert any("Vehicle 2 is a fixed object on the COLM sheet and a vehicle on the PIM sheet" in e for e in errors(at))


def test_help_explains_each_capability_with_names_the_package_declares():
    at = start(HELP_PAGE)
    headers = [h.value for h in at.header]
    assert "Beyond the article: fixed objects, friction, more ways in, crush energy" in headers
    subheaders = {s.value for s in at.subheader}
    assert {s.title for s in capabilities.SECTIONS} <= subheaders
    assert capabilities.field_names() <= set(cs.VEHICLE_FIELDS) | set(cs.TOP_FIELDS)
    from crashcalc.checks import CHECKS
    assert {c for s in capabilities.SECTIONS for c in s.checks} <= set(CHECKS)
    text = "\n".join(m.value for m in at.markdown)
    assert "`available_friction`" in text and "`vehicles.N.travel`" in text


def test_every_new_table_row_reaches_the_downloads(deferred):
    at = opened("pim", "pim_small_overlap_barrier")
    name = next(n for n in deferred if n.endswith("_constants.csv"))
    csv = deferred[name]()
    assert "Contact at C (1 = sliding),,1.0" in (csv.decode() if isinstance(csv, bytes) else csv)
    tabs = layout(at, "pim")
    assert [tables.shown_frame(t) for t in tabs]
