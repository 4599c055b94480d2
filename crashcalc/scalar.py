"""Scalar fast path of the PIM worksheet: one case in plain Python floats.

:func:`crashcalc.planar.pim` broadcasts numpy arrays; on one case most of its time is numpy's fixed
cost per operation (some 300 array operations, result stacking, the non-finite scan of 55 outputs).
:func:`pim` here computes the same equations for one case with Python floats, in the same order of
operations, so its numbers are the general path's (math.sin, math.cos, math.fmod, math.sqrt and the
degree conversions round as numpy's do; arctan2 is numpy's own, whose last bit can differ from
math.atan2), and builds the same :class:`~crashcalc.results.PIMResult`.

It covers what a case usually is: plain numbers (int or float), pairs as tuples or lists, mass or
weight, yaw inertia or radius of gyration, yaw rates, every crush angle, mu, mu as a percent of mu0
or the available friction, a fixed vehicle 2, and the outline check. Anything else returns None and
the caller runs the general path, which then gives the answer, the error or the warning:

* an input that is not a plain number or pair (numpy arrays, 0-d arrays, bools, strings), or any
  input the general path would refuse (out of range, not finite, a missing or doubled choice);
* crush measurements (the CRASH3 crush energy);
* a case that breaks a hard rule (not closing at C, singular, overflow) or has an output that is not
  a finite number or undefined (mu as a percent of mu0 = 0), and a Python arithmetic exception (a
  division by zero that numpy would turn into inf). An undefined direction of travel (a vehicle at
  rest after the impact) is covered, with the general path's ``undefined_value`` warning.

Warnings: their masks are judged here; when one fires, the general check builders are called with
the same values, so the messages are the general path's own.
"""

from __future__ import annotations

import collections
import dataclasses
import math

import numpy as np

from . import checks as ck
from . import geometry
from .results import COLMResult, Energy, Frozen, Impulse, LeverArms, PIMResult, ReadOnlyFlags
from .units import quantity_in, speed_in, standard_gravity

#: as crashcalc.pointmass.DIRECTION_UNDEFINED (imported from there at first use would cost a lookup per call)
DIRECTION_UNDEFINED = {"direction": "a vehicle at rest after the impact has no direction of travel"}

_NUMBER = (float, int)
_PAIR = (tuple, list)
_DEG = math.pi / 180.0          # as numpy's deg2rad
_RAD = 180.0 / math.pi          # as numpy's rad2deg
_PIM_CODES = ("impulse_ratio_beyond_critical", "impulse_ratio_opposite", "energy_gained", "tangential_energy_gain",
              "low_closing_speed", "significant_rotation", "implausible_input", "impact_point_off_outline",
              "crush_energy_mismatch", "crush_force_angle")


def _record(cls, **values):
    """A frozen result record of ``values`` without its generated ``__init__`` (which only sets each field
    through ``object.__setattr__``, some 0.15 us a field): as many values as fields (each named, as the
    property tests check by reading every field). The class may have no ``__post_init__`` but
    :class:`crashcalc.results.Frozen`'s, which this replaces: every array given must be read-only already
    (a view of one read-only array, or a constant of :func:`_constant`; the tests walk every field), and
    the flags are made a :class:`~crashcalc.results.ReadOnlyFlags`."""
    names = _FIELDS.get(cls)
    if names is None:
        if getattr(cls, "__post_init__", Frozen.__post_init__) is not Frozen.__post_init__:
            raise TypeError(f"{cls.__name__} has a __post_init__: build it through its __init__")
        names = _FIELDS[cls] = frozenset(f.name for f in dataclasses.fields(cls))
    if len(values) != len(names):          # (a misspelt name is caught by the tests, which read every field)
        raise TypeError(f"{cls.__name__}: fields {sorted(names ^ values.keys())} missing or unknown")
    flags = values.get("flags")
    if flags is not None:
        frozen = dict.__new__(ReadOnlyFlags)
        dict.update(frozen, flags)         # the masks are numpy bools or read-only constants
        values["flags"] = frozen
    obj = object.__new__(cls)
    obj.__dict__.update(values)
    return obj


def _constant(value) -> np.ndarray:
    """A read-only array a fast-path result may share with every other (``fixed``, a 0-d flag)."""
    arr = np.array(value)
    arr.flags.writeable = False
    return arr


_TRUE0, _FALSE0 = _constant(True), _constant(False)
_FIXED = {False: _constant((False, False)), True: _constant((False, True))}


_FIELDS: dict = {}


def _ratio_flags(mu: float, mu_c: float) -> tuple[bool, bool]:
    """:func:`crashcalc.checks.ratio_flags` on two floats: (beyond, opposite)."""
    a_mu, a_c = abs(mu), abs(mu_c)
    if not a_c >= ck.RATIO_ROUNDOFF:                 # the critical ratio is round-off: not judged
        return False, False
    opposite = _sign(mu) * _sign(mu_c) < 0 and a_mu >= ck.RATIO_ROUNDOFF
    return (not opposite and a_mu > a_c * (1 + ck.RATIO_TOLERANCE) + ck.RATIO_ROUNDOFF), opposite


class _Fallback(Exception):
    """The case is outside what the fast path covers: run the general path."""


def _num(x, low=None, high=None, low_open=False) -> float:
    """A plain finite number within range, as float; otherwise :class:`_Fallback`."""
    t = type(x)
    if t is not float:
        if t is bool or not isinstance(x, _NUMBER):          # np.float64 is a float; bools, arrays are not
            raise _Fallback
        x = float(x)
    if not math.isfinite(x) or (low is not None and (x <= low if low_open else x < low)) or \
            (high is not None and x > high):
        raise _Fallback
    return x


def _two(x):
    if not isinstance(x, _PAIR) or len(x) != 2:
        raise _Fallback
    return x


def _nums(x, low=None, high=None, low_open=False) -> tuple[float, float]:
    if (type(x) is tuple or type(x) is list) and len(x) == 2:          # the common case, checked inline
        a, b = x
        if type(a) is float and type(b) is float and math.isfinite(a) and math.isfinite(b) \
                and (low is None or ((a > low and b > low) if low_open else (a >= low and b >= low))) \
                and (high is None or (a <= high and b <= high)):
            return a, b
    a, b = _two(x)
    return _num(a, low, high, low_open), _num(b, low, high, low_open)


def _first_of_fixed(x, **limits) -> float:
    """Vehicle 1's entry of a pair whose vehicle 2 (a fixed object) entry must be None."""
    a, b = _two(x)
    if b is not None:
        raise _Fallback
    return _num(a, **limits)


def _vehicle(x, fixed2, default2, low=None) -> tuple[float, float]:
    if not fixed2:
        return _nums(x, low)
    a, b = _two(x)
    return _num(a, low), (default2 if b is None else _num(b, low))


