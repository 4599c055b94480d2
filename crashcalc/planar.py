"""Planar impact mechanics: the article's PIM worksheet (Part 2, Appendix B).

Conventions (see :mod:`crashcalc.geometry`): vehicle i's CG -> C vector r_i
has length d_i and direction heading_i + phi_i; in n-t components
``r_i = (r_in, r_it)``. The article's lever arms are then

    d_c = -r_1t,  d_d = -r_1n      (vehicle 1, measured from C to its CG)
    d_a =  r_2t,  d_b =  r_2n      (vehicle 2, measured from its CG to C)

and Eq. (18)-(31) and Appendix B hold as printed, except two misprints this
module corrects (both invisible in the article's examples, whose initial yaw
rates are zero):

* Eq. (32) prints ``(v_1n - d_c w_1)``; the velocity of C on vehicle 1 along n
  is ``v_1n + d_c w_1``.
* Appendix B prints r with ``(v_2t - d_b w_2)`` and ``(v_1t + d_d w_1)``; the
  tangential velocities of C are ``v_2t + d_b w_2`` and ``v_1t - d_d w_1``.

Both follow from v_C = v + w x r and are checked by the property tests
(e and mu hold at C, angular momentum about C is conserved).

Beyond the article: vehicle 2 as a fixed object (the limit m2, I2 -> infinity
in closed form, :func:`fixed_object_coefficients`), the impulse ratio limited
by an available friction (:func:`friction_limited_ratio`), C given in the
vehicle frame and checked against the outline (:func:`outline_offset`), and
the CRASH3 crush energy of each vehicle (:mod:`crashcalc.crush`).
"""

from __future__ import annotations

import numpy as np

from . import checks as ck
from . import scalar
from .checks import Check
from .geometry import cosd, norm, nt, nt_axes, sind, xy
from .impact import edr_delta_v, impulse_direction, kinetic_energy, pdof, reduced_mass
from .pointmass import (DIRECTION_UNDEFINED, _crush_outputs, closing_message, crush_checks, energy_gain_check,
                        fixed_pair, low_speed_check, masses, nan_builders, optional_pair, plausibility_check,
                        ratio_checks, scalarize, stack2, travel_directions, vec2, _flag)
from .results import Energy, Impulse, LeverArms, PIMResult, finite_outputs
from .units import check_system, label, standard_gravity
from .validation import InputError, case_shape, impulse_ratio_choice, number, pair, pair_numbers, quiet, vector_pairs


# ---------------------------------------------------------------- relations --

def lever_arms(heading1, impact_angle1, distance1, heading2, impact_angle2, distance2, gamma):
    """Lever arms d_a, d_b, d_c, d_d of Appendix B in this project's convention.

    Parameters
    ----------
    heading1, heading2 : array_like
        Headings [deg].
    impact_angle1, impact_angle2 : array_like
        phi_i, angle from the forward axis to CG->C [deg].
    distance1, distance2 : array_like
        d_i, distance CG->C [length].
    gamma : array_like
        Crush angle [deg].

    Returns
    -------
    d_a, d_b, d_c, d_d : ndarray [length]

    Examples
    --------
    Example 2 of [1]: C 7.1 ft ahead of CG 1, 6.9 ft from CG 2 at phi_2 = 159.4 deg:

    >>> [round(float(x), 3) + 0.0 for x in lever_arms(0, 0, 7.1, 90, 159.4, 6.9, 0)]
    [-6.459, -2.428, 0.0, -7.1]
    """
    a1 = heading1 + impact_angle1 - gamma
    a2 = heading2 + impact_angle2 - gamma
    r1n, r1t = distance1 * cosd(a1), distance1 * sind(a1)
    r2n, r2t = distance2 * cosd(a2), distance2 * sind(a2)
    return r2t, r2n, -r1t, -r1n


def coefficients(mbar, I1, I2, d_a, d_b, d_c, d_d):
    """A, B, C of Appendix B of [1] (D = 1 + C).

    >>> [round(float(x), 3) for x in coefficients(38.855, 1575, 1575, -6.459, -2.428, 0.0, -7.1)]
    [2.029, 0.387, 1.389]
    """
    A = 1.0 + mbar * (d_c * d_c / I1 + d_a * d_a / I2)
    B = mbar * (d_c * d_d / I1 + d_a * d_b / I2)
    C = mbar * (d_d * d_d / I1 + d_b * d_b / I2)
    return A, B, C


