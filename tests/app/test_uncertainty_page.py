"""Uncertainty page through AppTest: the Monte Carlo of Example 1 continued over the drag factors and of
Example 2 reconstructed, against crashcalc.montecarlo called directly; the run as a job (its progress
counted per pass, its place in the queue while another session's job runs, Cancel), the results kept by
the run's key; the server's cap on N (a link carrying a larger N starts nothing); bad blocks; the samples
downloads."""

from __future__ import annotations

import io
import json
import time

import pandas as pd
import pytest

from crashcalc import montecarlo
from tests.app.analysis_helpers import edited, open_analysis, preset, same_texts, shown_table, text_of
from tests.app.helpers import case_of, errors, run, start, warnings, workspace
from workbench import jobs, link, uncertainty
from workbench.jobs import panel, tasks
from workbench.text import plain

EXAMPLE1 = "Example 1 continued, drag factors uncertain"
EXAMPLE2 = "Example 2 reconstructed, evidence uncertain"


@pytest.fixture(autouse=True)
def no_stored_results(app_jobs):
    """Each test starts with no run made (the results are shared by the sessions of a server)."""
    app_jobs.forget()
    yield
    for owner in list(app_jobs._tickets):
        app_jobs.cancel(owner)
    app_jobs.forget()


@pytest.fixture
def default_caps(monkeypatch, app_jobs):
    """The server's default caps on N (10^6 forward, 10^4 a reconstruction) for the page."""
    monkeypatch.setattr(jobs, "_SETTINGS", jobs.Settings(workers=1, running=1))


def owner(at) -> str:
    """The session's owner token of its jobs ("" before the page asked for one)."""
    return at.session_state[panel.OWNER] if panel.OWNER in at.session_state else ""


def finish(at):
    """Wait for the session's run to end, then rerun the page (as the progress fragment does)."""
    status = jobs.shared().wait(owner(at), timeout=300)
    assert status is not None and not status.active, status
    return run(at)


def start_run(at):
    at.button(key="montecarlo_run").click()
    return run(at)


def chosen_outputs(at, sheet: str, kind: str = "forward") -> list[str]:
    return list(at.multiselect(key=f"mc_outputs:{sheet}:{kind}").value)


def test_uncertainty_page_renders_without_a_block():
    at = open_analysis("uncertainty")
    assert at.title[0].value == "Uncertainty" and not errors(at)
    assert any("no uncertainty block yet" in i.value for i in at.info)
    assert not [b for b in at.button if b.key == "montecarlo_run"]


def test_brach2007_example1_continued_montecarlo_matches_crashcalc(deferred):
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    assert at.button_group(key="analysis_sheet:uncertainty").value == "colm"
    case = case_of(at, "colm")
    outs = chosen_outputs(at, "colm")
    assert outs == list(montecarlo.DEFAULT_OUTPUTS["colm"])
    assert not at.table or not [t for t in at.table if "Mean" in t.value.columns]     # nothing before the run
    finish(start_run(at))
    direct = montecarlo.run(case, outs)
    assert direct.n == 100_000 and direct.seed == 2007
    assert same_texts(at, uncertainty.stats_table(direct, "colm", case, "US"))
    assert same_texts(at, uncertainty.run_table(direct))
    shown = shown_table(at, uncertainty.stats_table(direct, "colm", case, "US"))
    e = shown[shown["Quantity"] == "Coefficient of restitution e"].iloc[0]
    assert float(e[plain("2.5 %")]) < 0 < float(e[plain("97.5 %")])   # the article's point: e < 0 is likely
    assert direct.checks["negative_restitution"] > 0.5
    run_texts = shown_table(at, uncertainty.run_table(direct))
    assert plain("Negative restitution *") in list(run_texts["Quantity"])
    assert len(at.image) == 1                                          # the histograms
    key = uncertainty.run_key(case, outs)                              # drawn by the job, as the page draws them
    drawn = uncertainty.stored_png(key, 3)
    assert drawn is not None and drawn == tasks.histogram_png(uncertainty.histograms(direct, "colm", case, "US"), 3)
    sens = [t.value for t in at.table if t.value.columns[0] == "Output"]
    assert len(sens) == 1 and sens[0].equals(uncertainty.sensitivity_frame(direct, "colm", case, "US"))
    first = direct.sensitivity["restitution"][0]
    assert first["input"] in ("vehicles.0.drag_factor", "vehicles.1.drag_factor") and abs(first["rho"]) > 0.6


