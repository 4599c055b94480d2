"""Least-squares reconstruction (crashcalc.reconstruct): the article's Example 2 run backwards, round
trips over random PIM cases, the under-determined cases, the evidence kinds and the goal seek as its
one-unknown case."""

from __future__ import annotations

import copy
import json
import math
import re

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from crashcalc import case as cs
from crashcalc import seek
from crashcalc.case.blocks import travel_values
from crashcalc.reconstruct import Determined, determinedness, reconstruct
from tests.helpers import EXAMPLES, examples, matches_printed

RECON = json.loads((EXAMPLES / "pim_example2_reconstruct.json").read_text())
RECON_EDR = json.loads((EXAMPLES / "pim_example2_reconstruct_edr.json").read_text())


def fitted(out, path):
    return next(u for u in out.unknowns if u.path == path)


# ------------------------------------------------------------ the article --

@pytest.mark.parametrize("case", [RECON, RECON_EDR], ids=["velocities+yaw", "velocities+edr"])
def test_brach2007_fig10_reconstructed_initial_speeds(case):
    # Fig. 10's initial velocities v1 = (61.9, 0), v2 = (0, 73.14) ft/s, e = 0 and mu = mu0 come back from
    # its printed final velocities and yaw rates (or EDR delta-V), at the printed precision of the speeds
    out = reconstruct(case)
    assert matches_printed(fitted(out, "vehicles.0.speed").value, "61.9")
    assert matches_printed(fitted(out, "vehicles.1.speed").value, "73.14")
    assert abs(fitted(out, "restitution").value) < 0.005
    assert fitted(out, "impulse_ratio_pct").value == pytest.approx(100.0, abs=1e-6)
    assert fitted(out, "impulse_ratio_pct").at_bound
    assert out.dof == 2 and out.determined.determined and out.determined.rank == 4
    assert out.chi2 < 0.01 and all(abs(e.residual) < 0.1 for e in out.evidence)     # printed values fit
    # the full worksheet result at the solution, with its warnings: the same sheet as Fig. 10 (with the yaw
    # rates e is fixed to 5e-5 and mu0, q print as Fig. 10's; EDR delta-V fixes e only to +-0.02)
    rep = out.report
    if case is RECON:
        assert matches_printed(rep["critical_impulse_ratio"], "-1.041") and matches_printed(rep["q"], "0.411")
    assert matches_printed(rep["delta_v"][0], "18.4")
    assert [w["code"] for w in rep["warnings"]] == ["significant_rotation"]
    assert out.case["vehicles"][0]["speed"] == fitted(out, "vehicles.0.speed").value


def test_brach2007_fig10_reconstruction_standard_errors_follow_the_evidence():
    # halving every sd halves the standard errors (they come from the weighted Jacobian, not from chi2)
    tight = copy.deepcopy(RECON)
    for ev in tight["reconstruct"]["evidence"]:
        ev["sd"] /= 2
    a, b = reconstruct(RECON), reconstruct(tight)
    for ua, ub in zip(a.unknowns[:2], b.unknowns[:2]):
        assert ub.sd == pytest.approx(ua.sd / 2, rel=1e-3)
        assert 0.1 < ua.sd < 2.0


def test_edr_evidence_is_eq33():
    out = reconstruct(RECON_EDR)
    rep = out.report
    for i in (0, 1):
        assert rep["edr_delta_v"][i] == pytest.approx(rep["delta_v"][i] * math.cos(math.radians(rep["pdof"][i])),
                                                      rel=1e-12)
    fit = {e.result: e.fitted for e in out.evidence}
    assert fit["edr_delta_v.1"] == pytest.approx(rep["edr_delta_v"][1], rel=1e-9)


def test_reconstruction_is_the_same_in_si():
    us, si = reconstruct(RECON), reconstruct(cs.convert_case(RECON, "SI"))
    for a, b in zip(us.unknowns, si.unknowns):
        scale = 0.3048 if a.path.endswith("speed") else 1.0
        assert b.value == pytest.approx(a.value * scale, rel=1e-7, abs=1e-9)
    assert si.chi2 == pytest.approx(us.chi2, rel=1e-5, abs=1e-12)


