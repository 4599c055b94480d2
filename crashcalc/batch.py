"""Evaluate a worksheet over very many variants in chunks, with flat working memory.

A worksheet (:func:`crashcalc.pointmass.colm`, :func:`crashcalc.planar.pim`,
:func:`crashcalc.pointmass.impact`) already broadcasts over numpy arrays, but a
single call on 10^6 cases allocates every intermediate quantity at full size
(about 1.2 GB for PIM) and is slower per case than the same work done in
pieces of some 10^4 cases. This module calls the worksheet on slices of the cases
(numpy vectorized inside each slice; the only Python loop is over chunks) and
keeps just the result fields asked for.

* :func:`evaluate` -- inputs held in memory, outputs written into preallocated
  arrays of the inputs' broadcast shape;
* :func:`iter_chunks` -- streaming: a function makes the inputs of each chunk,
  so neither the inputs nor the outputs of all cases are ever held;
* :func:`output_names` -- the field names a worksheet's result offers.

Output names are dotted paths into the result record
(:mod:`crashcalc.results`): ``"restitution"``, ``"yaw_rate"``,
``"energy.loss"``, ``"impulse.magnitude"``, ``"lever_arms.a"``, ``"valid"``,
``"flags.low_closing_speed"``. A field keeps its per-vehicle and vector axes in
front of the case axes, as in the result: ``"yaw_rate"`` of ``N`` cases has
shape ``(2, N)``, ``"velocity"`` ``(2, 2, N)``. Warnings are not aggregated:
ask for ``"flags.<code>"`` and count it (``flags`` are False where a case is
invalid, like the warnings themselves).

Units are those of the worksheet's inputs (``system``); see the worksheet's
docstring for each argument.
"""

from __future__ import annotations

import difflib
import inspect
from collections.abc import Callable, Iterable, Iterator, Mapping
from math import prod

import numpy as np

from . import kernels, results
from .checks import CollisionError, warning_codes
from .planar import pim
from .pointmass import colm, impact
from .results import COLMResult, PIMResult, PointMassImpactResult
from .validation import InputError, pair, quote

class Cancelled(Exception):
    """Raised by a chunked run (:func:`crashcalc.montecarlo.run`, :func:`crashcalc.sweep.sweep`) when its
    ``cancel`` callback, polled after each chunk, returns True (a page's Cancel button, a job's time budget)."""


#: Default number of cases per worksheet call. Measured on the project machine
#: (benchmarks/README.md): 8192 to 16384 are fastest for both worksheets, with a
#: working memory of about 10-20 MB; from 65536 up, the temporaries of one call
#: are handed back to the operating system after every call (glibc's trim and
#: mmap thresholds) and page-faulted back in on the next, a third of the time
#: in the kernel; below 4096 the fixed cost of a worksheet call shows.
DEFAULT_CHUNK = 16384

# Structure of each keyword argument: 0 = one value per case, 1 = per-vehicle
# pair (v1, v2), 2 = pair of per-vehicle vectors ((x1, y1), (x2, y2)),
# "tree" = nested tuples, lists and mappings (travel segments, crush records)
# whose numbers are the leaves, None = passed through unchanged (a string such
# as ``system``, a flag). Inside a pair or a tree, None stays None (a vehicle
# that does not give that input).
_VEHICLE = 1
_VECTOR = 2
_TREE = "tree"
_ARGUMENTS: dict[Callable, dict[str, int | None]] = {
    colm: {
        "drag_factor": _VEHICLE, "approach_angle": _VEHICLE, "mass": _VEHICLE, "weight": _VEHICLE,
        "rest": _VECTOR, "rest_distance": _VEHICLE, "departure_angle_deg": _VEHICLE,
        "separation_speed": _VEHICLE, "travel": _TREE, "impact_speed": _VEHICLE, "restitution": 0,
        "fixed2": None, "crush": _TREE,
        "heading": _VEHICLE, "rotation": _VEHICLE, "crush_angle": 0, "g": 0, "system": None,
    },
    pim: {
        "heading": _VEHICLE, "impact_distance": _VEHICLE, "impact_angle": _VEHICLE, "velocity": _VECTOR,
        "restitution": 0, "mass": _VEHICLE, "weight": _VEHICLE, "yaw_inertia": _VEHICLE,
        "radius_of_gyration": _VEHICLE, "yaw_rate": _VEHICLE, "impulse_ratio": 0,
        "impulse_ratio_pct": 0, "available_friction": 0, "fixed2": None, "length": _VEHICLE, "width": _VEHICLE,
        "crush": _TREE, "crush_angle": 0, "g": 0, "system": None,
    },
    impact: {
        "velocity": _VECTOR, "restitution": 0, "mass": _VEHICLE, "weight": _VEHICLE, "impulse_ratio": 0,
        "impulse_ratio_pct": 0, "heading": _VEHICLE, "crush_angle": 0, "g": 0, "system": None,
    },
}