def fixed_object_coefficients(m1, I1, d_c, d_d):
    """A, B, C of Appendix B of [1] against a fixed object: the limit m2, I2 -> infinity, where mbar -> m1
    and vehicle 2's lever-arm terms vanish.

        A = 1 + m1 d_c^2 / I1,   B = m1 d_c d_d / I1,   C = m1 d_d^2 / I1

    >>> [round(float(x), 4) + 0.0 for x in fixed_object_coefficients(77.71, 1575.0, 0.0, -7.1)]
    [1.0, 0.0, 2.4872]
    """
    return 1.0 + m1 * d_c * d_c / I1, m1 * d_c * d_d / I1, m1 * d_d * d_d / I1


def friction_limited_ratio(mu0, mu_f):
    """Impulse ratio with the available friction mu_f at C: mu = sign(mu_0) min(|mu_0|, mu_f).

    Returns mu and whether the contact slides (|mu_0| > mu_f: the friction
    limit is reached before sliding at C stops) or sticks (mu = mu_0).

    >>> mu, sliding = friction_limited_ratio(-1.041, 0.6)
    >>> float(mu), bool(sliding)
    (-0.6, True)
    """
    return np.sign(mu0) * np.minimum(np.abs(mu0), mu_f), np.abs(mu0) > mu_f


def impact_point_from_polar(distance, impact_angle):
    """C in the vehicle frame, (forward, lateral to the left) [length], from d and phi [deg].

    >>> [round(float(c), 3) + 0.0 for c in impact_point_from_polar(6.9, 159.4)]
    [-6.459, 2.428]
    """
    return distance * cosd(impact_angle), distance * sind(impact_angle)


def impact_point_to_polar(forward, lateral):
    """d [length] and phi [deg] of C given in the vehicle frame as (forward, lateral to the left).

    >>> [round(float(c), 2) for c in impact_point_to_polar(-6.459, 2.428)]
    [6.9, 159.4]
    """
    return norm(forward, lateral), np.rad2deg(np.arctan2(lateral, forward))


def outline_offset(forward, lateral, length, width):
    """How far C lies outside (> 0) or inside (< 0) a length x width rectangle centred on the CG [length].

    Outside, the distance to the rectangle; inside, minus the depth below the nearest side.

    >>> round(float(outline_offset(7.1, 0.0, 15.0, 6.0)), 6), float(outline_offset(8.5, 0.0, 15.0, 6.0))
    (-0.4, 1.0)
    """
    dx, dy = np.abs(forward) - length / 2.0, np.abs(lateral) - width / 2.0
    outside = norm(np.maximum(dx, 0.0), np.maximum(dy, 0.0))
    return np.where((dx > 0) | (dy > 0), outside, np.maximum(dx, dy))


def closing_velocity(v1n, v1t, w1, v2n, v2t, w2, d_a, d_b, d_c, d_d):
    """Normal and tangential relative velocity of C, vehicle 2 minus vehicle 1 (Eq. 32, corrected).

    ``w1``, ``w2`` are yaw rates in [rad/s]. v_rn < 0 means the vehicles close.

        v_rn = (v_2n - d_a w_2) - (v_1n + d_c w_1)
        v_rt = (v_2t + d_b w_2) - (v_1t - d_d w_1)

    >>> [round(float(x), 3) for x in closing_velocity(61.9, 0, 0, 0, 73.14, 0, 0, -2.6, 0, -7.1)]
    [-61.9, 73.14]
    """
    return (v2n - d_a * w2) - (v1n + d_c * w1), (v2t + d_b * w2) - (v1t - d_d * w1)


def critical_impulse_ratio(r, e, A, B, C):
    """mu_0, the impulse ratio for which sliding at C ends at separation (Appendix B of [1]).

    mu_0 = (r A + (1 + e) B) / ((1 + e)(1 + C) + r B)

    >>> round(float(critical_impulse_ratio(-73.14 / 61.9, 0.0, 2.029, 0.387, 1.389)), 3)
    -1.041
    """
    return (r * A + (1.0 + e) * B) / ((1.0 + e) * (1.0 + C) + r * B)