# ------------------------------------------------------------ round trips --

def pim_case(draw):
    """A random SI PIM case (speed and direction form), non-zero Gamma and yaw rates, e in (0, 1), mu below mu0."""
    fin = lambda lo, hi: draw(st.floats(lo, hi, allow_nan=False))  # noqa: E731
    sign = lambda: 1 if draw(st.booleans()) else -1  # noqa: E731
    veh = []
    for _ in range(2):
        m = fin(800, 2500)
        veh.append({"mass": m, "radius_of_gyration": fin(1.0, 1.8), "heading": fin(-180, 180),
                    "impact_distance": fin(0.5, 3.0), "impact_angle": fin(-180, 180), "speed": fin(5, 35),
                    "direction": 0.0, "yaw_rate": sign() * fin(5, 90)})
    gamma = fin(-180, 180)
    veh[0]["direction"] = gamma + fin(-60, 60)               # vehicle 1 moving roughly along n
    veh[1]["direction"] = gamma + 180 + fin(-60, 60)          # vehicle 2 roughly against it: they close
    return {"method": "pim", "units": "SI", "crush_angle": gamma, "restitution": fin(0.05, 0.95),
            "impulse_ratio_pct": fin(5, 95), "vehicles": veh}


@st.composite
def round_trips(draw):
    case = pim_case(draw)
    full = draw(st.booleans())                  # all four velocity components free, or the two speeds
    perturb = [draw(st.floats(0.85, 1.15)) for _ in range(4)]
    return case, full, perturb


def forward(case):
    prep = cs.prepare(case)
    res = cs.run(prep, invalid="mask")
    return res


@examples(0.3)
@given(round_trips())
def test_round_trip_recovers_the_inputs(data):
    case, full, perturb = data
    try:
        res = forward(case)
    except ValueError:
        assume(False)
    assume(bool(res.valid))
    assume(float(res.closing_velocity[0]) < -1.0)            # clearly closing
    # "the right unknowns": cases the evidence determines. The speeds (directions known) need approach
    # directions that are not parallel (momentum, as for COLM) and mu0 != 0 (else mu has no effect); the four
    # velocity components need the CG->C lines not parallel (angular momentum about C fixes r_i x v_i).
    sin = lambda a: abs(math.sin(math.radians(a)))  # noqa: E731
    v = case["vehicles"]
    assume(sin(v[1]["direction"] - v[0]["direction"]) > 0.2 and abs(float(res.critical_impulse_ratio)) > 0.05)
    if full:
        assume(sin(v[1]["heading"] + v[1]["impact_angle"] - v[0]["heading"] - v[0]["impact_angle"]) > 0.2)
    truth = copy.deepcopy(case)
    if full:
        for i, v in enumerate(truth["vehicles"]):
            v["velocity"] = [float(x) for x in res.initial_velocity[i]]
            del v["speed"], v["direction"]
    evidence = [{"result": f"velocity.{i}.{j}", "value": float(res.velocity[i, j]), "sd": 0.05}
                for i in (0, 1) for j in (0, 1)]
    evidence += [{"result": f"yaw_rate.{i}", "value": float(res.yaw_rate[i]), "sd": 1.0} for i in (0, 1)]
    paths = ([f"vehicles.{i}.velocity.{j}" for i in (0, 1) for j in (0, 1)] if full
             else ["vehicles.0.speed", "vehicles.1.speed"])
    unknowns = [{"path": p} for p in paths] + [{"path": "restitution", "low": 0, "high": 1},
                                               {"path": "impulse_ratio_pct", "low": 0, "high": 100}]
    start = copy.deepcopy(truth)
    values = {p: cs.get_path(truth, p) for p in paths + ["restitution", "impulse_ratio_pct"]}
    for k, p in enumerate(paths):
        cs.set_path(start, p, values[p] * perturb[k])
    start["restitution"], start["impulse_ratio_pct"] = 0.5, 50.0
    start["reconstruct"] = {"unknowns": unknowns, "evidence": evidence}
    try:
        cs.solve(start)                                    # the start must itself be a collision
    except ValueError:
        assume(False)
    out = reconstruct(start)
    assert out.determined.determined
    for u in out.unknowns:
        assert u.value == pytest.approx(values[u.path], rel=1e-6, abs=1e-9), u.path
    assert out.chi2 < 1e-10


