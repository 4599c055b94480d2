"""What the random browser user of issue 15 (tests/browser/test_random_use.py) found losing typed values, in the
workspace without Streamlit.

A switch of units (or of input form) that cannot write a case in the other units is refused, naming the
field, and changes no case: a number too large for the other units (it would be infinite, and a draft holding
one can be written neither in the link nor in a file), weights and masses converted through g = 0 (a mass
m g with g = 0 is a weight of 0). Undo of a replacement restores the cases replaced and keeps the cases added
since.
"""

from __future__ import annotations

import copy

import pytest

from crashcalc import case as cs
from tests.helpers import EXAMPLES
from workbench.workspace import Workspace, converted, converted_units


def load(name: str) -> dict:
    return cs.load(EXAMPLES / f"{name}.json")


def workspace(units: str = "US") -> Workspace:
    return Workspace.from_sheets({"colm": load("colm_example1_continued"), "pim": load("pim_example1")}, units)


@pytest.mark.parametrize("units, vehicle, field", [
    ("US", {"mass": 1e308}, "vehicles.0.mass"),               # kg -> lb of weight: x 2.2 x 32.2
    ("US", {"rest": [1e308, 1.0]}, "vehicles.0.rest.0"),     # m -> ft
    ("US", {"separation_speed": 1e308}, "vehicles.0.separation_speed"),
])
def test_a_number_too_large_for_the_other_units_is_refused_naming_it(units, vehicle, field):
    draft = {"method": "colm", "units": "SI", "vehicles": [vehicle, {}]}
    with pytest.raises(ValueError, match=rf"^{field.replace('.', '[.]')} = 1e\+308 is too large to write in US units"):
        converted_units(draft, units)


def test_the_largest_numbers_that_fit_still_convert():
    out = converted_units({"method": "colm", "units": "US", "vehicles": [{"weight": 1e308, "rest": [1e308, 0]}, {}]},
                          "SI")
    assert out["vehicles"][0]["rest"][0] == pytest.approx(3.048e307)
    assert out["vehicles"][0]["mass"] == pytest.approx(1e308 * 0.45359237)


@pytest.mark.parametrize("g", [0, 0.0, -0.0])
@pytest.mark.parametrize("src, dst, size", [("US", "SI", "weight"), ("SI", "US", "mass")])
def test_g_zero_refuses_to_convert_weights_and_masses(g, src, dst, size):
    draft = {"method": "colm", "units": src, "g": g, "vehicles": [{size: 3000.0}, {}]}
    with pytest.raises(ValueError, match=r"^g = -?0: the vehicles' weights and masses cannot be converted"):
        converted_units(draft, dst)


def test_g_zero_with_no_weight_nor_mass_converts():
    assert converted_units({"method": "colm", "units": "SI", "g": 0.0, "vehicles": [{}, {}]}, "US")["g"] == 0.0


def test_g_zero_refuses_a_block_range_of_a_weight():
    draft = {"method": "colm", "units": "US", "g": 0.0, "vehicles": [{}, {}],
             "uncertainty": {"inputs": [{"path": "vehicles.0.weight", "distribution": "uniform", "low": 2000.0,
                                         "high": 3000.0}]}}
    with pytest.raises(ValueError, match="^g = 0"):
        converted_units(draft, "SI")


def test_a_refused_switch_changes_no_case_of_the_workspace():
    """The PIM case converts, the COLM case cannot: neither is changed, nor the units, nor the undo's cases."""
    ws = workspace("SI")
    ws.replace({"pim": load("pim_example2")}, "Example 2")          # an undo snapshot to convert too
    ws.set_value(ws.entry("colm").id, "vehicles.1.mass", 1e308)
    before = copy.deepcopy(([e.draft for e in ws.entries], [e.draft for e in ws.undo_snapshot.entries],
                            [(e.base, e.revision, e.us_size) for e in ws.entries]))
    with pytest.raises(ValueError, match=r"^the case 'Example 1 continued': vehicles[.]1[.]mass = 1e\+308 is too "
                                         "large to write in US units"):
        ws.convert_units("US")
    assert ws.units == "SI" and ws.undo_snapshot.units == "SI"
    assert ([e.draft for e in ws.entries], [e.draft for e in ws.undo_snapshot.entries],
            [(e.base, e.revision, e.us_size) for e in ws.entries]) == before
    ws.set_value(ws.entry("colm").id, "vehicles.1.mass", 1200.0)     # corrected: the switch goes through
    ws.convert_units("US")
    assert ws.units == "US" and ws.entry("colm").draft["vehicles"][1]["weight"] == pytest.approx(
        1200 / 0.45359237, rel=1e-9)


