"""The scalar fast path of the PIM worksheet (crashcalc.scalar) against the general numpy path.

Every case is solved twice through the public ``crashcalc.pim``: as it is (the fast path runs where it
covers the case) and with the fast path switched off (the general path). The two must give the same
result record (types, shapes, numbers to 1e-12 relative, warnings with their messages, flags, the
not-applicable entries), or the same error (type, code, message). Cases have non-zero yaw rates and
crush angles, every input form (mass or weight, yaw inertia or radius of gyration, mu, mu as a percent
of mu0, the available friction, g given or not, both unit systems, outlines), fixed objects, and
inputs the general path refuses.
"""

from __future__ import annotations

import inspect
import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import crashcalc
from crashcalc import checks as ck
from crashcalc import planar, pointmass, scalar
from crashcalc.validation import InputError
from tests.helpers import examples

EXAMPLE2 = dict(mass=(77.71, 77.71), yaw_inertia=(1575.0, 1575.0), heading=(0.0, 90.0), impact_distance=(7.1, 6.9),
                impact_angle=(0.0, 159.4), velocity=((61.9, 0.0), (0.0, 73.14)), restitution=0.0, system="US")
DEFAULTS = dict(weight=None, mass=None, yaw_inertia=None, radius_of_gyration=None, yaw_rate=(0.0, 0.0),
                impulse_ratio=None, impulse_ratio_pct=None, available_friction=None, fixed2=False, length=None,
                width=None, crush=None, crush_angle=0.0, g=None, system="SI", invalid="raise")


def general(**kw):
    """planar.pim without its fast path: the general worksheet under the same errstate."""
    with np.errstate(all="ignore"):
        return planar.pim.__wrapped__(**kw)


def fast_result(**kw):
    """scalar.pim on the worksheet's keywords (None where it falls back)."""
    return scalar.pim(**{**DEFAULTS, **kw})


def outcome(**kw):
    return attempt(crashcalc.pim, kw)


def general_outcome(**kw):
    return attempt(general, kw)


def attempt(fn, kw):
    try:
        return fn(**kw)
    except (InputError, ck.CollisionError, ValueError, TypeError) as exc:
        return exc


def assert_same(a, b, path="result"):
    """Two results field by field: types, shapes, dtypes, numbers to 1e-12 relative, the rest equal."""
    assert type(a) is type(b), (path, type(a), type(b))
    if isinstance(a, Exception):
        assert str(a) == str(b), path
        assert getattr(a, "code", None) == getattr(b, "code", None), path
    elif dataclasses.is_dataclass(a):
        for f in dataclasses.fields(a):
            assert_same(getattr(a, f.name), getattr(b, f.name), f"{path}.{f.name}")
    elif isinstance(a, dict):
        assert list(a) == list(b), path
        for k in a:
            assert_same(a[k], b[k], f"{path}[{k!r}]")
    elif isinstance(a, (np.ndarray, np.generic)):
        assert a.shape == b.shape and a.dtype == b.dtype, (path, a.shape, b.shape, a.dtype, b.dtype)
        if a.dtype.kind == "f":
            scale = 1e-12 * (1.0 + np.max(np.abs(np.where(np.isfinite(b), b, 0.0)), initial=0.0))
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=scale, err_msg=path)
            assert np.array_equal(np.isnan(a), np.isnan(b)) and np.array_equal(np.isinf(a), np.isinf(b)), path
        else:
            assert np.array_equal(a, b), path
    else:
        assert a == b, path