def test_travel_to_rest_evidence_round_trip():
    # a PIM case's separation velocities written as travels to rest (skid to stop backwards) give its speeds back
    truth = {"method": "pim", "units": "US", "crush_angle": 0.0, "restitution": 0.1, "impulse_ratio_pct": 80.0,
             "vehicles": [dict(RECON["vehicles"][0], speed=61.9, direction=0.0),
                          dict(RECON["vehicles"][1], speed=73.14, direction=90.0)]}
    res = forward(truth)
    g = cs.prepare(truth).kwargs["g"]
    travel = []
    for i, f in ((0, 0.55), (1, 0.7)):
        vx, vy = (float(x) for x in res.velocity[i])
        d = (vx * vx + vy * vy) / (2 * g * f)
        travel.append({"vehicle": i, "drag_factor": f, "drag_factor_sd": 0.05, "distance": d, "distance_sd": 1.0,
                       "direction": math.degrees(math.atan2(vy, vx)), "direction_sd": 2.0})
    case = copy.deepcopy(truth)
    case["vehicles"][0]["speed"], case["vehicles"][1]["speed"] = 50.0, 85.0
    case["reconstruct"] = {"unknowns": [{"path": "vehicles.0.speed"}, {"path": "vehicles.1.speed"}],
                           "travel": travel}
    out = reconstruct(case)
    assert [e.source for e in out.evidence] == ["reconstruct.travel.0"] * 2 + ["reconstruct.travel.1"] * 2
    assert [e.result for e in out.evidence] == ["speed.0", "direction.0", "speed.1", "direction.1"]
    assert fitted(out, "vehicles.0.speed").value == pytest.approx(61.9, rel=1e-7)
    assert fitted(out, "vehicles.1.speed").value == pytest.approx(73.14, rel=1e-7)
    assert out.dof == 2 and out.chi2 < 1e-12


def test_brach2007_example1_travel_evidence_speeds():
    # the COLM sheet's skid to stop as evidence: Example 1 (f = 0.70) separation speeds and directions
    case = cs.prepare(json.loads((EXAMPLES / "pim_example1.json").read_text())).case
    from crashcalc.case.blocks import Travel
    for rest, speed, angle in (((42.0, 52.0), "54.9", "51.1"), ((32.0, 36.0), "46.6", "48.4")):
        tr = Travel(vehicle=0, drag_factor=0.7, drag_factor_sd=0.07, rest=rest, position_sd=2.0)
        _, v, sd_v, direction, sd_dir = travel_values(case, tr, "t")
        assert matches_printed(v, speed) and matches_printed(direction, angle)
        d = math.hypot(*rest)
        assert sd_v == pytest.approx(0.5 * v * math.hypot(0.1, 2.0 / d), rel=1e-12)       # first order
        assert sd_dir == pytest.approx(math.degrees(2.0 / d), rel=1e-12)


def test_named_evidence_kinds_read_the_same_values_as_result_paths():
    case = copy.deepcopy(RECON)
    case["reconstruct"]["evidence"] = [
        {"kind": "speed", "vehicle": 0, "value": 50.9, "sd": 0.5},
        {"kind": "direction", "vehicle": 0, "value": 15.1, "sd": 1.0},
        {"kind": "yaw_rate", "vehicle": 1, "value": 323.3, "sd": 5.0},
        {"kind": "delta_v", "vehicle": 1, "value": 18.4, "sd": 0.5},
        {"kind": "edr_delta_v", "vehicle": 0, "value": 12.76, "sd": 0.5},
        {"kind": "energy_loss", "value": 68257.0, "sd": 2000.0}]
    out = reconstruct(case)
    rep = out.report
    fit = [e.fitted for e in out.evidence]
    v0 = rep["velocity"][0]
    assert fit[0] == pytest.approx(rep["speed"][0], rel=1e-9)
    assert fit[1] == pytest.approx(math.degrees(math.atan2(v0[1], v0[0])), rel=1e-9)
    assert fit[2] == pytest.approx(rep["yaw_rate"][1], rel=1e-9)
    assert fit[3] == pytest.approx(rep["delta_v"][1], rel=1e-9)
    assert fit[4] == pytest.approx(rep["edr_delta_v"][0], rel=1e-9)
    assert fit[5] == pytest.approx(rep["energy"]["loss"], rel=1e-9)
    assert [e.result for e in out.evidence] == ["speed.0", "direction.0", "yaw_rate.1", "delta_v.1",
                                                "edr_delta_v.0", "energy.loss"]


