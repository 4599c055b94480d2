"""The command line under real use (issue 15): every number option and every whole-number case field is
bounded before it is used, every command's exit status is the one docs/cli.md gives (a result that
cannot be written is 1, never 2), and a Monte Carlo run whose statistics are null or rest on few samples
says so in its JSON and on stderr. In process (:func:`tests.helpers.run_cli`)."""

from __future__ import annotations

import copy
import json
import os

import numpy as np
import pytest

from crashcalc import case as cs
from crashcalc import cli
from crashcalc import montecarlo as mc
from crashcalc.case.blocks import MAX_SAMPLES, MAX_SEED, MAX_STARTS, whole
from crashcalc.reconstruct import reconstruct
from crashcalc.sweep import MAX_POINTS, axis
from crashcalc.validation import InputError, OutputError
from tests.helpers import EXAMPLES, run_cli

COLM_MC = EXAMPLES / "colm_example1_continued_montecarlo.json"
RECON = EXAMPLES / "pim_example2_reconstruct.json"
PIM = EXAMPLES / "pim_example2.json"
COLM = EXAMPLES / "colm_example1.json"
SWEEP = ["sweep", PIM, "--vary", "restitution"]


def one_line(run, status: int, text: str) -> None:
    assert run.status == status and len(run.lines) == 1 and run.out == "", run
    assert run.lines[0] == f"crashcalc: error: {text}", run.lines[0]


def load(path) -> dict:
    return json.loads(path.read_text())


# ------------------------------------------------------------------ integer options --

def test_the_issues_seed_of_400_zeros_is_one_line_naming_the_option_and_its_range():
    """Issue 15: --seed 1 followed by 400 zeros ended in "internal error (OverflowError ...)", status 1."""
    run = run_cli("montecarlo", COLM_MC, "--seed", "1" + "0" * 400)
    one_line(run, 2, 'argument --seed: must be a whole number from 0 to 2^63 - 1; got "1' + "0" * 39 + '…" (401 '
                     'characters)')


#: (argv before the option, option, low, high as the message words it)
INTEGER_OPTIONS = [
    (["montecarlo", COLM_MC], "--n", 1, f"{MAX_SAMPLES:,}"),
    (["montecarlo", COLM_MC], "--seed", 0, "2^63 - 1"),
    (["reconstruct", RECON], "--starts", 0, f"{MAX_STARTS}"),
    ([*SWEEP, "--range", "0", "1"], "--steps", 1, f"{MAX_POINTS:,}"),
]
HOSTILE_INTEGERS = ["1" + "0" * 400, "9" * 5000, "1e400", "-1e400", "inf", "-inf", "nan", "NaN", "2.5", "1e-3",
                    "-1", "x", "", "0x10", "1e", "१२"]


@pytest.mark.parametrize("text", HOSTILE_INTEGERS)
@pytest.mark.parametrize("argv, option, low, high", INTEGER_OPTIONS, ids=[o[1] for o in INTEGER_OPTIONS])
def test_every_integer_option_refuses_what_is_no_whole_number_in_its_range(argv, option, low, high, text):
    run = run_cli(*argv, option, text)
    assert run.status == 2 and len(run.lines) == 1 and run.out == "", run
    assert run.lines[0].startswith(f"crashcalc: error: argument {option}: must be a whole number from {low} to "
                                   f"{high}; got "), run.lines[0]
    assert len(run.lines[0]) < 200


@pytest.mark.parametrize("argv, option, low, high", INTEGER_OPTIONS, ids=[o[1] for o in INTEGER_OPTIONS])
def test_every_integer_option_refuses_one_beyond_each_end(argv, option, low, high):
    top = {"--n": MAX_SAMPLES, "--seed": MAX_SEED, "--starts": MAX_STARTS, "--steps": MAX_POINTS}[option]
    for text in (str(low - 1), str(top + 1), f"{float(top) * 10:e}"):
        run = run_cli(*argv, option, text)
        assert run.status == 2 and run.lines[0].startswith(f"crashcalc: error: argument {option}: must be a whole "
                                                           f"number from {low} to {high}"), (text, run)


