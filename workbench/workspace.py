"""The workbench's session model, in plain Python (no Streamlit): named cases, the one writer of inputs.

A :class:`Workspace` holds a library of named cases (:class:`Entry`), each a
*draft*: the raw case dict exactly as its form shows it, valid or not. Every
input reaches a draft through :meth:`Workspace.set_value`, called once per
change by the widget that changed; nothing else writes a field, and nothing
writes a value the user did not type (an emptied field removes the field, so
the case layer reports it as missing, or applies the field's declared default).
Whatever replaces drafts wholesale (an example, an opened file, a unit switch,
a goal seek, a change of input form) goes through :meth:`Workspace.replace` or
:meth:`Workspace.update`, which bump the entry's revision so the page knows to
reseed its widgets; a replacement keeps one level of undo.

Typed values reach a draft through :meth:`Workspace.apply_typed`, which takes each against the revision
it was typed on (:mod:`workbench.events` applies a rerun's values before its actions): a value typed on
a revision since left by a unit switch or a switch of input form is carried through the same change
(:meth:`Entry.replayed`); one whose case was replaced wholesale is kept aside
(:attr:`Workspace.unapplied`), shown beside its field with the reason, never dropped.

Which case each sheet shows is :attr:`Workspace.selected`. The checked case of
a draft (every problem found, :func:`crashcalc.case.check`) is derived on
demand and never stored.
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass, field

import numpy as np

from crashcalc import case as cs
from crashcalc.case import convert

SHEETS = ("colm", "pim")
SHEET_TITLES = {"colm": "COLM", "pim": "PIM"}

def _separation(i: int) -> tuple:
    """The separation form of COLM vehicle ``i``: how it is told, how it is converted, its forms."""
    return (lambda case: convert.separation_form(case, i),
            lambda case, form, rest="xy": convert.to_separation_form(case, i, form, rest), convert.SEPARATION_FORMS)


def _axes_form(case: dict) -> str:
    """A case file is always written in crashcalc's axes; SAE is a way of showing it (see :data:`FORMS`)."""
    return "crashcalc"


def _to_axes_form(case: dict, form: str) -> None:
    """Nothing to convert: the draft stays in crashcalc's axes, the widgets and tables convert at the boundary."""


#: The input forms a sheet offers: kind -> (function telling a case's form, function converting a case to a
#: form, the forms); a function is named in :mod:`crashcalc.case.convert` or given. The form is kept per
#: entry, so that a blank case keeps the form chosen for it. "separation.0"/"separation.1" are per COLM
#: vehicle; "object" is vehicle 2 (a vehicle or a fixed object); "axes" is how the case is shown
#: (crashcalc's axes or SAE axes: x forward, y right, angles and yaw rates clockwise), never how it is kept.
FORMS = {
    "size": ("size_form", "to_size_form", ("weight", "mass")),
    "rest": ("rest_form", "to_rest_form", ("xy", "polar")),
    "heading": ("heading_form", "to_heading_form", ("approach", "given")),
    "velocity": ("velocity_form", "to_velocity_form", ("xy", "polar")),
    "inertia": ("inertia_form", "to_inertia_form", ("inertia", "radius")),
    "ratio": ("ratio_form", "to_ratio_form", ("percent", "absolute", "friction")),
    "object": ("object_form", "to_object_form", ("vehicle", "fixed")),
    "separation.0": _separation(0),
    "separation.1": _separation(1),
    "point": ("point_form", "to_point_form", ("polar", "frame")),
    "crush": ("crush_form", "to_crush_form", ("none", "measured")),
    "axes": (_axes_form, _to_axes_form, ("crashcalc", "sae")),
}
#: Forms that are a way of showing a case, not a property of it: kept when the entry's case is replaced.
KEPT_FORMS = ("axes",)

#: What a switch of form sets aside, to restore it exactly when switching back: kind -> (the vehicle, or
#: None for both, and its fields).
ASIDE = {
    "object": (1, ("fixed", *convert.FIXED_DROPS)),
    "separation.0": (0, convert.SEPARATION_FIELDS),
    "separation.1": (1, convert.SEPARATION_FIELDS),
    "crush": (None, ("crush",)),
}


def form_functions(kind: str) -> tuple:
    """(tell, convert) functions of an input form kind (:data:`FORMS`)."""
    tell, to_form, _ = FORMS[kind]
    return tuple(getattr(convert, f) if isinstance(f, str) else f for f in (tell, to_form))


#: Significant digits kept by a unit conversion of a draft: a value converted there and back shows as
#: typed (3000 lb, not 2999.999999999999), and nothing a person typed is lost.
CONVERSION_DIGITS = 12


def canonical_json(case: dict) -> str:
    """Compact JSON of a case: its identity (the cache key of its solution). NaN is refused."""
    return json.dumps(case, separators=(",", ":"), allow_nan=False, ensure_ascii=False)


def unique_labels(labels: list[str]) -> list[str]:
    """``labels`` each made unique by a number after it (" #2", " #3", ...) when an earlier one reads the same.

    Streamlit's choice widgets send a choice back as the text they show, and read a text two options share
    as the last of them: a list of cases shown by name must name each case once (two cases named alike, the
    first one shown, and the sheet went over to the second at the next click).

    >>> unique_labels(["Twin", "Main St", "Twin", "Twin #2"])
    ['Twin', 'Main St', 'Twin #2', 'Twin #2 #2']
    """
    out, used = [], set()
    for label in labels:
        shown, n = label, 1
        while shown in used:
            n += 1
            shown = f"{label} #{n}"
        used.add(shown)
        out.append(shown)
    return out