def sincosd(a: float) -> tuple[float, float]:
    """(:func:`crashcalc.geometry.sind`, :func:`crashcalc.geometry.cosd`) of one float, reduced once:
    fmod(a, 360) is a itself when |a| < 360."""
    if not -360.0 < a < 360.0:
        a = math.fmod(a, 360.0)
    b = abs(a)
    return (0.0 if a == 0.0 or b == 180.0 else math.sin(a * _DEG)), \
        (0.0 if b == 90.0 or b == 270.0 else math.cos(b * _DEG))


def _atan2_deg(y: float, x: float) -> float:
    return float(np.arctan2(y, x)) * _RAD


def _atan2_deg3(y0: float, x0: float, y1: float, x1: float, y2: float, x2: float) -> tuple[float, float, float]:
    """Three :func:`_atan2_deg` in one numpy call (numpy's per-call cost is most of one)."""
    a, b, c = np.arctan2((y0, y1, y2), (x0, x1, x2)).tolist()
    return a * _RAD, b * _RAD, c * _RAD


def _finite(values: tuple) -> bool:
    """Every value finite: their sum is, unless finite values overflow it (then each is checked)."""
    return math.isfinite(sum(values)) or all(map(math.isfinite, values))


def _sign(x: float) -> float:
    return 1.0 if x > 0 else -1.0 if x < 0 else 0.0


def _inputs(mass, weight, yaw_inertia, radius_of_gyration, g, fixed2, system):
    if (mass is None) == (weight is None) or (yaw_inertia is None) == (radius_of_gyration is None):
        raise _Fallback
    g = standard_gravity(system) if g is None else _num(g, low=0, low_open=True)
    if fixed2:
        m1 = _first_of_fixed(mass if mass is not None else weight, low=0, low_open=True)
        m1, m2 = (m1 if mass is not None else m1 / g), math.inf
        x1 = _first_of_fixed(yaw_inertia if yaw_inertia is not None else radius_of_gyration, low=0, low_open=True)
        return g, m1, m2, (x1 if yaw_inertia is not None else m1 * x1 * x1), math.inf
    m1, m2 = _nums(mass if mass is not None else weight, low=0, low_open=True)
    if mass is None:
        m1, m2 = m1 / g, m2 / g
    x1, x2 = _nums(yaw_inertia if yaw_inertia is not None else radius_of_gyration, low=0, low_open=True)
    I1, I2 = (x1, x2) if yaw_inertia is not None else (m1 * x1 * x1, m2 * x2 * x2)
    return g, m1, m2, I1, I2


def _ratio(impulse_ratio, impulse_ratio_pct, available_friction):
    given = [k for k, v in (("impulse_ratio", impulse_ratio), ("impulse_ratio_pct", impulse_ratio_pct),
                            ("available_friction", available_friction)) if v is not None]
    if len(given) > 1:
        raise _Fallback
    if available_friction is not None:
        return "available_friction", _num(available_friction, low=0)
    if impulse_ratio is not None:
        return "impulse_ratio", _num(impulse_ratio)
    return "impulse_ratio_pct", 100.0 if impulse_ratio_pct is None else _num(impulse_ratio_pct)


def _outline(points, length, width, fixed2):
    """Per vehicle, (offset, fwd, lat, L, W) where the outline check applies, the mask, or None."""
    lengths = (None, None) if length is None else _two(length)
    widths = (None, None) if width is None else _two(width)
    fired = False
    for k, (fwd, lat) in enumerate(points):
        L, W = lengths[k], widths[k]
        if L is None or W is None or (fixed2 and k == 1):
            continue
        L, W = _num(L, low=0, low_open=True), _num(W, low=0, low_open=True)
        dx, dy = abs(fwd) - L / 2.0, abs(lat) - W / 2.0
        ox, oy = max(dx, 0.0), max(dy, 0.0)
        off = math.sqrt(ox * ox + oy * oy) if (dx > 0 or dy > 0) else max(dx, dy)
        fired = fired or off > ck.OUTLINE_OUTSIDE_SHARE * W or off < -ck.OUTLINE_INSIDE_SHARE * W
    return fired


_MISSING = object()


def pim(*, heading=_MISSING, impact_distance=_MISSING, impact_angle=_MISSING, velocity=_MISSING,
        restitution=_MISSING, mass=None, weight=None, yaw_inertia=None, radius_of_gyration=None, yaw_rate=(0.0, 0.0),
        impulse_ratio=None, impulse_ratio_pct=None, available_friction=None, fixed2=False, length=None, width=None,
        crush=None, crush_angle=0.0, g=None, system="SI", invalid="raise"):
    """:func:`crashcalc.planar.pim` on one case of plain numbers (its keywords and defaults), or None: then
    run the general path."""
    if crush is not None or type(system) is not str or system not in ("SI", "US") or type(invalid) is not str \
            or invalid not in ("raise", "mask") or type(fixed2) is not bool or heading is _MISSING \
            or impact_distance is _MISSING or impact_angle is _MISSING or velocity is _MISSING \
            or restitution is _MISSING:
        return None
    try:
        return _solve(heading, impact_distance, impact_angle, velocity, restitution, mass, weight, yaw_inertia,
                      radius_of_gyration, yaw_rate, impulse_ratio, impulse_ratio_pct, available_friction, fixed2,
                      length, width, crush_angle, g, system)
    except (_Fallback, ZeroDivisionError, OverflowError, ValueError, TypeError):
        return None


