"""The optional ``reconstruct`` and ``uncertainty`` blocks of a case: their declarations and rules.

A case may carry, beside the worksheet inputs::

    "reconstruct": {
      "unknowns": [{"path": "vehicles.0.speed", "low": 0, "high": 150},
                   {"path": "restitution", "low": 0, "high": 1}],
      "evidence": [{"result": "velocity.0.0", "value": 49.2, "sd": 1.5},
                   {"kind": "yaw_rate", "vehicle": 1, "value": 320, "sd": 20}],
      "travel": [{"vehicle": 0, "drag_factor": 0.7, "drag_factor_sd": 0.05,
                  "rest": [42, 52], "position_sd": 1.0}]
    },
    "uncertainty": {
      "n": 100000, "seed": 1,
      "inputs": [{"path": "vehicles.0.drag_factor", "distribution": "uniform", "low": 0.6, "high": 0.8}]
    }

``reconstruct`` (:mod:`crashcalc.reconstruct`) solves the unknowns, case paths
as ``seek --vary`` names them, so that the worksheet's results match the
evidence in the weighted least-squares sense. Evidence is a result path with a
value and a standard deviation (``result``), a named kind of evidence
(``kind`` and ``vehicle``: :data:`EVIDENCE_KINDS`), or a vehicle's travel from
separation to rest (``travel``: the COLM sheet's skid to stop, giving the
separation speed and direction with their uncertainty). ``uncertainty``
(:mod:`crashcalc.montecarlo`) gives case inputs probability distributions.

Both blocks are declared with :func:`crashcalc.case.schema.spec` like every
other field, so that :func:`~crashcalc.case.schema.read_record` checks their
types and ranges and ``docs/case.schema.json`` publishes them;
:func:`check_blocks` then checks what the declarations cannot say (paths that
name case fields and results of the case's worksheet, bounds inside the
field's valid range, low < high, whole numbers), appending every problem.
All values are in the case's unit system: an unknown's bounds and a
distribution's parameters in the unit of their field, an evidence value in
the unit of its result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..validation import InputError, describe_range, number, quote
from .schema import NONNEG, POS, spec

#: Largest Monte Carlo sample (the issue's cap) and the default size.
MAX_SAMPLES = 10_000_000
DEFAULT_SAMPLES = 10_000
MAX_SEED = 2 ** 63 - 1
#: Most unknowns a reconstruction takes, and most spread starts.
MAX_UNKNOWNS = 12
MAX_STARTS = 32
DEFAULT_STARTS = 4
#: Share of a normal distribution allowed outside its field's valid range (where it is truncated).
NORMAL_OUTSIDE = 1e-9

#: Named evidence kinds: what each compares with. Per-vehicle kinds need ``vehicle``.
EVIDENCE_KINDS = {
    "speed": "separation speed of the vehicle [speed]",
    "direction": "direction of the vehicle's separation velocity [deg]",
    "yaw_rate": "post-impact yaw rate [deg/s]",
    "delta_v": "delta-V of the vehicle [speed]",
    "edr_delta_v": "EDR longitudinal delta-V, dV cos(PDOF), Eq. 33 [speed]",
    "energy_loss": "kinetic energy loss of the collision [energy]",
}
PER_VEHICLE_KINDS = ("speed", "direction", "yaw_rate", "delta_v", "edr_delta_v")
DISTRIBUTIONS = ("normal", "uniform", "triangular", "truncated_normal")
SAMPLING = ("random", "sobol")


@dataclass(frozen=True)
class Unknown:
    """An input a reconstruction solves for: a numeric case path and, if wanted, its bounds."""

    path: str | None = spec("text", "numeric case path to solve, as seek --vary (e.g. vehicles.0.speed)",
                            required=True, label="Unknown")
    low: float | None = spec("dimensionless", "lower bound, in the field's unit (default: its valid range)",
                             label="Lower bound")
    high: float | None = spec("dimensionless", "upper bound, in the field's unit (default: its valid range)",
                              label="Upper bound")


@dataclass(frozen=True)
class Evidence:
    """One observed value the worksheet's result must match: a result path, or a named kind."""

    result: str | None = spec("text", "result path to match, as seek --target (e.g. velocity.0.0, yaw_rate.1, "
                                      "edr_delta_v.0, energy.loss)", label="Result")
    kind: str | None = spec("choice", "instead of result: " + ", ".join(EVIDENCE_KINDS), label="Kind",
                            choices=tuple(EVIDENCE_KINDS))
    vehicle: float | None = spec("dimensionless", "vehicle index 0 or 1 (with a per-vehicle kind)", low=0,
                                 high=1, whole=True, label="Vehicle")
    value: float | None = spec("dimensionless", "observed value, in the result's unit", required=True,
                               label="Value")
    sd: float | None = spec("dimensionless", "standard deviation of the observed value, in its unit",
                            required=True, label="Standard deviation", **POS)