def derive_forms(draft: dict) -> dict[str, str]:
    """The input form of each kind that a case's fields are given in (the first form when none is given)."""
    return {kind: form_functions(kind)[0](draft) for kind in FORMS}


def _rounded(value):
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    if isinstance(value, float) and value == value and abs(value) != float("inf"):
        return float(f"{value:.{CONVERSION_DIGITS}g}")
    return value


#: Revisions of an entry whose draft and cause are kept, so that a value typed on one of them can be
#: carried to the current revision (:meth:`Entry.replayed`).
KEPT_REVISIONS = 6


class Unreplayable(ValueError):
    """A typed value cannot be carried to its case's current revision (the case was replaced since)."""


@dataclass(frozen=True)
class Unapplied:
    """A typed value that could not be applied: what was typed (in ``units``), why, and where."""

    entry_id: str
    path: str
    value: object
    units: str
    reason: str


@dataclass
class Entry:
    """One named case of the library: its draft, its input forms, the draft as last opened (to tell an
    edit) and a revision (bumped whenever the draft is replaced rather than edited field by field).

    ``causes`` says what made each recent revision (("units", system, US size form), ("form", kind,
    form, forms before), or a change that cannot be replayed: ("replace", what)); ``past`` holds the
    draft as it stood when each recent revision ended."""

    id: str
    draft: dict
    base: str = ""
    revision: int = 0
    forms: dict = field(default_factory=dict)
    us_size: str = "weight"          # weight or mass: the form to restore when SI goes back to US
    aside: dict = field(default_factory=dict)   # kind -> what its last switch of form replaced (ASIDE)
    causes: dict = field(default_factory=dict)  # revision -> what made it
    past: dict = field(default_factory=dict)    # revision -> the draft when it ended

    @property
    def name(self) -> str:
        name = self.draft.get("name")
        return name if isinstance(name, str) and name.strip() else "Untitled case"

    @property
    def method(self) -> str:
        return self.draft.get("method") or ""

    @property
    def units(self) -> str:
        return self.draft.get("units") or cs.DEFAULT_UNITS

    @property
    def edited(self) -> bool:
        return canonical_json(self.draft) != self.base

    def set_draft(self, draft: dict, forms: dict | None = None, opened: bool = False,
                  cause: tuple = ("replace", "a new case")) -> None:
        """A new draft (and input forms: those of the draft's fields when not given); ``opened``: it is
        the case as opened, so no edit yet; ``cause``: what replaced the draft (see the class)."""
        kept = {k: self.forms[k] for k in KEPT_FORMS if k in self.forms}
        self.past[self.revision] = self.draft
        self.causes[self.revision + 1] = cause
        for old in [r for r in self.past if r <= self.revision - KEPT_REVISIONS]:
            del self.past[old]
        for old in [r for r in self.causes if r <= self.revision - KEPT_REVISIONS]:
            del self.causes[old]
        self.draft = draft
        self.forms = dict(forms) if forms is not None else {**derive_forms(draft), **kept}
        if opened:
            self.aside = {}
        if self.units == "SI":
            self.forms["size"] = "mass"
        elif opened:
            self.us_size = self.forms["size"]
        if opened:
            self.base = canonical_json(draft)
        self.revision += 1

    def conversion(self, units: str, strict: bool = True) -> tuple[str, dict, dict]:
        """What :meth:`convert` writes for ``units``, the entry unchanged: (US size form, draft, draft as
        opened). ``ValueError`` naming the field when the case cannot be written in ``units``
        (:func:`converted_units`; not ``strict``: such a value becomes a text saying so)."""
        us_size = self.forms.get("size", "weight") if units == "SI" else self.us_size
        draft, base = (converted_units(d, units, us_size, strict) for d in (self.draft, json.loads(self.base)))
        return us_size, draft, base

    def convert(self, units: str, conversion: tuple | None = None, strict: bool = True) -> None:
        """The draft (and the draft as opened) in ``units``; a US case given by mass comes back by mass.
        ``conversion``: :meth:`conversion` computed already. ``ValueError`` (the entry unchanged) when the case
        cannot be written in ``units``."""
        if self.units == units:
            return
        self.us_size, draft, base = conversion or self.conversion(units, strict)
        unedited = not self.edited
        self.aside = {}                   # what was set aside is in the other units
        self.set_draft(draft, {**self.forms, "size": "mass" if units == "SI" else self.us_size},
                       cause=("units", units, self.us_size))
        self.base = canonical_json(draft if unedited else base)

    def replayed(self, revision: int, path: str, value) -> list[tuple[str, object]]:
        """The fields a value typed at ``path`` on ``revision`` changes in the current draft: the value
        set in the draft as it stood then, carried through every change since (unit switches, switches
        of input form), and compared with the same draft carried without it. :class:`Unreplayable`
        saying why when a change since cannot be replayed (the case was replaced)."""
        if revision not in self.past or any(r not in self.causes for r in range(revision + 1, self.revision + 1)):
            raise Unreplayable("it was typed on a version of the case that is no longer kept")
        without = copy.deepcopy(self.past[revision])
        typed = copy.deepcopy(without)
        set_path(typed, path, value)
        for r in range(revision + 1, self.revision + 1):
            cause = self.causes[r]
            if cause[0] == "units":
                try:
                    without, typed = (converted_units(d, cause[1], cause[2]) for d in (without, typed))
                except ValueError as exc:
                    raise Unreplayable(f"it cannot be written in {cause[1]} units ({exc})") from None
            elif cause[0] == "same":
                continue
            elif cause[0] == "form":
                _, kind, form, forms = cause
                try:
                    without, typed = (converted(d, kind, form, forms)[0] for d in (without, typed))
                except ValueError:
                    raise Unreplayable("its input form was switched since") from None
            else:
                raise Unreplayable(f"the case was replaced since ({cause[1]})")
        return differences(without, typed)


