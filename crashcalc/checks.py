"""Physical checks returned with every result.

A check is a boolean mask over the cases (a 0-d mask for a single case) plus a
plain-language explanation. :func:`collect` turns the masks that fire into
:class:`PhysicalWarning` records; a case that breaks a hard rule (the vehicles
not closing at C, a singular system) is not a warning but an error:
:class:`CollisionError` is raised, or with ``invalid="mask"`` the case is
marked invalid and its outputs set to NaN.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Callable, Mapping

import numpy as np

#: e below this counts as negative: it would print as a negative value at the
#: sheets' two decimals (so a goal-seek result of -4e-5 is not flagged).
RESTITUTION_TOLERANCE = 0.005

#: Round-off: a quantity smaller in magnitude than ROUNDOFF times the scale it is computed from is zero up
#: to the round-off of double precision (about 1e-16 per operation, grown by the cancellations of the
#: equations: a struck vehicle at rest comes out of COLM's momentum balance at -1e-15 ft/s), and every
#: check judges it as zero, in every path (the general worksheets, the scalar fast paths and the numba
#: kernel read these constants). The scales: the closing speed against |v_rn| + |v_rt| + both speeds
#: (CLOSING_EPS), an energy against the initial kinetic energy, a momentum across the line against both
#: vehicles' momenta, an impact speed against both impact speeds, a squared speed over travel segments
#: against 2 g d (f + |grade|) summed, and the impulse ratios (mu, mu_c, mu_0: numbers of order 1)
#: against 1 (RATIO_ROUNDOFF).
ROUNDOFF = 1e-9

#: The vehicles close only if v_rn < -CLOSING_EPS x (|v_rn| + |v_rt| + both speeds): a closing
#: speed at round-off level is not a collision.
CLOSING_EPS = ROUNDOFF

#: An impulse ratio (mu, the critical mu_c or mu_0) smaller in magnitude than this is zero up to round-off:
#: its sign means nothing. Where the critical ratio is (the approach has no tangential velocity at C, up to
#: round-off: nothing slides, so there is nothing to exceed or oppose), the ratio checks are not judged
#: (:func:`ratio_flags`); a mu this small neither exceeds nor opposes anything.
RATIO_ROUNDOFF = ROUNDOFF

#: Relative slack on comparisons with the critical impulse ratio.
RATIO_TOLERANCE = 1e-6

_ROUNDOFF_TEXT = f"{RATIO_ROUNDOFF:.0e}".replace("e-0", "e-")          # "1e-9", as the explanations print it

#: COLM is flagged as ill-conditioned when 1/|sin(theta2 - theta1)| exceeds this.
CONDITION_WARN = 2.0  # directions within 30 deg of parallel

#: COLM is refused when the approach directions are within this many degrees of parallel.
PARALLEL_LIMIT_DEG = 1.0

#: Heading change from separation to rest [deg] beyond which rotation is significant.
ROTATION_WARN_DEG = 30.0

#: Share of the post-impact kinetic energy held in yaw beyond which rotation is significant.
ROTATION_ENERGY_SHARE = 0.05

#: Impact point C against the vehicle outline (when length and width are given): C may lie outside the
#: undeformed outline by at most this share of the width, and inside it (in the crush zone) at most this
#: share of the width deep. Rough plausibility bounds, not a crush model.
OUTLINE_OUTSIDE_SHARE = 0.10
OUTLINE_INSIDE_SHARE = 0.25

#: Total CRASH3 crush energy and the worksheet's kinetic energy loss are flagged when they differ by more
#: than this share of the loss.
CRUSH_ENERGY_TOLERANCE = 0.25

#: CRASH3's force correction (1 + tan^2 alpha) is applied for a force up to this angle off the normal of the
#: crushed face [deg], and held at that value beyond (where a warning says so).
CRUSH_FORCE_ANGLE_DEG = 45.0

#: A collinear COLM case is flagged when the separation velocities carry momentum across the line of motion
#: larger than this share of the impulse (the momentum balance across the line does not close).
LATERAL_MOMENTUM_SHARE = 0.05

#: Plausible magnitudes: a speed above this [mph], or a vehicle lighter or heavier than these [lb],
#: is worth a second look (a typing slip, a wrong unit, an emptied digit).
PLAUSIBLE_SPEED_MPH = 200.0
PLAUSIBLE_WEIGHT_LB = (100.0, 200_000.0)


@dataclass(frozen=True)
class CheckInfo:
    """What a check means, for people: the one declaration the pages, Help, README and tests read.

    Attributes
    ----------
    code : str
        The stable identifier a result's warning (or a :class:`CollisionError`) carries.
    title : str
        A short title ("Negative restitution").
    kind : {"warning", "error"}
        A warning keeps the result; an error means the case is not a collision
        the method can describe.
    methods : tuple of str
        Worksheets that run the check: "colm", "pim", "point_mass".
    explanation : str
        What it means and what to check, in plain words.
    """

    code: str
    title: str
    kind: str
    methods: tuple[str, ...]
    explanation: str

    @property
    def method_text(self) -> str:
        """The methods as the Help page lists them ("COLM, PIM")."""
        names = {"colm": "COLM", "pim": "PIM", "point_mass": "point mass"}
        return ", ".join(names[m] for m in self.methods)


def _info(code, title, kind, methods, explanation):
    return code, CheckInfo(code, title, kind, tuple(methods.split()), explanation)


#: Every check a worksheet runs, warnings first, then the errors (hard rules).
CHECKS: dict[str, CheckInfo] = dict([
    _info("negative_restitution", "Negative restitution", "warning", "colm",
          f"e < −{RESTITUTION_TOLERANCE:g}: the vehicles would have passed through each other, which is "
          "impossible. Check the assumptions: locked wheels from separation to rest (drag factors), the travel "
          "distances and the directions."),
    _info("restitution_above_one", "Restitution above 1", "warning", "colm",
          "e > 1: the vehicles would part faster than they closed. Check the inputs."),
    _info("impulse_ratio_beyond_critical", "Impulse ratio beyond critical", "warning", "colm pim point_mass",
          "|μ| exceeds the critical ratio (μc, or μ0 at C): more tangential impulse than sliding at the contact "
          f"can supply, so the tangential relative velocity reverses. Not judged where the critical ratio is zero "
          f"up to round-off (|μc| < {_ROUNDOFF_TEXT}: no tangential velocity at C before the impact, nothing "
          "slides)."),
    _info("impulse_ratio_opposite", "Impulse ratio of the wrong sign", "warning", "colm pim point_mass",
          "μ has the opposite sign of the critical ratio: the tangential impulse would speed up sliding at the "
          f"contact instead of resisting it. Not judged where either ratio is zero up to round-off (below "
          f"{_ROUNDOFF_TEXT}): its sign means nothing."),
    _info("energy_gained", "Energy gained", "warning", "colm pim point_mass",
          "The kinetic energy after impact exceeds that before: not physical."),
    _info("tangential_energy_gain", "Tangential energy gain", "warning", "pim",
          "The tangential part of the loss is negative: the tangential impulse would add energy at C, but sliding "
          "and shearing at the contact can only dissipate it. μ pushes along the sliding: choose a smaller |μ| "
          "of the sign of r."),
    _info("low_closing_speed", "Low closing speed", "warning", "colm pim point_mass",
          "Relative speed at C (normal and tangential together) under about 20 mph (32 km/h): tire and other "
          "external forces are no longer negligible next to the contact force (assumption 2). The message "
          "gives the normal part too."),
    _info("ill_conditioned", "Ill-conditioned COLM", "warning", "colm",
          "The approach directions are close to parallel: COLM amplifies errors in the post-impact data by "
          f"1/|sin(θ2 − θ1)|, flagged above {CONDITION_WARN:g} (within 30° of parallel)."),
    _info("reversed_approach", "Reversed approach", "warning", "colm",
          "A computed impact speed is negative: the momentum balance needs that vehicle moving opposite to its "
          "stated approach direction. Check the approach angles and the rest positions. A speed that is zero "
          "up to round-off (a struck vehicle at rest) is not negative."),
    _info("significant_rotation", "Significant rotation", "warning", "colm pim",
          f"COLM: a vehicle turns more than {ROTATION_WARN_DEG:g}° from separation to rest. PIM: more than "
          f"{100 * ROTATION_ENERGY_SHARE:g} % of the kinetic energy after impact is yaw. COLM ignores rotation "
          "(assumption 3): use PIM and compare."),
    _info("implausible_input", "Implausible magnitude", "warning", "colm pim point_mass",
          f"A speed above {PLAUSIBLE_SPEED_MPH:g} mph, or a vehicle lighter than {PLAUSIBLE_WEIGHT_LB[0]:g} lb "
          f"or heavier than {PLAUSIBLE_WEIGHT_LB[1]:,g} lb: the result is computed, but a typing slip or a wrong "
          "unit is likely. Check the inputs."),
    _info("crush_angle_assumed", "Crush angle assumed", "warning", "colm",
          "No crush angle Γ was given: e, μ and μc depend on it and are computed with Γ = 0 (n along +x). COLM "
          "itself (the impact speeds) does not depend on Γ. Give crush_angle, the direction of n from vehicle 1 "
          "into vehicle 2, to make e and μ mean what the collision did."),
    _info("lateral_momentum", "Momentum across the line", "warning", "colm",
          f"A collinear COLM case: the separation velocities carry momentum across the line of motion that the "
          f"approach had not (more than {100 * LATERAL_MOMENTUM_SHARE:g} % of the impulse), so momentum is not "
          "balanced across the line and vehicle 2's delta-V from its own velocities differs from |P|/m2. Check "
          "the departure directions."),
    _info("impact_point_off_outline", "Impact point off the outline", "warning", "pim",
          f"C lies more than {100 * OUTLINE_OUTSIDE_SHARE:g} % of the width outside the vehicle's outline, or "
          f"more than {100 * OUTLINE_INSIDE_SHARE:g} % of the width inside it (the outline is the length × width "
          "rectangle centred on the CG). C belongs on the contact surface, in the crush zone: check the impact "
          "point, the heading and the dimensions."),
    _info("crush_energy_mismatch", "Crush energy off the energy loss", "warning", "colm pim",
          f"The total CRASH3 crush energy of the vehicles differs from the worksheet's kinetic energy loss by "
          f"more than {100 * CRUSH_ENERGY_TOLERANCE:g} % of the loss: the speeds, the crush profiles or the "
          "stiffness coefficients do not agree. The message gives both totals."),
    _info("crush_force_angle", "Force far off the crushed face", "warning", "colm pim",
          f"A vehicle's PDOF is more than {CRUSH_FORCE_ANGLE_DEG:g}° off the normal of the face its crush "
          "profile was measured on: the CRASH3 force correction (1 + tan² α) is held at its value at "
          f"{CRUSH_FORCE_ANGLE_DEG:g}°. Check the crushed face and the force direction."),
    _info("undefined_value", "Undefined value", "warning", "colm pim point_mass",
          "A ratio the sheet shows is 0/0 for this case (μ = Pt/Pn with no normal impulse, μ as a percent of a "
          "zero μ0, ...): it is shown as n/a and the warning says which one and why."),
    _info("parallel_approach", "Parallel approach", "error", "colm",
          f"The approach directions are within {PARALLEL_LIMIT_DEG:g}° of parallel: Eq 5-6 cannot separate "
          "the two speeds. A collinear collision (rear-end, head-on) is solved with an assumed restitution or "
          "one known impact speed."),
    _info("not_collinear", "Not collinear", "error", "colm",
          f"A restitution or an impact speed was given to solve a collinear collision, but the approach "
          f"directions are more than {PARALLEL_LIMIT_DEG:g}° from parallel: COLM then finds both speeds from "
          "momentum alone; remove restitution and impact_speed."),
    _info("approach_along_face", "Approach along the object's face", "error", "colm",
          f"Against a fixed object with an assumed restitution: the approach direction is within "
          f"{PARALLEL_LIMIT_DEG:g}° of the object's face (or points away from it), so the normal rebound cannot "
          "give the impact speed. Check the approach angle and Γ, or give the impact speed."),
    _info("restitution_needed", "Restitution needed", "error", "colm",
          "A collinear collision, or one against a fixed object, is solved with an assumed restitution: with "
          "e = 0 the vehicles part together whatever their closing speed, so e = 0 cannot give the impact "
          "speed. Assume e > 0, or give one vehicle's impact_speed."),
    _info("travel_impossible", "Travel to rest impossible", "error", "colm",
          "Over a travel segment that speeds the vehicle up (downhill steeper than the braking can hold) the "
          "vehicle could not come to rest where the segments say: no speed at separation fits them."),
    _info("not_closing", "Not closing", "error", "colm pim point_mass",
          "The normal relative velocity v_rn is not negative: the vehicles are not approaching along n. n must "
          "point from vehicle 1 into vehicle 2: check Γ (Γ + 180° reverses n) and the velocities. With an "
          "assumed restitution the separation velocities must part along n."),
    _info("singular", "Singular impact equations", "error", "pim",
          "A − μB is not positive (or μ0 is undefined): choose |μ| closer to 0."),
    _info("non_finite", "Inputs out of numeric range", "error", "colm pim point_mass",
          "An output is not a finite number: the inputs overflow double precision (a mass of 1e308, say). "
          "Check the magnitudes and units of the inputs."),
])


def warning_codes(method: str) -> tuple[str, ...]:
    """Codes of the warnings worksheet ``method`` ("colm", "pim", "point_mass") can raise, in order:
    the keys of its result's ``flags``."""
    return tuple(c for c, i in CHECKS.items() if i.kind == "warning" and method in i.methods)