def finite(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def nonzero(lo, hi):
    return st.tuples(finite(lo, hi), st.booleans()).map(lambda t: t[0] if t[1] else -t[0])


angle = finite(-400.0, 400.0)
maybe = lambda s: st.one_of(st.none(), s)  # noqa: E731


@st.composite
def cases(draw):
    """Keyword arguments of crashcalc.pim: every input form, fixed objects, some out of range."""
    system = draw(st.sampled_from(["SI", "US"]))
    fixed2 = draw(st.booleans())
    m = (draw(finite(300, 3000)), draw(finite(300, 3000)))
    k = (draw(finite(0.7, 2.0)), draw(finite(0.7, 2.0)))
    kw = dict(system=system, crush_angle=draw(st.one_of(angle, st.sampled_from([0, 90, 180.0, -270]))))
    g = draw(maybe(finite(9.0, 33.0)))
    if g is not None:
        kw["g"] = g
    if draw(st.booleans()):
        kw["mass"] = (m[0], None if fixed2 else m[1])
    else:
        kw["weight"] = (m[0] * 9.81, None if fixed2 else m[1] * 9.81)
    if draw(st.booleans()):
        kw["yaw_inertia"] = (m[0] * k[0] ** 2, None if fixed2 else m[1] * k[1] ** 2)
    else:
        kw["radius_of_gyration"] = (k[0], None if fixed2 else k[1])
    second = (lambda s: maybe(s)) if fixed2 else (lambda s: s)
    kw["heading"] = (draw(angle), draw(second(angle)))
    kw["impact_distance"] = (draw(finite(0, 3.5)), draw(second(finite(0, 3.5))))
    kw["impact_angle"] = (draw(angle), draw(second(st.one_of(angle, st.sampled_from([90, 180, 0])))))
    v1 = (draw(finite(-40, 40)), draw(finite(-40, 40)))
    kw["velocity"] = (v1, None) if fixed2 else (v1, (draw(finite(-40, 40)), draw(finite(-40, 40))))
    kw["yaw_rate"] = (draw(nonzero(1, 200)), draw(st.sampled_from([None, 0.0])) if fixed2 else draw(nonzero(1, 200)))
    kw["restitution"] = draw(st.one_of(finite(0, 1), st.sampled_from([0, 1])))
    form = draw(st.sampled_from(["pct", "mu", "friction", "default"]))
    if form == "pct":
        kw["impulse_ratio_pct"] = draw(finite(0, 110))
    elif form == "mu":
        kw["impulse_ratio"] = draw(finite(-2, 2))
    elif form == "friction":
        kw["available_friction"] = draw(finite(0, 1.5))
    if draw(st.booleans()):
        kw["length"] = (draw(maybe(finite(3.0, 6.0))), draw(maybe(finite(3.0, 6.0))))
        kw["width"] = (draw(maybe(finite(1.5, 2.5))), draw(maybe(finite(1.5, 2.5))))
    kw["fixed2"] = fixed2
    kw["invalid"] = draw(st.sampled_from(["raise", "mask"]))
    return kw


@st.composite
def odd_cases(draw):
    """Cases of which one input is spoilt: out of range, not finite, of the wrong type or form."""
    kw = draw(cases())
    field = draw(st.sampled_from(["restitution", "impact_distance", "mass_or_weight", "available_friction",
                                  "g", "velocity", "yaw_rate2", "fixed2", "both_ratios", "invalid", "length"]))
    bad = draw(st.sampled_from([-1.0, 1.5, math.nan, math.inf, "7", True, np.float32(0.5), np.array(0.5), 10**400]))
    if field == "restitution":
        kw["restitution"] = bad
    elif field == "impact_distance":
        kw["impact_distance"] = (bad, kw["impact_distance"][1])
    elif field == "mass_or_weight":
        name = "mass" if "mass" in kw else "weight"
        kw[name] = (kw[name][0], bad)
    elif field == "available_friction":
        kw.pop("impulse_ratio", None), kw.pop("impulse_ratio_pct", None)
        kw["available_friction"] = bad
    elif field == "g":
        kw["g"] = bad
    elif field == "velocity":
        kw["velocity"] = ((bad, 1.0), kw["velocity"][1])
    elif field == "yaw_rate2":
        kw["yaw_rate"] = (kw["yaw_rate"][0], bad)
    elif field == "fixed2":
        kw["fixed2"] = draw(st.sampled_from([np.True_, 1, "yes"]))
    elif field == "both_ratios":
        kw["impulse_ratio"], kw["impulse_ratio_pct"] = 0.2, 50.0
    elif field == "invalid":
        kw["invalid"] = draw(st.sampled_from(["warn", None]))
    else:
        kw["length"], kw["width"] = (bad, 4.0), (2.0, 2.0)
    return kw


@examples(1.0)
@given(cases())
def test_fast_path_gives_the_general_result(kw):
    assert_same(outcome(**kw), general_outcome(**kw))


@examples(0.5)
@given(odd_cases())
def test_fast_path_gives_the_general_error(kw):
    assert_same(outcome(**kw), general_outcome(**kw))


@examples(0.5)
@given(cases())
def test_fast_path_covers_accepted_cases_with_finite_outputs(kw):
    """Where the general path accepts a case with finite outputs (an undefined direction of travel aside), the
    fast path is the one that answers (it does not fall back on every case)."""
    want = general_outcome(**kw)
    covered = isinstance(want, planar.PIMResult) and bool(want.valid) and not any(
        w.code == "undefined_value" and not w.message.startswith("direction is undefined") for w in want.warnings)
    assert (fast_result(**kw) is not None) == covered


@pytest.mark.parametrize("extra", [
    {}, dict(yaw_rate=(10.0, -5.0), crush_angle=5.0), dict(available_friction=0.6), dict(impulse_ratio=-0.5),
    dict(length=(15.0, 15.0), width=(6.0, 6.0)), dict(weight=(2500.0, 2500.0), mass=None),
    dict(radius_of_gyration=(4.5, 4.5), yaw_inertia=None),
])
def test_article_example2_fast_path_answers_with_the_general_numbers(extra):
    kw = {k: v for k, v in {**EXAMPLE2, **extra}.items() if v is not None}
    assert fast_result(**kw) is not None
    assert_same(crashcalc.pim(**kw), general(**kw))


def test_article_example2_through_the_fast_path_printed_values():
    res = fast_result(**EXAMPLE2)
    assert round(float(res.critical_impulse_ratio), 3) == -1.041
    assert round(float(res.q), 3) == 0.411
    assert [round(float(w), 1) for w in res.yaw_rate] == [265.9, 323.3]
    assert round(float(res.energy.loss), 1) == 68256.7


@pytest.mark.parametrize("change", [
    dict(crush=((None, None), None)),                          # crush energy: general path only
    dict(restitution=np.array(0.5)), dict(restitution=np.array([0.1, 0.5])), dict(restitution=np.float32(0.5)),
    dict(heading=np.array([0.0, 90.0])), dict(fixed2=np.True_), dict(restitution=1.5), dict(impulse_ratio=0.1,
                                                                                            impulse_ratio_pct=5.0),
    dict(velocity=((61.9, 0.0), (61.9, 0.0))),                 # not closing
    dict(velocity=((0.0, 0.0), (0.0, 0.0))),
    dict(heading=(0.0, 180.0), impact_angle=(0.0, 0.0), velocity=((10.0, 0.0), (-5.0, 0.0)), restitution=0.2,
         impulse_ratio=0.3),                                   # head-on on the line of centres: mu0 = 0, % undefined
    dict(system="metric"), dict(invalid="warn"), dict(system=np.array(["US", "SI"])), dict(invalid=np.array(["mask"])),
])
def test_outside_the_fast_path_falls_back_to_the_general_path(change):
    kw = {**EXAMPLE2, **change}
    assert fast_result(**kw) is None
    assert_same(outcome(**kw), general_outcome(**kw))


@pytest.mark.parametrize("kw", [
    # equal masses, head-on, e = 0, no tangential motion: both stop (direction 0/0)
    dict(mass=(1000.0, 1000.0), yaw_inertia=(1500.0, 1500.0), heading=(0.0, 180.0), impact_distance=(2.0, 2.0),
         impact_angle=(0.0, 0.0), velocity=((10.0, 0.0), (-10.0, 0.0)), restitution=0.0),
    # a car stopped dead by a tree (a fixed object), e = 0
    dict(mass=(4000.0, None), yaw_inertia=(6000.0, None), heading=(0.0, None), impact_distance=(2.3, None),
         impact_angle=(0.0, None), velocity=((9.0, 0.0), None), yaw_rate=(0.0, None), restitution=0.0, fixed2=True,
         length=(4.6, None), width=(1.8, 0.3)),
])
def test_a_vehicle_at_rest_after_impact_keeps_its_undefined_value_warning(kw):
    assert fast_result(**kw) is not None
    res = crashcalc.pim(**kw)
    assert "undefined_value" in [w.code for w in res.warnings]
    assert_same(res, general(**kw))


@pytest.mark.parametrize("fast, worksheet", [(scalar.pim, planar.pim), (scalar.impact, pointmass.impact),
                                             (scalar.colm, pointmass.colm)], ids=["pim", "point_mass", "colm"])
def test_fast_path_takes_the_worksheets_keywords_and_defaults(fast, worksheet):
    want = {k: p.default for k, p in inspect.signature(worksheet).parameters.items()}
    got = {k: p.default for k, p in inspect.signature(fast).parameters.items()}
    assert list(got) == list(want)
    assert {k: v for k, v in got.items() if v is not inspect.Parameter.empty and want[k] is not
            inspect.Parameter.empty} == {k: v for k, v in want.items() if v is not inspect.Parameter.empty}


@pytest.mark.parametrize("call", [
    dict(), dict(velocity=None), dict(unknown=1.0),
])
def test_a_missing_or_unknown_keyword_gets_the_worksheets_own_error(call):
    kw = {k: v for k, v in {**EXAMPLE2, **call}.items() if v is not None}
    if not call:
        kw.pop("restitution")
    got, want = outcome(**kw), general_outcome(**kw)
    assert isinstance(want, TypeError)
    assert_same(got, want)


# ---------------------------------------------------------- point-mass impact --

def impact_general(**kw):
    with np.errstate(all="ignore"):
        return pointmass.impact.__wrapped__(**kw)


@st.composite
def impact_cases(draw, spoil=False):
    """Keyword arguments of crashcalc.point_mass_impact: every input form, some spoilt."""
    m = (draw(finite(300, 3000)), draw(finite(300, 3000)))
    kw = dict(system=draw(st.sampled_from(["SI", "US"])), invalid=draw(st.sampled_from(["raise", "mask"])),
              velocity=((draw(finite(-40, 40)), draw(finite(-40, 40))), (draw(finite(-40, 40)), draw(finite(-40, 40)))),
              restitution=draw(st.one_of(finite(0, 1), st.sampled_from([0, 1]))),
              crush_angle=draw(st.one_of(angle, st.sampled_from([0, 90, 180.0]))))
    if draw(st.booleans()):
        kw["mass"] = m
    else:
        kw["weight"] = (m[0] * 9.81, m[1] * 9.81)
        if draw(st.booleans()):
            kw["g"] = draw(finite(9.0, 33.0))
    if draw(st.booleans()):
        kw["heading"] = (draw(angle), draw(angle))
    form = draw(st.sampled_from(["pct", "mu", "default"]))
    if form == "pct":
        kw["impulse_ratio_pct"] = draw(finite(0, 110))
    elif form == "mu":
        kw["impulse_ratio"] = draw(finite(-2, 2))
    if spoil:
        bad = draw(st.sampled_from([-1.0, 1.5, math.nan, math.inf, "7", True, np.float32(0.5), np.array(0.5)]))
        field = draw(st.sampled_from(["restitution", "velocity", "mass", "heading", "g", "both", "system"]))
        if field == "restitution":
            kw["restitution"] = bad
        elif field == "velocity":
            kw["velocity"] = ((bad, 1.0), kw["velocity"][1])
        elif field == "mass":
            kw.pop("weight", None), kw.pop("g", None)
            kw["mass"] = (bad, 1000.0)
        elif field == "heading":
            kw["heading"] = (bad, 0.0)
        elif field == "g":
            kw["g"] = bad
        elif field == "both":
            kw["impulse_ratio"], kw["impulse_ratio_pct"] = 0.1, 50.0
        else:
            kw["system"] = draw(st.sampled_from(["metric", None]))
    return kw


@examples(0.5)
@given(impact_cases())
def test_point_mass_fast_path_gives_the_general_result(kw):
    assert_same(attempt(crashcalc.point_mass_impact, kw), attempt(impact_general, kw))
    want = attempt(impact_general, kw)
    if isinstance(want, pointmass.PointMassImpactResult) and bool(want.valid):
        assert scalar.impact(**kw) is not None          # an accepted case is the fast path's


@examples(0.5)
@given(impact_cases(spoil=True))
def test_point_mass_fast_path_gives_the_general_error(kw):
    assert_same(attempt(crashcalc.point_mass_impact, kw), attempt(impact_general, kw))


def test_article_example1_continued_forward_through_the_point_mass_fast_path():
    kw = dict(weight=(2500, 2500), velocity=((61.89, 0), (0, 73.13)), restitution=0.0, impulse_ratio=-1.238,
              system="US")
    res = scalar.impact(**kw)
    assert res is not None and [round(float(c), 2) for c in res.velocity[0]] == [30.95, 38.31]
    assert_same(res, impact_general(**kw))


@pytest.mark.parametrize("change", [dict(velocity=((10.0, 0.0), (10.0, 0.0))), dict(restitution=np.array([0.1, 0.2])),
                                    dict(mass=(1000.0, 1000.0), weight=(9810.0, 9810.0))])
def test_point_mass_outside_the_fast_path_falls_back(change):
    kw = {**dict(mass=(1000.0, 1500.0), velocity=((20.0, 0.0), (0.0, 15.0)), restitution=0.1), **change}
    assert scalar.impact(**kw) is None
    assert_same(attempt(crashcalc.point_mass_impact, kw), attempt(impact_general, kw))


# ------------------------------------------------------------------- COLM --

import json  # noqa: E402

from crashcalc import case as cs  # noqa: E402
from crashcalc.geometry import sind  # noqa: E402
from crashcalc.results import COLMResult  # noqa: E402
from tests.article import COLM_CONTINUED_TEXT, FIG3, FIG3_SCI  # noqa: E402
from tests.helpers import EXAMPLES, matches_printed  # noqa: E402

COLM_EXAMPLE1 = dict(weight=(2500, 2500), drag_factor=(0.564, 0.70), rest=((42, 52), (32, 36)),
                     approach_angle=(0, 90), crush_angle=0, system="US")


def colm_general(**kw):
    """pointmass.colm without its fast path: the general worksheet under the same errstate."""
    with np.errstate(all="ignore"):
        return pointmass.colm.__wrapped__(**kw)


def example_kwargs(name):
    """The worksheet keywords the case layer prepares from examples/<name>.json."""
    return dict(cs.prepare(json.loads((EXAMPLES / name).read_text())).kwargs)


@st.composite
def colm_cases(draw):
    """Keyword arguments of crashcalc.colm for two vehicles: every way in (rest, rest_distance, separation_speed
    with departure angles), mass or weight, g, headings, rotations, crush angle given or not, restitution given
    or not, approach angles sometimes (nearly) parallel."""
    system = draw(st.sampled_from(["SI", "US"]))
    m = (draw(finite(300, 3000)), draw(finite(300, 3000)))
    th1 = draw(st.one_of(angle, st.sampled_from([0, 90.0, -180.0])))
    rel = draw(st.one_of(angle, st.sampled_from([90, -90.0, 30.0, 0.0, 180.0, 0.5, 179.5, 1.0])))
    kw = dict(system=system, approach_angle=(th1, th1 + rel), invalid=draw(st.sampled_from(["raise", "mask"])))
    g = draw(maybe(finite(9.0, 33.0)))
    if g is not None:
        kw["g"] = g
    if draw(st.booleans()):
        kw["mass"] = m
    else:
        kw["weight"] = (m[0] * 9.81, m[1] * 9.81)
    forms = [draw(st.sampled_from(["rest", "rest_distance", "separation_speed"])) for _ in range(2)]
    entries = {name: [None, None] for name in ("rest", "rest_distance", "separation_speed", "drag_factor",
                                               "departure_angle_deg")}
    for k, form in enumerate(forms):
        if form == "rest":
            entries["rest"][k] = (draw(finite(-60, 60)), draw(finite(-60, 60)))
        elif form == "rest_distance":
            entries["rest_distance"][k] = draw(st.one_of(finite(0, 80), st.just(0)))
        else:
            entries["separation_speed"][k] = draw(finite(0, 40))
        if form != "separation_speed":
            entries["drag_factor"][k] = draw(st.one_of(finite(0.05, 2.0), st.just(2)))
        if form != "rest":
            entries["departure_angle_deg"][k] = draw(angle)
    for name, (a, b) in entries.items():
        if a is not None or b is not None or draw(st.booleans()):
            kw[name] = (a, b) if draw(st.booleans()) else [a, b]
    if draw(st.booleans()):
        kw["heading"] = (draw(maybe(angle)), draw(maybe(angle)))
    if draw(st.booleans()):
        kw["rotation"] = (draw(finite(-90, 90)), draw(finite(-90, 90)))
    crush_angle = draw(maybe(st.one_of(angle, st.sampled_from([0, 90, 180.0]))))
    if crush_angle is not None:
        kw["crush_angle"] = crush_angle
    restitution = draw(maybe(st.one_of(finite(0, 1), st.sampled_from([0, 1]))))
    if restitution is not None:
        kw["restitution"] = restitution
    return kw


@st.composite
def odd_colm_cases(draw):
    """COLM cases of which one input is spoilt (out of range, not finite, of the wrong type or form), or given
    in a form the fast path leaves to the general path."""
    kw = draw(colm_cases())
    bad = draw(st.sampled_from([-1.0, 2.5, math.nan, math.inf, "7", True, None, np.float32(0.5), np.array(0.5),
                                10**400]))
    field = draw(st.sampled_from(["mass_or_weight", "g", "approach_angle", "drag_factor", "rest", "separation",
                                  "departure", "restitution", "rotation", "heading", "crush_angle", "fixed2",
                                  "impact_speed", "travel", "two_forms", "invalid", "system", "both_masses"]))
    if field == "mass_or_weight":
        name = "mass" if "mass" in kw else "weight"
        kw[name] = (kw[name][0], bad)
    elif field in ("g", "restitution", "crush_angle"):
        kw[field] = bad
    elif field in ("approach_angle", "rotation", "heading"):
        kw[field] = (bad, 10.0)
    elif field == "drag_factor":
        kw["drag_factor"] = (bad, (kw.get("drag_factor") or (None, None))[1])
    elif field == "rest":
        kw["rest"] = ((bad, 3.0), (kw.get("rest") or (None, None))[1])
    elif field == "separation":
        kw["separation_speed"] = ((kw.get("separation_speed") or (None, None))[0], bad)
    elif field == "departure":
        kw["departure_angle_deg"] = (bad, (kw.get("departure_angle_deg") or (None, None))[1])
    elif field == "fixed2":
        kw["fixed2"] = draw(st.sampled_from([np.True_, np.False_, 1, 0, "yes", True]))
    elif field == "impact_speed":
        kw["impact_speed"] = draw(st.sampled_from([(bad, None), (None, 10.0), (5.0, 10.0), (None, None)]))
    elif field == "travel":
        kw["travel"] = draw(st.sampled_from([([{"distance": 30.0, "drag_factor": 0.7}], None), (None, None),
                                             ([], None), "x"]))
    elif field == "two_forms":
        kw["rest_distance"] = (draw(finite(0, 80)), (kw.get("rest_distance") or (None, None))[1])
        kw["rest"] = ((10.0, 5.0), (kw.get("rest") or (None, None))[1])
    elif field == "invalid":
        kw["invalid"] = draw(st.sampled_from(["warn", None, bad]))
    elif field == "system":
        kw["system"] = draw(st.sampled_from(["metric", None, np.str_("SI"), bad]))
    else:
        kw["mass"], kw["weight"] = (1000.0, 1000.0), (9810.0, 9810.0)
    return kw


@examples(1.0)
@given(colm_cases())
def test_colm_fast_path_gives_the_general_result(kw):
    assert_same(attempt(crashcalc.colm, kw), attempt(colm_general, kw))


@examples(0.5)
@given(odd_colm_cases())
def test_colm_fast_path_gives_the_general_error(kw):
    assert_same(attempt(crashcalc.colm, kw), attempt(colm_general, kw))


@examples(0.5)
@given(colm_cases())
def test_colm_fast_path_covers_accepted_cases_off_parallel(kw):
    """Where the general path accepts a case whose approach directions are more than 1 deg from parallel (solved
    by momentum), and every output is a finite number, the fast path is the one that answers."""
    want = attempt(colm_general, kw)
    th1, th2 = kw["approach_angle"]
    off_parallel = abs(float(sind(th2 - th1))) >= np.sin(np.deg2rad(ck.PARALLEL_LIMIT_DEG))
    covered = isinstance(want, COLMResult) and bool(want.valid) and off_parallel and "undefined_value" not in [
        w.code for w in want.warnings]
    assert (scalar.colm(**kw) is not None) == covered


@pytest.mark.parametrize("extra", [
    {}, dict(crush_angle=None), dict(crush_angle=30.0, rotation=(45.0, -10.0)), dict(heading=(10.0, None)),
    dict(mass=(77.7, 77.7), weight=None), dict(restitution=0.3), dict(g=32.2),
    dict(rest=((42, 52), None), rest_distance=(None, 48.17), departure_angle_deg=(None, 48.4)),
    dict(rest=None, drag_factor=None, separation_speed=(49.25, 46.58), departure_angle_deg=(51.1, 48.4)),
    dict(rest=((42, -52), (-32, 36)), rotation=(40.0, 5.0)),   # five warnings, a reversed approach among them
    dict(approach_angle=(0, 160), crush_angle=None),           # ill-conditioned, Gamma assumed
])
def test_article_example1_continued_colm_fast_path_answers_with_the_general_numbers(extra):
    kw = {k: v for k, v in {**COLM_EXAMPLE1, **extra}.items() if v is not None}
    assert scalar.colm(**kw) is not None
    assert_same(crashcalc.colm(**kw), colm_general(**kw))


def _at(result, path):
    *names, = path.split(".")
    value = result
    for name in names:
        value = value[int(name)] if name.isdigit() else getattr(value, name)
    return float(value)


def test_fig3_colm_sheet_through_the_fast_path():
    """Fig. 3 (Example 1 continued) at its printed precision, from the case file as the case layer prepares it,
    answered by the fast path; Eq. (17) and the PDOF of the text after Fig. 4."""
    kw = example_kwargs("colm_example1_continued.json")
    res = scalar.colm(**kw)
    assert res is not None
    table = {**FIG3, **FIG3_SCI, **COLM_CONTINUED_TEXT}
    bad = [f"{p}: {_at(res, p)!r} vs {t}" for p, t in table.items()
           if "_mph" not in p and not matches_printed(_at(res, p), t)]
    assert not bad
    assert_same(res, colm_general(**kw))


@pytest.mark.parametrize("name", [
    "colm_tree_impact.json",                   # a fixed object
    "colm_example1_travel_segments.json",      # travel over segments
    "colm_rear_end_gatech.json", "colm_rear_end_truck_car.json",   # collinear: assumed e or a known speed
    "colm_barrier_crush_energy.json",          # crush energy (and a fixed object)
])
def test_colm_examples_outside_the_fast_path_fall_back(name):
    kw = example_kwargs(name)
    assert scalar.colm(**kw) is None
    assert_same(crashcalc.colm(**kw), colm_general(**kw))


@pytest.mark.parametrize("name", ["colm_example1.json", "colm_example1_continued.json",
                                  "colm_example1_continued_separation_speed.json"])
def test_colm_examples_inside_the_fast_path_give_the_general_result(name):
    kw = example_kwargs(name)
    assert scalar.colm(**kw) is not None
    assert_same(crashcalc.colm(**kw), colm_general(**kw))


@pytest.mark.parametrize("change", [
    dict(rest=np.array([[42.0, 52.0], [32.0, 36.0]])), dict(drag_factor=(np.array([0.5, 0.6]), 0.7)),
    dict(crush_angle=np.float32(0.0)), dict(approach_angle=(0, 0.5)), dict(approach_angle=(0, 180)),
    dict(approach_angle=(0, 0), restitution=0.2), dict(approach_angle=(0, 0), impact_speed=(None, 0.0)),
    dict(impact_speed=(None, 10.0)), dict(fixed2=np.False_), dict(system="metric"), dict(invalid="warn"),
    dict(rest=((-42, -52), (32, 36))),                         # not closing
    dict(crush=((None, None), (None, None))),
    dict(travel=([{"distance": 48.17, "drag_factor": 0.7}], None)),
])
def test_colm_outside_the_fast_path_falls_back_to_the_general_path(change):
    kw = {**COLM_EXAMPLE1, **change}
    assert scalar.colm(**kw) is None
    assert_same(attempt(crashcalc.colm, kw), attempt(colm_general, kw))


@pytest.mark.parametrize("call", [dict(), dict(unknown=1.0)])
def test_colm_missing_or_unknown_keyword_gets_the_worksheets_own_error(call):
    kw = {**COLM_EXAMPLE1, **call}
    if not call:
        kw.pop("approach_angle")
    got, want = attempt(crashcalc.colm, kw), attempt(colm_general, kw)
    assert isinstance(want, TypeError)
    assert_same(got, want)
