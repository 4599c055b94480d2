"""Sidebar and session through AppTest: every page renders, units, examples, upload, the URL."""

from __future__ import annotations

import json
import zlib
import base64

import pytest

from crashcalc import case as cs
from crashcalc.units import factor
from tests.app.helpers import (successes, warnings, workspace, case_of, errors, layout, load_example, number, open_page, run, set_units, shown,
                                start, widget)
from tests.helpers import EXAMPLES
from crashcalc.case import split_case, compare_case
from workbench import examples, link

PAGES = {None: "Point mass (COLM)", "pages/pim.py": "Planar impact (PIM)",
         "pages/compare.py": "Compare COLM vs PIM", "pages/help.py": None}


@pytest.mark.parametrize("page", list(PAGES), ids=["colm", "pim", "compare", "help"])
def test_every_page_renders(page):
    at = start(page)
    assert at.title
    assert not errors(at)
    if PAGES[page]:
        assert at.title[0].value == PAGES[page]
        assert at.table
        assert at.radio(key="units_choice").value == "US"


def test_units_switch_keeps_the_physics_on_colm():
    at = start()
    us_tables = layout(at, "colm")
    us = {p: shown(at, us_tables, p) for p in ("restitution", "impulse_ratio", "pdof.0", "pdof.1",
                                               "energy.loss_pct", "separation_speed.0", "impact_speed.1",
                                               "impact_speed_mph.1", "travel_distance.0", "energy.loss")}
    at = set_units(at, "SI")
    si_tables = layout(at, "colm")
    assert case_of(at, "colm")["units"] == "SI"
    for p in ("restitution", "impulse_ratio", "pdof.0", "pdof.1", "energy.loss_pct"):
        assert shown(at, si_tables, p) == us[p], p
    checks = [("separation_speed.0", "separation_speed.0", "speed"), ("impact_speed.1", "impact_speed.1", "speed"),
              ("travel_distance.0", "travel_distance.0", "length"), ("energy.loss", "energy.loss", "energy")]
    for us_path, si_path, kind in checks:
        us_value, si_value = number(us[us_path]), number(shown(at, si_tables, si_path))
        # both shown at 2 (energy: 1) decimals: they agree within the two roundings
        step = 0.05 if kind == "energy" else 0.005
        assert abs(si_value - us_value * factor(kind, "US", "SI")) <= step * (1 + factor(kind, "US", "SI")), us_path
    mph_to_kmh = 1.609344                       # both shown at 1 decimal
    kmh = number(shown(at, si_tables, "impact_speed_kmh.1"))
    assert abs(kmh - number(us["impact_speed_mph.1"]) * mph_to_kmh) <= 0.05 * (1 + mph_to_kmh)
    assert widget(at, "colm", "vehicles.0.mass").label == "Mass m [kg]"
    # and back: the same numbers, the weight form restored
    at = set_units(at, "US")
    assert {p: shown(at, layout(at, "colm"), p) for p in us} == us
    assert widget(at, "colm", "vehicles.0.weight").value == pytest.approx(2500.0, abs=1e-9)


def test_units_switch_keeps_the_physics_on_pim():
    at = start("pages/pim.py")
    keys = ("yaw_rate.0", "yaw_rate.1", "energy.loss_pct", "pdof.0", "pdof.1", "q", "A", "C", "critical_impulse_ratio")
    us = {p: shown(at, layout(at, "pim"), p) for p in keys}
    at = set_units(at, "SI")
    assert {p: shown(at, layout(at, "pim"), p) for p in keys} == us
    assert widget(at, "pim", "vehicles.0.yaw_inertia").label == "Yaw inertia I [kg-m²]"
    at = set_units(at, "US")
    assert {p: shown(at, layout(at, "pim"), p) for p in keys} == us
    assert widget(at, "pim", "vehicles.0.mass").value == pytest.approx(77.71, abs=1e-9)   # mass form kept


def test_loading_an_example_in_si_converts_it():
    at = set_units(start(), "SI")
    at = load_example(at, "Example 2")
    assert case_of(at, "pim")["units"] == "SI"
    at = open_page(at, "pages/pim.py")
    assert shown(at, layout(at, "pim"), "yaw_rate.1") == "323.30"