def info(code: str) -> CheckInfo:
    """The :class:`CheckInfo` of ``code`` (``KeyError`` for a code no worksheet has)."""
    return CHECKS[code]


class CollisionError(ValueError):
    """A case that is not a collision the method can describe (raised, never warned)."""

    def __init__(self, code: str, message: str, index: tuple | None = None, reason: str | None = None):
        super().__init__(message)
        self.code = code
        self.index = index      # the offending case in the broadcast inputs (None for a single case)
        self.reason = message if reason is None else reason     # the message without "case [i]: "


@dataclass(frozen=True)
class PhysicalWarning:
    """One physical check that fired.

    Attributes
    ----------
    code : str
        Stable identifier, e.g. ``"negative_restitution"``.
    message : str
        Plain-language explanation with the offending values.
    count : int
        Number of cases in which it fired (1 for a single case).
    """

    code: str
    message: str
    count: int = 1

    def to_dict(self) -> dict:
        return {"code": self.code, "message": self.message, "count": self.count}


@dataclass(frozen=True)
class Check:
    """A named mask and the function writing its message for one case or many."""

    code: str
    mask: np.ndarray
    single: Callable[[tuple], str]   # called with the index of the (first) case
    many: str                        # sentence used when several cases are flagged


def collect(checks: list[Check], valid: np.ndarray | None = None) -> tuple[tuple[PhysicalWarning, ...], Mapping[str, np.ndarray]]:
    """Turn checks into warnings (only those that fire) and a flags mapping."""
    warnings: list[PhysicalWarning] = []
    flags: dict[str, np.ndarray] = {}
    for chk in checks:
        mask = np.asarray(chk.mask, dtype=bool)
        if valid is not None:
            mask = mask & valid
        # a code checked twice (one check per vehicle) flags a case where either fired
        flags[chk.code] = mask | flags[chk.code] if chk.code in flags else mask
        n = int(np.count_nonzero(mask))
        if n == 0:
            continue
        idx = tuple(int(i) for i in np.argwhere(mask)[0]) if mask.ndim else ()
        if mask.size == 1:
            text = chk.single(idx)
        else:
            text = f"{n:,} of {mask.size:,} cases: {chk.many} First at index {list(idx)}: {chk.single(idx)}"
        warnings.append(PhysicalWarning(chk.code, text, n))
    return tuple(warnings), flags


