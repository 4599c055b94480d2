"""Point-mass mechanics: the article's COLM worksheet (Part 1, Appendix A).

One function per published relation, named after the article's quantity, and
two worksheet functions that chain them:

* :func:`colm` -- reconstruct pre-impact speeds from post-impact travel to
  rest (skid to stop + conservation of linear momentum), with restitution,
  impulse, energy, delta-V and PDOF, as on the article's Fig. 3; beyond the
  article, from separation speeds entered directly or travel over segments
  (:func:`travel_speed_squared`), for collinear collisions with an assumed e
  or one known speed (:func:`collinear_restitution_speeds`), and against a
  fixed object (:func:`fixed_object_impact_speed`);
* :func:`impact` -- the forward point-mass impact: initial velocities, e and
  mu given, final velocities out.

Everything broadcasts over numpy arrays; scalars in give scalars out. Units are
any consistent system (``system="US"`` or ``"SI"`` only chooses the default
g and the 20 mph threshold of the low-speed check). Angles: see
:mod:`crashcalc.geometry`.
"""

from __future__ import annotations

import numpy as np

from . import checks as ck
from . import scalar
from .checks import Check
from .geometry import cosd, direction, norm, nt, nt_axes, polar, sind, xy
from .impact import (critical_point_mass_ratio, edr_delta_v, impulse_direction,
                     impulse_from_momentum, kinetic_energy, pdof, reduced_mass)
from .crush import read_crush_pair, vehicle_crush
from .results import COLMResult, Energy, Impulse, PointMassImpactResult, finite_outputs
from .units import check_system, label, speed_in, standard_gravity, to_display_speed
from .validation import InputError, case_shape, impulse_ratio_choice, number, pair, pair_numbers, quiet, vector_pairs


# ---------------------------------------------------------------- relations --

def travel_distance(x, y):
    """CG travel from separation to rest, d = sqrt(x^2 + y^2). Eq. (1)-(2) of [1].

    >>> round(float(travel_distance(42.0, 52.0)), 2), round(float(travel_distance(32.0, 36.0)), 2)
    (66.84, 48.17)
    """
    return norm(x, y)


def departure_angle(x, y):
    """Post-impact direction of motion phi = atan2(y, x) of the travel to rest [deg].

    >>> round(float(departure_angle(42.0, 52.0)), 1), round(float(departure_angle(32.0, 36.0)), 1)
    (51.1, 48.4)
    """
    return direction(x, y)


def skid_to_stop_speed(distance, drag_factor, g):
    """Speed at separation of a vehicle that slides ``distance`` to rest, V = sqrt(2 g f d). Eq. (3)-(4) of [1].

    Parameters
    ----------
    distance : array_like
        Travel from separation to rest [length].
    drag_factor : array_like
        Drag factor f [-].
    g : array_like
        Acceleration of gravity [length/s^2].

    Examples
    --------
    >>> round(float(skid_to_stop_speed(66.84, 0.70, 32.174)), 1)
    54.9
    """
    return np.sqrt(2.0 * g * drag_factor * distance)


def colm_determinant(m1, m2, theta1, theta2):
    """Determinant of Eq. (5)-(6), m1 m2 (cos th1 sin th2 - sin th1 cos th2).

    Zero when the approach directions are parallel: COLM then cannot separate
    the two speeds.

    >>> f"{float(colm_determinant(77.70, 77.70, 0.0, 90.0)):.2E}"
    '6.04E+03'
    """
    return m1 * m2 * sind(theta2 - theta1)


def colm_impact_speeds(m1, m2, V1, V2, phi1, phi2, theta1, theta2):
    """Pre-impact speeds from conservation of linear momentum. Eq. (A1), (A2) of [1].

    Parameters
    ----------
    m1, m2 : array_like
        Masses [mass].
    V1, V2 : array_like
        Separation speeds [speed].
    phi1, phi2 : array_like
        Post-impact directions of motion [deg].
    theta1, theta2 : array_like
        Pre-impact directions of motion [deg].

    Returns
    -------
    v1, v2 : ndarray
        Speeds along theta1 and theta2 [speed]; negative means the vehicle moved
        opposite to its stated direction.

    Examples
    --------
    >>> v1, v2 = colm_impact_speeds(77.70, 77.70, 54.87, 46.58, 51.07, 48.37, 0.0, 90.0)
    >>> round(float(v1), 1), round(float(v2), 1)
    (65.4, 77.5)
    """
    c1, s1, c2, s2 = cosd(theta1), sind(theta1), cosd(theta2), sind(theta2)
    r1 = m1 * V1 * cosd(phi1) + m2 * V2 * cosd(phi2)      # x momentum, "R1" on Fig. 3
    r2 = m1 * V1 * sind(phi1) + m2 * V2 * sind(phi2)      # y momentum, "R2" on Fig. 3
    s = c1 * s2 - s1 * c2
    v1 = (r1 * s2 - r2 * c2) / (m1 * s)                   # Eq. (A1)
    v2 = (r1 * s1 - r2 * c1) / (m2 * (c2 * s1 - s2 * c1))  # Eq. (A2)
    return v1, v2


def restitution(V1n, V2n, v1n, v2n):
    """Coefficient of restitution e = -(V2n - V1n) / (v2n - v1n). Eq. (7), (A16) of [1].

    >>> round(float(restitution(34.48, 30.95, 65.42, 0.0)), 3)
    -0.054
    """
    return -(V2n - V1n) / (v2n - v1n)


def impulse_ratio(Pn, Pt):
    """Impulse ratio mu = Pt / Pn. Eq. (15), (A17) of [1].

    >>> round(float(impulse_ratio(-2405.19, 2977.93)), 3)
    -1.238
    """
    return Pt / Pn


def velocity_ratio(v1n, v1t, v2n, v2t):
    """Ratio of tangential to normal relative velocity, r = (v2t - v1t)/(v2n - v1n). Eq. (14), (A19) of [1].

    >>> round(float(velocity_ratio(61.89, 0.0, 0.0, 73.13)), 2)
    -1.18
    """
    return (v2t - v1t) / (v2n - v1n)


def energy_loss_eq12(mbar, v1n, v2n, e, mu, r):
    """Kinetic energy loss of a point-mass impact. Eq. (12), (A7) of [1].

    KE_loss = 1/2 mbar (v2n - v1n)^2 (1 + e) [(1 - e) + 2 mu r - (1 + e) mu^2]

    It equals the direct difference of the kinetic energies before and after.

    >>> round(float(energy_loss_eq12(38.85, 61.89, 0.0, 0.0, -1.238, -1.1816)))
    178051
    """
    return 0.5 * mbar * (v2n - v1n) ** 2 * (1.0 + e) * ((1.0 - e) + 2.0 * mu * r - (1.0 + e) * mu ** 2)


def grade_deceleration(drag_factor, grade, braking, g):
    """Deceleration of a sliding vehicle on a grade, a = g (b f + G) / sqrt(1 + G^2) [length/s^2].

    ``grade`` G is rise over run, positive uphill in the direction of travel;
    ``braking`` b is the share of the drag factor f the tires develop (1: all
    wheels locked). On a slope of angle beta (tan beta = G) the normal force is
    m g cos(beta), so friction decelerates by b f g cos(beta) and gravity by
    g sin(beta). The textbook form a = g (b f + G) drops the cos(beta): it is
    0.5 % high at a 10 % grade. A negative a (downhill steeper than the
    braking holds) speeds the vehicle up.

    >>> round(float(grade_deceleration(0.7, 0.0, 1.0, 32.174)), 3), round(float(grade_deceleration(0.7, 0.1, 1.0, 9.81)), 4)
    (22.522, 7.8091)
    """
    return g * (braking * drag_factor + grade) / np.sqrt(1.0 + grade * grade)


def travel_speed_squared(segments, g):
    """Square of the speed at separation of a vehicle that travels ``segments`` to rest, and the least
    square of the speed at the start of any segment (negative: the travel is not possible).

    ``segments`` are ``(distance, drag_factor, grade, braking)`` in the order driven; the speed is found
    from rest backwards, V_start^2 = V_end^2 + 2 a d on each (Eq. 3-4 with the deceleration of
    :func:`grade_deceleration`). One level segment is the skid to stop of Eq. (3)-(4).

    >>> v2, least = travel_speed_squared([(30.0, 0.7, 0.0, 1.0), (20.0, 0.4, -0.05, 1.0)], 32.174)
    >>> round(float(np.sqrt(v2)), 2), bool(least >= 0)
    (42.44, True)
    """
    v2 = 0.0
    least = np.inf
    for d, f, grade, braking in reversed(list(segments)):
        v2 = v2 + 2.0 * grade_deceleration(f, grade, braking, g) * d
        least = np.minimum(least, v2)
    return v2, least