@dataclass(frozen=True)
class Travel:
    """A vehicle's travel from separation to rest: its separation speed (skid to stop) and direction."""

    vehicle: float | None = spec("dimensionless", "vehicle index 0 or 1", low=0, high=1, whole=True,
                                 required=True, label="Vehicle")
    drag_factor: float | None = spec("dimensionless", "drag factor f from separation to rest", low=0.0,
                                     high=2.0, low_open=True, required=True, label="Drag factor f")
    drag_factor_sd: float | None = spec("dimensionless", "standard deviation of f", default=0.0,
                                        label="sd of f", **NONNEG)
    rest: tuple[float, float] | None = spec("length", "[x, y] CG travel from separation to rest", vector=True,
                                            label="Travel to rest")
    position_sd: float | None = spec("length", "standard deviation of each coordinate of the rest position "
                                               "(with rest)", default=0.0, label="sd of the rest position",
                                     **NONNEG)
    distance: float | None = spec("length", "CG travel to rest as a distance (instead of rest, with direction)",
                                  label="Travel to rest d", **POS)
    distance_sd: float | None = spec("length", "standard deviation of distance", default=0.0,
                                     label="sd of d", **NONNEG)
    direction: float | None = spec("angle", "direction of the travel to rest (with distance)",
                                   label="Direction of the travel")
    direction_sd: float | None = spec("angle", "standard deviation of direction", default=0.0,
                                      label="sd of the direction", **NONNEG)


@dataclass(frozen=True)
class Reconstruct:
    """Least-squares reconstruction: unknown inputs solved so that the results match the evidence."""

    unknowns: tuple[Unknown, ...] | None = spec("records", "unknowns", record=Unknown, min_items=1,
                                                max_items=MAX_UNKNOWNS, required=True, label="Unknowns")
    evidence: tuple[Evidence, ...] | None = spec("records", "evidence items", record=Evidence, min_items=0,
                                                 label="Evidence")
    travel: tuple[Travel, ...] | None = spec("records", "travels to rest", record=Travel, min_items=0,
                                             max_items=2, label="Travel to rest")
    starts: float | None = spec("dimensionless", "spread starts besides the case's values", low=0,
                                high=MAX_STARTS, whole=True, default=DEFAULT_STARTS, label="Spread starts")


@dataclass(frozen=True)
class Distribution:
    """The probability distribution of one numeric case input."""

    path: str | None = spec("text", "numeric case path (e.g. vehicles.0.drag_factor)", required=True,
                            label="Input")
    distribution: str | None = spec("choice", ", ".join(DISTRIBUTIONS), choices=DISTRIBUTIONS, required=True,
                                    label="Distribution")
    mean: float | None = spec("dimensionless", "mean (normal, truncated_normal; default: the case's value)",
                              label="Mean")
    sd: float | None = spec("dimensionless", "standard deviation (normal, truncated_normal)", label="sd", **POS)
    low: float | None = spec("dimensionless", "lower bound (uniform, triangular, truncated_normal)", label="Low")
    high: float | None = spec("dimensionless", "upper bound (uniform, triangular, truncated_normal)", label="High")
    mode: float | None = spec("dimensionless", "most likely value (triangular; default: the case's value)",
                              label="Mode")