def test_direction_residuals_wrap_at_180():
    case = copy.deepcopy(RECON)
    case["reconstruct"]["unknowns"] = [{"path": "vehicles.1.speed", "low": 0, "high": 150}]
    case["reconstruct"]["evidence"] = [{"kind": "direction", "vehicle": 1, "value": 78.0 + 360.0, "sd": 1.0},
                                       {"kind": "speed", "vehicle": 1, "value": 61.2, "sd": 0.5}]
    out = reconstruct(case)
    assert abs(out.evidence[0].residual) < 10          # 438 deg is 78 deg: no 360-deg residual


# ------------------------------------------------------------ determinedness --

def test_under_determined_both_speeds_e_and_mu_from_two_final_speeds():
    case = copy.deepcopy(RECON)
    case["reconstruct"]["evidence"] = [{"kind": "speed", "vehicle": 0, "value": 50.9, "sd": 1},
                                       {"kind": "speed", "vehicle": 1, "value": 61.2, "sd": 1}]
    with pytest.raises(ValueError) as exc:
        reconstruct(case)
    msg = str(exc.value)
    assert msg.startswith("reconstruct.unknowns: 4 unknowns but only 2 evidence values")
    for p in ("vehicles.0.speed", "vehicles.1.speed", "restitution", "impulse_ratio_pct"):
        assert p in msg


def test_under_determined_normal_components_only_at_e_zero():
    # Example 1 (B = 0) at e = 0: the final normal (x) velocities are both the momentum average, so they fix
    # only the total normal momentum of the two initial x velocities, not each one
    case = json.loads((EXAMPLES / "pim_example1.json").read_text())
    case["reconstruct"] = {"unknowns": [{"path": "vehicles.0.velocity.0"}, {"path": "vehicles.1.velocity.0"}],
                           "evidence": [{"result": "velocity.0.0", "value": 30.95, "sd": 0.5},
                                        {"result": "velocity.1.0", "value": 30.95, "sd": 0.5},
                                        {"kind": "yaw_rate", "vehicle": 0, "value": 304.5, "sd": 5}]}
    with pytest.raises(ValueError) as exc:
        reconstruct(case)
    msg = str(exc.value)
    assert msg.startswith("reconstruct.unknowns: the evidence does not fix vehicles.0.velocity.0, "
                          "vehicles.1.velocity.0 (the weighted Jacobian has rank 1 of 2)")
    # with e > 0 the same evidence fixes them
    case["restitution"] = 0.2
    out = reconstruct(case)
    assert out.determined.determined


def test_determinedness_names_the_unknowns_of_the_null_space():
    J = np.array([[1.0, 0.0, 2.0], [0.0, 0.0, 4.0], [3.0, 0.0, 1.0]])
    det = determinedness(J, ["a", "b", "c"])
    assert det == Determined(2, 3, math.inf, ("b",))
    J2 = np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])
    assert determinedness(J2, ["a", "b"]).free == ("a", "b")
    assert determinedness(np.eye(2), ["a", "b"]).to_dict() == {"determined": True, "rank": 2, "unknowns": 2,
                                                                  "condition": 1.0}


# ------------------------------------------------------------ the goal seek --

def test_one_unknown_one_evidence_is_the_goal_seek(examples):
    case = copy.deepcopy(examples["colm_example1"])
    sk = seek.seek(case, "vehicles.0.drag_factor", "restitution", 0.0)
    case["reconstruct"] = {"unknowns": [{"path": "vehicles.0.drag_factor"}],
                           "evidence": [{"result": "restitution", "value": 0.0, "sd": 0.01}]}
    out = reconstruct(case)
    assert out.unknowns[0].value == sk.value
    assert out.dof == 0 and out.chi2 < 1e-20


