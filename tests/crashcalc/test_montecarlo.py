"""Monte Carlo (crashcalc.montecarlo): analytic means and sds of linear outputs, bit-for-bit seeds,
bounds of truncated distributions, exact percentiles in one pass or two, reconstruction samples,
exports, progress and cancel."""

from __future__ import annotations

import copy
import json
import math
import re

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from crashcalc import case as cs
from crashcalc import montecarlo as mc
from crashcalc.reconstruct import reconstruct
from tests.helpers import EXAMPLES

PIM2 = json.loads((EXAMPLES / "pim_example2.json").read_text())
COLM_MC = json.loads((EXAMPLES / "colm_example1_continued_montecarlo.json").read_text())
RECON = json.loads((EXAMPLES / "pim_example2_reconstruct.json").read_text())


def linear_case(dist: dict, n: int = 200_000, seed: int = 7, sampling: str = "random") -> dict:
    """Example 2 with an absolute mu: the final velocities are linear in the initial ones."""
    case = copy.deepcopy(PIM2)
    case.pop("impulse_ratio_pct")
    case["impulse_ratio"] = -0.8
    case["uncertainty"] = {"n": n, "seed": seed, "sampling": sampling,
                           "inputs": [dict({"path": "vehicles.0.velocity.0"}, **dist)]}
    return case


def slope(case: dict, path: str, output: str) -> tuple[float, float]:
    """a, b of output = a + b x, from two forward solves (exact for a linear output)."""
    vals = []
    for x in (50.0, 70.0):
        c = copy.deepcopy(case)
        c.pop("uncertainty")
        cs.set_path(c, path, x)
        vals.append(cs.get_path(cs.solve(c), output))
    b = (vals[1] - vals[0]) / 20.0
    return vals[0] - 50.0 * b, b


ANALYTIC = [
    ("normal", {"distribution": "normal", "mean": 61.9, "sd": 2.0}, stats.norm(61.9, 2.0)),
    ("uniform", {"distribution": "uniform", "low": 55.0, "high": 70.0}, stats.uniform(55.0, 15.0)),
    ("triangular", {"distribution": "triangular", "low": 55.0, "mode": 61.9, "high": 70.0},
     stats.triang((61.9 - 55.0) / 15.0, 55.0, 15.0)),
    ("truncated_normal", {"distribution": "truncated_normal", "mean": 61.9, "sd": 4.0, "low": 58.0, "high": 70.0},
     stats.truncnorm((58.0 - 61.9) / 4.0, (70.0 - 61.9) / 4.0, 61.9, 4.0)),
]


@pytest.mark.parametrize("name, dist, law", ANALYTIC, ids=[a[0] for a in ANALYTIC])
def test_linear_output_of_an_input_matches_the_analytic_mean_and_sd(name, dist, law):
    case = linear_case(dist)
    a, b = slope(case, "vehicles.0.velocity.0", "velocity.1.0")
    out = mc.run(case, ["velocity.1.0"]).outputs["velocity.1.0"]
    n = out["n"]
    mean, sd = a + b * law.mean(), abs(b) * law.std()
    assert n == 200_000
    assert abs(out["mean"] - mean) < 5 * sd / math.sqrt(n)
    assert abs(out["sd"] - sd) < 5 * sd / math.sqrt(2 * n) * math.sqrt(max(1.0, law.stats(moments="k") / 2 + 1))
    # the median of a linear output is the image of the input's median (b < 0 swaps the tails)
    med = a + b * law.median()
    assert abs(out["p50"] - med) < 0.02 * sd                 # about 5 standard errors of a median at this n
    lo, hi = sorted((a + b * law.ppf(0.025), a + b * law.ppf(0.975)))
    assert abs(out["p2_5"] - lo) < 0.1 * sd and abs(out["p97_5"] - hi) < 0.1 * sd


def test_sobol_sampling_is_closer_to_the_analytic_mean():
    dist = {"distribution": "normal", "mean": 61.9, "sd": 2.0}
    case = linear_case(dist, n=2 ** 14, sampling="sobol")
    a, b = slope(case, "vehicles.0.velocity.0", "velocity.1.0")
    out = mc.run(case, ["velocity.1.0"]).outputs["velocity.1.0"]
    assert abs(out["mean"] - (a + b * 61.9)) < 0.05 * abs(b) * 2.0 / math.sqrt(2 ** 14)
    assert out["sd"] == pytest.approx(abs(b) * 2.0, rel=2e-3)