def test_a_second_session_shows_the_stored_results_without_running():
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    finish(start_run(at))
    other = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    assert jobs.shared().status(owner(other)) is None                        # no job of its own
    assert [t for t in other.table if "Mean" in t.value.columns]          # shown at once: the case's results
    assert not [b for b in other.button if b.key == "montecarlo_run"]


def test_results_are_those_of_the_inputs_on_screen():
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    finish(start_run(at))
    edited(at, "colm", lambda c: c["uncertainty"].update(seed=11))
    assert not [t for t in at.table if "Mean" in t.value.columns]          # another case: no results yet
    assert [b for b in at.button if b.key == "montecarlo_run"]
    edited(at, "colm", lambda c: c["uncertainty"].update(seed=2007))
    assert [t for t in at.table if "Mean" in t.value.columns]              # back: the stored results


def progress_texts(at) -> list[str]:
    return [p.proto.text for p in at.get("progress")]


def test_progress_bar_counts_the_samples_of_n_and_cancel_stops_the_run():
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    edited(at, "colm", lambda c: c["uncertainty"].update(n=10_000_000))
    start_run(at)
    status = jobs.shared().status(owner(at))
    assert status.state == "running", status
    for _ in range(100):                             # until the worker has said how far it is
        if jobs.shared().status(owner(at)).progress.total:
            break
        jobs.shared().wait(owner(at), 0.1)
    run(at)
    (text,) = progress_texts(at)
    assert text.startswith("Monte Carlo: ") and text.endswith(" of 10,000,000 samples evaluated"), text
    assert [b for b in at.button if b.key == "montecarlo_cancel"]
    at.button(key="montecarlo_cancel").click()
    run(at)
    status = jobs.shared().wait(owner(at), 10)
    assert status.state == "cancelled" and 0 < status.progress.done < 10_000_000, status
    run(at)
    (warning,) = [w for w in warnings(at) if w.startswith("Cancelled")]
    assert warning.startswith("Cancelled after ") and warning.endswith(" of 10,000,000 samples: no results.")
    assert not [t for t in at.table if "Mean" in t.value.columns]
    assert [b for b in at.button if b.key == "montecarlo_run"]
    assert app_idle()


def app_idle(within: float = 10.0) -> bool:
    """The server runs no job (within ``within`` s)."""
    deadline = time.monotonic() + within
    while jobs.shared().counts()["running"]:
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


def test_a_second_session_waits_in_the_queue_with_its_place_shown():
    first = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    edited(first, "colm", lambda c: c["uncertainty"].update(n=10_000_000))
    start_run(first)
    second = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    edited(second, "colm", lambda c: c["uncertainty"].update(n=3000))
    start_run(second)
    assert jobs.shared().status(owner(second)).state == "queued"
    (text,) = progress_texts(second)
    assert text == ("Waiting for a free worker: next to run (this server runs 1 job at a time: 1 running, "
                    "1 waiting)")
    assert [b for b in second.button if b.key == "montecarlo_cancel"]
    first.button(key="montecarlo_cancel").click()
    run(first)
    finish(second)
    assert [t for t in second.table if "Mean" in t.value.columns]      # its run ran once the slot was free
    assert jobs.shared().status(owner(first)).state == "cancelled"


def test_a_run_above_the_servers_cap_is_refused_naming_the_field_and_range(default_caps):
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    edited(at, "colm", lambda c: c["uncertainty"].update(n=1_000_001))
    (message,) = [e for e in errors(at) if "Samples N" in e]
    assert message == ("Samples N: this server runs N from 1 to 1,000,000 for a forward run; got 1,000,001. The "
                       "command line (python -m crashcalc montecarlo) runs up to 10,000,000.")
    assert not [b for b in at.button if b.key == "montecarlo_run"]
    assert any(c.value.startswith(":red[This server runs N from 1 to 1,000,000") for c in at.caption)
    edited(at, "colm", lambda c: c["uncertainty"].update(n=1_000_000))
    assert [b for b in at.button if b.key == "montecarlo_run"] and not errors(at)