def q_factor(A, B, mu):
    """q = 1 / (A - mu B) (Appendix B of [1]).

    >>> round(float(q_factor(2.029, 0.387, -1.041)), 3)
    0.411
    """
    return 1.0 / (A - mu * B)


def normal_impulse(mbar, e, v_rn, q):
    """P_n = mbar (1 + e) v_rn q, on vehicle 1 (the common factor of Eq. 26-31).

    >>> round(float(normal_impulse(38.855, 0.0, -61.9, 1.0)), 1)
    -2405.1
    """
    return mbar * (1.0 + e) * v_rn * q


def energy_split(mbar, A, B, C, v_rn, v_rt, Pn, Pt):
    """Split of the kinetic energy loss into the work of the normal and tangential impulse at C.

    The loss is ``integral of v_r . dP`` over the contact (P on vehicle 1, v_r the
    velocity of C on vehicle 2 minus that on vehicle 1). Since v_r changes
    linearly with P,

        v_rn(P) = v_rn - (A P_n - B P_t) / mbar
        v_rt(P) = v_rt - (D P_t - B P_n) / mbar,

    the total is the same for every impulse history, but its parts are not:

        W_n = v_rn P_n - A P_n^2 / (2 mbar) + (B / mbar) J,   J = integral of P_t dP_n
        W_t = total - W_n.

    For the article's model, P grows in the fixed ratio mu (J = P_n P_t / 2), so
    ``W_n = P_n (v_rn + V_rn) / 2`` and ``W_t = P_t (v_rt + V_rt) / 2``: these
    reproduce the first pair printed on the article's sheets. If neither
    component of the impulse reverses during contact, J lies between 0 (all
    normal impulse first) and P_n P_t (all tangential impulse first), which gives
    the range returned. Where B = 0 (Example 1) the range shrinks to a point.

    Returns
    -------
    normal, tangential : ndarray
        Parts for the proportional history [energy].
    normal_range, tangential_range : ndarray
        (2, ...) arrays, low then high [energy].

    Examples
    --------
    >>> n, t, nr, tr = energy_split(38.855, 2.0291, 0.38683, 1.3890, -61.9, 73.14, -989.05, 1029.41)
    >>> round(float(n)), round(float(t)), [round(float(x)) for x in nr]
    (30612, 37646, [25543, 35680])
    """
    D = 1.0 + C
    total = Pn * v_rn + Pt * v_rt - (A * Pn * Pn + D * Pt * Pt - 2.0 * B * Pn * Pt) / (2.0 * mbar)
    base = v_rn * Pn - A * Pn * Pn / (2.0 * mbar)
    cross = B * Pn * Pt / mbar
    normal = base + 0.5 * cross
    ends = np.stack(np.broadcast_arrays(base, base + cross))
    normal_range = np.stack([ends.min(axis=0), ends.max(axis=0)])
    tangential_range = np.stack([total - normal_range[1], total - normal_range[0]])
    return normal, total - normal, normal_range, tangential_range


# ---------------------------------------------------------------- worksheet --

