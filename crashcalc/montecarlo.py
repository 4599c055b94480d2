"""Monte Carlo uncertainty: distributions of results (forward cases) or of reconstructed unknowns.

A case's ``uncertainty`` block (:mod:`crashcalc.case.blocks`) gives numeric
inputs a distribution -- normal, uniform, triangular or truncated normal --
with a seed and a sample size N (at most 10^7). :func:`run` draws the samples
and evaluates them in chunks, so that the working memory does not grow with N:

* a **forward** case (no ``reconstruct`` block) runs its worksheet on every
  sample through :func:`crashcalc.batch.iter_chunks` (compare cases: both
  worksheets), keeping only the outputs asked for;
* a **reconstruction** case re-solves its unknowns for every sample, each
  sample's evidence values drawn from normals of their sds
  (``sample_evidence``, default true) and its uncertain inputs from their
  distributions: batched Levenberg-Marquardt
  (:func:`crashcalc.reconstruct.levenberg_marquardt`) across the samples of a
  chunk, from the nominal solution, one worksheet call per iteration for the
  whole chunk -- not a Python loop of ``least_squares`` calls.

Sampling
--------
Every sample is a row of uniforms u in (0, 1), one per input (then one per
evidence value), from :func:`numpy.random.default_rng` (``sampling:
"random"``) or scrambled Sobol' points (``"sobol"``, :class:`scipy.stats.qmc.Sobol`,
seeded), transformed by the inverse of each distribution's CDF: uniform and
triangular in closed form, normal ``mu + sd ndtri(u)``, truncated normal
``mu + sd ndtri(F(a) + u (F(b) - F(a)))`` (:func:`scipy.stats.truncnorm.ppf`
for an interval holding less than 0.1 % of the normal, deep in a tail). The same seed gives the same samples bit
for bit, whatever the chunk size (the generators fill their output
sequentially). Every sample is a valid value of its field: bounds are checked
when the block is read and a normal on a bounded field is truncated at its
bounds (allowed only where less than 1e-9 of it lies beyond them, so the
truncation changes nothing measurable). Sobol' points are sound here: every
input is an inverse-CDF transform of one coordinate; their balance is best for
N a power of two.

Statistics
----------
Per output, over the samples the worksheet accepted (``valid``) whose value
is finite: mean, sd (ddof = 1), the 2.5, 5, 50, 95 and 97.5 percentiles (the
"linear" definition: order statistics interpolated at (n - 1) q / 100),
minimum, maximum and a 40-bin histogram over [min, max]. The percentiles are
exact at every N: when the outputs of all samples fit in
:data:`MEMORY_BUDGET` they are kept and the order statistics selected; beyond
it (10^7 samples of many outputs) a second pass regenerates the same samples
and collects only the values in the histogram bins (2^16 of them, ranged on
the first chunk) that hold the wanted order statistics.

Non-physical samples: ``valid_share`` is the share of samples the worksheet
accepted as collisions (reconstructions: that also converged); ``checks``
gives, for every check that fired, the share of samples it flagged
(``refused``: not a collision; ``not_converged``), and ``nonphysical_share``
the share refused or flagged by a check that means the inputs are not
physical (:data:`NON_PHYSICAL`). Flagged samples stay in the statistics: a
COLM run of e over drag factors should show the negative e it produces.
A run in which no sample, or fewer than half (:data:`LOW_VALID_SHARE`), is
valid, or an output has no finite value, carries a :class:`RunWarning`
(``warnings``) with the share concerned and what removed most samples: a
hard rule of the worksheet, found by running the first
:data:`DIAGNOSED_SAMPLES` refused samples alone, or for a reconstruction
``not_converged`` (counted) -- so that null statistics are never silent.

Sensitivity
-----------
Spearman rank correlations between each sampled input and each output, over
the valid samples among the first :data:`SENSITIVITY_SAMPLES` (50,000: the
standard error of a coefficient is then about 0.005), ranked by magnitude.
Sobol' indices (SALib) were not chosen: they need their own sampling design
(Saltelli's N (2D + 2) runs), not the sample drawn from the case's
distributions, and their estimators are noisy at the sample sizes of a
reconstruction Monte Carlo (10^3 - 10^4). Rank correlations come from the
same samples at any N of a few dozen and more, measure monotone influence
whatever the units, and suit independent inputs; they miss effects that are
not monotone (an input that raises and then lowers an output), which the
sweeps (:mod:`crashcalc.sweep`) show.

Samples can be written as CSV or Parquet (``export``), chunk by chunk.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.special import ndtr, ndtri
from scipy.stats import qmc, truncnorm

from . import batch
from .batch import Cancelled
from . import case as cs
from .case.blocks import MAX_SAMPLES, distribution_params, input_field
from .case.model import Case, prepare_case
from .case.paths import result_field, result_getter, with_value
from .checks import CollisionError, warning_codes
from .planar import pim
from .pointmass import colm, impact
from .reconstruct import (LADDER, MC_FTOL, MC_XTOL, Problem, block_unknowns, evidence_rows, levenberg_marquardt,
                          reconstruct)
from .units import display_factor
from .validation import InputError, OutputError

PERCENTILES = (2.5, 5.0, 50.0, 95.0, 97.5)
PERCENTILE_KEYS = ("p2_5", "p5", "p50", "p95", "p97_5")
HIST_BINS = 40
FINE_BINS = 1 << 16
SENSITIVITY_SAMPLES = 50_000
#: Bytes of output values kept in memory for one-pass exact percentiles; beyond, two passes.
MEMORY_BUDGET = 256 * 2 ** 20
#: Checks whose warning means the sample is not physical (the others -- low closing speed,
#: significant rotation, implausible magnitude, ill-conditioning, undefined ratio -- are about the model).
NON_PHYSICAL = ("negative_restitution", "restitution_above_one", "impulse_ratio_beyond_critical",
                "impulse_ratio_opposite", "energy_gained", "tangential_energy_gain", "reversed_approach")
#: Outputs when none are asked for.
DEFAULT_OUTPUTS = {
    "pim": ("speed.0", "speed.1", "yaw_rate.0", "yaw_rate.1", "delta_v.0", "delta_v.1", "energy.loss"),
    "point_mass": ("speed.0", "speed.1", "delta_v.0", "delta_v.1", "energy.loss"),
    "colm": ("impact_speed.0", "impact_speed.1", "restitution", "impulse_ratio", "delta_v.0", "delta_v.1",
             "energy.loss_pct"),
    "compare": ("colm.impact_speed.0", "colm.impact_speed.1", "pim.delta_v.0", "pim.delta_v.1",
                "pim.yaw_rate.0", "pim.yaw_rate.1"),
}
#: A run whose share of valid samples is below this warns (``low_valid_share``): its statistics describe the
#: samples the worksheet accepted, fewer than half of those drawn -- a distribution conditional on the case
#: being a collision, not the distribution of the inputs' consequences.
LOW_VALID_SHARE = 0.5
#: Refused samples examined one by one, each alone, for the rule that refused it (the main reason of a
#: warning): the first refused ones of the run, a random subset of them.
DIAGNOSED_SAMPLES = 64
#: The warnings of a run (not of one sample: the checks of the worksheets are counted in ``checks``): code ->
#: title. ``no_valid_sample``: every sample refused, every statistic null; ``low_valid_share``: fewer than
#: :data:`LOW_VALID_SHARE` of the samples valid; ``no_value``: an output with no finite value in any valid
#: sample (its statistics null).
RUN_WARNINGS = {
    "no_valid_sample": "No valid sample",
    "low_valid_share": "Few valid samples",
    "no_value": "Output without a value",
}
#: What removes a sample besides a worksheet's hard rules (crashcalc.checks.CHECKS, kind "error"): code -> title.
REMOVALS = {"not_converged": "Reconstruction not converged",
            "refused": "Refused by the worksheet at the solved unknowns"}
_WORKSHEETS = {"pim": pim, "colm": colm, "point_mass": impact}
_TINY = 2.0 ** -54


# ---------------------------------------------------------------- sampling --

def sample(params: dict, u: np.ndarray) -> np.ndarray:
    """Values of one distribution at uniforms ``u`` in (0, 1) (inverse CDF), inside its bounds.

    Parameters
    ----------
    params : dict
        As :func:`crashcalc.case.blocks.distribution_params` gives them:
        ``kind`` (normal, uniform, triangular, truncated_normal), ``mean``,
        ``sd``, ``low``, ``high``, ``mode`` [field unit] and whether the
        bounds are open (``low_open``, ``high_open``).
    u : ndarray
        Uniforms in (0, 1) [-].

    Returns
    -------
    ndarray
        The samples, inside [low, high] (inside the open ends) [field unit].

    >>> p = dict(kind="triangular", low=0.0, high=1.0, mode=0.5, low_open=False, high_open=False)
    >>> [round(float(x), 3) for x in sample(p, np.array([0.125, 0.5, 0.875]))]
    [0.25, 0.5, 0.75]
    """
    kind, lo, hi = params["kind"], params["low"], params["high"]
    if kind == "uniform":
        x = lo + (hi - lo) * u
    elif kind == "triangular":
        c = params["mode"]
        split = (c - lo) / (hi - lo)
        with np.errstate(invalid="ignore"):
            x = np.where(u < split, lo + np.sqrt(u * (hi - lo) * (c - lo)),
                         hi - np.sqrt((1.0 - u) * (hi - lo) * (hi - c)))
    elif kind == "normal":                      # truncated at the field's bounds, where it has any
        mu, sd = params["mean"], params["sd"]
        fa, fb = ndtr((lo - mu) / sd), ndtr((hi - mu) / sd)
        x = mu + sd * ndtri(fa + u * (fb - fa)) if (fa, fb) != (0.0, 1.0) else mu + sd * ndtri(u)
    elif kind == "truncated_normal":
        mu, sd = params["mean"], params["sd"]
        a, b = (lo - mu) / sd, (hi - mu) / sd
        fa, fb = ndtr(a), ndtr(b)
        if fb - fa > 1e-3:                      # no cancellation: the direct inverse CDF
            x = mu + sd * ndtri(fa + u * (fb - fa))
        else:                                   # an interval deep in a tail: scipy's log-space inverse
            x = truncnorm.ppf(u, a, b, loc=mu, scale=sd)
    else:
        raise ValueError(f"distribution: must be one of normal, uniform, triangular, truncated_normal; got {kind!r}")
    low = np.nextafter(lo, np.inf) if params.get("low_open") else lo
    high = np.nextafter(hi, -np.inf) if params.get("high_open") else hi
    return np.clip(x, low, high)


class Uniforms:
    """Rows of uniforms in (0, 1), ``d`` per sample, drawn chunk after chunk from one seed.

    Consecutive calls continue one stream, so the samples do not depend on
    the chunk size.
    """

    def __init__(self, d: int, seed: int, sampling: str = "random"):
        self.d, self.seed, self.sampling = d, seed, sampling
        if sampling == "sobol":
            self.gen = qmc.Sobol(d=max(d, 1), scramble=True, seed=seed)
        else:
            self.gen = np.random.default_rng(seed)

    def next(self, count: int) -> np.ndarray:
        if self.sampling == "sobol":
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)      # balance warning for non-power-of-2 chunks
                u = self.gen.random(count)[:, :self.d]
            return np.clip(u, _TINY, 1.0 - _TINY)
        return self.gen.random((count, self.d)) + _TINY


@dataclass(frozen=True)
class Sampled:
    """The uncertain inputs of a case: their paths and checked distribution parameters."""

    paths: tuple[str, ...]
    params: tuple[dict, ...]

    @staticmethod
    def of(case: Case) -> "Sampled":
        block = case.uncertainty
        paths, params = [], []
        for k, d in enumerate(block.inputs or ()):
            where = f"uncertainty.inputs.{k}"
            f = input_field(case, d.path, f"{where}.path")
            params.append(distribution_params(case, f, d, where))
            paths.append(d.path)
        return Sampled(tuple(paths), tuple(params))

    def values(self, u: np.ndarray) -> dict[str, np.ndarray]:
        return {p: sample(q, u[:, j]) for j, (p, q) in enumerate(zip(self.paths, self.params))}


# ---------------------------------------------------------------- statistics --

def _order_stat_index(n: int) -> list[tuple[int, float]]:
    """(lower order statistic, fraction) of each percentile, the "linear" definition, for n values."""
    out = []
    for q in PERCENTILES:
        h = (n - 1) * q / 100.0
        lo = int(math.floor(h))
        out.append((lo, h - lo))
    return out


def _interpolate(order: dict[int, float], n: int) -> list[float]:
    vals = []
    for lo, frac in _order_stat_index(n):
        a = order[lo]
        b = order[min(lo + 1, n - 1)]
        vals.append(float(a + (b - a) * frac))
    return vals


class Stats:
    """Streaming statistics of one output: moments and extremes per chunk; exact percentiles at the end."""

    def __init__(self, total: int, keep: bool):
        self.count, self.mean, self.m2 = 0, 0.0, 0.0
        self.min, self.max = math.inf, -math.inf
        self.kept = np.empty(total) if keep else None
        self.fine_lo = self.fine_inv = None
        self.fine = np.zeros(FINE_BINS + 2, dtype=np.int64)
        self.wanted: dict[int, list] = {}
        self.hist = np.zeros(HIST_BINS, dtype=np.int64)

    def add(self, x: np.ndarray) -> None:
        """Values of one chunk (finite, of valid samples)."""
        nb = x.size
        if nb == 0:
            return
        mb = float(np.sum(x)) / nb
        d = x - mb
        m2b = float(np.sum(d * d))          # not d @ d: a BLAS call, slow under threads on a busy machine
        n = self.count + nb
        delta = mb - self.mean
        self.mean += delta * nb / n                                   # Chan et al.'s parallel update
        self.m2 += m2b + delta * delta * self.count * nb / n
        self.count = n
        self.min, self.max = min(self.min, float(x.min())), max(self.max, float(x.max()))
        if self.kept is not None:
            self.kept[n - nb:n] = x
        else:
            if self.fine_lo is None:
                lo, hi = float(x.min()), float(x.max())
                span = hi - lo if hi > lo else max(abs(lo), 1.0) * 1e-9
                self.fine_lo, self.fine_inv = lo, FINE_BINS / span
            self.fine += np.bincount(self._bin(x) + 1, minlength=FINE_BINS + 2)

    def _bin(self, x: np.ndarray) -> np.ndarray:
        idx = np.floor((x - self.fine_lo) * self.fine_inv)
        return np.clip(idx, -1, FINE_BINS).astype(np.int64)

    def plan_second_pass(self) -> None:
        """Which fine bins hold the wanted order statistics (two-pass mode)."""
        cum = np.cumsum(self.fine)
        self.wanted = {}
        for lo, _ in _order_stat_index(self.count):
            for k in (lo, min(lo + 1, self.count - 1)):
                b = int(np.searchsorted(cum, k, side="right"))
                self.wanted.setdefault(b - 1, [])               # bin index in _bin's numbering
        self._cum = cum

    def collect(self, x: np.ndarray) -> None:
        """Second pass: keep the values of the wanted bins, and fill the display histogram."""
        if x.size == 0:
            return
        b = self._bin(x)
        for t, parts in self.wanted.items():
            sel = x[b == t]
            if sel.size:
                parts.append(sel)
        self.hist += self._histogram(x)

    def _range(self) -> tuple[float, float]:
        lo, hi = self.min, self.max
        if not hi > lo:
            hi = lo + max(abs(lo), 1.0) * 1e-9
        return lo, hi

    def _edges(self) -> np.ndarray:
        return np.linspace(*self._range(), HIST_BINS + 1)

    def _histogram(self, x):
        return np.histogram(x, bins=self._edges())[0]

    def result(self) -> dict:
        n = self.count
        if n == 0:
            return {"n": 0, "mean": None, "sd": None, **{k: None for k in PERCENTILE_KEYS}, "min": None,
                    "max": None, "histogram": None}
        ks = sorted({k for lo, _ in _order_stat_index(n) for k in (lo, min(lo + 1, n - 1))})
        if self.kept is not None:
            data = self.kept[:n]
            part = np.partition(data, ks)
            order = {k: float(part[k]) for k in ks}
            hist = self._histogram(data)
        else:
            order = {}
            for k in ks:
                b = int(np.searchsorted(self._cum, k, side="right"))
                before = int(self._cum[b - 1]) if b > 0 else 0
                vals = np.sort(np.concatenate(self.wanted[b - 1]))
                order[k] = float(vals[k - before])
            hist = self.hist
        pct = _interpolate(order, n)
        sd = math.sqrt(self.m2 / (n - 1)) if n > 1 else 0.0
        return {"n": n, "mean": self.mean, "sd": sd, **dict(zip(PERCENTILE_KEYS, pct)), "min": self.min,
                "max": self.max, "histogram": {"edges": self._edges().tolist(), "counts": hist.tolist()}}


def ranks(x: np.ndarray) -> np.ndarray:
    """Ranks 1..n of the values of ``x`` (1-D), ties given their average rank (as scipy's rankdata).

    >>> ranks(np.array([3.0, 1.0, 3.0, 2.0])).tolist()
    [3.5, 1.0, 3.5, 2.0]
    """
    order = np.argsort(x)                                        # ties: any order, same average
    xs = x[order]
    start = np.concatenate(([True], xs[1:] != xs[:-1]))          # first of each group of equal values
    first = np.flatnonzero(start)
    counts = np.diff(np.append(first, x.size))
    avg = first + 0.5 * (counts - 1) + 1.0                        # average rank of each group
    out = np.empty(x.size)
    out[order] = np.repeat(avg, counts)
    return out


def spearman(inputs: np.ndarray, outputs: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """Spearman rank correlations of every input with every output.

    Parameters
    ----------
    inputs : ndarray, shape (n, n_in)
        Sampled inputs [their units].
    outputs : ndarray, shape (n, n_out)
        Outputs [their units]; NaN where a sample has none.
    valid : ndarray of bool, shape (n,)
        The samples to use (with a finite output).

    Returns
    -------
    ndarray, shape (n_in, n_out)
        Coefficients in [-1, 1] [-]; NaN where an output has fewer than 3
        values or is constant.

    >>> x = np.arange(10.0)[:, None]
    >>> spearman(x, np.column_stack([x[:, 0] ** 3, -x[:, 0]]), np.ones(10, bool)).round(6).tolist()
    [[1.0, -1.0]]
    """
    n_in, n_out = inputs.shape[1], outputs.shape[1]
    rho = np.full((n_in, n_out), np.nan)
    ranked: dict[bytes, np.ndarray] = {}          # input ranks, once per set of rows used
    for j in range(n_out):
        use = valid & np.isfinite(outputs[:, j])
        if use.sum() < 3:
            continue
        key = np.packbits(use).tobytes()
        if key not in ranked:
            rx = np.column_stack([ranks(col) for col in inputs[use].T]) if n_in else np.zeros((int(use.sum()), 0))
            ranked[key] = rx - rx.mean(axis=0)
        rx = ranked[key]
        ry = ranks(outputs[use, j])
        ry = ry - ry.mean()
        den = np.sqrt(np.sum(rx * rx, axis=0) * np.sum(ry * ry))
        with np.errstate(invalid="ignore", divide="ignore"):
            rho[:, j] = np.where(den > 0, np.sum(rx * ry[:, None], axis=0) / den, np.nan)
    return rho


# ---------------------------------------------------------------- export --

class _Writer:
    """Samples written chunk by chunk: CSV (header once, full precision) or Parquet (one row group each).

    A name that does not end in .csv or .parquet is an :class:`InputError` (a bad option); a file that
    cannot be written (a directory, no permission, a full disk) is an :class:`OutputError`: the samples
    written until then stay in the file, which is then incomplete."""

    def __init__(self, path, columns: list[str]):
        self.path = Path(path)
        suffix = self.path.suffix.lower()
        if suffix not in (".csv", ".parquet"):
            raise InputError(str(path), "must be a file name ending in .csv or .parquet", source="samples")
        self.format, self.columns, self.writer, self.first = suffix[1:], columns, None, True
        with self._writing():
            self.path.open("w").close()

    def _writing(self):
        return _OutputGuard(self.path)

    def write(self, table: dict[str, np.ndarray]) -> None:
        with self._writing():
            if self.format == "csv":
                import pandas as pd
                pd.DataFrame(table, columns=self.columns).to_csv(self.path, mode="a", header=self.first,
                                                                 index=False, float_format="%.17g")
            else:
                import pyarrow as pa
                import pyarrow.parquet as pq
                tab = pa.table({c: table[c] for c in self.columns})
                if self.writer is None:
                    self.writer = pq.ParquetWriter(self.path, tab.schema)
                self.writer.write_table(tab)
        self.first = False

    def close(self) -> None:
        if self.writer is not None:
            with self._writing():
                self.writer.close()


class _OutputGuard:
    """Turns an OSError while the samples file is written into an :class:`OutputError` naming the file."""

    def __init__(self, path: Path):
        self.path = path

    def __enter__(self):
        return self

    def __exit__(self, kind, exc, tb):
        if exc is not None and isinstance(exc, OSError) and not isinstance(exc, OutputError):
            raise OutputError(f"samples file {self.path}: cannot be written: {exc.strerror or exc}") from None
        return False


# ---------------------------------------------------------------- evaluation --

@dataclass
class Chunk:
    """One chunk of samples: inputs, outputs (c, n_out), validity and flags."""

    start: int
    inputs: dict[str, np.ndarray]
    outputs: np.ndarray
    valid: np.ndarray
    flags: dict[str, np.ndarray]


def _result_flags(res, shape) -> dict[str, np.ndarray]:
    if isinstance(res, dict):
        out = {}
        for sheet in ("colm", "pim"):
            out.update({f"{sheet}.{k}": np.broadcast_to(v, shape) for k, v in res[sheet].flags.items()})
        return out
    return {k: np.broadcast_to(v, shape) for k, v in res.flags.items()}


class Forward:
    """Samples of a case without a reconstruction: the worksheet run on each, outputs kept."""

    def __init__(self, case: Case, sampled: Sampled, outputs: list[str]):
        self.case, self.sampled, self.outputs = case, sampled, outputs
        self.method = case.method
        self.dims = len(sampled.paths)
        self.input_names = list(sampled.paths)
        if self.method in _WORKSHEETS:
            self.fields = [result_field(self.method, p, source="output") for p in outputs]
        else:
            self.getters = [result_getter(self.method, p, source="output") for p in outputs]

    def chunks(self, n: int, uniforms: Uniforms, chunk: int):
        if self.method in _WORKSHEETS:
            yield from self._batch_chunks(n, uniforms, chunk)
            return
        for start in range(0, n, chunk):
            c = min(chunk, n - start)
            inputs = self.sampled.values(uniforms.next(c))
            trial = self.case
            for p, v in inputs.items():
                trial = with_value(trial, p, v)
            with np.errstate(all="ignore"):
                res = cs.run(prepare_case(trial), invalid="mask")
                out = np.stack([np.broadcast_to(np.asarray(g(res), float), (c,)) for g in self.getters], axis=1)
            valid = np.broadcast_to(res["colm"].valid & res["pim"].valid, (c,))
            yield Chunk(start, inputs, out, valid, _result_flags(res, (c,)))

    def _batch_chunks(self, n, uniforms, chunk):
        worksheet = _WORKSHEETS[self.method]
        names = sorted({f[0] for f in self.fields})
        codes = warning_codes(self.method)
        last: dict = {}

        def make(start, stop):
            inputs = self.sampled.values(uniforms.next(stop - start))
            trial = self.case
            for p, v in inputs.items():
                trial = with_value(trial, p, v)
            last["inputs"] = inputs
            return prepare_case(trial).kwargs

        wanted = names + ["valid"] + [f"flags.{c}" for c in codes]
        scale = display_factor(self.case.system)
        for cases, out in batch.iter_chunks(worksheet, make, n, wanted, chunk=chunk):
            cols = []
            for name, index, display, _ in self.fields:
                v = out[name][index] if index else out[name]
                cols.append(v * scale if display else v)
            flags = {c: out[f"flags.{c}"] for c in codes}
            yield Chunk(cases.start, last["inputs"], np.stack(cols, axis=1), out["valid"], flags)


    def diagnose(self, inputs: dict[str, float]) -> tuple[str, str] | None:
        """Why the worksheet refuses one sample (its inputs by path): the hard rule's code and message, the
        sample run alone with ``invalid="raise"``; None if it is not refused alone."""
        trial = self.case
        for p, v in inputs.items():
            trial = with_value(trial, p, v)
        try:
            with np.errstate(all="ignore"):
                cs.run(prepare_case(trial))
        except CollisionError as exc:
            return exc.code, exc.reason
        except InputError as exc:               # a rule of the case its sampled values break
            return "invalid_input", str(exc)
        return None


class Reconstructing:
    """Samples of a reconstruction case: each re-solved by batched Levenberg-Marquardt."""

    def __init__(self, case: Case, raw: dict, sampled: Sampled, outputs: list[str], sample_evidence: bool):
        self.case, self.sampled = case, sampled
        self.unknowns = block_unknowns(case)
        self.rows = evidence_rows(case)
        nominal = reconstruct(raw)
        self.x_hat = np.array([u.value for u in nominal.unknowns])
        self.nominal = nominal
        self.sample_evidence = sample_evidence
        paths = [u.path for u in self.unknowns]
        self.outputs = outputs
        self.slots = [paths.index(p) if p in paths else None for p in outputs]
        self.getters = [None if s is not None else result_getter(case.method, p, source="output")
                        for p, s in zip(outputs, self.slots)]
        self.dims = len(sampled.paths) + (len(self.rows) if sample_evidence else 0)
        self.input_names = list(sampled.paths) + ([f"evidence:{r.label}" for r in self.rows]
                                                   if sample_evidence else [])

    def chunks(self, n: int, uniforms: Uniforms, chunk: int):
        per = max(1, chunk // (len(LADDER) * (2 * len(self.unknowns) + 1)))
        obs0 = np.array([r.value for r in self.rows])
        sd = np.array([r.sd for r in self.rows])
        m_in = len(self.sampled.paths)
        for start in range(0, n, per):
            c = min(per, n - start)
            u = uniforms.next(c)
            inputs = self.sampled.values(u[:, :m_in])
            obs = obs0 + sd * ndtri(u[:, m_in:]) if self.sample_evidence else np.broadcast_to(obs0, (c, obs0.size))
            problem = Problem(self.case, self.unknowns, self.rows, sampled=inputs)
            fit = levenberg_marquardt(problem, np.tile(self.x_hat, (c, 1)), obs, xtol=MC_XTOL, ftol=MC_FTOL)
            getters = [g for g in self.getters if g is not None]
            vals, ok, res = problem.evaluate(fit.x[:, None, :], getters=getters)
            cols, it = [], iter(range(len(getters)))
            for s in self.slots:
                cols.append(fit.x[:, s] if s is not None else vals[:, 0, next(it)])
            valid = ok[:, 0] & fit.converged & np.isfinite(fit.cost)
            flags = {k: v[:, 0] for k, v in _result_flags(res, (c, 1)).items()}
            flags["not_converged"] = ~fit.converged
            table = dict(inputs)
            if self.sample_evidence:
                table.update({f"evidence:{r.label}": obs[:, j] for j, r in enumerate(self.rows)})
            yield Chunk(start, table, np.stack(cols, axis=1), valid, flags)

    def diagnose(self, inputs: dict[str, float]) -> None:
        """A reconstruction's refused samples are not re-solved one by one: their reason is the count of
        ``not_converged`` against ``refused``."""
        return None


# ---------------------------------------------------------------- result --

@dataclass(frozen=True)
class RunWarning:
    """A warning about a whole run (:data:`RUN_WARNINGS`): its statistics are null or rest on few samples.

    Attributes
    ----------
    code : str
        ``no_valid_sample``, ``low_valid_share`` or ``no_value``.
    message : str
        One line for a person: what happened, how many samples, the main reason.
    share : float
        Share of the samples it concerns: refused ones (``no_valid_sample``, ``low_valid_share``), or the
        valid ones without a finite value of ``output`` (``no_value``) [-].
    reason : str or None
        What removed most of those samples: a hard rule of the worksheet (a code of
        :data:`crashcalc.checks.CHECKS` of kind "error", such as ``not_closing``), ``not_converged`` or
        ``refused`` (:data:`REMOVALS`), ``invalid_input``; None for ``no_value``.
    reason_share : float or None
        Share of the removed samples that reason removed [-]: counted for ``not_converged`` and
        ``refused``, estimated from the first :data:`DIAGNOSED_SAMPLES` refused samples for a hard rule.
    examined : int
        Refused samples examined one by one for their reason (0 when counted).
    output : str or None
        The output of a ``no_value`` warning.
    """

    code: str
    message: str
    share: float
    reason: str | None = None
    reason_share: float | None = None
    examined: int = 0
    output: str | None = None

    def to_dict(self) -> dict:
        out = {"code": self.code, "message": self.message, "share": self.share, "reason": self.reason,
               "reason_share": self.reason_share, "examined": self.examined}
        if self.output is not None:
            out["output"] = self.output
        return out


@dataclass(frozen=True)
class MonteCarlo:
    """Outcome of :func:`run`.

    ``outputs`` maps each output path to its statistics (``n``, ``mean``,
    ``sd``, ``p2_5`` ... ``p97_5``, ``min``, ``max``, ``histogram`` with
    ``edges`` and ``counts``), ``sensitivity`` each output to its inputs
    ranked by the magnitude of their Spearman rank correlation.
    ``warnings`` (:class:`RunWarning`) say when the statistics are null or
    rest on few samples: every sample refused, fewer than half valid, an
    output without a finite value.
    """

    n: int
    seed: int
    sampling: str
    kind: str
    inputs: tuple[str, ...]
    valid_share: float
    nonphysical_share: float
    checks: dict[str, float]
    outputs: dict[str, dict]
    sensitivity: dict[str, list[dict]]
    sensitivity_samples: int
    passes: int
    samples: str | None = None
    nominal: dict | None = field(default=None, repr=False)
    warnings: tuple[RunWarning, ...] = ()

    def to_dict(self) -> dict:
        out = {"n": self.n, "seed": self.seed, "sampling": self.sampling, "kind": self.kind,
               "inputs": list(self.inputs), "valid_share": self.valid_share,
               "nonphysical_share": self.nonphysical_share, "checks": self.checks,
               "warnings": [w.to_dict() for w in self.warnings], "outputs": self.outputs,
               "sensitivity": self.sensitivity, "sensitivity_method": "spearman",
               "sensitivity_samples": self.sensitivity_samples, "passes": self.passes}
        if self.samples is not None:
            out["samples"] = self.samples
        if self.nominal is not None:
            out["nominal"] = self.nominal
        return out


def _size(block, n, seed):
    from .case.blocks import DEFAULT_SAMPLES, MAX_SEED, whole
    n = block.n if n is None else n
    seed = block.seed if seed is None else seed
    n = DEFAULT_SAMPLES if n is None else n
    seed = 0 if seed is None else seed
    return (whole("n", n, 1, MAX_SAMPLES, source="n"),
            whole("seed", seed, 0, MAX_SEED, "2^63 - 1", source="seed"))


def plan(case: dict, outputs=None):
    """Validate a case with an ``uncertainty`` block: ``(typed case, sampler, evaluator)``."""
    typed = cs.prepare(case).case
    if typed.uncertainty is None:
        raise InputError("uncertainty", "missing; the case needs an uncertainty block with input distributions")
    sampled = Sampled.of(typed)
    wanted = list(dict.fromkeys(outputs)) if outputs else None
    if typed.reconstruct is not None:
        paths = [u.path for u in typed.reconstruct.unknowns]
        outs = wanted or paths
        evaluator = Reconstructing(typed, case, sampled, outs, typed.uncertainty.sample_evidence is not False)
    else:
        outs = wanted or list(DEFAULT_OUTPUTS[typed.method])
        evaluator = Forward(typed, sampled, outs)
    return typed, sampled, evaluator


def run(case: dict, outputs=None, *, n: int | None = None, seed: int | None = None, samples=None,
        chunk: int = batch.DEFAULT_CHUNK, progress: Callable[[int, int], None] | None = None,
        cancel: Callable[[], bool] | None = None, memory_budget: int = MEMORY_BUDGET) -> MonteCarlo:
    """Monte Carlo of a case's ``uncertainty`` block.

    Parameters
    ----------
    case : dict
        A parsed case with an ``uncertainty`` block (and, for a
        reconstruction, a ``reconstruct`` block).
    outputs : list of str, optional
        Result paths (as ``seek --target``) to report; a reconstruction also
        takes its unknowns' paths. Default: :data:`DEFAULT_OUTPUTS` of the
        method, or the reconstruction's unknowns.
    n, seed : int, optional
        Sample size, 1 to 10^7 [-], and seed [-], instead of the block's.
    samples : str or path, optional
        File to write every sample to (``.csv`` or ``.parquet``): the sampled
        inputs, the outputs, ``valid`` and the flags of every check.
    chunk : int
        Worksheet cases per call [-].
    progress : callable ``(done, total)``, optional
        Called after each chunk (samples done over both passes).
    cancel : callable ``() -> bool``, optional
        Polled after each chunk; True stops the run with :class:`Cancelled`.
    memory_budget : int
        Bytes of outputs kept for one-pass percentiles [B]; beyond it, two passes.

    Returns
    -------
    MonteCarlo

    Raises
    ------
    InputError
        Naming the field: a bad case or block, ``n`` (``source="n"``), ``seed``,
        an output (``source="output"``) or the samples file's name (not .csv
        or .parquet).
    OutputError
        The samples file cannot be written (a directory, no permission, a full
        disk); what was written until then stays in it.

    Examples
    --------
    Example 1 continued with both drag factors uniform in [0.5, 0.8]:

    >>> from crashcalc import case as cs
    >>> mc = run(cs.load("examples/colm_example1_continued_montecarlo.json"), ["restitution"], n=2000)
    >>> stats = mc.outputs["restitution"]
    >>> stats["p2_5"] < 0 < stats["p97_5"], mc.checks["negative_restitution"] > 0.1
    (True, True)
    """
    typed, sampled, evaluator = plan(case, outputs)
    block = typed.uncertainty
    n, seed = _size(block, n, seed)
    chunk = batch._check_chunk(chunk)
    sampling = block.sampling or "random"
    outs = evaluator.outputs
    keep = n * len(outs) * 8 <= memory_budget
    stats = [Stats(n, keep) for _ in outs]
    s_cap = min(n, SENSITIVITY_SAMPLES)
    sens_in = np.empty((s_cap, evaluator.dims))
    sens_out = np.empty((s_cap, len(outs)))
    sens_ok = np.zeros(s_cap, dtype=bool)
    counts: dict[str, int] = {}
    n_valid = n_nonphys = 0
    refused_first: list[tuple[int, dict[str, float]]] = []     # (sample, inputs) of the first refused ones
    writer = None
    passes = 1 if keep else 2
    total = n * passes

    def tick(done):
        if progress is not None:
            progress(done, total)
        if cancel is not None and cancel():
            raise Cancelled("Monte Carlo run cancelled")

    try:
        for ch in evaluator.chunks(n, Uniforms(evaluator.dims, seed, sampling), chunk):
            c = ch.valid.shape[0]
            valid = np.asarray(ch.valid, dtype=bool)
            refused = ~valid
            bad = refused.copy()
            for code, mask in ch.flags.items():
                mask = np.asarray(mask, dtype=bool)
                hits = int(np.count_nonzero(mask))
                if hits:
                    counts[code] = counts.get(code, 0) + hits
                if code.split(".")[-1] in NON_PHYSICAL:
                    bad |= mask
            counts["refused"] = counts.get("refused", 0) + int(np.count_nonzero(refused & ~ch.flags.get(
                "not_converged", np.zeros(c, bool))))
            n_valid += int(np.count_nonzero(valid))
            n_nonphys += int(np.count_nonzero(bad))
            if len(refused_first) < DIAGNOSED_SAMPLES and refused.any():
                for j in np.flatnonzero(refused)[:DIAGNOSED_SAMPLES - len(refused_first)]:
                    refused_first.append((ch.start + int(j), {p: float(np.broadcast_to(ch.inputs[p], (c,))[j])
                                                             for p in evaluator.sampled.paths}))
            for j, st in enumerate(stats):
                col = ch.outputs[:, j]
                st.add(col[valid & np.isfinite(col)])
            if ch.start < s_cap:
                take = min(c, s_cap - ch.start)
                sl = slice(ch.start, ch.start + take)
                sens_in[sl] = np.column_stack([ch.inputs[p] for p in evaluator.input_names])[:take]
                sens_out[sl] = ch.outputs[:take]
                sens_ok[sl] = valid[:take]
            if samples is not None:
                if writer is None:
                    flag_cols = [f"flag:{k}" for k in ch.flags]
                    writer = _Writer(samples, ["sample", *evaluator.input_names, *outs, "valid", *flag_cols])
                table = {"sample": np.arange(ch.start, ch.start + c), **{p: ch.inputs[p] for p in evaluator.input_names},
                         **{o: ch.outputs[:, j] for j, o in enumerate(outs)}, "valid": valid,
                         **{f"flag:{k}": np.asarray(v, bool) for k, v in ch.flags.items()}}
                writer.write(table)
            tick(ch.start + c)
        if not keep:
            for st in stats:
                st.plan_second_pass()
            for ch in evaluator.chunks(n, Uniforms(evaluator.dims, seed, sampling), chunk):
                valid = np.asarray(ch.valid, dtype=bool)
                for j, st in enumerate(stats):
                    col = ch.outputs[:, j]
                    st.collect(col[valid & np.isfinite(col)])
                tick(n + ch.start + ch.valid.shape[0])
    finally:
        if writer is not None:
            writer.close()
    rho = spearman(sens_in, sens_out, sens_ok)
    sensitivity = {}
    for j, o in enumerate(outs):
        ranked = sorted(((name, rho[i, j]) for i, name in enumerate(evaluator.input_names)),
                        key=lambda t: -abs(t[1]) if np.isfinite(t[1]) else 1.0)
        sensitivity[o] = [{"input": name, "rho": float(r) if np.isfinite(r) else None} for name, r in ranked]
    checks = {k: v / n for k, v in sorted(counts.items()) if v}
    nominal = evaluator.nominal.to_dict() if isinstance(evaluator, Reconstructing) else None
    if nominal is not None:
        nominal.pop("case", None)
        nominal.pop("result", None)
    results = {o: st.result() for o, st in zip(outs, stats)}
    few = n_valid / n < LOW_VALID_SHARE                  # the first refused samples are examined only to warn
    found = run_warnings(n, n_valid, counts, results,
                         [(k, evaluator.diagnose(x)) for k, x in refused_first] if few else [])
    return MonteCarlo(n, seed, sampling, "reconstruction" if isinstance(evaluator, Reconstructing) else "forward",
                      tuple(evaluator.input_names), n_valid / n, n_nonphys / n, checks, results, sensitivity,
                      int(np.count_nonzero(sens_ok)), passes, None if samples is None else str(samples), nominal,
                      found)


def run_warnings(n: int, n_valid: int, counts: dict[str, int], outputs: dict[str, dict],
                 diagnosed: list[tuple[int, tuple[str, str] | None]]) -> tuple[RunWarning, ...]:
    """The warnings of a run of ``n`` samples, ``n_valid`` of them valid (:class:`RunWarning`).

    ``counts`` are the run's counts by code (``refused``, ``not_converged``, the checks), ``outputs`` the
    statistics of each output, ``diagnosed`` the first refused samples with the reason each was refused
    alone (:meth:`Forward.diagnose`; None where not examined).
    """
    out = []
    removed = n - n_valid
    if removed and n_valid / n < LOW_VALID_SHARE:
        reason, reason_share, examined, hits, example = _main_reason(removed, counts, diagnosed)
        if reason is None:
            why = "reason unknown"
        elif examined:
            why = f"main reason: {_title(reason)} ({reason}), in {hits:,} of the first {examined:,} refused samples"
        else:
            why = f"main reason: {_title(reason)} ({reason}), {_pct(reason_share)} of them"
        if example:
            why += f"; sample {example[0]:,}: {example[1].rstrip('.')}"
        if n_valid == 0:
            message = (f"No valid sample: all {n:,} samples were refused, so every statistic is null; {why}. "
                       "Check the distributions against the case: the sampled inputs must give a collision.")
            out.append(RunWarning("no_valid_sample", message, 1.0, reason, reason_share, examined))
        else:
            message = (f"Only {_pct(n_valid / n)} of the {n:,} samples are valid collisions ({removed:,} refused; "
                       f"{why}): the statistics describe the valid samples only, a distribution conditional on "
                       "the case being a collision.")
            out.append(RunWarning("low_valid_share", message, removed / n, reason, reason_share, examined))
    if n_valid:
        for path, st in outputs.items():
            if st["n"] == 0:
                out.append(RunWarning(
                    "no_value", f"{path} has no finite value in any of the {n_valid:,} valid samples (a ratio "
                                "that is 0/0 for them, say): its statistics are null.", 1.0, output=path))
    return tuple(out)


def _main_reason(removed: int, counts: dict[str, int], diagnosed):
    """What removed most samples: not converging (counted), or the hard rule most of the examined refused
    samples broke: (code, its share of the removed samples, samples examined, how many of them it refused,
    (sample, message) of the first it refused)."""
    not_converged = counts.get("not_converged", 0)
    refused = counts.get("refused", 0)
    found = [(k, why) for k, why in diagnosed if why is not None]
    tally: dict[str, int] = {}
    for _, (code, _) in found:
        tally[code] = tally.get(code, 0) + 1
    shares = {"not_converged": not_converged / removed} if not_converged else {}
    if found:
        shares.update({code: refused / removed * k / len(found) for code, k in tally.items()})
    elif refused:
        shares["refused"] = refused / removed
    if not shares:
        return None, None, 0, 0, None
    reason = max(shares, key=lambda c: (shares[c], c == "not_converged"))
    example = next(((k, why[1]) for k, why in found if why[0] == reason), None)
    examined = len(found) if reason in tally else 0
    return reason, shares[reason], examined, tally.get(reason, 0), example


def _title(code: str) -> str:
    from .checks import CHECKS
    if code in CHECKS:
        return CHECKS[code].title
    return REMOVALS.get(code, "Inputs that break a rule of the case" if code == "invalid_input" else code)


def _pct(share: float) -> str:
    """A share as a message gives it: "100 %", "37.5 %", "0.02 %"."""
    pct = 100.0 * share
    return f"{pct:.0f} %" if pct == round(pct) else f"{pct:.3g} %"
