"""Checks ignore round-off (issue 15): a check whose reference quantity is zero up to round-off -- a critical
impulse ratio of 0 or 1e-17, an impact speed of -1e-15 ft/s for a struck vehicle at rest -- does not fire,
in every path: the general worksheets, the scalar fast paths and the numba kernel (the constants of
crashcalc.checks: ROUNDOFF, RATIO_ROUNDOFF). Away from degeneracy every case keeps its warnings."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import crashcalc
from crashcalc import batch, kernels, planar, pointmass, scalar
from crashcalc import case as cs
from crashcalc import checks as ck
from tests.helpers import EXAMPLES, examples

RATIO_CODES = {"impulse_ratio_beyond_critical", "impulse_ratio_opposite"}
LAYOUT = batch._layout(planar.pim)


def codes(result) -> set[str]:
    return set(result.warning_codes)


def general_pim(**kw):
    with np.errstate(all="ignore"):
        return planar.pim.__wrapped__(**kw)


def general_colm(**kw):
    with np.errstate(all="ignore"):
        return pointmass.colm.__wrapped__(**kw)


# ------------------------------------------------------------------ the issue's case --

def tree_case(departure: float, approach: float = 0.0, gamma: float | None = 0.0) -> dict:
    case = cs.load(EXAMPLES / "colm_tree_impact.json")
    case["vehicles"][0].update(approach_angle=approach, departure_angle=departure, separation_speed=1.0)
    if gamma is None:
        case.pop("crush_angle")
    else:
        case["crush_angle"] = gamma
    return case


@pytest.mark.parametrize("departure", [175.0, 185.0, 179.9, 170.0, 135.0])
def test_issue15_car_into_a_pole_rebounding_off_the_normal_fires_no_ratio_warning(departure):
    """Issue 15: a fixed object struck along n (Gamma = 0), the car rebounding at 175 deg, fired "|mu| = 0.008
    exceeds |mu_c| = 0.000": mu_c is zero (no tangential velocity at C before the impact), nothing slides."""
    report = cs.solve(tree_case(departure))
    assert report["critical_impulse_ratio"] == 0.0 and abs(report["impulse_ratio"]) > 1e-4
    assert not RATIO_CODES & {w["code"] for w in report["warnings"]}, report["warnings"]


@pytest.mark.parametrize("approach, gamma, departure", [(90.0, 90.0, 265.0), (30.0, 30.0, 215.0),
                                                        (-90.0, -90.0, 95.0), (45.0, 45.0, 220.0),
                                                        (33.3, 33.3, 208.3)])
def test_a_fixed_object_struck_along_its_normal_at_any_angle_fires_no_ratio_warning(approach, gamma, departure):
    report = cs.solve(tree_case(departure, approach, gamma))
    assert abs(report["critical_impulse_ratio"]) < ck.RATIO_ROUNDOFF
    assert not RATIO_CODES & {w["code"] for w in report["warnings"]}


def test_a_critical_ratio_just_beyond_round_off_is_judged_and_printed_with_its_digits():
    """0.01 deg off the normal is an approach with a tangential velocity: the check is judged, and its
    message shows mu_c's digits, not 0.000."""
    report = cs.solve(tree_case(175.0, approach=0.01))
    [warning] = [w for w in report["warnings"] if w["code"] in RATIO_CODES]
    assert warning["code"] == "impulse_ratio_opposite"
    assert "critical ratio μc = 0.00016" in warning["message"]


# ------------------------------------------------------------------ PIM: mu0 that is round-off --

def pim_roundoff(h: float, v: float, ratio: dict, d2: float = 0.0) -> dict:
    """Vehicle 1 along its heading h into vehicle 2 at rest, C ahead on vehicle 1's centre line and at vehicle
    2's CG, n along h: v_rt at C is zero, computed as 0 or 1e-17 (mu0 likewise)."""
    return dict(mass=(1500.0, 1200.0), yaw_inertia=(2500.0, 2000.0), heading=(h, 10.0), impact_distance=(2.0, d2),
                impact_angle=(0.0, 0.0), velocity=((v * math.cos(math.radians(h)), v * math.sin(math.radians(h))),
                                                   (0.0, 0.0)), restitution=0.2, crush_angle=h, system="SI", **ratio)