def collinear_restitution_speeds(m1, m2, V1u, V2u, e):
    """Pre-impact velocities along the line of a collinear collision from an assumed restitution.

    Momentum along the line, m1 v1u + m2 v2u = m1 V1u + m2 V2u (Eq. 5), and
    restitution, v2u - v1u = -(V2u - V1u) / e (Eq. 7), with u the line of motion.

    >>> [round(float(v), 3) for v in collinear_restitution_speeds(1500.0, 2500.0, 1.6667, 15.0, 0.5)]
    [26.667, 0.0]
    """
    closing = -(V2u - V1u) / e                         # Eq. (7) solved for v2u - v1u
    v1u = (m1 * V1u + m2 * V2u - m2 * closing) / (m1 + m2)
    return v1u, v1u + closing


def fixed_object_impact_speed(V1n, e, cos_approach):
    """Impact speed of a vehicle against a fixed object from an assumed restitution.

    At C the object stays at rest, so Eq. (7) reads V_1n = -e v_1n; the vehicle
    approaches along theta_1 with cos(theta_1 - Gamma) = ``cos_approach``, so
    v_1 = -V_1n / (e cos(theta_1 - Gamma)).

    >>> round(float(fixed_object_impact_speed(-3.0, 0.2, 1.0)), 3)
    15.0
    """
    return -V1n / (e * cos_approach)


# ------------------------------------------------------------------ helpers --

def masses(mass, weight, g, field_prefix="", fixed2=False):
    """Per-vehicle masses from either ``mass`` or ``weight`` (weight / g).

    With ``fixed2`` vehicle 2 is a fixed object: its entry must be None, and its
    mass is returned as ``inf`` (the limit the mechanics take exactly).
    """
    if (mass is None) == (weight is None):
        raise ValueError(f"{field_prefix}mass: give either mass or weight for the vehicles, not both or neither")
    name, value = ("mass", mass) if mass is not None else ("weight", weight)
    if fixed2:
        first, second = fixed_pair(name, value)
        m1 = number(f"{name}[0]", first, low=0, low_open=True)
        return (m1 if name == "mass" else m1 / g), np.inf
    if name == "mass":
        return pair_numbers("mass", mass, low=0, low_open=True)
    w1, w2 = pair_numbers("weight", weight, low=0, low_open=True)
    with np.errstate(over="ignore"):       # a huge weight over a tiny g: refused as non-finite later
        return w1 / g, w2 / g


def fixed_pair(field, value, what: str = ""):
    """A per-vehicle input of which vehicle 2, a fixed object, has none: ``(value 1, None)``."""
    first, second = pair(field, value)
    if second is not None:
        raise InputError(f"{field}[1]", f"vehicle 2 is a fixed object (fixed2=True): it has no {what or field}; "
                                        "give None")
    return first, second


def optional_pair(field, value):
    """A per-vehicle input whose parts may be None (``(None, 12.0)``); None for no input at all."""
    return (None, None) if value is None else pair(field, value)


def stack2(a, b):
    """Stack per-vehicle values on a new leading axis after broadcasting them together."""
    a, b = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    return np.stack([a, b])


def vec2(x1, y1, x2, y2):
    """(2, 2, ...) array: [[x1, y1], [x2, y2]]."""
    arrs = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x1, y1, x2, y2)))
    return np.stack([np.stack(arrs[:2]), np.stack(arrs[2:])])


def scalarize(x):
    """0-d arrays become numpy scalars; everything else is returned as is."""
    x = np.asarray(x)
    return x[()] if x.ndim == 0 else x


def with_nan(x, bad):
    """``x`` as float with NaN where ``bad`` (the cases refused under invalid='mask')."""
    x = np.asarray(x, dtype=float)
    if not np.any(bad):
        return x
    return np.where(bad, np.nan, x)


def nan_builders(bad):
    """The three ways a worksheet hands out its outputs, each with NaN where ``bad``:
    one value per case, per-vehicle pairs, and per-vehicle vectors.

    Each part is broadcast with ``bad`` before the parts are stacked, so that an
    output that does not depend on the varied inputs (COLM's impact speeds over
    crush angles, say) still gets one entry per case, with NaN only where that
    case was refused.
    """
    def one(x):
        return scalarize(with_nan(x, bad))

    def pair(a, b):
        *parts, mask = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float), bad)
        return with_nan(np.stack(parts), mask)

    def vectors(x1, y1, x2, y2):
        *parts, mask = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x1, y1, x2, y2)), bad)
        return with_nan(np.stack([np.stack(parts[:2]), np.stack(parts[2:])]), mask)

    return one, pair, vectors


def low_speed_limit(system: str) -> float:
    """20 mph in the system's speed unit: below this closing speed tire forces matter."""
    return speed_in(system, 20.0, "mph")


def low_speed_check(closing, system, where, tangential=0.0):
    """The closing-speed check shared by the worksheets; ``where`` is " at C" or "".

    It judges the whole relative speed at the contact, sqrt(v_rn^2 + v_rt^2):
    a car sliding along a small-overlap barrier at 40 mph closes at only some
    10 mph along n, but the contact force is anything but small. The message
    reports the normal part as well.
    """
    limit = low_speed_limit(system)
    unit, disp = label("speed", system), label("speed_display", system)
    speed = norm(closing, tangential)
    shown = lambda x: float(to_display_speed(abs(x), system))  # noqa: E731
    return Check(
        "low_closing_speed", speed < limit,
        lambda i: (f"Relative speed{where} is {ck.at(speed, i):.2f} {unit} ({shown(ck.at(speed, i)):.1f} {disp}; "
                   f"its normal part, the closing speed v_rn, is {abs(ck.at(closing, i)):.2f} {unit}, "
                   f"{shown(ck.at(closing, i)):.1f} {disp}), under about 20 mph: tire and other external forces "
                   "are no longer negligible next to the contact force, so impact mechanics (assumption 2) may "
                   "not hold."),
        f"relative speed{where} under about 20 mph: external forces may not be negligible.")


def plausibility_check(system: str, masses, speeds, what: str):
    """Warning for magnitudes no real collision has (checks.PLAUSIBLE_*): speeds of ``what`` above about
    200 mph, vehicles under 100 lb or over 200,000 lb."""
    from .units import quantity_in
    vmax = speed_in(system, ck.PLAUSIBLE_SPEED_MPH, "mph")
    mlo, mhi = (quantity_in(system, "mass", w, "lb") for w in ck.PLAUSIBLE_WEIGHT_LB)
    fast = [np.abs(v) > vmax for v in speeds]
    odd = [np.zeros((), bool) if m is None else (m < mlo) | (m > mhi) for m in masses]   # None: a fixed object
    unit, disp = label("speed", system), label("speed_display", system)

    def message(i):
        parts = []
        for k, v in enumerate(speeds):
            if ck.at(fast[k], i):
                x = abs(ck.at(v, i))
                parts.append(f"the {what} of vehicle {k + 1} is {ck.fmt(x, ',.1f')} {unit} "
                             f"({ck.fmt(float(to_display_speed(x, system)), ',.0f')} {disp})")
        for k, m in enumerate(masses):
            if ck.at(odd[k], i):
                lb = ck.at(m, i) / quantity_in(system, "mass", 1.0, "lb")
                parts.append(f"vehicle {k + 1} has the mass of {ck.fmt(lb, ',.1f')} lb")
        return ("Implausible magnitude: " + "; ".join(parts) + f". Real collisions stay under about "
                f"{ck.PLAUSIBLE_SPEED_MPH:g} mph, between {ck.PLAUSIBLE_WEIGHT_LB[0]:g} lb and "
                f"{ck.PLAUSIBLE_WEIGHT_LB[1]:,g} lb: check for a typing slip or a wrong unit.")

    mask = np.zeros((), dtype=bool)
    for m in (*fast, *odd):
        mask = mask | m
    return Check("implausible_input", mask, message, "implausible speeds or masses: check the inputs.")


