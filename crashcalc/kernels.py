"""A fused PIM kernel for :mod:`crashcalc.batch`: one compiled loop over the cases of a chunk that
writes only the outputs asked for.

:func:`crashcalc.planar.pim` on a chunk makes some 300 full-size numpy temporaries, stacks 35 result
fields and scans 55 outputs for non-finite values, whatever the caller keeps. :func:`pim_outputs`
runs the same equations case by case in a numba loop (compiled on the first batch call that can use
it, never at import, and cached on disk: ``cache=True``), judges the same hard rules and the same
warning masks, checks every output of an accepted case for finiteness in registers, and stores only
the asked outputs. The arctangents (impulse direction, PDOF, EDR delta-V, direction of travel) are
then taken with numpy on the stored components, so they are numpy's own.

Why numba: a fused numpy version still makes a full-size temporary per operation; the issue measured
a fused numba loop with the validity rules and the warning flags at about 6 M cases/s/core against
2.4 M/s for the worksheet per chunk (benchmarks/README.md has this machine's figures).

It covers the batch case of a sensitivity study or Monte Carlo: two vehicles (not a fixed object),
mass or weight, yaw inertia, mu, mu as a percent of mu0 or the available friction, every crush angle and
yaw rate, the outline check, no crush, and the outputs in :data:`OUTPUTS`. Anything else returns None and
:mod:`crashcalc.batch` calls the worksheet. So does a chunk with an input the worksheet refuses (its
error), with a refused case under ``invalid="raise"`` (its CollisionError), or with an accepted case
whose outputs are not all finite numbers or that has an undefined value (the worksheet's
``non_finite`` / ``undefined_value`` rules). Where a case breaks a hard rule under ``invalid="mask"``,
its outputs are NaN, ``valid`` is False and no flag is set, as in the worksheet.
"""

from __future__ import annotations

import math

import numpy as np

from . import checks as ck
from .units import quantity_in, speed_in, standard_gravity

#: Output name -> its slots in the kernel's output block (in the order of the field's leading axes).
_SLOTS = {
    "velocity": (0, 1, 2, 3), "velocity_nt": (4, 5, 6, 7), "speed": (8, 9), "yaw_rate": (10, 11),
    "delta_yaw_rate": (12, 13), "impulse.x": (14,), "impulse.y": (15,), "impulse.n": (16,), "impulse.t": (17,),
    "impulse.magnitude": (18,), "energy.final": (19,), "energy.loss": (20,), "energy.loss_pct": (21,),
    "delta_v": (22, 23), "impulse_ratio": (24,), "impulse_ratio_pct": (25,), "critical_impulse_ratio": (26,),
    "q": (27,),
}
_NSLOT = 28
_PX, _PY = 14, 15                       # impulse.x, impulse.y: the arctangent outputs need them
_ATAN = {"impulse.direction", "pdof", "edr_delta_v"}
#: The warning codes of the PIM worksheet, in the order of its flags (crashcalc.checks.warning_codes).
FLAG_CODES = ("impulse_ratio_beyond_critical", "impulse_ratio_opposite", "energy_gained", "tangential_energy_gain",
              "low_closing_speed", "significant_rotation", "implausible_input", "impact_point_off_outline",
              "crush_energy_mismatch", "crush_force_angle", "undefined_value")
#: Every output the kernel writes.
OUTPUTS = frozenset(_SLOTS) | _ATAN | {"direction", "valid"} | {f"flags.{c}" for c in FLAG_CODES}
_ARGS = {"mass", "weight", "yaw_inertia", "heading", "impact_distance", "impact_angle", "velocity", "restitution",
         "yaw_rate", "impulse_ratio", "impulse_ratio_pct", "available_friction", "crush_angle", "g", "system",
         "fixed2", "length", "width", "crush"}
_KERNEL = None


class _Fallback(Exception):
    """Not for the kernel: let the worksheet answer."""


def _compile():
    """The numba kernel, compiled (or loaded from numba's on-disk cache) on first use."""
    global _KERNEL, _sincosd_j, _sign_j, _outside_j
    if _KERNEL is None:
        import numba

        opts = {"cache": True, "error_model": "numpy"}          # x / 0 is inf or NaN, as in numpy
        _sincosd_j = numba.njit(inline="always", **opts)(_sincosd)
        _sign_j = numba.njit(inline="always", **opts)(_sign)
        _outside_j = numba.njit(inline="always", **opts)(_outside)
        _KERNEL = numba.njit(nogil=True, **opts)(_loop)
    return _KERNEL


