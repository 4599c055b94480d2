"""Frozen result records of the worksheets.

Per-vehicle quantities are stacked on a leading axis of length 2 (index 0 is
vehicle 1); vectors add an axis of length 2 for their components, so
``velocity[1, 0]`` is V_2x. Any remaining axes are the broadcast shape of the
inputs (none for a single case). Units are those of the system the inputs were
given in (see :mod:`crashcalc.units`): "speed" is ft/s or m/s, and so on.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Mapping

import numpy as np

from .checks import PhysicalWarning


@dataclass(frozen=True)
class Impulse:
    """Impulse on vehicle 1 (vehicle 2 receives the opposite) [impulse], direction [deg]."""

    x: np.ndarray
    y: np.ndarray
    n: np.ndarray
    t: np.ndarray
    magnitude: np.ndarray
    direction: np.ndarray


@dataclass(frozen=True)
class Energy:
    """System kinetic energy [energy] and the loss as a percent of the initial.

    For the planar worksheet, ``normal`` and ``tangential`` split the loss into
    the work of the normal and of the tangential impulse at C for an impulse
    that grows in a fixed ratio mu (the article's sheets); ``normal_range`` and
    ``tangential_range`` bound that split over every impulse history in which
    neither impulse component reverses (see :func:`crashcalc.planar.energy_split`).
    ``rotational_final`` is the post-impact yaw energy. The point-mass worksheet
    adds ``loss_eq12``, the loss from the article's Eq. (12), as a cross-check.
    """

    initial: np.ndarray
    final: np.ndarray
    loss: np.ndarray
    loss_pct: np.ndarray
    loss_eq12: np.ndarray | None = None
    normal: np.ndarray | None = None
    tangential: np.ndarray | None = None
    normal_pct: np.ndarray | None = None
    tangential_pct: np.ndarray | None = None
    normal_range: np.ndarray | None = None
    tangential_range: np.ndarray | None = None
    rotational_final: np.ndarray | None = None


class _Record:
    """Shared behaviour: dict conversion and flags access."""

    def to_dict(self) -> dict:
        """Nested dict of numpy values (lists come only at JSON time)."""
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "flags":
                continue
            if isinstance(v, (Impulse, Energy)):
                out[f.name] = {g.name: getattr(v, g.name) for g in fields(v) if getattr(v, g.name) is not None}
            elif isinstance(v, tuple) and v and isinstance(v[0], PhysicalWarning):
                out[f.name] = [w.to_dict() for w in v]
            elif f.name == "warnings":
                out[f.name] = []
            elif isinstance(v, dict):
                out[f.name] = dict(v)
            else:
                out[f.name] = v
        return out

    @property
    def warning_codes(self) -> tuple[str, ...]:
        return tuple(w.code for w in self.warnings)


@dataclass(frozen=True)
class COLMResult(_Record):
    """Everything on the article's point-mass (COLM) sheet, Fig. 3."""

    system: str
    mass: np.ndarray                     # (2,) [mass]
    gravity: np.ndarray                  # [acceleration]
    crush_angle: np.ndarray              # Gamma [deg]
    drag_factor: np.ndarray              # (2,) f [-]
    travel_distance: np.ndarray          # (2,) d, Eq. 1-2 [length]
    departure_angle: np.ndarray          # (2,) phi, direction of travel to rest [deg]
    separation_speed: np.ndarray         # (2,) V, Eq. 3-4 [speed]
    separation_velocity: np.ndarray      # (2, 2) V_x, V_y [speed]
    approach_angle: np.ndarray           # (2,) theta [deg]
    heading: np.ndarray                  # (2,) heading used for PDOF [deg]
    determinant: np.ndarray              # m1 m2 sin(theta2 - theta1), A1-A2 [mass^2]
    momentum: np.ndarray                 # (2,) system momentum x, y (R1, R2) [mass*speed]
    impact_speed: np.ndarray             # (2,) v, Eq. A1-A2 [speed]
    impact_velocity: np.ndarray          # (2, 2) v_x, v_y [speed]
    impact_velocity_nt: np.ndarray       # (2, 2) v_n, v_t, Eq. A8-A11 [speed]
    separation_velocity_nt: np.ndarray   # (2, 2) V_n, V_t, Eq. A12-A15 [speed]
    closing_velocity: np.ndarray         # (2,) v_rn, v_rt = v2 - v1 in n-t [speed]
    restitution: np.ndarray              # e, Eq. 7 [-]
    impulse_ratio: np.ndarray            # mu = Pt/Pn, Eq. 15 [-]
    velocity_ratio: np.ndarray           # r, Eq. 14 [-]
    reduced_mass: np.ndarray             # mbar, Eq. 13 [mass]
    critical_impulse_ratio: np.ndarray   # mu_c = r/(1+e) [-]
    impulse: Impulse
    energy: Energy
    delta_v: np.ndarray                  # (2,) [speed]
    pdof: np.ndarray                     # (2,) [deg]
    edr_delta_v: np.ndarray              # (2,) Eq. 33 [speed]
    valid: np.ndarray                    # False where a hard rule failed (invalid="mask")
    warnings: tuple[PhysicalWarning, ...]
    flags: Mapping[str, np.ndarray]


@dataclass(frozen=True)
class PointMassImpactResult(_Record):
    """Forward point-mass impact: initial velocities, e and mu given; final velocities out."""

    system: str
    mass: np.ndarray                     # (2,) [mass]
    crush_angle: np.ndarray              # [deg]
    heading: np.ndarray                  # (2,) [deg]
    initial_velocity: np.ndarray         # (2, 2) [speed]
    initial_velocity_nt: np.ndarray      # (2, 2) [speed]
    initial_speed: np.ndarray            # (2,) [speed]
    closing_velocity: np.ndarray         # (2,) v_rn, v_rt [speed]
    velocity_ratio: np.ndarray           # r [-]
    reduced_mass: np.ndarray             # mbar [mass]
    restitution: np.ndarray              # e [-]
    critical_impulse_ratio: np.ndarray   # mu_c [-]
    impulse_ratio: np.ndarray            # mu [-]
    velocity: np.ndarray                 # (2, 2) final [speed]
    velocity_nt: np.ndarray              # (2, 2) final [speed]
    speed: np.ndarray                    # (2,) final [speed]
    impulse: Impulse
    energy: Energy
    delta_v: np.ndarray
    pdof: np.ndarray
    edr_delta_v: np.ndarray
    valid: np.ndarray
    warnings: tuple[PhysicalWarning, ...]
    flags: Mapping[str, np.ndarray]


@dataclass(frozen=True)
class PIMResult(_Record):
    """Everything on the article's planar impact (PIM) sheets, Figs. 8 and 10."""

    system: str
    mass: np.ndarray                     # (2,) [mass]
    yaw_inertia: np.ndarray              # (2,) I [inertia]
    radius_of_gyration_squared: np.ndarray  # (2,) k^2 = I/m [length^2]
    heading: np.ndarray                  # (2,) [deg]
    impact_distance: np.ndarray          # (2,) d [length]
    impact_angle: np.ndarray             # (2,) phi [deg]
    crush_angle: np.ndarray              # Gamma [deg]
    reduced_mass: np.ndarray             # mbar [mass]
    lever_arms: dict                     # d_a .. d_f [length]
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    q: np.ndarray
    closing_velocity: np.ndarray         # (2,) v_rn, v_rt at C [speed]
    velocity_ratio: np.ndarray           # r = v_rt / v_rn [-]
    restitution: np.ndarray              # e [-]
    critical_impulse_ratio: np.ndarray   # mu_0 [-]
    impulse_ratio: np.ndarray            # mu [-]
    impulse_ratio_pct: np.ndarray        # mu as a percent of mu_0 [%]
    initial_velocity: np.ndarray         # (2, 2) [speed]
    initial_velocity_nt: np.ndarray      # (2, 2) [speed]
    initial_velocity_c_nt: np.ndarray    # (2, 2) velocity of C on each vehicle [speed]
    initial_speed: np.ndarray            # (2,) [speed]
    initial_yaw_rate: np.ndarray         # (2,) [deg/s]
    velocity: np.ndarray                 # (2, 2) final [speed]
    velocity_nt: np.ndarray              # (2, 2) final [speed]
    velocity_c_nt: np.ndarray            # (2, 2) final velocity of C on each vehicle [speed]
    speed: np.ndarray                    # (2,) final [speed]
    yaw_rate: np.ndarray                 # (2,) final [deg/s]
    impulse: Impulse
    energy: Energy
    delta_v: np.ndarray                  # (2,) [speed]
    pdof: np.ndarray                     # (2,) [deg]
    edr_delta_v: np.ndarray              # (2,) [speed]
    valid: np.ndarray
    warnings: tuple[PhysicalWarning, ...]
    flags: Mapping[str, np.ndarray]