def converted_units(draft: dict, units: str, us_size: str = "weight", strict: bool = True) -> dict:
    """A draft in ``units`` as a switch of units writes it: converted with pint, a US case given by mass
    (``us_size``) back by mass, every number to :data:`CONVERSION_DIGITS` significant digits.

    ``strict`` (a switch the user asks for): ``ValueError`` naming the field when the switch would lose a
    number: one too large for ``units`` (it would be infinite), or weights and masses converted through a g
    that is zero or not a number. Not ``strict`` (a hand-edited link whose cases are in other units than its
    own): such a number becomes a text that says so, for its field to name. Either way, what no conversion
    can read (an integer too large for a float, a gravity given as text where no weight or mass depends on
    it) is kept as it was typed, for its field to name it.

    >>> converted_units({"units": "SI", "vehicles": [{"mass": 1e308}, {}]}, "US")
    Traceback (most recent call last):
    ...
    ValueError: vehicles.0.mass = 1e+308 is too large to write in US units (it would be infinite)
    >>> converted_units({"method": "colm", "units": "US", "g": "x", "vehicles": [{"rest": [10 ** 400, 1.0]}, {}]},
    ...                 "SI")["vehicles"][0]["rest"] == [10 ** 400, 0.3048]
    True
    >>> converted_units({"method": "colm", "units": "SI", "vehicles": [{"rest": [1e308, 1.0]}, {}]},
    ...                 "US", strict=False)["vehicles"][0]["rest"]
    ['1e+308 in SI units: too large to write in US units', 3.28083989501]
    """
    if strict:
        _check_gravity(draft, f"to {units} units")
    aside = _unconvertible(draft)
    clean = copy.deepcopy(draft)
    for path, _ in aside:
        set_path(clean, path, None)
    with np.errstate(over="ignore"):
        out = cs.convert_case(clean, units)
    if units == "US" and us_size == "mass":
        convert.to_size_form(out, "mass")
    out = _rounded(out)
    if strict:
        _check_finite(clean, out, f"in {units} units")
    for path in _overflowed(out):
        typed = get_value(draft, path)
        typed = f"{typed:g} in {draft.get('units') or cs.DEFAULT_UNITS} units: " if cs.is_number(typed) else ""
        set_path(out, path, f"{typed}too large to write in {units} units")
    for path, value in aside:
        set_path(out, path, value)
    return out


#: The fields a unit switch converts through g (a US weight is an SI mass).
_SIZES = ("weight", "mass")


def _holds_size(draft: dict) -> bool:
    """Whether a unit switch of ``draft`` converts a weight or a mass: a vehicle's, or a block's range of one."""
    vehicles = draft.get("vehicles")
    for veh in vehicles if isinstance(vehicles, list) else []:
        if isinstance(veh, dict) and any(cs.is_number(veh.get(k)) for k in _SIZES):
            return True
    for block, key in (("reconstruct", "unknowns"), ("uncertainty", "inputs")):
        records = draft.get(block).get(key) if isinstance(draft.get(block), dict) else None
        for rec in records if isinstance(records, list) else []:
            if isinstance(rec, dict) and isinstance(rec.get("path"), str) and rec["path"].rsplit(".", 1)[-1] in _SIZES:
                return True
    return False


def _check_gravity(draft: dict, what: str) -> None:
    """``ValueError`` when the draft's weights or masses would be converted (``what``) through a g that is zero
    or not a number (a mass m g with g = 0 is a weight of 0: the mass would be lost)."""
    g = draft.get("g")
    if g is not None and _holds_size(draft) and not (cs.is_number(g) and g != 0 and math.isfinite(g)):
        shown = f"{g:g}" if cs.is_number(g) else repr(g)
        raise ValueError(f"g = {shown}: the vehicles' weights and masses cannot be converted {what} with it; enter g "
                         "(or empty it: standard gravity) first")


def _nonfinite(value, path: str = "") -> list[str]:
    """The paths of the infinite and NaN numbers in ``value`` (a draft, or part of one)."""
    if isinstance(value, dict):
        return [p for k, v in value.items() for p in _nonfinite(v, f"{path}.{k}" if path else str(k))]
    if isinstance(value, list):
        return [p for k, v in enumerate(value) for p in _nonfinite(v, f"{path}.{k}")]
    return [path] if isinstance(value, float) and not math.isfinite(value) else []