#: The result record and check methods of each worksheet: the declared schema
#: (:func:`crashcalc.results.schema`) and the check registry (:data:`crashcalc.checks.CHECKS`)
#: give every output's leading shape and dtype without running the worksheet.
_RESULTS: dict[Callable, tuple[type, str]] = {
    colm: (COLMResult, "colm"), pim: (PIMResult, "pim"), impact: (PointMassImpactResult, "point_mass"),
}
_LAYOUTS: dict[Callable, dict[str, tuple[tuple[int, ...], np.dtype]]] = {}


# ---------------------------------------------------------------- public API --

def output_names(worksheet, optional: bool = False) -> tuple[str, ...]:
    """Every output name ``worksheet``'s result offers to :func:`evaluate` and :func:`iter_chunks`.

    Parameters
    ----------
    worksheet : callable
        :func:`crashcalc.pointmass.colm`, :func:`crashcalc.planar.pim` or
        :func:`crashcalc.pointmass.impact`.
    optional : bool
        Also list the outputs that only some inputs give (``crush_energy`` and
        ``energy_equivalent_speed`` with ``crush``; ``available_friction`` and
        ``sliding`` with ``available_friction``).

    Returns
    -------
    tuple of str
        Dotted names, e.g. ``"energy.loss"``, in the order of the result record.

    Examples
    --------
    >>> from crashcalc.planar import pim
    >>> names = output_names(pim)
    >>> "yaw_rate" in names, "energy.loss" in names, "flags.low_closing_speed" in names
    (True, True, True)
    >>> "crush_energy" in names, "crush_energy" in output_names(pim, optional=True)
    (False, True)
    """
    names = tuple(_layout(_check_worksheet(worksheet)))
    if optional:
        return names
    skip = _OPTIONAL.get(_RESULTS[worksheet][0], ())
    return tuple(n for n in names if n not in skip)