def test_upload_a_compare_case_fills_both_sheets():
    at = start()
    data = (EXAMPLES / "compare_example2.json").read_bytes()
    at.file_uploader[0].set_value(("compare_example2.json", data, "application/json"))
    run(at)
    assert any("compare_example2.json" in s and "COLM and PIM" in s for s in successes(at))
    assert case_of(at, "colm")["method"] == "colm" and case_of(at, "pim")["method"] == "pim"
    assert shown(at, layout(at, "colm"), "separation_speed.0") == "49.25"
    at = open_page(at, "pages/pim.py")
    assert shown(at, layout(at, "pim"), "initial_velocity.1.1") == "73.13"     # the COLM impact velocity
    assert shown(at, layout(at, "pim"), "lever_arms.a") == "-6.459"


@pytest.mark.parametrize("content, message", [
    (b"{not json", "not valid JSON"),
    (b'{"method": "colm", "vehicles": []}', "vehicles: must hold exactly two vehicles"),
    (json.dumps({**json.loads((EXAMPLES / "colm_example1.json").read_text()), "crush_angel": 0}).encode(),
     "crush_angel: unknown field"),
    (b"[1, 2]", "must be a JSON object"),
])
def test_upload_of_a_bad_file_shows_crashcalc_message(content, message):
    at = start()
    at.file_uploader[0].set_value(("bad.json", content, "application/json"))
    run(at)
    assert any(e.startswith("bad.json was not loaded") and message in e for e in errors(at))
    assert shown(at, layout(at, "colm"), "separation_speed.0") == "49.25"      # the session is unchanged


def test_upload_of_a_bad_drag_factor_names_the_field_and_range():
    case = cs.load(EXAMPLES / "colm_example1.json")
    case["vehicles"][1]["drag_factor"] = 0
    at = start()
    at.file_uploader[0].set_value(("f.json", json.dumps(case).encode(), "application/json"))
    run(at)
    assert any("vehicles.1.drag_factor: must be in (0, 2]" in e for e in errors(at))


def test_link_reopens_the_cases():
    first = load_example(start(), "Example 2")
    params, _ = link.query_params_for(workspace(first).sheet_cases(), "US")
    at = start("pages/pim.py", query=params)
    assert not errors(at)
    assert shown(at, layout(at, "pim"), "q") == "0.411"
    assert case_of(at, "pim") == case_of(first, "pim")


def test_link_in_si_units():
    cases = examples.load_example("Example 1")
    at = start(query={**link.query_params_for(cases, "US")[0], "units": "SI"})
    assert case_of(at, "colm")["units"] == "SI"
    assert shown(at, layout(at, "colm"), "restitution") == "-0.05"


@pytest.mark.parametrize("params, part", [
    ({"colm": "not-a-case"}, "colm: not zlib-compressed data"),
    ({"pim": base64.urlsafe_b64encode(zlib.compress(b'{"method": "pim", "vehicles": "x"}')).decode()},
     "pim: vehicles: must be a list of two objects"),
    ({"pim": base64.urlsafe_b64encode(zlib.compress(b'[1, 2]')).decode()}, "pim: case: must be a JSON object"),
    ({"colm": link.encode_case(examples.load_example("Example 1")["pim"])}, "colm: method: the colm sheet needs"),
    ({"units": "furlongs"}, "units: must be US or SI"),
    ({"colm": "A" * 20_000}, "the limit is 16,384"),
])
def test_bad_link_shows_an_error_and_the_defaults(params, part):
    at = start(query=params)
    assert any("could not all be read" in e and part in e for e in errors(at)), errors(at)
    assert shown(at, layout(at, "colm"), "separation_speed.0") == "49.25"       # Example 1 continued


def test_a_link_holding_a_draft_with_problems_opens_it_as_it_was_with_the_problems_marked():
    """Issue 15, finding 2: the address bar holds what the screen shows, valid or not."""
    draft = examples.load_example("Example 2")["pim"]
    del draft["vehicles"][0]["mass"]
    draft["reconstruct"] = {"unknowns": [{"path": "vehicles.0.speed"}], "evidence": [{"kind": "yaw_rate"}]}
    at = start(query=link.query_params_for({"pim": draft}, "US")[0])
    assert any("with input problems" in w for w in warnings(at)), warnings(at)
    at = open_page(at, "pages/pim.py")
    assert case_of(at, "pim") == draft
    assert any("Required" in c.value for c in at.caption)
    draft["restitution"] = 7.5
    at = start(query=link.query_params_for({"pim": draft}, "US")[0])
    at = open_page(at, "pages/pim.py")
    assert case_of(at, "pim") == draft
    assert any("got 7.5" in c.value for c in at.caption if ":red[" in c.value)


