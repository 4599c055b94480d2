"""What-if page through AppTest: the article's Example 1 -> Example 2 curve (C along vehicle 2's side, its
ends at Figs. 8 and 10), one-input curves and two-input heat maps against crashcalc.sweep called directly,
ranges outside an input's valid range, the CSV; a large grid as a job of the server's executor (the same
table, its place in the queue behind another session's job, Cancel, and a session's Monte Carlo it does not
stop unasked)."""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
import pytest

from crashcalc import sweep
from tests.app.analysis_helpers import edited, open_analysis, preset, put_case
from tests.app.helpers import case_of, errors, load_example, open_page, run, set_units, warnings
from tests.article import FIG8, FIG10
from tests.helpers import matches_printed
from workbench import export, jobs, whatif
from workbench.jobs import panel


def table_shown(at) -> pd.DataFrame:
    (frame,) = [d.value for d in at.dataframe]
    return frame.reset_index(drop=True)


def column(frame: pd.DataFrame, label: str) -> np.ndarray:
    """The column labelled ``label`` (with or without its unit)."""
    (name,) = [c for c in frame.columns if c == label or c.startswith(label + " [")]
    return frame[name].to_numpy(dtype=float)


def test_whatif_page_renders_a_curve_of_the_pim_case():
    at = open_analysis("whatif")
    assert at.title[0].value == "What-if" and not errors(at)
    assert len(at.image) == 1
    frame = table_shown(at)
    case = case_of(at, "pim")
    direct = sweep.sweep(case, sweep.axis("restitution", 0.0, 1.0, 51), sweep.DEFAULT_OUTPUTS["pim"])
    assert np.array_equal(column(frame, "Restitution e"), direct.data["restitution"])
    assert np.allclose(column(frame, "Loss (total)"), direct.data["energy.loss"], rtol=0, atol=0)


def test_brach2007_example1_to_example2_curve_ends_at_figs_8_and_10():
    at = load_example(open_analysis("whatif"), "Example 2")
    at.button(key="whatif_preset").click()
    run(at)
    assert not errors(at) and len(at.image) == 1
    frame = table_shown(at)
    assert len(frame) == 41
    ends = {"yaw_rate.0": column(frame, "\u03a9 yaw rate (CCW +), veh 1"),
            "yaw_rate.1": column(frame, "\u03a9 yaw rate (CCW +), veh 2"),
            "energy.loss": column(frame, "Loss (total)"), "delta_v.0": column(frame, "\u0394V, veh 1")}
    for path, values in ends.items():
        if path in FIG8:
            assert matches_printed(values[0], FIG8[path]), (path, values[0])
        assert matches_printed(values[-1], FIG10[path]), (path, values[-1])
    # C moves on a straight line: the forward and lateral coordinates are linear in the distance along it
    along = column(frame, "Along the line")
    fwd = column(frame, "Impact point C (forward, left), forward, veh 2")
    assert np.allclose(np.diff(along), along[-1] / 40) and np.allclose(np.diff(fwd), fwd[-1] / 40)
    f0, l0, f1, l1 = whatif.example_line()
    assert (f0, l0) == pytest.approx((0.0, 2.6), abs=1e-12) and np.hypot(f1, l1) == pytest.approx(6.9)


def test_two_inputs_make_a_heat_map_of_the_grid():
    at = open_analysis("whatif")
    at.button_group(key="whatif:pim:US:mode").set_value("two")
    run(at)
    assert not errors(at) and len(at.image) == 1
    frame = table_shown(at)
    assert len(frame) == 31 * 31
    case = case_of(at, "pim")
    direct = sweep.sweep(case, [sweep.axis("restitution", 0.0, 1.0, 31), sweep.axis("impulse_ratio_pct", 50.0,
                                                                                      150.0, 31)],
                         sweep.DEFAULT_OUTPUTS["pim"])
    assert np.array_equal(column(frame, "Loss (total)"), direct.data["energy.loss"], equal_nan=True)
    assert at.selectbox(key="whatif:pim:US:heat").value == "delta_v.0"