@dataclass(frozen=True)
class Uncertainty:
    """Monte Carlo: distributions of case inputs, the sample size and the seed."""

    inputs: tuple[Distribution, ...] | None = spec("records", "input distributions (a reconstruction may sample "
                                                                  "its evidence only)", record=Distribution,
                                                   min_items=0, label="Uncertain inputs")
    n: float | None = spec("dimensionless", "number of samples", low=1, high=MAX_SAMPLES, whole=True,
                           default=DEFAULT_SAMPLES, label="Samples N")
    seed: float | None = spec("dimensionless", "seed of the random generator (same seed, same samples)", low=0,
                              high=MAX_SEED, high_text="2^63 - 1", whole=True, default=0, label="Seed")
    sampling: str | None = spec("choice", "random (default) or sobol (scrambled Sobol' points)", choices=SAMPLING,
                                default="random", label="Sampling")
    sample_evidence: bool | None = spec("bool", "reconstruction cases: draw every evidence value from a normal "
                                                "of its sd (default true)", default=True,
                                        label="Sample the evidence")


# ------------------------------------------------------------------ rules --

def whole(field: str, value, low: int | None = None, high: int | None = None, high_text: str = "",
          source: str = "case") -> int:
    """``value`` as an int; ``InputError`` naming ``field`` (and the range ``low`` to ``high``) if it is not a
    whole number in it: a fraction, inf or NaN, a bool, not a number at all, or out of range. Nothing is
    converted before it is judged, so that a huge or non-finite value is refused, not an OverflowError.

    >>> whole("n", 1e3, 1, 10_000)
    1000
    >>> whole("n", float("inf"), 1, 10_000)
    Traceback (most recent call last):
    ...
    crashcalc.validation.InputError: n: must be a whole number from 1 to 10,000; got inf
    """
    span = f" from {low:,} to {high_text or f'{high:,}'}" if low is not None and high is not None else ""
    n = None
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)):
        n = int(value)
    elif isinstance(value, (float, np.floating)) and math.isfinite(value) and value == math.floor(value):
        n = int(value)
    if n is None or (low is not None and n < low) or (high is not None and n > high):
        if n is not None:
            got = f"{n:,}" if abs(n) < 10 ** 30 else f"an integer of about {int(n.bit_length() * 0.30103) + 1:,} digits"
        else:
            got = f"{value:g}" if isinstance(value, (float, np.floating)) else quote(value)
        raise InputError(field, f"must be a whole number{span}; got {got}", source=source)
    return n


def input_field(case, path, where: str, source: str = "case"):
    """The :class:`~crashcalc.case.schema.Field` of a case path a block names, checked for the case.

    The path must be a numeric case field (:func:`crashcalc.case.field_for`)
    that the case's method uses and that the case gives a value; ``where`` is
    the block field that names it (``reconstruct.unknowns.0.path``).
    """
    from .paths import current_value, field_for

    try:
        f = field_for(path)
    except InputError as exc:
        raise InputError(where, f"{path!r} is {exc.message}", source=source) from None
    if case.method not in f.methods:
        raise InputError(where, f"{path!r} is not used by the {case.method} method (used by "
                                f"{', '.join(f.methods)})", source=source)
    try:
        current_value(case, path)
    except InputError:
        raise InputError(where, f"the case gives no value at {path!r} (give it one, or name the field the case "
                                "uses: e.g. vehicles.0.velocity.0 for a case that gives velocity)",
                         source=source) from None
    return f


def inside(where: str, value: float, f, system: str) -> float:
    """``value`` checked against the valid range of the field ``f`` (message naming ``where``)."""
    from ..units import label
    unit = label(f.kind, system) if f.kind != "length^2" else ""
    return float(number(where, value, unit=unit, **f.limits()))


def check_blocks(case, errors: list) -> None:
    """Append every problem of the case's ``reconstruct`` and ``uncertainty`` blocks to ``errors``."""
    unknown_paths = ()
    if case.reconstruct is not None:
        unknown_paths = _check_reconstruct(case, case.reconstruct, errors)
    if case.uncertainty is not None:
        _check_uncertainty(case, case.uncertainty, unknown_paths, errors)


