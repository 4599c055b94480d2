"""Relations shared by the point-mass and the planar worksheets.

Impulse P always means the impulse *on vehicle 1*; vehicle 2 receives -P.
All functions broadcast over numpy arrays and work in any consistent unit
system (see :mod:`crashcalc.units`). Angles follow the glossary in
:mod:`crashcalc.geometry`.

References
----------
[1] R. Brach, M. Brach, "Analysis of Collisions: Point Mass Mechanics and
    Planar Impact Mechanics", Collision 2(1), 2007, with the correction note
    "Analysis of Collisions, Conservation of Linear Momentum: Can we do better?".
"""

from __future__ import annotations

import numpy as np

from .geometry import direction, wrap180


def reduced_mass(m1, m2):
    """mbar = m1 m2 / (m1 + m2). Eq. (13), (A18) of [1].

    >>> round(float(reduced_mass(77.71, 77.71)), 3)
    38.855
    """
    return m1 * m2 / (m1 + m2)


def kinetic_energy(mass, vx, vy, inertia=0.0, yaw_rate=0.0):
    """Translational plus yaw kinetic energy; ``yaw_rate`` in [rad/s] here.

    >>> round(float(kinetic_energy(77.71, 61.9, 0.0)), 1)
    148877.2
    """
    return 0.5 * mass * (vx * vx + vy * vy) + 0.5 * inertia * yaw_rate * yaw_rate


def impulse_from_momentum(mass, final, initial):
    """Impulse that changes a vehicle's velocity from ``initial`` to ``final``: m (V - v). Eq. (8), (10), (A3), (A4).

    >>> round(float(impulse_from_momentum(2500 / 32.17, 30.95, 61.90)), 2)
    -2405.19
    """
    return mass * (final - initial)


def impulse_direction(px, py):
    """Direction a of the impulse on vehicle 1 [deg]. Eq. (17) of [1], taken with atan2.

    >>> round(float(impulse_direction(-2405.19, 2977.93)), 1)
    128.9
    """
    return direction(px, py)


def pdof(heading, impulse_direction_deg):
    """PDOF [deg] of a vehicle with ``heading`` receiving an impulse in direction ``impulse_direction_deg``.

    Clockwise positive from the front; 0 means the force arrives head-on at the
    front. ``pdof = wrap180(heading + 180 - alpha)``.

    >>> round(float(pdof(0.0, 128.9)), 1), round(float(pdof(90.0, 128.9 - 180.0)), 1)
    (51.1, -38.9)
    """
    return wrap180(heading + 180.0 - impulse_direction_deg)


def edr_delta_v(delta_v, pdof_deg):
    """Component of a vehicle's delta-V along its heading, as an axial EDR records it. Eq. (33) of [1].

    >>> round(float(edr_delta_v(18.4, 46.1)), 2)
    12.76
    """
    return delta_v * np.cos(np.deg2rad(pdof_deg))


def critical_point_mass_ratio(r, e):
    """Critical impulse ratio of a point-mass impact, mu_c = r / (1 + e).

    With this ratio the tangential relative velocity ends at zero.

    >>> round(float(critical_point_mass_ratio(-1.1816, 0.0)), 2)
    -1.18
    """
    return r / (1.0 + e)
