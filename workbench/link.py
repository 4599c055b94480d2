"""The session's cases in the page address: ``?units=US&colm=...&pim=...[&forms=...]`` (no Streamlit here).

The address holds what the sheets show, valid or not: each sheet's draft exactly as its form holds it
(values out of range, fields still empty, half-filled analysis blocks), so a reload, a crash or a shared
link restores the screen; ``forms`` holds the input forms chosen that the draft's fields do not tell (a
blank case shown by mass, a travel to rest to be given by distance and direction). Each part is base64url
of zlib-compressed compact JSON. One limit, :data:`MAX_LINK_CHARS`, holds for the link writer and the
link reader; a case too large for it is left out of the link (the sidebar says so beside the copy
button and offers the file). What a link holds is decoded with the same bounds as a case file (at most
:data:`crashcalc.case.MAX_CASE_BYTES` once inflated); a draft is taken as it is when its shape is one a
form can show (:func:`draft_shape_problem`), a valid case with its forms made uniform as a file's are.
"""

from __future__ import annotations

import base64
import binascii
import json
import zlib
from collections.abc import Mapping

from crashcalc import case as cs

from .workspace import SHEETS, canonical_json

#: Longest encoded case a link holds, or is read from [characters of one query parameter].
MAX_LINK_CHARS = 16_384


def encode_case(case: dict) -> str:
    """URL-safe text of a case: base64url (no padding) of zlib-compressed compact JSON."""
    raw = zlib.compress(canonical_json(case).encode("utf-8"), 9)
    return base64.urlsafe_b64encode(raw).decode("ascii").rstrip("=")


def decode_case(text: str) -> dict:
    """Inverse of :func:`encode_case`; ``ValueError`` for anything that is not an encoded case."""
    if not isinstance(text, str) or not text:
        raise ValueError("empty")
    if len(text) > MAX_LINK_CHARS:
        raise ValueError(f"{len(text):,} characters; the limit is {MAX_LINK_CHARS:,}")
    try:
        raw = base64.urlsafe_b64decode(text + "=" * (-len(text) % 4))
    except (binascii.Error, ValueError):
        raise ValueError("not base64url text") from None
    inflater = zlib.decompressobj()
    try:
        data = inflater.decompress(raw, cs.MAX_CASE_BYTES + 1)
    except zlib.error:
        raise ValueError("not zlib-compressed data") from None
    if len(data) > cs.MAX_CASE_BYTES or inflater.unconsumed_tail:
        raise ValueError(f"expands beyond the case limit of {cs.LIMIT_TEXT}")
    if not inflater.eof:
        raise ValueError("truncated")
    return cs.parse(data)


#: Top-level parts of a draft that hold objects (a form shows them as blocks of fields or grids).
_BLOCKS = ("reconstruct", "uncertainty", "ranges")


def draft_shape_problem(draft, sheet: str) -> str | None:
    """Why ``draft`` is not something the ``sheet`` form can show (None when it is): it must be an object
    of that sheet's method whose units, when given, are US or SI (every number is shown, and converted, in
    them) and whose vehicles, when given, are a list of two objects, holding nothing a case file cannot (NaN,
    an integer of thousands of digits: every run writes the draft to the address bar); any other value may be
    out of range or of the wrong type (the form marks it), the shape may not.

    >>> draft_shape_problem({"method": "pim", "vehicles": [{"mass": "heavy"}, {}]}, "pim") is None
    True
    >>> draft_shape_problem({"method": "pim", "vehicles": {"0": {}}}, "pim")
    'vehicles: must be a list of two objects (the two vehicles)'
    >>> draft_shape_problem({"method": "colm", "units": "furlongs"}, "colm")
    'units: must be US or SI; got "furlongs"'
    """
    if not isinstance(draft, dict):
        return "must be a case object"
    method = draft.get("method")
    if method != sheet:
        return f'method: the {sheet} sheet needs method "{sheet}"; got {cs.short(method)}'
    units = draft.get("units")
    if units is not None and units not in cs.UNIT_SYSTEMS:
        return f"units: must be US or SI; got {cs.short(units)}"
    vehicles = draft.get("vehicles")
    if vehicles is not None and not (isinstance(vehicles, list) and len(vehicles) == 2
                                     and all(isinstance(v, dict) for v in vehicles)):
        return "vehicles: must be a list of two objects (the two vehicles)"
    for block in _BLOCKS:
        if block in draft and not isinstance(draft[block], (dict, list)):
            return f"{block}: must be an object"
    return _unwritable(draft)


