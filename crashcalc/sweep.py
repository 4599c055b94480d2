"""What-if sweeps: one case input over a range (or two, as a grid), chosen outputs, as a table.

An :class:`Axis` moves one case path (or several together, linked: the impact
center's distance and angle along a vehicle's side, say) through a list of
values; :func:`sweep` evaluates the case at every point of one axis, or of the
grid of two, in vectorized worksheet calls (a typed case carrying arrays,
:func:`crashcalc.case.paths.with_value`, in chunks of
:data:`crashcalc.batch.DEFAULT_CHUNK` points) and returns a :class:`Table`:
one row per point, the axis values first, then the outputs and ``valid``
(False where the worksheet refuses the case: not a collision). Points that
are not collisions have no outputs (NaN; None in JSON).

The article's Example 1 -> Example 2 (C moving along vehicle 2's side) is
one linked axis: :func:`along_side` gives its impact distances and angles.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import batch
from . import case as cs
from .case.blocks import input_field, whole
from .case.model import prepare_case
from .case.paths import result_getter, result_kind, with_value
from .case.solve import run
from .units import DISPLAY_SUFFIX, label
from .validation import InputError, number, quote

#: Most points of one sweep (a grid of 1000 x 1000).
MAX_POINTS = 1_000_000
DEFAULT_OUTPUTS = {
    "pim": ("delta_v.0", "delta_v.1", "energy.loss", "energy.loss_pct", "yaw_rate.0", "yaw_rate.1"),
    "point_mass": ("delta_v.0", "delta_v.1", "energy.loss", "energy.loss_pct", "speed.0", "speed.1"),
    "colm": ("impact_speed.0", "impact_speed.1", "restitution", "impulse_ratio", "delta_v.0", "delta_v.1"),
    "compare": ("colm.impact_speed.0", "colm.impact_speed.1", "pim.delta_v.0", "pim.delta_v.1",
                "pim.yaw_rate.0", "pim.yaw_rate.1"),
}


@dataclass(frozen=True)
class Axis:
    """One sweep axis: case paths moved together through their values (each a sequence of equal length)."""

    paths: tuple[str, ...]
    values: tuple[np.ndarray, ...]

    @property
    def steps(self) -> int:
        return len(self.values[0])


def axis(path: str, low: float | None = None, high: float | None = None, steps: int | None = None, *,
         values=None, link: dict | None = None) -> Axis:
    """An :class:`Axis`: ``path`` from ``low`` to ``high`` in ``steps`` equal steps, or through ``values``.

    Parameters
    ----------
    path : str
        Numeric case path, e.g. ``"vehicles.1.impact_angle"``.
    low, high : float, optional
        Range, in the field's unit (the case's system) [field unit].
    steps : int, optional
        Points of the range, ends included, 1 to :data:`MAX_POINTS` [-].
    values : sequence of float, optional
        Explicit values instead of a range [field unit].
    link : dict, optional
        Paths moved with ``path`` on the same axis: ``{path: (low, high)}``
        (equal steps too) or ``{path: values}`` (as many values) [field unit].

    Raises
    ------
    InputError
        Naming the path: no or bad steps (``source="steps"``), a range that is
        not two finite numbers (``"range"``), linked values of another length.

    >>> a = axis("vehicles.1.impact_angle", 90, 160, 8)
    >>> a.steps, float(a.values[0][1])
    (8, 100.0)
    """
    def one(lo, hi, vals, name):
        if vals is not None:
            arr = np.asarray(vals, dtype=float).ravel()
            if arr.size < 1 or not np.all(np.isfinite(arr)):
                raise InputError(name, "the values must be finite numbers (at least one)", source="vary")
            return arr
        try:
            n = whole("steps", steps, 1, MAX_POINTS)
        except InputError as exc:
            raise InputError(name, f"--steps {exc.message}", source="steps") from None
        if not (_finite_number(lo) and _finite_number(hi)):
            raise InputError(name, f"the range must be two finite numbers LO HI; got {quote(lo)} {quote(hi)}",
                             source="range")
        return np.linspace(float(lo), float(hi), n)

    paths, vals = [path], [one(low, high, values, path)]
    for p, spec_ in (link or {}).items():
        if isinstance(spec_, tuple) and len(spec_) == 2 and np.ndim(spec_[0]) == 0:
            v = one(spec_[0], spec_[1], None, p)
        else:
            v = one(None, None, spec_, p)
        if v.size != vals[0].size:
            raise InputError(p, f"a linked path needs as many values as {path} ({vals[0].size}); got {v.size}",
                             source="vary")
        paths.append(p)
        vals.append(v)
    return Axis(tuple(paths), tuple(vals))


def _finite_number(x) -> bool:
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, (bool, np.bool_)) \
        and math.isfinite(x)


def along_side(start: tuple[float, float], stop: tuple[float, float], steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Impact distances and angles of C moved on a straight line in a vehicle's frame.

    Parameters
    ----------
    start, stop : (float, float)
        C's (forward, lateral) coordinates from the CG, lateral positive to the
        left [length].
    steps : int
        Points of the line, ends included, 1 to :data:`MAX_POINTS` [-]
        (``InputError`` naming ``steps`` otherwise).

    Returns
    -------
    d : ndarray
        Distances CG -> C, the case field ``impact_distance`` [length].
    phi : ndarray
        Angles from the forward axis to CG -> C, counter-clockwise, the case
        field ``impact_angle``, unwrapped so that they move continuously [deg].

    Example 1 -> Example 2 on vehicle 2: C from 2.6 ft left of the CG
    (d = 2.6, phi = 90) to d = 6.9 ft, phi = 159.4 deg:

    >>> d, phi = along_side((0.0, 2.6), (6.9 * np.cos(np.radians(159.4)), 6.9 * np.sin(np.radians(159.4))), 3)
    >>> [round(float(x), 2) for x in d], [round(float(x), 1) for x in phi]
    ([2.6, 4.09, 6.9], [90.0, 142.1, 159.4])
    """
    t = np.linspace(0.0, 1.0, whole("steps", steps, 1, MAX_POINTS))
    fwd = start[0] + (stop[0] - start[0]) * t
    lat = start[1] + (stop[1] - start[1]) * t
    return np.hypot(fwd, lat), np.degrees(np.unwrap(np.arctan2(lat, fwd)))