def test_seeds_reproduce_bit_for_bit_whatever_the_chunk(tmp_path):
    first = mc.run(COLM_MC, n=50_000, samples=tmp_path / "a.parquet").to_dict()
    again = mc.run(COLM_MC, n=50_000, samples=tmp_path / "b.parquet").to_dict()
    first.pop("samples"), again.pop("samples")
    assert first == again
    other = mc.run(COLM_MC, n=50_000, chunk=3000, samples=tmp_path / "c.parquet")
    a, c = pd.read_parquet(tmp_path / "a.parquet"), pd.read_parquet(tmp_path / "c.parquet")
    pd.testing.assert_frame_equal(a, c, check_exact=True)
    for name, st in other.outputs.items():          # order statistics do not depend on the chunks
        for key in mc.PERCENTILE_KEYS + ("min", "max", "n"):
            assert st[key] == first["outputs"][name][key]
        assert st["mean"] == pytest.approx(first["outputs"][name]["mean"], rel=1e-13)
    changed = mc.run(COLM_MC, n=50_000, seed=1).outputs["restitution"]
    assert changed["mean"] != first["outputs"]["restitution"]["mean"]


def test_sobol_seeds_reproduce_too():
    case = copy.deepcopy(COLM_MC)
    case["uncertainty"]["sampling"] = "sobol"
    assert mc.run(case, n=4096).to_dict() == mc.run(case, n=4096).to_dict()


def test_truncated_bounds_hold(tmp_path):
    case = copy.deepcopy(PIM2)
    case["uncertainty"] = {"n": 20_000, "seed": 3, "inputs": [
        {"path": "restitution", "distribution": "truncated_normal", "mean": 0.05, "sd": 0.2, "low": 0.0,
         "high": 0.3},
        {"path": "vehicles.1.impact_angle", "distribution": "truncated_normal", "mean": 159.4, "sd": 10.0,
         "high": 165.0, "low": 150.0},
        {"path": "impulse_ratio_pct", "distribution": "normal", "mean": 80.0, "sd": 5.0}]}
    mc.run(case, ["delta_v.0"], samples=tmp_path / "s.csv")
    df = pd.read_csv(tmp_path / "s.csv")
    assert df["restitution"].between(0.0, 0.3).all() and df["restitution"].min() < 0.001
    assert df["vehicles.1.impact_angle"].between(150.0, 165.0).all()
    law = stats.truncnorm(-0.25, 1.25, 0.05, 0.2)
    assert df["restitution"].mean() == pytest.approx(law.mean(), abs=5 * law.std() / math.sqrt(20_000))


def test_normal_on_a_bounded_field_is_truncated_at_its_range_only_when_negligible():
    case = copy.deepcopy(PIM2)
    case["uncertainty"] = {"n": 5000, "inputs": [{"path": "restitution", "distribution": "normal",
                                                  "mean": 0.5, "sd": 0.05}]}
    out = mc.run(case, ["restitution"]).outputs["restitution"]
    assert 0 < out["min"] and out["max"] < 1
    case["uncertainty"]["inputs"][0]["sd"] = 0.2
    with pytest.raises(ValueError, match=r"^uncertainty.inputs.0.sd: a normal of mean 0.5 and sd 0.2 puts "
                                         r"1.24 % of its samples outside the valid range \(in \[0, 1\]\); "
                                         r"use truncated_normal"):
        mc.run(case)


def test_percentiles_are_exact_in_two_passes():
    one = mc.run(COLM_MC, n=30_000)
    two = mc.run(COLM_MC, n=30_000, memory_budget=0)
    assert one.passes == 1 and two.passes == 2
    assert one.outputs == two.outputs
    # and equal numpy's "linear" percentiles of the same samples
    case = copy.deepcopy(COLM_MC)
    case["uncertainty"]["n"] = 30_000
    x = _samples(case, "restitution")
    assert [one.outputs["restitution"][k] for k in mc.PERCENTILE_KEYS] == \
        pytest.approx(np.percentile(x, mc.PERCENTILES).tolist(), rel=1e-13)   # interpolation rounding only


