"""Hostile case files through the command line, in process (issue 7: the fuzzing suite).

Each run must end with status 0, an empty stderr and a JSON result whose every number is finite
and whose every null an ``undefined_value`` warning names, or with status 2, nothing on stdout and
exactly one line on stderr: the one the package's own refusal words (:mod:`tests.fuzz.oracle`),
which names a field of the case, a declared field, the seek option or the file. Issue 15 adds every
number option given any text (its value, or one line naming it and its range), hostile uncertainty
blocks (one line naming the field, or a run whose every null statistic a warning explains, on stderr
too), and hostile case files through sweep, reconstruct and report: never status 1 for bad input,
never a traceback, never a silent null. Sized by the hypothesis profile (``--hypothesis-profile
nightly`` for the long run).
"""

from __future__ import annotations

import copy
import itertools
import json
import math
import re
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from crashcalc import case as cs
from crashcalc import cli
from crashcalc import montecarlo as mc
from crashcalc.case import MAX_CASE_BYTES
from crashcalc.case.blocks import MAX_SAMPLES, MAX_SEED, MAX_STARTS
from crashcalc.case.paths import _result_types
from crashcalc.checks import CHECKS, CollisionError
from crashcalc.results import LEFT_EMPTY, schema
from crashcalc.sweep import MAX_POINTS
from crashcalc.validation import InputError
from tests.fuzz import oracle

#: A hostile case file may be 1 MiB: hypothesis's note that its repr is large is expected here.
pytestmark = pytest.mark.filterwarnings("ignore:Generating overly large repr")
from tests.fuzz.strategies import (MUTATIONS, SEEDS, case_files, case_text, dumps, floats, hostile_case,  # noqa: E402
                                   option_texts, uncertainty_blocks)
from tests.helpers import EXAMPLES, examples, run_cli  # noqa: E402


def assert_cli_agrees(run, outcome) -> None:
    kind, what = outcome
    if kind == "ok":
        assert run.status == 0 and run.err == "", run
        out = oracle.strict_json(run.out)
        assert out == json.loads(json.dumps(what))
        oracle.assert_clean_report(out)
    else:
        assert run.status == 2 and run.out == "", run
        assert run.lines == [oracle.cli_line(what)[:len("crashcalc: error: ") + 2000]], run


@examples(1.0)
@given(data=case_files())
def test_solve_any_case_file_on_stdin(data):
    read = data[:MAX_CASE_BYTES + 1]                 # what the command line reads of stdin
    assert_cli_agrees(run_cli("solve", "-", stdin=data), oracle.solve_outcome(read))


@examples(0.3)
@given(data=case_files())
def test_solve_any_case_file_by_path(data, tmp_path_factory):
    path = tmp_path_factory.mktemp("case") / "case.json"
    path.write_bytes(data)
    run = run_cli("solve", path)
    kind, what = oracle.solve_outcome(data)
    if kind == "refused" and str(what).startswith("case is "):     # the file's own wording of the limit
        assert run.status == 2 and run.lines == [f"crashcalc: error: case file {path} is over 1,048,576 bytes; "
                                                 "the limit is 1 MiB (1,048,576 bytes)"], run
        return
    assert_cli_agrees(run, (kind, what))


# ------------------------------------------------------------------ seek --

def numeric_paths(obj, prefix=""):
    """Every path of a number in a parsed case."""
    if isinstance(obj, dict):
        items = obj.items()
    elif isinstance(obj, list):
        items = enumerate(obj)
    else:
        return [prefix[:-1]] if isinstance(obj, (int, float)) and not isinstance(obj, bool) else []
    return [p for k, v in items for p in numeric_paths(v, f"{prefix}{k}.")]


def result_paths(method: str) -> list[str]:
    """Every declared numeric result path of a worksheet, with its indices (compare: both prefixes);
    the fields it leaves empty too, which seek must refuse up front."""
    if method == "compare":
        return [f"{m}.{p}" for m in ("colm", "pim") for p in result_paths(m)]
    rtype = _result_types()[method]
    return [".".join([name, *map(str, idx)]) for name, q in schema(rtype).items() if q.kind != "bool"
            for idx in itertools.product(*[range(n) for n in q.lead])] + [f"{n}.0" for n in LEFT_EMPTY[rtype]][:2]