def _check_finite(before: dict, after: dict, what: str) -> None:
    """``ValueError`` naming the field of ``before`` that a conversion to ``after`` made infinite (a draft holding
    one cannot be written as JSON: not in the link, not in a file)."""
    new = [p for p in _nonfinite(after) if p not in set(_nonfinite(before))]
    if not new:
        return
    path = new[0]
    if get_value(before, path) is None:           # a US weight from an SI mass, a mass from a weight
        head, _, last = path.rpartition(".")
        other = {"weight": "mass", "mass": "weight"}.get(last)
        if other and get_value(before, f"{head}.{other}") is not None:
            path = f"{head}.{other}"
    value = get_value(before, path)
    shown = f" = {value:.6g}" if cs.is_number(value) else ""
    raise ValueError(f"{path}{shown} is too large to write {what} (it would be infinite)")


def _overflowed(value, path: str = "") -> list[str]:
    """The paths of the infinities a conversion made of numbers too large for its units."""
    if isinstance(value, dict):
        return [p for k, v in value.items() for p in _overflowed(v, f"{path}.{k}" if path else str(k))]
    if isinstance(value, list):
        return [p for k, v in enumerate(value) for p in _overflowed(v, f"{path}.{k}")]
    return [path] if isinstance(value, float) and value in (float("inf"), -float("inf")) else []


def _unconvertible(value, path: str = "") -> list[tuple[str, object]]:
    """(path, value) of each number no float holds in ``value``, and of a gravity that is no number."""
    if isinstance(value, dict):
        out = [("g", value["g"])] if not path and value.get("g") is not None and not cs.is_number(value["g"]) \
            else []
        return out + [found for k, v in value.items() if isinstance(k, str) and "." not in k
                      for found in _unconvertible(v, f"{path}.{k}" if path else k)]
    if isinstance(value, list):
        return [found for k, v in enumerate(value) for found in _unconvertible(v, f"{path}.{k}")] if path else []
    if cs.is_number(value) and isinstance(value, int):
        try:
            float(value)
        except OverflowError:
            return [(path, value)]
    return []


def get_value(draft: dict, path: str):
    """The draft's value at ``path`` (None when it is not given, or the draft has no such place)."""
    try:
        return cs.get_path(draft, path)
    except (KeyError, IndexError, TypeError, ValueError):
        return None


def set_path(draft: dict, path: str, value) -> None:
    """``value`` at ``path`` of ``draft`` (see :meth:`Workspace.set_value`); ``ValueError`` naming the
    part of the path the draft has no place for.

    >>> d = {"vehicles": [{}, {}]}
    >>> set_path(d, "vehicles.1.velocity.0", 3.0); d["vehicles"][1]
    {'velocity': [3.0, None]}
    >>> set_path(d, "vehicles.1.velocity.0", None); d["vehicles"][1]
    {}
    >>> set_path({"vehicles": "x"}, "vehicles.0.weight", 1.0)
    Traceback (most recent call last):
    ...
    ValueError: vehicles: the case holds no list or object here to write vehicles.0.weight into
    """
    parts = path.split(".")
    cur = draft
    for k, part in enumerate(parts[:-1]):
        where = ".".join(parts[:k + 1])
        if isinstance(cur, list):
            if not part.isdigit() or int(part) >= len(cur):
                raise ValueError(f"{where}: the case has no such item to write {path} into")
            nxt = cur[int(part)]
        elif isinstance(cur, dict):
            nxt = cur.get(part)
        else:
            raise ValueError(f"{'.'.join(parts[:k]) or 'case'}: the case holds no list or object here to "
                             f"write {path} into")
        if nxt is None:                      # a vector not given yet: [x, y] with the other part empty
            nxt = [None, None] if k == len(parts) - 2 and parts[-1] in ("0", "1") else \
                [{}, {}] if where == "vehicles" else {}
            if isinstance(cur, list):
                cur[int(part)] = nxt
            else:
                cur[part] = nxt
        elif not isinstance(nxt, (list, dict)):
            raise ValueError(f"{where}: the case holds no list or object here to write {path} into")
        cur = nxt
    last = parts[-1]
    if isinstance(cur, list):
        if not last.isdigit() or int(last) >= len(cur):
            raise ValueError(f"{path}: the case has no such item")
        cur[int(last)] = value
        if all(v is None for v in cur) and len(parts) >= 2:      # both parts emptied: the vector is not given
            parent = draft
            for part in parts[:-2]:
                parent = parent[int(part)] if isinstance(parent, list) else parent[part]
            if isinstance(parent, dict):
                parent.pop(parts[-2], None)
    elif value is None:
        cur.pop(last, None)
    else:
        cur[last] = value