def test_integer_options_take_their_ends_and_whole_floats():
    parser = cli.build_parser()
    mc_args = parser.parse_args(["montecarlo", "x.json", "--n", "1e7", "--seed", str(MAX_SEED)])
    assert (mc_args.n, mc_args.seed) == (MAX_SAMPLES, MAX_SEED) and type(mc_args.seed) is int
    assert parser.parse_args(["montecarlo", "x.json", "--n", "1", "--seed", "0"]).n == 1
    assert parser.parse_args(["reconstruct", "x.json", "--starts", "32.0"]).starts == 32
    assert parser.parse_args(["sweep", "x.json", "--vary", "e", "--steps", "1_000_000"]).steps == [MAX_POINTS]
    assert parser.parse_args(["solve", "x.json", "--indent", " 16 "]).indent == 16


def test_negative_numbers_in_any_notation_are_values_not_options():
    """argparse knew only "-1" and "-1.5": "--range -1e3 5" was "expected 2 arguments"."""
    parser = cli.build_parser()
    args = parser.parse_args(["sweep", "x.json", "--vary", "a", "--range", "-1e3", "-.5", "--values", "-1_0", "-2."])
    assert args.range == [[-1000.0, -0.5]] and args.values == [[-10.0, -2.0]]
    one_line(run_cli(*SWEEP, "--range", "-1e-3", "1", "--steps", "3"), 2,
             "--range restitution: the sweep leaves its valid range: must be in [0, 1]; got -0.001")


@pytest.mark.parametrize("option, message", [
    ("--indent", 'argument --indent: must be an integer from 0 to 16; got "--"'),
    ("--n", 'argument --n: must be a whole number from 1 to 10,000,000; got "--"'),
])
def test_an_option_given_a_double_dash_as_its_value_refuses_it(option, message):
    """Found by the fuzz suite: argparse handed --indent=-- an empty list, and json.dumps failed (exit 1)."""
    argv = ["montecarlo", COLM_MC] if option == "--n" else ["solve", PIM]
    one_line(run_cli(*argv, f"{option}=--"), 2, message)


def test_a_seed_above_2_to_the_53_keeps_every_digit():
    """A seed is an integer: parsed as one (a float would round 2^53 + 1 to 2^53, another run)."""
    seed = 2 ** 53 + 1
    run = run_cli("montecarlo", COLM_MC, "--n", "20", "--seed", str(seed), "--output", "restitution")
    assert run.status == 0 and json.loads(run.out)["seed"] == seed
    other = run_cli("montecarlo", COLM_MC, "--n", "20", "--seed", str(seed - 1), "--output", "restitution")
    assert json.loads(other.out)["outputs"] != json.loads(run.out)["outputs"]


@pytest.mark.parametrize("argv", [
    [*SWEEP, "--range", "0", "{}", "--steps", "3"],
    [*SWEEP, "--values", "0.5", "{}"],
    ["seek", COLM, "--vary", "vehicles.0.drag_factor", "--target", "restitution=0", "--range", "0.1", "{}"],
], ids=["sweep range", "sweep values", "seek range"])
@pytest.mark.parametrize("text", ["inf", "-inf", "nan", "1e400", "-1e400", "Infinity", "x", "1" * 400, "٣"])
def test_number_options_refuse_what_is_no_finite_number_before_use(argv, text):
    option = next(a for a in argv if a in ("--range", "--values"))
    run = run_cli(*[text if a == "{}" else a for a in argv])
    one_line(run, 2, f"argument {option}: must be a finite number; got {cli._given(text)}")


def test_an_absurd_but_finite_range_is_refused_by_the_fields_range():
    one_line(run_cli(*SWEEP, "--range", "0", "1e308", "--steps", "3"), 2,
             "--range restitution: the sweep leaves its valid range: must be in [0, 1]; got 5e+307")


# ------------------------------------------------------------------ whole-number case fields --

