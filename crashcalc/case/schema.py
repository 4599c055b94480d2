"""Declarations of case-file fields, and the one validator that reads any of them.

A case record (:class:`crashcalc.case.model.Case`, ``Vehicle``, and the nested
blocks) is a frozen dataclass whose fields are declared with :func:`spec`: the
unit kind, the meaning, the valid range, the methods that use the field and a
human label. That declaration is the only one: :func:`read_record` validates
raw JSON data against it (every field a record may hold, whatever the case's
method, so that a value no worksheet reads is still refused when it is wrong),
:func:`json_schema` publishes it as JSON Schema (``docs/case.schema.json``), and
the workbench takes its widget labels, bounds and help from it.

Validation never stops at the first problem: :func:`read_record` appends every
:class:`~crashcalc.validation.InputError` to a list, so that a page can mark
every invalid field at once. The first error is the one the command line prints.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..units import label
from ..validation import InputError, describe_range, number

METHODS = ("colm", "pim", "compare", "point_mass")
COLM_LIKE = ("colm", "compare")
PIM_LIKE = ("pim", "compare")

#: Digits beyond which an integer in a case file is refused before Python converts it
#: (a double holds at most 309 integer digits; Python refuses to parse 4,300).
MAX_INT_DIGITS = 400


@dataclass(frozen=True)
class Field:
    """One case-file field: its unit kind, meaning, valid range and where it is used.

    ``kind`` is a unit kind of :mod:`crashcalc.units` ("length", "speed", ...),
    ``"angle"``, or one of ``"text"``, ``"bool"``, ``"choice"`` (one of
    ``choices``), ``"record"`` (a nested object of type ``record``) and
    ``"records"`` (a list of them, ``min_items`` to ``max_items`` long).
    A numeric field with ``lengths`` is a list of that many numbers (a crush
    profile of 2, 4 or 6 depths). ``mirror`` says how the value changes in SAE
    axes (:mod:`crashcalc.frames`): ``""``, ``"negate"`` or ``"second"``.
    A ``whole`` field (a sample size, a seed, a vehicle index) takes whole
    numbers from ``low`` to ``high`` (``high_text`` words a bound such as
    2^63 - 1), checked before the value is used: a fraction, a non-finite
    number and an integer of 400 digits are refused naming that range.
    """

    kind: str
    doc: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    vector: bool = False            # a two-element [x, y] list
    default: Any = None
    methods: tuple[str, ...] = METHODS
    search: tuple[float, float] | None = None   # goal-seek range in US units, when not bounded
    label: str = ""                 # how a person reads it: "Drag factor f"
    choices: tuple[str, ...] = ()
    choices_text: str = ""          # how a message lists the choices, when not "one of a, b"
    record: type | None = None
    min_items: int = 0
    max_items: int | None = None
    required: bool = False          # in every case, whatever its method
    lengths: tuple[int, ...] = ()   # a list of numbers of one of these lengths
    mirror: str = ""                # in SAE axes: unchanged, negated, or its second component negated
    whole: bool = False             # whole numbers only, from low to high (both given)
    high_text: str = ""             # how a message words high, when not as digits ("2^63 - 1")

    @property
    def numeric(self) -> bool:
        return self.kind not in ("text", "bool", "choice", "record", "records")

    def range_text(self, system: str) -> str:
        if self.whole:
            return self.whole_text()
        unit = label(self.kind, system) if self.numeric and self.kind not in ("length^2",) else ""
        return describe_range(self.low, self.high, low_open=self.low_open, high_open=self.high_open, unit=unit)

    def whole_text(self) -> str:
        """The range of a whole field in words: "a whole number from 1 to 10,000,000"."""
        return f"a whole number from {int(self.low):,} to {self.high_text or f'{int(self.high):,}'}"

    def limits(self) -> dict:
        """The bounds as keyword arguments of :func:`crashcalc.validation.number`."""
        return dict(low=self.low, high=self.high, low_open=self.low_open, high_open=self.high_open)


POS = dict(low=0.0, low_open=True)
NONNEG = dict(low=0.0)


def spec(kind: str, doc: str, **kw):
    """A dataclass field declared as a case-file :class:`Field` (default None: not given)."""
    return dataclasses.field(default=None, metadata={"spec": Field(kind, doc, **kw)})


def fields_of(record: type) -> dict[str, Field]:
    """The declared fields of a record type, in declaration order."""
    return {f.name: f.metadata["spec"] for f in dataclasses.fields(record) if "spec" in f.metadata}


# ------------------------------------------------------------------ reading --

class HugeInteger:
    """What :func:`crashcalc.case.io.parse` puts in place of an integer literal of too many digits."""

    __slots__ = ("digits",)

    def __init__(self, digits: int):
        self.digits = digits

    def __repr__(self) -> str:
        return f"<integer of {self.digits:,} digits>"


def short(value) -> str:
    """A value as a message quotes it: JSON, cut at 60 characters."""
    if isinstance(value, (HugeInteger, np.ndarray)):
        s = repr(value)
    else:
        try:
            s = json.dumps(value, ensure_ascii=True, allow_nan=True)
        except (TypeError, ValueError):
            s = repr(value)
    return s if len(s) <= 60 else s[:57] + "..."


def is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _digits(v) -> str:
    """How many digits a huge integer has, as a message says it (exact up to 4,000 digits)."""
    if isinstance(v, HugeInteger):
        return f"{v.digits:,}"
    if v.bit_length() <= 13_000:
        return f"{len(str(abs(v))):,}"
    return f"about {int(v.bit_length() * math.log10(2)) + 1:,}"


def read_number(path: str, f: Field, v, system: str) -> float | int:
    """A numeric field's value as float (an int for a ``whole`` field: a seed keeps every digit), checked
    against its range (``InputError`` naming ``path``)."""
    rng = f.range_text(system)
    if isinstance(v, HugeInteger) or (isinstance(v, int) and not isinstance(v, bool) and v.bit_length() > 1024):
        what = f"must be {rng}" if f.whole else f"must be a finite number ({rng})"
        raise InputError(path, f"{what}; got an integer of {_digits(v)} digits")
    if not is_number(v):
        raise InputError(path, f"must be a number ({rng}); got {short(v)}")
    if f.whole:
        return read_whole(path, f, v)
    unit = label(f.kind, system) if f.kind != "length^2" else ""
    return float(number(path, v, unit=unit, **f.limits()))


def read_whole(path: str, f: Field, v) -> int:
    """The value of a ``whole`` field as int: a whole number from ``f.low`` to ``f.high`` (``InputError``
    naming ``path`` and that range for a fraction, a non-finite number or a value out of range)."""
    n = None
    if isinstance(v, int) and not isinstance(v, bool):
        n = v
    elif isinstance(v, float) and math.isfinite(v) and v == math.floor(v):
        n = int(v)
    if n is None or not f.low <= n <= f.high:
        if isinstance(v, float):
            got = f"{v:g}"
        else:
            got = f"{n:,}" if n is not None and abs(n) < 10 ** 30 else f"an integer of {_digits(v)} digits"
        raise InputError(path, f"must be {f.whole_text()}; got {got}")
    return n


def read_text(path: str, v) -> str:
    if not isinstance(v, str):
        raise InputError(path, f"must be text; got {short(v)}")
    try:
        v.encode("utf-8")
    except UnicodeEncodeError as exc:
        raise InputError(path, f"must be valid Unicode text; character {exc.start} is a lone surrogate") from None
    return v


def read_value(path: str, f: Field, v, system: str, errors: list):
    """The validated value of one field, or None after appending its error(s) to ``errors``."""
    try:
        if f.kind == "text":
            return read_text(path, v)
        if f.kind == "bool":
            if not isinstance(v, bool):
                raise InputError(path, f"must be true or false; got {short(v)}")
            return v
        if f.kind == "choice":
            if not isinstance(v, str) or v not in f.choices:
                allowed = f.choices_text or f"one of {', '.join(f.choices)}"
                got = repr(v) if len(repr(v)) <= 60 else repr(v)[:57] + "..."
                raise InputError(path, f"must be {allowed}; got {got}")
            return v
        if f.kind == "record":
            return read_record(f.record, v, path, system, errors)
        if f.kind == "records":
            return read_records(path, f, v, system, errors)
        if f.lengths:
            return read_numbers(path, f, v, system, errors)
        if f.vector:
            if not (isinstance(v, (list, tuple)) and len(v) == 2):
                raise InputError(path, f"must be a list of two numbers [x, y] ({label(f.kind, system)}); "
                                       f"got {short(v)}")
            parts = []
            for k, item in enumerate(v):
                try:
                    parts.append(read_number(f"{path}.{k}", f, item, system))
                except InputError as exc:
                    errors.append(exc)
            return tuple(parts) if len(parts) == 2 else None
        return read_number(path, f, v, system)
    except InputError as exc:
        errors.append(exc)
        return None


def _lengths_text(lengths: tuple[int, ...]) -> str:
    words = [str(n) for n in lengths]
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


def read_numbers(path: str, f: Field, v, system: str, errors: list):
    """A list of numbers of one of the lengths ``f.lengths``, each checked against the field's range."""
    n = _lengths_text(f.lengths)
    if not isinstance(v, (list, tuple)):
        raise InputError(path, f"must be a list of {n} numbers ({label(f.kind, system)}); got {short(v)}")
    if len(v) not in f.lengths:
        raise InputError(path, f"must hold {n} numbers ({f.doc}); got {len(v)}")
    parts = []
    for k, item in enumerate(v):
        try:
            parts.append(read_number(f"{path}.{k}", f, item, system))
        except InputError as exc:
            errors.append(exc)
    return tuple(parts) if len(parts) == len(v) else None