@examples(0.5)
@given(h=st.floats(-180, 180), v=st.floats(2, 40), mu=st.floats(-1, 1).filter(lambda m: abs(m) > 1e-3))
def test_pim_mu0_of_round_off_fires_no_ratio_warning_and_mu_as_pct_of_it_is_undefined(h, v, mu):
    kw = pim_roundoff(h, v, {"impulse_ratio": mu})
    res = crashcalc.pim(**kw)
    assert abs(float(res.critical_impulse_ratio)) < 1e-12
    assert not RATIO_CODES & codes(res)
    assert math.isnan(float(res.impulse_ratio_pct))                      # not mu / 1e-17 = 1e16 %
    assert any(w.code == "undefined_value" and w.message.startswith("impulse_ratio_pct is undefined")
               for w in res.warnings)
    assert codes(general_pim(**kw)) == codes(res)


def test_pim_with_mu0_of_round_off_in_the_cli_has_no_huge_percent():
    case = cs.load(EXAMPLES / "pim_tree_impact.json")
    case.pop("impulse_ratio_pct")
    case["impulse_ratio"] = 0.3
    case["vehicles"][0].update(heading=37.0, velocity=[9.0 * math.cos(math.radians(37.0)),
                                                       9.0 * math.sin(math.radians(37.0))])
    case["crush_angle"] = 37.0
    report = cs.solve(case)
    assert abs(report["critical_impulse_ratio"]) < 1e-12 and report["impulse_ratio_pct"] is None
    assert not RATIO_CODES & {w["code"] for w in report["warnings"]}


def tiny_mu0_chunk(k: int, seed: int, exponents: tuple[float, float]) -> dict:
    """k PIM cases whose approach is a hair off n (10^exponents deg: mu0 about 0.007 times that), mu given."""
    rng = np.random.default_rng(seed)
    h = rng.uniform(-180, 180, k)
    off = np.where(rng.random(k) < 0.5, -1, 1) * 10 ** rng.uniform(*exponents, k)          # [deg]
    v = rng.uniform(5, 40, k)
    return dict(mass=(1500.0, 1200.0), yaw_inertia=(2500.0, 2000.0), heading=(h, 10.0), impact_distance=(2.0, 0.0),
                impact_angle=(0.0, 0.0), velocity=((v * np.cos(np.radians(h + off)), v * np.sin(np.radians(h + off))),
                                                   (0.0, 0.0)),
                restitution=0.2, crush_angle=h, impulse_ratio=rng.uniform(-0.5, 0.5, k), system="SI")


RATIO_FLAGS = ["flags.impulse_ratio_beyond_critical", "flags.impulse_ratio_opposite"]


@examples(0.3)
@given(seed=st.integers(0, 2 ** 32 - 1))
def test_the_kernel_judges_a_tiny_mu0_beyond_round_off_as_the_worksheet_does(seed):
    k = 16
    kw = tiny_mu0_chunk(k, seed, (-5.5, -3.0))                   # mu0 from 2e-8 to 7e-6: judged
    res = general_pim(**kw, invalid="mask")
    assert (np.abs(np.asarray(res.critical_impulse_ratio)) > 10 * ck.RATIO_ROUNDOFF).all()
    fused = kernels.pim_outputs(kw, k, RATIO_FLAGS + ["impulse_ratio_pct", "valid"], LAYOUT, "mask")
    assert fused is not None
    for name in RATIO_FLAGS:
        np.testing.assert_array_equal(fused[name], np.asarray(res.flags[name.split(".")[1]]), err_msg=name)
    mu, mu0 = np.asarray(res.impulse_ratio), np.asarray(res.critical_impulse_ratio)
    old = [old_ratio_flags(float(a), float(b)) for a, b in zip(mu, mu0)]    # away from round-off: as before
    assert fused[RATIO_FLAGS[0]].tolist() == [o[0] for o in old]
    assert fused[RATIO_FLAGS[1]].tolist() == [o[1] for o in old]
    _agree_one_by_one(kw, k)