_sincosd_j = _sign_j = _outside_j = None     # the jitted helpers (set by _compile; _loop calls them)


def _sincosd(a):
    """(sind, cosd) of one angle with one reduction: fmod(a, 360) is a itself when |a| < 360, so the
    common case skips the fmod call; the results are those of
    crashcalc.geometry.sind and cosd on one float."""
    if not -360.0 < a < 360.0:
        a = np.fmod(a, 360.0)
    s = 0.0 if a == 0.0 or abs(a) == 180.0 else math.sin(a * (math.pi / 180.0))
    b = abs(a)
    c = 0.0 if b == 90.0 or b == 270.0 else math.cos(b * (math.pi / 180.0))
    return s, c


def _outside(fwd, lat, L, W, out_share, in_share):
    """planar.outline_check's mask for one vehicle (False where L is NaN: no outline given)."""
    if math.isnan(L):
        return False
    dx, dy = abs(fwd) - L / 2.0, abs(lat) - W / 2.0
    ox, oy = max(dx, 0.0), max(dy, 0.0)
    off = math.sqrt(ox * ox + oy * oy) if (dx > 0 or dy > 0) else max(dx, dy)
    return off > out_share * W or off < -in_share * W


def _sign(x):
    """np.sign on one float."""
    return 1.0 if x > 0 else -1.0 if x < 0 else 0.0