def _unwritable(value, path: str = "") -> str | None:
    """Where ``value`` holds what no case, file or link can be written with (NaN, an infinity, an integer of
    thousands of digits, text with a lone surrogate: :func:`crashcalc.case.parse` reads them, so their fields
    can say so), and what it is.

    >>> _unwritable({"vehicles": [{"weight": float("nan")}, {}]})
    'vehicles.0.weight: NaN is a value no case file or link can hold'
    >>> _unwritable({"vehicles": [{}, {}], "name": "crash " + chr(0xD800)}).startswith("name: ")
    True
    """
    if isinstance(value, dict):
        for key in value:
            try:
                key.encode("utf-8")
            except UnicodeEncodeError:
                return f"{path or 'case'}: a field name that is not valid Unicode text"
        items = value.items()
    elif isinstance(value, list):
        items = enumerate(value)
    else:
        try:
            json.dumps(value, allow_nan=False, ensure_ascii=False).encode("utf-8")
        except (TypeError, ValueError):         # a UnicodeEncodeError is a ValueError
            return f"{path or 'case'}: {cs.short(value)} is a value no case file or link can hold"
        return None
    for key, item in items:
        found = _unwritable(item, f"{path}.{key}" if path else str(key))
        if found is not None:
            return found
    return None


def cases_from_query(params: Mapping[str, str]) -> tuple[dict[str, dict], str | None, list[str]]:
    """The sheet drafts a link holds, its units and what could not be read (one message per part).

    A valid case has its vehicles' input forms made uniform (as an opened file's are); a draft with
    problems is taken exactly as it was written, for its form to show them."""
    out, errors = {}, []
    for sheet in SHEETS:
        text = params.get(sheet)
        if text is None:
            continue
        try:
            draft = decode_case(text)
        except ValueError as exc:
            errors.append(f"{sheet}: {exc}")
            continue
        problem = draft_shape_problem(draft, sheet)
        if problem is not None:
            errors.append(f"{sheet}: {problem}")
            continue
        try:
            out[sheet] = cs.normalize_forms(cs.check_sheet(draft, sheet))
        except (ValueError, TypeError, KeyError, AttributeError):
            out[sheet] = draft                   # a draft with problems: as it was on the screen
    units = params.get("units")
    if units is not None and units not in cs.UNIT_SYSTEMS:
        errors.append(f"units: must be US or SI; got {units[:20]!r}")
        units = None
    return out, units, errors


def forms_from_query(params: Mapping[str, str]) -> dict[str, dict[str, str]]:
    """The input forms a link holds (``forms``), per sheet; what is not a known kind and form is left out
    (a hand-edited link cannot choose a form that does not exist)."""
    from .workspace import FORMS

    text = params.get("forms")
    if not text:
        return {}
    try:
        data = decode_case(text)
    except ValueError:
        return {}
    out = {}
    for sheet in SHEETS:
        chosen = data.get(sheet) if isinstance(data, dict) else None
        if isinstance(chosen, dict):
            out[sheet] = {k: v for k, v in chosen.items() if k in FORMS and v in FORMS[k][2]}
    return out


def query_params_for(cases: Mapping[str, dict], units: str, forms: Mapping[str, dict] | None = None
                     ) -> tuple[dict[str, str], list[str]]:
    """The query parameters of a link to these sheet drafts (and the input forms their fields do not
    tell, ``forms``), and the sheets left out as too large."""
    params, too_large = {"units": units}, []
    for sheet in SHEETS:
        if sheet in cases:
            text = encode_case(cases[sheet])
            if len(text) > MAX_LINK_CHARS:
                too_large.append(sheet)
            else:
                params[sheet] = text
    chosen = {s: f for s, f in (forms or {}).items() if f and s in params}
    if chosen:
        params["forms"] = encode_case(chosen)
    return params, too_large