def with_block(path, block: str, **fields) -> str:
    case = load(path)
    case[block].update(fields)
    return json.dumps(case)


HUGE = "1" + "0" * 400


@pytest.mark.parametrize("field, value, text", [
    ("n", HUGE, "must be a whole number from 1 to 10,000,000; got an integer of 401 digits"),
    ("n", "1e400", "must be a whole number from 1 to 10,000,000; got inf"),
    ("n", "1e308", "must be a whole number from 1 to 10,000,000; got 1e+308"),
    ("n", "2.5", "must be a whole number from 1 to 10,000,000; got 2.5"),
    ("n", "true", "must be a number (a whole number from 1 to 10,000,000); got true"),
    ("seed", HUGE, "must be a whole number from 0 to 2^63 - 1; got an integer of 401 digits"),
    ("seed", "-" + HUGE, "must be a whole number from 0 to 2^63 - 1; got an integer of 401 digits"),
    ("seed", str(2 ** 63), "must be a whole number from 0 to 2^63 - 1; got 9,223,372,036,854,775,808"),
    ("seed", "9.3e18", "must be a whole number from 0 to 2^63 - 1; got 9.3e+18"),
    ("seed", '"1"', 'must be a number (a whole number from 0 to 2^63 - 1); got "1"'),
])
def test_a_whole_number_field_of_the_uncertainty_block_names_its_range(field, value, text):
    data = with_block(COLM_MC, "uncertainty", **{field: 0}).replace(f'"{field}": 0', f'"{field}": {value}')
    one_line(run_cli("montecarlo", "-", "--n", "10", stdin=data), 2, f"uncertainty.{field}: {text}")
    with pytest.raises(InputError, match=rf"^uncertainty\.{field}: "):
        cs.prepare(json.loads(data))


def test_whole_number_fields_of_the_reconstruct_block_name_their_range():
    data = with_block(RECON, "reconstruct", starts=0).replace('"starts": 0', f'"starts": {HUGE}')
    one_line(run_cli("reconstruct", "-", stdin=data), 2,
             "reconstruct.starts: must be a whole number from 0 to 32; got an integer of 401 digits")
    case = load(RECON)
    case["reconstruct"]["evidence"] = [{"kind": "yaw_rate", "vehicle": 0.5, "value": 265.9, "sd": 5}]
    one_line(run_cli("reconstruct", "-", stdin=json.dumps(case)), 2,
             "reconstruct.evidence.0.vehicle: must be a whole number from 0 to 1; got 0.5")


def test_the_whole_number_fields_are_integers_in_the_published_schema():
    defs = cs.case_schema()["$defs"]
    assert defs["Uncertainty"]["properties"]["seed"] | {"description": ""} == {
        "description": "", "type": "integer", "minimum": 0, "maximum": MAX_SEED, "default": 0}
    assert defs["Uncertainty"]["properties"]["n"]["type"] == defs["Reconstruct"]["properties"]["starts"]["type"] \
        == defs["Evidence"]["properties"]["vehicle"]["type"] == defs["Travel"]["properties"]["vehicle"]["type"] \
        == "integer"


def test_the_seed_of_a_case_keeps_every_digit():
    data = with_block(COLM_MC, "uncertainty", seed=MAX_SEED)
    assert cs.prepare(json.loads(data)).case.uncertainty.seed == MAX_SEED
    assert mc.run(json.loads(data), ["restitution"], n=5).seed == MAX_SEED


# ------------------------------------------------------------------ the package's own bounds --

@pytest.mark.parametrize("value", [float("inf"), float("-inf"), float("nan"), 1e400, 10 ** 400, 2.5, True, "3",
                                   None, np.float64("inf"), [1]])
def test_whole_refuses_anything_but_a_whole_number_in_range_without_converting_it(value):
    if value is None:
        value = object()
    with pytest.raises(InputError, match=r"^x: must be a whole number from 0 to 9; got "):
        whole("x", value, 0, 9)