def _loop(x, kind, consts, want, out, flags, status):
    """``x``: (23, k) inputs (m1, m2, I1, I2, h1, h2, d1, d2, phi1, phi2, v1x, v1y, v2x, v2y, w1d, w2d,
    gamma, e, ratio value, L1, W1, L2, W2: NaN where a vehicle's outline is not checked); ``kind``: 0 mu as % of mu0, 1 mu, 2 available friction; ``consts``:
    (closing eps, ratio tolerance, low-speed limit, rotation share, top speed, lightest, heaviest mass, the
    outline's outside and inside shares, round-off: crashcalc.checks).
    Writes the wanted slots of ``out`` (28, k), ``flags`` (10, k) and ``status`` (k): 0 accepted, 1 a hard
    rule refuses the case, 2 the worksheet must judge it (an output not finite, or undefined)."""
    deg = math.pi / 180.0
    rad = 180.0 / math.pi
    eps, tol, low, share, vmax, mlo, mhi = consts[0], consts[1], consts[2], consts[3], consts[4], consts[5], \
        consts[6]
    out_share, in_share, roundoff = consts[7], consts[8], consts[9]
    nan = math.nan
    for i in range(x.shape[1]):
        m1, m2, I1, I2 = x[0, i], x[1, i], x[2, i], x[3, i]
        h1, h2, d1, d2, phi1, phi2 = x[4, i], x[5, i], x[6, i], x[7, i], x[8, i], x[9, i]
        v1x, v1y, v2x, v2y = x[10, i], x[11, i], x[12, i], x[13, i]
        w1d, w2d, gam, e, value = x[14, i], x[15, i], x[16, i], x[17, i], x[18, i]
        w1, w2 = w1d * deg, w2d * deg
        a1, a2 = h1 + phi1 - gam, h2 + phi2 - gam                       # lever arms (Appendix B)
        s1, c1 = _sincosd_j(a1)
        s2, c2 = _sincosd_j(a2)
        d_c, d_d = -(d1 * s1), -(d1 * c1)
        d_a, d_b = d2 * s2, d2 * c2
        mbar = m1 * m2 / (m1 + m2)                                      # Eq. (13)
        A = 1.0 + mbar * (d_c * d_c / I1 + d_a * d_a / I2)
        B = mbar * (d_c * d_d / I1 + d_a * d_b / I2)
        C = mbar * (d_d * d_d / I1 + d_b * d_b / I2)
        D = 1.0 + C
        s, c = _sincosd_j(gam)
        sp1, sp2 = math.sqrt(v1x * v1x + v1y * v1y), math.sqrt(v2x * v2x + v2y * v2y)
        v1n, v1t = v1x * c + v1y * s, -v1x * s + v1y * c
        v2n, v2t = v2x * c + v2y * s, -v2x * s + v2y * c
        v_rn = (v2n - d_a * w2) - (v1n + d_c * w1)                      # Eq. (32), corrected
        v_rt = (v2t + d_b * w2) - (v1t - d_d * w1)
        r = v_rt / v_rn
        mu0 = (r * A + (1.0 + e) * B) / ((1.0 + e) * (1.0 + C) + r * B)
        judged = abs(mu0) >= roundoff               # else mu as % of mu0 is undefined, as planar.pim (status 2)
        if kind == 2:
            mu = _sign_j(mu0) * min(abs(mu0), value)
            pct = 100.0 * mu / mu0 if judged else nan
        elif kind == 1:
            mu = value
            pct = 100.0 * mu / mu0 if judged else nan
        else:
            pct = value
            mu = pct / 100.0 * mu0
        q = 1.0 / (A - mu * B)
        for j in range(10):
            flags[j, i] = False
        finite = math.isfinite(v_rn) and math.isfinite(v_rt) and math.isfinite(mu0)
        closing = v_rn < -eps * ((abs(v_rn) + abs(v_rt)) + (abs(sp1) + abs(sp2)))
        if not (finite and closing and q > 0 and math.isfinite(mu)):
            status[i] = 1
            for j in range(28):
                if want[j]:
                    out[j, i] = nan
            continue
        Pn = mbar * (1.0 + e) * v_rn * q
        Pt = mu * Pn                                                    # Eq. (25)
        V1n, V1t = v1n + Pn / m1, v1t + Pt / m1                         # Eq. (26)-(27)
        V2n, V2t = v2n - Pn / m2, v2t - Pt / m2                         # Eq. (28)-(29)
        W1 = w1 + (d_c * Pn - d_d * Pt) / I1                            # Eq. (30)
        W2 = w2 + (d_a * Pn - d_b * Pt) / I2                            # Eq. (31)
        V1x, V1y = V1n * c - V1t * s, V1n * s + V1t * c
        V2x, V2y = V2n * c - V2t * s, V2n * s + V2t * c
        px, py = Pn * c - Pt * s, Pn * s + Pt * c
        pmag = math.sqrt(px * px + py * py)
        t0 = (0.5 * m1 * (v1x * v1x + v1y * v1y) + 0.5 * I1 * w1 * w1) + \
            (0.5 * m2 * (v2x * v2x + v2y * v2y) + 0.5 * I2 * w2 * w2)
        rot_f = 0.5 * I1 * W1 * W1 + 0.5 * I2 * W2 * W2
        t1 = ((0.5 * m1 * (V1x * V1x + V1y * V1y) + 0.0) + (0.5 * m2 * (V2x * V2x + V2y * V2y) + 0.0)) + rot_f
        loss = t0 - t1
        total = Pn * v_rn + Pt * v_rt - (A * Pn * Pn + D * Pt * Pt - 2.0 * B * Pn * Pt) / (2.0 * mbar)
        base = v_rn * Pn - A * Pn * Pn / (2.0 * mbar)                   # energy_split
        cross = B * Pn * Pt / mbar
        normal = base + 0.5 * cross
        tangential = total - normal
        lo, hi = min(base, base + cross), max(base, base + cross)
        dv1, dv2 = pmag / m1, pmag / m2
        W1d, W2d = W1 * rad, W2 * rad
        Sp1, Sp2 = math.sqrt(V1x * V1x + V1y * V1y), math.sqrt(V2x * V2x + V2y * V2y)
        loss_pct = 100.0 * loss / t0
        # every output finite (finite_outputs): v * 0 is 0 for a finite v, NaN for inf or NaN, never overflows;
        # eight independent sums, so the check is not one long chain of dependent additions
        z0 = ((m1) * 0.0 + (d_b) * 0.0 + (D) * 0.0 + (v2n) * 0.0 + (V2x) * 0.0 + (V2n - d_a * W2) * 0.0
              + (Pn) * 0.0 + (tangential) * 0.0 + (dv1) * 0.0)
        z1 = ((m2) * 0.0 + (d_c) * 0.0 + (q) * 0.0 + (v2t) * 0.0 + (V2y) * 0.0 + (V2t + d_b * W2) * 0.0
              + (Pt) * 0.0 + (100.0 * normal / t0) * 0.0 + (dv2) * 0.0)
        z2 = ((I1) * 0.0 + (d_d) * 0.0 + (r) * 0.0 + (v1n + d_c * w1) * 0.0 + (V1n) * 0.0 + (W1d) * 0.0
              + (pmag) * 0.0 + (100.0 * tangential / t0) * 0.0 + (sp1) * 0.0)
        z3 = ((I2) * 0.0 + (d_c - mu * d_d) * 0.0 + (mu0) * 0.0 + (v1t - d_d * w1) * 0.0 + (V1t) * 0.0
              + (W2d) * 0.0 + (t0) * 0.0 + (lo) * 0.0 + (sp2) * 0.0)
        z4 = ((I1 / m1) * 0.0 + (d_a - mu * d_b) * 0.0 + (mu) * 0.0 + (v2n - d_a * w2) * 0.0 + (V2n) * 0.0
              + (W1d - w1d) * 0.0 + (t1) * 0.0 + (hi) * 0.0 + (Sp1) * 0.0)
        z5 = ((I2 / m2) * 0.0 + (A) * 0.0 + (pct) * 0.0 + (v2t + d_b * w2) * 0.0 + (V2t) * 0.0 + (W2d - w2d) * 0.0
              + (loss) * 0.0 + (total - hi) * 0.0 + (Sp2) * 0.0)
        z6 = ((mbar) * 0.0 + (B) * 0.0 + (v1n) * 0.0 + (V1x) * 0.0 + (V1n + d_c * W1) * 0.0 + (px) * 0.0
              + (loss_pct) * 0.0 + (total - lo) * 0.0)
        z7 = ((d_a) * 0.0 + (C) * 0.0 + (v1t) * 0.0 + (V1y) * 0.0 + (V1t - d_d * W1) * 0.0 + (py) * 0.0
              + (normal) * 0.0 + (rot_f) * 0.0)
        z = ((z0 + z1) + (z2 + z3)) + ((z4 + z5) + (z6 + z7))
        ok = z == 0.0
        if not ok or (V1x == 0.0 and V1y == 0.0) or (V2x == 0.0 and V2y == 0.0):
            status[i] = 2                                               # non_finite / undefined direction
            continue
        status[i] = 0
        opposite = judged and _sign_j(mu) * _sign_j(mu0) < 0 and abs(mu) >= roundoff
        flags[0, i] = judged and abs(mu) > abs(mu0) * (1 + tol) + roundoff and not opposite    # ratio_flags
        flags[1, i] = opposite
        flags[2, i] = loss < -roundoff * abs(t0)
        flags[3, i] = tangential < -roundoff * abs(t0)
        flags[4, i] = math.sqrt(v_rn * v_rn + v_rt * v_rt) < low
        flags[5, i] = rot_f / t1 > share
        flags[6, i] = abs(sp1) > vmax or abs(sp2) > vmax or m1 < mlo or m1 > mhi or m2 < mlo or m2 > mhi
        off = False
        if not math.isnan(x[19, i]):
            sp, cp = _sincosd_j(phi1)
            off = _outside_j(d1 * cp, d1 * sp, x[19, i], x[20, i], out_share, in_share)
        if not off and not math.isnan(x[21, i]):
            sp, cp = _sincosd_j(phi2)
            off = _outside_j(d2 * cp, d2 * sp, x[21, i], x[22, i], out_share, in_share)
        flags[7, i] = off
        # the wanted outputs, in the slots of _SLOTS
        if want[0]:
            out[0, i] = V1x
        if want[1]:
            out[1, i] = V1y
        if want[2]:
            out[2, i] = V2x
        if want[3]:
            out[3, i] = V2y
        if want[4]:
            out[4, i] = V1n
        if want[5]:
            out[5, i] = V1t
        if want[6]:
            out[6, i] = V2n
        if want[7]:
            out[7, i] = V2t
        if want[8]:
            out[8, i] = Sp1
        if want[9]:
            out[9, i] = Sp2
        if want[10]:
            out[10, i] = W1d
        if want[11]:
            out[11, i] = W2d
        if want[12]:
            out[12, i] = W1d - w1d
        if want[13]:
            out[13, i] = W2d - w2d
        if want[14]:
            out[14, i] = px
        if want[15]:
            out[15, i] = py
        if want[16]:
            out[16, i] = Pn
        if want[17]:
            out[17, i] = Pt
        if want[18]:
            out[18, i] = pmag
        if want[19]:
            out[19, i] = t1
        if want[20]:
            out[20, i] = loss
        if want[21]:
            out[21, i] = loss_pct
        if want[22]:
            out[22, i] = dv1
        if want[23]:
            out[23, i] = dv2
        if want[24]:
            out[24, i] = mu
        if want[25]:
            out[25, i] = pct
        if want[26]:
            out[26, i] = mu0
        if want[27]:
            out[27, i] = q