def energy_gain_check(loss, initial):
    return Check(
        "energy_gained", loss < -ck.ROUNDOFF * np.abs(initial),
        lambda i: (f"Kinetic energy is gained ({ck.fmt(-ck.at(loss, i), ',.1f')} more after than before): "
                   "a collision can only lose kinetic energy, so these inputs are not physical."),
        "kinetic energy gained, which a collision cannot do.")


def ratio_checks(mu, mu_c, name="μc", note=None):
    """Impulse ratio beyond the critical ratio, or of the opposite sign. ``note(i)``, if given, is added to the
    message of case ``i`` (that both ratios assume Gamma = 0, say)."""
    note = note or (lambda i: "")
    beyond, opposite = ck.ratio_flags(mu, mu_c)        # a critical ratio that is round-off is not judged
    return [
        Check("impulse_ratio_beyond_critical", beyond,
              lambda i: (f"|μ| = {ck.fmt_ratio(abs(ck.at(mu, i)))} exceeds the critical ratio |{name}| = "
                         f"{ck.fmt_ratio(abs(ck.at(mu_c, i)))}: there is more tangential impulse than sliding at "
                         "the contact can supply, so the tangential relative velocity reverses." + note(i)),
              f"|μ| above the critical ratio |{name}|: more tangential impulse than sliding can supply."),
        Check("impulse_ratio_opposite", opposite,
              lambda i: (f"μ = {ck.fmt_ratio(ck.at(mu, i))} has the opposite sign of the critical ratio {name} = "
                         f"{ck.fmt_ratio(ck.at(mu_c, i))}: the tangential impulse would speed up sliding at the "
                         "contact instead of resisting it." + note(i)),
              f"μ of the opposite sign to {name}: the tangential impulse speeds up sliding."),
    ]


def closing_message(v_rn, system, where="", v_rt=None, assumed_e=None):
    """The not-closing message; ``assumed_e`` marks the cases whose speeds came from an assumed restitution."""
    unit = label("speed", system)

    def message(i):
        if assumed_e is not None and ck.at(assumed_e, i):
            return (f"not closing{where}: with the assumed restitution the impact speeds follow from the separation "
                    f"velocities, which do not part along n (they give v_rn = {ck.fmt(ck.at(v_rn, i))} {unit}, not "
                    "negative): after the impact vehicle 2 must move away from vehicle 1 along n (against a fixed "
                    "object, vehicle 1 must rebound). n must point from vehicle 1 into vehicle 2: check the crush "
                    "angle Gamma (Gamma + 180 reverses n) and the departure directions.")
        vn = ck.at(v_rn, i)
        if vn < 0:      # negative, but negligible next to the other velocities (checks.CLOSING_EPS)
            other = (f" and the tangential relative velocity v_rt = {ck.fmt(ck.at(v_rt, i), '.4g')} {unit}"
                     if v_rt is not None else "")
            state = (f"the normal relative velocity v_rn = {ck.fmt(vn)} {unit} is negligible next to the "
                     f"speeds{other}, so the vehicles are not clearly approaching each other along n.")
        else:
            state = (f"the normal relative velocity v_rn = {ck.fmt(vn)} {unit} is not negative, so the "
                     "vehicles are not approaching each other along n.")
        return (f"not closing{where}: {state} n must point from vehicle 1 into vehicle 2: check the crush angle "
                "Gamma (Gamma + 180 reverses n), the velocities and the yaw rates.")

    return message


# --------------------------------------------------------------- worksheets --