def test_a_case_undo_would_restore_is_named_as_such_when_it_stops_a_switch():
    ws = workspace("SI")
    ws.set_value(ws.entry("pim").id, "vehicles.0.mass", 1e308)
    ws.replace({"pim": load("pim_example2")}, "Example 2")
    with pytest.raises(ValueError, match=r"^the case 'Example 1 \(planar\)' \(one of the cases Undo restores, from "
                                         r"before Example 2\): vehicles[.]0[.]mass = 1e\+308"):
        ws.convert_units("US")
    assert ws.units == "SI"


def test_a_value_typed_before_a_switch_that_it_cannot_follow_is_kept_aside():
    """1e308 kg typed on the SI revision, arriving after the switch to US: kept aside, said why, never infinite."""
    ws = workspace("SI")
    entry = ws.entry("colm")
    revision = entry.revision
    ws.convert_units("US")
    ws.apply_typed(entry.id, revision, "vehicles.0.mass", 1e308)
    kept = ws.unapplied[(entry.id, "vehicles.0.mass")]
    assert kept.value == 1e308 and kept.units == "SI"
    assert "cannot be written in US units" in kept.reason and "too large" in kept.reason
    assert entry.draft["vehicles"][0]["weight"] == pytest.approx(2500.0)


def test_a_switch_of_the_size_form_that_would_lose_a_number_is_refused():
    weights = {"method": "colm", "units": "US", "vehicles": [{"weight": 3000.0}, {"weight": 1e308}]}
    with pytest.raises(ValueError, match="^g = 0: the vehicles' weights and masses cannot be converted as mass"):
        converted({**weights, "g": 0.0}, "size", "mass", {})
    with pytest.raises(ValueError, match=r"^vehicles[.]1[.]weight = 1e\+308 is too large to write as mass"):
        converted({**weights, "g": 1e-10}, "size", "mass", {})
    ws = workspace()
    entry = ws.entry("colm")
    ws.set_value(entry.id, "g", 0.0)
    before = copy.deepcopy(entry.draft)
    with pytest.raises(ValueError, match="^g = 0"):
        ws.switch_form(entry.id, "size", "mass")
    assert entry.draft == before and entry.forms["size"] == "weight"


# ------------------------------------------------------------------ undo --

def test_undo_restores_the_cases_replaced_and_keeps_the_cases_added_since():
    """Found with the same random user: Undo of an example also removed a case added after it, typed into."""
    ws = workspace()
    colm = ws.entry("colm")
    ws.set_value(colm.id, "vehicles.0.weight", 2600.0)
    ws.replace({"colm": load("colm_example1")}, "Example 1")
    mine = ws.new_case("colm")
    ws.set_value(mine.id, "vehicles.0.weight", 3100.0)
    ws.duplicate(mine.id)
    assert ws.undo() == "Example 1"
    assert ws.entry("colm").id == colm.id and ws.entry("colm").draft["vehicles"][0]["weight"] == 2600.0
    assert [e.name for e in ws.entries] == ["Example 1 continued", "Example 1 (planar)", "New case", "New case (copy)"]
    assert ws.entries[2] is mine and mine.draft["vehicles"][0]["weight"] == 3100.0


def test_undo_of_a_library_file_restores_the_library_and_keeps_a_case_added_since():
    ws = workspace()
    before = [e.name for e in ws.entries]
    ws.open_library({"crashcalc": "library", "cases": [load("colm_example1"), load("pim_example2")]}, "lib.json")
    added = ws.new_case("pim")
    ws.undo()
    assert [e.name for e in ws.entries] == [*before, "New case"] and ws.entries[-1] is added