def evaluate(worksheet, kwargs: Mapping, outputs, *, chunk: int = DEFAULT_CHUNK,
             invalid: str = "mask") -> dict[str, np.ndarray]:
    """Evaluate ``worksheet`` on every case of broadcast array inputs, ``chunk`` cases per call.

    Parameters
    ----------
    worksheet : callable
        :func:`crashcalc.pointmass.colm`, :func:`crashcalc.planar.pim` or
        :func:`crashcalc.pointmass.impact`.
    kwargs : mapping
        The worksheet's keyword arguments, in its units (e.g. ``mass`` [mass],
        ``velocity`` [speed], angles [deg], ``yaw_rate`` [deg/s]). Any number
        may be an array; all arrays broadcast to one shape of cases.
        Per-vehicle arguments are pairs ``mass=(m1, m2)`` (or an array whose
        first axis has length 2), vectors are pairs of pairs
        ``velocity=((v1x, v1y), (v2x, v2y))``; ``system`` is passed through.
    outputs : str or iterable of str
        Result fields to keep, as dotted names (see :func:`output_names`).
    chunk : int
        Cases per worksheet call, >= 1 [-]. The working memory is that of one
        call on ``chunk`` cases, whatever the number of cases.
    invalid : {"mask", "raise"}
        As for the worksheet. With "raise", the error names the case by its
        index in the broadcast shape.

    Returns
    -------
    dict of str to ndarray
        One array per output name, of shape ``lead + shape``: ``lead`` the
        field's per-vehicle/vector axes (``()`` for ``"restitution"``, ``(2,)``
        for ``"yaw_rate"``), ``shape`` the broadcast shape of the inputs
        (``()`` when every input is a scalar). Element for element equal to
        one direct vectorized worksheet call.

    Raises
    ------
    ValueError
        Naming the argument: an unknown worksheet, argument or output name,
        ``chunk`` < 1, inputs whose shapes do not broadcast, or a value the
        worksheet refuses (its message, with the case index in the broadcast
        shape). :class:`crashcalc.checks.CollisionError` with ``invalid="raise"``.

    Examples
    --------
    The article's Example 2 (Fig. 10) for five coefficients of restitution, two cases per call:

    >>> import numpy as np
    >>> from crashcalc.planar import pim
    >>> example2 = dict(mass=(77.71, 77.71), yaw_inertia=(1575, 1575), heading=(0, 90),
    ...                 impact_distance=(7.1, 6.9), impact_angle=(0, 159.4),
    ...                 velocity=((61.9, 0), (0, 73.14)), system="US")
    >>> out = evaluate(pim, {**example2, "restitution": np.linspace(0.0, 0.4, 5)},
    ...                ["yaw_rate", "energy.loss", "valid"], chunk=2)
    >>> out["yaw_rate"].shape, out["energy.loss"].shape
    ((2, 5), (5,))
    >>> [round(float(w), 1) for w in out["yaw_rate"][:, 0]], round(float(out["energy.loss"][0]), 1)
    ([265.9, 323.3], 68256.7)
    >>> bool(out["valid"].all())
    True
    """
    worksheet = _check_worksheet(worksheet)
    names = _check_outputs(worksheet, outputs)
    chunk = _check_chunk(chunk)
    _check_invalid(invalid)
    tree, leaves = _parse_kwargs(worksheet, kwargs, "kwargs")
    shape = _broadcast_shape(leaves)
    n = prod(shape)
    getters = {path: _slicer(leaf, shape) for path, leaf in leaves}
    layout = _layout(worksheet)
    flat = {name: np.empty(layout[name][0] + (n,), dtype=layout[name][1]) for name in names}

    def locate(start: int, local: int) -> list[int] | None:
        return [int(i) for i in np.unravel_index(start + local, shape)] if shape else None

    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        kw = _rebuild(tree, lambda path: getters[path](start, stop))
        part = _run_chunk(worksheet, kw, stop - start, names, layout, invalid,
                          lambda local: locate(start, local))
        for name in names:
            flat[name][..., start:stop] = part[name]
        del part, kw
    return {name: arr.reshape(layout[name][0] + shape) for name, arr in flat.items()}


