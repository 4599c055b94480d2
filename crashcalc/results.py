"""Frozen result records of the worksheets, each field declaring its unit kind and shape.

Per-vehicle quantities are stacked on a leading axis of length 2 (index 0 is
vehicle 1); vectors add an axis of length 2 for their components, so
``velocity[1, 0]`` is V_2x. Any remaining axes are the broadcast shape of the
inputs (none for a single case). Units are those of the system the inputs were
given in (see :mod:`crashcalc.units`): "speed" is ft/s or m/s, and so on.

Every numeric field is declared with :func:`quantity`: its unit kind (a key of
:data:`crashcalc.units.LABELS`, or ``"length^2"``, ``"mass^2"``, ``"momentum"``)
and its leading axes (:data:`VEHICLE`, :data:`COMPONENT`, :data:`BOUNDS`).
:func:`schema` reads those declarations, so that tables, exports and
:mod:`crashcalc.batch` know every output's unit and shape without running a
worksheet, and :func:`value` reads one element of a result by its dotted name,
checked against the declaration.

A declaration also says how the field changes when the ground frame is
mirrored (``mirror``): ``""`` (it does not: speeds, energies, PDOF, e),
``"negate"`` (angles and yaw rates measured counter-clockwise, t-components,
ratios with a t-component such as mu), or ``"second"`` (the second component
of a vector: y of x-y, t of n-t, lateral of forward-lateral).
:mod:`crashcalc.frames` reads it to show results in SAE axes (y to the right,
clockwise angles) without converting anything inside the mechanics.

Results are read-only: every array a record holds is a read-only view
(``writeable`` False; the caller's own input arrays keep their flags) and its
``flags`` a :class:`ReadOnlyFlags` mapping, set when the record is built
(:class:`Frozen`), so that a result shared between sessions (the workbench
caches solutions across them) cannot be changed in place by one of them; an
in-place write raises ``ValueError``. Derive a new array instead
(``result.speed * 2``) or copy one (``result.speed.copy()``).

An entry that has no value by design (the mass of a fixed object, the drag
factor of a vehicle whose separation speed was entered directly) holds
``inf`` or NaN and is named in ``not_applicable`` of :func:`finite_outputs`;
it appears as ``null`` in JSON beside the field that explains it
(``fixed``, the case's own inputs).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, fields, is_dataclass
from functools import lru_cache
from typing import Mapping

import numpy as np

from .checks import PhysicalWarning

#: Leading axes of a declared field: one entry per vehicle, the two components of a vector
#: (x-y or n-t, as the field's doc says), or the low and high end of a range.
VEHICLE, COMPONENT, BOUNDS = "vehicle", "component", "bounds"
AXIS_LENGTH = {VEHICLE: 2, COMPONENT: 2, BOUNDS: 2}


@dataclass(frozen=True)
class Quantity:
    """Declaration of one result field: unit kind, leading axes and a plain description."""

    kind: str
    axes: tuple[str, ...] = ()
    doc: str = ""
    mirror: str = ""

    #: The ways a field changes in a mirrored frame (see the module docstring).
    MIRRORS = ("", "negate", "second")

    def __post_init__(self):
        if self.mirror not in self.MIRRORS:
            raise ValueError(f"mirror: must be one of {self.MIRRORS}; got {self.mirror!r}")
        if self.mirror == "second" and COMPONENT not in self.axes:
            raise ValueError("mirror 'second' needs a component axis")

    @property
    def lead(self) -> tuple[int, ...]:
        """Shape of the leading (per-vehicle, component, bounds) axes."""
        return tuple(AXIS_LENGTH[a] for a in self.axes)


def quantity(kind: str, *axes: str, doc: str = "", optional: bool = False, mirror: str = ""):
    """A dataclass field declaring a result quantity (``optional``: may be None for some worksheets or
    inputs; ``mirror``: how it changes in a mirrored frame)."""
    meta = {"quantity": Quantity(kind, tuple(axes), doc, mirror)}
    return dataclasses.field(default=None, metadata=meta) if optional else dataclasses.field(metadata=meta)


def group(record: type):
    """A dataclass field holding a nested record of type ``record`` (an :class:`Impulse`, say)."""
    return dataclasses.field(metadata={"group": record})


def read_only(value):
    """``value`` as a record holds it: an array as a read-only view of itself (a new view, so that the array
    given -- a caller's input, say -- keeps its own flags; an array already read-only as it is), anything
    else unchanged (numpy scalars are immutable already).

    >>> a = np.zeros(2)
    >>> v = read_only(a)
    >>> v.flags.writeable, a.flags.writeable
    (False, True)
    """
    if isinstance(value, np.ndarray) and value.flags.writeable:
        value = value.view()
        value.flags.writeable = False
    return value


class ReadOnlyFlags(dict):
    """A record's ``flags`` (check code -> mask): a dict that refuses changes (``TypeError``), its masks
    read-only arrays. Pickles and copies as a dict does; ``{**flags, code: mask}`` makes a new, plain one."""

    __slots__ = ()

    def __init__(self, flags=()):
        super().__init__((k, read_only(v)) for k, v in dict(flags).items())

    def _refuse(self, *args, **kwargs):
        raise TypeError("a result's flags are read-only: make a new mapping, {**result.flags, code: mask}")

    __setitem__ = __delitem__ = clear = pop = popitem = setdefault = update = __ior__ = _refuse

    def copy(self) -> dict:
        return dict(self)

    def __reduce__(self):
        return ReadOnlyFlags, (dict(self),)


class Frozen:
    """What makes a result record read-only: its ``__post_init__`` replaces every array field by a read-only
    view (:func:`read_only`) and ``flags`` by :class:`ReadOnlyFlags`, however the record is built (its
    ``__init__``, ``dataclasses.replace``). :func:`crashcalc.scalar._record`, which builds records without
    ``__init__``, gives them read-only arrays itself."""

    def __post_init__(self):
        for name in _field_names(type(self)):
            v = self.__dict__[name]
            if isinstance(v, np.ndarray):
                if v.flags.writeable:
                    object.__setattr__(self, name, read_only(v))
            elif name == "flags" and type(v) is not ReadOnlyFlags:
                object.__setattr__(self, name, ReadOnlyFlags(v))

    def __setstate__(self, state):
        """Unpickled or deep-copied (numpy hands back writable arrays): read-only again."""
        self.__dict__.update(state)
        Frozen.__post_init__(self)


@lru_cache(maxsize=None)
def _field_names(cls) -> tuple[str, ...]:
    return tuple(f.name for f in fields(cls))


@dataclass(frozen=True)
class Impulse(Frozen):
    """Impulse on vehicle 1 (vehicle 2 receives the opposite) [impulse], direction [deg]."""

    x: np.ndarray = quantity("impulse", doc="P_x")
    y: np.ndarray = quantity("impulse", doc="P_y", mirror="negate")
    n: np.ndarray = quantity("impulse", doc="P_n")
    t: np.ndarray = quantity("impulse", doc="P_t", mirror="negate")
    magnitude: np.ndarray = quantity("impulse", doc="|P|")
    direction: np.ndarray = quantity("angle", doc="direction of P on vehicle 1", mirror="negate")


@dataclass(frozen=True)
class Energy(Frozen):
    """System kinetic energy [energy] and the loss as a percent of the initial.

    For the planar worksheet, ``normal`` and ``tangential`` split the loss into
    the work of the normal and of the tangential impulse at C for an impulse
    that grows in a fixed ratio mu (the article's sheets); ``normal_range`` and
    ``tangential_range`` bound that split over every impulse history in which
    neither impulse component reverses (see :func:`crashcalc.planar.energy_split`).
    ``rotational_final`` is the post-impact yaw energy. The point-mass worksheet
    adds ``loss_eq12``, the loss from the article's Eq. (12), as a cross-check.
    """

    initial: np.ndarray = quantity("energy")
    final: np.ndarray = quantity("energy")
    loss: np.ndarray = quantity("energy")
    loss_pct: np.ndarray = quantity("percent")
    loss_eq12: np.ndarray | None = quantity("energy", optional=True)
    normal: np.ndarray | None = quantity("energy", optional=True)
    tangential: np.ndarray | None = quantity("energy", optional=True)
    normal_pct: np.ndarray | None = quantity("percent", optional=True)
    tangential_pct: np.ndarray | None = quantity("percent", optional=True)
    normal_range: np.ndarray | None = quantity("energy", BOUNDS, optional=True)
    tangential_range: np.ndarray | None = quantity("energy", BOUNDS, optional=True)
    rotational_final: np.ndarray | None = quantity("energy", optional=True)


@dataclass(frozen=True)
class LeverArms(Frozen):
    """The lever arms d_a ... d_f of Appendix B [length] (see :func:`crashcalc.planar.lever_arms`)."""

    a: np.ndarray = quantity("length", mirror="negate")
    b: np.ndarray = quantity("length")
    c: np.ndarray = quantity("length", mirror="negate")
    d: np.ndarray = quantity("length")
    e: np.ndarray = quantity("length", mirror="negate")
    f: np.ndarray = quantity("length", mirror="negate")


class _Record(Frozen):
    """Shared behaviour: read-only arrays (:class:`Frozen`), dict conversion and warning codes."""

    def to_dict(self) -> dict:
        """Nested dict of numpy values (lists come only at JSON time); flags left out."""
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "flags" or (f.name == "not_applicable" and not v):
                continue
            if is_dataclass(v):
                out[f.name] = {g.name: getattr(v, g.name) for g in fields(v) if getattr(v, g.name) is not None}
            elif f.name == "warnings":
                out[f.name] = [w.to_dict() for w in v]
            else:
                out[f.name] = v
        return out

    @property
    def warning_codes(self) -> tuple[str, ...]:
        return tuple(w.code for w in self.warnings)


_V, _C = VEHICLE, COMPONENT


def _warnings_field():
    return dataclasses.field(metadata={"warnings": True})


@dataclass(frozen=True)
class COLMResult(_Record):
    """Everything on the article's point-mass (COLM) sheet, Fig. 3.

    Against a fixed object (``fixed`` = [False, True]) vehicle 2's mass is
    infinite, and its drag factor, travel, departure and approach angles have
    no value (NaN, ``null`` in JSON); its velocities are zero. A vehicle whose
    separation speed was entered directly has no drag factor or travel
    distance; one that travelled over several segments shows the equivalent
    drag factor V^2 / (2 g d) over its total travel d.
    """

    system: str
    mass: np.ndarray = quantity("mass", _V)
    gravity: np.ndarray = quantity("acceleration")
    crush_angle: np.ndarray = quantity("angle", doc="Gamma", mirror="negate")
    drag_factor: np.ndarray = quantity("dimensionless", _V, doc="f (equivalent f over travel segments)")
    travel_distance: np.ndarray = quantity("length", _V, doc="d, Eq. 1-2 (total over travel segments)")
    departure_angle: np.ndarray = quantity("angle", _V, doc="phi, direction of travel after impact (to rest)",
                                           mirror="negate")
    separation_speed: np.ndarray = quantity("speed", _V, doc="V, Eq. 3-4")
    separation_velocity: np.ndarray = quantity("speed", _V, _C, doc="V_x, V_y", mirror="second")
    approach_angle: np.ndarray = quantity("angle", _V, doc="theta", mirror="negate")
    heading: np.ndarray = quantity("angle", _V, doc="heading used for the PDOF", mirror="negate")
    determinant: np.ndarray = quantity("mass^2", doc="m1 m2 sin(theta2 - theta1), A1-A2", mirror="negate")
    momentum: np.ndarray = quantity("momentum", _C, doc="momentum after separation x, y (R1, R2)",
                                    mirror="second")
    impact_speed: np.ndarray = quantity("speed", _V, doc="v, Eq. A1-A2")
    impact_velocity: np.ndarray = quantity("speed", _V, _C, doc="v_x, v_y", mirror="second")
    impact_velocity_nt: np.ndarray = quantity("speed", _V, _C, doc="v_n, v_t, Eq. A8-A11", mirror="second")
    separation_velocity_nt: np.ndarray = quantity("speed", _V, _C, doc="V_n, V_t, Eq. A12-A15", mirror="second")
    closing_velocity: np.ndarray = quantity("speed", _C, doc="v_rn, v_rt = v2 - v1 in n-t", mirror="second")
    restitution: np.ndarray = quantity("dimensionless", doc="e, Eq. 7")
    impulse_ratio: np.ndarray = quantity("dimensionless", doc="mu = Pt/Pn, Eq. 15", mirror="negate")
    velocity_ratio: np.ndarray = quantity("dimensionless", doc="r, Eq. 14", mirror="negate")
    reduced_mass: np.ndarray = quantity("mass", doc="mbar, Eq. 13 (m1 against a fixed object)")
    critical_impulse_ratio: np.ndarray = quantity("dimensionless", doc="mu_c = r/(1+e)", mirror="negate")
    impulse: Impulse = group(Impulse)
    energy: Energy = group(Energy)
    delta_v: np.ndarray = quantity("speed", _V)
    pdof: np.ndarray = quantity("angle", _V)
    edr_delta_v: np.ndarray = quantity("speed", _V, doc="Eq. 33")
    fixed: np.ndarray = quantity("bool", _V, doc="True for a fixed object (vehicle 2 only)")
    valid: np.ndarray = quantity("bool", doc="False where a hard rule failed (invalid='mask')")
    warnings: tuple[PhysicalWarning, ...] = _warnings_field()
    flags: Mapping[str, np.ndarray] = dataclasses.field(metadata={"flags": True})
    not_applicable: tuple[str, ...] = dataclasses.field(default=(), metadata={"notes": True})
    crush_energy: np.ndarray | None = quantity("energy", _V, doc="CRASH3 crush energy, with crush", optional=True)
    energy_equivalent_speed: np.ndarray | None = quantity("speed", _V, doc="EES = sqrt(2 E / m), with crush",
                                                           optional=True)


@dataclass(frozen=True)
class PointMassImpactResult(_Record):
    """Forward point-mass impact: initial velocities, e and mu given; final velocities out."""

    system: str
    mass: np.ndarray = quantity("mass", _V)
    crush_angle: np.ndarray = quantity("angle", mirror="negate")
    heading: np.ndarray = quantity("angle", _V, mirror="negate")
    initial_velocity: np.ndarray = quantity("speed", _V, _C, mirror="second")
    initial_velocity_nt: np.ndarray = quantity("speed", _V, _C, mirror="second")
    initial_speed: np.ndarray = quantity("speed", _V)
    closing_velocity: np.ndarray = quantity("speed", _C, doc="v_rn, v_rt", mirror="second")
    velocity_ratio: np.ndarray = quantity("dimensionless", doc="r", mirror="negate")
    reduced_mass: np.ndarray = quantity("mass")
    restitution: np.ndarray = quantity("dimensionless")
    critical_impulse_ratio: np.ndarray = quantity("dimensionless", doc="mu_c", mirror="negate")
    impulse_ratio: np.ndarray = quantity("dimensionless", mirror="negate")
    velocity: np.ndarray = quantity("speed", _V, _C, doc="final", mirror="second")
    velocity_nt: np.ndarray = quantity("speed", _V, _C, doc="final", mirror="second")
    speed: np.ndarray = quantity("speed", _V, doc="final")
    direction: np.ndarray = quantity("angle", _V, doc="direction of travel after impact", mirror="negate")
    impulse: Impulse = group(Impulse)
    energy: Energy = group(Energy)
    delta_v: np.ndarray = quantity("speed", _V)
    pdof: np.ndarray = quantity("angle", _V)
    edr_delta_v: np.ndarray = quantity("speed", _V)
    valid: np.ndarray = quantity("bool")
    warnings: tuple[PhysicalWarning, ...] = _warnings_field()
    flags: Mapping[str, np.ndarray] = dataclasses.field(metadata={"flags": True})
    not_applicable: tuple[str, ...] = dataclasses.field(default=(), metadata={"notes": True})


@dataclass(frozen=True)
class PIMResult(_Record):
    """Everything on the article's planar impact (PIM) sheets, Figs. 8 and 10.

    Against a fixed object (``fixed`` = [False, True]) vehicle 2's mass and
    yaw inertia are infinite and its k^2 has no value (``null`` in JSON); its
    velocities, yaw rates and delta-V are zero, and its heading, C and PDOF
    locate the object's face for the diagrams.
    """

    system: str
    mass: np.ndarray = quantity("mass", _V)
    yaw_inertia: np.ndarray = quantity("inertia", _V, doc="I")
    radius_of_gyration_squared: np.ndarray = quantity("length^2", _V, doc="k^2 = I/m")
    heading: np.ndarray = quantity("angle", _V, mirror="negate")
    impact_distance: np.ndarray = quantity("length", _V, doc="d")
    impact_angle: np.ndarray = quantity("angle", _V, doc="phi", mirror="negate")
    impact_point: np.ndarray = quantity("length", _V, _C, doc="C from the CG: forward, lateral (left)",
                                        mirror="second")
    crush_angle: np.ndarray = quantity("angle", doc="Gamma", mirror="negate")
    reduced_mass: np.ndarray = quantity("mass", doc="mbar (m1 against a fixed object)")
    lever_arms: LeverArms = group(LeverArms)
    A: np.ndarray = quantity("dimensionless")
    B: np.ndarray = quantity("dimensionless", mirror="negate")
    C: np.ndarray = quantity("dimensionless")
    D: np.ndarray = quantity("dimensionless")
    q: np.ndarray = quantity("dimensionless")
    closing_velocity: np.ndarray = quantity("speed", _C, doc="v_rn, v_rt at C", mirror="second")
    velocity_ratio: np.ndarray = quantity("dimensionless", doc="r = v_rt / v_rn", mirror="negate")
    restitution: np.ndarray = quantity("dimensionless")
    critical_impulse_ratio: np.ndarray = quantity("dimensionless", doc="mu_0", mirror="negate")
    impulse_ratio: np.ndarray = quantity("dimensionless", mirror="negate")
    impulse_ratio_pct: np.ndarray = quantity("percent", doc="mu as a percent of mu_0")
    initial_velocity: np.ndarray = quantity("speed", _V, _C, mirror="second")
    initial_velocity_nt: np.ndarray = quantity("speed", _V, _C, mirror="second")
    initial_velocity_c_nt: np.ndarray = quantity("speed", _V, _C, doc="velocity of C on each vehicle",
                                                 mirror="second")
    initial_speed: np.ndarray = quantity("speed", _V)
    initial_yaw_rate: np.ndarray = quantity("yaw_rate", _V, mirror="negate")
    velocity: np.ndarray = quantity("speed", _V, _C, doc="final", mirror="second")
    velocity_nt: np.ndarray = quantity("speed", _V, _C, doc="final", mirror="second")
    velocity_c_nt: np.ndarray = quantity("speed", _V, _C, doc="final velocity of C on each vehicle",
                                         mirror="second")
    speed: np.ndarray = quantity("speed", _V, doc="final")
    direction: np.ndarray = quantity("angle", _V, doc="direction of travel after impact", mirror="negate")
    yaw_rate: np.ndarray = quantity("yaw_rate", _V, doc="final", mirror="negate")
    delta_yaw_rate: np.ndarray = quantity("yaw_rate", _V, doc="final minus initial yaw rate", mirror="negate")
    impulse: Impulse = group(Impulse)
    energy: Energy = group(Energy)
    delta_v: np.ndarray = quantity("speed", _V)
    pdof: np.ndarray = quantity("angle", _V)
    edr_delta_v: np.ndarray = quantity("speed", _V)
    fixed: np.ndarray = quantity("bool", _V, doc="True for a fixed object (vehicle 2 only)")
    valid: np.ndarray = quantity("bool")
    warnings: tuple[PhysicalWarning, ...] = _warnings_field()
    flags: Mapping[str, np.ndarray] = dataclasses.field(metadata={"flags": True})
    not_applicable: tuple[str, ...] = dataclasses.field(default=(), metadata={"notes": True})
    available_friction: np.ndarray | None = quantity("dimensionless", doc="mu_f, with available friction",
                                                     optional=True)
    sliding: np.ndarray | None = quantity("bool", doc="True where C slides throughout (|mu_0| > mu_f), False "
                                                      "where it sticks (mu = mu_0) or the case is invalid; with "
                                                      "available friction",
                                          optional=True)
    crush_energy: np.ndarray | None = quantity("energy", _V, doc="CRASH3 crush energy, with crush", optional=True)
    energy_equivalent_speed: np.ndarray | None = quantity("speed", _V, doc="EES = sqrt(2 E / m), with crush",
                                                           optional=True)


RESULT_TYPES = (COLMResult, PointMassImpactResult, PIMResult)
#: The worksheet (case method) of each result type.
METHODS = {COLMResult: "colm", PointMassImpactResult: "point_mass", PIMResult: "pim"}


def method_of(result) -> str:
    """The case method ("colm", "pim", "point_mass") whose worksheet made ``result``."""
    return METHODS[type(result)]

#: Optional fields a result type always leaves None (COLM has no energy split, a point-mass impact
#: no Eq. 12 cross-check): declared, but no output of that worksheet (batch outputs, result paths).
LEFT_EMPTY: dict[type, tuple[str, ...]] = {
    COLMResult: ("energy.normal", "energy.tangential", "energy.normal_pct", "energy.tangential_pct",
                 "energy.normal_range", "energy.tangential_range", "energy.rotational_final"),
    PointMassImpactResult: ("energy.loss_eq12", "energy.normal", "energy.tangential", "energy.normal_pct",
                            "energy.tangential_pct", "energy.normal_range", "energy.tangential_range",
                            "energy.rotational_final"),
    PIMResult: ("energy.loss_eq12",),
}


@lru_cache(maxsize=None)
def schema(result_type: type) -> dict[str, Quantity]:
    """Every numeric output of a result type by dotted name (``"energy.loss"``), with its declaration.

    Groups are flattened; optional fields of a group are listed too (they are
    None where a worksheet has no such quantity: check :func:`value`).

    >>> s = schema(PIMResult)
    >>> s["yaw_rate"].kind, s["yaw_rate"].lead, s["energy.normal_range"].lead
    ('yaw_rate', (2,), (2,))
    """
    out: dict[str, Quantity] = {}
    _walk(result_type, "", out)
    return out


def _walk(cls, prefix: str, out: dict) -> None:
    for f in fields(cls):
        name = f.name
        if "quantity" in f.metadata:
            out[prefix + name] = f.metadata["quantity"]
        elif "group" in f.metadata:
            _walk(f.metadata["group"], prefix + name + ".", out)


def get(result, name: str):
    """The whole field ``name`` ("energy.loss", "yaw_rate") of a result: an array, or None."""
    obj = result
    for part in name.split("."):
        obj = getattr(obj, part)
        if obj is None:
            return None
    return obj


def value(result, path: str) -> float:
    """One element of a single-case result by its dotted path (``"yaw_rate.1"``, ``"velocity.0.1"``).

    The path is the field's name (:func:`schema`) followed by one index per
    leading axis. ``KeyError`` for a path the result type does not declare,
    or a field the worksheet leaves empty.

    >>> from crashcalc.planar import pim
    >>> res = pim(mass=(77.71, 77.71), yaw_inertia=(1575, 1575), heading=(0, 90), impact_distance=(7.1, 6.9),
    ...           impact_angle=(0, 159.4), velocity=((61.9, 0), (0, 73.14)), restitution=0.0, system="US")
    >>> round(value(res, "yaw_rate.1"), 2), round(value(res, "lever_arms.a"), 3)
    (323.3, -6.459)
    """
    name, index = split_path(type(result), path)
    arr = get(result, name)
    if arr is None:
        raise KeyError(path)
    return float(np.asarray(arr)[index])


def split_path(result_type: type, path: str) -> tuple[str, tuple[int, ...]]:
    """A result path -> (field name, index into its leading axes); ``KeyError`` if not declared."""
    decl = schema(result_type)
    parts = path.split(".")
    for cut in range(len(parts), 0, -1):
        name = ".".join(parts[:cut])
        if name in decl:
            rest = parts[cut:]
            lead = decl[name].lead
            if len(rest) != len(lead) or not all(p.isdigit() and int(p) < n for p, n in zip(rest, lead)):
                raise KeyError(path)
            return name, tuple(int(p) for p in rest)
    raise KeyError(path)


def finite_outputs(result, invalid: str, undefined: Mapping[str, str] | None = None,
                   not_applicable: Mapping[str, tuple[bool, bool]] | None = None):
    """Apply the rule that every output of an accepted case is a finite number.

    A non-finite output of an accepted case means the inputs overflowed
    double precision (a mass of 1e308, say): the case is refused with code
    ``"non_finite"`` (raised, or masked under ``invalid="mask"``, its outputs
    set to NaN). The fields of ``undefined`` (ratios that are 0/0 for some
    physical cases, such as mu = Pt/Pn with no normal impulse) are not refused
    but named in an ``"undefined_value"`` warning with the reason given.
    The fields of ``not_applicable`` name the entries that have no value by
    design: per vehicle (``(False, True)``: vehicle 2's) or the whole field
    (``True``); those may be ``inf`` or NaN and are not checked, and the
    result lists them by path in its ``not_applicable`` (so a report's null is
    never silent: it is named there, or by an ``undefined_value`` warning).
    """
    from . import checks as ck

    undefined = undefined or {}
    not_applicable = not_applicable or {}
    named = []                          # the result paths that have no value by design, for the report
    for name, spec in not_applicable.items():
        per = np.asarray(spec, dtype=bool)
        if per.ndim == 0:
            named += [name] if per else []
        else:
            named += [f"{name}.{i}" for i, flag in enumerate(per.tolist()) if flag]
    if tuple(named) != tuple(result.not_applicable):
        result = dataclasses.replace(result, not_applicable=tuple(named))
    valid = np.asarray(result.valid, dtype=bool)
    decl = schema(type(result))
    bad = np.zeros(valid.shape, dtype=bool)
    first: dict[str, np.ndarray] = {}
    odd: dict[str, np.ndarray] = {}
    for name, q in decl.items():
        if q.kind == "bool":
            continue
        arr = get(result, name)
        if arr is None:
            continue
        arr = np.asarray(arr, dtype=float)
        nonfinite = ~np.isfinite(arr)
        if name in not_applicable:
            skip = np.asarray(not_applicable[name], dtype=bool)
            if skip.ndim:                                 # per vehicle: on the leading axis
                skip = skip.reshape((2,) + (1,) * (arr.ndim - 1))
            nonfinite = nonfinite & ~skip
        if q.lead:
            nonfinite = nonfinite.any(axis=tuple(range(len(q.lead))))
        nonfinite = np.broadcast_to(nonfinite, np.broadcast_shapes(nonfinite.shape, valid.shape)) & valid
        if not nonfinite.any():
            continue
        if name in undefined:
            odd[name] = nonfinite
        else:
            first.setdefault(name, nonfinite)
            bad = bad | nonfinite
    if not first and not odd:
        if "undefined_value" in result.flags:
            return result
        return dataclasses.replace(result, flags={**result.flags, "undefined_value": np.zeros(valid.shape, bool)})
    if first:
        names = list(first)

        def message(i):
            hit = [n for n in names if (first[n] if first[n].ndim == 0 else first[n][i])]
            return (f"{hit[0]} is not a finite number for these inputs: they overflow double precision "
                    f"({', '.join(hit[:4])}{' ...' if len(hit) > 4 else ''}). Check the magnitudes and units of "
                    "the masses, inertias, distances, speeds and yaw rates.")

        bad = ck.resolve_invalid(invalid, bad, "non_finite", message)
        result = _mask(result, bad, decl)
    flags = {**result.flags, "undefined_value": np.zeros(np.shape(result.valid), bool)}
    result = dataclasses.replace(result, flags=flags)
    if odd:
        valid_now = np.asarray(result.valid, dtype=bool)
        checks = [ck.Check("undefined_value", odd[name] & valid_now, (lambda i, n=name: (
            f"{n} is undefined (0/0) for this case: {undefined[n]}. It is shown as n/a.")),
            f"{name} undefined (0/0): {undefined[name]}.") for name in odd]
        extra, flags = ck.collect(checks)
        merged = dict(result.flags)
        merged["undefined_value"] = flags["undefined_value"]
        result = dataclasses.replace(result, warnings=tuple(result.warnings) + extra, flags=merged)
    return result


def _mask(result, bad, decl):
    """``result`` with the cases ``bad`` refused: valid False, every output NaN, no flag set."""
    if not np.any(bad):
        return result
    changes: dict = {}
    groups: dict[str, dict] = {}
    for name, q in decl.items():
        if q.kind == "bool":
            continue
        arr = get(result, name)
        if arr is None:
            continue
        masked = np.where(bad, np.nan, _case_axes_last(np.asarray(arr, dtype=float), len(q.lead), bad.ndim))
        masked = masked[()] if masked.ndim == 0 else masked
        if "." in name:
            head, tail = name.split(".", 1)
            groups.setdefault(head, {})[tail] = masked
        else:
            changes[name] = masked
    for head, parts in groups.items():
        changes[head] = dataclasses.replace(getattr(result, head), **parts)
    valid = np.asarray(result.valid, dtype=bool) & ~bad
    changes["valid"] = valid[()] if valid.ndim == 0 else valid
    changes["flags"] = {k: np.asarray(v, dtype=bool) & valid for k, v in result.flags.items()}
    kept = tuple(w for w in result.warnings if np.any(changes["flags"].get(w.code, True)))
    changes["warnings"] = kept
    return dataclasses.replace(result, **changes)


def _case_axes_last(arr: np.ndarray, lead: int, cases: int) -> np.ndarray:
    """``arr`` (leading axes, then its own case axes) with size-1 case axes added so that it
    broadcasts against a mask over ``cases`` case axes: a per-vehicle input the cases do not vary
    (mass of shape (2,) next to 801 cases) is (2, 1), not (2,)."""
    missing = cases - (arr.ndim - lead)
    return arr.reshape(arr.shape[:lead] + (1,) * missing + arr.shape[lead:]) if missing > 0 else arr