def at(a, idx: tuple) -> float:
    """Element ``idx`` of the broadcast of ``a`` (numpy right-aligns shapes), as float."""
    if type(a) is float or type(a) is np.float64:       # one case's value (the scalar fast paths): no array
        return float(a)
    arr = np.asarray(a)
    if arr.ndim == 0:
        return float(arr)
    sub = idx[len(idx) - arr.ndim:]
    sub = tuple(0 if arr.shape[k] == 1 else i for k, i in enumerate(sub))
    return float(arr[sub])


def fmt(x: float, spec: str = ".3f") -> str:
    """A number for a message: ``format(x, spec)``, or 4 significant digits when it is huge or not finite
    (a message never prints 300 digits)."""
    x = float(x)
    return format(x, spec) if math.isfinite(x) and abs(x) < 1e9 else f"{x:.4g}"


def fmt_ratio(x: float) -> str:
    """An impulse ratio for a message: three decimals, or two significant digits where three decimals would
    show a ratio that is not zero as 0.000.

    >>> fmt_ratio(0.0159), fmt_ratio(1.7e-05), fmt_ratio(0.0)
    ('0.016', '1.7e-05', '0.000')
    """
    x = float(x)
    return f"{x:.2g}" if x != 0 and abs(x) < 0.0005 else fmt(x)