def iter_chunks(worksheet, make_kwargs: Callable[[int, int], Mapping], n: int, outputs, *,
                chunk: int = DEFAULT_CHUNK, invalid: str = "mask") -> Iterator[tuple[slice, dict[str, np.ndarray]]]:
    """Stream ``n`` cases through ``worksheet`` chunk by chunk; inputs are made per chunk.

    Nothing of size ``n`` is ever allocated: reduce each chunk (sums,
    histograms, extremes) as it comes, or write it to disk.

    Parameters
    ----------
    worksheet : callable
        :func:`crashcalc.pointmass.colm`, :func:`crashcalc.planar.pim` or
        :func:`crashcalc.pointmass.impact`.
    make_kwargs : callable ``(start, stop) -> mapping``
        Returns the worksheet's keyword arguments for cases ``start`` to
        ``stop - 1``, as for :func:`evaluate`, with every array of
        ``stop - start`` cases (shape ``(stop - start,)``) or a scalar.
    n : int
        Number of cases, >= 0 [-].
    outputs : str or iterable of str
        Result fields to keep (see :func:`output_names`).
    chunk : int
        Cases per worksheet call, >= 1 [-].
    invalid : {"mask", "raise"}
        As for the worksheet; with "raise" the error names the case by its
        index in ``range(n)``.

    Yields
    ------
    cases : slice
        ``slice(start, stop)``, the cases of this chunk.
    values : dict of str to ndarray
        One array per output name, of shape ``lead + (stop - start,)``.

    Raises
    ------
    ValueError
        As for :func:`evaluate`; also when ``make_kwargs`` returns arrays of
        the wrong length (naming the argument and the cases).

    Examples
    --------
    Mean energy loss [ft-lb] and final yaw-rate extremes [deg/s] of 100,000
    variants of the article's Example 2, with random impact speeds and
    restitution, never holding more than 30,000 cases:

    >>> import numpy as np
    >>> from crashcalc.planar import pim
    >>> def make(start, stop):
    ...     rng = np.random.default_rng(start)          # reproducible per chunk
    ...     k = stop - start
    ...     return dict(mass=(77.71, 77.71), yaw_inertia=(1575, 1575), heading=(0, 90),
    ...                 impact_distance=(7.1, 6.9), impact_angle=(0, 159.4),
    ...                 velocity=((rng.uniform(50, 70, k), 0), (0, rng.uniform(60, 80, k))),
    ...                 restitution=rng.uniform(0, 0.3, k), system="US")
    >>> total, count, w_max = 0.0, 0, -np.inf
    >>> for cases, out in iter_chunks(pim, make, 100_000, ["energy.loss", "yaw_rate", "valid"], chunk=30_000):
    ...     total += float(np.sum(out["energy.loss"], where=out["valid"]))
    ...     count += int(np.count_nonzero(out["valid"]))
    ...     w_max = max(w_max, float(np.nanmax(out["yaw_rate"][0])))
    >>> count, 40_000 < total / count < 80_000, 150 < w_max < 400
    (100000, True, True)
    """
    worksheet = _check_worksheet(worksheet)
    names = _check_outputs(worksheet, outputs)
    chunk = _check_chunk(chunk)
    _check_invalid(invalid)
    n = _check_count(n)
    if not callable(make_kwargs):
        raise ValueError(f"make_kwargs: must be a function (start, stop) -> keyword arguments; got {quote(make_kwargs)}")
    return _stream(worksheet, make_kwargs, n, names, chunk, invalid)


# ------------------------------------------------------------------ helpers --

def _stream(worksheet, make_kwargs, n, names, chunk, invalid):
    layout = _layout(worksheet)
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        k = stop - start
        where = f"make_kwargs({start}, {stop})"
        tree, leaves = _parse_kwargs(worksheet, make_kwargs(start, stop), where)
        for path, leaf in leaves:
            if leaf.size != 1 and leaf.shape != (k,):
                raise ValueError(f"{path}: {where} returned shape {leaf.shape}; expected {k} values "
                                 f"(shape ({k},)) or a scalar")
        arrays = dict(leaves)
        kw = _rebuild(tree, lambda path: arrays[path].reshape(()) if arrays[path].size == 1 else arrays[path])
        part = _run_chunk(worksheet, kw, k, names, layout, invalid, lambda local: [start + local])
        del kw, arrays, leaves, tree
        yield slice(start, stop), {name: v if v.flags.writeable else v.copy() for name, v in part.items()}


def _check_worksheet(worksheet):
    if worksheet not in _ARGUMENTS:
        raise ValueError("worksheet: must be crashcalc.pointmass.colm, crashcalc.planar.pim or "
                         f"crashcalc.pointmass.impact; got {quote(worksheet)}")
    return worksheet


def _check_chunk(chunk) -> int:
    if isinstance(chunk, (bool, np.bool_)) or not isinstance(chunk, (int, np.integer)) or chunk < 1:
        raise ValueError(f"chunk: must be an integer of at least 1 (cases per worksheet call); got {quote(chunk)}")
    return int(chunk)


def _check_count(n) -> int:
    if isinstance(n, (bool, np.bool_)) or not isinstance(n, (int, np.integer)) or n < 0:
        raise ValueError(f"n: must be an integer of at least 0 (number of cases); got {quote(n)}")
    return int(n)


def _check_invalid(invalid) -> None:
    if not isinstance(invalid, str) or invalid not in ("raise", "mask"):
        raise ValueError(f"invalid: must be 'raise' or 'mask'; got {quote(invalid)}")