def differences(before, after, path: str = "") -> list[tuple[str, object]]:
    """(path, value) of every place where ``after`` differs from ``before``: objects and lists of equal
    length compared item by item, anything else as a whole (None: removed).

    >>> differences({"a": 1, "v": [{"m": 2}, {}]}, {"a": 1, "v": [{"m": 3}, {"w": 1}], "b": 0})
    [('v.0.m', 3), ('v.1.w', 1), ('b', 0)]
    """
    if isinstance(before, dict) and isinstance(after, dict):
        out = []
        for k in [*before, *(k for k in after if k not in before)]:
            out += differences(before.get(k), after.get(k), f"{path}.{k}" if path else str(k))
        return out
    if before is None and isinstance(after, list) and len(after) == 2 and path \
            and not any(isinstance(v, (dict, list)) for v in after):
        return [(f"{path}.{k}", v) for k, v in enumerate(after) if v is not None]   # a vector's given parts
    if isinstance(before, list) and isinstance(after, list) and len(before) == len(after) and path:
        out = []
        for k, (b, a) in enumerate(zip(before, after)):
            out += differences(b, a, f"{path}.{k}")
        return out
    return [] if before == after else [(path, after)]


@dataclass
class Snapshot:
    """What one undo restores: every entry, the selection and the units, and what replaced them; ``made``: the
    ids of the entries right after the replacement (an entry that is none of them, nor of ``entries``, was added
    since: an undo keeps it)."""

    entries: list
    selected: dict
    units: str
    what: str
    made: frozenset = frozenset()