def _collect(errors: list, fn, *args):
    try:
        return fn(*args)
    except InputError as exc:
        errors.append(exc)
        return None


def _check_reconstruct(case, block: Reconstruct, errors: list) -> tuple[str, ...]:
    seen: dict[str, int] = {}
    for k, u in enumerate(block.unknowns):
        where = f"reconstruct.unknowns.{k}"
        if u.path is None:
            continue
        if u.path in seen:
            errors.append(InputError(f"{where}.path", f"{u.path!r} is already unknown {seen[u.path]}"))
            continue
        seen[u.path] = k
        f = _collect(errors, input_field, case, u.path, f"{where}.path")
        if f is not None:
            _collect(errors, bounds_of, case, f, u, where)
    for k, ev in enumerate(block.evidence or ()):
        _collect(errors, evidence_path, case.method, ev, f"reconstruct.evidence.{k}")
    for k, tr in enumerate(block.travel or ()):
        _collect(errors, travel_values, case, tr, f"reconstruct.travel.{k}")
    if not block.evidence and not block.travel:
        errors.append(InputError("reconstruct.evidence", "no evidence: give evidence items (result or kind, value, "
                                                         "sd) or travel to rest"))
    return tuple(seen)


def bounds_of(case, f, u: Unknown, where: str) -> tuple[float, float]:
    """An unknown's bounds: its own (checked inside the field's valid range, low < high) or the field's."""
    system = case.system
    low = f.low if u.low is None else inside(f"{where}.low", u.low, f, system)
    high = f.high if u.high is None else inside(f"{where}.high", u.high, f, system)
    low = -math.inf if low is None else low
    high = math.inf if high is None else high
    if not low < high:
        raise InputError(f"{where}.low", f"must be less than high; got low {low:g} and high {high:g}")
    return low, high


def vehicle_index(where: str, value) -> int:
    return whole(where, value)


def evidence_path(method: str, ev: Evidence, where: str) -> tuple[str, bool]:
    """The result path an evidence item compares with and whether it is an angle (kind "direction" has no
    result path of its own: ``("direction.i", True)``)."""
    from .paths import result_getter, result_kind

    if (ev.result is None) == (ev.kind is None):
        which = "both" if ev.result is not None else "neither"
        raise InputError(f"{where}.result", f"give result or kind, not {which} (result: a result path such as "
                                            f"velocity.0.0; kind: one of {', '.join(EVIDENCE_KINDS)})")
    if ev.result is not None:
        if ev.vehicle is not None:
            raise InputError(f"{where}.vehicle", "give vehicle with kind, not with result (the result path names "
                                                 "the vehicle)")
        try:
            result_getter(method, ev.result, source="case")
            kind = result_kind(method, ev.result, source="case")
        except InputError as exc:
            raise InputError(f"{where}.result", f"{ev.result!r} {exc.message}") from None
        return ev.result, kind == "angle"
    if ev.kind in PER_VEHICLE_KINDS:
        if ev.vehicle is None:
            raise InputError(f"{where}.vehicle", f"missing; kind {ev.kind} needs the vehicle, 0 or 1")
        i = vehicle_index(f"{where}.vehicle", ev.vehicle)
    else:
        if ev.vehicle is not None:
            raise InputError(f"{where}.vehicle", f"kind {ev.kind} is not per vehicle: give no vehicle")
        i = None
    path = kind_path(method, ev.kind, i)
    if path is None:
        raise InputError(f"{where}.kind", f"the {method} worksheet has no {EVIDENCE_KINDS[ev.kind]}")
    return path, ev.kind == "direction"


#: Result path of each evidence kind per worksheet ("direction" is computed from the velocity components).
_KIND_PATHS = {
    "speed": {"pim": "speed.{i}", "point_mass": "speed.{i}", "colm": "separation_speed.{i}",
              "compare": "pim.speed.{i}"},
    "direction": {"pim": "direction.{i}", "point_mass": "direction.{i}", "colm": "departure_angle.{i}",
                  "compare": "pim.direction.{i}"},
    "yaw_rate": {"pim": "yaw_rate.{i}", "compare": "pim.yaw_rate.{i}"},
    "delta_v": {m: "delta_v.{i}" for m in ("pim", "point_mass", "colm")} | {"compare": "pim.delta_v.{i}"},
    "edr_delta_v": {m: "edr_delta_v.{i}" for m in ("pim", "point_mass", "colm")} | {"compare": "pim.edr_delta_v.{i}"},
    "energy_loss": {m: "energy.loss" for m in ("pim", "point_mass", "colm")} | {"compare": "pim.energy.loss"},
}