@quiet(fast=scalar.colm)         # one case of plain numbers: the same result without numpy's fixed costs
def colm(*, approach_angle, mass=None, weight=None, drag_factor=None, rest=None, rest_distance=None,
         departure_angle_deg=None, separation_speed=None, travel=None, impact_speed=None, restitution=None,
         fixed2: bool = False, heading=None, rotation=None, crush=None, crush_angle=None, g=None,
         system: str = "SI", invalid: str = "raise") -> COLMResult:
    """The COLM worksheet: pre-impact speeds from the vehicles' motion after separation.

    Each vehicle's separation velocity comes from one of: its travel to rest
    with one drag factor (``rest``, or ``rest_distance`` with
    ``departure_angle_deg``; Eq. 1-4), its travel over several segments
    (``travel``, with ``departure_angle_deg``), or its separation speed entered
    directly (``separation_speed``, with ``departure_angle_deg``). Then:

    * directions of approach more than 1 deg from parallel: both impact speeds
      from conservation of linear momentum (Eq. 5-6, A1-A2); ``restitution`` is
      then not used (e is computed) and ``impact_speed`` is refused;
    * a collinear collision (rear-end, head-on: directions within 1 deg of
      parallel): momentum along the line gives one equation, so it needs one
      more: an assumed ``restitution`` e > 0 (Eq. 7 along the line) or one
      vehicle's known ``impact_speed``. n lies along the line of motion: along
      theta_1, turned so that it points from vehicle 1 into vehicle 2 (vehicle 1
      is behind when it is the faster along the line), unless ``crush_angle``
      gives it (along the line);
    * vehicle 2 a fixed object (``fixed2``): momentum is not conserved (the
      object, anchored to the ground, takes the impulse), so vehicle 1's impact
      speed comes from its known ``impact_speed`` or from an assumed
      ``restitution`` e > 0 at C: V_1n = -e v_1n along the object's normal
      ``crush_angle`` (required). The object stays at rest; its mass is
      infinite.

    With e = 0 the vehicles part together (or the vehicle stays on the object)
    whatever the closing speed, so an assumed e = 0 cannot give an impact
    speed: such a case is refused (``restitution_needed``).

    Parameters
    ----------
    approach_angle : (theta1, theta2)
        Pre-impact directions of motion [deg]; theta2 None for a fixed object.
    mass, weight : (m1, m2) or (W1, W2)
        Give one: masses [mass], or weights [force] divided by ``g``; vehicle 2's None when fixed.
    drag_factor : (f1, f2), optional
        Drag factors from separation to rest [-], each in (0, 2], for a travel to rest given by
        ``rest`` or ``rest_distance`` (an entry None for a vehicle given otherwise).
    rest : ((x1, y1), (x2, y2)), optional
        CG travel from separation to rest [length] (an entry None for a vehicle given otherwise).
    rest_distance, departure_angle_deg : (d1, d2), (phi1, phi2), optional
        The same travel as a distance [length] >= 0 and a direction [deg]. ``departure_angle_deg``
        is also the direction of motion after separation for ``separation_speed`` and ``travel``.
    separation_speed : (V1, V2), optional
        Speeds just after separation [speed] >= 0, entered directly (from video, say).
    travel : (segments1, segments2), optional
        Travel to rest over segments, in the order driven: each a mapping with ``distance``
        [length] > 0, ``drag_factor`` [-] in (0, 2], ``grade`` [-] rise/run in [-1, 1] (default 0,
        positive uphill) and ``braking`` [-] in [0, 1] (default 1). See :func:`grade_deceleration`.
    impact_speed : (v1, v2), optional
        A known pre-impact speed [speed] >= 0 along the approach angle: one vehicle's, for a collinear
        collision or against a fixed object.
    restitution : float, optional
        Assumed e [-] in (0, 1] for a collinear collision or a fixed object; ignored elsewhere.
    fixed2 : bool
        Vehicle 2 is a fixed object (barrier, pole).
    heading : (h1, h2), optional
        Headings for the PDOF [deg]; default: the approach angles (a fixed object: Gamma + 180, its
        face towards vehicle 1).
    rotation : (r1, r2), optional
        Heading change from separation to rest [deg], only for the rotation check.
    crush : (c1, c2), optional
        Measured crush for the CRASH3 crush energy and EES, both vehicles or neither (a fixed
        object has none): mappings of A [force/length] >= 0, B [force/length^2] > 0, width
        [length] > 0, profile (2, 4 or 6 depths [length] >= 0) and face ("front", "rear", "left",
        "right"); see :mod:`crashcalc.crush`.
    crush_angle : float, optional
        Gamma, direction of the normal n [deg]; n points from vehicle 1 into vehicle 2. e and mu
        depend on it; when it is not given they are computed with Gamma = 0 and a
        ``crush_angle_assumed`` warning says so (collinear: along the line, no warning).
    g : float, optional
        Gravity [length/s^2]; default standard gravity in ``system``.
    system : {"SI", "US"}
        Consistent unit system of the inputs (kg-m-s or slug-ft-s).
    invalid : {"raise", "mask"}
        On a case that is not a collision COLM can solve (parallel approach,
        not closing, ...), raise :class:`crashcalc.checks.CollisionError`, or
        mark it in ``valid`` and set its outputs to NaN.

    Returns
    -------
    COLMResult

    Examples
    --------
    The article's Example 1 continued (f1 = 0.564):

    >>> res = colm(weight=(2500, 2500), drag_factor=(0.564, 0.70), rest=((42, 52), (32, 36)),
    ...            approach_angle=(0, 90), crush_angle=0, system="US")
    >>> [round(float(v), 2) for v in res.impact_speed]
    [61.89, 73.13]
    >>> round(float(res.restitution), 2) + 0.0, round(float(res.impulse_ratio), 2)
    (0.0, -1.24)
    >>> [round(float(p), 1) for p in res.pdof]
    [51.1, -38.9]

    A rear-end collision: vehicle 2 was stopped, both move off together at 15 m/s:

    >>> res = colm(mass=(3000, 1000), approach_angle=(0, 0), separation_speed=(15, 15),
    ...            departure_angle_deg=(0, 0), impact_speed=(None, 0))
    >>> round(float(res.impact_speed[0]), 6), round(float(res.energy.loss), 6)
    (20.0, 150000.0)
    """
    system = check_system(system, "system")
    g = number("g", standard_gravity(system) if g is None else g, low=0, low_open=True)
    fixed2 = _flag("fixed2", fixed2)
    m1, m2 = masses(mass, weight, g, fixed2=fixed2)
    th1, th2 = _approach(approach_angle, fixed2)
    # every array input broadcasts to one shape of cases (named, before numpy's own message could show)
    case_shape(g=g, **{"mass" if mass is not None else "weight": (m1, m2)}, approach_angle=(th1, th2),
               **{name: optional_pair(name, value) for name, value in (
                   ("drag_factor", drag_factor), ("rest", rest), ("rest_distance", rest_distance),
                   ("departure_angle_deg", departure_angle_deg), ("separation_speed", separation_speed),
                   ("impact_speed", impact_speed), ("heading", heading), ("rotation", rotation)) if value is not None},
               **{name: value for name, value in (("crush_angle", crush_angle), ("restitution", restitution))
                  if value is not None})
    sep = [_separation(k, g, drag_factor, rest, rest_distance, departure_angle_deg, separation_speed, travel)
           for k in ((0,) if fixed2 else (0, 1))]
    if fixed2:
        for name, value in (("drag_factor", drag_factor), ("rest", rest), ("rest_distance", rest_distance),
                            ("departure_angle_deg", departure_angle_deg), ("separation_speed", separation_speed),
                            ("travel", travel)):
            if optional_pair(name, value)[1] is not None:
                raise InputError(f"{name}[1]", "vehicle 2 is a fixed object (fixed2=True): it does not move; "
                                               "give None")
        sep.append(_Separation.at_rest())
    known = _known_speeds(impact_speed, fixed2)
    e_assumed = None if restitution is None else number("restitution", restitution, low=0, high=1)
    gam_given = crush_angle is not None
    gam_in = number("crush_angle", crush_angle) if gam_given else np.zeros(())
    if fixed2 and not gam_given:
        raise InputError("crush_angle", "missing; against a fixed object e and the impact speed need Γ, the "
                                        "direction of the normal of the object's face at C, from vehicle 1 into it")
    rot1, rot2 = (0.0, 0.0) if rotation is None else pair("rotation", rotation)
    rot1 = number("rotation[0]", rot1)
    rot2 = np.zeros(()) if fixed2 and rot2 is None else number("rotation[1]", rot2)
    h2_default = gam_in + 180.0 if fixed2 else th2          # a fixed object's face looks at vehicle 1
    h1, h2 = (th1, h2_default) if heading is None else _headings(heading, th1, h2_default)
    (V1, phi1), (V2, phi2) = (sep[0].speed, sep[0].angle), (sep[1].speed, sep[1].angle)

    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        V1x, V1y = polar(V1, phi1)
        V2x, V2y = (np.zeros(()), np.zeros(())) if fixed2 else polar(V2, phi2)
        if fixed2:
            solved = _fixed_solution(m1, V1x, V1y, th1, gam_in, known, e_assumed)
        else:
            solved = _two_vehicle_solution(m1, m2, V1x, V1y, V2x, V2y, phi1, phi2, V1, V2, th1, th2, known,
                                           e_assumed, gam_in, gam_given)
        v1, v2, gam = solved.v1, solved.v2, solved.gamma
        v1x, v1y = polar(v1, th1)
        v2x, v2y = (np.zeros(()), np.zeros(())) if fixed2 else polar(v2, th2)
        rot = nt_axes(gam)
        v1n, v1t = nt(v1x, v1y, rot)                                       # Eq. (A8)-(A9)
        v2n, v2t = nt(v2x, v2y, rot)                                       # Eq. (A10)-(A11)
        V1n, V1t = nt(V1x, V1y, rot)                                       # Eq. (A12)-(A13)
        V2n, V2t = nt(V2x, V2y, rot)                                       # Eq. (A14)-(A15)
        v_rn, v_rt = v2n - v1n, v2t - v1t
        overflow = ~solved.refused & ck.overflowed(v_rn, v_rt, v1, v2)
        not_closing = ~solved.refused & ~overflow & ck.not_closing(v_rn, v_rt, V1, V2)

    bad = solved.resolve(invalid)
    for s_ in sep:
        bad = bad | s_.resolve(invalid)
    bad = bad | ck.resolve_invalid(invalid, overflow & ~bad, "non_finite", ck.overflow_message("The impact speed"))
    bad = bad | ck.resolve_invalid(invalid, not_closing & ~bad, "not_closing",
                                   closing_message(v_rn, system, v_rt=v_rt, assumed_e=solved.uses_e))
    valid = ~bad

    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        px = impulse_from_momentum(m1, V1x, v1x)                              # Eq. (8), (A3)
        py = impulse_from_momentum(m1, V1y, v1y)                              # Eq. (10), (A4)
        pn, pt = nt(px, py, rot)                                           # Eq. (A5)-(A6)
        pmag = norm(px, py)                                               # Eq. (16)
        alpha = impulse_direction(px, py)                                     # Eq. (17)
        e = restitution_of(V1n, V2n, v1n, v2n)                                # Eq. (7)
        mu = impulse_ratio(pn, pt)                                            # Eq. (15)
        r = velocity_ratio(v1n, v1t, v2n, v2t)                                # Eq. (14)
        mbar = m1 if fixed2 else reduced_mass(m1, m2)                         # Eq. (13); m2 -> inf
        mu_c = critical_point_mass_ratio(r, e)
        t0 = kinetic_energy(m1, v1x, v1y) + (0.0 if fixed2 else kinetic_energy(m2, v2x, v2y))
        t1 = kinetic_energy(m1, V1x, V1y) + (0.0 if fixed2 else kinetic_energy(m2, V2x, V2y))
        loss = t0 - t1
        loss12 = energy_loss_eq12(mbar, v1n, v2n, e, mu, r)                   # Eq. (12), (A7)
        pct = 100.0 * loss / t0
        dv1, dv2 = pmag / m1, (np.zeros(()) if fixed2 else pmag / m2)
        pd1, pd2 = pdof(h1, alpha), pdof(h2, alpha + 180.0)
        momentum = ((m1 * V1x, m1 * V1y) if fixed2 else (m1 * V1x + m2 * V2x, m1 * V1y + m2 * V2y))
        det = np.full(np.shape(m1), np.nan) if fixed2 else colm_determinant(m1, m2, th1, th2)
        across = np.abs(m1 * (V1t - v1t) + (0.0 if fixed2 else m2 * (V2t - v2t)))
        across_share = across / pmag
        across_floor = ck.ROUNDOFF * (m1 * V1 + (0.0 if fixed2 else m2 * V2))   # round-off of the momenta
        energies = _crush_outputs(crush, fixed2, (pd1, pd2), (m1, m2))

    with np.errstate(all="ignore"):
        checks = _colm_checks(e, mu, mu_c, loss, t0, v_rn, v_rt, system, solved, th1, th2, v1, v2, rot1, rot2,
                              gam_given, across, pmag, across_share, across_floor)
        checks.insert(-2, plausibility_check(system, (m1, None if fixed2 else m2), (v1, v2), "impact speed"))
        checks += crush_checks(energies, loss, system)
    warnings, flags = ck.collect(checks, valid)

    nan, nan2, nanv = nan_builders(bad)
    f1, f2 = sep[0].drag_factor, sep[1].drag_factor
    d1, d2 = sep[0].distance, sep[1].distance
    crush_e, crush_v = (None, None) if energies is None else (nan2(*energies[0]), nan2(*energies[1]))
    na_drag = (sep[0].no_drag, sep[1].no_drag)
    return finite_outputs(COLMResult(
        system=system, mass=stack2(m1, m2), gravity=scalarize(g), crush_angle=scalarize(gam),
        drag_factor=stack2(f1, f2),
        travel_distance=stack2(d1, d2), departure_angle=stack2(phi1, phi2),
        separation_speed=stack2(V1, V2), separation_velocity=vec2(V1x, V1y, V2x, V2y),
        approach_angle=stack2(th1, th2), heading=stack2(h1, h2),
        determinant=scalarize(det), momentum=stack2(*momentum),
        impact_speed=nan2(v1, v2), impact_velocity=nanv(v1x, v1y, v2x, v2y),
        impact_velocity_nt=nanv(v1n, v1t, v2n, v2t), separation_velocity_nt=vec2(V1n, V1t, V2n, V2t),
        closing_velocity=nan2(v_rn, v_rt),
        restitution=nan(e), impulse_ratio=nan(mu), velocity_ratio=nan(r), reduced_mass=scalarize(mbar),
        critical_impulse_ratio=nan(mu_c),
        impulse=Impulse(nan(px), nan(py), nan(pn), nan(pt), nan(pmag), nan(alpha)),
        energy=Energy(nan(t0), scalarize(t1), nan(loss), nan(pct), loss_eq12=nan(loss12)),
        delta_v=nan2(dv1, dv2), pdof=nan2(pd1, pd2),
        edr_delta_v=nan2(edr_delta_v(dv1, pd1), edr_delta_v(dv2, pd2)),
        crush_energy=crush_e, energy_equivalent_speed=crush_v, fixed=np.array([False, fixed2]),
        valid=scalarize(valid), warnings=warnings, flags=flags,
    ), invalid, undefined=COLM_UNDEFINED, not_applicable={
        "mass": (False, fixed2), "drag_factor": na_drag, "travel_distance": na_drag,
        "departure_angle": (False, fixed2), "approach_angle": (False, fixed2), "determinant": fixed2,
    })