#: (example, vary path, target path): every numeric path of every example by every result path.
SWEEP = [(name, vary, target) for name, case in sorted(SEEDS.items())
         for vary in numeric_paths(case) for target in result_paths(case["method"])]


def run_seek(name: str, vary: str, target: str, value: float):
    data = json.dumps(SEEDS[name]).encode()
    run = run_cli("seek", "-", "--vary", vary, "--target", f"{target}={value!r}", stdin=data)
    assert_cli_agrees(run, oracle.seek_outcome(data, vary, target, value))
    return run


def target_near(name: str, target: str) -> float:
    """A target value the result reaches near the example: 1 % off its own value."""
    from crashcalc import case as cs
    try:
        here = cs.get_path(cs.solve(SEEDS[name]), target)
    except KeyError:
        return 1.0
    if here is None:                     # no value by design there (a fixed object's mass): any target
        return 1.0
    return float(here) * 1.01 + 0.01


@pytest.mark.parametrize("name", sorted(SEEDS))
def test_seek_every_numeric_path_of_every_example(name):
    """Issue 7.3: 112 of 1,428 seek sweeps ended in raw numpy messages; on compare cases, seeking over
    rest or approach_angle fed masked COLM NaNs into PIM's validation. Every vary path, twice."""
    method = SEEDS[name]["method"]
    # e is an input of a fixed-object or collinear COLM case (assumed), so its impact speed is sought there too
    targets = {"colm": ("restitution", "impact_speed.0"), "pim": ("energy.loss",),
               "compare": ("pim.energy.loss",)}[method]
    statuses = [run_seek(name, vary, target, value).status for target in targets
                for vary in numeric_paths(SEEDS[name]) for value in (target_near(name, target), 1.0)]
    assert 0 in statuses


@pytest.mark.parametrize("name", sorted(SEEDS))
def test_seek_every_result_path_of_every_example(name):
    given = numeric_paths(SEEDS[name])
    candidates = {"colm": ("vehicles.0.drag_factor", "vehicles.0.separation_speed", "vehicles.0.weight",
                           "vehicles.0.mass"),
                  "pim": ("restitution",), "compare": ("vehicles.1.rest.0",)}[SEEDS[name]["method"]]
    vary = next(p for p in candidates if p in given)
    statuses = [run_seek(name, vary, target, target_near(name, target)).status
                for target in result_paths(SEEDS[name]["method"])]
    assert 0 in statuses


@examples(1.0)
@given(case=st.sampled_from(SWEEP), near=st.booleans())
def test_seek_any_numeric_path_by_any_result_path(case, near):
    name, vary, target = case
    run_seek(name, vary, target, target_near(name, target) if near else 1.0)


PATHS = st.one_of(st.sampled_from(sorted({p for c in SEEDS.values() for p in numeric_paths(c)})),
                  st.sampled_from(["warnings", "warnings.0.code", "flags.low_closing_speed", "valid", "energy",
                                   "vehicles", "vehicles.0", "vehicles.2.mass", "drag_factor", "rest.0", "name",
                                   "colm", "pim.", "colm.energy.normal", "impact_speed_mph.1", "", ".", "..",
                                   "vehicles.0.rest.9", "vehicles.00.mass", "vehicles.0.mass.0", "x" * 201]),
                  st.text(max_size=20))
TARGETS = st.one_of(PATHS, st.sampled_from(sorted({p for m in ("colm", "pim", "compare", "point_mass")
                                                   for p in result_paths(m)})))


