"""Input checks that raise :class:`InputError` (a ``ValueError``) naming the field and its valid range.

Every worksheet function runs its inputs through :func:`number` before any
mechanics, so that a bad value is reported as, for example::

    mass[1]: must be greater than 0 kg; got -3

and never surfaces later as a NaN in a table. Arrays are checked element-wise
and the first offending element is named with its index.
"""

from __future__ import annotations

import numpy as np


class InputError(ValueError):
    """A refused input, naming the field it belongs to.

    Attributes
    ----------
    field : str
        The field: a case path (``vehicles.1.drag_factor``), a worksheet
        parameter (``drag_factor[1]``), or what a command-line option names.
    message : str
        What is wrong and the valid range, without the field
        (``must be in (0, 2]; got 0``).
    index : tuple of int or None
        The offending element of an array input (or case of a batch), if any.
    source : str
        Where the field comes from: ``"case"`` (a case file or a worksheet
        argument), or ``"vary"``, ``"target"``, ``"range"``, ``"output"`` for
        the inputs and results a goal seek, sweep or reconstruction names.
        The command line words the message with its option
        (``--vary vehicles.0.drag_factor: ...``); the workbench words it for
        a web user (:meth:`for_web`).

    ``str(error)`` is ``"field: message"`` (with ``" (element [i])"`` after the
    field for an array element), the form every message of this package has.
    """

    def __init__(self, field: str, message: str, index: tuple | None = None, source: str = "case",
                 index_name: str = "element"):
        self.field = str(field)
        self.message = str(message)
        self.index = None if index is None else tuple(int(i) for i in index)
        self.source = source
        self.index_name = index_name        # "element" of an array argument, or "case" of a batch
        super().__init__(f"{self.field}{self.element}: {self.message}")

    @property
    def element(self) -> str:
        if not self.index:
            return ""
        return f" ({self.index_name} [" + ", ".join(map(str, self.index)) + "])"

    def for_cli(self) -> str:
        """The message on the command line: ``--vary PATH: ...`` for a goal seek's input."""
        if self.source == "case":
            return str(self)
        return f"--{self.source} {self}"

    def for_web(self, label: str | None = None) -> str:
        """The message for a web page: the field's label (if given) instead of its path."""
        return f"{label}: {self.message}" if label else str(self)


class OutputError(OSError):
    """A file the caller asked for could not be written (a full disk, a directory, no permission): not a bad
    input, so the command line exits with status 1, not 2. The message names the file and the reason
    (``samples.csv: cannot be written: No space left on device``)."""


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def describe_range(low=None, high=None, *, low_open=False, high_open=False, unit="") -> str:
    """Plain words for a range: "greater than 0 kg", "between 0 and 1", ..."""
    u = f" {unit}" if unit else ""
    if low is not None and high is not None:
        lo_b = "(" if low_open else "["
        hi_b = ")" if high_open else "]"
        return f"in {lo_b}{_fmt(low)}, {_fmt(high)}{hi_b}{u}"
    if low is not None:
        return f"{'greater than' if low_open else 'at least'} {_fmt(low)}{u}"
    if high is not None:
        return f"{'less than' if high_open else 'at most'} {_fmt(high)}{u}"
    return "a finite number"


def number(field: str, value, *, low=None, high=None, low_open=False, high_open=False,
           unit: str = "") -> np.ndarray:
    """Return ``value`` as a float array after checking it is finite and in range.

    Parameters
    ----------
    field : str
        Name used in the message (a parameter name, or a case-file path).
    value : float or array_like
    low, high : float, optional
        Bounds of the valid range; ``None`` leaves that side open to infinity.
    low_open, high_open : bool
        Whether the bound itself is excluded.
    unit : str
        Unit label for the message.

    Raises
    ------
    InputError
        (a ``ValueError``) if ``value`` is not a real number, not finite, or out of range.

    Examples
    --------
    >>> float(number("drag_factor", 0.7, low=0, high=2, low_open=True))
    0.7
    >>> number("drag_factor", 0, low=0, high=2, low_open=True)
    Traceback (most recent call last):
    ...
    crashcalc.validation.InputError: drag_factor: must be in (0, 2]; got 0
    """
    if isinstance(value, (bool, np.bool_)):
        raise InputError(field, f"must be a number; got {quote(value)}")
    arr = _as_float_array(field, value)
    finite = np.isfinite(arr)
    if not finite.all():
        where, got = _first(arr, ~finite)
        raise InputError(field, "must be a finite number "
                         f"({describe_range(low, high, low_open=low_open, high_open=high_open, unit=unit)}); got {got}",
                         where)
    bad = np.zeros(arr.shape, dtype=bool)
    if low is not None:
        bad |= (arr <= low) if low_open else (arr < low)
    if high is not None:
        bad |= (arr >= high) if high_open else (arr > high)
    if bad.any():
        where, got = _first(arr, bad)
        rng = describe_range(low, high, low_open=low_open, high_open=high_open, unit=unit)
        raise InputError(field, f"must be {rng}; got {got}", where)
    return arr


def quote(value) -> str:
    """A value as a message quotes it: its repr on one line, at most 60 characters (an array's
    repr spans lines; a message never does)."""
    try:
        text = " ".join(repr(value).split())
    except Exception:                 # a repr that fails is no reason to lose the message
        text = f"<{type(value).__name__}>"
    return text if len(text) <= 60 else text[:57] + "..."