def _solve(heading, impact_distance, impact_angle, velocity, restitution, mass, weight, yaw_inertia,
           radius_of_gyration, yaw_rate, impulse_ratio, impulse_ratio_pct, available_friction, fixed2, length,
           width, crush_angle, g, system):
    g, m1, m2, I1, I2 = _inputs(mass, weight, yaw_inertia, radius_of_gyration, g, fixed2, system)
    gam = _num(crush_angle)
    h1, h2 = _vehicle(heading, fixed2, gam + 180.0)
    d1, d2 = _vehicle(impact_distance, fixed2, 0.0, low=0)
    phi1, phi2 = _vehicle(impact_angle, fixed2, 0.0)
    if fixed2:
        v1x, v1y = _nums(_first_of_fixed_vector(velocity))
        v2x = v2y = 0.0
        y1, y2 = _two(yaw_rate)
        w1d = _num(y1)
        if y2 is not None and _num(y2) != 0:
            raise _Fallback
        w2d = 0.0
    else:
        p1, p2 = _two(velocity)
        (v1x, v1y), (v2x, v2y) = _nums(p1), _nums(p2)
        w1d, w2d = _nums(yaw_rate)
    e = _num(restitution, low=0, high=1)
    kind, value = _ratio(impulse_ratio, impulse_ratio_pct, available_friction)
    w1, w2 = w1d * _DEG, w2d * _DEG

    a1, a2 = h1 + phi1 - gam, h2 + phi2 - gam                                 # lever arms (Appendix B)
    s1, c1 = sincosd(a1)
    s2, c2 = sincosd(a2)
    d_c, d_d = -(d1 * s1), -(d1 * c1)
    d_a, d_b = d2 * s2, d2 * c2
    if fixed2:                                                                # m2, I2 -> infinity
        mbar = m1
        A, B, C = 1.0 + m1 * d_c * d_c / I1, m1 * d_c * d_d / I1, m1 * d_d * d_d / I1
    else:
        mbar = m1 * m2 / (m1 + m2)                                            # Eq. (13)
        A = 1.0 + mbar * (d_c * d_c / I1 + d_a * d_a / I2)
        B = mbar * (d_c * d_d / I1 + d_a * d_b / I2)
        C = mbar * (d_d * d_d / I1 + d_b * d_b / I2)
    D = 1.0 + C
    s, c = sincosd(gam)
    sp1, sp2 = math.sqrt(v1x * v1x + v1y * v1y), math.sqrt(v2x * v2x + v2y * v2y)
    v1n, v1t = v1x * c + v1y * s, -v1x * s + v1y * c
    v2n, v2t = v2x * c + v2y * s, -v2x * s + v2y * c
    v_rn = (v2n - d_a * w2) - (v1n + d_c * w1)                                # Eq. (32), corrected
    v_rt = (v2t + d_b * w2) - (v1t - d_d * w1)
    r = v_rt / v_rn
    mu0 = (r * A + (1.0 + e) * B) / ((1.0 + e) * (1.0 + C) + r * B)           # Appendix B
    sliding = None
    judged = abs(mu0) >= ck.RATIO_ROUNDOFF                 # else mu as % of mu0 is undefined: NaN falls back
    if kind == "available_friction":
        mu, sliding = _sign(mu0) * min(abs(mu0), value), abs(mu0) > value
        pct = 100.0 * mu / mu0 if judged else math.nan
    elif kind == "impulse_ratio":
        mu = value
        pct = 100.0 * mu / mu0 if judged else math.nan
    else:
        pct = value
        mu = pct / 100.0 * mu0
    q = 1.0 / (A - mu * B)
    if not (math.isfinite(v_rn) and math.isfinite(v_rt) and math.isfinite(mu0) and math.isfinite(mu)):
        raise _Fallback                                                       # non_finite / singular
    if not v_rn < -ck.CLOSING_EPS * ((abs(v_rn) + abs(v_rt)) + (abs(sp1) + abs(sp2))) or not q > 0:
        raise _Fallback                                                       # not_closing / singular

    Pn = mbar * (1.0 + e) * v_rn * q
    Pt = mu * Pn                                                              # Eq. (25)
    V1n, V1t = v1n + Pn / m1, v1t + Pt / m1                                   # Eq. (26)-(27)
    W1 = w1 + (d_c * Pn - d_d * Pt) / I1                                      # Eq. (30)
    if fixed2:
        V2n = V2t = W2 = 0.0
    else:
        V2n, V2t = v2n - Pn / m2, v2t - Pt / m2                               # Eq. (28)-(29)
        W2 = w2 + (d_a * Pn - d_b * Pt) / I2                                  # Eq. (31)
    V1x, V1y = V1n * c - V1t * s, V1n * s + V1t * c
    V2x, V2y = V2n * c - V2t * s, V2n * s + V2t * c
    px, py = Pn * c - Pt * s, Pn * s + Pt * c
    pmag = math.sqrt(px * px + py * py)
    alpha, dir1, dir2 = _atan2_deg3(py, px, V1y, V1x, V2y, V2x)
    if V1x == 0 and V1y == 0:                   # a vehicle at rest after impact: no direction of travel
        dir1 = math.nan
    if fixed2 or (V2x == 0 and V2y == 0):
        dir2 = math.nan
    ke0_1 = 0.5 * m1 * (v1x * v1x + v1y * v1y) + 0.5 * I1 * w1 * w1
    if fixed2:
        t0 = ke0_1
        rot_f = 0.5 * I1 * W1 * W1
        t1 = (0.5 * m1 * (V1x * V1x + V1y * V1y) + 0.0) + rot_f
    else:
        t0 = ke0_1 + (0.5 * m2 * (v2x * v2x + v2y * v2y) + 0.5 * I2 * w2 * w2)
        rot_f = 0.5 * I1 * W1 * W1 + 0.5 * I2 * W2 * W2
        t1 = ((0.5 * m1 * (V1x * V1x + V1y * V1y) + 0.0) + (0.5 * m2 * (V2x * V2x + V2y * V2y) + 0.0)) + rot_f
    loss = t0 - t1
    total = Pn * v_rn + Pt * v_rt - (A * Pn * Pn + D * Pt * Pt - 2.0 * B * Pn * Pt) / (2.0 * mbar)
    base = v_rn * Pn - A * Pn * Pn / (2.0 * mbar)                             # energy_split
    cross = B * Pn * Pt / mbar
    normal = base + 0.5 * cross
    lo, hi = min(base, base + cross), max(base, base + cross)
    tangential = total - normal
    dv1, dv2 = pmag / m1, (0.0 if fixed2 else pmag / m2)
    pd1 = (h1 + 180.0 - alpha + 180.0) % 360.0 - 180.0                        # pdof
    pd2 = (h2 + 180.0 - (alpha + 180.0) + 180.0) % 360.0 - 180.0
    rot_share = rot_f / t1 if t1 != 0 else math.nan     # t1 = 0: both at rest, no yaw (0/0, as numpy)
    s1, c1 = sincosd(phi1)
    s2, c2 = sincosd(phi2)
    fwd1, lat1, fwd2, lat2 = d1 * c1, d1 * s1, d2 * c2, d2 * s2
    d_e, d_f = d_c - mu * d_d, d_a - mu * d_b
    W1d, W2d = W1 * _RAD, W2 * _RAD
    c_init = (v1n + d_c * w1, v1t - d_d * w1, v2n - d_a * w2, v2t + d_b * w2)      # v_C = v + w x r, n-t
    c_final = (V1n + d_c * W1, V1t - d_d * W1, V2n - d_a * W2, V2t + d_b * W2)
    Sp1, Sp2 = math.sqrt(V1x * V1x + V1y * V1y), math.sqrt(V2x * V2x + V2y * V2y)
    loss_pct, normal_pct, tangential_pct = 100.0 * loss / t0, 100.0 * normal / t0, 100.0 * tangential / t0
    edr1, edr2 = dv1 * math.cos(pd1 * _DEG), dv2 * math.cos(pd2 * _DEG)                # Eq. (33)
    out = (m1, I1, I1 / m1, h1, h2, d1, d2, phi1, phi2, fwd1, lat1, fwd2, lat2, gam, mbar, d_a, d_b, d_c, d_d, d_e,
           d_f, A, B, C, D, q, v_rn, v_rt, r, e, mu0, mu, pct, v1n, v1t, v2n, v2t, *c_init, V1x, V1y, V2x, V2y, V1n,
           V1t, V2n, V2t, *c_final, W1d, W2d, W1d - w1d, W2d - w2d, px, py, Pn, Pt, pmag, alpha, t0, t1, loss,
           loss_pct, normal, tangential, normal_pct, tangential_pct, lo, hi, total - hi, total - lo, rot_f, dv1, dv2,
           pd1, pd2, edr1, edr2, sp1, sp2, Sp1, Sp2)
    undefined = math.isnan(dir1) or (not fixed2 and math.isnan(dir2))      # a vehicle at rest after impact
    if not _finite(out) or not (fixed2 or all(map(math.isfinite, (m2, I2, I2 / m2)))):
        raise _Fallback                                                       # non_finite / undefined_value
    # warnings (the masks of planar._pim_checks and its helpers, judged on floats)
    beyond, opposite = _ratio_flags(mu, mu0)
    slow, vmax, mlo, mhi = _limits(system)
    fired = (beyond, opposite, loss < -ck.ROUNDOFF * abs(t0), tangential < -ck.ROUNDOFF * abs(t0),
             math.sqrt(v_rn * v_rn + v_rt * v_rt) < slow,
             rot_share > ck.ROTATION_ENERGY_SHARE,
             abs(sp1) > vmax or abs(sp2) > vmax or m1 < mlo or m1 > mhi or (not fixed2 and (m2 < mlo or m2 > mhi)),
             _outline(((fwd1, lat1), (fwd2, lat2)), length, width, fixed2))
    if any(fired):
        warnings, flags = _general_warnings(_PimValues(
            mu, mu0, r, loss, tangential, t0, v_rn, v_rt, system, rot_share, W1, W2, m1, m2, fixed2, sp1, sp2,
            fwd1, lat1, fwd2, lat2, length, width), fired)
    else:
        warnings, flags = (), _NO_PIM_FLAGS.copy()
    flags["undefined_value"] = _TRUE0 if undefined else _FALSE0
    if undefined:                   # as results.finite_outputs names it
        warnings += (ck.PhysicalWarning("undefined_value", f"direction is undefined (0/0) for this case: "
                                        f"{DIRECTION_UNDEFINED['direction']}. It is shown as n/a.", 1),)
    # the pair and 2 x 2 fields as views of one array (one numpy call instead of 27; the views do not overlap),
    # read-only as every result's arrays (crashcalc.results.Frozen)
    a = np.array((m1, m2, I1, I2, I1 / m1, math.nan if fixed2 else I2 / m2, h1, h2, d1, d2, phi1, phi2,   # 0-11
                  fwd1, lat1, fwd2, lat2, v_rn, v_rt, v1x, v1y, v2x, v2y, v1n, v1t, v2n, v2t, *c_init,    # 12-29
                  sp1, sp2, w1d, w2d, V1x, V1y, V2x, V2y, V1n, V1t, V2n, V2t, *c_final, Sp1, Sp2,         # 30-47
                  dir1, dir2, W1d, W2d, W1d - w1d, W2d - w2d, lo, hi, total - hi, total - lo,             # 48-57
                  dv1, dv2, pd1, pd2, edr1, edr2))                                                    # 58-63
    a.flags.writeable = False
    f64, two = np.float64, (2, 2)
    return _record(
        PIMResult,
        system=system, mass=a[0:2], yaw_inertia=a[2:4], radius_of_gyration_squared=a[4:6], heading=a[6:8],
        impact_distance=a[8:10], impact_angle=a[10:12], impact_point=a[12:16].reshape(two),
        crush_angle=f64(gam), reduced_mass=f64(mbar),
        lever_arms=_record(LeverArms, a=f64(d_a), b=f64(d_b), c=f64(d_c), d=f64(d_d), e=f64(d_e), f=f64(d_f)),
        A=f64(A), B=f64(B), C=f64(C), D=f64(D), q=f64(q), closing_velocity=a[16:18],
        velocity_ratio=f64(r), restitution=f64(e), critical_impulse_ratio=f64(mu0), impulse_ratio=f64(mu),
        impulse_ratio_pct=f64(pct), initial_velocity=a[18:22].reshape(two), initial_velocity_nt=a[22:26].reshape(two),
        initial_velocity_c_nt=a[26:30].reshape(two), initial_speed=a[30:32], initial_yaw_rate=a[32:34],
        velocity=a[34:38].reshape(two), velocity_nt=a[38:42].reshape(two), velocity_c_nt=a[42:46].reshape(two),
        speed=a[46:48], direction=a[48:50], yaw_rate=a[50:52], delta_yaw_rate=a[52:54],
        impulse=_record(Impulse, x=f64(px), y=f64(py), n=f64(Pn), t=f64(Pt), magnitude=f64(pmag),
                        direction=f64(alpha)),
        energy=_record(Energy, initial=f64(t0), final=f64(t1), loss=f64(loss), loss_pct=f64(loss_pct),
                       loss_eq12=None, normal=f64(normal), tangential=f64(tangential), normal_pct=f64(normal_pct),
                       tangential_pct=f64(tangential_pct), normal_range=a[54:56], tangential_range=a[56:58],
                       rotational_final=f64(rot_f)),
        delta_v=a[58:60], pdof=a[60:62], edr_delta_v=a[62:64],
        crush_energy=None, energy_equivalent_speed=None, fixed=_FIXED[fixed2],
        available_friction=None if sliding is None else f64(value),
        sliding=None if sliding is None else np.bool_(sliding),
        valid=np.True_, warnings=warnings, flags=flags,
        not_applicable=("mass.1", "yaw_inertia.1", "radius_of_gyration_squared.1", "direction.1") if fixed2 else (),
    )