#: COLM ratios that are 0/0 in some physical cases, and why.
COLM_UNDEFINED = {
    "impulse_ratio": "the normal impulse Pn is zero, so μ = Pt/Pn has no value",
    "critical_impulse_ratio": "e = -1, so μc = r/(1 + e) has no value",
}

restitution_of = restitution     # the relation, under a name the worksheet's argument does not shadow


def _flag(field, value) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(field, f"must be True or False; got {value!r}")
    return bool(value)


def _approach(approach_angle, fixed2):
    if fixed2:
        first, _ = fixed_pair("approach_angle", approach_angle, "approach direction")
        return number("approach_angle[0]", first), np.full((), np.nan)
    return pair_numbers("approach_angle", approach_angle)


def _headings(heading, h1_default, h2_default):
    a, b = pair("heading", heading)
    return (h1_default if a is None else number("heading[0]", a)), (h2_default if b is None else number("heading[1]", b))


def _known_speeds(impact_speed, fixed2):
    """Known impact speeds (v1 or None, v2 or None); at most one vehicle's."""
    a, b = optional_pair("impact_speed", impact_speed)
    if a is not None and b is not None:
        raise InputError("impact_speed", "give the known impact speed of one vehicle only; with both known, "
                                         "momentum is over-determined")
    if fixed2 and b is not None:
        raise InputError("impact_speed[1]", "vehicle 2 is a fixed object (fixed2=True): it has no impact speed")
    return (None if a is None else number("impact_speed[0]", a, low=0),
            None if b is None else number("impact_speed[1]", b, low=0))


class _Separation:
    """One vehicle's state after separation: speed, direction, the travel behind it, and its hard rule."""

    def __init__(self, speed, angle, distance, drag_factor, no_drag=False, impossible=None, message=None):
        self.speed, self.angle, self.distance, self.drag_factor = speed, angle, distance, drag_factor
        self.no_drag = no_drag              # drag factor and travel distance have no value (speed entered)
        self.impossible, self.message = impossible, message

    @classmethod
    def at_rest(cls):
        nan = np.full((), np.nan)
        return cls(np.zeros(()), nan, nan, nan, no_drag=True)

    def resolve(self, invalid):
        if self.impossible is None:
            return np.zeros((), bool)
        return ck.resolve_invalid(invalid, self.impossible, "travel_impossible", self.message)


def _separation(k, g, drag_factor, rest, rest_distance, departure, separation_speed, travel):
    """Vehicle k's separation speed and direction from the one input form it is given in."""
    forms = {"rest": optional_pair("rest", rest)[k], "rest_distance": optional_pair("rest_distance", rest_distance)[k],
             "separation_speed": optional_pair("separation_speed", separation_speed)[k],
             "travel": optional_pair("travel", travel)[k]}
    given = [name for name, v in forms.items() if v is not None]
    if len(given) != 1:
        raise InputError(f"{given[1]}[{k}]" if len(given) > 1 else f"rest[{k}]",
                         f"give vehicle {k + 1}'s separation in one form: rest=(x, y), or rest_distance, "
                         "separation_speed or travel, each with departure_angle_deg; got "
                         + (" and ".join(given) if given else "none"))
    form = given[0]
    f = optional_pair("drag_factor", drag_factor)[k]
    phi = optional_pair("departure_angle_deg", departure)[k]
    if form in ("rest", "rest_distance"):
        if f is None:
            raise InputError(f"drag_factor[{k}]", "missing; the travel to rest needs the drag factor, in (0, 2]")
        f = number(f"drag_factor[{k}]", f, low=0, high=2, low_open=True)
    elif f is not None:
        raise InputError(f"drag_factor[{k}]", f"give it with rest or rest_distance, not with {form}")
    if form == "rest":
        if phi is not None:
            raise InputError(f"departure_angle_deg[{k}]", "give it with rest_distance, separation_speed or "
                                                          "travel, not with rest (whose direction it is)")
        x, y = pair_numbers(f"rest[{k}]", forms["rest"])
        d = travel_distance(x, y)                                              # Eq. (1)-(2)
        return _Separation(skid_to_stop_speed(d, f, g), departure_angle(x, y), d, f)   # Eq. (3)-(4)
    if phi is None:
        raise InputError(f"departure_angle_deg[{k}]", f"missing; required with {form}")
    phi = number(f"departure_angle_deg[{k}]", phi)
    if form == "rest_distance":
        d = number(f"rest_distance[{k}]", forms["rest_distance"], low=0)
        return _Separation(skid_to_stop_speed(d, f, g), phi, d, f)             # Eq. (3)-(4)
    if form == "separation_speed":
        V = number(f"separation_speed[{k}]", forms["separation_speed"], low=0)
        nan = np.full(np.shape(V), np.nan)
        return _Separation(V, phi, nan, nan, no_drag=True)
    return _travel_separation(k, g, forms["travel"], phi)


def _travel_separation(k, g, segments, phi):
    rows = _segments(k, segments)
    v2, least = travel_speed_squared(rows, g)
    total = sum(d for d, *_ in rows)
    scale = 2.0 * g * sum(d * (b * f + np.abs(G)) for d, f, G, b in rows)
    impossible = least < -ck.ROUNDOFF * scale
    with np.errstate(invalid="ignore", divide="ignore"):
        V = np.sqrt(np.maximum(v2, 0.0))
        f_eq = v2 / (2.0 * g * total)                    # the one drag factor giving V over the whole travel

    def message(i):
        return (f"travel[{k}]: the segments speed vehicle {k + 1} up more than they slow it (the least squared "
                f"speed at a segment start is {ck.at(least, i):.4g}): it could not come to rest where they say. "
                "Check the grades (positive uphill in the direction of travel) and the braking shares.")

    return _Separation(V, phi, total, f_eq, impossible=impossible, message=message)