@examples(0.3)
@given(seed=st.integers(0, 2 ** 32 - 1))
def test_a_mu0_of_round_off_is_left_to_the_worksheet_by_the_kernel_and_judged_by_none(seed):
    k = 16
    kw = tiny_mu0_chunk(k, seed, (-14.0, -9.5))                  # mu0 below 3e-12: round-off
    res = general_pim(**kw, invalid="mask")
    assert (np.abs(np.asarray(res.critical_impulse_ratio)) < ck.RATIO_ROUNDOFF).all()
    assert kernels.pim_outputs(kw, k, RATIO_FLAGS + ["valid"], LAYOUT, "mask") is None     # mu as % is undefined
    got = batch.evaluate(planar.pim, kw, RATIO_FLAGS + ["impulse_ratio_pct"])
    assert not got[RATIO_FLAGS[0]].any() and not got[RATIO_FLAGS[1]].any()
    assert np.isnan(got["impulse_ratio_pct"]).all()
    _agree_one_by_one(kw, k)


def _agree_one_by_one(kw: dict, k: int) -> None:
    """Each case alone: the scalar fast path (where it covers the case) and the general path agree."""
    for i in range(k):
        one = {key: _item(val, i) for key, val in kw.items()}
        single = general_pim(**one)
        fast = scalar.pim(**{**_PIM_DEFAULTS, **one})
        if fast is not None:
            assert codes(fast) == codes(single) and [w.message for w in fast.warnings] == \
                [w.message for w in single.warnings], i


_PIM_DEFAULTS = dict(weight=None, mass=None, yaw_inertia=None, radius_of_gyration=None, yaw_rate=(0.0, 0.0),
                     impulse_ratio=None, impulse_ratio_pct=None, available_friction=None, fixed2=False, length=None,
                     width=None, crush=None, crush_angle=0.0, g=None, system="SI", invalid="raise")


def _item(value, i):
    if isinstance(value, np.ndarray):
        return float(value[i])
    if isinstance(value, tuple):
        return tuple(_item(v, i) for v in value)
    return value


# ------------------------------------------------------------------ COLM: a struck vehicle at rest --

def struck_at_rest(m1, m2, v, e, gamma, theta2):
    """COLM inputs of vehicle 1 at v along x into vehicle 2 at rest (approach direction theta2): the forward
    impact's separation speeds and directions, from which COLM finds v2 = 0, computed as +-1e-15."""
    f = crashcalc.point_mass_impact(velocity=((v, 0.0), (0.0, 0.0)), restitution=e, mass=(m1, m2),
                                    impulse_ratio=0.0, crush_angle=gamma, system="US")
    speeds = tuple(float(math.hypot(*f.velocity[i])) for i in (0, 1))
    directions = tuple(float(math.degrees(math.atan2(f.velocity[i][1], f.velocity[i][0]))) for i in (0, 1))
    return dict(mass=(m1, m2), approach_angle=(0.0, theta2), separation_speed=speeds, departure_angle_deg=directions,
                crush_angle=gamma, system="US")


@examples(0.5)
@given(m1=st.floats(50, 150), m2=st.floats(50, 150), v=st.floats(10, 60), e=st.floats(0, 0.5),
       gamma=st.floats(-30, 30), theta2=st.floats(45, 135))
def test_a_struck_vehicle_at_rest_is_not_a_reversed_approach(m1, m2, v, e, gamma, theta2):
    """Issue 15: COLM gave the struck vehicle -1.3e-15 ft/s and flagged "reversed approach" in 77 of 200 such
    cases."""
    kw = struck_at_rest(m1, m2, v, e, gamma, theta2)
    res = crashcalc.colm(**kw)
    assert abs(float(res.impact_speed[1])) < 1e-9 * v
    assert "reversed_approach" not in codes(res) and not RATIO_CODES & codes(res)
    assert codes(general_colm(**kw)) == codes(res)