@dataclass
class Workspace:
    """The session's cases (see the module docstring)."""

    entries: list[Entry] = field(default_factory=list)
    selected: dict[str, str] = field(default_factory=dict)
    units: str = cs.DEFAULT_UNITS
    undo_snapshot: Snapshot | None = None
    next_id: int = 1
    unapplied: dict = field(default_factory=dict)     # (entry id, path) -> Unapplied

    # ------------------------------------------------------------ building --

    @classmethod
    def from_sheets(cls, cases: dict[str, dict], units: str | None = None) -> "Workspace":
        """A workspace with one entry per sheet case (``{"colm": case, "pim": case}``), in ``units``
        (default: the units of the first case)."""
        ws = cls()
        for sheet in SHEETS:
            if sheet in cases:
                ws.selected[sheet] = ws.add(cases[sheet]).id
        ws.units = units or next(iter(cases.values())).get("units") or cs.DEFAULT_UNITS
        for e in ws.entries:            # a link's cases: a value the units cannot hold is marked, not refused
            e.convert(ws.units, strict=False)
        return ws

    def add(self, draft: dict) -> Entry:
        """A new entry holding a copy of ``draft`` (as opened: not edited)."""
        entry = Entry(f"c{self.next_id}", {})
        entry.set_draft(copy.deepcopy(draft), opened=True)
        self.next_id += 1
        self.entries.append(entry)
        return entry

    # ------------------------------------------------------------ reading --

    def entry(self, key: str) -> Entry:
        """The entry with id ``key``, or the one a sheet ("colm", "pim") shows."""
        key = self.selected.get(key, key)
        for e in self.entries:
            if e.id == key:
                return e
        raise KeyError(key)

    def draft(self, sheet: str) -> dict:
        return self.entry(sheet).draft

    def sheet_cases(self) -> dict[str, dict]:
        return {sheet: self.entry(sheet).draft for sheet in SHEETS if sheet in self.selected}

    @property
    def edited(self) -> bool:
        """True when a case a sheet shows differs from the case as it was opened."""
        return any(self.entry(s).edited for s in SHEETS if s in self.selected)

    # ------------------------------------------------------------ writing --

    def set_value(self, entry_id: str, path: str, value) -> None:
        """The one writer of a field: ``value`` at ``path`` of the entry's draft; None removes the field
        (an emptied input: the case layer then reports it missing, or uses the field's default).
        ``ValueError`` when the draft's shape has no place for the path (a hand-edited link's vehicles
        that are not a list, say)."""
        set_path(self.entry(entry_id).draft, path, value)

    def apply_typed(self, entry_id: str, revision: int, path: str, value, widget: str = "") -> str | None:
        """A value typed into a field of entry ``entry_id`` showing revision ``revision``: written where it
        belongs now (:meth:`Entry.replayed` when the revision is not the current one), or kept aside in
        :attr:`unapplied` with the reason. Returns a message for the user when the value's case is gone, or the
        value is none a case can hold (NaN, an infinity: not written, so every file and link stays writable)."""
        try:
            entry = self.entry(entry_id)
        except KeyError:
            return (f"A value typed into a case that was deleted meanwhile was not applied ({path} = "
                    f"{value!r}).")
        try:
            canonical_json(value)
        except (TypeError, ValueError):         # NaN, an infinity, bytes: no case file or link could hold it
            return (f"The value typed at {path} was not applied: {repr(value)[:40]} is not a number or text a "
                    "case can hold.")
        try:
            changes = [(path, value)] if entry.revision == revision else entry.replayed(revision, path, value)
        except Unreplayable as exc:
            self.unapplied[(entry_id, path)] = Unapplied(entry_id, path, value, self._units_at(entry, revision),
                                                        str(exc))
            return None
        try:
            for p, v in changes:
                if v != get_value(entry.draft, p):
                    set_path(entry.draft, p, v)
                block = p.rsplit(".", 1)[0] if "." in p else ""
                if v is None and block and "." not in block and entry.draft.get(block) == {}:
                    del entry.draft[block]            # an emptied block: the case has none
        except ValueError as exc:
            self.unapplied[(entry_id, path)] = Unapplied(entry_id, path, value, entry.units, str(exc))
            return None
        self.unapplied.pop((entry_id, path), None)
        return None

    @staticmethod
    def _units_at(entry: Entry, revision: int) -> str:
        past = entry.past.get(revision)
        return (past.get("units") if isinstance(past, dict) else None) or entry.units

    def apply_kept(self, entry_id: str, path: str) -> None:
        """Apply a value kept aside (:attr:`unapplied`) to its case as it is now, converted from the units it
        was typed in when they are not the case's."""
        kept = self.unapplied.pop((entry_id, path), None)
        if kept is None:
            return
        entry = self.entry(entry_id)
        changes = [(path, kept.value)]
        if kept.units != entry.units:
            blank = {"method": entry.method, "units": kept.units, "vehicles": [{}, {}]}
            typed = copy.deepcopy(blank)
            set_path(typed, path, kept.value)
            changes = differences(converted_units(blank, entry.units, entry.us_size, strict=False),
                                  converted_units(typed, entry.units, entry.us_size, strict=False))
        for p, v in changes:
            set_path(entry.draft, p, v)

    def dismiss(self, entry_id: str, path: str) -> None:
        """Forget a value kept aside (the user chose not to apply it)."""
        self.unapplied.pop((entry_id, path), None)

    def update(self, entry_id: str, draft: dict, forms: dict | None = None,
               cause: tuple = ("replace", "a change of the whole case")) -> None:
        """Replace one entry's draft by a converted form of itself (a change of input form, a goal
        seek's answer): not an undoable replacement, but the widgets reseed. ``cause``: see :class:`Entry`."""
        entry = self.entry(entry_id)
        entry.set_draft(copy.deepcopy(draft), forms if forms is not None else entry.forms, cause=cause)

    def switch_form(self, entry_id: str, kind: str, form: str, solved=None) -> str:
        """Show an entry's case in another input form (:func:`converted`). Returns what is left to enter ("" when
        every number carried over); ``ValueError`` saying what stops the switch (the case unchanged).

        For the kinds of :data:`ASIDE`, the fields a switch replaces are kept in the entry: as long as the
        user edits none of that kind's fields, every later switch starts from them (so a separation speed
        switched to segments, then to a travel to rest, then back, is the speed typed; a travel to rest
        switched to a speed and then to segments becomes one segment of its own drag factor).
        """
        entry = self.entry(entry_id)
        old, aside = entry.forms.get(kind), entry.aside.get(kind)
        current = _aside_fields(entry.draft, kind) if kind in ASIDE else None
        unedited = aside is not None and current == aside["as"]
        base, forms = entry.draft, entry.forms
        if unedited:                                    # start from what the first switch replaced
            base = copy.deepcopy(entry.draft)
            _put_aside(base, kind, aside["fields"])
            forms = {**entry.forms, kind: aside["form"]}
        if unedited and aside["form"] == form:
            draft, note = base, ""
        else:
            draft, note = converted(base, kind, form, forms, solved)
        origin = aside if unedited else {"form": old, "fields": current}
        replay = ("form", kind, form, dict(entry.forms)) if not unedited else ("replace", "a switch of input form")
        self.update(entry_id, draft, {**entry.forms, kind: form}, cause=replay)
        if kind in ASIDE:
            entry.aside[kind] = {"form": origin["form"], "fields": origin["fields"], "as": _aside_fields(draft, kind)}
            removed = set(origin["fields"].get(1, {})) - {"fixed"}
            if not note and kind == "object" and form == "fixed" and removed:
                names = ", ".join(k.replace("_", " ") for k in origin["fields"][1] if k != "fixed")
                note = (f"vehicle 2's {names} were set aside (a fixed object has no mass, motion or travel, and "
                        "its width is a pole's diameter): switching back to a vehicle restores them")
        return note

    def replace(self, cases: dict[str, dict], what: str, units: str | None = None,
                forms: dict[str, dict] | None = None) -> None:
        """Put new cases on the sheets (an example, an opened file), keeping one level of undo.

        ``cases`` maps sheets to case dicts; each replaces the case that sheet
        shows, converted to the workspace's units (or to ``units``, which then
        become the workspace's: every other case is converted too).
        """
        self.undo_snapshot = Snapshot(copy.deepcopy(self.entries), dict(self.selected), self.units, what)
        target = units or self.units
        for sheet, case in cases.items():
            entry = self.entry(sheet)
            entry.set_draft(copy.deepcopy(case), forms.get(sheet) if forms else None, opened=True,
                            cause=("replace", what))
            entry.convert(target)
        self.undo_snapshot.made = frozenset(e.id for e in self.entries)
        self.convert_units(target)

    def undo(self) -> str | None:
        """Restore the cases before the last replacement, keeping the cases added since (after the restored
        ones); returns what had replaced them (None: nothing)."""
        snap = self.undo_snapshot
        if snap is None:
            return None
        revisions = {e.id: e.revision for e in self.entries}
        known = snap.made | {e.id for e in snap.entries}
        added = [e for e in self.entries if e.id not in known]
        self.entries, self.selected, self.units = snap.entries + added, snap.selected, snap.units
        for e in snap.entries:
            e.revision = max(e.revision, revisions.get(e.id, 0)) + 1
            e.past, e.causes = {}, {e.revision: ("replace", f"the undo of {snap.what}")}
        self.undo_snapshot = None
        return snap.what

    def convert_units(self, units: str) -> None:
        """Every case in ``units`` (the physics unchanged), those an undo would restore too; or, when one of
        them cannot be written in ``units``, none: ``ValueError`` naming its field."""
        snap = self.undo_snapshot
        conversions = []
        for e, kept in [(e, False) for e in self.entries] + [(e, True) for e in (snap.entries if snap else [])]:
            if e.units == units:
                continue
            try:
                conversions.append((e, e.conversion(units)))
            except ValueError as exc:       # named: the case may not be the one shown
                where = f" (one of the cases Undo restores, from before {snap.what})" if kept else ""
                raise ValueError(f"the case {e.name!r}{where}: {exc}") from None
        for e, conversion in conversions:
            e.convert(units, conversion)
        if self.undo_snapshot is not None:
            self.undo_snapshot.units = units
        self.units = units

    # ------------------------------------------------------------ the library --

    def cases_of(self, method: str) -> list[Entry]:
        """The library's cases of one sheet (method "colm" or "pim"), in library order."""
        return [e for e in self.entries if e.method == method]

    def select(self, sheet: str, entry_id: str) -> None:
        entry = self.entry(entry_id)
        if entry.method != sheet:
            raise ValueError(f"the {SHEET_TITLES.get(sheet, sheet)} sheet shows {sheet} cases; "
                             f"{entry.name!r} is a {entry.method} case")
        self.selected[sheet] = entry_id

    def new_case(self, sheet: str) -> Entry:
        """A fresh, empty case for ``sheet``: two vehicles (no fixed object), nothing entered, no analysis
        block, every input in its first form (only how the case is shown, its axes, and US weight or mass
        are kept from the case the sheet showed); added to the library and shown on the sheet."""
        old = self.entry(sheet)
        entry = self.add({"method": sheet, "units": self.units, "name": self._unique("New case"),
                          "vehicles": [{}, {}]})
        kept = {k: old.forms[k] for k in KEPT_FORMS if k in old.forms}
        entry.forms = {**derive_forms(entry.draft), **kept,
                       "size": "mass" if self.units == "SI" else old.forms.get("size", "weight")}
        entry.us_size = "weight" if self.units == "SI" else entry.forms["size"]
        self.selected[sheet] = entry.id
        return entry

    def duplicate(self, entry_id: str) -> Entry:
        """A copy of a case, named "... (copy)", placed after it and shown on its sheet."""
        src = self.entry(entry_id)
        draft = copy.deepcopy(src.draft)
        draft["name"] = self._unique(f"{src.name} (copy)")
        entry = self.add(draft)
        entry.forms, entry.us_size = dict(src.forms), src.us_size
        self.entries.remove(entry)
        self.entries.insert(self.entries.index(src) + 1, entry)
        if src.method in SHEETS:
            self.selected[src.method] = entry.id
        return entry

    def delete(self, entry_id: str) -> None:
        """Remove a case from the library; a sheet keeps at least one case (``ValueError`` for the last)."""
        entry = self.entry(entry_id)
        others = [e for e in self.cases_of(entry.method) if e.id != entry.id]
        if entry.method in SHEETS and not others:
            raise ValueError(f"{entry.name!r} is the only {SHEET_TITLES[entry.method]} case: a sheet needs one")
        self.entries.remove(entry)
        for sheet, chosen in self.selected.items():
            if chosen == entry.id:
                self.selected[sheet] = others[0].id

    def move(self, entry_id: str, step: int) -> None:
        """Move a case ``step`` places up (negative) or down the library."""
        entry = self.entry(entry_id)
        k = self.entries.index(entry)
        j = max(0, min(len(self.entries) - 1, k + step))
        self.entries.insert(j, self.entries.pop(k))

    def _unique(self, name: str) -> str:
        names = {e.name for e in self.entries}
        if name not in names:
            return name
        n = 2
        while f"{name} {n}" in names:
            n += 1
        return f"{name} {n}"

    # ------------------------------------------------------------ library files --

    def library(self) -> dict:
        """The library as one JSON-ready object (a case library file): every case, and the sheets' choice."""
        ids = [e.id for e in self.entries]
        return {"crashcalc": "library", "units": self.units,
                "selected": {sheet: ids.index(eid) for sheet, eid in self.selected.items()},
                "cases": [copy.deepcopy(e.draft) for e in self.entries]}

    def open_library(self, data: dict, what: str) -> None:
        """Replace the library by a library file's cases (validated by :func:`read_library`), undoable."""
        cases, chosen = read_library(data)
        self.undo_snapshot = Snapshot(copy.deepcopy(self.entries), dict(self.selected), self.units, what)
        self.entries = []
        for case in cases:
            self.add(case).convert(self.units)
        for sheet in SHEETS:
            of_sheet = [k for k, c in enumerate(cases) if c.get("method") == sheet]
            k = chosen.get(sheet, of_sheet[0])
            self.selected[sheet] = self.entries[k].id
        self.undo_snapshot.made = frozenset(e.id for e in self.entries)