def _samples(case, output, tmp="/tmp/crashcalc_test_samples.parquet"):
    mc.run(case, [output], samples=tmp)
    return pd.read_parquet(tmp)[output].to_numpy()


def test_colm_example1_continued_over_drag_factors():
    out = mc.run(COLM_MC, n=20_000)
    e = out.outputs["restitution"]
    # f1 = 0.564 makes e = 0 (Fig. 3); over f in [0.5, 0.8] e straddles 0 and mostly stays below
    assert e["p2_5"] < 0 < e["p97_5"] and e["mean"] < 0
    assert out.nonphysical_share >= out.checks["negative_restitution"] > 0.5
    assert out.valid_share == 1.0
    ranked = [r["input"] for r in out.sensitivity["impact_speed.0"]]
    assert ranked[0] == "vehicles.0.drag_factor"            # v1 depends mostly on f1
    for name in ("impact_speed.0", "impact_speed.1"):      # both speeds grow with both drag factors (V = sqrt(2gfd))
        assert all(r["rho"] > 0.3 for r in out.sensitivity[name])
    hist = e["histogram"]
    assert sum(hist["counts"]) == e["n"] and len(hist["edges"]) == mc.HIST_BINS + 1
    assert hist["edges"][0] == e["min"] and hist["edges"][-1] == e["max"]


def test_rank_correlation_of_a_monotone_output_is_one():
    case = linear_case({"distribution": "uniform", "low": 55.0, "high": 70.0}, n=5000)
    out = mc.run(case, ["velocity.1.0", "initial_speed.0"])
    assert out.sensitivity["velocity.1.0"][0]["rho"] == pytest.approx(math.copysign(1.0, slope(
        case, "vehicles.0.velocity.0", "velocity.1.0")[1]), abs=1e-12)
    assert out.sensitivity["initial_speed.0"][0]["rho"] == pytest.approx(1.0, abs=1e-12)


def test_refused_samples_are_counted_and_left_out():
    case = copy.deepcopy(PIM2)
    # C far ahead of vehicle 1 with Gamma swept across: some samples do not close at C
    case["uncertainty"] = {"n": 4000, "seed": 5, "inputs": [
        {"path": "crush_angle", "distribution": "uniform", "low": -150.0, "high": 150.0}]}
    out = mc.run(case, ["delta_v.0"])
    assert 0 < out.valid_share < 1
    assert out.checks["refused"] == pytest.approx(1 - out.valid_share)
    assert out.outputs["delta_v.0"]["n"] == round(out.valid_share * 4000)


def test_compare_case_monte_carlo():
    case = json.loads((EXAMPLES / "compare_example2.json").read_text())
    case["uncertainty"] = {"n": 3000, "inputs": [
        {"path": "vehicles.0.drag_factor", "distribution": "uniform", "low": 0.5, "high": 0.65}]}
    out = mc.run(case)
    assert set(out.outputs) == set(mc.DEFAULT_OUTPUTS["compare"])
    assert out.valid_share == 1.0 and "colm.negative_restitution" in out.checks


# ------------------------------------------------------------ reconstruction --

def test_reconstruction_spread_matches_its_standard_errors():
    # interior solution (e = 0.3, mu = 60 % of mu0): sampling the evidence within its sds spreads the solved
    # speeds as the weighted Jacobian's standard errors say (the problem is nearly linear at these sds)
    truth = copy.deepcopy(RECON)
    truth.pop("reconstruct")
    truth["restitution"], truth["impulse_ratio_pct"] = 0.3, 60.0
    truth["vehicles"][0]["speed"], truth["vehicles"][1]["speed"] = 61.9, 73.14
    rep = cs.solve(truth)
    case = copy.deepcopy(RECON)
    for ev in case["reconstruct"]["evidence"]:
        ev["value"] = cs.get_path(rep, ev["result"])
    nominal = reconstruct(case)
    case["uncertainty"] = {"n": 3000, "seed": 11}
    out = mc.run(case, ["vehicles.0.speed", "vehicles.1.speed", "restitution", "delta_v.0"])
    assert out.kind == "reconstruction" and out.valid_share == 1.0
    assert out.inputs == tuple(f"evidence:{e['result']}" for e in case["reconstruct"]["evidence"])
    for u in nominal.unknowns[:3]:
        st = out.outputs[u.path]
        assert st["mean"] == pytest.approx(u.value, abs=4 * u.sd / math.sqrt(3000) + 1e-3 * u.sd)
        assert st["sd"] == pytest.approx(u.sd, rel=0.08)
    assert out.outputs["delta_v.0"]["n"] == 3000
    assert out.nominal["unknowns"][0]["value"] == nominal.unknowns[0].value


