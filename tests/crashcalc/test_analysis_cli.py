"""The reconstruct, montecarlo and sweep commands: their JSON (or CSV), and every bad block or option
as exit status 2 with one line naming the field."""

from __future__ import annotations

import copy
import csv
import io
import json
import subprocess
import sys

import pytest

from tests.helpers import EXAMPLES, ROOT, matches_printed

RECON = json.loads((EXAMPLES / "pim_example2_reconstruct.json").read_text())
COLM_MC = json.loads((EXAMPLES / "colm_example1_continued_montecarlo.json").read_text())


def run_cli(*args, stdin=None):
    return subprocess.run([sys.executable, "-m", "crashcalc", *args], cwd=ROOT, capture_output=True, text=True,
                          input=stdin, timeout=300)


def test_cli_reconstruct_prints_the_fit():
    proc = run_cli("reconstruct", "examples/pim_example2_reconstruct.json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert {"unknowns", "evidence", "chi2", "dof", "determined", "case", "result"} <= set(out)
    assert [u["path"] for u in out["unknowns"]] == ["vehicles.0.speed", "vehicles.1.speed", "restitution",
                                                    "impulse_ratio_pct"]
    assert all({"path", "value", "sd"} <= set(u) for u in out["unknowns"])
    assert all({"result", "value", "sd", "fitted", "residual"} <= set(e) for e in out["evidence"])
    assert matches_printed(out["unknowns"][1]["value"], "73.14") and out["dof"] == 2
    assert out["determined"]["determined"] is True
    assert out["case"]["vehicles"][1]["speed"] == out["unknowns"][1]["value"]
    assert out["result"]["method"] == "pim" and out["result"]["warnings"][0]["code"] == "significant_rotation"


def test_cli_montecarlo_prints_the_statistics(tmp_path):
    samples = tmp_path / "s.csv"
    proc = run_cli("montecarlo", "examples/colm_example1_continued_montecarlo.json", "--n", "5000", "--seed", "3",
                   "--output", "restitution", "--output", "impact_speed.0", "--samples", str(samples))
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["n"] == 5000 and out["seed"] == 3 and out["valid_share"] == 1.0
    assert set(out["outputs"]) == {"restitution", "impact_speed.0"}
    assert {"mean", "sd", "p2_5", "p5", "p50", "p95", "p97_5"} <= set(out["outputs"]["restitution"])
    assert out["sensitivity"]["impact_speed.0"][0]["input"] == "vehicles.0.drag_factor"
    assert out["sensitivity_method"] == "spearman"
    assert len(samples.read_text().splitlines()) == 5001


def test_cli_sweep_prints_json_and_csv():
    args = ["sweep", "examples/pim_example2.json", "--vary", "restitution", "--range", "0", "1", "--steps", "5",
            "--output", "delta_v.0", "--output", "energy.loss_pct"]
    proc = run_cli(*args)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["columns"] == ["restitution", "delta_v.0", "energy.loss_pct", "valid"] and len(out["rows"]) == 5
    assert matches_printed(out["rows"][0][1], "18.4")
    proc = run_cli(*args, "--format", "csv")
    rows = list(csv.reader(io.StringIO(proc.stdout)))
    assert rows[0] == ["restitution", "delta_v.0", "energy.loss_pct", "valid"] and len(rows) == 6
    grid = run_cli("sweep", "examples/pim_example2.json", "--vary", "restitution", "--range", "0", "1",
                   "--vary", "crush_angle", "--range", "-10", "10", "--steps", "3", "--output", "delta_v.0")
    assert json.loads(grid.stdout)["shape"] == [3, 3]
    linked = run_cli("sweep", "examples/pim_example1.json", "--link", "--vary", "vehicles.1.impact_distance",
                     "--values", "2.6", "6.9", "--vary", "vehicles.1.impact_angle", "--values", "90", "159.4",
                     "--output", "yaw_rate.1")
    rows = json.loads(linked.stdout)["rows"]
    assert matches_printed(rows[0][2], "111.5") and matches_printed(rows[1][2], "323.3")


def block(case, name, **changes):
    c = copy.deepcopy(case)
    c[name].update(changes)
    return c


def evidence(case, k, **changes):
    c = copy.deepcopy(case)
    c["reconstruct"]["evidence"][k].update(changes)
    return c


def unknown(case, k, **changes):
    c = copy.deepcopy(case)
    c["reconstruct"]["unknowns"][k].update(changes)
    return c


BAD = [
    ("unknown path", ["reconstruct", "-"], unknown(RECON, 0, path="vehicles.0.colour"),
     "reconstruct.unknowns.0.path: 'vehicles.0.colour' is not a numeric case field"),
    ("unknown not given", ["reconstruct", "-"], unknown(RECON, 0, path="vehicles.0.velocity.0"),
     "reconstruct.unknowns.0.path: the case gives no value at 'vehicles.0.velocity.0'"),
    ("sd zero", ["reconstruct", "-"], evidence(RECON, 1, sd=0), "reconstruct.evidence.1.sd: must be greater than 0; got 0"),
    ("sd negative", ["reconstruct", "-"], evidence(RECON, 1, sd=-2),
     "reconstruct.evidence.1.sd: must be greater than 0; got -2"),
    ("low above high", ["reconstruct", "-"], unknown(RECON, 2, low=0.8, high=0.2),
     "reconstruct.unknowns.2.low: must be less than high; got low 0.8 and high 0.2"),
    ("bound outside range", ["reconstruct", "-"], unknown(RECON, 2, high=1.5),
     "reconstruct.unknowns.2.high: must be in [0, 1]; got 1.5"),
    ("unknown result", ["reconstruct", "-"], evidence(RECON, 0, result="bounce.0"),
     "reconstruct.evidence.0.result: 'bounce.0' not a result value"),
    ("result and kind", ["reconstruct", "-"], evidence(RECON, 0, kind="speed"),
     "reconstruct.evidence.0.result: give result or kind, not both"),
    ("kind without vehicle", ["reconstruct", "-"],
     evidence(RECON, 0, result=None, kind="yaw_rate"), "reconstruct.evidence.0"),
    ("more unknowns than evidence", ["reconstruct", "-"],
     block(RECON, "reconstruct", evidence=RECON["reconstruct"]["evidence"][:2]),
     "reconstruct.unknowns: 4 unknowns but only 2 evidence values: the evidence does not fix"),
    ("no evidence", ["reconstruct", "-"], block(RECON, "reconstruct", evidence=[]),
     "reconstruct.evidence: no evidence"),
    ("no block", ["reconstruct", "examples/pim_example2.json"], None, "reconstruct: missing"),
    ("travel without sd", ["reconstruct", "-"],
     block(RECON, "reconstruct", travel=[{"vehicle": 0, "drag_factor": 0.7, "rest": [42, 52]}]),
     "reconstruct.travel.0.drag_factor_sd: the separation speed has no uncertainty"),
    ("n zero", ["montecarlo", "examples/colm_example1_continued_montecarlo.json", "--n", "0"], None,
     'argument --n: must be a whole number from 1 to 10,000,000; got "0"'),
    ("n above the cap", ["montecarlo", "examples/colm_example1_continued_montecarlo.json", "--n", "2e7"], None,
     'argument --n: must be a whole number from 1 to 10,000,000; got "2e7"'),
    ("block n zero", ["montecarlo", "-"], block(COLM_MC, "uncertainty", n=0),
     "uncertainty.n: must be a whole number from 1 to 10,000,000; got 0"),
    ("distribution sd zero", ["montecarlo", "-"],
     block(COLM_MC, "uncertainty", inputs=[{"path": "vehicles.0.drag_factor", "distribution": "normal", "sd": 0}]),
     "uncertainty.inputs.0.sd: must be greater than 0; got 0"),
    ("distribution low above high", ["montecarlo", "-"],
     block(COLM_MC, "uncertainty", inputs=[{"path": "vehicles.0.drag_factor", "distribution": "uniform",
                                            "low": 0.9, "high": 0.6}]),
     "uncertainty.inputs.0.low: must be less than high; got low 0.9 and high 0.6"),
    ("bad output", ["montecarlo", "examples/colm_example1_continued_montecarlo.json", "--output", "bounce"], None,
     "--output bounce: not a result value"),
    ("bad samples file", ["montecarlo", "examples/colm_example1_continued_montecarlo.json", "--n", "10",
                          "--samples", "s.txt"], None, "--samples s.txt: must be a file name ending in .csv or .parquet"),
    ("sweep unknown path", ["sweep", "examples/pim_example2.json", "--vary", "vehicles.0.colour", "--range", "0",
                            "1", "--steps", "3"], None, "--vary vehicles.0.colour: 'vehicles.0.colour' is not"),
    ("sweep out of range", ["sweep", "examples/pim_example2.json", "--vary", "restitution", "--range", "0", "3",
                            "--steps", "3"], None, "--range restitution: the sweep leaves its valid range"),
    ("sweep no steps", ["sweep", "examples/pim_example2.json", "--vary", "restitution", "--range", "0", "1"], None,
     "--steps: required with --range"),
    ("sweep steps zero", ["sweep", "examples/pim_example2.json", "--vary", "restitution", "--range", "0", "1",
                          "--steps", "0"], None, 'argument --steps: must be a whole number from 1 to 1,000,000; got "0"'),
    ("sweep range missing", ["sweep", "examples/pim_example2.json", "--vary", "restitution", "--steps", "3"], None,
     "--range: give one --range LO HI"),
    ("sweep three without link", ["sweep", "examples/pim_example2.json", "--vary", "restitution", "--range", "0",
                                  "1", "--vary", "crush_angle", "--range", "0", "1", "--vary", "g", "--range", "30",
                                  "33", "--steps", "2"], None, "--vary: give one or two"),
    ("sweep bad output", ["sweep", "examples/pim_example2.json", "--vary", "restitution", "--range", "0", "1",
                          "--steps", "2", "--output", "bounce"], None, "--output bounce: not a result value"),
]


@pytest.mark.parametrize("name, args, case, needle", BAD, ids=[b[0] for b in BAD])
def test_cli_bad_block_exits_2_with_one_line(name, args, case, needle):
    proc = run_cli(*args, stdin=None if case is None else json.dumps(case))
    assert proc.returncode == 2, (proc.returncode, proc.stdout[:200], proc.stderr)
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("crashcalc: error: ") and needle in lines[0], lines[0]
    assert "Traceback" not in proc.stderr