def test_download_of_the_page_case():
    at = start()
    buttons = {b.label: b for b in at.get("download_button")}
    assert "Download the COLM case (JSON)" in buttons
    at = open_page(at, "pages/pim.py")
    assert "Download the PIM case (JSON)" in [b.label for b in at.get("download_button")]


# ---------------------------------------------------------- state functions --

def test_encode_decode_round_trip():
    case = examples.load_example("Example 2")["pim"]
    text = link.encode_case(case)
    assert set(text) <= set("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_")
    assert link.decode_case(text) == case


def test_decode_refuses_a_decompression_bomb():
    bomb = base64.urlsafe_b64encode(zlib.compress(b" " * 3_000_000, 9)).decode().rstrip("=")
    assert len(bomb) < link.MAX_LINK_CHARS
    with pytest.raises(ValueError, match="1 MiB"):
        link.decode_case(bomb)


def test_split_of_a_compare_case_and_back():
    case = cs.load(EXAMPLES / "compare_example1.json")
    parts = split_case(case)
    assert cs.prepare(parts["colm"]).method == "colm" and cs.prepare(parts["pim"]).method == "pim"
    again = cs.run(cs.prepare(compare_case(parts["colm"], parts["pim"])))
    orig = cs.run(cs.prepare(case))
    for key in ("colm", "pim"):
        assert cs.report(cs.prepare(case), orig)[key] == cs.report(cs.prepare(case), again)[key]


def test_point_mass_upload_is_refused():
    case = {"method": "point_mass", "units": "US", "restitution": 0.1,
            "vehicles": [{"mass": 1, "velocity": [10, 0]}, {"mass": 1, "velocity": [0, 0]}]}
    with pytest.raises(ValueError, match="has no sheet"):
        split_case(cs.parse(json.dumps(case).encode()))


def test_upload_with_mixed_input_forms_is_shown_in_one_form():
    case = cs.load(EXAMPLES / "colm_example1_continued.json")
    v2 = case["vehicles"][1]
    x, y = v2.pop("rest")
    v2["rest_distance"], v2["departure_angle"] = (x * x + y * y) ** 0.5, 48.366460663429805
    v2["mass"] = v2.pop("weight") / 32.17404855643045
    case["vehicles"][0]["heading"] = 0.0
    at = start()
    at.file_uploader[0].set_value(("mixed.json", json.dumps(case).encode(), "application/json"))
    run(at)
    assert not errors(at)
    shown_case = case_of(at, "colm")
    assert all("rest" in v and "weight" in v and "heading" in v for v in shown_case["vehicles"])
    assert widget(at, "colm", "vehicles.1.rest.0").value == pytest.approx(32.0)
    tables = layout(at, "colm")
    assert shown(at, tables, "separation_speed.1") == "46.58" and shown(at, tables, "restitution") == "0.00"


@pytest.mark.parametrize("name", list(examples.EXAMPLES))
def test_every_sidebar_example_loads_and_solves_on_its_sheets(name):
    """Each example loads without an error on the sheets it fills, and leaves the other sheet's case."""
    at = start()
    before = case_of(at, "pim")
    at = load_example(at, name)
    assert not errors(at)
    assert any(s.startswith(f"Loaded {name}") for s in successes(at)), successes(at)
    files = dict(zip(("colm", "pim"), examples.EXAMPLES[name]))
    for sheet, page in (("colm", "pages/colm.py"), ("pim", "pages/pim.py")):
        at = open_page(at, page)
        assert not errors(at), (sheet, errors(at))
        if files[sheet] is None:
            assert case_of(at, sheet) == before if sheet == "pim" else True
        else:
            assert case_of(at, sheet)["name"] == cs.load(EXAMPLES / f"{files[sheet]}.json")["name"]
            assert at.table, sheet