@dataclass(frozen=True)
class Table:
    """A sweep's table: ``columns`` (axis paths, outputs, ``valid``), ``data`` one array per column,
    ``units`` each column's unit label, ``shape`` the grid's (steps,) or (steps1, steps2)."""

    columns: tuple[str, ...]
    data: dict[str, np.ndarray]
    units: dict[str, str]
    shape: tuple[int, ...]
    warnings: dict[str, int]

    def rows(self) -> list[list]:
        return [list(r) for r in zip(*(cs.plain(self.data[c]) for c in self.columns))]

    def to_dict(self) -> dict:
        return {"columns": list(self.columns), "units": self.units, "shape": list(self.shape),
                "warnings": self.warnings, "rows": self.rows()}

    def to_frame(self):
        import pandas as pd
        return pd.DataFrame({c: self.data[c] for c in self.columns})

    def to_csv(self) -> str:
        lines = [",".join(self.columns)]
        for row in self.rows():
            lines.append(",".join("" if v is None else (repr(float(v)) if not isinstance(v, bool) else str(v).lower())
                                  for v in row))
        return "\n".join(lines) + "\n"


def _check_axis(typed, ax: Axis) -> None:
    for p, vals in zip(ax.paths, ax.values):
        f = input_field(typed, p, p, source="vary")
        try:
            number(p, vals, **f.limits())
        except InputError as exc:
            raise InputError(p, f"the sweep leaves its valid range: {exc.message}", source="range") from None