def _first_of_fixed_vector(velocity):
    a, b = _two(velocity)
    if b is not None:
        raise _Fallback
    return a


def _builders():
    """The general check builders by code (imported on first use: planar imports this module)."""
    if not _BUILDERS:
        from .planar import outline_check, rotation_check, tangential_check
        from .pointmass import energy_gain_check, low_speed_check, plausibility_check, ratio_checks
        _BUILDERS.update({
            "impulse_ratio_beyond_critical": lambda v: ratio_checks(v.mu, v.mu0, "μ0")[0],
            "impulse_ratio_opposite": lambda v: ratio_checks(v.mu, v.mu0, "μ0")[1],
            "energy_gained": lambda v: energy_gain_check(v.loss, v.t0),
            "tangential_energy_gain": lambda v: tangential_check(v.tangential, v.t0, v.r, v.mu),
            "low_closing_speed": lambda v: low_speed_check(v.v_rn, v.system, " at C", v.v_rt),
            "significant_rotation": lambda v: rotation_check(v.rot_share, v.W1, v.W2),
            "implausible_input": lambda v: plausibility_check(
                v.system, (v.m1, None if v.fixed2 else v.m2), (v.sp1, v.sp2), "initial speed"),
            "impact_point_off_outline": lambda v: outline_check(
                ((v.fwd1, v.lat1), (v.fwd2, v.lat2)), v.length, v.width, v.fixed2, v.system),
        })
    return _BUILDERS


_BUILDERS: dict = {}


#: The values a PIM check builder reads (a named tuple costs a third of a dict of them).
_PimValues = collections.namedtuple("_PimValues", "mu mu0 r loss tangential t0 v_rn v_rt system rot_share W1 W2 m1 m2 "
                                    "fixed2 sp1 sp2 fwd1 lat1 fwd2 lat2 length width")