@examples(0.5)
@given(data=st.data(), vary=PATHS, target=TARGETS, value=floats)
def test_seek_any_case_file_any_paths(data, vary, target, value):
    case, _ = data.draw(hostile_case(max_mutations=2))
    text = data.draw(case_text(case))
    option = f"{target}={value!r}"
    # the options' own checks (length, NAME=VALUE) are tests/crashcalc/test_cli.py's
    assume(len(vary) <= 200 and len(option) <= 200 and "=" not in target and target == target.strip() != "")
    run = run_cli("seek", "-", f"--vary={vary}", f"--target={option}", stdin=text)   # a path may start with -
    assert_cli_agrees(run, oracle.seek_outcome(text[:MAX_CASE_BYTES + 1], vary, target, value))


# ------------------------------------------------------------------ issue 15: number options, blocks, analysis --

#: option -> (the command before it, low, high, the largest value cheap enough to run, integer literal only)
WHOLE_OPTIONS = {
    "--n": (["montecarlo", EXAMPLES / "colm_example1_continued_montecarlo.json", "--output", "restitution"], 1,
            MAX_SAMPLES, 200, False),
    "--seed": (["montecarlo", EXAMPLES / "colm_example1_continued_montecarlo.json", "--n", "20", "--output",
                "restitution"], 0, MAX_SEED, MAX_SEED, False),
    "--starts": (["reconstruct", EXAMPLES / "pim_example2_reconstruct.json"], 0, MAX_STARTS, 2, False),
    "--steps": (["sweep", EXAMPLES / "pim_example2.json", "--vary", "restitution", "--range", "0", "1"], 1,
                MAX_POINTS, 50, False),
    "--indent": (["solve", EXAMPLES / "pim_example2.json"], 0, 16, 16, True),
}
_NUMBER = re.compile(r"[+-]?(?:\d(?:_?\d)*)?(?:\.(?:\d(?:_?\d)*)?)?(?:[eE][+-]?\d(?:_?\d)*)?")


def expected_whole(text: str, low: int, high: int, literal_only: bool):
    """What a whole-number option must make of ``text`` (an oracle apart from crashcalc.cli): an ASCII
    number literal of at most 40 characters whose exact value is a whole number in [low, high] -> that
    number; anything else -> None (refused)."""
    t = text.strip()
    if not t or len(t) > 40 or not t.isascii() or not _NUMBER.fullmatch(t) or not re.search(r"\d", t):
        return None
    if literal_only and not re.fullmatch(r"[+-]?\d(?:_?\d)*", t):
        return None
    mantissa, _, exponent = t.replace("_", "").lower().partition("e")
    if exponent and abs(int(exponent)) > 400:
        return None if int(exponent) > 0 or Fraction(mantissa) != 0 else (0 if low <= 0 <= high else None)
    value = Fraction(mantissa) * Fraction(10) ** int(exponent or 0)
    return int(value) if value.denominator == 1 and low <= value <= high else None


@examples(0.5)
@given(option=st.sampled_from(sorted(WHOLE_OPTIONS)), text=option_texts)
def test_a_whole_number_option_of_any_text_is_its_value_or_one_line(option, text):
    argv, low, high, cheap, literal = WHOLE_OPTIONS[option]
    want = expected_whole(text, low, high, literal)
    if want is None:
        run = run_cli(*argv, f"{option}={text}")        # "=": a text starting with "-" is the option's value
        assert run.status == 2 and run.out == "" and len(run.lines) == 1, run
        assert run.lines[0].startswith(f"crashcalc: error: argument {option}: must be "), run.lines[0]
        assert len(run.lines[0]) < 300
        return
    args = cli.build_parser().parse_args([str(a) for a in argv] + [f"{option}={text}"])
    got = getattr(args, option[2:])
    assert (got[-1] if isinstance(got, list) else got) == want
    if want <= cheap:
        run = run_cli(*argv, f"{option}={text}")
        assert run.status == 0 and run.err == "", run
        oracle.strict_json(run.out)