def _segments(k, segments):
    if isinstance(segments, (str, bytes)) or not hasattr(segments, "__len__") or len(segments) < 1:
        raise InputError(f"travel[{k}]", "must be a list of at least one segment {distance, drag_factor, grade, "
                                         "braking}")
    rows = []
    for j, seg in enumerate(segments):
        where = f"travel[{k}][{j}]"
        if not hasattr(seg, "get"):
            raise InputError(where, "must be a mapping with distance, drag_factor, grade and braking")
        unknown = set(seg) - {"distance", "drag_factor", "grade", "braking"}
        if unknown:
            raise InputError(f"{where}.{sorted(unknown)[0]}", "unknown key; a segment has distance, drag_factor, "
                                                              "grade and braking")
        for key in ("distance", "drag_factor"):
            if seg.get(key) is None:
                raise InputError(f"{where}.{key}", "missing")
        rows.append((number(f"{where}.distance", seg["distance"], low=0, low_open=True),
                     number(f"{where}.drag_factor", seg["drag_factor"], low=0, high=2, low_open=True),
                     number(f"{where}.grade", 0.0 if seg.get("grade") is None else seg["grade"], low=-1, high=1),
                     number(f"{where}.braking", 1.0 if seg.get("braking") is None else seg["braking"],
                            low=0, high=1)))
    return rows


class _Solution:
    """Impact speeds, the Gamma they use, and the hard rules of the way they were found."""

    def __init__(self, v1, v2, gamma, rules, *, momentum, collinear, uses_e):
        self.v1, self.v2, self.gamma = v1, v2, gamma
        self.rules = rules                  # [(code, mask, message)] in the order they are judged
        self.momentum = momentum            # cases solved by momentum alone (A1-A2)
        self.collinear = collinear          # cases solved along the line of motion
        self.uses_e = uses_e                # cases solved with the assumed restitution
        refused = np.zeros((), bool)
        for _, mask, _ in rules:
            refused = refused | mask
        self.refused = refused

    def resolve(self, invalid):
        bad = np.zeros((), bool)
        for code, mask, message in self.rules:
            bad = bad | ck.resolve_invalid(invalid, mask & ~bad, code, message)
        return bad


def _restitution_needed(e):
    return lambda i: (f"restitution: an assumed e = {ck.at(e, i):g} cannot give the impact speed: with e = 0 the "
                      "vehicles part together whatever their closing speed. Assume e > 0 (valid: (0, 1]) or give "
                      "one vehicle's impact_speed.")


def _two_vehicle_solution(m1, m2, V1x, V1y, V2x, V2y, phi1, phi2, V1, V2, th1, th2, known, e, gam_in, gam_given):
    """Momentum (A1-A2) where the approach directions are not parallel; along the line of motion where they are
    and an assumed e or a known speed closes the balance."""
    sin_rel = sind(th2 - th1)
    parallel = np.abs(sin_rel) < np.sin(np.deg2rad(ck.PARALLEL_LIMIT_DEG))
    v1, v2 = colm_impact_speeds(m1, m2, V1, V2, phi1, phi2, th1, th2)        # Eq. (A1)-(A2)
    speed_known = known[0] is not None or known[1] is not None
    if speed_known and e is not None:
        raise InputError("restitution", "give restitution or a known impact_speed, not both: either one closes the "
                                        "momentum balance of a collinear collision")
    closes = speed_known or e is not None
    collinear = parallel & closes
    false = np.zeros((), bool)
    rules = [("parallel_approach", parallel & ~closes, _parallel_message(th1, th2)),
             ("not_collinear", ~parallel & speed_known, _not_collinear_message(th1, th2))]
    uses_e = false
    if closes:
        a1, a2 = cosd(th1 - th1), cosd(th2 - th1)                  # direction cosines with the line u (theta_1)
        V1u, V2u = V1x * cosd(th1) + V1y * sind(th1), V2x * cosd(th1) + V2y * sind(th1)
        if speed_known:
            k = 0 if known[0] is not None else 1
            m_k, m_j, a_k, a_j = (m1, m2, a1, a2) if k == 0 else (m2, m1, a2, a1)
            vk_u = known[k] * a_k
            vj_u = (m1 * V1u + m2 * V2u - m_k * vk_u) / m_j                    # Eq. (5) along the line
            s_k, s_j = known[k], vj_u / a_j
            c1, c2 = (s_k, s_j) if k == 0 else (s_j, s_k)
        else:
            uses_e = collinear
            rules.append(("restitution_needed", collinear & (e == 0), _restitution_needed(e)))
            with np.errstate(divide="ignore", invalid="ignore"):
                v1u, v2u = collinear_restitution_speeds(m1, m2, V1u, V2u, e)
            c1, c2 = v1u / a1, v2u / a2
        v1, v2 = np.where(collinear, c1, v1), np.where(collinear, c2, v2)
        behind = (v1 * a1 - v2 * a2) >= 0                                    # vehicle 1 faster along u
        line = np.where(behind, th1, th1 + 180.0)
        if gam_given:
            off = collinear & (np.abs(sind(gam_in - th1)) > np.sin(np.deg2rad(ck.PARALLEL_LIMIT_DEG)))
            if np.any(off):
                idx = tuple(int(i) for i in np.argwhere(np.broadcast_to(off, np.shape(off)))[0]) if np.ndim(off) else None
                raise InputError("crush_angle", "in a collinear collision n lies along the line of motion: give "
                                 f"θ1 or θ1 + 180 deg (θ1 = {ck.at(th1, idx or ()):g}); got {ck.at(gam_in, idx or ()):g}",
                                 idx)
            line = gam_in
        gamma = np.where(collinear, line, gam_in)
    else:
        gamma = gam_in
    return _Solution(v1, v2, gamma, rules, momentum=~parallel, collinear=collinear, uses_e=uses_e)


def _fixed_solution(m1, V1x, V1y, th1, gam, known, e):
    """Vehicle 1 against a fixed object: its impact speed from a known speed or an assumed e along n."""
    false = np.zeros((), bool)
    if known[0] is not None and e is not None:
        raise InputError("restitution", "against a fixed object give restitution or impact_speed[0], not both: "
                                        "either one gives the impact speed")
    if known[0] is None and e is None:
        raise InputError("restitution", "missing; against a fixed object momentum is not conserved (the object "
                                        "takes the impulse): assume restitution, in (0, 1], or give impact_speed[0]")
    rules = []
    if known[0] is not None:
        v1, uses_e = known[0], false
    else:
        rot = nt_axes(gam)
        V1n, _ = nt(V1x, V1y, rot)
        cos_app = cosd(th1 - gam)
        along = cos_app < np.sin(np.deg2rad(ck.PARALLEL_LIMIT_DEG))
        rules = [("restitution_needed", e == 0, _restitution_needed(e)),
                 ("approach_along_face", along & (e != 0), lambda i: (
                     f"approach_angle: vehicle 1 approaches at θ1 = {ck.at(th1, i):g} deg, "
                     f"{ck.at(_from_parallel(th1 - gam + 90.0), i):.1f} deg from the fixed object's face "
                     f"(Γ = {ck.at(gam, i):g} deg): its rebound along n cannot give the impact speed. Check θ1 and Γ "
                     "(n points from vehicle 1 into the object), or give impact_speed[0]."))]
        with np.errstate(divide="ignore", invalid="ignore"):
            v1 = fixed_object_impact_speed(V1n, e, cos_app)
        uses_e = ~along & (e != 0)
    return _Solution(v1, np.zeros(()), gam, rules, momentum=false, collinear=false, uses_e=uses_e)


def _parallel_message(th1, th2):
    return lambda i: (
        f"approach_angle: the pre-impact directions {ck.at(th1, i):g} and {ck.at(th2, i):g} deg are within "
        f"{ck.PARALLEL_LIMIT_DEG:g} deg of parallel; COLM (Eq. 5-6) cannot separate the two speeds. "
        "Valid: directions that differ by more than 1 deg from parallel (0 or 180 deg apart); a collinear "
        "collision (rear-end, head-on) is solved with an assumed restitution or one vehicle's known impact_speed.")