def read_records(path: str, f: Field, v, system: str, errors: list):
    words = {1: "one", 2: "two", 3: "three"}
    n = (f"exactly {words.get(f.min_items, f.min_items)}" if f.min_items == f.max_items else
         f"{f.min_items} to {f.max_items}" if f.max_items is not None else f"at least {f.min_items}")
    if not isinstance(v, (list, tuple)):
        raise InputError(path, f"must be a list of {n} {f.doc}; got {short(v)}")
    if len(v) < f.min_items or (f.max_items is not None and len(v) > f.max_items):
        raise InputError(path, f"must hold {n} {f.doc}; got {len(v)}")
    out = [read_record(f.record, item, f"{path}.{k}", system, errors) for k, item in enumerate(v)]
    return None if any(o is None for o in out) else tuple(out)


def read_record(record: type, raw, path: str, system: str, errors: list, known_text: str = "known fields"):
    """Validate ``raw`` (a JSON object) as a ``record``: every declared field, unknown keys refused.

    Returns the record, or None if ``raw`` is not an object at all; field
    errors are appended to ``errors`` (the field is then None in the record).
    """
    if not isinstance(raw, dict):
        errors.append(InputError(path, f"must be an object {{...}}; got {short(raw)}"))
        return None
    declared = fields_of(record)
    prefix = f"{path}." if path else ""
    for key in raw:
        if key not in declared:
            errors.append(InputError(f"{prefix}{key}", f"unknown field; {known_text} are {', '.join(declared)}"))
    values = {}
    for name, f in declared.items():
        v = raw.get(name)
        if v is None:
            if f.required:
                what = f"one of {', '.join(f.choices)}" if f.kind == "choice" else f.doc
                errors.append(InputError(f"{prefix}{name}", f"missing; must be {what}" if f.kind != "records"
                                         else f"missing; must be a list of exactly two {f.doc}"))
            values[name] = None
        else:
            values[name] = read_value(prefix + name, f, v, system, errors)
    return record(**values)


