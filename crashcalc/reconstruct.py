"""Least-squares reconstruction: solve case inputs so that the worksheet's results match the evidence.

The article says PIM cannot be run backwards: with e = 0 the map from initial
to final velocities is singular (``docs``: equations.md, "Beyond the sheets").
A reconstructionist does not need the inverse map, though: with the directions
of motion known and more evidence than unknowns (final velocities, yaw rates,
EDR delta-V, the travel to rest, the energy loss), the unknowns are the
weighted least-squares fit

    minimize  chi^2(x) = sum_i ((f_i(x) - y_i) / s_i)^2   over  low <= x <= high,

where x are case inputs (``reconstruct.unknowns``, case paths as ``seek
--vary``), f_i the worksheet's results (``reconstruct.evidence``, result paths
as ``seek --target``) and y_i +- s_i the evidence. One engine serves every
worksheet (COLM, PIM, point mass, compare).

How it is solved
----------------
* Every evaluation goes through a typed case carrying arrays
  (:func:`crashcalc.case.paths.with_value`): the finite-difference stencil of
  the Jacobian (central differences, one-sided at a bound), at every trial
  step of every start, is **one** vectorized worksheet call.
* :func:`levenberg_marquardt` runs bounded Levenberg-Marquardt on many
  problems at once (arrays of starts or of Monte Carlo samples): each
  iteration tries a ladder of damping factors and evaluates every trial point
  with its stencil in that one call, so the accepted point's Jacobian is
  already known. Bounds are kept by projection, with the unknowns at a bound
  whose gradient points outward held fixed.
* :func:`reconstruct` starts from the case's values and from a few spread
  starts (a Latin hypercube around them, seeded), keeps the best, and
  polishes it with :func:`scipy.optimize.least_squares` (trust region
  reflective, bounded), so that a local minimum found from one start is not
  reported as the answer when another start does better.
* At the solution, the weighted Jacobian J gives each unknown's standard
  error, sqrt(diag((J^T J)^-1)), not scaled by chi^2/dof (the evidence's sds
  are taken as known; chi^2 and its p-value tell whether they fit), and
  whether the evidence fixes the unknowns: the rank and condition number of J
  with its columns scaled to unit norm. A rank below the number of unknowns
  is an :class:`~crashcalc.validation.InputError` naming the unknowns in J's
  null space (the evidence does not fix them), as is evidence that counts
  fewer values than unknowns.
* With one unknown and one evidence value the problem is a root: the goal
  seek's method (:func:`root_1d`: the range scanned in one call, the
  bracket nearest the start refined with :func:`scipy.optimize.brentq`).
  :func:`crashcalc.seek.seek` is that special case.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq, least_squares
from scipy.stats import chi2 as chi2_dist
from scipy.stats import qmc

from . import case as cs
from .case.blocks import (DEFAULT_STARTS, MAX_STARTS, bounds_of, evidence_path, input_field, kind_path, travel_values,
                          whole)
from .case.model import Case, prepare_case
from .case.paths import current_value, result_getter, with_value
from .case.solve import run
from .geometry import wrap180
from .validation import InputError

#: Relative finite-difference step (central differences: about eps^(1/3)).
FD_STEP = 6e-6
#: Singular values of the column-scaled weighted Jacobian below this times the largest count as zero.
RANK_TOL = 1e-8
#: A null-space component of an unknown above this names it as not fixed by the evidence.
NULL_SHARE = 0.05
#: Damping ladder of each Levenberg-Marquardt iteration (factors on the current damping).
LADDER = (0.1, 1.0, 10.0)
#: Initial damping, and the damping beyond which a problem that cannot decrease its cost has converged.
LAMBDA0 = 1e-3
LAMBDA_MAX = 1e12
#: Convergence: scaled step, relative cost decrease, and the cost of an exact fit (Monte Carlo samples: MC_XTOL).
XTOL = 1e-11
FTOL = 1e-15
EXACT = 1e-26
MC_XTOL, MC_FTOL = 1e-9, 1e-13
MAX_ITER = 100


# ---------------------------------------------------------------- problem --

@dataclass(frozen=True)
class Unknown:
    """An unknown input: its case path, start, bounds and scale.

    ``low``/``high`` bound the solution (the block's bounds or the field's
    valid range); ``eval_low``/``eval_high`` bound every point evaluated (the
    field's valid range, open ends nudged inside), which the finite-difference
    stencil may use beyond ``low``/``high``.
    """

    path: str
    start: float
    low: float
    high: float
    eval_low: float
    eval_high: float
    scale: float
    spread: tuple[float, float]


@dataclass(frozen=True)
class Row:
    """One evidence value: what it reads from a result, the observed value and its sd."""

    label: str                              # result path, or a kind's path ("direction.0")
    source: str                             # the block field it comes from ("reconstruct.evidence.1")
    value: float
    sd: float
    get: Callable = field(repr=False)       # result -> values
    angle: bool = False                     # residual wrapped into [-180, 180)


def _nudged(f) -> tuple[float, float]:
    lo = -math.inf if f.low is None else f.low
    hi = math.inf if f.high is None else f.high
    width = hi - lo if math.isfinite(hi - lo) else max(abs(lo) if math.isfinite(lo) else 0.0,
                                                      abs(hi) if math.isfinite(hi) else 0.0, 1.0)
    if f.low_open and math.isfinite(lo):
        lo = lo + 1e-9 * width
    if f.high_open and math.isfinite(hi):
        hi = hi - 1e-9 * width
    return lo, hi


def make_unknown(case: Case, path: str, low: float, high: float) -> Unknown:
    """An :class:`Unknown` at the case's current value (clipped into ``[low, high]``)."""
    f = cs.field_for(path)
    e_lo, e_hi = _nudged(f)
    low, high = max(low, e_lo), min(high, e_hi)
    current = current_value(case, path)
    start = min(max(current, low), high)
    half = 0.5 * abs(start) if start != 0 else 1.0
    if f.kind == "angle":
        half = max(half, 30.0)
    s_lo, s_hi = max(low, start - half), min(high, start + half)
    if math.isfinite(low) and math.isfinite(high) and high - low <= 4 * half:
        s_lo, s_hi = low, high
    scale = max(abs(start), 0.5 * (s_hi - s_lo), 1e-6)
    return Unknown(path, start, low, high, e_lo, e_hi, scale, (s_lo, s_hi))


def _direction_getter(method: str, i: int):
    """Direction [deg] of vehicle ``i``'s separation velocity, from the result's velocity components."""
    from .results import get as field_value
    prefix = "pim" if method == "compare" else None
    name = "departure_angle" if method == "colm" else "velocity"

    def get(res):
        r = res[prefix] if prefix else res
        v = np.asarray(field_value(r, name))
        if name == "departure_angle":
            return v[i]
        return np.degrees(np.arctan2(v[i, 1], v[i, 0]))

    return get


def row_for(method: str, path: str, angle: bool, value: float, sd: float, source: str) -> Row:
    """A :class:`Row` comparing result ``path`` (or a kind's ``direction.i``) with ``value`` +- ``sd``."""
    parts = path.split(".")
    head = parts[1] if method == "compare" else parts[0]
    if head == "direction" and parts[-1].isdigit() and (method != "colm"):
        return Row(path, source, value, sd, _direction_getter(method, int(parts[-1])), True)
    return Row(path, source, value, sd, result_getter(method, path, source="case"), angle)


def evidence_rows(case: Case) -> list[Row]:
    """Every evidence value of the case's ``reconstruct`` block, as rows (a travel to rest gives two)."""
    block = case.reconstruct
    rows = []
    for k, ev in enumerate(block.evidence or ()):
        where = f"reconstruct.evidence.{k}"
        path, angle = evidence_path(case.method, ev, where)
        rows.append(row_for(case.method, path, angle, ev.value, ev.sd, where))
    for k, tr in enumerate(block.travel or ()):
        where = f"reconstruct.travel.{k}"
        i, speed, sd_speed, direction, sd_dir = travel_values(case, tr, where)
        rows.append(row_for(case.method, kind_path(case.method, "speed", i), False, speed, sd_speed, where))
        rows.append(row_for(case.method, kind_path(case.method, "direction", i), True, direction, sd_dir, where))
    return rows


def block_unknowns(case: Case) -> list[Unknown]:
    """The unknowns of the case's ``reconstruct`` block, checked."""
    out = []
    for k, u in enumerate(case.reconstruct.unknowns):
        where = f"reconstruct.unknowns.{k}"
        f = input_field(case, u.path, f"{where}.path")
        low, high = bounds_of(case, f, u, where)
        out.append(make_unknown(case, u.path, low, high))
    return out


class Problem:
    """A validated case, its unknowns and evidence rows; evaluates many points in one worksheet call.

    ``sampled`` maps case paths to arrays of S per-problem values (Monte
    Carlo samples of uncertain inputs); without it every problem shares the
    case's values (the starts of one reconstruction).
    """

    def __init__(self, case: Case, unknowns: Sequence[Unknown], rows: Sequence[Row],
                 sampled: dict[str, np.ndarray] | None = None):
        self.case, self.unknowns, self.rows = case, tuple(unknowns), tuple(rows)
        self.sampled = dict(sampled or {})
        self.k, self.m = len(self.unknowns), len(self.rows)
        self.low = np.array([u.low for u in self.unknowns])
        self.high = np.array([u.high for u in self.unknowns])
        self.eval_low = np.array([u.eval_low for u in self.unknowns])
        self.eval_high = np.array([u.eval_high for u in self.unknowns])
        self.scale = np.array([u.scale for u in self.unknowns])
        self.obs = np.array([r.value for r in self.rows])
        self.sd = np.array([r.sd for r in self.rows])
        self.angle = np.array([r.angle for r in self.rows], dtype=bool)
        self.scan = None            # (points, values, valid) of the last root_1d scan, for its message

    def trial(self, X: np.ndarray, idx=None) -> Case:
        """The typed case at points ``X`` (shape ``(S, Q, k)``) of problems ``idx`` (default all)."""
        trial = self.case
        for path, values in self.sampled.items():
            v = values if idx is None else values[idx]
            trial = with_value(trial, path, v[:, None])
        for j, u in enumerate(self.unknowns):
            trial = with_value(trial, u.path, X[..., j])
        return trial

    def evaluate(self, X: np.ndarray, idx=None, getters=None):
        """Run the worksheet at points ``X`` (``(S, Q, k)``): ``(values (S, Q, m), valid (S, Q), result)``.

        ``valid`` is False where the worksheet refused the case (not a
        collision) or a value is not finite. ``getters`` replace the rows'.
        """
        X = np.asarray(X, dtype=float)
        prep = prepare_case(self.trial(X, idx))
        with np.errstate(all="ignore"):
            res = run(prep, invalid="mask")
            shape = X.shape[:-1]
            gets = getters if getters is not None else [r.get for r in self.rows]
            vals = np.stack([np.broadcast_to(np.asarray(g(res), dtype=float), shape) for g in gets], axis=-1) \
                if gets else np.zeros(shape + (0,))
        ok = res["pim"].valid & res["colm"].valid if prep.method == "compare" else res.valid
        valid = np.broadcast_to(np.asarray(ok, dtype=bool), shape) & np.isfinite(vals).all(axis=-1)
        return vals, valid, res

    def residuals(self, vals: np.ndarray, obs=None) -> np.ndarray:
        """Weighted residuals (value - observed) / sd, angles wrapped into [-180, 180)."""
        d = vals - (self.obs if obs is None else obs)
        if self.angle.any():
            d = np.where(self.angle, wrap180(d), d)
        return d / self.sd

    def stencil_points(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Points ``(..., 2k + 1, k)`` of the finite-difference stencil at ``X`` (``(..., k)``), and the
        actual steps up and down (``(..., k)``: zero where a step would leave the field's range)."""
        h = FD_STEP * np.maximum(np.abs(X), self.scale)
        up = np.minimum(X + h, self.eval_high)
        down = np.maximum(X - h, self.eval_low)
        eye = np.eye(self.k, dtype=bool)
        plus = np.where(eye, up[..., None, :], X[..., None, :])
        minus = np.where(eye, down[..., None, :], X[..., None, :])
        pts = np.concatenate([X[..., None, :], plus, minus], axis=-2)
        return pts, up - X, X - down

    def stencil(self, X: np.ndarray, idx=None, obs=None):
        """Weighted residuals and Jacobian at points ``X`` (``(S, L, k)``), in one worksheet call.

        Returns ``r`` (S, L, m), ``J`` (S, L, m, k), ``valid`` (S, L) and the
        values (S, L, m). Central differences where both neighbours are valid,
        one-sided otherwise; ``valid`` is False where the point itself or
        both neighbours of an unknown are invalid.
        """
        S, L, k = X.shape
        pts, dp, dm = self.stencil_points(X)                               # (S, L, P, k)
        vals, ok, _ = self.evaluate(pts.reshape(S, L * (2 * k + 1), k), idx)
        vals = vals.reshape(S, L, 2 * k + 1, self.m)
        ok = ok.reshape(S, L, 2 * k + 1)
        f0, fp, fm = vals[:, :, 0], vals[:, :, 1:k + 1], vals[:, :, k + 1:]
        okp = ok[:, :, 1:k + 1] & (dp > 0)
        okm = ok[:, :, k + 1:] & (dm > 0)

        def diff(a, b):
            d = a - b
            return np.where(self.angle, wrap180(d), d) if self.angle.any() else d

        with np.errstate(all="ignore"):
            central = diff(fp, fm) / (dp + dm)[..., None]
            forward = diff(fp, f0[:, :, None, :]) / dp[..., None]
            backward = diff(f0[:, :, None, :], fm) / dm[..., None]
        deriv = np.where((okp & okm)[..., None], central, np.where(okp[..., None], forward, backward))
        J = np.swapaxes(deriv, -1, -2) / self.sd[:, None]                    # (S, L, m, k)
        r = self.residuals(f0, None if obs is None else obs[:, None, :])
        valid = ok[:, :, 0] & (okp | okm).all(axis=-1) & np.isfinite(J).all(axis=(-1, -2))
        return r, J, valid, f0


# ---------------------------------------------------------------- solver --

@dataclass(frozen=True)
class Fit:
    """Outcome of :func:`levenberg_marquardt` for S problems."""

    x: np.ndarray            # (S, k) solutions
    cost: np.ndarray         # (S,) 0.5 chi^2 (inf where no valid point was found)
    r: np.ndarray            # (S, m) weighted residuals
    J: np.ndarray            # (S, m, k) weighted Jacobian
    values: np.ndarray       # (S, m) fitted values
    converged: np.ndarray    # (S,) bool
    iterations: int


def _steps(J, r, x, lam, low, high, ladder):
    """Levenberg-Marquardt steps (S, L, k) for each damping of the ladder, bounds kept by projection."""
    g = np.einsum("smk,sm->sk", J, r)
    fixed = ((x <= low) & (g > 0)) | ((x >= high) & (g < 0))               # at a bound, pushed outward
    Jf = np.where(fixed[:, None, :], 0.0, J)
    H = np.einsum("smk,sml->skl", Jf, Jf)
    g = np.einsum("smk,sm->sk", Jf, r)
    diag = np.maximum(np.einsum("skk->sk", H), 1e-12 * np.maximum(np.einsum("skk->sk", H).max(-1, keepdims=True),
                                                                     1e-300))
    diag = np.where(fixed, 1.0, diag)
    k = x.shape[-1]
    eye = np.eye(k)
    damp = lam[:, None] * np.asarray(ladder)[None, :]                        # (S, L)
    A = H[:, None] + damp[..., None, None] * (diag[:, None, :, None] * eye) + fixed[:, None, :, None] * eye
    rhs = np.broadcast_to(-g[:, None, :], A.shape[:-1])
    with np.errstate(all="ignore"):
        step = np.linalg.solve(A, rhs[..., None])[..., 0]
    step = np.where(fixed[:, None, :] | ~np.isfinite(step), 0.0, step)
    return np.clip(x[:, None, :] + step, low, high)


def levenberg_marquardt(problem: Problem, X0: np.ndarray, obs: np.ndarray | None = None, *,
                        max_iter: int = MAX_ITER, ladder=LADDER, idx=None, xtol: float = XTOL,
                        ftol: float = FTOL) -> Fit:
    """Bounded Levenberg-Marquardt on S problems at once, vectorized across them.

    Parameters
    ----------
    problem : Problem
        The case, its unknowns and evidence rows.
    X0 : ndarray, shape (S, k)
        Starting points, in the unknowns' units.
    obs : ndarray, shape (S, m), optional
        Observed values per problem (Monte Carlo samples of the evidence);
        default the rows' values.
    max_iter : int
        Iterations at most [-]; one worksheet call each.
    ladder : sequence of float
        Damping factors tried in each iteration [-].
    idx : array of int, optional
        The problems of ``problem.sampled`` these S are (default all).
    xtol, ftol : float
        A problem has converged when an accepted step moves no unknown by more
        than ``xtol`` times its scale, or lowers the cost by at most ``ftol``
        times the cost [-].

    Returns
    -------
    Fit
        ``converged`` is False where the iterations ran out or no valid start
        was found (``cost`` inf).
    """
    X = np.array(np.clip(X0, problem.low, problem.high), dtype=float)
    S = X.shape[0]
    ids = np.arange(S) if idx is None else np.asarray(idx)
    ob = None if obs is None else np.asarray(obs, dtype=float)
    r, J, valid, vals = problem.stencil(X[:, None, :], ids, None if ob is None else ob)
    r, J, valid, vals = r[:, 0], J[:, 0], valid[:, 0], vals[:, 0]
    cost = np.where(valid, 0.5 * np.sum(r * r, axis=-1), np.inf)
    lam = np.full(S, LAMBDA0)
    done = ~valid | (cost <= EXACT)
    converged = valid & (cost <= EXACT)
    it = 0
    for it in range(1, max_iter + 1):
        a = np.flatnonzero(~done)
        if a.size == 0:
            break
        cand = _steps(J[a], r[a], X[a], lam[a], problem.low, problem.high, ladder)      # (A, L, k)
        rc, Jc, vc, valc = problem.stencil(cand, ids[a], None if ob is None else ob[a])
        cc = np.where(vc, 0.5 * np.sum(rc * rc, axis=-1), np.inf)
        best = np.argmin(cc, axis=1)
        pick = np.arange(a.size)
        new_cost = cc[pick, best]
        better = new_cost < cost[a]
        step = np.abs(cand[pick, best] - X[a]) / problem.scale
        small = (step.max(axis=-1) <= xtol) | (cost[a] - new_cost <= ftol * cost[a])
        acc = a[better]
        X[acc], r[acc], J[acc] = cand[pick, best][better], rc[pick, best][better], Jc[pick, best][better]
        vals[acc], cost[acc] = valc[pick, best][better], new_cost[better]
        lam[acc] = np.maximum(lam[acc] * np.asarray(ladder)[best[better]] / 3.0, 1e-15)
        rej = a[~better]
        lam[rej] = lam[rej] * 10.0 * max(ladder)
        fin = acc[(small[better]) | (cost[acc] <= EXACT)]
        stalled = rej[lam[rej] > LAMBDA_MAX]
        done[fin] = converged[fin] = True
        done[stalled] = converged[stalled] = True
    return Fit(X, cost, r, J, vals, converged, it)


# ---------------------------------------------------------------- answers --

@dataclass(frozen=True)
class Determined:
    """Whether the evidence fixes the unknowns: the weighted Jacobian's rank and condition number.

    Both are of J with its columns scaled to unit norm (so that the units of
    the unknowns do not matter). ``free`` names the unknowns the evidence does
    not fix (empty when determined).
    """

    rank: int
    unknowns: int
    condition: float
    free: tuple[str, ...] = ()

    @property
    def determined(self) -> bool:
        return self.rank == self.unknowns

    def to_dict(self) -> dict:
        return {"determined": self.determined, "rank": self.rank, "unknowns": self.unknowns,
                "condition": self.condition if math.isfinite(self.condition) else None}


def determinedness(J: np.ndarray, paths: Sequence[str]) -> Determined:
    """Rank, condition number and not-fixed unknowns of a weighted Jacobian.

    Parameters
    ----------
    J : ndarray, shape (m, k)
        d((f_i - y_i) / s_i) / dx_j [1 / unit of x_j].
    paths : sequence of str
        The unknowns' case paths, in the column order.

    Returns
    -------
    Determined
        Of J with unit-norm columns: singular values below :data:`RANK_TOL`
        times the largest count as zero; the unknowns whose share of the null
        space exceeds :data:`NULL_SHARE` are ``free``.
    """
    k = J.shape[1]
    norms = np.linalg.norm(J, axis=0)
    Js = J / np.where(norms > 0, norms, 1.0)
    Js = np.where(norms > 0, Js, 0.0)
    if J.shape[0] < k:
        Js = np.vstack([Js, np.zeros((k - J.shape[0], k))])
    _, s, vt = np.linalg.svd(Js)
    rank = int(np.sum(s > RANK_TOL * max(s[0], 1e-300))) if s.size else 0
    condition = float(s[0] / s[-1]) if s.size and s[-1] > 0 else math.inf
    null = vt[rank:]
    share = np.sqrt(np.sum(null * null, axis=0)) if null.size else np.zeros(k)
    free = tuple(p for p, sh in zip(paths, share) if sh > NULL_SHARE)
    return Determined(rank, k, condition, free)


def not_fixed_error(det: Determined, n_values: int, n_unknowns: int) -> InputError:
    names = ", ".join(det.free) if det.free else "the unknowns together"
    if n_values < n_unknowns:
        return InputError("reconstruct.unknowns", f"{n_unknowns} unknowns but only {n_values} evidence values: the "
                                                  f"evidence does not fix {names}; add evidence or give these "
                                                  "inputs values instead of solving them")
    return InputError("reconstruct.unknowns", f"the evidence does not fix {names} (the weighted Jacobian has rank "
                                              f"{det.rank} of {det.unknowns}); add evidence that depends on them or "
                                              "give them values instead of solving them")


@dataclass(frozen=True)
class FittedUnknown:
    path: str
    value: float
    sd: float
    low: float
    high: float
    at_bound: bool

    def to_dict(self) -> dict:
        fin = lambda x: x if math.isfinite(x) else None  # noqa: E731
        return {"path": self.path, "value": self.value, "sd": fin(self.sd), "low": fin(self.low),
                "high": fin(self.high), "at_bound": self.at_bound}


@dataclass(frozen=True)
class FittedEvidence:
    result: str
    source: str
    value: float
    sd: float
    fitted: float
    residual: float

    def to_dict(self) -> dict:
        return {"result": self.result, "source": self.source, "value": self.value, "sd": self.sd,
                "fitted": self.fitted, "residual": self.residual}


@dataclass(frozen=True)
class Reconstruction:
    """Outcome of :func:`reconstruct`: the solved unknowns, the fit to the evidence and the solved case.

    ``residual`` of each evidence item is (fitted - value) / sd; ``chi2`` is
    their sum of squares, ``dof`` the number of evidence values minus the
    number of unknowns, ``chi2_p`` the probability of a chi^2 at least this
    large if the evidence's sds are right (None for dof 0). ``case`` is the
    case with the solved values, ``report`` its worksheet result
    (:func:`crashcalc.case.solve`) with its warnings.
    """

    unknowns: tuple[FittedUnknown, ...]
    evidence: tuple[FittedEvidence, ...]
    chi2: float
    dof: int
    chi2_p: float | None
    determined: Determined
    case: dict
    report: dict
    starts: int
    evaluations: int

    def to_dict(self) -> dict:
        return {"unknowns": [u.to_dict() for u in self.unknowns], "evidence": [e.to_dict() for e in self.evidence],
                "chi2": self.chi2, "dof": self.dof, "chi2_p": self.chi2_p, "determined": self.determined.to_dict(),
                "starts": self.starts, "evaluations": self.evaluations, "case": self.case, "result": self.report}


def start_points(problem: Problem, spread: int, seed: int = 0) -> np.ndarray:
    """The case's values and ``spread`` Latin-hypercube points in the unknowns' spread boxes.

    Parameters
    ----------
    problem : Problem
    spread : int
        Spread starts [-].
    seed : int
        Seed of the Latin hypercube: the same starts every time [-].

    Returns
    -------
    ndarray, shape (1 + spread, k)
        Each unknown's box is its bounds when they are finite and not much wider
        than its value, else its value +- half of it (+- 30 deg at least for an
        angle; +-1 around 0), cut to its bounds [unit of each unknown].
    """
    x0 = np.array([u.start for u in problem.unknowns])
    if spread == 0:
        return x0[None, :]
    lo = np.array([u.spread[0] for u in problem.unknowns])
    hi = np.array([u.spread[1] for u in problem.unknowns])
    pts = lo + (hi - lo) * qmc.LatinHypercube(d=problem.k, seed=seed).random(spread)
    return np.vstack([x0, pts])


class _Cached:
    """``fun`` and ``jac`` for :func:`scipy.optimize.least_squares` from one stencil call per point."""

    def __init__(self, problem: Problem):
        self.problem, self.x, self.J, self.calls = problem, None, None, 0

    def fun(self, x):
        self.calls += 1
        r, J, valid, _ = self.problem.stencil(np.asarray(x, dtype=float)[None, None, :])
        if not valid[0, 0]:
            return np.full(self.problem.m, np.nan)
        self.x, self.J = np.array(x, dtype=float), J[0, 0]
        return r[0, 0]

    def jac(self, x, *args):
        if self.x is None or not np.array_equal(self.x, x):
            self.fun(x)
        return self.J


def polish(problem: Problem, x0: np.ndarray):
    """:func:`scipy.optimize.least_squares` (trf, bounded) from ``x0``; returns (x, evaluations)."""
    c = _Cached(problem)
    if not np.all(np.isfinite(c.fun(x0))):
        return x0, c.calls
    lo, hi = problem.low, problem.high
    x0 = np.clip(x0, lo, hi)
    res = least_squares(c.fun, x0, jac=c.jac, bounds=(lo, hi), method="trf", x_scale=problem.scale,
                        xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=60)
    return res.x, c.calls


def root_1d(problem: Problem, lo: float, hi: float, grid: int = 801) -> float | None:
    """The root of a one-unknown, one-value problem nearest the start, in ``[lo, hi]`` (None: no root).

    Parameters
    ----------
    problem : Problem
        One unknown, one evidence row (its value is the target).
    lo, hi : float
        The range searched [unit of the unknown].
    grid : int
        Points of the scan [-].

    The range is scanned in one vectorized call of ``grid`` points; the sign
    changes of the residual bracket the roots and the bracket nearest the
    start is refined with :func:`scipy.optimize.brentq`. ``problem.scan``
    keeps the scan (points, values, validity) for a message.
    """
    start = problem.unknowns[0].start
    pts = np.linspace(lo, hi, grid)
    vals, ok, _ = problem.evaluate(pts[None, :, None])
    out, ok = vals[0, :, 0], ok[0]
    problem.scan = (pts, out, ok)
    resid = out - problem.obs[0]
    both = ok[:-1] & ok[1:]
    change = both & (np.sign(resid[:-1]) * np.sign(resid[1:]) <= 0)
    if not change.any():
        return None
    idx = np.flatnonzero(change)
    k = idx[np.argmin(np.abs(0.5 * (pts[idx] + pts[idx + 1]) - start))]
    a, b = pts[k], pts[k + 1]
    if resid[k] == 0:
        return float(a)
    if resid[k + 1] == 0:
        return float(b)

    def f(x):
        o, good, _ = problem.evaluate(np.array([[[x]]]))
        return float(o[0, 0, 0] - problem.obs[0]) if good[0, 0] else np.nan

    return float(brentq(f, a, b, xtol=1e-13, rtol=8.9e-16, maxiter=200))


def build(case: dict) -> tuple[dict, Case, Problem]:
    """Validate a raw case with a ``reconstruct`` block: ``(raw, typed case, problem)``."""
    raw = case
    typed = cs.prepare(case).case
    if typed.reconstruct is None:
        raise InputError("reconstruct", "missing; the case needs a reconstruct block with unknowns and evidence")
    return raw, typed, Problem(typed, block_unknowns(typed), evidence_rows(typed))


def solve_problem(problem: Problem, spread: int = DEFAULT_STARTS) -> tuple[np.ndarray, int, int]:
    """The least-squares solution of ``problem``: ``(x, starts, worksheet calls)``.

    One unknown and one value: the root nearest the start if there is one
    (:func:`root_1d`). Otherwise batched Levenberg-Marquardt from the start
    and the spread starts, then :func:`polish` from the best. ``InputError``
    when no start is a valid collision.
    """
    if problem.k == 1 and problem.m == 1:
        u = problem.unknowns[0]
        lo = u.low if math.isfinite(u.low) else u.spread[0]
        hi = u.high if math.isfinite(u.high) else u.spread[1]
        x = root_1d(problem, lo, hi) if lo < hi else None
        if x is not None:
            return np.array([x]), 1, 2
    starts = start_points(problem, spread)
    fit = levenberg_marquardt(problem, starts, xtol=1e-7, ftol=1e-10)     # the basins; the polish converges
    if not np.isfinite(fit.cost).any():
        raise InputError("reconstruct.unknowns", "no start gives a valid collision: the case's values and the spread "
                                                 "starts are all refused by the worksheet (not closing, say); give "
                                                 "the unknowns starting values that make a collision")
    best = int(np.argmin(fit.cost))
    x, calls = polish(problem, fit.x[best])
    return x, starts.shape[0], fit.iterations + 1 + calls


def reconstruct(case: dict, spread: int | None = None) -> Reconstruction:
    """Solve a case's ``reconstruct`` block by bounded weighted least squares.

    Parameters
    ----------
    case : dict
        A parsed case with a ``reconstruct`` block (see
        :mod:`crashcalc.case.blocks`): unknowns (case paths, optional bounds
        in the field's unit) and evidence (result paths or kinds with value
        and sd in the result's unit; travels to rest).
    spread : int, optional
        Spread starts besides the case's values, 0 to 32 [-]; default the
        block's ``starts`` (4).

    Returns
    -------
    Reconstruction

    Raises
    ------
    InputError
        (a ``ValueError``) naming the field: a bad case or block, no valid
        start, or evidence that does not fix the unknowns (fewer evidence
        values than unknowns, or a rank-deficient Jacobian), naming those
        unknowns; ``spread`` not a whole number from 0 to 32 (``source="starts"``).

    Examples
    --------
    Example 2 (Fig. 10) reconstructed: both pre-impact speeds, e and mu from the
    printed final velocities and yaw rates:

    >>> from crashcalc import case as cs
    >>> out = reconstruct(cs.load("examples/pim_example2_reconstruct.json"))
    >>> [round(u.value, 1) for u in out.unknowns[:2]], out.dof, out.determined.determined
    ([61.9, 73.1], 2, True)
    """
    if spread is not None:
        spread = whole("starts", spread, 0, MAX_STARTS, source="starts")
    raw, typed, problem = build(case)
    if problem.m < problem.k:
        r, J, valid, _ = problem.stencil(np.array([[[u.start for u in problem.unknowns]]]))
        det = determinedness(J[0, 0], [u.path for u in problem.unknowns]) if valid[0, 0] else \
            Determined(0, problem.k, math.inf, tuple(u.path for u in problem.unknowns))
        raise not_fixed_error(det, problem.m, problem.k)
    n_spread = (typed.reconstruct.starts if typed.reconstruct.starts is not None else DEFAULT_STARTS) \
        if spread is None else spread
    x, n_starts, calls = solve_problem(problem, n_spread)
    r, J, valid, vals = problem.stencil(x[None, None, :])
    if not valid[0, 0]:
        raise InputError("reconstruct.unknowns", "the solution is not a valid collision (refused by the worksheet)")
    r, J, vals = r[0, 0], J[0, 0], vals[0, 0]
    det = determinedness(J, [u.path for u in problem.unknowns])
    if not det.determined:
        raise not_fixed_error(det, problem.m, problem.k)
    cov = np.linalg.pinv(J.T @ J)
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))
    return _answer(raw, typed, problem, x, sd, r, vals, det, n_starts, calls + 1)


def _answer(raw, typed, problem, x, sd, r, vals, det, n_starts, calls) -> Reconstruction:
    solved = copy.deepcopy(raw)
    for u, v in zip(problem.unknowns, x):
        cs.set_path(solved, u.path, float(v))
    report = cs.solve(solved)
    tol = 1e-9
    unknowns = tuple(FittedUnknown(u.path, float(v), float(s), u.low, u.high,
                                   bool(v <= u.low + tol * u.scale or v >= u.high - tol * u.scale))
                     for u, v, s in zip(problem.unknowns, x, sd))
    evidence = tuple(FittedEvidence(row.label, row.source, row.value, row.sd, float(f), float(res))
                     for row, f, res in zip(problem.rows, vals, r))
    chi2 = float(np.sum(r * r))
    dof = problem.m - problem.k
    p = float(chi2_dist.sf(chi2, dof)) if dof > 0 else None
    return Reconstruction(unknowns, evidence, chi2, dof, p, det, solved, report, n_starts, calls)