def _number(value, low=None, high=None, low_open=False) -> np.ndarray:
    """A numeric input as float, if the worksheet would accept it (finite, in range); else _Fallback."""
    arr = np.asarray(value)
    if arr.dtype.kind not in "iuf":
        raise _Fallback
    arr = arr.astype(float, copy=False)
    lo, hi = (float(arr), float(arr)) if arr.ndim == 0 else (float(arr.min()), float(arr.max()))   # NaN propagates
    if not (math.isfinite(lo) and math.isfinite(hi)) or (low is not None and (lo <= low if low_open else lo < low)) \
            or (high is not None and hi > high):
        raise _Fallback
    return arr


def _two(value, **limits):
    if isinstance(value, np.ndarray):
        if value.shape[:1] != (2,):
            raise _Fallback
    elif not isinstance(value, (tuple, list)) or len(value) != 2:
        raise _Fallback
    return _number(value[0], **limits), _number(value[1], **limits)


def _inputs(kw, k):
    """The (23, k) input block and the ratio kind of a chunk, or _Fallback."""
    if not set(kw) <= _ARGS or kw.get("fixed2", False) is not False or kw.get("crush") is not None:
        raise _Fallback
    system = kw.get("system", "SI")
    if not isinstance(system, str) or system not in ("SI", "US"):
        raise _Fallback
    if (kw.get("mass") is None) == (kw.get("weight") is None) or kw.get("yaw_inertia") is None:
        raise _Fallback
    given = [n for n in ("impulse_ratio", "impulse_ratio_pct", "available_friction") if kw.get(n) is not None]
    if len(given) > 1:
        raise _Fallback
    g = standard_gravity(system) if kw.get("g") is None else _number(kw["g"], low=0, low_open=True)
    if kw.get("mass") is not None:
        m1, m2 = _two(kw["mass"], low=0, low_open=True)
    else:
        w1, w2 = _two(kw["weight"], low=0, low_open=True)
        with np.errstate(over="ignore"):
            m1, m2 = w1 / g, w2 / g
    I1, I2 = _two(kw["yaw_inertia"], low=0, low_open=True)
    h1, h2 = _two(kw["heading"])
    d1, d2 = _two(kw["impact_distance"], low=0)
    p1, p2 = _two(kw["impact_angle"])
    (v1x, v1y), (v2x, v2y) = (_two(v) for v in _two_raw(kw["velocity"]))
    y1, y2 = _two(kw.get("yaw_rate", (0.0, 0.0)))
    gam = _number(kw.get("crush_angle", 0.0))
    e = _number(kw["restitution"], low=0, high=1)
    if given == ["available_friction"]:
        kind, value = 2, _number(kw["available_friction"], low=0)
    elif given == ["impulse_ratio"]:
        kind, value = 1, _number(kw["impulse_ratio"])
    else:
        kind, value = 0, (np.asarray(100.0) if not given else _number(kw["impulse_ratio_pct"]))
    outline = []                                        # L, W per vehicle; NaN where the check does not apply
    lengths = (None, None) if kw.get("length") is None else _two_raw(kw["length"])
    widths = (None, None) if kw.get("width") is None else _two_raw(kw["width"])
    for L, W in zip(lengths, widths):
        if L is None or W is None:
            outline += [np.nan, np.nan]
        else:
            outline += [_number(L, low=0, low_open=True), _number(W, low=0, low_open=True)]
    x = np.empty((23, k))
    try:
        for j, a in enumerate((m1, m2, I1, I2, h1, h2, d1, d2, p1, p2, v1x, v1y, v2x, v2y, y1, y2, gam, e, value,
                               *outline)):
            x[j] = a
    except ValueError:                                  # does not broadcast to the chunk: the worksheet says so
        raise _Fallback from None
    return x, kind, system