_NO_PIM_FLAGS = dict.fromkeys(_PIM_CODES, np.False_)


def _general_warnings(v: _PimValues, fired: tuple):
    """The warnings and flags of a case where a check fires (``fired``: per code of ``_PIM_CODES``), each
    message written by the general check builder given the fast path's values ``v`` (as
    :func:`crashcalc.checks.collect` writes them for one case)."""
    builders = _builders()
    warnings, flags = [], _NO_PIM_FLAGS.copy()
    with np.errstate(all="ignore"):
        for code, hit in zip(_PIM_CODES, fired):
            if hit:
                chk = builders[code](v)
                if not bool(chk.mask):         # the float mask and the general one disagree: never expected
                    raise _Fallback
                warnings.append(ck.PhysicalWarning(code, chk.single(()), 1))
                flags[code] = np.True_
    return tuple(warnings), flags



# ---------------------------------------------------------- point-mass impact --

_IMPACT_CODES = ("impulse_ratio_beyond_critical", "impulse_ratio_opposite", "energy_gained", "low_closing_speed",
                 "implausible_input")


def impact(*, velocity=_MISSING, restitution=_MISSING, mass=None, weight=None, impulse_ratio=None,
           impulse_ratio_pct=None, heading=None, crush_angle=0.0, g=None, system="SI", invalid="raise"):
    """:func:`crashcalc.pointmass.impact` on one case of plain numbers (its keywords and defaults), or None:
    then run the general path. Covers every input form of that worksheet; falls back as :func:`pim`."""
    if type(system) is not str or system not in ("SI", "US") or type(invalid) is not str \
            or invalid not in ("raise", "mask") or velocity is _MISSING or restitution is _MISSING:
        return None
    try:
        return _impact(velocity, restitution, mass, weight, impulse_ratio, impulse_ratio_pct, heading, crush_angle,
                       g, system)
    except (_Fallback, ZeroDivisionError, OverflowError, ValueError, TypeError):
        return None


def _impact(velocity, restitution, mass, weight, impulse_ratio, impulse_ratio_pct, heading, crush_angle, g, system):
    from .results import PointMassImpactResult
    if (mass is None) == (weight is None) or (impulse_ratio is not None and impulse_ratio_pct is not None):
        raise _Fallback
    g = standard_gravity(system) if g is None else _num(g, low=0, low_open=True)
    m1, m2 = _nums(mass if mass is not None else weight, low=0, low_open=True)
    if mass is None:
        m1, m2 = m1 / g, m2 / g
    p1, p2 = _two(velocity)
    (v1x, v1y), (v2x, v2y) = _nums(p1), _nums(p2)
    e = _num(restitution, low=0, high=1)
    gam = _num(crush_angle)
    h1, h2 = (_atan2_deg(v1y, v1x), _atan2_deg(v2y, v2x)) if heading is None else _nums(heading)
    ratio = _num(impulse_ratio) if impulse_ratio is not None else \
        (100.0 if impulse_ratio_pct is None else _num(impulse_ratio_pct))
    s, c = sincosd(gam)
    sp1, sp2 = math.sqrt(v1x * v1x + v1y * v1y), math.sqrt(v2x * v2x + v2y * v2y)
    v1n, v1t = v1x * c + v1y * s, -v1x * s + v1y * c
    v2n, v2t = v2x * c + v2y * s, -v2x * s + v2y * c
    v_rn, v_rt = v2n - v1n, v2t - v1t
    r = v_rt / v_rn
    mu_c = r / (1.0 + e)                                                      # critical_point_mass_ratio
    if not (math.isfinite(v_rn) and math.isfinite(v_rt)) or \
            not v_rn < -ck.CLOSING_EPS * ((abs(v_rn) + abs(v_rt)) + (abs(sp1) + abs(sp2))):
        raise _Fallback                                                       # non_finite / not_closing
    mu = ratio if impulse_ratio is not None else ratio / 100.0 * mu_c
    mbar = m1 * m2 / (m1 + m2)                                                # Eq. (13)
    pn = mbar * (1.0 + e) * v_rn
    pt = mu * pn
    V1n, V1t = v1n + pn / m1, v1t + pt / m1
    V2n, V2t = v2n - pn / m2, v2t - pt / m2
    V1x, V1y = V1n * c - V1t * s, V1n * s + V1t * c
    V2x, V2y = V2n * c - V2t * s, V2n * s + V2t * c
    px, py = pn * c - pt * s, pn * s + pt * c
    pmag, alpha = math.sqrt(px * px + py * py), _atan2_deg(py, px)
    t0 = (0.5 * m1 * (v1x * v1x + v1y * v1y) + 0.0) + (0.5 * m2 * (v2x * v2x + v2y * v2y) + 0.0)
    t1 = (0.5 * m1 * (V1x * V1x + V1y * V1y) + 0.0) + (0.5 * m2 * (V2x * V2x + V2y * V2y) + 0.0)
    loss = t0 - t1
    pct = 100.0 * loss / t0
    dv1, dv2 = pmag / m1, pmag / m2
    pd1 = (h1 + 180.0 - alpha + 180.0) % 360.0 - 180.0                        # pdof
    pd2 = (h2 + 180.0 - (alpha + 180.0) + 180.0) % 360.0 - 180.0
    edr1, edr2 = dv1 * math.cos(pd1 * _DEG), dv2 * math.cos(pd2 * _DEG)      # Eq. (33)
    Sp1, Sp2 = math.sqrt(V1x * V1x + V1y * V1y), math.sqrt(V2x * V2x + V2y * V2y)
    dir1 = _atan2_deg(V1y, V1x) if (V1x != 0 or V1y != 0) else math.nan
    dir2 = _atan2_deg(V2y, V2x) if (V2x != 0 or V2y != 0) else math.nan
    out = (m1, m2, gam, h1, h2, v1x, v1y, v2x, v2y, v1n, v1t, v2n, v2t, sp1, sp2, v_rn, v_rt, r, mbar, e, mu_c, mu,
           V1x, V1y, V2x, V2y, V1n, V1t, V2n, V2t, Sp1, Sp2, px, py, pn, pt, pmag, alpha, t0, t1, loss, pct, dv1, dv2,
           pd1, pd2, edr1, edr2)
    if not _finite(out):
        raise _Fallback                                                       # non_finite
    undefined = math.isnan(dir1) or math.isnan(dir2)
    beyond, opposite = _ratio_flags(mu, mu_c)
    vmax = speed_in(system, ck.PLAUSIBLE_SPEED_MPH, "mph")
    mlo, mhi = (quantity_in(system, "mass", w, "lb") for w in ck.PLAUSIBLE_WEIGHT_LB)
    fired = (beyond, opposite, loss < -ck.ROUNDOFF * abs(t0),
             math.sqrt(v_rn * v_rn + v_rt * v_rt) < speed_in(system, 20.0, "mph"),
             abs(sp1) > vmax or abs(sp2) > vmax or m1 < mlo or m1 > mhi or m2 < mlo or m2 > mhi)
    warnings, flags = (), dict.fromkeys(_IMPACT_CODES, np.False_)
    if any(fired):
        warnings, flags = _impact_warnings(dict(mu=mu, mu_c=mu_c, loss=loss, t0=t0, v_rn=v_rn, v_rt=v_rt,
                                                system=system, m1=m1, m2=m2, sp1=sp1, sp2=sp2), fired)
    flags["undefined_value"] = _TRUE0 if undefined else _FALSE0
    if undefined:
        warnings += (ck.PhysicalWarning("undefined_value", f"direction is undefined (0/0) for this case: "
                                        f"{DIRECTION_UNDEFINED['direction']}. It is shown as n/a.", 1),)
    # the pair and 2 x 2 fields as views of one read-only array (as pim's)
    a = np.array((m1, m2, h1, h2, v1x, v1y, v2x, v2y, v1n, v1t, v2n, v2t, sp1, sp2, v_rn, v_rt,        # 0-15
                  V1x, V1y, V2x, V2y, V1n, V1t, V2n, V2t, Sp1, Sp2, dir1, dir2, dv1, dv2, pd1, pd2,    # 16-31
                  edr1, edr2))                                                                        # 32-33
    a.flags.writeable = False
    f64, two = np.float64, (2, 2)
    return _record(
        PointMassImpactResult,
        system=system, mass=a[0:2], crush_angle=f64(gam), heading=a[2:4],
        initial_velocity=a[4:8].reshape(two), initial_velocity_nt=a[8:12].reshape(two),
        initial_speed=a[12:14], closing_velocity=a[14:16], velocity_ratio=f64(r),
        reduced_mass=f64(mbar), restitution=f64(e), critical_impulse_ratio=f64(mu_c), impulse_ratio=f64(mu),
        velocity=a[16:20].reshape(two), velocity_nt=a[20:24].reshape(two), speed=a[24:26],
        direction=a[26:28],
        impulse=_record(Impulse, x=f64(px), y=f64(py), n=f64(pn), t=f64(pt), magnitude=f64(pmag),
                        direction=f64(alpha)),
        energy=_record(Energy, initial=f64(t0), final=f64(t1), loss=f64(loss), loss_pct=f64(pct), loss_eq12=None,
                       normal=None, tangential=None, normal_pct=None, tangential_pct=None, normal_range=None,
                       tangential_range=None, rotational_final=None),
        delta_v=a[28:30], pdof=a[30:32], edr_delta_v=a[32:34],
        valid=np.True_, warnings=warnings, flags=flags, not_applicable=(),
    )