def test_whole_takes_ints_numpy_integers_and_whole_floats():
    assert whole("x", np.int64(3), 0, 9) == 3 and whole("x", 9.0, 0, 9) == 9 and type(whole("x", 9.0, 0, 9)) is int


@pytest.mark.parametrize("kw, text", [
    ({"n": float("inf")}, "n: must be a whole number from 1 to 10,000,000; got inf"),
    ({"n": float("nan")}, "n: must be a whole number from 1 to 10,000,000; got nan"),
    ({"seed": 1e400}, "seed: must be a whole number from 0 to 2^63 - 1; got inf"),
    ({"seed": 10 ** 400}, "seed: must be a whole number from 0 to 2^63 - 1; got an integer of about 401 digits"),
])
def test_montecarlo_run_bounds_n_and_seed(kw, text):
    with pytest.raises(InputError) as err:
        mc.run(load(COLM_MC), ["restitution"], **kw)
    assert str(err.value) == text and err.value.source == next(iter(kw))


@pytest.mark.parametrize("spread", [float("inf"), float("nan"), 33, -1, 10 ** 9, 1.5])
def test_reconstruct_bounds_its_spread_starts(spread):
    with pytest.raises(InputError, match=r"^starts: must be a whole number from 0 to 32; got ") as err:
        reconstruct(load(RECON), spread)
    assert err.value.source == "starts"


@pytest.mark.parametrize("steps", [float("inf"), float("nan"), None, 0, MAX_POINTS + 1, 2.5])
def test_a_sweep_axis_bounds_its_steps(steps):
    with pytest.raises(InputError, match=r"^restitution: --steps must be a whole number from 1 to 1,000,000"):
        axis("restitution", 0, 1, steps)


@pytest.mark.parametrize("steps", [float("inf"), 0, 10 ** 400, 2.5])
def test_along_side_bounds_its_steps(steps):
    from crashcalc.sweep import along_side
    with pytest.raises(InputError, match=r"^steps: must be a whole number from 1 to 1,000,000; got "):
        along_side((0.0, 2.6), (1.0, 2.6), steps)


@pytest.mark.parametrize("low, high", [(0, float("inf")), (float("nan"), 1), ("0", 1), (None, 1)])
def test_a_sweep_axis_bounds_its_range(low, high):
    with pytest.raises(InputError, match=r"^restitution: the range must be two finite numbers LO HI"):
        axis("restitution", low, high, 3)


# ------------------------------------------------------------------ exit status of a result not written --

def symlink_to_dev_full(tmp_path, name: str):
    link = tmp_path / name
    os.symlink("/dev/full", link)
    return link


@pytest.mark.parametrize("argv", [
    ["reconstruct", RECON], ["montecarlo", COLM_MC, "--n", "50"], [*SWEEP, "--range", "0", "1", "--steps", "3"],
    [*SWEEP, "--range", "0", "1", "--steps", "3", "--format", "csv"], ["report", PIM, "-o", "-"],
], ids=["reconstruct", "montecarlo", "sweep json", "sweep csv", "report to stdout"])
def test_every_command_into_dev_full_is_one_line_and_status_1(argv):
    with open("/dev/full", "w") as full:
        one_line(run_cli(*argv, stdout=full), 1, "cannot write the result to standard output: No space left on "
                                                 "device")


@pytest.mark.parametrize("argv", [[*SWEEP, "--range", "0", "1", "--steps", "3", "--format", "csv"],
                                  ["report", PIM, "-o", "-"], ["montecarlo", COLM_MC, "--n", "50"]],
                         ids=["sweep csv", "report to stdout", "montecarlo"])
def test_every_command_into_a_closed_pipe_is_one_line_and_status_1(argv):
    read_end, write_end = os.pipe()
    os.close(read_end)
    with open(write_end, "w") as pipe:
        one_line(run_cli(*argv, stdout=pipe), 1, "cannot write the result to standard output: Broken pipe")