# ------------------------------------------------------------ switching forms --

#: Per (kind, form): the field a vehicle still holding after the conversion did not convert, and what to
#: enter first.
_LEFT = {("rest", "polar"): ("rest", "both x and y"), ("rest", "xy"): ("rest_distance", "the direction"),
         ("velocity", "polar"): ("velocity", "both vx and vy"), ("velocity", "xy"): ("speed", "the direction"),
         ("inertia", "radius"): ("yaw_inertia", "the mass"), ("inertia", "inertia"): ("radius_of_gyration", "a number"),
         ("size", "mass"): ("weight", "a number"), ("size", "weight"): ("mass", "a number"),
         ("point", "polar"): ("impact_point", "both forward and left"),
         ("point", "frame"): ("impact_distance", "both d and φ")}


def converted(draft: dict, kind: str, form: str, forms: dict, solved=None) -> tuple[dict, str]:
    """A copy of ``draft`` with the fields of ``kind`` given in ``form`` (``forms``: the entry's other forms;
    ``solved``: the case's worksheet result, which the impulse ratio needs), and what is left to enter
    ("" when every number carried over). ``ValueError`` saying which field stops the conversion (a
    half-entered vector, a missing mass, an unsolved case, a number the switch would lose)."""
    if kind == "size":
        _check_gravity(draft, f"as {form}")
    out, note = _converted(draft, kind, form, forms, solved)
    _check_finite(draft, out, f"as {form}")
    return out, note