def test_a_vehicle_truly_backing_into_the_impact_is_still_a_reversed_approach():
    kw = struck_at_rest(100.0, 80.0, 40.0, 0.2, 0.0, 90.0)
    moving = crashcalc.point_mass_impact(velocity=((40.0, 0.0), (0.0, -2.0)), restitution=0.2, mass=(100.0, 80.0),
                                         impulse_ratio=0.0, system="US")
    kw.update(separation_speed=tuple(float(math.hypot(*moving.velocity[i])) for i in (0, 1)),
              departure_angle_deg=tuple(float(math.degrees(math.atan2(*moving.velocity[i][::-1]))) for i in (0, 1)))
    res = crashcalc.colm(**kw)
    assert float(res.impact_speed[1]) == pytest.approx(-2.0)
    assert "reversed_approach" in codes(res) and "reversed_approach" in codes(general_colm(**kw))


# ------------------------------------------------------------------ the rule itself --

def old_ratio_flags(mu, mu_c):
    """The rule before issue 15 (round-off judged as any other number)."""
    opposite = math.copysign(1, mu) * math.copysign(1, mu_c) < 0 and mu != 0 and mu_c != 0 and abs(mu) > 1e-12
    return (abs(mu) > abs(mu_c) * (1 + ck.RATIO_TOLERANCE) + 1e-12) and not opposite, opposite


ratios = st.one_of(st.floats(-3, 3), st.sampled_from([0.0, -0.0, 1e-17, -1e-17, 1e-10, -1e-10, 1e-9, -1e-9,
                                                     2e-9, 1e-6, -1e-6]),
                   st.floats(-1e-8, 1e-8))


@given(mu=ratios, mu_c=ratios)
def test_the_numpy_and_the_float_rule_agree_everywhere(mu, mu_c):
    beyond, opposite = ck.ratio_flags(np.float64(mu), np.float64(mu_c))
    assert (bool(beyond), bool(opposite)) == scalar._ratio_flags(mu, mu_c)
    many = ck.ratio_flags(np.array([mu, mu]), np.array([mu_c, mu_c]))
    assert many[0].tolist() == [bool(beyond)] * 2 and many[1].tolist() == [bool(opposite)] * 2


@given(mu=ratios, mu_c=ratios)
def test_a_critical_ratio_of_round_off_is_never_judged_whatever_its_sign(mu, mu_c):
    assume(abs(mu_c) < ck.RATIO_ROUNDOFF)
    assert scalar._ratio_flags(mu, mu_c) == (False, False) == scalar._ratio_flags(mu, -mu_c)


@given(mu=st.floats(-3, 3), mu_c=st.floats(-3, 3))
def test_away_from_round_off_the_rule_is_the_one_before(mu, mu_c):
    """Every case whose ratios are not within 1e-8 of zero or of the critical boundary keeps its flags."""
    assume(abs(mu_c) > 1e-8 and abs(mu) > 1e-8)
    assume(abs(abs(mu) - abs(mu_c) * (1 + ck.RATIO_TOLERANCE)) > 1e-8)
    assert scalar._ratio_flags(mu, mu_c) == old_ratio_flags(mu, mu_c)


def test_the_tolerances_are_named_once_and_read_by_the_kernel():
    assert ck.CLOSING_EPS == ck.RATIO_ROUNDOFF == ck.ROUNDOFF == 1e-9
    import inspect
    source = inspect.getsource(kernels) + inspect.getsource(scalar) + inspect.getsource(pointmass) \
        + inspect.getsource(planar)
    assert "1e-12" not in source and " 1e-9 *" not in source.replace("1e-9 * _PARALLEL", "")
    assert "ck.ROUNDOFF" in inspect.getsource(kernels.pim_outputs)


@pytest.mark.parametrize("name", sorted(p.stem for p in EXAMPLES.glob("*.json")))
def test_every_example_keeps_its_warnings(name):
    """The examples' warnings as before issue 15 (none of them is degenerate)."""
    before = json.loads((Path(__file__).with_name("warnings_before_issue15.json")).read_text())
    report = cs.solve(cs.load(EXAMPLES / f"{name}.json"))
    assert [[w["code"], w["message"]] for w in report["warnings"]] == before[name]