def _impact_warnings(v: dict, fired: tuple):
    """As :func:`_general_warnings`, for the point-mass impact's checks (``_IMPACT_CODES``)."""
    from .pointmass import energy_gain_check, low_speed_check, plausibility_check, ratio_checks
    builders = {
        "impulse_ratio_beyond_critical": lambda: ratio_checks(v["mu"], v["mu_c"])[0],
        "impulse_ratio_opposite": lambda: ratio_checks(v["mu"], v["mu_c"])[1],
        "energy_gained": lambda: energy_gain_check(v["loss"], v["t0"]),
        "low_closing_speed": lambda: low_speed_check(v["v_rn"], v["system"], "", v["v_rt"]),
        "implausible_input": lambda: plausibility_check(v["system"], (v["m1"], v["m2"]), (v["sp1"], v["sp2"]),
                                                        "initial speed"),
    }
    warnings, flags = [], dict.fromkeys(_IMPACT_CODES, np.False_)
    with np.errstate(all="ignore"):
        for code, hit in zip(_IMPACT_CODES, fired):
            if hit:
                chk = builders[code]()
                if not bool(chk.mask):
                    raise _Fallback
                warnings.append(ck.PhysicalWarning(code, chk.single(()), 1))
                flags[code] = np.True_
    return tuple(warnings), flags


# ------------------------------------------------------------------- COLM --

_COLM_CODES = ("negative_restitution", "restitution_above_one", "impulse_ratio_beyond_critical",
               "impulse_ratio_opposite", "energy_gained", "low_closing_speed", "ill_conditioned", "reversed_approach",
               "significant_rotation", "implausible_input", "crush_angle_assumed", "lateral_momentum",
               "crush_energy_mismatch", "crush_force_angle")
_PARALLEL = float(np.sin(np.deg2rad(ck.PARALLEL_LIMIT_DEG)))      # as pointmass._two_vehicle_solution judges it


def colm(*, approach_angle=_MISSING, mass=None, weight=None, drag_factor=None, rest=None, rest_distance=None,
         departure_angle_deg=None, separation_speed=None, travel=None, impact_speed=None, restitution=None,
         fixed2=False, heading=None, rotation=None, crush=None, crush_angle=None, g=None, system="SI",
         invalid="raise"):
    """:func:`crashcalc.pointmass.colm` on one case of plain numbers (its keywords and defaults), or None: then
    run the general path.

    Covers two vehicles whose approach directions are more than 1 deg from parallel (the article's way in:
    momentum gives both impact speeds): mass or weight, g given or not, each vehicle's separation as
    ``rest`` (x, y), ``rest_distance`` with ``departure_angle_deg``, or ``separation_speed`` with
    ``departure_angle_deg``; headings (an entry None: the approach angle), rotation, crush_angle given or
    not, restitution given (then unused, as the general path ignores it there). Falls back (None) on a
    fixed object, travel segments, a known impact speed, a collinear (parallel) approach, crush, any input
    that is not a plain number or pair, and as :func:`pim` on anything the general path refuses or whose
    outputs are not all finite."""
    if crush is not None or fixed2 is not False or type(system) is not str or system not in ("SI", "US") \
            or type(invalid) is not str or invalid not in ("raise", "mask") or approach_angle is _MISSING:
        return None
    try:
        return _colm(approach_angle, mass, weight, drag_factor, rest, rest_distance, departure_angle_deg,
                     separation_speed, travel, impact_speed, restitution, heading, rotation, crush_angle, g, system)
    except (_Fallback, ZeroDivisionError, OverflowError, ValueError, TypeError):
        return None


def _opt(x):
    """A per-vehicle input whose parts may be None, (None, None) for none at all (as pointmass.optional_pair)."""
    return (None, None) if x is None else _two(x)


def _colm_separation(k, g, drag_factor, rest, rest_distance, departure, separation_speed):
    """Vehicle k's (V, phi, d, f) as pointmass._separation finds it (the inputs as :func:`_opt` pairs), or
    :class:`_Fallback`."""
    forms = (rest[k], rest_distance[k], separation_speed[k])
    if (forms[0] is None) + (forms[1] is None) + (forms[2] is None) != 2:
        raise _Fallback                                                       # none or several forms
    f, phi = drag_factor[k], departure[k]
    if forms[2] is not None:
        if f is not None or phi is None:
            raise _Fallback
        return _num(forms[2], low=0), _num(phi), math.nan, math.nan
    if f is None:
        raise _Fallback
    f = _num(f, low=0, high=2, low_open=True)
    if forms[0] is not None:
        if phi is not None:
            raise _Fallback
        x, y = _nums(forms[0])
        d = math.sqrt(x * x + y * y)                                          # Eq. (1)-(2)
        return math.sqrt(2.0 * g * f * d), _atan2_deg(y, x), d, f            # Eq. (3)-(4)
    if phi is None:
        raise _Fallback
    phi = _num(phi)
    d = _num(forms[1], low=0)
    return math.sqrt(2.0 * g * f * d), phi, d, f                             # Eq. (3)-(4)