def _not_collinear_message(th1, th2):
    return lambda i: (
        f"impact_speed: the approach directions {ck.at(th1, i):g} and {ck.at(th2, i):g} deg are "
        f"{ck.at(_from_parallel(th2 - th1), i):.1f} deg from parallel, so momentum gives both impact speeds; a "
        "known impact speed is for a collinear collision (within 1 deg of parallel) or a fixed object. Remove it.")


def _crush_outputs(crush, fixed2, pdofs, masses_):
    """Per-vehicle CRASH3 crush energies and EES ((E1, E2), (EES1, EES2)), or None without crush."""
    pair_ = read_crush_pair(crush, fixed2)
    if pair_ is None:
        return None
    energies, speeds, angles = [], [], []
    for k, c in enumerate(pair_):
        if c is None:                                   # a fixed object: rigid, no crush energy
            energies.append(np.zeros(())), speeds.append(np.zeros(())), angles.append(np.zeros(()))
            continue
        E, ees, alpha = vehicle_crush(c, pdofs[k], masses_[k])
        energies.append(E), speeds.append(ees), angles.append(alpha)
    return tuple(energies), tuple(speeds), tuple(angles)


def crush_checks(energies, loss, system):
    """Total crush energy against the energy loss, and forces far off the crushed faces (with crush only)."""
    if energies is None:                      # no crush given: the checks are there, never firing
        no = np.zeros((), bool)
        return [Check("crush_energy_mismatch", no, str, ""), Check("crush_force_angle", no, str, "")]
    (E1, E2), _, (a1, a2) = energies
    total = E1 + E2
    ratio = total / loss                      # computed here, under the caller's errstate, not in the message
    off = np.abs(total - loss) > ck.CRUSH_ENERGY_TOLERANCE * np.abs(loss)
    unit = label("energy", system)
    beyond = [np.abs(a) > ck.CRUSH_FORCE_ANGLE_DEG for a in (a1, a2)]
    return [
        Check("crush_energy_mismatch", off,
              lambda i: (f"The total CRASH3 crush energy, {ck.fmt(ck.at(total, i), ',.0f')} {unit} "
                         f"({ck.fmt(ck.at(E1, i), ',.0f')} + {ck.fmt(ck.at(E2, i), ',.0f')}), is "
                         f"{ck.fmt(100 * ck.at(ratio, i), '.0f')} % of the kinetic energy loss, "
                         f"{ck.fmt(ck.at(loss, i), ',.0f')} {unit}: more than "
                         f"{100 * ck.CRUSH_ENERGY_TOLERANCE:g} % apart. The speeds, the crush profiles or the "
                         "stiffness coefficients do not agree."),
              f"crush energy more than {100 * ck.CRUSH_ENERGY_TOLERANCE:g} % off the energy loss."),
        Check("crush_force_angle", beyond[0] | beyond[1],
              lambda i: ("The force is " + " and ".join(
                  f"{abs(ck.at(a, i)):.1f} deg off the normal of vehicle {k + 1}'s crushed face"
                  for k, a in enumerate((a1, a2)) if ck.at(beyond[k], i))
                  + f": the CRASH3 correction (1 + tan² α) is held at its value at {ck.CRUSH_FORCE_ANGLE_DEG:g} deg. "
                  "Check the crushed face and the PDOF."),
              f"a force more than {ck.CRUSH_FORCE_ANGLE_DEG:g} deg off the crushed face."),
    ]


def _colm_checks(e, mu, mu_c, loss, t0, v_rn, v_rt, system, solved, th1, th2, v1, v2, rot1, rot2, gam_given,
                 across, pmag, across_share, across_floor):
    """The COLM worksheet's physical checks in the order it judges them (the plausibility check is inserted
    before ``crush_angle_assumed`` by the worksheet); each built by its own function below, which the scalar
    fast path (:func:`crashcalc.scalar.colm`) calls alone for a check that fires."""
    assumed = assumed_gamma(gam_given, solved)
    note = ratio_note(assumed)
    return [
        negative_restitution_check(e, assumed),
        restitution_above_one_check(e, note),
        *ratio_checks(mu, mu_c, note=note),
        energy_gain_check(loss, t0),
        low_speed_check(v_rn, system, "", v_rt),
        ill_conditioned_check(th1, th2, solved),
        *reversed_approach_checks(v1, v2),
        colm_rotation_check(rot1, rot2),
        crush_angle_assumed_check(assumed),
        lateral_momentum_check(solved, across, pmag, across_share, across_floor),
    ]


def assumed_gamma(gam_given, solved):
    """The cases whose e and mu use an assumed Gamma = 0: no crush_angle given, solved by momentum alone."""
    return np.zeros((), bool) if gam_given else solved.momentum & ~solved.collinear


def ratio_note(assumed):
    return lambda i: (" These ratios assume Γ = 0: no crush_angle was given."  # noqa: E731
                      if ck.at(assumed, i) else "")


def negative_restitution_check(e, assumed):
    return Check(
        "negative_restitution", e < -ck.RESTITUTION_TOLERANCE,
        lambda i: (f"e = {ck.fmt(ck.at(e, i))} is negative: the vehicles would have passed through each "
                   "other, which is physically impossible. Check the assumptions: locked wheels from "
                   "separation to rest (drag factors), the travel distances and the directions." + (
                       " This e assumes Γ = 0 (no crush_angle was given): give the crush angle, the normal "
                       "of the crush surface, before drawing conclusions." if ck.at(assumed, i) else "")),
        "e < 0: the vehicles would have passed through each other.")


def restitution_above_one_check(e, note):
    return Check(
        "restitution_above_one", e > 1 + ck.RESTITUTION_TOLERANCE,
        lambda i: (f"e = {ck.fmt(ck.at(e, i))} is greater than 1: the vehicles would part faster than they "
                   "closed, creating energy along n. Check the inputs." + note(i)),
        "e > 1: the vehicles part faster than they closed.")


def ill_conditioned_check(th1, th2, solved):
    amplification = 1.0 / np.abs(sind(th2 - th1))
    return Check(
        "ill_conditioned", (amplification > ck.CONDITION_WARN) & solved.momentum & ~solved.collinear,
        lambda i: (f"The approach directions are only {ck.at(_from_parallel(th2 - th1), i):.1f} deg from "
                   f"parallel: COLM is ill-conditioned and amplifies errors in the post-impact data by about "
                   f"{ck.at(amplification, i):.1f}x (1/|sin(theta2 - theta1)|)."),
        "approach directions nearly parallel: COLM is ill-conditioned.")


def reversed_approach_checks(v1, v2):
    """One check per vehicle (both under the code ``reversed_approach``): an impact speed below zero by more
    than round-off of both speeds (:data:`crashcalc.checks.ROUNDOFF`; a struck vehicle at rest comes out of
    the momentum balance at -1e-15)."""
    floor = ck.ROUNDOFF * (np.abs(v1) + np.abs(v2))
    return [Check("reversed_approach", v < -floor,
                  (lambda i, v=v, k=k: (f"Vehicle {k} impact speed v{k} = {ck.fmt(ck.at(v, i), '.2f')} is negative: the momentum "
                                        f"balance needs vehicle {k} moving opposite to its stated approach direction. "
                                        "Check the approach angles and the rest positions.")),
                  "a negative impact speed: a vehicle moving opposite to its approach direction.")
            for k, v in ((1, v1), (2, v2))]


def colm_rotation_check(rot1, rot2):
    return Check(
        "significant_rotation", (np.abs(rot1) > ck.ROTATION_WARN_DEG) | (np.abs(rot2) > ck.ROTATION_WARN_DEG),
        lambda i: (f"The vehicles rotate {ck.at(rot1, i):g} and {ck.at(rot2, i):g} deg from separation to rest. "
                   "COLM ignores rotation (assumption 3) and skid-to-stop assumes uniform deceleration: "
                   "use planar impact mechanics (PIM) and compare."),
        "significant rotation that COLM ignores.")