def test_report_into_dev_full_a_directory_or_a_missing_folder_is_status_1(tmp_path):
    """Issue 15: report -o /dev/full exited 2, where docs/cli.md promises 1 for a result not written."""
    for target, why in ((symlink_to_dev_full(tmp_path, "full.pdf"), "No space left on device"),
                        ("/dev/full", "No space left on device"), (tmp_path, "Is a directory"),
                        (tmp_path / "no" / "x.pdf", "No such file or directory")):
        one_line(run_cli("report", PIM, "-o", target), 1, f"-o {target}: cannot write the PDF: {why}")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["full.pdf"]      # no half-written file left


def test_a_report_replaces_an_old_file_whole(tmp_path):
    out = tmp_path / "r.pdf"
    out.write_bytes(b"old")
    os.chmod(out, 0o644)
    run = run_cli("report", PIM, "-o", out)
    assert run.status == 0 and run.err == "" and run.out == ""
    assert out.read_bytes().startswith(b"%PDF") and [p.name for p in tmp_path.iterdir()] == ["r.pdf"]


def test_a_report_through_a_symbolic_link_writes_the_file_it_names(tmp_path):
    real = tmp_path / "real.pdf"
    real.write_bytes(b"old")
    os.symlink(real, tmp_path / "link.pdf")
    assert run_cli("report", PIM, "-o", tmp_path / "link.pdf").status == 0
    assert (tmp_path / "link.pdf").is_symlink() and real.read_bytes().startswith(b"%PDF")


def test_montecarlo_samples_not_written_are_status_1_a_bad_name_status_2(tmp_path):
    (tmp_path / "dir.csv").mkdir()
    for target, why in ((symlink_to_dev_full(tmp_path, "full.csv"), "No space left on device"),
                        (symlink_to_dev_full(tmp_path, "full.parquet"), "No space left on device"),
                        (tmp_path / "dir.csv", "Is a directory"),
                        (tmp_path / "no" / "s.csv", "No such file or directory")):
        run = run_cli("montecarlo", COLM_MC, "--n", "50", "--samples", target)
        assert run.status == 1 and len(run.lines) == 1, run
        assert run.lines[0].startswith(f"crashcalc: error: samples file {target}: cannot be written: ")
        assert why in run.lines[0], run.lines[0]
    one_line(run_cli("montecarlo", COLM_MC, "--n", "50", "--samples", tmp_path / "s.txt"), 2,
             f"--samples {tmp_path / 's.txt'}: must be a file name ending in .csv or .parquet")


def test_the_package_raises_output_error_for_a_samples_file_not_written(tmp_path):
    (tmp_path / "d.csv").mkdir()
    with pytest.raises(OutputError, match=r"samples file .*d\.csv: cannot be written: Is a directory"):
        mc.run(load(COLM_MC), ["restitution"], n=10, samples=tmp_path / "d.csv")
    with pytest.raises(InputError, match=r"must be a file name ending in \.csv or \.parquet"):
        mc.run(load(COLM_MC), ["restitution"], n=10, samples=tmp_path)


# ------------------------------------------------------------------ Monte Carlo warnings --

def refused_everywhere(low=89.5, high=90.5, n=400) -> dict:
    """Example 1 with vehicle 1's approach direction uniform within 1 deg of vehicle 2's (90 deg): parallel,
    every sample refused; with a wider range, the samples within 1 deg of 90 deg."""
    case = load(COLM)
    case["uncertainty"] = {"n": n, "inputs": [{"path": "vehicles.0.approach_angle", "distribution": "uniform",
                                               "low": low, "high": high}]}
    return case


def test_a_run_with_every_sample_refused_warns_in_its_json_and_on_stderr():
    """Issue 15: such a run exited 0 with every statistic null and no warning but valid_share 0.0."""
    run = run_cli("montecarlo", "-", "--output", "restitution", stdin=json.dumps(refused_everywhere()))
    assert run.status == 0, run
    out = json.loads(run.out)
    assert out["valid_share"] == 0.0 and out["outputs"]["restitution"]["mean"] is None
    [warning] = out["warnings"]
    assert warning["code"] == "no_valid_sample" and warning["share"] == 1.0
    assert warning["reason"] == "parallel_approach" and warning["reason_share"] == 1.0
    assert warning["examined"] == mc.DIAGNOSED_SAMPLES
    assert warning["message"].startswith("No valid sample: all 400 samples were refused, so every statistic is "
                                         "null; main reason: Parallel approach (parallel_approach), in 64 of the "
                                         "first 64 refused samples; sample 0: approach_angle: the pre-impact "
                                         "directions ")
    assert run.lines == ["crashcalc: warning: " + warning["message"]]


