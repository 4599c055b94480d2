"""Goal seek: solve one case input so that one result reaches a target value.

The article finds f1 such that e = 0 with a spreadsheet's search. Here the
input's whole valid range is first scanned in one vectorized worksheet call
(every grid point is a case), the sign changes of ``output - target`` give the
brackets, the bracket nearest the current value is kept, and
:func:`scipy.optimize.brentq` refines it. No bracket means no solution in the
range, and the error says which values the output does take there.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from . import case as cs
from .units import convert

GRID = 801


@dataclass(frozen=True)
class SeekResult:
    """Outcome of :func:`seek`: the solved input, the output reached and the solved case."""

    vary: str
    value: float
    target: str
    target_value: float
    achieved: float
    case: dict
    report: dict

    def to_dict(self) -> dict:
        return {"vary": self.vary, "value": self.value, "target": {"name": self.target, "value": self.target_value},
                "achieved": self.achieved, "case": self.case, "result": self.report}


def search_range(case: dict, vary: str, spec: cs.Field, current: float) -> tuple[float, float]:
    """Range scanned for ``vary``: its valid range, or a span around the current value."""
    units = case.get("units", "US")
    if spec.low is not None and spec.high is not None:
        lo, hi = spec.low, spec.high
    elif spec.search is not None:
        lo, hi = (convert(x, spec.kind, "US", units) for x in spec.search)
        lo, hi = current + lo, current + hi
    elif spec.kind == "angle":
        lo, hi = current - 180.0, current + 180.0
    elif spec.low is not None:
        lo, hi = spec.low, max(10.0 * abs(current), 1.0)
    else:
        span = max(10.0 * abs(current), 1.0)
        lo, hi = current - span, current + span
    if spec.low is not None:
        lo = max(lo, spec.low)
    if spec.high is not None:
        hi = min(hi, spec.high)
    eps = 1e-9 * (hi - lo)
    return (lo + eps if spec.low_open and lo == spec.low else lo,
            hi - eps if spec.high_open and hi == spec.high else hi)


def _output(report: dict, target: str) -> np.ndarray:
    try:
        v = cs.get_path(report, target)
    except KeyError:
        raise ValueError(f"--target {target}: not a result value (examples: restitution, impact_speed.0, "
                         "energy.loss_pct, yaw_rate.1)") from None
    arr = np.asarray(v, dtype=float) if not isinstance(v, dict) else None
    if arr is None:
        raise ValueError(f"--target {target}: is a group of values; name one, e.g. {target}.{next(iter(v))}")
    return arr


def _evaluate(case: dict, vary: str, target: str, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    trial = copy.deepcopy(case)
    cs.set_path(trial, vary, np.asarray(values, dtype=float))
    prep = cs.prepare(trial)
    res = cs.run(prep, invalid="mask")
    out = _output(cs.body_dict(prep, res), target)
    valid = res["pim"].valid & res["colm"].valid if prep.method == "compare" else res.valid
    if out.ndim and out.shape[0] == 2 and out.ndim > np.ndim(values):
        raise ValueError(f"--target {target}: has one value per vehicle; name one, e.g. {target}.0")
    out = np.broadcast_to(out, np.shape(values))
    return out, np.broadcast_to(valid, np.shape(values)) & np.isfinite(out)


def seek(case: dict, vary: str, target: str, value: float, bracket: tuple[float, float] | None = None) -> SeekResult:
    """Solve input ``vary`` so that result ``target`` equals ``value``.

    Parameters
    ----------
    case : dict
        A parsed case.
    vary : str
        Path of a numeric case field, e.g. ``"vehicles.0.drag_factor"``.
    target : str
        Path of a result value, e.g. ``"restitution"``.
    value : float
        Target value, in the case's units.
    bracket : (lo, hi), optional
        Range to search instead of the field's valid range.

    Raises
    ------
    ValueError
        If the paths are wrong or no value in the range reaches the target.

    Examples
    --------
    >>> from crashcalc import case as cs
    >>> c = cs.load("examples/colm_example1.json")
    >>> round(seek(c, "vehicles.0.drag_factor", "restitution", 0.0).value, 3)
    0.564
    """
    cs.prepare(case)   # the case itself must be valid
    spec = cs.field_for(vary)
    try:
        current = cs.get_path(case, vary)
    except KeyError:
        raise ValueError(f"--vary {vary}: the case has no such field to vary") from None
    if not cs._is_number(current):
        raise ValueError(f"--vary {vary}: must name a single number in the case; got {cs._short(current)}")
    if not np.isfinite(value):
        raise ValueError(f"--target {target}: the target value must be a finite number")
    current = float(current)
    if bracket is not None:
        lo, hi = (float(b) for b in bracket)
        if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
            raise ValueError(f"--range: must be two finite numbers LO < HI; got {lo:g} {hi:g}")
        # the range must stay valid for the field
        for b in (lo, hi):
            cs.number(vary, b, low=spec.low, high=spec.high, low_open=spec.low_open, high_open=spec.high_open)
        where = f"[{lo:.6g}, {hi:.6g}]"
    else:
        lo, hi = search_range(case, vary, spec, current)
        bounded = spec.low is not None and spec.high is not None
        where = spec.range_text(case.get("units", "US")) if bounded else f"[{lo:.6g}, {hi:.6g}]"
        where = where.removeprefix("in ")
    grid = np.linspace(lo, hi, GRID)
    out, ok = _evaluate(case, vary, target, grid)
    resid = out - value
    both = ok[:-1] & ok[1:]
    change = both & (np.sign(resid[:-1]) * np.sign(resid[1:]) <= 0)
    if not change.any():
        if ok.any():
            span = f"it ranges from {out[ok].min():.6g} to {out[ok].max():.6g} there"
        else:
            span = "no value there gives a valid case"
        raise ValueError(f"--vary {vary}: no value in {where} makes {target} = {value:g} ({span})")
    idx = np.flatnonzero(change)
    k = idx[np.argmin(np.abs(0.5 * (grid[idx] + grid[idx + 1]) - current))]
    a, b = grid[k], grid[k + 1]

    def f(x):
        o, good = _evaluate(case, vary, target, np.array([x]))
        return float(o[0] - value) if good[0] else np.nan

    if resid[k] == 0:
        x = a
    elif resid[k + 1] == 0:
        x = b
    else:
        x = brentq(f, a, b, xtol=1e-13, rtol=8.9e-16, maxiter=200)
    solved = copy.deepcopy(case)
    cs.set_path(solved, vary, float(x))
    rep = cs.solve(solved)
    achieved = float(cs.get_path(rep, target))
    return SeekResult(vary, float(x), target, float(value), achieved, solved, rep)