def crush_angle_assumed_check(assumed):
    return Check(
        "crush_angle_assumed", assumed,
        lambda i: ("No crush angle Γ was given: e, μ and μc are computed with Γ = 0 (n along +x). The impact "
                   "speeds do not depend on Γ, but e and μ do: give crush_angle, the direction of n from "
                   "vehicle 1 into vehicle 2."),
        "e and μ computed with an assumed Γ = 0 (no crush_angle given).")


def lateral_momentum_check(solved, across, pmag, across_share, across_floor):
    return Check(
        "lateral_momentum", solved.collinear & (across > ck.LATERAL_MOMENTUM_SHARE * pmag + across_floor),
        lambda i: (f"The separation velocities carry {ck.fmt(ck.at(across, i), ',.1f')} of momentum across the "
                   f"line of motion ({ck.fmt(100 * ck.at(across_share, i), '.0f')} % of the impulse), which "
                   "the collinear approach had not: momentum does not balance across the line, and vehicle "
                   "2's delta-V from its own velocities differs from |P|/m2. Check the departure directions."),
        "momentum across the line of a collinear collision does not balance.")


def _from_parallel(delta):
    """Smallest angle [deg] between two directions differing by ``delta``, taken as lines."""
    d = np.abs(np.asarray(delta, dtype=float)) % 180.0
    return np.minimum(d, 180.0 - d)


@quiet(fast=scalar.impact)       # one case of plain numbers: the same result without numpy's fixed costs
def impact(*, velocity, restitution, mass=None, weight=None, impulse_ratio=None, impulse_ratio_pct=None,
           heading=None, crush_angle=0.0, g=None, system: str = "SI", invalid: str = "raise") -> PointMassImpactResult:
    """Forward point-mass impact: initial velocities, e and mu in; final velocities out.

    P_n = mbar (1 + e) v_rn, P_t = mu P_n on vehicle 1 (the planar solution,
    Eq. 26-29 of [1], with zero lever arms).

    Parameters
    ----------
    velocity : ((v1x, v1y), (v2x, v2y))
        Initial velocities [speed].
    restitution : float
        e in [0, 1].
    mass, weight : (m1, m2) or (W1, W2)
        Masses [mass], or weights [force] (divided by ``g``).
    impulse_ratio, impulse_ratio_pct : float, optional
        mu directly, or as a percent of the critical ratio mu_c (default 100 %).
    heading : (h1, h2), optional
        Headings [deg] for the PDOF; default: the directions of the initial velocities.
    crush_angle : float
        Gamma [deg]; n points from vehicle 1 into vehicle 2.
    g, system, invalid
        As for :func:`colm`.

    Examples
    --------
    Example 1 continued run forward with e = 0 and mu = -1.238 returns its separation velocities:

    >>> res = impact(weight=(2500, 2500), velocity=((61.89, 0), (0, 73.13)), restitution=0.0,
    ...              impulse_ratio=-1.238, system="US")
    >>> [round(float(c), 2) for c in res.velocity[0]]
    [30.95, 38.31]
    """
    system = check_system(system, "system")
    g = number("g", standard_gravity(system) if g is None else g, low=0, low_open=True)
    m1, m2 = masses(mass, weight, g)
    (v1x, v1y), (v2x, v2y) = vector_pairs("velocity", velocity)
    e = number("restitution", restitution, low=0, high=1)
    gam = number("crush_angle", crush_angle)
    h1, h2 = pair_numbers("heading", (direction(v1x, v1y), direction(v2x, v2y)) if heading is None else heading)
    ratio = impulse_ratio_choice(impulse_ratio, impulse_ratio_pct)  # not both
    ratio = {k: number(k, v) for k, v in ratio.items()}
    case_shape(g=g, **{"mass" if mass is not None else "weight": (m1, m2)}, velocity=((v1x, v1y), (v2x, v2y)),
               restitution=e, crush_angle=gam, heading=(h1, h2), **ratio)

    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        rot = nt_axes(gam)
        sp1, sp2 = norm(v1x, v1y), norm(v2x, v2y)
        v1n, v1t = nt(v1x, v1y, rot)
        v2n, v2t = nt(v2x, v2y, rot)
        v_rn, v_rt = v2n - v1n, v2t - v1t
        r = v_rt / v_rn
        mu_c = critical_point_mass_ratio(r, e)
    overflow = ck.resolve_invalid(invalid, ck.overflowed(v_rn, v_rt), "non_finite",
                                  ck.overflow_message("The closing velocity"))
    bad = overflow | ck.resolve_invalid(invalid, ~overflow & ck.not_closing(v_rn, v_rt, sp1, sp2), "not_closing",
                                        closing_message(v_rn, system, v_rt=v_rt))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if "impulse_ratio" in ratio:
            mu = ratio["impulse_ratio"]
        else:
            mu = ratio["impulse_ratio_pct"] / 100.0 * mu_c
        mbar = reduced_mass(m1, m2)
        pn = mbar * (1.0 + e) * v_rn
        pt = mu * pn
        V1n, V1t = v1n + pn / m1, v1t + pt / m1
        V2n, V2t = v2n - pn / m2, v2t - pt / m2
        V1x, V1y = xy(V1n, V1t, rot)
        V2x, V2y = xy(V2n, V2t, rot)
        px, py = xy(pn, pt, rot)
        pmag, alpha = norm(px, py), impulse_direction(px, py)
        t0 = kinetic_energy(m1, v1x, v1y) + kinetic_energy(m2, v2x, v2y)
        t1 = kinetic_energy(m1, V1x, V1y) + kinetic_energy(m2, V2x, V2y)
        loss = t0 - t1
        pct = 100.0 * loss / t0
        dv1, dv2 = pmag / m1, pmag / m2
        pd1, pd2 = pdof(h1, alpha), pdof(h2, alpha + 180.0)
    valid = ~bad
    with np.errstate(all="ignore"):
        checks = [*ratio_checks(mu, mu_c), energy_gain_check(loss, t0), low_speed_check(v_rn, system, "", v_rt),
                  plausibility_check(system, (m1, m2), (sp1, sp2), "initial speed")]
    warnings, flags = ck.collect(checks, valid)
    nan, nan2, nanv = nan_builders(bad)
    return finite_outputs(PointMassImpactResult(
        system=system, mass=stack2(m1, m2), crush_angle=scalarize(gam), heading=stack2(h1, h2),
        initial_velocity=vec2(v1x, v1y, v2x, v2y), initial_velocity_nt=vec2(v1n, v1t, v2n, v2t),
        initial_speed=stack2(sp1, sp2),
        closing_velocity=stack2(v_rn, v_rt), velocity_ratio=nan(r), reduced_mass=scalarize(mbar),
        restitution=scalarize(e), critical_impulse_ratio=nan(mu_c), impulse_ratio=nan(mu),
        velocity=nanv(V1x, V1y, V2x, V2y), velocity_nt=nanv(V1n, V1t, V2n, V2t),
        speed=nan2(norm(V1x, V1y), norm(V2x, V2y)),
        direction=nan2(*travel_directions(V1x, V1y, V2x, V2y)),
        impulse=Impulse(nan(px), nan(py), nan(pn), nan(pt), nan(pmag), nan(alpha)),
        energy=Energy(scalarize(t0), nan(t1), nan(loss), nan(pct)),
        delta_v=nan2(dv1, dv2), pdof=nan2(pd1, pd2),
        edr_delta_v=nan2(edr_delta_v(dv1, pd1), edr_delta_v(dv2, pd2)),
        valid=scalarize(valid), warnings=warnings, flags=flags,
    ), invalid, undefined=DIRECTION_UNDEFINED)


#: The direction of travel of a vehicle at rest after impact is 0/0.
DIRECTION_UNDEFINED = {"direction": "a vehicle at rest after the impact has no direction of travel"}


def travel_directions(V1x, V1y, V2x, V2y, fixed2=False):
    """Each vehicle's direction of travel after impact [deg]: atan2(V_y, V_x), NaN for a vehicle at rest
    (its direction is undefined; a fixed object's has no value at all).

    >>> [float(d) for d in travel_directions(1.0, 1.0, 0.0, 0.0)]
    [45.0, nan]
    """
    out = []
    for vx, vy in ((V1x, V1y), (V2x, V2y)):
        moving = (vx != 0) | (vy != 0)
        out.append(np.where(moving, direction(vx, vy), np.nan))
    return tuple(out)