def _check_outputs(worksheet, outputs) -> list[str]:
    if isinstance(outputs, str):
        outputs = [outputs]
    if not isinstance(outputs, Iterable):
        raise ValueError(f"outputs: must be a list of result field names; got {quote(outputs)}")
    names = list(dict.fromkeys(outputs))
    if not names:
        raise ValueError(f"outputs: must name at least one result field of {worksheet.__name__}, "
                         "e.g. 'valid'")
    layout = _layout(worksheet)
    for name in names:
        if not isinstance(name, str):
            raise ValueError(f"outputs: each output must be a dotted field name (str); got {quote(name)}")
        if name not in layout:
            close = difflib.get_close_matches(name, layout, n=3, cutoff=0.6)
            group = [k for k in layout if k.startswith(name + ".")]
            hint = (f"'{name}' is a group; choose one of {', '.join(group)}" if group else
                    f"did you mean {' or '.join(repr(c) for c in close)}?" if close else
                    f"valid: {', '.join(layout)}")
            raise ValueError(f"outputs: {name!r} is not a result field of {worksheet.__name__}; {hint}")
    return names


def _layout(worksheet) -> dict[str, tuple[tuple[int, ...], np.dtype]]:
    """Leading (per-vehicle/vector) shape and dtype of every output, from the declarations."""
    if worksheet not in _LAYOUTS:
        result_type, method = _RESULTS[worksheet]
        found = {name: (q.lead, np.dtype(bool if q.kind == "bool" else float))
                 for name, q in results.schema(result_type).items()}
        # fields a worksheet leaves empty (the energy split of point-mass impacts) are not outputs
        found = {k: v for k, v in found.items() if k not in _EMPTY.get(result_type, ())}
        for code in warning_codes(method):
            found[f"flags.{code}"] = ((), np.dtype(bool))
        _LAYOUTS[worksheet] = found
    return _LAYOUTS[worksheet]


#: Optional fields a result type always leaves None (declared once, in crashcalc.results).
_EMPTY = results.LEFT_EMPTY


#: What an optional output needs to be computed.
_NEEDS = {"crush_energy": "it needs crush=(c1, c2)", "energy_equivalent_speed": "it needs crush=(c1, c2)",
          "available_friction": "it needs available_friction", "sliding": "it needs available_friction"}


#: Outputs only some inputs give (listed by output_names(..., optional=True)).
_OPTIONAL = {
    COLMResult: ("crush_energy", "energy_equivalent_speed"),
    PIMResult: ("available_friction", "sliding", "crush_energy", "energy_equivalent_speed"),
}


def _get(result, name: str):
    obj = result
    for part in name.split("."):
        obj = obj[part] if isinstance(obj, Mapping) else getattr(obj, part)
    return obj


def _parse_kwargs(worksheet, kwargs, where: str):
    """Split ``kwargs`` into a tree (arguments -> nested pairs) and its numeric leaves ``[(path, array)]``."""
    if not isinstance(kwargs, Mapping):
        raise ValueError(f"{where}: must be a mapping of {worksheet.__name__}'s keyword arguments; got {quote(kwargs)}")
    spec = _ARGUMENTS[worksheet]
    tree, leaves = {}, []
    for name, value in kwargs.items():
        if name == "invalid":
            raise ValueError(f"{where}: give 'invalid' to the batch function, not among the worksheet's arguments")
        if name not in spec:
            known = [p for p in inspect.signature(worksheet).parameters if p != "invalid"]
            raise ValueError(f"{where}: {name!r} is not an argument of {worksheet.__name__}; "
                             f"valid: {', '.join(known)}")
        depth = spec[name]
        if value is None or depth is None:
            tree[name] = value
        else:
            tree[name] = _split(name, value, depth, leaves)
    return tree, leaves