@quiet(fast=scalar.pim)          # one case of plain numbers: the same result without numpy's fixed costs
def pim(*, heading, impact_distance, impact_angle, velocity, restitution, mass=None, weight=None,
        yaw_inertia=None, radius_of_gyration=None, yaw_rate=(0.0, 0.0), impulse_ratio=None,
        impulse_ratio_pct=None, available_friction=None, fixed2: bool = False, length=None, width=None,
        crush=None, crush_angle=0.0, g=None, system: str = "SI", invalid: str = "raise") -> PIMResult:
    """The planar impact mechanics worksheet: final velocities from initial ones, e and mu.

    Vehicle 2 may be a fixed object (``fixed2``: a barrier, a pole, a parked
    heavy truck): the limit m2, I2 -> infinity is taken in closed form
    (:func:`fixed_object_coefficients`, mbar = m1), the object stays at rest
    and takes the impulse, so the pair's momentum is not conserved but vehicle
    1's angular momentum about C is. Its mass, inertia, velocity and yaw rate
    are then None (the yaw rate may be 0), and its heading, impact distance and
    angle only locate its face (defaults: heading Gamma + 180, C at its
    reference point).

    Parameters
    ----------
    heading : (h1, h2)
        Headings [deg].
    impact_distance : (d1, d2)
        Distance from each CG to the impact center C [length], >= 0.
    impact_angle : (phi1, phi2)
        Angle from each vehicle's forward axis to the line CG->C [deg].
    velocity : ((v1x, v1y), (v2x, v2y))
        Initial CG velocities [speed].
    restitution : float
        e in [0, 1] (Eq. 24: V_Crn = -e v_Crn).
    mass, weight : (m1, m2) or (W1, W2)
        Masses [mass], or weights [force] (divided by ``g``).
    yaw_inertia, radius_of_gyration : (I1, I2) or (k1, k2)
        Give one: yaw moments of inertia [inertia] > 0, or radii of gyration [length] > 0.
    yaw_rate : (w1, w2)
        Initial yaw rates [deg/s], counter-clockwise positive.
    impulse_ratio, impulse_ratio_pct : float, optional
        mu (Eq. 25) directly, or as a percent of the critical ratio mu_0 (default 100 %).
    available_friction : float, optional
        mu_f [-] >= 0, the friction available at C, instead of the two above:
        mu = sign(mu_0) min(|mu_0|, mu_f) (:func:`friction_limited_ratio`); the
        result says where the contact slides and where it sticks.
    fixed2 : bool
        Vehicle 2 is a fixed object (see above).
    length, width : (L1, L2), (W1, W2), optional
        Overall dimensions [length] > 0 (an entry None where unknown): where both
        are given for a vehicle, C is checked against its outline (a length x
        width rectangle centred on the CG; ``impact_point_off_outline``).
    crush : (c1, c2), optional
        Measured crush for the CRASH3 crush energy and EES, both vehicles or
        neither (a fixed object has none); see :func:`crashcalc.pointmass.colm`.
    crush_angle : float
        Gamma [deg]; n points from vehicle 1 into vehicle 2 (into the fixed object).
    g : float, optional
        Gravity, only used with ``weight``; default standard gravity.
    system : {"SI", "US"}
        Consistent unit system of the inputs.
    invalid : {"raise", "mask"}
        For a case that does not close at C (v_rn >= 0) or whose equations are
        singular: raise :class:`crashcalc.checks.CollisionError`, or mark it
        in ``valid`` and set its outputs to NaN.

    Returns
    -------
    PIMResult

    Examples
    --------
    The article's Example 2 (Fig. 10):

    >>> res = pim(mass=(77.71, 77.71), yaw_inertia=(1575, 1575), heading=(0, 90),
    ...           impact_distance=(7.1, 6.9), impact_angle=(0, 159.4),
    ...           velocity=((61.9, 0), (0, 73.14)), restitution=0.0, system="US")
    >>> round(float(res.critical_impulse_ratio), 3), round(float(res.q), 3)
    (-1.041, 0.411)
    >>> [round(float(w), 1) for w in res.yaw_rate]
    [265.9, 323.3]
    >>> round(float(res.energy.loss), 1), round(float(res.energy.loss_pct), 1)
    (68256.7, 19.1)
    """
    system = check_system(system, "system")
    g = number("g", standard_gravity(system) if g is None else g, low=0, low_open=True)
    fixed2 = _flag("fixed2", fixed2)
    m1, m2 = masses(mass, weight, g, fixed2=fixed2)
    I1, I2 = _inertias(yaw_inertia, radius_of_gyration, m1, m2, fixed2)
    gam = number("crush_angle", crush_angle)
    h1, h2 = _vehicle_pair("heading", heading, fixed2, gam + 180.0)
    d1, d2 = _vehicle_pair("impact_distance", impact_distance, fixed2, 0.0, low=0)
    phi1, phi2 = _vehicle_pair("impact_angle", impact_angle, fixed2, 0.0)
    (v1x, v1y), (v2x, v2y) = _velocities(velocity, fixed2)
    w1d, w2d = _yaw_rates(yaw_rate, fixed2)
    e = number("restitution", restitution, low=0, high=1)
    ratio = impulse_ratio_choice(impulse_ratio, impulse_ratio_pct, available_friction)          # one of them
    ratio = {k: number(k, v, low=0) if k == "available_friction" else number(k, v) for k, v in ratio.items()}
    mu_f = ratio.get("available_friction")
    # every array input broadcasts to one shape of cases (named, before numpy's own message could show)
    case_shape(g=g, **{"mass" if mass is not None else "weight": (m1, m2)},
               **{"yaw_inertia" if yaw_inertia is not None else "radius_of_gyration": (I1, I2)},
               heading=(h1, h2), impact_distance=(d1, d2), impact_angle=(phi1, phi2),
               velocity=((v1x, v1y), (v2x, v2y)), yaw_rate=(w1d, w2d), restitution=e, crush_angle=gam, **ratio)
    w1, w2 = np.deg2rad(w1d), np.deg2rad(w2d)

    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        d_a, d_b, d_c, d_d = lever_arms(h1, phi1, d1, h2, phi2, d2, gam)
        if fixed2:                                                            # m2, I2 -> infinity
            mbar = m1 * np.ones_like(d_c)
            A, B, C = fixed_object_coefficients(m1, I1, d_c, d_d)
        else:
            mbar = reduced_mass(m1, m2)                                       # Eq. (13)
            A, B, C = coefficients(mbar, I1, I2, d_a, d_b, d_c, d_d)
        D = 1.0 + C
        rot = nt_axes(gam)
        sp1, sp2 = norm(v1x, v1y), norm(v2x, v2y)
        v1n, v1t = nt(v1x, v1y, rot)
        v2n, v2t = nt(v2x, v2y, rot)
        v_rn, v_rt = closing_velocity(v1n, v1t, w1, v2n, v2t, w2, d_a, d_b, d_c, d_d)  # Eq. (32)
        r = v_rt / v_rn
        mu0 = critical_impulse_ratio(r, e, A, B, C)
        sliding = None
        # mu as a percent of mu0 has no value where mu0 is zero, up to round-off (checks.RATIO_ROUNDOFF): not
        # 1e18 % of a mu0 of 1e-17 (undefined_value names it)
        zero_mu0 = np.abs(mu0) < ck.RATIO_ROUNDOFF
        if mu_f is not None:
            mu, sliding = friction_limited_ratio(mu0, mu_f)
            pct = np.where(zero_mu0, np.nan, 100.0 * mu / mu0)[()]
        elif "impulse_ratio" in ratio:
            mu = ratio["impulse_ratio"]
            pct = np.where(zero_mu0, np.nan, 100.0 * mu / mu0)[()]
        else:
            pct = ratio["impulse_ratio_pct"]
            mu = pct / 100.0 * mu0
        q = q_factor(A, B, mu)

    overflow = ck.resolve_invalid(invalid, ck.overflowed(v_rn, v_rt, mu0), "non_finite",
                                  ck.overflow_message("The velocity of C"))
    bad = overflow | ck.resolve_invalid(invalid, ~overflow & ck.not_closing(v_rn, v_rt, sp1, sp2), "not_closing",
                                        closing_message(v_rn, system, " at C", v_rt=v_rt))
    singular = ~bad & ~(q > 0) | ~np.isfinite(mu)
    bad = bad | ck.resolve_invalid(invalid, singular & ~bad, "singular", lambda i: (
        f"impulse_ratio: μ = {ck.at(mu, i):.4g} makes A - μB = {ck.at(A - mu * B, i):.4g} not positive "
        f"(A = {ck.at(A, i):.4g}, B = {ck.at(B, i):.4g}), so the normal impulse would not be compressive "
        "or μ0 is undefined; choose |μ| closer to 0."))

    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        Pn = normal_impulse(mbar, e, v_rn, q)
        Pt = mu * Pn                                                          # Eq. (25)
        V1n, V1t = v1n + Pn / m1, v1t + Pt / m1                               # Eq. (26)-(27)
        W1 = w1 + (d_c * Pn - d_d * Pt) / I1                                  # Eq. (30)
        if fixed2:                                                            # the object stays at rest
            V2n, V2t, W2 = np.zeros_like(V1n), np.zeros_like(V1n), np.zeros_like(W1)
        else:
            V2n, V2t = v2n - Pn / m2, v2t - Pt / m2                           # Eq. (28)-(29)
            W2 = w2 + (d_a * Pn - d_b * Pt) / I2                              # Eq. (31)
        V1x, V1y = xy(V1n, V1t, rot)
        V2x, V2y = xy(V2n, V2t, rot)
        px, py = xy(Pn, Pt, rot)
        pmag, alpha = norm(px, py), impulse_direction(px, py)
        if fixed2:
            t0 = kinetic_energy(m1, v1x, v1y, I1, w1)
            rot_f = 0.5 * I1 * W1 * W1
            t1 = kinetic_energy(m1, V1x, V1y) + rot_f
        else:
            t0 = kinetic_energy(m1, v1x, v1y, I1, w1) + kinetic_energy(m2, v2x, v2y, I2, w2)
            rot_f = 0.5 * I1 * W1 * W1 + 0.5 * I2 * W2 * W2
            t1 = kinetic_energy(m1, V1x, V1y) + kinetic_energy(m2, V2x, V2y) + rot_f
        loss = t0 - t1
        normal, tangential, n_range, t_range = energy_split(mbar, A, B, C, v_rn, v_rt, Pn, Pt)
        dv1, dv2 = pmag / m1, (np.zeros_like(pmag) if fixed2 else pmag / m2)
        pd1, pd2 = pdof(h1, alpha), pdof(h2, alpha + 180.0)
        # velocities of C on each vehicle, n-t (v_C = v + w x r)
        c_init = vec2(v1n + d_c * w1, v1t - d_d * w1, v2n - d_a * w2, v2t + d_b * w2)
        c_final = (V1n + d_c * W1, V1t - d_d * W1, V2n - d_a * W2, V2t + d_b * W2)
        rot_share = rot_f / t1
        pct_of = lambda x: 100.0 * x / t0  # noqa: E731
        loss_pct, normal_pct, tangential_pct = pct_of(loss), pct_of(normal), pct_of(tangential)
        fwd1, lat1 = impact_point_from_polar(d1, phi1)
        fwd2, lat2 = impact_point_from_polar(d2, phi2)
        energies = _crush_outputs(crush, fixed2, (pd1, pd2), (m1, m2))
        d_e, d_f = d_c - mu * d_d, d_a - mu * d_b

    valid = ~bad
    with np.errstate(all="ignore"):
        checks = _pim_checks(mu, mu0, r, loss, tangential, t0, v_rn, v_rt, system, rot_share, W1, W2)
        checks.append(plausibility_check(system, (m1, None if fixed2 else m2), (sp1, sp2), "initial speed"))
        checks.append(outline_check(((fwd1, lat1), (fwd2, lat2)), length, width, fixed2, system))
        checks += crush_checks(energies, loss, system)
    warnings, flags = ck.collect(checks, valid)

    nan, nan2, nanv = nan_builders(bad)
    crush_e, crush_v = (None, None) if energies is None else (nan2(*energies[0]), nan2(*energies[1]))
    k2 = (I1 / m1, np.full(np.shape(I1), np.nan) if fixed2 else I2 / m2)
    return finite_outputs(PIMResult(
        system=system, mass=stack2(m1, m2), yaw_inertia=stack2(I1, I2),
        radius_of_gyration_squared=stack2(*k2), heading=stack2(h1, h2),
        impact_distance=stack2(d1, d2), impact_angle=stack2(phi1, phi2),
        impact_point=vec2(fwd1, lat1, fwd2, lat2), crush_angle=scalarize(gam),
        reduced_mass=scalarize(mbar),
        lever_arms=LeverArms(scalarize(d_a), scalarize(d_b), scalarize(d_c), scalarize(d_d),
                             nan(d_e), nan(d_f)),
        A=scalarize(A), B=scalarize(B), C=scalarize(C), D=scalarize(D), q=nan(q),
        closing_velocity=stack2(v_rn, v_rt), velocity_ratio=nan(r), restitution=scalarize(e),
        critical_impulse_ratio=nan(mu0), impulse_ratio=nan(mu), impulse_ratio_pct=nan(pct),
        initial_velocity=vec2(v1x, v1y, v2x, v2y), initial_velocity_nt=vec2(v1n, v1t, v2n, v2t),
        initial_velocity_c_nt=c_init, initial_speed=stack2(sp1, sp2),
        initial_yaw_rate=stack2(w1d, w2d),
        velocity=nanv(V1x, V1y, V2x, V2y), velocity_nt=nanv(V1n, V1t, V2n, V2t),
        velocity_c_nt=nanv(*c_final), speed=nan2(norm(V1x, V1y), norm(V2x, V2y)),
        direction=nan2(*travel_directions(V1x, V1y, V2x, V2y)),
        yaw_rate=nan2(np.rad2deg(W1), np.rad2deg(W2)),
        delta_yaw_rate=nan2(np.rad2deg(W1) - w1d, np.rad2deg(W2) - w2d),
        impulse=Impulse(nan(px), nan(py), nan(Pn), nan(Pt), nan(pmag), nan(alpha)),
        energy=Energy(scalarize(t0), nan(t1), nan(loss), nan(loss_pct),
                      normal=nan(normal), tangential=nan(tangential),
                      normal_pct=nan(normal_pct), tangential_pct=nan(tangential_pct),
                      normal_range=nan2(*n_range), tangential_range=nan2(*t_range),
                      rotational_final=nan(rot_f)),
        delta_v=nan2(dv1, dv2), pdof=nan2(pd1, pd2),
        edr_delta_v=nan2(edr_delta_v(dv1, pd1), edr_delta_v(dv2, pd2)),
        crush_energy=crush_e, energy_equivalent_speed=crush_v, fixed=np.array([False, fixed2]),
        available_friction=None if mu_f is None else scalarize(mu_f),
        sliding=None if sliding is None else scalarize(np.asarray(sliding) & valid),
        valid=scalarize(valid), warnings=warnings, flags=flags,
    ), invalid, undefined=PIM_UNDEFINED, not_applicable={
        "mass": (False, fixed2), "yaw_inertia": (False, fixed2), "radius_of_gyration_squared": (False, fixed2),
        "direction": (False, fixed2),
    })