def _converted(draft: dict, kind: str, form: str, forms: dict, solved=None) -> tuple[dict, str]:
    out = copy.deepcopy(draft)
    to_form = form_functions(kind)[1]
    if kind == "ratio":
        given = any(draft.get(k) is not None for k in convert.RATIO_FIELDS.values())
        if given and solved is None:
            raise ValueError("the impulse ratio can be switched once the case is solved: fix its inputs first")
        if given:
            to_form(out, form, solved)
        return out, ""
    if kind.startswith("separation."):
        i = int(kind.split(".")[1])
        left = to_form(out, form, forms.get("rest", "xy"))
        return out, f"vehicle {i + 1}: enter {left}; switching back restores what it replaced" if left else ""
    to_form(out, form)
    left, need = _LEFT.get((kind, form), (None, None))
    also = "impact_angle" if (kind, form) == ("point", "frame") else None     # d and phi both convert or neither
    for i, veh in enumerate(out.get("vehicles") or []):
        stuck = [k for k in (left, also) if k and isinstance(veh, dict) and veh.get(k) is not None]
        if stuck:
            raise ValueError(f"vehicle {i + 1}'s {stuck[0].replace('_', ' ')} cannot be converted: enter {need} first")
    return out, ""


def _aside_fields(draft: dict, kind: str) -> dict:
    """The fields of ``kind`` (:data:`ASIDE`) the draft holds, by vehicle index (copies)."""
    which, keys = ASIDE[kind]
    vs = draft.get("vehicles") if isinstance(draft.get("vehicles"), list) else []
    idx = range(len(vs)) if which is None else [which] if which < len(vs) else []
    return {i: {k: copy.deepcopy(vs[i][k]) for k in keys if k in vs[i]} for i in idx if isinstance(vs[i], dict)}


def _put_aside(draft: dict, kind: str, fields: dict) -> None:
    """Give the draft's vehicles the fields of ``kind`` that ``fields`` holds (and no others of that kind)."""
    _, keys = ASIDE[kind]
    for i, values in fields.items():
        veh = draft["vehicles"][i]
        for k in keys:
            veh.pop(k, None)
        veh.update(copy.deepcopy(values))


LIBRARY_KEY = ("crashcalc", "library")
#: Most cases a library file holds.
MAX_LIBRARY_CASES = 200


def is_library(data) -> bool:
    return isinstance(data, dict) and data.get(LIBRARY_KEY[0]) == LIBRARY_KEY[1]


def read_library(data: dict) -> tuple[list[dict], dict[str, int]]:
    """The cases of a case library file and the index each sheet shows; ``ValueError`` naming the problem.

    Every case must be a valid colm or pim case (a compare case opens as its two sheet cases), and each
    sheet must have at least one.
    """
    known = {"crashcalc", "units", "selected", "cases"}
    for key in data:
        if key not in known:
            raise ValueError(f"{key}: unknown field of a case library; known fields are {', '.join(sorted(known))}")
    raw = data.get("cases")
    if not isinstance(raw, list) or not raw:
        raise ValueError("cases: must be a list of at least one case")
    if len(raw) > MAX_LIBRARY_CASES:
        raise ValueError(f"cases: at most {MAX_LIBRARY_CASES} cases; got {len(raw)}")
    cases = []
    for k, case in enumerate(raw):
        try:
            cases.extend(cs.split_case(case).values())
        except ValueError as exc:
            raise ValueError(f"cases.{k}: {exc}") from None
    for sheet in SHEETS:
        if not any(c.get("method") == sheet for c in cases):
            raise ValueError(f"cases: the library has no {sheet} case; each sheet needs one")
    chosen = {}
    sel = data.get("selected") or {}
    if not isinstance(sel, dict):
        raise ValueError("selected: must be an object {\"colm\": index, \"pim\": index}")
    for sheet, k in sel.items():
        if sheet not in SHEETS or not isinstance(k, int) or isinstance(k, bool) or not 0 <= k < len(cases) \
                or cases[k].get("method") != sheet:
            raise ValueError(f"selected.{sheet}: must be the index of a {sheet} case in cases; got {k!r}")
        chosen[sheet] = k
    return cases, chosen