def overflowed(*arrays) -> np.ndarray:
    """True where any of ``arrays`` is not finite: the inputs overflowed before a rule could be judged."""
    out = np.zeros((), dtype=bool)
    for a in arrays:
        out = out | ~np.isfinite(a)
    return out


def overflow_message(what: str) -> Callable[[tuple], str]:
    return lambda i: (f"{what} is not a finite number for these inputs: they overflow double precision. Check "
                      "the magnitudes and units of the masses, inertias, distances, speeds and yaw rates.")


def ratio_flags(mu, mu_c):
    """The masks of the two impulse ratio checks, ``(beyond, opposite)``: the one rule every path applies
    (the general worksheets through this function, :mod:`crashcalc.scalar` and :mod:`crashcalc.kernels`
    on floats, with the same constants).

    ``beyond``: |mu| > |mu_c| (1 + :data:`RATIO_TOLERANCE`) + :data:`RATIO_ROUNDOFF`, where mu_c is not
    zero up to round-off and mu does not oppose it; ``opposite``: mu and mu_c of opposite signs, neither
    zero up to round-off.

    >>> [bool(m) for m in ratio_flags(0.5, 0.3)], [bool(m) for m in ratio_flags(-0.2, 0.3)]
    ([True, False], [False, True])
    >>> [bool(m) for m in ratio_flags(0.016, 0.0)], [bool(m) for m in ratio_flags(0.016, -1e-17)]
    ([False, False], [False, False])
    """
    a_mu, a_c = np.abs(mu), np.abs(mu_c)
    judged = a_c >= RATIO_ROUNDOFF
    opposite = judged & (np.sign(mu) * np.sign(mu_c) < 0) & (a_mu >= RATIO_ROUNDOFF)
    beyond = judged & (a_mu > a_c * (1 + RATIO_TOLERANCE) + RATIO_ROUNDOFF) & ~opposite
    return beyond, opposite


def not_closing(v_rn, v_rt, *speeds):
    """True where the normal relative velocity at C is not clearly negative (see CLOSING_EPS)."""
    with np.errstate(over="ignore", invalid="ignore"):    # an overflowing scale is judged, not warned
        scale = np.abs(v_rn) + np.abs(v_rt) + sum(np.abs(s) for s in speeds)
        return ~(v_rn < -CLOSING_EPS * scale)


def resolve_invalid(invalid: str, bad: np.ndarray, code: str, message: Callable[[tuple], str]) -> np.ndarray:
    """Apply the ``invalid`` policy to a hard-rule mask; return the mask for 'mask' mode."""
    if not isinstance(invalid, str) or invalid not in ("raise", "mask"):
        from .validation import quote
        raise ValueError(f"invalid: must be 'raise' or 'mask'; got {quote(invalid)}")
    bad = np.asarray(bad, dtype=bool)
    if invalid == "raise" and bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
        prefix = f"case {list(idx)}: " if bad.size > 1 else ""
        text = message(idx)
        raise CollisionError(code, prefix + text, idx if bad.size > 1 else None, reason=text)
    return bad