def test_reconstruct_needs_its_block(examples):
    with pytest.raises(ValueError, match=r"^reconstruct: missing"):
        reconstruct(examples["pim_example2"])


def test_no_valid_start_is_an_error():
    case = copy.deepcopy(RECON)
    case["vehicles"][0]["direction"] = 180.0          # vehicle 1 driving away from vehicle 2: never closing
    case["reconstruct"]["unknowns"] = [{"path": "vehicles.0.speed", "low": 0, "high": 150},
                                       {"path": "vehicles.1.speed", "low": 0, "high": 1}]
    with pytest.raises(ValueError, match=r"^reconstruct.unknowns: no start gives a valid collision"):
        reconstruct(case)


def test_blocks_convert_between_unit_systems():
    case = json.loads((EXAMPLES / "colm_example1_continued.json").read_text())
    case["reconstruct"] = {"unknowns": [{"path": "vehicles.0.weight", "low": 2000, "high": 3000},
                                        {"path": "vehicles.0.drag_factor"}],
                           "evidence": [{"result": "impact_speed_mph.0", "value": 42.2, "sd": 1.0},
                                        {"kind": "energy_loss", "value": 178000.0, "sd": 5000.0},
                                        {"result": "momentum.0", "value": 4800.0, "sd": 100.0}],
                           "travel": [{"vehicle": 1, "drag_factor": 0.7, "drag_factor_sd": 0.05, "rest": [32, 36],
                                       "position_sd": 1.0}]}
    case["uncertainty"] = {"inputs": [{"path": "vehicles.1.weight", "distribution": "normal", "sd": 50.0}]}
    si = cs.convert_case(case, "SI")
    lb = 0.45359237                 # a weight of 1 lbf is a mass of 1 lb = 0.45359237 kg (standard gravity)
    rec = si["reconstruct"]
    assert rec["unknowns"][0]["path"] == "vehicles.0.mass"
    assert rec["unknowns"][0]["high"] == pytest.approx(3000 * lb, rel=1e-12)
    assert rec["evidence"][0]["result"] == "impact_speed_kmh.0"
    assert rec["evidence"][0]["value"] == pytest.approx(42.2 * 1.609344, rel=1e-12)
    assert rec["evidence"][1]["value"] == pytest.approx(178000 * 1.3558179483314004, rel=1e-9)
    assert rec["evidence"][2]["sd"] == pytest.approx(100 * 14.593902937206364 * 0.3048, rel=1e-9)   # slug ft/s
    assert rec["travel"][0]["rest"] == pytest.approx([32 * 0.3048, 36 * 0.3048])
    assert si["uncertainty"]["inputs"][0]["path"] == "vehicles.1.mass"
    assert si["uncertainty"]["inputs"][0]["sd"] == pytest.approx(50 * lb, rel=1e-9)
    assert cs.check(si).ok, cs.check(si).errors
    back = cs.convert_case(si, "US")
    assert back["reconstruct"]["unknowns"][0]["path"] == "vehicles.0.weight"
    assert back["reconstruct"]["unknowns"][0]["high"] == pytest.approx(3000, rel=1e-9)
    assert back["reconstruct"]["evidence"][0]["result"] == "impact_speed_mph.0"
    assert back["reconstruct"]["evidence"][0]["value"] == pytest.approx(42.2, rel=1e-12)
    assert back["uncertainty"]["inputs"][0]["sd"] == pytest.approx(50.0, rel=1e-9)


def test_brach2007_fig3_drag_factors_reconstructed_by_colm(examples):
    # the engine serves every worksheet: Fig. 3's drag factors from e = 0 (the article's goal seek), its
    # impact speed v2 = 73.13 ft/s and its separation speed V1 = 49.25 ft/s
    case = copy.deepcopy(examples["colm_example1"])
    case["reconstruct"] = {"unknowns": [{"path": "vehicles.0.drag_factor"}, {"path": "vehicles.1.drag_factor"}],
                           "evidence": [{"result": "restitution", "value": 0.0, "sd": 0.01},
                                        {"result": "impact_speed.1", "value": 73.13, "sd": 0.5},
                                        {"kind": "speed", "vehicle": 0, "value": 49.25, "sd": 0.5}]}
    out = reconstruct(case)
    assert matches_printed(out.unknowns[0].value, "0.564") and matches_printed(out.unknowns[1].value, "0.70")
    assert [e.result for e in out.evidence] == ["restitution", "impact_speed.1", "separation_speed.0"]