def _split(path: str, value, depth, leaves: list):
    if value is None:
        return None
    if depth == _TREE:
        if isinstance(value, Mapping):
            return {k: _split(f"{path}.{k}", v, _TREE, leaves) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return tuple(_split(f"{path}[{k}]", v, _TREE, leaves) for k, v in enumerate(value))
        if isinstance(value, str):
            return value
        return _split(path, value, 0, leaves)
    if depth == 0:
        try:
            arr = np.asarray(value)
        except (TypeError, ValueError, OverflowError):     # ragged lists, objects numpy cannot read
            raise ValueError(f"{path}: must be a number or an array of numbers; got {quote(value)}") from None
        if arr.dtype.kind not in "iuf":
            what = "booleans" if arr.dtype.kind == "b" else quote(value)
            raise ValueError(f"{path}: must be a number or an array of numbers; got {what}")
        leaves.append((path, arr))
        return _Leaf(path)
    first, second = pair(path, value)
    return (_split(f"{path}[0]", first, depth - 1, leaves), _split(f"{path}[1]", second, depth - 1, leaves))


class _Leaf:
    """Placeholder for a numeric leaf in the argument tree."""

    __slots__ = ("path",)

    def __init__(self, path: str):
        self.path = path


def _rebuild(tree: dict, fill) -> dict:
    """The worksheet's kwargs with each numeric leaf replaced by ``fill(path)``."""
    def walk(node):
        if isinstance(node, _Leaf):
            return fill(node.path)
        if isinstance(node, tuple):
            return tuple(walk(x) for x in node)
        if isinstance(node, dict):
            return {k: walk(v) for k, v in node.items()}
        return node

    return {name: walk(node) for name, node in tree.items()}


def _broadcast_shape(leaves) -> tuple[int, ...]:
    shape: tuple[int, ...] = ()
    seen = []
    for path, leaf in leaves:
        try:
            shape = np.broadcast_shapes(shape, leaf.shape)
        except ValueError:
            before = ", ".join(f"{p} {s}" for p, s in seen) or "none"
            raise ValueError(f"{path}: shape {leaf.shape} does not broadcast with the shape {shape} of the "
                             f"other array arguments ({before}); all arrays must broadcast to one shape "
                             "of cases") from None
        if leaf.size != 1:
            seen.append((path, leaf.shape))
    return shape


def _slicer(leaf: np.ndarray, shape: tuple[int, ...]):
    """Function (start, stop) -> the leaf's values for flat cases start..stop-1 of ``shape``."""
    if leaf.size == 1:
        scalar = leaf.reshape(())
        return lambda start, stop: scalar
    if leaf.shape == shape and (leaf.ndim == 1 or leaf.flags.c_contiguous):
        flat = leaf.reshape(-1)                       # a view: no copy of the inputs
        return lambda start, stop: flat[start:stop]
    full = np.broadcast_to(leaf, shape)               # partly broadcast (grids): gather per chunk
    return lambda start, stop: full[np.unravel_index(np.arange(start, stop), shape)]


def _run_chunk(worksheet, kw, k, names, layout, invalid, locate) -> dict[str, np.ndarray]:
    """One worksheet call on ``k`` cases; the kept outputs, each of shape ``lead + (k,)``.

    ``locate(local)`` turns an index within the chunk into the case index the
    caller knows, for the error messages (None: a single case, no index).
    PIM chunks go through the fused kernel (:mod:`crashcalc.kernels`) where it
    covers them: the same outputs, only those asked for.
    """
    if worksheet is pim:
        fused = kernels.pim_outputs(kw, k, names, layout, invalid)
        if fused is not None:
            return fused
    try:
        result = worksheet(**kw, invalid=invalid)
    except CollisionError as exc:
        if locate(0) is None:
            raise
        where = locate(exc.index[-1] if exc.index else 0)
        raise CollisionError(exc.code, f"case {where}: {exc.reason}", tuple(where), reason=exc.reason) from exc
    except InputError as exc:
        if not exc.index or locate(0) is None:
            raise
        raise InputError(exc.field, exc.message, locate(exc.index[-1]), exc.source, index_name="case") from exc
    out = {}
    for name in names:
        lead = layout[name][0]
        got = _get(result, name)
        if got is None:
            raise ValueError(f"outputs: {name!r} is empty for these inputs: {_NEEDS.get(name, 'not computed')}")
        value = np.asarray(got)
        if value.shape == lead:                       # the same for every case (e.g. scalar inputs only)
            value = np.broadcast_to(value[..., np.newaxis], lead + (k,))
        elif value.shape != lead + (k,):
            value = np.broadcast_to(value, lead + (k,))
        out[name] = value
    return out