def test_a_range_outside_the_valid_range_is_an_error_naming_the_input():
    at = open_analysis("whatif")
    at.number_input(key="whatif:pim:US:a.low").set_value(-0.5)
    run(at)
    (message,) = [e for e in errors(at) if "No sweep" in e]
    assert "Restitution e" in message and "valid range" in message
    assert not at.image


def test_colm_sweeps_a_drag_factor():
    at = open_analysis("whatif", "colm")
    assert not errors(at)
    frame = table_shown(at)
    case = case_of(at, "colm")
    f = case["vehicles"][0]["drag_factor"]
    lo, hi = whatif.suggested_range("vehicles.0.drag_factor", f)
    direct = sweep.sweep(case, sweep.axis("vehicles.0.drag_factor", lo, hi, 51), sweep.DEFAULT_OUTPUTS["colm"])
    assert np.array_equal(column(frame, "Coefficient of restitution e"), direct.data["restitution"])
    assert "line" not in at.button_group(key="whatif:colm:US:mode").options


def test_sweep_csv_is_the_full_precision_table(deferred):
    at = open_analysis("whatif")
    (name,) = [n for n in deferred if n.endswith("_whatif.csv")]
    data = deferred[name]().decode("utf-8-sig")
    assert data.startswith('"# Case: ') and '"# Table: What-if sweep"' in data
    csv = pd.read_csv(io.StringIO(data), skiprows=export.CSV_COMMENT_LINES)
    assert list(csv.columns)[:2] == ["restitution", "delta_v.0"] and len(csv) == 51
    assert np.array_equal(csv["energy.loss"].to_numpy(), column(table_shown(at), "Loss (total)"))


def test_settings_are_kept_per_unit_system_and_per_mode():
    at = open_analysis("whatif")
    offered = at.selectbox(key="whatif:pim:US:a.path").options           # the case gives velocity, not speed
    assert "Initial velocity, vx, veh 1 [ft/s]" in offered and "Initial speed v, veh 1 [ft/s]" not in offered
    at.selectbox(key="whatif:pim:US:a.path").set_value("vehicles.0.velocity.0")
    run(at)
    assert (at.number_input(key="whatif:pim:US:a.low").value, at.number_input(key="whatif:pim:US:a.high").value) \
        == whatif.suggested_range("vehicles.0.velocity.0", 61.9) == (30.95, 92.85)
    at.number_input(key="whatif:pim:US:a.steps.one").set_value(1000)
    run(at)
    at.button_group(key="whatif:pim:US:mode").set_value("two")   # a grid offers fewer steps per axis
    run(at)
    assert at.number_input(key="whatif:pim:US:a.steps.two").value == 31 and not errors(at)
    set_units(at, "SI")
    assert at.button_group(key="whatif:pim:SI:mode").value == "one"
    assert at.number_input(key="whatif:pim:SI:a.low").value == 0.0      # restitution again: nothing in feet
    assert not errors(at)


def test_a_case_that_is_not_a_collision_is_refused_not_swept():
    at = open_analysis("whatif")
    case = case_of(at, "pim")
    case["crush_angle"] = 180.0                                   # n points from vehicle 2 into vehicle 1
    put_case(at, "pim", case)
    assert any("cannot be solved" in e for e in errors(at)) and not at.image and not at.dataframe


# ------------------------------------------------------------------ large sweeps: jobs --

@pytest.fixture
def no_jobs(app_jobs):
    """No stored results nor jobs before and after (the executor is the server's, shared by the tests)."""
    app_jobs.forget()
    yield app_jobs
    for owner in list(app_jobs._tickets):
        app_jobs.cancel(owner)
    app_jobs.forget()


def owner(at) -> str:
    return at.session_state[panel.OWNER] if panel.OWNER in at.session_state else ""


def large_grid(at, steps: int = whatif.MAX_GRID):
    """The PIM sheet's two-input grid at ``steps`` x ``steps`` points."""
    if at.button_group(key="analysis_sheet:whatif").value != "pim":
        at.button_group(key="analysis_sheet:whatif").set_value("pim")
        run(at)
    at.button_group(key="whatif:pim:US:mode").set_value("two")
    run(at)
    at.number_input(key="whatif:pim:US:a.steps.two").set_value(steps)
    at.number_input(key="whatif:pim:US:b.steps.two").set_value(steps)
    return run(at)