#: PIM values that are 0/0 in some physical cases, and why.
PIM_UNDEFINED = {
    "impulse_ratio_pct": "the critical ratio μ0 is zero, so μ as a percent of μ0 has no value",
    **DIRECTION_UNDEFINED,
}


def _inertias(yaw_inertia, radius_of_gyration, m1, m2, fixed2):
    if (yaw_inertia is None) == (radius_of_gyration is None):
        raise ValueError("yaw_inertia: give either yaw_inertia or radius_of_gyration, not both or neither")
    name, value = ("yaw_inertia", yaw_inertia) if yaw_inertia is not None else ("radius_of_gyration",
                                                                                radius_of_gyration)
    if fixed2:
        first, _ = fixed_pair(name, value, "yaw inertia")
        x1 = number(f"{name}[0]", first, low=0, low_open=True)
        return (x1 if name == "yaw_inertia" else m1 * x1 * x1), np.inf
    x1, x2 = pair_numbers(name, value, low=0, low_open=True)
    return (x1, x2) if name == "yaw_inertia" else (m1 * x1 * x1, m2 * x2 * x2)


def _vehicle_pair(field, value, fixed2, default2, **limits):
    """A per-vehicle input; for a fixed vehicle 2 its entry may be None (``default2`` then)."""
    if not fixed2:
        return pair_numbers(field, value, **limits)
    first, second = pair(field, value)
    return (number(f"{field}[0]", first, **limits),
            np.asarray(default2, dtype=float) if second is None else number(f"{field}[1]", second, **limits))