def _limits(system):
    """(20 mph, the plausible speed, the plausible masses) in ``system``'s units, as the checks convert them."""
    got = _LIMITS.get(system)
    if got is None:
        got = _LIMITS[system] = (speed_in(system, 20.0, "mph"), speed_in(system, ck.PLAUSIBLE_SPEED_MPH, "mph"),
                                 *(quantity_in(system, "mass", w, "lb") for w in ck.PLAUSIBLE_WEIGHT_LB))
    return got


_LIMITS: dict = {}


def _colm(approach_angle, mass, weight, drag_factor, rest, rest_distance, departure, separation_speed, travel,
          impact_speed, restitution, heading, rotation, crush_angle, g, system):
    if (mass is None) == (weight is None) or any(x is not None for x in (*_opt(travel), *_opt(impact_speed))):
        raise _Fallback                                   # travel segments, a known speed: general path
    g = standard_gravity(system) if g is None else _num(g, low=0, low_open=True)
    m1, m2 = _nums(mass if mass is not None else weight, low=0, low_open=True)
    if mass is None:
        m1, m2 = m1 / g, m2 / g
    th1, th2 = _nums(approach_angle)
    sep = (_opt(drag_factor), _opt(rest), _opt(rest_distance), _opt(departure), _opt(separation_speed))
    V1, phi1, d1, f1 = _colm_separation(0, g, *sep)
    V2, phi2, d2, f2 = _colm_separation(1, g, *sep)
    if restitution is not None:
        _num(restitution, low=0, high=1)                                      # checked, then unused (not collinear)
    gam_given = crush_angle is not None
    gam = _num(crush_angle) if gam_given else 0.0
    rot1, rot2 = (0.0, 0.0) if rotation is None else _nums(rotation)
    h1, h2 = (th1, th2) if heading is None else _two(heading)
    h1, h2 = th1 if h1 is None else _num(h1), th2 if h2 is None else _num(h2)

    (sp1, cp1), (sp2, cp2) = sincosd(phi1), sincosd(phi2)
    V1x, V1y = V1 * cp1, V1 * sp1
    V2x, V2y = V2 * cp2, V2 * sp2
    sin_rel = sincosd(th2 - th1)[0]
    if abs(abs(sin_rel) - _PARALLEL) <= 1e-9 * _PARALLEL:        # on the 1 deg limit: judged by numpy's own sine
        sin_rel = float(geometry.sind(th2 - th1))
    if abs(sin_rel) < _PARALLEL:
        raise _Fallback                                                       # parallel: collinear or refused
    (s1, c1), (s2, c2) = sincosd(th1), sincosd(th2)
    r1 = m1 * V1 * cp1 + m2 * V2 * cp2                                        # x momentum, "R1" on Fig. 3
    r2 = m1 * V1 * sp1 + m2 * V2 * sp2                                        # y momentum, "R2" on Fig. 3
    v1 = (r1 * s2 - r2 * c2) / (m1 * (c1 * s2 - s1 * c2))                    # Eq. (A1)
    v2 = (r1 * s1 - r2 * c1) / (m2 * (c2 * s1 - s2 * c1))                    # Eq. (A2)
    v1x, v1y = v1 * c1, v1 * s1
    v2x, v2y = v2 * c2, v2 * s2
    s, c = sincosd(gam)
    v1n, v1t = v1x * c + v1y * s, -v1x * s + v1y * c                          # Eq. (A8)-(A9)
    v2n, v2t = v2x * c + v2y * s, -v2x * s + v2y * c                          # Eq. (A10)-(A11)
    V1n, V1t = V1x * c + V1y * s, -V1x * s + V1y * c                          # Eq. (A12)-(A13)
    V2n, V2t = V2x * c + V2y * s, -V2x * s + V2y * c                          # Eq. (A14)-(A15)
    v_rn, v_rt = v2n - v1n, v2t - v1t
    if not _finite((v_rn, v_rt, v1, v2)) or \
            not v_rn < -ck.CLOSING_EPS * ((abs(v_rn) + abs(v_rt)) + ((0 + abs(V1)) + abs(V2))):
        raise _Fallback                                                       # non_finite / not_closing

    px, py = m1 * (V1x - v1x), m1 * (V1y - v1y)                               # Eq. (8), (10), (A3)-(A4)
    pn, pt = px * c + py * s, -px * s + py * c                                # Eq. (A5)-(A6)
    pmag, alpha = math.sqrt(px * px + py * py), _atan2_deg(py, px)            # Eq. (16)-(17)
    e = -(V2n - V1n) / (v2n - v1n)                                            # Eq. (7)
    mu = pt / pn                                                              # Eq. (15)
    r = (v2t - v1t) / (v2n - v1n)                                             # Eq. (14)
    mbar = m1 * m2 / (m1 + m2)                                                # Eq. (13)
    mu_c = r / (1.0 + e)
    t0 = (0.5 * m1 * (v1x * v1x + v1y * v1y) + 0.0) + (0.5 * m2 * (v2x * v2x + v2y * v2y) + 0.0)
    t1 = (0.5 * m1 * (V1x * V1x + V1y * V1y) + 0.0) + (0.5 * m2 * (V2x * V2x + V2y * V2y) + 0.0)
    loss = t0 - t1
    loss12 = 0.5 * mbar * (v2n - v1n) ** 2 * (1.0 + e) * ((1.0 - e) + 2.0 * mu * r - (1.0 + e) * mu ** 2)  # Eq. (12)
    pct = 100.0 * loss / t0
    dv1, dv2 = pmag / m1, pmag / m2
    pd1 = (h1 + 180.0 - alpha + 180.0) % 360.0 - 180.0                        # pdof
    pd2 = (h2 + 180.0 - (alpha + 180.0) + 180.0) % 360.0 - 180.0
    edr1, edr2 = dv1 * math.cos(pd1 * _DEG), dv2 * math.cos(pd2 * _DEG)      # Eq. (33)
    mom = (m1 * V1x + m2 * V2x, m1 * V1y + m2 * V2y)
    det = m1 * m2 * sin_rel
    out = (g, m1, m2, gam, V1, V2, phi1, phi2, V1x, V1y, V2x, V2y, th1, th2, h1, h2, det, *mom, v1, v2, v1x, v1y,
           v2x, v2y, v1n, v1t, v2n, v2t, V1n, V1t, V2n, V2t, v_rn, v_rt, e, mu, r, mbar, mu_c, px, py, pn, pt, pmag,
           alpha, t0, t1, loss, pct, loss12, dv1, dv2, pd1, pd2, edr1, edr2)
    if not _finite(out) or not _finite(tuple(x for x in (f1, d1, f2, d2) if x == x)):   # NaN: not applicable
        raise _Fallback                                                       # non_finite / undefined_value
    # warnings (the masks of pointmass._colm_checks and plausibility_check, judged on floats)
    tol = ck.RESTITUTION_TOLERANCE
    beyond, opposite = _ratio_flags(mu, mu_c)
    slow, vmax, mlo, mhi = _limits(system)
    reversed_floor = ck.ROUNDOFF * (abs(v1) + abs(v2))                   # pointmass.reversed_approach_checks
    fired = (e < -tol, e > 1 + tol, beyond, opposite, loss < -ck.ROUNDOFF * abs(t0),
             math.sqrt(v_rn * v_rn + v_rt * v_rt) < slow,
             1.0 / abs(sin_rel) > ck.CONDITION_WARN, v1 < -reversed_floor or v2 < -reversed_floor,
             abs(rot1) > ck.ROTATION_WARN_DEG or abs(rot2) > ck.ROTATION_WARN_DEG,
             abs(v1) > vmax or abs(v2) > vmax or m1 < mlo or m1 > mhi or m2 < mlo or m2 > mhi, not gam_given)
    if any(fired):
        warnings, flags = _colm_warnings(dict(
            e=e, mu=mu, mu_c=mu_c, loss=loss, t0=t0, v_rn=v_rn, v_rt=v_rt, system=system, th1=th1, th2=th2, v1=v1,
            v2=v2, rot1=rot1, rot2=rot2, gam_given=gam_given, m1=m1, m2=m2), fired)
    else:
        warnings, flags = (), dict.fromkeys(_COLM_CODES, np.False_)
    flags["undefined_value"] = _FALSE0
    nd1, nd2 = f1 != f1, f2 != f2                      # a separation speed entered: no drag factor or travel
    # the pair and 2 x 2 fields as views of one read-only array (as pim's)
    a = np.array((m1, m2, f1, f2, d1, d2, phi1, phi2, V1, V2, V1x, V1y, V2x, V2y, th1, th2,            # 0-15
                  h1, h2, *mom, v1, v2, v1x, v1y, v2x, v2y, v1n, v1t, v2n, v2t, V1n, V1t,              # 16-31
                  V2n, V2t, v_rn, v_rt, dv1, dv2, pd1, pd2, edr1, edr2))                              # 32-41
    a.flags.writeable = False
    f64, two = np.float64, (2, 2)
    return _record(
        COLMResult,
        system=system, mass=a[0:2], gravity=f64(g), crush_angle=f64(gam), drag_factor=a[2:4],
        travel_distance=a[4:6], departure_angle=a[6:8], separation_speed=a[8:10],
        separation_velocity=a[10:14].reshape(two), approach_angle=a[14:16], heading=a[16:18],
        determinant=f64(det), momentum=a[18:20], impact_speed=a[20:22],
        impact_velocity=a[22:26].reshape(two), impact_velocity_nt=a[26:30].reshape(two),
        separation_velocity_nt=a[30:34].reshape(two), closing_velocity=a[34:36],
        restitution=f64(e), impulse_ratio=f64(mu), velocity_ratio=f64(r), reduced_mass=f64(mbar),
        critical_impulse_ratio=f64(mu_c),
        impulse=_record(Impulse, x=f64(px), y=f64(py), n=f64(pn), t=f64(pt), magnitude=f64(pmag),
                        direction=f64(alpha)),
        energy=_record(Energy, initial=f64(t0), final=f64(t1), loss=f64(loss), loss_pct=f64(pct),
                       loss_eq12=f64(loss12), normal=None, tangential=None, normal_pct=None, tangential_pct=None,
                       normal_range=None, tangential_range=None, rotational_final=None),
        delta_v=a[36:38], pdof=a[38:40], edr_delta_v=a[40:42],
        fixed=_FIXED[False], valid=np.True_, warnings=warnings, flags=flags,
        not_applicable=tuple(f"{name}.{k}" for name in ("drag_factor", "travel_distance")
                             for k, na in enumerate((nd1, nd2)) if na),
        crush_energy=None, energy_equivalent_speed=None,
    )