def until_done(at):
    status = jobs.shared().wait(owner(at), 120)
    assert status is not None and not status.active, status
    return run(at)


def long_montecarlo(at):
    """Start a Monte Carlo of 10^7 samples in the session (it runs for many seconds)."""
    preset(open_page(at, "pages/uncertainty.py"), "uncertainty", "Example 1 continued, drag factors uncertain")
    edited(at, "colm", lambda c: c["uncertainty"].update(n=10_000_000))
    at.button(key="montecarlo_run").click()
    run(at)
    assert jobs.shared().status(owner(at)).state == "running"
    return at


def test_a_large_grid_is_a_job_with_the_table_of_crashcalc(no_jobs):
    assert 251 * 251 > whatif.SYNC_POINTS >= 31 * 31
    at = large_grid(open_analysis("whatif"))
    assert jobs.shared().status(owner(at)).key.startswith("sweep:")        # not computed in the script
    if not at.dataframe:
        until_done(at)
    assert not errors(at) and len(at.image) == 1
    frame = table_shown(at)
    assert len(frame) == 251 * 251
    case = case_of(at, "pim")
    direct = sweep.sweep(case, [sweep.axis("restitution", 0.0, 1.0, 251),
                                sweep.axis("impulse_ratio_pct", 50.0, 150.0, 251)], sweep.DEFAULT_OUTPUTS["pim"])
    assert np.array_equal(column(frame, "Loss (total)"), direct.data["energy.loss"], equal_nan=True)
    again = large_grid(open_analysis("whatif"))                         # another session: the stored result
    assert len(table_shown(again)) == 251 * 251 and jobs.shared().status(owner(again)) is None      # no job


def test_a_large_grid_waits_behind_another_sessions_job_and_cancel_stops_it(no_jobs):
    other = long_montecarlo(open_analysis("uncertainty"))
    at = large_grid(open_analysis("whatif"))
    assert jobs.shared().status(owner(at)).state == "queued"
    (bar,) = at.get("progress")
    assert bar.proto.text.startswith("Waiting for a free worker: next to run")
    assert not at.dataframe and not at.image
    at.button(key="whatif_cancel").click()
    run(at)
    assert jobs.shared().status(owner(at)).state == "cancelled"
    assert any(w == "The sweep of 63,001 points was cancelled." for w in warnings(at)), warnings(at)
    other.button(key="montecarlo_cancel").click()
    run(other)
    at.button(key="whatif_run").click()
    run(at)
    if not at.dataframe:
        until_done(at)
    assert len(table_shown(at)) == 251 * 251


def test_a_large_grid_does_not_stop_the_sessions_monte_carlo_unasked(no_jobs):
    at = long_montecarlo(open_analysis("uncertainty"))
    large_grid(open_page(at, "pages/whatif.py"))
    assert any("This session's Monte Carlo is running" in i.value for i in at.info)
    assert jobs.shared().status(owner(at)).key.startswith("montecarlo:")
    assert jobs.shared().status(owner(at)).state == "running"
    at.button(key="whatif_run").click()
    run(at)
    if not at.dataframe:
        until_done(at)
    assert len(table_shown(at)) == 251 * 251
    assert jobs.shared().status(owner(at)).key.startswith("sweep:")        # the Monte Carlo was left


def test_a_large_grid_outside_the_valid_range_fails_naming_the_input(no_jobs):
    at = large_grid(open_analysis("whatif"))
    at.number_input(key="whatif:pim:US:a.low").set_value(-0.5)
    run(at)
    if not any("No sweep" in e for e in errors(at)):
        until_done(at)
    (message,) = [e for e in errors(at) if "No sweep" in e]
    assert "Restitution e" in message and "valid range" in message
    assert jobs.shared().status(owner(at)).state == "failed" and not at.image