def _velocities(velocity, fixed2):
    if not fixed2:
        return vector_pairs("velocity", velocity)
    first, _ = fixed_pair("velocity", velocity, "velocity")
    zero = np.zeros(())
    return pair_numbers("velocity[0]", first), (zero, zero)


def _yaw_rates(yaw_rate, fixed2):
    if not fixed2:
        return pair_numbers("yaw_rate", yaw_rate)
    first, second = pair("yaw_rate", yaw_rate)
    if second is not None and np.any(np.asarray(second) != 0):
        raise InputError("yaw_rate[1]", "vehicle 2 is a fixed object (fixed2=True): it has no yaw rate; give None "
                                        "or 0")
    return number("yaw_rate[0]", first), np.zeros(())


def outline_check(points, length, width, fixed2, system):
    """``impact_point_off_outline``: C far outside or deep inside a vehicle's length x width outline."""
    lengths, widths = optional_pair("length", length), optional_pair("width", width)
    masks, offsets = [], []
    for k, (fwd, lat) in enumerate(points):
        L, W = lengths[k], widths[k]
        if L is None or W is None or (fixed2 and k == 1):
            masks.append(np.zeros((), bool)), offsets.append(None)
            continue
        L = number(f"length[{k}]", L, low=0, low_open=True)
        W = number(f"width[{k}]", W, low=0, low_open=True)
        off = outline_offset(fwd, lat, L, W)
        masks.append((off > ck.OUTLINE_OUTSIDE_SHARE * W) | (off < -ck.OUTLINE_INSIDE_SHARE * W))
        offsets.append((off, fwd, lat, L, W))
    unit = label("length", system)

    def message(i):
        parts = []
        for k, o in enumerate(offsets):
            if o is None or not ck.at(masks[k], i):
                continue
            off, fwd, lat, L, W = (ck.at(x, i) for x in o)
            where = f"{off:.2f} {unit} outside" if off > 0 else f"{-off:.2f} {unit} inside"
            parts.append(f"vehicle {k + 1}'s C (forward {fwd:.2f}, left {lat:.2f} {unit}) lies {where} its "
                         f"{L:g} x {W:g} {unit} outline")
        text = "; ".join(parts)
        return (text[:1].upper() + text[1:] + f": C belongs on the contact surface, in the crush zone (at most "
                f"{100 * ck.OUTLINE_OUTSIDE_SHARE:g} % of the width outside, {100 * ck.OUTLINE_INSIDE_SHARE:g} % "
                "inside). Check the impact point, the heading and the dimensions.")

    return Check("impact_point_off_outline", masks[0] | masks[1], message,
                 "C far off the vehicle outline: check the impact point and the dimensions.")