def kind_path(method: str, kind: str, vehicle: int | None) -> str | None:
    """The result path of evidence ``kind`` for ``vehicle`` on ``method``'s worksheet (None: it has none).

    ``direction.i`` (pim, point_mass) is not a declared result: it is the
    direction atan2(V_iy, V_ix) of the separation velocity, which
    :mod:`crashcalc.reconstruct` reads from ``velocity``.
    """
    pattern = _KIND_PATHS[kind].get(method)
    return None if pattern is None else pattern.format(i=vehicle)


def travel_values(case, tr: Travel, where: str) -> tuple[int, float, float, float, float]:
    """A travel to rest as evidence: ``(vehicle, speed, speed_sd, direction, direction_sd)``.

    Skid to stop V = sqrt(2 g f d) (Eq. 3-4); its standard deviation to first
    order, sd_V = V/2 sqrt((sd_f/f)^2 + (sd_d/d)^2). With the rest position as
    [x, y] and the same sd on each coordinate, the distance and the direction
    are uncorrelated: sd_d = position_sd and sd_direction = position_sd / d
    [rad]. The speed and the direction are then independent evidence.
    """
    i = vehicle_index(f"{where}.vehicle", tr.vehicle)
    if (tr.rest is None) == (tr.distance is None):
        which = "both" if tr.rest is not None else "neither"
        raise InputError(f"{where}.rest", f"give rest ([x, y]) or distance with direction, not {which}")
    if tr.rest is not None:
        for name in ("direction", "distance_sd", "direction_sd"):
            if getattr(tr, name):
                raise InputError(f"{where}.{name}", "give it with distance, not with rest (with rest, give "
                                                    "position_sd)")
        x, y = tr.rest
        d = math.hypot(x, y)
        if d == 0:
            raise InputError(f"{where}.rest", "the travel to rest is zero: its direction is undefined")
        direction = math.degrees(math.atan2(y, x))
        sd_d = tr.position_sd or 0.0
        sd_dir = math.degrees(sd_d / d)
    else:
        if tr.position_sd:
            raise InputError(f"{where}.position_sd", "give it with rest; with distance give distance_sd and "
                                                     "direction_sd")
        if tr.direction is None:
            raise InputError(f"{where}.direction", "missing; the direction of the travel to rest [deg], with "
                                                   "distance")
        d, direction = tr.distance, tr.direction
        sd_d, sd_dir = tr.distance_sd or 0.0, tr.direction_sd or 0.0
    f, sd_f = tr.drag_factor, tr.drag_factor_sd or 0.0
    speed = math.sqrt(2.0 * case.gravity * f * d)                      # Eq. (3)-(4)
    sd_speed = 0.5 * speed * math.hypot(sd_f / f, sd_d / d)
    if not sd_speed > 0:
        raise InputError(f"{where}.drag_factor_sd", "the separation speed has no uncertainty: give drag_factor_sd "
                                                    "or the distance's sd (position_sd or distance_sd) greater "
                                                    "than 0")
    if not sd_dir > 0:
        raise InputError(f"{where}.position_sd" if tr.rest is not None else f"{where}.direction_sd",
                         "the direction has no uncertainty: give it a standard deviation greater than 0")
    if kind_path(case.method, "speed", i) is None:
        raise InputError(f"{where}", f"the {case.method} worksheet has no separation velocity")
    return i, speed, sd_speed, direction, sd_dir