def test_reconstruction_with_uncertain_inputs_and_fixed_evidence():
    case = copy.deepcopy(RECON)
    case["uncertainty"] = {"n": 400, "seed": 2, "sample_evidence": False, "inputs": [
        {"path": "vehicles.1.impact_distance", "distribution": "uniform", "low": 6.4, "high": 7.4}]}
    out = mc.run(case)
    assert out.inputs == ("vehicles.1.impact_distance",)
    assert set(out.outputs) == {"vehicles.0.speed", "vehicles.1.speed", "restitution", "impulse_ratio_pct"}
    assert out.valid_share > 0.95
    st = out.outputs["vehicles.0.speed"]
    assert st["p2_5"] < 61.9 < st["p97_5"] and st["sd"] > 0.01


# ------------------------------------------------------------ files and hooks --

def test_samples_export_as_csv_and_parquet(tmp_path):
    mc.run(COLM_MC, ["restitution"], n=1000, samples=tmp_path / "s.csv")
    mc.run(COLM_MC, ["restitution"], n=1000, samples=tmp_path / "s.parquet")
    a, b = pd.read_csv(tmp_path / "s.csv"), pd.read_parquet(tmp_path / "s.parquet")
    assert list(a.columns)[:5] == ["sample", "vehicles.0.drag_factor", "vehicles.1.drag_factor", "restitution",
                                   "valid"]
    assert "flag:negative_restitution" in a.columns and len(a) == 1000
    np.testing.assert_array_equal(a["restitution"].to_numpy(), b["restitution"].to_numpy())   # full precision
    with pytest.raises(ValueError, match=r"s.xlsx: must be a file name ending in .csv or .parquet"):
        mc.run(COLM_MC, n=10, samples=tmp_path / "s.xlsx")


def test_progress_and_cancel():
    seen = []
    mc.run(COLM_MC, ["restitution"], n=40_000, chunk=10_000, progress=lambda done, total: seen.append((done, total)))
    assert seen == [(10_000, 40_000), (20_000, 40_000), (30_000, 40_000), (40_000, 40_000)]
    with pytest.raises(mc.Cancelled):
        mc.run(COLM_MC, n=40_000, chunk=10_000, cancel=lambda: True)


def test_sample_transforms():
    u = np.array([1e-12, 0.5, 1 - 1e-12])
    assert mc.sample(dict(kind="uniform", low=2.0, high=4.0), u).tolist() == pytest.approx([2.0, 3.0, 4.0])
    x = mc.sample(dict(kind="normal", mean=1.0, sd=2.0, low=-math.inf, high=math.inf), np.array([0.5, 0.975]))
    assert x.tolist() == pytest.approx([1.0, 1.0 + 2.0 * 1.959963984540054])
    x = mc.sample(dict(kind="normal", mean=0.7, sd=0.05, low=0.0, high=2.0, low_open=True), u)
    assert 0.0 < x.min() and x.max() < 2.0
    with pytest.raises(ValueError, match="distribution: must be one of"):
        mc.sample(dict(kind="gamma", low=0, high=1), u)


# ------------------------------------------------------------ bad blocks --

def unc(**block):
    case = copy.deepcopy(COLM_MC)
    case["uncertainty"] = block
    return case