def _pim_checks(mu, mu0, r, loss, tangential, t0, v_rn, v_rt, system, rot_share, W1, W2):
    return [
        *ratio_checks(mu, mu0, "μ0"),
        energy_gain_check(loss, t0),
        tangential_check(tangential, t0, r, mu),
        low_speed_check(v_rn, system, " at C", v_rt),
        rotation_check(rot_share, W1, W2),
    ]


def tangential_check(tangential, t0, r, mu):
    """``tangential_energy_gain``: the work of the tangential impulse at C is negative."""
    return Check("tangential_energy_gain", tangential < -ck.ROUNDOFF * np.abs(t0),
                 lambda i: (f"The tangential impulse adds {ck.fmt(-ck.at(tangential, i), ',.1f')} of energy at C (its "
                            "work is negative): sliding and shearing at the contact can only dissipate energy. μ pushes "
                            "along the sliding (r = " f"{ck.fmt(ck.at(r, i))}, μ = {ck.fmt(ck.at(mu, i))}); choose a "
                            "smaller |μ| of the sign of r."),
                 "the tangential impulse adds energy at C, which friction cannot do.")


def rotation_check(rot_share, W1, W2):
    """``significant_rotation``: much of the kinetic energy after impact is yaw (W1, W2 in [rad/s])."""
    return Check("significant_rotation", rot_share > ck.ROTATION_ENERGY_SHARE,
                 lambda i: (f"{100 * ck.at(rot_share, i):.1f} % of the kinetic energy after impact is yaw rotation "
                            f"(final yaw rates {ck.at(np.rad2deg(W1), i):.1f} and {ck.at(np.rad2deg(W2), i):.1f} "
                            "deg/s): a point-mass (COLM) analysis of this collision would ignore it."),
                 "significant rotation that a point-mass (COLM) analysis would ignore.")