def sweep(case: dict, axes, outputs=None, *, chunk: int = batch.DEFAULT_CHUNK,
          progress: Callable[[int, int], None] | None = None, cancel: Callable[[], bool] | None = None) -> Table:
    """Evaluate a case over one axis or a grid of two, keeping chosen outputs.

    Parameters
    ----------
    case : dict
        A parsed case.
    axes : Axis or sequence of one or two Axis
        The inputs varied (:func:`axis`); two axes make a grid (the first
        varies slowest).
    outputs : sequence of str, optional
        Result paths (as ``seek --target``); default :data:`DEFAULT_OUTPUTS`.
    chunk : int
        Points per worksheet call [-].
    progress : callable ``(done, total)``, optional
        Called after each chunk with the points evaluated and the sweep's
        points [-].
    cancel : callable ``() -> bool``, optional
        Polled after each chunk; True stops the sweep with
        :class:`crashcalc.batch.Cancelled`.

    Returns
    -------
    Table

    Raises
    ------
    InputError
        Naming the path: not a numeric field the case uses and gives
        (``source="vary"``), values outside its valid range (``"range"``), a
        bad output (``"output"``), too many points.

    Examples
    --------
    Example 2 with e from 0 to 0.5:

    >>> from crashcalc import case as cs
    >>> t = sweep(cs.load("examples/pim_example2.json"), axis("restitution", 0, 0.5, 6), ["energy.loss_pct"])
    >>> [round(float(x), 1) for x in t.data["energy.loss_pct"]]
    [19.1, 19.0, 18.7, 18.2, 17.4, 16.5]
    """
    typed = cs.prepare(case).case
    axes = [axes] if isinstance(axes, Axis) else list(axes)
    if not 1 <= len(axes) <= 2:
        raise InputError("vary", f"give one or two axes; got {len(axes)}", source="vary")
    seen = [p for ax in axes for p in ax.paths]
    for p in seen:
        if seen.count(p) > 1:
            raise InputError(p, "is varied twice", source="vary")
    for ax in axes:
        _check_axis(typed, ax)
    outs = list(dict.fromkeys(outputs)) if outputs else list(DEFAULT_OUTPUTS[typed.method])
    getters = [result_getter(typed.method, o, source="output") for o in outs]
    shape = tuple(ax.steps for ax in axes)
    total = math.prod(shape)
    if total > MAX_POINTS:
        raise InputError("steps", f"the sweep has {total:,} points; at most {MAX_POINTS:,}", source="steps")
    grids = np.meshgrid(*[np.arange(s) for s in shape], indexing="ij")
    columns = {}
    for ax, g in zip(axes, grids):
        for p, vals in zip(ax.paths, ax.values):
            columns[p] = vals[g.ravel()]
    data = {o: np.empty(total) for o in outs}
    valid = np.empty(total, dtype=bool)
    flagged: dict[str, int] = {}
    for start in range(0, total, batch._check_chunk(chunk)):
        stop = min(total, start + chunk)
        trial = typed
        for p, vals in columns.items():
            trial = with_value(trial, p, vals[start:stop])
        with np.errstate(all="ignore"):
            res = run(prepare_case(trial), invalid="mask")
            for o, g in zip(outs, getters):
                data[o][start:stop] = np.broadcast_to(np.asarray(g(res), dtype=float), (stop - start,))
        ok = res["colm"].valid & res["pim"].valid if typed.method == "compare" else res.valid
        valid[start:stop] = np.broadcast_to(ok, (stop - start,))
        for r in (res.values() if isinstance(res, dict) else (res,)):
            for w in r.warnings:
                flagged[w.code] = flagged.get(w.code, 0) + w.count
        if progress is not None:
            progress(stop, total)
        if cancel is not None and cancel():
            raise batch.Cancelled("sweep cancelled")
    system = typed.system
    units = {p: _unit(cs.field_for(p).kind, system) for p in columns}
    units.update({o: _unit(output_kind(typed.method, o), system) for o in outs})
    units["valid"] = ""
    table = {**columns, **{o: np.where(valid, data[o], np.nan) for o in outs}, "valid": valid}
    return Table(tuple(table), table, units, shape, flagged)


def output_kind(method: str, path: str) -> str:
    """The unit kind of a result path, ``"speed_display"`` for a speed asked in mph or km/h."""
    parts = path.split(".")
    head = parts[1] if method == "compare" and len(parts) > 1 else parts[0]
    if any(head.endswith(sfx) for sfx in DISPLAY_SUFFIX.values()):
        return "speed_display"
    return result_kind(method, path, source="output")


def _unit(kind: str, system: str) -> str:
    try:
        return label(kind, system)
    except KeyError:
        return ""