ONE = {"path": "vehicles.0.drag_factor", "distribution": "uniform", "low": 0.5, "high": 0.8}
BAD = [
    ("n zero", unc(n=0, inputs=[ONE]), "uncertainty.n: must be a whole number from 1 to 10,000,000; got 0"),
    ("n above the cap", unc(n=10_000_001, inputs=[ONE]),
     "uncertainty.n: must be a whole number from 1 to 10,000,000; got 10,000,001"),
    ("n fractional", unc(n=10.5, inputs=[ONE]), "uncertainty.n: must be a whole number from 1 to 10,000,000; "
                                                "got 10.5"),
    ("seed negative", unc(seed=-1, inputs=[ONE]), "uncertainty.seed: must be a whole number from 0 to 2^63 - 1; "
                                                  "got -1"),
    ("no inputs", unc(n=10), "uncertainty.inputs: missing; give at least one input distribution"),
    ("unknown path", unc(inputs=[dict(ONE, path="vehicles.0.colour")]),
     "uncertainty.inputs.0.path: 'vehicles.0.colour' is not a numeric case field"),
    ("unused path", unc(inputs=[dict(ONE, path="vehicles.0.yaw_rate", low=0, high=1)]),
     "uncertainty.inputs.0.path: 'vehicles.0.yaw_rate' is not used by the colm method"),
    ("low above high", unc(inputs=[dict(ONE, low=0.8, high=0.5)]),
     "uncertainty.inputs.0.low: must be less than high; got low 0.8 and high 0.5"),
    ("low outside range", unc(inputs=[dict(ONE, low=0.0)]), "uncertainty.inputs.0.low: must be in (0, 2]; got 0"),
    ("sd zero", unc(inputs=[{"path": "vehicles.0.drag_factor", "distribution": "normal", "sd": 0}]),
     "uncertainty.inputs.0.sd: must be greater than 0; got 0"),
    ("sd missing", unc(inputs=[{"path": "vehicles.0.drag_factor", "distribution": "normal"}]),
     "uncertainty.inputs.0.sd: missing; normal needs its standard deviation"),
    ("high missing", unc(inputs=[{"path": "vehicles.0.drag_factor", "distribution": "uniform", "low": 0.5}]),
     "uncertainty.inputs.0.high: missing; uniform needs low and high"),
    ("parameter not of it", unc(inputs=[dict(ONE, mode=0.6)]),
     "uncertainty.inputs.0.mode: not a parameter of uniform (give low, high)"),
    ("mode outside", unc(inputs=[dict(ONE, distribution="triangular", mode=0.9)]),
     "uncertainty.inputs.0.mode: must be in [low, high] = [0.5, 0.8]; got 0.9"),
    ("unknown distribution", unc(inputs=[dict(ONE, distribution="gamma")]),
     "uncertainty.inputs.0.distribution: must be one of normal, uniform, triangular, truncated_normal"),
    ("duplicate", unc(inputs=[ONE, ONE]), "uncertainty.inputs.1.path: 'vehicles.0.drag_factor' already has a "
                                          "distribution (input 0)"),
    ("unknown field", unc(inputs=[ONE], samples=3), "uncertainty.samples: unknown field"),
    ("truncated normal without bound", unc(inputs=[{"path": "vehicles.0.approach_angle",
                                                    "distribution": "truncated_normal", "sd": 2, "low": -5}]),
     "uncertainty.inputs.0.high: missing; truncated_normal needs low and high"),
]


@pytest.mark.parametrize("name, case, message", BAD, ids=[b[0] for b in BAD])
def test_bad_uncertainty_block_is_one_clear_error(name, case, message):
    checked = cs.check(case)
    assert checked.errors, name
    assert str(checked.errors[0]).startswith(message), str(checked.errors[0])
    with pytest.raises(ValueError, match="^" + re.escape(message)):
        mc.run(case)


def test_a_sampled_unknown_is_refused():
    case = copy.deepcopy(RECON)
    case["uncertainty"] = {"inputs": [{"path": "restitution", "distribution": "uniform", "low": 0, "high": 0.5}]}
    with pytest.raises(ValueError, match=r"^uncertainty.inputs.0.path: 'restitution' is an unknown of the "
                                         r"reconstruction"):
        mc.run(case)


def test_run_options_are_checked():
    with pytest.raises(ValueError, match=r"^n: must be a whole number from 1 to 10,000,000; got 0"):
        mc.run(COLM_MC, n=0)
    with pytest.raises(ValueError, match=r"^seed: must be a whole number"):
        mc.run(COLM_MC, seed=-3)
    with pytest.raises(ValueError, match=r"^bounce: not a result value"):
        mc.run(COLM_MC, ["bounce"], n=10)
    with pytest.raises(ValueError, match=r"^uncertainty: missing"):
        mc.run(PIM2)


def test_ranks_average_ties_as_scipy():
    rng = np.random.default_rng(0)
    for x in (rng.random(500), np.round(rng.random(500) * 10), np.ones(4), np.array([2.0])):
        np.testing.assert_array_equal(mc.ranks(x), stats.rankdata(x))
