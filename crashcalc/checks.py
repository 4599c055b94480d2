"""Physical checks returned with every result.

A check is a boolean mask over the cases (a 0-d mask for a single case) plus a
plain-language explanation. :func:`collect` turns the masks that fire into
:class:`PhysicalWarning` records; a case that breaks a hard rule (the vehicles
not closing at C, a singular system) is not a warning but an error:
:class:`CollisionError` is raised, or with ``invalid="mask"`` the case is
marked invalid and its outputs set to NaN.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

#: e below this counts as negative: it would print as a negative value at the
#: sheets' two decimals (so a goal-seek result of -4e-5 is not flagged).
RESTITUTION_TOLERANCE = 0.005

#: The vehicles close only if v_rn < -CLOSING_EPS x (|v_rn| + |v_rt| + both speeds): a closing
#: speed at round-off level is not a collision.
CLOSING_EPS = 1e-9

#: Relative slack on comparisons with the critical impulse ratio.
RATIO_TOLERANCE = 1e-6

#: COLM is flagged as ill-conditioned when 1/|sin(theta2 - theta1)| exceeds this.
CONDITION_WARN = 2.0  # directions within 30 deg of parallel

#: COLM is refused when the approach directions are within this many degrees of parallel.
PARALLEL_LIMIT_DEG = 1.0

#: Heading change from separation to rest [deg] beyond which rotation is significant.
ROTATION_WARN_DEG = 30.0

#: Share of the post-impact kinetic energy held in yaw beyond which rotation is significant.
ROTATION_ENERGY_SHARE = 0.05


class CollisionError(ValueError):
    """A case that is not a collision the method can describe (raised, never warned)."""

    def __init__(self, code: str, message: str, index: tuple | None = None):
        super().__init__(message)
        self.code = code
        self.index = index      # the offending case in the broadcast inputs (None for a single case)


@dataclass(frozen=True)
class PhysicalWarning:
    """One physical check that fired.

    Attributes
    ----------
    code : str
        Stable identifier, e.g. ``"negative_restitution"``.
    message : str
        Plain-language explanation with the offending values.
    count : int
        Number of cases in which it fired (1 for a single case).
    """

    code: str
    message: str
    count: int = 1

    def to_dict(self) -> dict:
        return {"code": self.code, "message": self.message, "count": self.count}


@dataclass(frozen=True)
class Check:
    """A named mask and the function writing its message for one case or many."""

    code: str
    mask: np.ndarray
    single: Callable[[tuple], str]   # called with the index of the (first) case
    many: str                        # sentence used when several cases are flagged


def collect(checks: list[Check], valid: np.ndarray | None = None) -> tuple[tuple[PhysicalWarning, ...], Mapping[str, np.ndarray]]:
    """Turn checks into warnings (only those that fire) and a flags mapping."""
    warnings: list[PhysicalWarning] = []
    flags: dict[str, np.ndarray] = {}
    for chk in checks:
        mask = np.asarray(chk.mask, dtype=bool)
        if valid is not None:
            mask = mask & valid
        flags[chk.code] = mask
        n = int(np.count_nonzero(mask))
        if n == 0:
            continue
        idx = tuple(int(i) for i in np.argwhere(mask)[0]) if mask.ndim else ()
        if mask.size == 1:
            text = chk.single(idx)
        else:
            text = f"{n:,} of {mask.size:,} cases: {chk.many} First at index {list(idx)}: {chk.single(idx)}"
        warnings.append(PhysicalWarning(chk.code, text, n))
    return tuple(warnings), flags


def at(a, idx: tuple) -> float:
    """Element ``idx`` of the broadcast of ``a`` (numpy right-aligns shapes), as float."""
    arr = np.asarray(a)
    if arr.ndim == 0:
        return float(arr)
    sub = idx[len(idx) - arr.ndim:]
    sub = tuple(0 if arr.shape[k] == 1 else i for k, i in enumerate(sub))
    return float(arr[sub])


def not_closing(v_rn, v_rt, *speeds):
    """True where the normal relative velocity at C is not clearly negative (see CLOSING_EPS)."""
    scale = np.abs(v_rn) + np.abs(v_rt) + sum(np.abs(s) for s in speeds)
    return ~(v_rn < -CLOSING_EPS * scale)


def resolve_invalid(invalid: str, bad: np.ndarray, code: str, message: Callable[[tuple], str]) -> np.ndarray:
    """Apply the ``invalid`` policy to a hard-rule mask; return the mask for 'mask' mode."""
    if invalid not in ("raise", "mask"):
        raise ValueError(f"invalid: must be 'raise' or 'mask'; got {invalid!r}")
    bad = np.asarray(bad, dtype=bool)
    if invalid == "raise" and bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
        prefix = f"case {list(idx)}: " if bad.size > 1 else ""
        raise CollisionError(code, prefix + message(idx), idx if bad.size > 1 else None)
    return bad
