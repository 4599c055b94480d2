"""What-if sweeps (crashcalc.sweep): the article's Example 1 -> Example 2 curve, grids, linked axes,
tables and every bad sweep."""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest

from crashcalc import case as cs
from crashcalc.sweep import along_side, axis, sweep
from tests import article
from tests.helpers import EXAMPLES, matches_printed

PIM1 = json.loads((EXAMPLES / "pim_example1.json").read_text())
PIM2 = json.loads((EXAMPLES / "pim_example2.json").read_text())
CURVE = ("delta_v.0", "delta_v.1", "energy.loss", "yaw_rate.0", "yaw_rate.1")


def example2_c():
    """Example 2's C in vehicle 2's frame (forward, lateral) [ft]: d = 6.9 ft at phi = 159.4 deg."""
    d, phi = PIM2["vehicles"][1]["impact_distance"], math.radians(PIM2["vehicles"][1]["impact_angle"])
    return d * math.cos(phi), d * math.sin(phi)


def test_brach2007_example1_to_example2_curve():
    # C moves along vehicle 2's side from Example 1's point (2.6 ft left of its CG) to Example 2's (over the
    # rear wheel): one linked axis of d and phi; its ends are Table 1's planar columns (Figs. 8 and 10) at
    # their printed precision
    d, phi = along_side((0.0, 2.6), example2_c(), 21)
    table = sweep(PIM1, axis("vehicles.1.impact_distance", values=d, link={"vehicles.1.impact_angle": phi}), CURVE)
    assert table.shape == (21,) and table.columns[:2] == ("vehicles.1.impact_distance", "vehicles.1.impact_angle")
    assert table.data["valid"].all()
    for row, fig in ((0, article.TABLE1["pim1"]), (-1, article.TABLE1["pim2"])):
        for name in CURVE:
            assert matches_printed(table.data[name][row], fig[name]), (row, name)
    assert table.units["energy.loss"] == "ft-lb" and table.units["vehicles.1.impact_angle"] == "deg"
    # between the ends the curve is smooth: no step jumps by more than a tenth of the whole change
    dv = table.data["delta_v.0"]
    assert np.max(np.abs(np.diff(dv))) < 0.1 * abs(dv[-1] - dv[0]) + 1.0


def test_sweep_points_equal_single_solves():
    table = sweep(PIM2, [axis("restitution", 0, 0.6, 4), axis("vehicles.0.velocity.0", 50, 70, 3)],
                  ["delta_v.0", "energy.loss_pct", "speed_mph.1"])
    assert table.shape == (4, 3) and len(table.rows()) == 12
    for k in (0, 5, 11):
        e, v = table.data["restitution"][k], table.data["vehicles.0.velocity.0"][k]
        one = copy.deepcopy(PIM2)
        one["restitution"] = float(e)
        one["vehicles"][0]["velocity"][0] = float(v)
        rep = cs.solve(one)
        assert table.data["delta_v.0"][k] == pytest.approx(rep["delta_v"][0], rel=1e-12)
        assert table.data["speed_mph.1"][k] == pytest.approx(rep["speed_mph"][1], rel=1e-12)
    assert table.data["restitution"].tolist() == pytest.approx([0.0] * 3 + [0.2] * 3 + [0.4] * 3 + [0.6] * 3)
    assert table.units["speed_mph.1"] == "mph"


def test_points_that_are_not_collisions_have_no_outputs():
    table = sweep(PIM2, axis("crush_angle", -180, 180, 37), ["delta_v.0"])
    valid = table.data["valid"]
    assert valid.any() and not valid.all()
    assert np.isnan(table.data["delta_v.0"][~valid]).all()
    rows = table.to_dict()["rows"]
    assert any(r[1] is None and r[2] is False for r in rows)
    csv = table.to_csv().splitlines()
    assert csv[0] == "crush_angle,delta_v.0,valid" and any(line.endswith(",,false") for line in csv)


def test_default_outputs_and_frame():
    table = sweep(json.loads((EXAMPLES / "colm_example1.json").read_text()), axis("vehicles.0.drag_factor", 0.5, 0.8, 4))
    assert "restitution" in table.columns
    frame = table.to_frame()
    assert list(frame.columns) == list(table.columns) and len(frame) == 4
    assert table.warnings.get("negative_restitution", 0) >= 1


BAD = [
    ("unknown path", lambda: sweep(PIM2, axis("vehicles.0.colour", 0, 1, 3)),
     "vehicles.0.colour: 'vehicles.0.colour' is not a numeric case field"),
    ("unused by the method", lambda: sweep(PIM2, axis("vehicles.0.drag_factor", 0.5, 0.8, 3)),
     "vehicles.0.drag_factor: 'vehicles.0.drag_factor' is not used by the pim method"),
    ("out of range", lambda: sweep(PIM2, axis("restitution", 0, 2, 3)),
     "restitution: the sweep leaves its valid range: must be in [0, 1]; got 2"),
    ("no steps", lambda: axis("restitution", 0, 1, 0), "restitution: --steps must be a whole number from 1 to 1,000,000; got 0"),
    ("too many points", lambda: sweep(PIM2, [axis("restitution", 0, 1, 2000), axis("crush_angle", 0, 1, 2000)]),
     "steps: the sweep has 4,000,000 points; at most 1,000,000"),
    ("linked lengths", lambda: axis("restitution", 0, 1, 3, link={"crush_angle": [1.0, 2.0]}),
     "crush_angle: a linked path needs as many values as restitution (3); got 2"),
    ("bad output", lambda: sweep(PIM2, axis("restitution", 0, 1, 3), ["bounce"]), "bounce: not a result value"),
    ("twice", lambda: sweep(PIM2, [axis("restitution", 0, 1, 3), axis("restitution", 0, 1, 3)]),
     "restitution: is varied twice"),
    ("not given", lambda: sweep(PIM2, axis("vehicles.0.speed", 10, 20, 3)),
     "vehicles.0.speed: the case gives no value at 'vehicles.0.speed'"),
]


@pytest.mark.parametrize("name, call, message", BAD, ids=[b[0] for b in BAD])
def test_bad_sweep_is_one_clear_error(name, call, message):
    with pytest.raises(ValueError) as exc:
        call()
    assert str(exc.value).startswith(message), str(exc.value)


def test_progress_after_each_chunk_and_cancel():
    case = cs.load(EXAMPLES / "pim_example2.json")
    grid = [axis("restitution", 0.0, 1.0, 50), axis("impulse_ratio_pct", 50.0, 150.0, 20)]
    seen = []
    table = sweep(case, grid, ["energy.loss"], chunk=300, progress=lambda done, total: seen.append((done, total)))
    assert seen == [(300, 1000), (600, 1000), (900, 1000), (1000, 1000)]
    assert np.array_equal(table.data["energy.loss"], sweep(case, grid, ["energy.loss"]).data["energy.loss"])
    from crashcalc.batch import Cancelled
    from crashcalc.montecarlo import Cancelled as MonteCarloCancelled

    asked = []
    with pytest.raises(Cancelled):
        sweep(case, grid, ["energy.loss"], chunk=300, cancel=lambda: asked.append(1) or len(asked) >= 2)
    assert len(asked) == 2 and MonteCarloCancelled is Cancelled         # one class for every chunked run
