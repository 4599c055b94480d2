"""Input checks that raise ``ValueError`` naming the field and its valid range.

Every worksheet function runs its inputs through :func:`number` before any
mechanics, so that a bad value is reported as, for example::

    mass[1]: must be greater than 0 kg; got -3

and never surfaces later as a NaN in a table. Arrays are checked element-wise
and the first offending element is named with its index.
"""

from __future__ import annotations

import numpy as np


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
    ValueError
        If ``value`` is not numeric, not finite, or out of range.

    Examples
    --------
    >>> float(number("drag_factor", 0.7, low=0, high=2, low_open=True))
    0.7
    >>> number("drag_factor", 0, low=0, high=2, low_open=True)
    Traceback (most recent call last):
    ...
    ValueError: drag_factor: must be in (0, 2]; got 0
    """
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{field}: must be a number; got {value!r}")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: must be a number; got {value!r}") from None
    finite = np.isfinite(arr)
    if not finite.all():
        where, got = _first(arr, ~finite)
        raise ValueError(f"{field}{where}: must be a finite number "
                         f"({describe_range(low, high, low_open=low_open, high_open=high_open, unit=unit)}); got {got}")
    bad = np.zeros(arr.shape, dtype=bool)
    if low is not None:
        bad |= (arr <= low) if low_open else (arr < low)
    if high is not None:
        bad |= (arr >= high) if high_open else (arr > high)
    if bad.any():
        where, got = _first(arr, bad)
        rng = describe_range(low, high, low_open=low_open, high_open=high_open, unit=unit)
        raise ValueError(f"{field}{where}: must be {rng}; got {got}")
    return arr


def _first(arr: np.ndarray, mask: np.ndarray) -> tuple[str, str]:
    if arr.ndim == 0:
        return "", _fmt(float(arr))
    idx = tuple(int(i) for i in np.argwhere(mask)[0])
    where = "[" + ", ".join(map(str, idx)) + "]"
    return f" (element {where})", _fmt(float(arr[idx]))


def pair(field: str, value) -> tuple:
    """Split a per-vehicle input ``(vehicle 1, vehicle 2)`` into its two parts."""
    if isinstance(value, np.ndarray):
        if value.shape[:1] != (2,):
            raise ValueError(f"{field}: must give one value per vehicle (2 values); got shape {value.shape}")
        return value[0], value[1]
    try:
        first, second = value
    except (TypeError, ValueError):
        raise ValueError(f"{field}: must give one value per vehicle, as (vehicle 1, vehicle 2); got {value!r}") from None
    return first, second


def pair_numbers(field: str, value, **limits) -> tuple[np.ndarray, np.ndarray]:
    """A per-vehicle input ``(vehicle 1, vehicle 2)``, each part checked by :func:`number` as ``field[k]``."""
    first, second = pair(field, value)
    return number(f"{field}[0]", first, **limits), number(f"{field}[1]", second, **limits)


def vector_pairs(field: str, value) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """A per-vehicle vector ``((x1, y1), (x2, y2))``, each component checked as ``field[k][j]``."""
    return tuple(pair_numbers(f"{field}[{k}]", part) for k, part in enumerate(pair(field, value)))