def _two_raw(value):
    if isinstance(value, np.ndarray):
        if value.shape[:1] != (2,):
            raise _Fallback
    elif not isinstance(value, (tuple, list)) or len(value) != 2:
        raise _Fallback
    return value[0], value[1]


def pim_outputs(kw: dict, k: int, names, layout: dict, invalid: str):
    """The asked outputs of the PIM worksheet on the ``k`` cases of a chunk (``kw``, as batch slices them),
    each of shape ``lead + (k,)``; None where the kernel does not cover the chunk (the worksheet then runs)."""
    if not set(names) <= OUTPUTS or k == 0:
        return None
    try:
        x, kind, system = _inputs(kw, k)
    except (_Fallback, KeyError):
        return None
    consts = np.array([ck.CLOSING_EPS, ck.RATIO_TOLERANCE, speed_in(system, 20.0, "mph"), ck.ROTATION_ENERGY_SHARE,
                       speed_in(system, ck.PLAUSIBLE_SPEED_MPH, "mph"),
                       *(quantity_in(system, "mass", w, "lb") for w in ck.PLAUSIBLE_WEIGHT_LB),
                       ck.OUTLINE_OUTSIDE_SHARE, ck.OUTLINE_INSIDE_SHARE, ck.ROUNDOFF])
    want = np.zeros(_NSLOT, dtype=np.bool_)
    for name in names:
        for j in _SLOTS.get(name, ()):
            want[j] = True
    if _ATAN & set(names):
        want[_PX] = want[_PY] = True
    if "direction" in names or "edr_delta_v" in names:
        want[list(_SLOTS["velocity"]) + list(_SLOTS["delta_v"])] = True
    out = np.empty((_NSLOT, k))
    flags = np.empty((10, k), dtype=np.bool_)
    status = np.empty(k, dtype=np.int8)
    try:
        kernel = _compile()
    except ImportError:                                  # numba not installed: the worksheet answers
        return None
    kernel(x, kind, consts, want, out, flags, status)
    if (status == 2).any() or (invalid == "raise" and (status == 1).any()):
        return None
    bad = status == 1
    result = {}
    for name in names:
        lead = layout[name][0]
        if name in _SLOTS:
            result[name] = out[list(_SLOTS[name])].reshape(lead + (k,))
        elif name == "valid":
            result[name] = ~bad
        elif name.startswith("flags."):
            code = name[len("flags."):]
            j = FLAG_CODES.index(code)
            result[name] = flags[j] if j < 10 else np.zeros(k, dtype=bool)
        else:
            result[name] = _arctangent(name, out, x, bad)
    return result


def _arctangent(name, out, x, bad):
    """Impulse direction, PDOF, EDR delta-V or direction of travel from the kernel's components (numpy's
    arctan2, as the worksheet: crashcalc.impact.pdof, edr_delta_v, pointmass.travel_directions)."""
    alpha = np.rad2deg(np.arctan2(out[_PY], out[_PX]))
    if name == "impulse.direction":
        return np.where(bad, np.nan, alpha)
    if name == "direction":
        V = out[list(_SLOTS["velocity"])]
        d = [np.where((V[2 * v] != 0) | (V[2 * v + 1] != 0), np.rad2deg(np.arctan2(V[2 * v + 1], V[2 * v])), np.nan)
             for v in (0, 1)]
        return np.where(bad, np.nan, np.stack(d))
    pd = np.stack([(x[4] + 180.0 - alpha + 180.0) % 360.0 - 180.0,
                   (x[5] + 180.0 - (alpha + 180.0) + 180.0) % 360.0 - 180.0])
    if name == "pdof":
        return np.where(bad, np.nan, pd)
    dv = out[list(_SLOTS["delta_v"])]
    return np.where(bad, np.nan, dv * np.cos(np.deg2rad(pd)))