def test_a_run_with_fewer_than_half_valid_warns_and_names_the_share():
    result = mc.run(refused_everywhere(89.0, 92.0, n=2000), ["restitution"])
    refused = 1 - result.valid_share
    assert abs(refused - 2 / 3) < 0.05 and result.checks["refused"] == refused
    [warning] = result.warnings
    assert (warning.code, warning.share, warning.reason) == ("low_valid_share", refused, "parallel_approach")
    assert warning.message.startswith(f"Only {100 * result.valid_share:.3g} % of the 2,000 samples are valid "
                                      f"collisions ({round(refused * 2000):,} refused; main reason: Parallel approach")
    assert result.outputs["restitution"]["n"] == round(2000 * result.valid_share)
    run = run_cli("montecarlo", "-", "--output", "restitution", "--n", "2000",
                  stdin=json.dumps(refused_everywhere(89.0, 92.0)))
    assert run.status == 0 and run.lines == ["crashcalc: warning: " + warning.message]
    assert json.loads(run.out)["warnings"] == [warning.to_dict()]


def test_a_run_with_most_samples_valid_has_no_warning_and_an_empty_stderr():
    result = mc.run(refused_everywhere(88.0, 92.0, n=2000), ["restitution"])
    assert 0.5 < result.valid_share < 0.55 and result.warnings == ()        # half refused: no warning yet
    run = run_cli("montecarlo", COLM_MC, "--n", "200", "--output", "restitution")
    assert run.status == 0 and run.err == "" and json.loads(run.out)["warnings"] == []


def test_the_main_reason_of_a_reconstruction_is_counted_not_examined():
    found = mc.run_warnings(100, 10, {"not_converged": 60, "refused": 30}, {"x": {"n": 10}}, [(0, None)])
    [warning] = found
    assert (warning.code, warning.reason, warning.reason_share, warning.examined) == \
        ("low_valid_share", "not_converged", 60 / 90, 0)
    assert "main reason: Reconstruction not converged (not_converged), 66.7 % of them" in warning.message


def test_an_output_without_a_value_in_any_valid_sample_warns():
    found = mc.run_warnings(100, 100, {}, {"impulse_ratio_pct": {"n": 0}, "speed.0": {"n": 100}}, [])
    assert [(w.code, w.output) for w in found] == [("no_value", "impulse_ratio_pct")]
    assert found[0].message == ("impulse_ratio_pct has no finite value in any of the 100 valid samples (a ratio "
                                "that is 0/0 for them, say): its statistics are null.")
    # with no valid sample at all, the one warning says so (not one per output)
    assert [w.code for w in mc.run_warnings(100, 0, {"refused": 100}, {"x": {"n": 0}}, [])] == ["no_valid_sample"]


def test_the_warnings_are_in_the_result_object_the_workbench_reads():
    result = mc.run(refused_everywhere(), ["restitution"])
    assert isinstance(result.warnings, tuple) and isinstance(result.warnings[0], mc.RunWarning)
    assert result.to_dict()["warnings"][0]["code"] == "no_valid_sample"
    assert set(mc.RUN_WARNINGS) == {"no_valid_sample", "low_valid_share", "no_value"}


def test_the_docs_say_when_stderr_is_not_empty_on_success():
    from tests.helpers import ROOT
    page = (ROOT / "docs" / "cli.md").read_text()
    assert "crashcalc: warning:" in page and "no_valid_sample" in page and "low_valid_share" in page
    assert "1** when the result cannot be written" in page