def _as_float_array(field: str, value) -> np.ndarray:
    """``value`` as a float array: real numbers only (no complex parts dropped, no dates, no text)."""
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError, OverflowError):
        raise InputError(field, f"must be a number; got {quote(value)}") from None
    if raw.dtype.kind == "b":
        raise InputError(field, f"must be a number; got {quote(value)}")
    if raw.dtype.kind not in "iuf":
        raise InputError(field, f"must be a real number; got {quote(value)}")
    try:
        with np.errstate(over="raise"):
            return raw.astype(float, copy=False)
    except (TypeError, ValueError, OverflowError, FloatingPointError):
        raise InputError(field, f"must be a finite number; got {quote(value)}") from None


def _first(arr: np.ndarray, mask: np.ndarray) -> tuple[tuple | None, str]:
    if arr.ndim == 0:
        return None, _fmt(float(arr))
    idx = tuple(int(i) for i in np.argwhere(mask)[0])
    return idx, _fmt(float(arr[idx]))


def pair(field: str, value) -> tuple:
    """Split a per-vehicle input ``(vehicle 1, vehicle 2)`` into its two parts."""
    if isinstance(value, np.ndarray):
        if value.shape[:1] != (2,):
            raise InputError(field, f"must give one value per vehicle (2 values); got shape {value.shape}")
        return value[0], value[1]
    try:
        first, second = value
    except (TypeError, ValueError):
        raise InputError(field, f"must give one value per vehicle, as (vehicle 1, vehicle 2); got {quote(value)}") from None
    return first, second


def pair_numbers(field: str, value, **limits) -> tuple[np.ndarray, np.ndarray]:
    """A per-vehicle input ``(vehicle 1, vehicle 2)``, each part checked by :func:`number` as ``field[k]``."""
    first, second = pair(field, value)
    return number(f"{field}[0]", first, **limits), number(f"{field}[1]", second, **limits)


def vector_pairs(field: str, value) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """A per-vehicle vector ``((x1, y1), (x2, y2))``, each component checked as ``field[k][j]``."""
    return tuple(pair_numbers(f"{field}[{k}]", part) for k, part in enumerate(pair(field, value)))


def case_shape(**inputs) -> tuple[int, ...]:
    """The shape of the cases: the broadcast shape of every input array.

    Each keyword is an argument's name and its checked value: an array, a per-vehicle pair
    ``(a1, a2)`` or a pair of per-vehicle vectors ``((x1, y1), (x2, y2))``. An array that does not
    broadcast with those before it is an :class:`InputError` naming it (``rest[1][0]``) and the
    shapes it meets, instead of numpy's "operands could not be broadcast together" later on.

    >>> case_shape(mass=(np.ones(3), 1.0), restitution=np.zeros((2, 1)))
    (2, 3)
    >>> case_shape(mass=(np.ones(3), 1.0), restitution=np.zeros(4))
    Traceback (most recent call last):
    ...
    crashcalc.validation.InputError: restitution: has shape (4,), which does not broadcast with mass[0] (3,); all array inputs must broadcast to one shape of cases
    """
    shape: tuple[int, ...] = ()
    seen: list[str] = []
    for name, arr in _leaves(inputs):
        arr_shape = np.shape(arr)
        try:
            shape = np.broadcast_shapes(shape, arr_shape)
        except ValueError:
            raise InputError(name, f"has shape {arr_shape}, which does not broadcast with {', '.join(seen)}; "
                                   "all array inputs must broadcast to one shape of cases") from None
        if np.size(arr) != 1:
            seen.append(f"{name} {arr_shape}")
    return shape


def _leaves(inputs: dict):
    for name, value in inputs.items():
        if isinstance(value, (tuple, list)):            # a per-vehicle pair, or an [x, y] vector
            for k, part in enumerate(value):
                yield from _leaves({f"{name}[{k}]": part})
        else:
            yield name, value


def impulse_ratio_choice(impulse_ratio, impulse_ratio_pct, available_friction=None) -> dict:
    """The impulse ratio as the worksheets take it: mu itself, a percent of the critical ratio
    (default 100 %), or (PIM) the available friction mu_f that limits it. The one place that says
    "not both"."""
    if impulse_ratio is not None and impulse_ratio_pct is not None:
        raise InputError("impulse_ratio", "give impulse_ratio or impulse_ratio_pct, not both")
    if available_friction is not None:
        other = "impulse_ratio" if impulse_ratio is not None else "impulse_ratio_pct" if impulse_ratio_pct is not None else None
        if other:
            raise InputError("available_friction", f"give available_friction or {other}, not both: the available "
                                                   "friction sets μ = sign(μ0) min(|μ0|, μf)")
        return {"available_friction": available_friction}
    if impulse_ratio is not None:
        return {"impulse_ratio": impulse_ratio}
    return {"impulse_ratio_pct": 100.0 if impulse_ratio_pct is None else impulse_ratio_pct}


def quiet(worksheet=None, *, fast=None):
    """Run a worksheet with numpy's floating-point warnings off: every overflow, division by zero or
    invalid operation it can meet is judged by its own rules (the hard rule ``non_finite``, masked
    cases, named warnings), so none reaches the user's console as a RuntimeWarning.

    ``fast``, if given, is tried first with the same keywords: a fast path that returns the
    worksheet's result, or None where it does not cover the call (then the worksheet runs).
    """
    import functools

    if worksheet is None:
        return lambda ws: quiet(ws, fast=fast)

    @functools.wraps(worksheet)
    def run(*args, **kwargs):
        if fast is not None and not args:
            try:
                out = fast(**kwargs)
            except TypeError:           # a missing or unknown keyword: the worksheet's own error follows
                out = None
            if out is not None:
                return out
        with np.errstate(all="ignore"):
            return worksheet(*args, **kwargs)

    return run