def test_compare_and_point_mass_cases_reconstruct(examples):
    case = copy.deepcopy(examples["compare_example2"])
    case["reconstruct"] = {"unknowns": [{"path": "vehicles.0.drag_factor"}],
                           "evidence": [{"result": "colm.restitution", "value": 0.0, "sd": 0.01},
                                        {"kind": "delta_v", "vehicle": 0, "value": 18.4, "sd": 0.5}]}
    out = reconstruct(case)
    assert [e.result for e in out.evidence] == ["colm.restitution", "pim.delta_v.0"]
    assert matches_printed(out.unknowns[0].value, "0.56")
    # Table 1's COLM separation velocities V1 = (30.95, 38.32), V2t = 34.81 ft/s run backwards through the
    # forward point-mass impact (e = 0, mu = -1.238) give Fig. 3's impact speeds 61.9 / 73.1 ft/s. (V1 alone
    # fixes only v1: with Gamma = 0 and mu given, vehicle 2's speed does not reach vehicle 1.)
    pm = {"method": "point_mass", "units": "US", "restitution": 0.0, "impulse_ratio": -1.238,
          "vehicles": [{"weight": 2500, "speed": 50.0, "direction": 0.0},
                       {"weight": 2500, "speed": 60.0, "direction": 90.0}],
          "reconstruct": {"unknowns": [{"path": "vehicles.0.speed"}, {"path": "vehicles.1.speed"}],
                          "evidence": [{"result": "velocity.0.0", "value": 30.95, "sd": 0.3},
                                       {"result": "velocity.0.1", "value": 38.32, "sd": 0.3}]}}
    with pytest.raises(ValueError, match=r"the evidence does not fix vehicles.1.speed \(the weighted Jacobian has "
                                         r"rank 1 of 2\)"):
        reconstruct(pm)
    pm["reconstruct"]["evidence"].append({"result": "velocity.1.1", "value": 34.81, "sd": 0.3})
    out = reconstruct(pm)
    assert matches_printed(out.unknowns[0].value, "61.9") and matches_printed(out.unknowns[1].value, "73.1")


def with_block(**changes):
    case = copy.deepcopy(RECON)
    case["reconstruct"].update(changes)
    return case