# -------------------------------------------------------------- JSON Schema --

def json_schema(record: type, title: str, units: str = "US") -> dict:
    """The records' declarations as a JSON Schema (draft 2020-12) document."""
    defs: dict[str, dict] = {}
    root = _object_schema(record, defs, units)
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "title": title, **root, "$defs": defs}


def _object_schema(record: type, defs: dict, units: str) -> dict:
    props = {name: _field_schema(f, defs, units) for name, f in fields_of(record).items()}
    required = [name for name, f in fields_of(record).items() if f.required]
    out = {"type": "object", "description": (record.__doc__ or "").strip().split("\n")[0],
           "properties": props, "additionalProperties": False}
    if required:
        out["required"] = required
    return out


def _number_schema(f: Field) -> dict:
    out: dict[str, Any] = {"type": "integer" if f.whole else "number"}
    if f.low is not None:
        out["exclusiveMinimum" if f.low_open else "minimum"] = f.low
    if f.high is not None:
        out["exclusiveMaximum" if f.high_open else "maximum"] = f.high
    return out


def _field_schema(f: Field, defs: dict, units: str) -> dict:
    doc = f.doc
    if f.numeric and f.kind not in ("dimensionless",):
        us, si = label(f.kind, "US"), label(f.kind, "SI")
        doc += f" [{us}]" if us == si else f" [{us} in US units, {si} in SI]"
    if f.methods != METHODS:
        doc += f" (used by: {', '.join(f.methods)})"
    if f.kind == "text":
        out: dict[str, Any] = {"type": "string"}
    elif f.kind == "bool":
        out = {"type": "boolean"}
    elif f.kind == "choice":
        out = {"enum": list(f.choices)}
    elif f.kind in ("record", "records"):
        name = f.record.__name__
        if name not in defs:
            defs[name] = {}
            defs[name] = _object_schema(f.record, defs, units)
        ref = {"$ref": f"#/$defs/{name}"}
        if f.kind == "record":
            out = ref
        else:
            out = {"type": "array", "items": ref, "minItems": f.min_items}
            if f.max_items is not None:
                out["maxItems"] = f.max_items
    elif f.lengths:
        out = {"type": "array", "items": _number_schema(f),
               "anyOf": [{"minItems": n, "maxItems": n} for n in f.lengths]}
        doc += f" ({_lengths_text(f.lengths)} values)"
    elif f.vector:
        item = _number_schema(f)
        out = {"type": "array", "prefixItems": [item, item], "items": False, "minItems": 2, "maxItems": 2}
    else:
        out = _number_schema(f)
    if f.default is not None:
        out["default"] = f.default
    return {"description": doc, **out}