def _check_uncertainty(case, block: Uncertainty, unknowns: tuple[str, ...], errors: list) -> None:
    samples_evidence = case.reconstruct is not None and block.sample_evidence is not False
    if not block.inputs and not samples_evidence:
        errors.append(InputError("uncertainty.inputs", "missing; give at least one input distribution (a "
                                                       "reconstruction may instead sample its evidence only)"))
    seen: dict[str, int] = {}
    for k, d in enumerate(block.inputs or ()):
        where = f"uncertainty.inputs.{k}"
        if d.path is None or d.distribution is None:
            continue
        if d.path in seen:
            errors.append(InputError(f"{where}.path", f"{d.path!r} already has a distribution (input {seen[d.path]})"))
            continue
        seen[d.path] = k
        if d.path in unknowns:
            errors.append(InputError(f"{where}.path", f"{d.path!r} is an unknown of the reconstruction: it is solved, "
                                                      "not sampled"))
            continue
        f = _collect(errors, input_field, case, d.path, f"{where}.path")
        if f is not None:
            _collect(errors, distribution_params, case, f, d, where)


def distribution_params(case, f, d: Distribution, where: str) -> dict:
    """A distribution's parameters, checked: ``{kind, mean, sd, low, high, mode}`` (floats, inf for none).

    Every sample must be a valid value of the field: bounds are checked
    against its valid range. A normal distribution on a bounded field is
    truncated at the field's bounds when less than :data:`NORMAL_OUTSIDE` of
    it lies beyond them (the truncation is then invisible); otherwise it is an
    error that says to use ``truncated_normal``.
    """
    from scipy.special import ndtr

    from .paths import current_value

    system = case.system
    allowed = {"normal": ("mean", "sd"), "truncated_normal": ("mean", "sd", "low", "high"),
               "uniform": ("low", "high"), "triangular": ("low", "high", "mode")}[d.distribution]
    for name in ("mean", "sd", "low", "high", "mode"):
        if getattr(d, name) is not None and name not in allowed:
            raise InputError(f"{where}.{name}", f"not a parameter of {d.distribution} (give {', '.join(allowed)})")
    current = current_value(case, d.path)
    f_low = -math.inf if f.low is None else f.low
    f_high = math.inf if f.high is None else f.high
    out = dict(kind=d.distribution, mean=math.nan, sd=math.nan, low=f_low, high=f_high, mode=math.nan,
               low_open=f.low_open, high_open=f.high_open)
    if d.distribution in ("normal", "truncated_normal"):
        if d.sd is None:
            raise InputError(f"{where}.sd", f"missing; {d.distribution} needs its standard deviation (> 0)")
        out["mean"] = current if d.mean is None else d.mean
        out["sd"] = d.sd
    if d.distribution in ("uniform", "triangular", "truncated_normal"):
        for name in ("low", "high"):
            v = getattr(d, name)
            if v is None and (d.distribution != "truncated_normal" or out[name] in (-math.inf, math.inf)):
                raise InputError(f"{where}.{name}", f"missing; {d.distribution} needs low and high "
                                                    f"({f.range_text(system)})")
            if v is not None:
                out[name] = inside(f"{where}.{name}", v, f, system)
                out[f"{name}_open"] = False
        if not out["low"] < out["high"]:
            raise InputError(f"{where}.low", f"must be less than high; got low {out['low']:g} and high "
                                             f"{out['high']:g}")
    if d.distribution == "triangular":
        out["mode"] = current if d.mode is None else d.mode
        if not out["low"] <= out["mode"] <= out["high"]:
            raise InputError(f"{where}.mode", f"must be in [low, high] = [{out['low']:g}, {out['high']:g}]; got "
                                              f"{out['mode']:g}" + (" (the case's value)" if d.mode is None else ""))
    if d.distribution == "normal":
        inside(f"{where}.mean", out["mean"], f, system)
        mu, sd = out["mean"], out["sd"]
        outside = float(ndtr((f_low - mu) / sd) + ndtr((mu - f_high) / sd))
        if outside >= NORMAL_OUTSIDE:
            rng = describe_range(f.low, f.high, low_open=f.low_open, high_open=f.high_open)
            raise InputError(f"{where}.sd", f"a normal of mean {mu:g} and sd {sd:g} puts {100 * outside:.3g} % of "
                                            f"its samples outside the valid range ({rng}); use truncated_normal "
                                            "with low and high")
    return out