TRAVEL = {"vehicle": 0, "drag_factor": 0.7, "drag_factor_sd": 0.05, "rest": [42.0, 52.0], "position_sd": 1.0}
EV = {"kind": "speed", "vehicle": 0, "value": 50.9, "sd": 0.5}
BAD_BLOCKS = [
    ("no unknowns", with_block(unknowns=[]), "reconstruct.unknowns: must hold 1 to 12 unknowns; got 0"),
    ("unknown without path", with_block(unknowns=[{"low": 0}]), "reconstruct.unknowns.0.path: missing"),
    ("unknown twice", with_block(unknowns=[{"path": "restitution"}, {"path": "restitution"}]),
     "reconstruct.unknowns.1.path: 'restitution' is already unknown 0"),
    ("unknown unused", with_block(unknowns=[{"path": "vehicles.0.drag_factor"}]),
     "reconstruct.unknowns.0.path: 'vehicles.0.drag_factor' is not used by the pim method"),
    ("unknown field", with_block(tolerance=1), "reconstruct.tolerance: unknown field"),
    ("starts fractional", with_block(starts=2.5), "reconstruct.starts: must be a whole number"),
    ("starts above cap", with_block(starts=40), "reconstruct.starts: must be a whole number from 0 to 32; got 40"),
    ("evidence value missing", with_block(evidence=[{"result": "speed.0", "sd": 1}]),
     "reconstruct.evidence.0.value: missing"),
    ("evidence neither", with_block(evidence=[{"value": 1, "sd": 1}]),
     "reconstruct.evidence.0.result: give result or kind, not neither"),
    ("evidence group", with_block(evidence=[{"result": "velocity.0", "value": 1, "sd": 1}]),
     "reconstruct.evidence.0.result: 'velocity.0' has two components; name one, e.g. velocity.0.0"),
    ("evidence flag", with_block(evidence=[{"result": "valid", "value": 1, "sd": 1}]),
     "reconstruct.evidence.0.result: 'valid' is a yes/no flag"),
    ("vehicle with result", with_block(evidence=[{"result": "speed.0", "vehicle": 0, "value": 1, "sd": 1}]),
     "reconstruct.evidence.0.vehicle: give vehicle with kind, not with result"),
    ("vehicle not whole", with_block(evidence=[dict(EV, vehicle=0.5)]),
     "reconstruct.evidence.0.vehicle: must be a whole number"),
    ("vehicle out of range", with_block(evidence=[dict(EV, vehicle=2)]),
     "reconstruct.evidence.0.vehicle: must be a whole number from 0 to 1; got 2"),
    ("energy with vehicle", with_block(evidence=[dict(EV, kind="energy_loss")]),
     "reconstruct.evidence.0.vehicle: kind energy_loss is not per vehicle"),
    ("unknown kind", with_block(evidence=[dict(EV, kind="spin")]),
     "reconstruct.evidence.0.kind: must be one of speed, direction, yaw_rate, delta_v, edr_delta_v, energy_loss"),
    ("travel both forms", with_block(travel=[dict(TRAVEL, distance=60.0, direction=51.0)]),
     "reconstruct.travel.0.rest: give rest ([x, y]) or distance with direction, not both"),
    ("travel neither form", with_block(travel=[{"vehicle": 0, "drag_factor": 0.7, "drag_factor_sd": 0.05}]),
     "reconstruct.travel.0.rest: give rest ([x, y]) or distance with direction, not neither"),
    ("travel distance without direction", with_block(travel=[{"vehicle": 0, "drag_factor": 0.7, "distance": 60,
                                                              "distance_sd": 1, "direction_sd": 2}]),
     "reconstruct.travel.0.direction: missing"),
    ("travel position_sd with distance", with_block(travel=[{"vehicle": 0, "drag_factor": 0.7, "distance": 60,
                                                             "direction": 50, "position_sd": 1}]),
     "reconstruct.travel.0.position_sd: give it with rest"),
    ("travel direction with rest", with_block(travel=[dict(TRAVEL, direction=50)]),
     "reconstruct.travel.0.direction: give it with distance, not with rest"),
    ("travel at rest", with_block(travel=[dict(TRAVEL, rest=[0.0, 0.0])]),
     "reconstruct.travel.0.rest: the travel to rest is zero"),
    ("travel no direction sd", with_block(travel=[{"vehicle": 0, "drag_factor": 0.7, "drag_factor_sd": 0.05,
                                                   "distance": 60, "direction": 50}]),
     "reconstruct.travel.0.direction_sd: the direction has no uncertainty"),
    ("travel drag factor", with_block(travel=[dict(TRAVEL, drag_factor=0)]),
     "reconstruct.travel.0.drag_factor: must be in (0, 2]; got 0"),
    ("three travels", with_block(travel=[TRAVEL] * 3), "reconstruct.travel: must hold 0 to 2 travels to rest; got 3"),
]


@pytest.mark.parametrize("name, case, message", BAD_BLOCKS, ids=[b[0] for b in BAD_BLOCKS])
def test_bad_reconstruct_block_is_one_clear_error(name, case, message):
    checked = cs.check(case)
    assert checked.errors, name
    assert str(checked.errors[0]).startswith(message), str(checked.errors[0])
    with pytest.raises(ValueError, match="^" + re.escape(message)):
        reconstruct(case)


def test_a_kind_the_worksheet_lacks_is_refused(examples):
    case = copy.deepcopy(examples["colm_example1"])
    case["reconstruct"] = {"unknowns": [{"path": "vehicles.0.drag_factor"}],
                           "evidence": [{"kind": "yaw_rate", "vehicle": 0, "value": 300, "sd": 10}]}
    with pytest.raises(ValueError, match=r"^reconstruct.evidence.0.kind: the colm worksheet has no post-impact "
                                         r"yaw rate"):
        reconstruct(case)