def test_a_reconstruction_is_capped_lower(default_caps):
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE2)
    edited(at, "pim", lambda c: c["uncertainty"].update(n=10_001))
    (message,) = [e for e in errors(at) if "Samples N" in e]
    assert "from 1 to 10,000 for a reconstruction (every sample solved again); got 10,001" in message
    assert not [b for b in at.button if b.key == "montecarlo_run"]


def test_a_link_carrying_n_of_ten_million_starts_no_job(default_caps):
    case = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1).session_state["workspace"].draft("colm")
    case = json.loads(json.dumps(case))
    case["uncertainty"]["n"] = 10_000_000
    at = start("pages/uncertainty.py", query=link.query_params_for({"colm": case}, "US")[0])
    if at.button_group(key="analysis_sheet:uncertainty").value != "colm":
        at.button_group(key="analysis_sheet:uncertainty").set_value("colm")
        run(at)
    assert case_of(at, "colm")["uncertainty"]["n"] == 10_000_000
    assert any("this server runs N from 1 to 1,000,000" in e for e in errors(at)), errors(at)
    assert not [b for b in at.button if b.key == "montecarlo_run"]
    assert jobs.shared().status(owner(at)) is None
    assert jobs.shared().counts()["running"] == jobs.shared().counts()["queued"] == 0


def test_brach2007_example2_reconstructed_montecarlo_of_the_unknowns():
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE2)
    case = case_of(at, "pim")
    outs = chosen_outputs(at, "pim", "reconstruction")
    assert outs == ["vehicles.0.speed", "vehicles.1.speed", "restitution", "impulse_ratio_pct"]
    assert at.multiselect(key="mc_outputs:pim:reconstruction").options[:4] == [
        "Initial speed v, veh 1 [ft/s]", "Initial speed v, veh 2 [ft/s]", "Restitution e",
        "Impulse ratio \u03bc, % of critical [%]"]                       # the unknowns, not the sheet's results
    assert at.checkbox(key=f"in:{workspace(at).entry('pim').id}:{workspace(at).entry('pim').revision}:"
                           "uncertainty.sample_evidence").value is True
    finish(start_run(at))
    direct = montecarlo.run(case, outs)
    assert direct.kind == "reconstruction" and direct.n == 2000
    assert same_texts(at, uncertainty.stats_table(direct, "pim", case, "US"))
    mean = direct.outputs["vehicles.0.speed"]["mean"]
    assert abs(mean - 61.9) < 0.2                     # the samples scatter around Fig. 10's initial speed
    assert "Evidence: Vx, veh 1" in text_of(at)       # the sampled evidence ranked as inputs


@pytest.mark.parametrize("change, field", [
    (lambda c: c["uncertainty"]["inputs"][0].update(low=0.9), "uncertainty.inputs.0.low"),
    (lambda c: c["uncertainty"].update(n=20_000_000), "uncertainty.n"),
    (lambda c: c["uncertainty"]["inputs"][1].update(path="vehicles.1.speed"), "uncertainty.inputs.1.path"),
    (lambda c: c["uncertainty"]["inputs"][0].update(distribution="normal"), "uncertainty.inputs.0.low"),
    (lambda c: c["uncertainty"].update(seed=-1), "uncertainty.seed"),
])
def test_a_bad_block_is_an_error_naming_the_field(change, field):
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    edited(at, "colm", change)
    assert any(field in e for e in errors(at)), errors(at)
    assert not [b for b in at.button if b.key == "montecarlo_run"]


def test_a_run_that_fails_says_why_naming_the_field():
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    case = case_of(at, "colm")
    manager = jobs.shared()
    manager.submit("a test", "k", tasks.montecarlo, case, ["velocity.0.0"])          # not a COLM result
    status = manager.wait("a test", 60)
    assert status.state == "failed" and status.error.startswith("velocity.0.0:"), status
    assert status.field == "velocity.0.0"