#: (the command, the option): every option that takes a number that is not a count.
NUMBER_OPTIONS = [
    (["sweep", EXAMPLES / "pim_example2.json", "--vary", "restitution", "--steps", "3", "--range", "0"], "--range"),
    (["sweep", EXAMPLES / "pim_example2_reconstruct.json", "--vary", "vehicles.0.speed", "--steps", "3", "--range",
      "1"], "--range"),
    (["sweep", EXAMPLES / "pim_example2_reconstruct.json", "--vary", "vehicles.0.speed", "--values", "40"],
     "--values"),
    (["seek", EXAMPLES / "colm_example1.json", "--vary", "vehicles.0.drag_factor", "--target", "restitution=0",
      "--range", "0.3"], "--range"),
]


def assert_sweep_nulls_are_invalid_rows(out: dict) -> None:
    valid = out["columns"].index("valid")
    for row in out["rows"]:
        assert row[valid] in (True, False)
        if None in row:
            assert row[valid] is False, row                 # a null is a point the worksheet refused


@examples(0.5)
@given(which=st.integers(0, len(NUMBER_OPTIONS) - 1), text=option_texts)
def test_a_number_option_of_any_text_runs_or_is_one_line(which, text):
    """Absurd values (1e300 ft/s, inf, a range beyond the field's) never give a traceback, exit 1 or a
    silent null: a sweep's null is a row the worksheet refused, marked valid false."""
    argv, option = NUMBER_OPTIONS[which]
    run = run_cli(*argv, text)
    t = text.strip()
    finite = t.isascii() and 0 < len(t) <= 40 and _finite_float(t)
    assert run.status in (0, 2), run
    if run.status == 2:
        assert run.out == "" and len(run.lines) == 1 and run.lines[0].startswith("crashcalc: error: "), run
        assert "internal error" not in run.lines[0] and "Traceback" not in run.err
        if not finite and not t.startswith("-"):      # "-x", "--": argparse reads an option, and says so
            assert run.lines[0].startswith(f"crashcalc: error: argument {option}: "), run.lines[0]
        return
    assert finite and run.err == "", run
    out = oracle.strict_json(run.out)
    if argv[0] == "sweep":
        assert_sweep_nulls_are_invalid_rows(out)


def _finite_float(text: str) -> bool:
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


# ------------------------------------------------------------------ hostile uncertainty blocks --

def montecarlo_outcome(data: bytes, outputs: list[str]):
    """("ok", the run) or ("refused", the exception) of ``montecarlo - --n 20 --output ...``."""
    try:
        raw = cs.parse(data)
    except ValueError as exc:
        assert str(exc).startswith("case"), exc
        return "refused", exc
    try:
        with np.errstate(all="ignore"):
            return "ok", mc.run(raw, outputs, n=20)
    except InputError as exc:
        assert exc.source in ("case", "output") and (exc.source == "output" or oracle.names_a_field(raw, exc.field)), \
            (exc.field, str(exc))
        return "refused", exc
    except CollisionError as exc:                 # a reconstruction's nominal solution refused
        assert CHECKS[exc.code].kind == "error", exc.code
        return "refused", exc


#: example -> (outputs asked for, (path, lowest, highest) of inputs to give distributions that may refuse
#: samples: COLM's approach directions near parallel, PIM's headings that stop the closing at C)
MC_SEEDS = {
    "colm_example1_continued_montecarlo": (["restitution", "impact_speed.0"], [
        ("vehicles.0.drag_factor", 0.05, 1.5), ("vehicles.0.approach_angle", 80.0, 100.0),
        ("vehicles.1.approach_angle", -10.0, 10.0), ("vehicles.1.rest.0", -50.0, 50.0)]),
    "pim_example2": (["delta_v.0", "impulse_ratio_pct"], [
        ("restitution", 0.0, 1.0), ("vehicles.0.heading", -180.0, 180.0), ("vehicles.1.impact_angle", 0.0, 360.0),
        ("impulse_ratio_pct", 0.0, 150.0)]),
    "pim_example2_reconstruct": (["vehicles.0.speed"], [("vehicles.0.heading", -20.0, 20.0)]),
    "compare_example2": (["pim.delta_v.0"], [("restitution", 0.0, 1.0), ("vehicles.0.approach_angle", 80.0, 100.0)]),
}