class _Solved:
    """What the COLM check builders read of the solution: solved by momentum, not along the line of motion."""
    momentum, collinear = np.True_, np.False_


def _colm_builders():
    """The general COLM check builders by code (imported on first use: pointmass imports this module), each
    returning the list of its checks (reversed_approach has one per vehicle)."""
    if not _COLM_BUILDERS:
        from . import pointmass as pm
        note = lambda v: pm.ratio_note(pm.assumed_gamma(v["gam_given"], _Solved))  # noqa: E731
        _COLM_BUILDERS.update({
            "negative_restitution": lambda v: [pm.negative_restitution_check(
                v["e"], pm.assumed_gamma(v["gam_given"], _Solved))],
            "restitution_above_one": lambda v: [pm.restitution_above_one_check(v["e"], note(v))],
            "impulse_ratio_beyond_critical": lambda v: pm.ratio_checks(v["mu"], v["mu_c"], note=note(v))[:1],
            "impulse_ratio_opposite": lambda v: pm.ratio_checks(v["mu"], v["mu_c"], note=note(v))[1:],
            "energy_gained": lambda v: [pm.energy_gain_check(v["loss"], v["t0"])],
            "low_closing_speed": lambda v: [pm.low_speed_check(v["v_rn"], v["system"], "", v["v_rt"])],
            "ill_conditioned": lambda v: [pm.ill_conditioned_check(v["th1"], v["th2"], _Solved)],
            "reversed_approach": lambda v: pm.reversed_approach_checks(v["v1"], v["v2"]),
            "significant_rotation": lambda v: [pm.colm_rotation_check(v["rot1"], v["rot2"])],
            "implausible_input": lambda v: [pm.plausibility_check(v["system"], (v["m1"], v["m2"]), (v["v1"], v["v2"]),
                                                                  "impact speed")],
            "crush_angle_assumed": lambda v: [pm.crush_angle_assumed_check(pm.assumed_gamma(v["gam_given"], _Solved))],
        })
    return _COLM_BUILDERS


_COLM_BUILDERS: dict = {}


def _colm_warnings(v: dict, fired: tuple):
    """As :func:`_general_warnings`, for COLM (``fired``: per code of ``_COLM_CODES`` up to
    crush_angle_assumed; lateral_momentum and the crush checks never fire on a case solved by momentum
    without crush)."""
    builders = _colm_builders()
    warnings, flags = [], dict.fromkeys(_COLM_CODES, np.False_)
    with np.errstate(all="ignore"):
        for code, hit in zip(_COLM_CODES, fired):
            if hit:
                found = False
                for chk in builders[code](v):
                    if bool(chk.mask):
                        warnings.append(ck.PhysicalWarning(code, chk.single(()), 1))
                        found = True
                if not found:              # the float mask and the general one disagree: never expected
                    raise _Fallback
                flags[code] = np.True_
    return tuple(warnings), flags