def test_samples_download_as_csv_and_parquet(deferred):
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    edited(at, "colm", lambda c: c["uncertainty"].update(n=3000))
    finish(start_run(at))
    case, outs = case_of(at, "colm"), chosen_outputs(at, "colm")
    labels = [b.label for b in at.get("download_button")]
    assert "Samples (all 3,000), CSV" in labels and "Samples (all 3,000), Parquet" in labels
    names = [n for n in deferred if n.endswith("_samples.csv") or n.endswith("_samples.parquet")]
    assert len(names) == 2, list(deferred)
    csv = pd.read_csv(io.BytesIO(next(deferred[n] for n in names if n.endswith(".csv"))()))
    parquet = pd.read_parquet(io.BytesIO(next(deferred[n] for n in names if n.endswith(".parquet"))()))
    assert len(csv) == len(parquet) == 3000
    assert list(csv.columns[:3]) == ["sample", "vehicles.0.drag_factor", "vehicles.1.drag_factor"]
    direct = montecarlo.run(case, outs)
    assert csv["restitution"].mean() == pytest.approx(direct.outputs["restitution"]["mean"], rel=1e-12)
    assert parquet["restitution"].to_numpy().tolist() == csv["restitution"].to_numpy().tolist()


def test_samples_beyond_the_cap_are_the_first_samples_of_the_run(tmp_path):
    case = json.loads(json.dumps(preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
                                 .session_state["workspace"].draft("colm")))
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    montecarlo.run(case, ["restitution"], n=5000, samples=a)
    montecarlo.run(case, ["restitution"], n=1234, samples=b)
    assert pd.read_csv(a).iloc[:1234].equals(pd.read_csv(b))


def test_removing_the_block_leaves_the_sheet_case():
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    before = case_of(at, "colm")
    at.button(key="remove:uncertainty").click()
    run(at)
    after = case_of(at, "colm")
    assert "uncertainty" not in after and {k: v for k, v in before.items() if k != "uncertainty"} == after


def test_a_bad_server_setting_is_said_on_the_page_naming_the_variable(monkeypatch):
    bad = jobs.SettingsError("CRASHCALC_JOB_QUEUE", "must be a whole number from 0 to 10,000; got 'many'")
    monkeypatch.setattr(jobs, "_SETTINGS", bad)
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    (message,) = [e for e in errors(at) if "CRASHCALC_JOB_QUEUE" in e]
    assert message.startswith("The server's job settings are not valid: CRASHCALC_JOB_QUEUE: must be a whole "
                              "number from 0 to 10,000; got 'many'")
    assert not [b for b in at.button if b.key == "montecarlo_run"]


def test_a_run_with_every_sample_refused_says_so_above_its_results():
    """Issue 15: a run whose every sample is refused showed null statistics and only "Accepted (valid)
    samples 0 %"; the page now shows the run's warning (its reason and a sample), and no NaN."""
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)

    def parallel(case):
        case["uncertainty"].update(n=400, inputs=[{"path": "vehicles.0.approach_angle", "distribution": "uniform",
                                                   "low": 89.5, "high": 90.5}])
    edited(at, "colm", parallel)
    at = finish(start_run(at))
    shown = warnings(at)
    assert any(w.startswith("**No valid sample.** No valid sample: all 400 samples were refused") and
               "Parallel approach" in w for w in shown), shown
    for table in at.table:
        assert not table.value.astype(str).apply(lambda c: c.str.contains("nan", case=False)).any().any()
    assert not errors(at)


def test_run_pressed_with_a_seed_typed_runs_the_seed_typed():
    """Issue 15: a browser sends a value typed without Enter and the click on Run in one rerun; the run is of
    the inputs on screen (the seed typed), not of the case before it, and needs no second press."""
    at = preset(open_analysis("uncertainty"), "uncertainty", EXAMPLE1)
    [seed] = [w for w in at.number_input if w.label == "Seed"]
    seed.set_value(11)
    at.button(key="montecarlo_run").click()
    at = finish(run(at))
    assert case_of(at, "colm")["uncertainty"]["seed"] == 11
    expected = montecarlo.run(case_of(at, "colm"), list(chosen_outputs(at, "colm")))
    stats = [t for t in at.table if "Mean" in t.value.columns]
    assert stats and not warnings(at)
    assert uncertainty.stored(uncertainty.run_key(case_of(at, "colm"), chosen_outputs(at, "colm"))) is not None
    assert expected.seed == 11