@examples(0.5)
@given(data=st.data(), seed=st.sampled_from(sorted(MC_SEEDS)))
def test_montecarlo_of_any_uncertainty_block(data, seed):
    """Issue 15: a hostile block (a 400-digit seed, N of 1e400, distributions that refuse every sample)
    is one line naming the field, or a run whose every null statistic a warning explains."""
    outputs, plausible = MC_SEEDS[seed]
    block = data.draw(uncertainty_blocks(plausible))
    case = copy.deepcopy(oracle_seed(seed))
    case["uncertainty"] = block
    text = dumps(case).encode("utf-8", "surrogatepass")
    run = run_cli("montecarlo", "-", "--n", "20", *[a for o in outputs for a in ("--output", o)], stdin=text)
    kind, what = montecarlo_outcome(text, outputs)
    if kind == "refused":
        assert run.status == 2 and run.out == "" and run.lines == [oracle.cli_line(what)[:2018]], run
        return
    assert run.status == 0, run
    out = oracle.strict_json(run.out)
    assert out == json.loads(json.dumps(cs.plain(what.to_dict())))
    assert run.lines == ["crashcalc: warning: " + " ".join(w.message.split()) for w in what.warnings]
    codes = {w["code"] for w in out["warnings"]}
    for path, stats in out["outputs"].items():
        if stats["n"] == 0:                               # every statistic null: a warning says why
            assert "no_valid_sample" in codes or any(w.get("output") == path for w in out["warnings"]), path
    if out["valid_share"] < mc.LOW_VALID_SHARE:
        assert codes & {"no_valid_sample", "low_valid_share"}


def oracle_seed(name: str) -> dict:
    return SEEDS[name]


# ------------------------------------------------------------------ hostile case files through every command --

@st.composite
def mutated(draw, seed: str, max_mutations: int = 3) -> bytes:
    """The bytes of the example ``seed`` with hostile edits (those of tests.fuzz.strategies)."""
    case = copy.deepcopy(oracle_seed(seed))
    for _ in range(draw(st.integers(0, max_mutations))):
        draw(st.sampled_from(MUTATIONS))(draw, case)
    return draw(case_text(case))


def assert_one_line_or_clean(run, what: str) -> dict | None:
    """Status 2 with one line, never 1 (an internal error) for a bad case; or 0 with strict JSON."""
    assert run.status in (0, 2), (what, run)
    if run.status == 2:
        assert run.out == "" and len(run.lines) == 1 and run.lines[0].startswith("crashcalc: error: "), run
        return None
    return oracle.strict_json(run.out) if run.out else None


@examples(0.5)
@given(data=st.data())
def test_sweep_of_any_case_file(data):
    text = data.draw(case_files())
    run = run_cli("sweep", "-", "--vary", "restitution", "--values", "0.1", "0.9", stdin=text)
    out = assert_one_line_or_clean(run, "sweep")
    if out is not None:
        assert run.err == ""
        assert_sweep_nulls_are_invalid_rows(out)


@examples(0.3)
@given(data=st.data())
def test_reconstruct_of_any_reconstruction_case_file(data):
    text = data.draw(mutated("pim_example2_reconstruct", 2))
    run = run_cli("reconstruct", "-", "--starts", "1", stdin=text)
    out = assert_one_line_or_clean(run, "reconstruct")
    if out is not None:
        assert run.err == "" and all(u["value"] is not None for u in out["unknowns"])


@examples(0.05)
@given(data=st.data())
def test_report_of_any_case_file(data, tmp_path_factory):
    text = data.draw(case_files())
    pdf = tmp_path_factory.mktemp("report") / "case.pdf"
    run = run_cli("report", "-", "-o", pdf, stdin=text)
    assert run.status in (0, 2), run
    if run.status == 2:
        assert run.out == "" and len(run.lines) == 1 and run.lines[0].startswith("crashcalc: error: "), run
        assert not pdf.exists()
    else:
        assert run.err == "" and run.out == "" and pdf.read_bytes().startswith(b"%PDF")
