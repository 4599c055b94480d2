"""Input widgets bound to one field of a case's draft, each the one writer of its value.

A :class:`Form` binds the widgets of one page run to the draft a sheet shows.
Each widget is keyed ``in:{entry}:{revision}:{path}``: seeded from the draft
when its key is new, and writing its value back through its own callback
(:meth:`workbench.workspace.Workspace.set_value`) when the user changes it; no
widget is ever seeded from a default or a minimum. A replaced draft has a new
revision, so its widgets are new and seeded afresh.

No callback here changes the draft: each records the value typed (:func:`workbench.events.edit`, with
the revision it was typed on) and :func:`workbench.events.apply` applies a rerun's values, in order,
before its actions. Every field is drawn with its problems (and a value that could not be applied) in a
container of its own right under it, so the page's element tree has the same shape whatever the problems
are: a field the browser is still typing into never moves (Streamlit re-mounts an element that moves, and a
value typed into it but not yet sent is lost).

Numbers are entered without widget bounds: the case layer's validation is the
only judge, and every problem is shown beside its field (:meth:`Form.problem`)
while the results give way to the list of problems, so results on screen always
belong to the inputs on screen. A number shows with as many decimals as it was
typed with (at least the field's usual number), in scientific notation when
huge or tiny.
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Callable
from dataclasses import dataclass

import streamlit as st

from crashcalc import case as cs
from crashcalc import frames
from crashcalc.case.schema import fields_of
from crashcalc.units import label as unit_label

from . import events, navigation, session
from .text import plain
from .workspace import converted, derive_forms

#: +/- step of a number field, per unit kind and system.
STEP = {"US": {"weight": 50.0, "mass": 1.0, "length": 0.5, "speed": 1.0, "angle": 1.0, "dimensionless": 0.01,
               "inertia": 25.0, "yaw_rate": 5.0, "acceleration": 0.01, "percent": 5.0, "crush": 0.5,
               "stiffness_a": 10.0, "stiffness_b": 5.0},
        "SI": {"mass": 10.0, "length": 0.1, "speed": 0.5, "angle": 1.0, "dimensionless": 0.01,
               "inertia": 50.0, "yaw_rate": 5.0, "acceleration": 0.01, "percent": 5.0, "crush": 1.0,
               "stiffness_a": 10.0, "stiffness_b": 5.0}}
#: Decimals a number field shows at least, per unit kind.
DECIMALS = {"weight": 1, "mass": 2, "length": 2, "speed": 2, "angle": 2, "dimensionless": 4, "inertia": 1,
            "yaw_rate": 2, "acceleration": 4, "percent": 1, "crush": 1, "stiffness_a": 1, "stiffness_b": 2}
#: Most decimals shown before scientific notation takes over; the significant digits kept of a typed value.
MAX_DECIMALS, SIGNIFICANT = 10, 12


def number_format(value, kind: str) -> str:
    """The printf format a number field shows ``value`` with: every typed digit, at least the kind's usual
    decimals, scientific notation past the fixed-point range.

    >>> number_format(0.56401, "dimensionless"), number_format(2500.0, "weight"), number_format(1e308, "length")
    ('%.5f', '%.1f', '%.2e')
    >>> number_format(None, "speed"), number_format(0.1 + 0.2, "dimensionless")
    ('%.2f', '%.4f')
    """
    base = DECIMALS.get(kind, 4)
    if value is None or not math.isfinite(value) or value == 0:
        return f"%.{base}f"
    text = f"{abs(value):.{SIGNIFICANT}g}"
    if "e" in text or abs(value) >= 1e15:
        mantissa = text.split("e")[0]
        digits = len(mantissa.replace(".", "").rstrip("0")) or 1
        return f"%.{max(digits - 1, 2)}e"
    decimals = len(text.split(".")[1]) if "." in text else 0
    if decimals > MAX_DECIMALS:
        return "%.6e"
    return f"%.{max(base, decimals)}f"


def unit_text(kind: str, system: str) -> str:
    return "" if kind in ("dimensionless", "text", "choice", "bool") else unit_label(kind, system)


def spec_for(path: str) -> cs.Field:
    """The declaration of the case field at ``path``, inside a vehicle's nested blocks too
    (``vehicles.0.crush.A``, ``vehicles.1.travel.2.grade``); ``InputError`` for a path no case declares."""
    parts = path.split(".")
    if len(parts) >= 4 and parts[0] == "vehicles" and parts[1] in ("0", "1"):
        block = cs.VEHICLE_FIELDS.get(parts[2])
        if block is not None and block.kind in ("record", "records"):
            rest = parts[3:] if block.kind == "record" else parts[4:] if parts[3].isdigit() else []
            spec = fields_of(block.record).get(rest[0]) if len(rest) == 1 else None
            if spec is not None:
                return spec
    return cs.field_for(path)


def sae_value(path: str, value):
    """``value`` of the field at ``path`` changed between crashcalc's and SAE axes (its own inverse): what
    :func:`crashcalc.frames.case_from_sae` does to that field of a case (angles and yaw rates negated, the
    second component of a vector negated, every other field unchanged).

    >>> sae_value("vehicles.1.heading", 90.0), sae_value("vehicles.0.velocity.1", 15.2), sae_value("g", 32.2)
    (-90.0, -15.2, 32.2)
    """
    if not cs.is_number(value):
        return value
    parts = path.split(".")
    if parts[0] != "vehicles":
        return frames.case_from_sae({parts[0]: value}).get(parts[0]) if len(parts) == 1 else value
    if len(parts) == 4 and parts[3] in ("0", "1") and spec_for(path).vector:
        pair = [0.0, 0.0]
        pair[int(parts[3])] = value
        return frames.case_from_sae({"vehicles": [{parts[2]: pair}]})["vehicles"][0][parts[2]][int(parts[3])]
    if len(parts) != 3:
        return value                                   # the nested blocks (crush, travel) have no direction
    return frames.case_from_sae({"vehicles": [{parts[2]: value}]})["vehicles"][0][parts[2]]


def mirrored(path: str) -> bool:
    """Whether the field at ``path`` reads differently in SAE axes."""
    return sae_value(path, 1.0) != 1.0


def field_message(err: cs.InputError) -> str:
    """A field's problem worded for the form: what is wrong and the valid range, without the path."""
    msg = err.message
    if msg.startswith("missing") or "not neither" in msg or "not none of them" in msg:
        return "Required: enter a value."
    return msg[0].upper() + msg[1:] + ("" if msg.endswith(".") else ".")


class Form:
    """The inputs of the case a sheet shows, for one run of one page (see the module docstring)."""

    def __init__(self, sheet: str):
        """``sheet``: "colm" or "pim" (the case that sheet shows), or the id of a library entry."""
        self.ws = session.workspace()
        self.entry = self.ws.entry(sheet)
        self.sheet = self.entry.method
        self.page = navigation.current().url_path
        self.solution = session.solve(self.entry.draft)
        self.shown: set[str] = set()         # fields whose problems are shown beside them
        self.shown_paths: list[str] = []     # fields the form shows, in order

    @property
    def system(self) -> str:
        return self.entry.units

    @property
    def solution_gravity(self) -> float:
        """g of the case (its own, or standard gravity in its units)."""
        return cs.gravity(self.entry.draft) if cs.is_number(self.entry.draft.get("g")) else cs.gravity(
            {"units": self.system})

    @property
    def forms(self) -> dict:
        return self.entry.forms

    @property
    def sae(self) -> bool:
        """Whether the case is shown in SAE axes (x forward, y right, angles and yaw rates clockwise)."""
        return self.forms.get("axes") == "sae"

    def key(self, path: str) -> str:
        return f"in:{self.entry.id}:{self.entry.revision}:{path}"

    def raw(self, path: str):
        """The draft's value at ``path`` (None when not given), in crashcalc's axes."""
        try:
            return cs.get_path(self.entry.draft, path)
        except KeyError:
            return None

    def value(self, path: str):
        """The value at ``path`` as the form shows it: in SAE axes when the case is shown in them."""
        v = self.raw(path)
        return sae_value(path, v) if self.sae else v

    def label(self, path: str, text: str) -> str:
        """A field's label, marked "(SAE)" when the case is shown in SAE axes and the field reads differently."""
        return f"{text} (SAE)" if self.sae and mirrored(path) else text

    # ------------------------------------------------------------------ widgets --

    def number(self, path: str, label: str | None = None, *, container=None, placeholder: str | None = None):
        """A number field bound to ``path`` (label and unit from the field's declaration)."""
        spec = spec_for(path)
        self.shown_paths.append(path)
        key = self.key(path)
        if key not in st.session_state:
            v = self.value(path)
            st.session_state[key] = finite(v)
        current = st.session_state[key]
        unit = unit_text(spec.kind, self.system)
        text = self.label(path, label or spec.label)
        where = container if container is not None else st
        if placeholder is None and spec.default is not None:
            placeholder = f"{spec.default:g} if empty"
        where.number_input(f"{text} [{unit}]" if unit else text, value=None, key=key,
                           step=STEP[self.system].get(spec.kind, 1.0),
                           format=number_format(current, spec.kind), placeholder=placeholder,
                           on_change=_commit, args=(self.entry.id, self.entry.revision, path, key, self.page,
                                                    self.sae))
        self.problem(path, where, kind=spec.kind)

    def text(self, path: str, label: str, *, container=None, area: bool = False):
        """A text field (a name, the notes) bound to ``path``; emptying it removes the field."""
        key = self.key(path)
        if key not in st.session_state:
            v = self.value(path)
            st.session_state[key] = v if isinstance(v, str) else ""
        where = container if container is not None else st
        widget = where.text_area if area else where.text_input
        widget(label, key=key, on_change=_commit, args=(self.entry.id, self.entry.revision, path, key, self.page))
        self.problem(path, where, kind="text")

    def choice(self, kind: str, label: str, options: dict[str, str], help: str | None = None, container=None):
        """A choice of input form (weight or mass, x-y or polar, ...): switching converts the draft."""
        key = f"form:{self.entry.id}:{self.entry.revision}:{kind}"
        if kind not in self.forms:                  # an entry made before the kind existed: its case's own form
            self.forms[kind] = derive_forms(self.entry.draft)[kind]
        if key not in st.session_state:
            st.session_state[key] = self.forms[kind]
        where = container if container is not None else st
        where.radio(label, tuple(options), format_func=options.get, key=key, horizontal=True, help=help,
                    on_change=_switch_form, args=(self.entry.id, self.entry.revision, kind, key, self.page))
        return self.forms[kind]

    def numbers(self, path: str, label: str, *, container=None, help: str | None = None):
        """A list of numbers bound to ``path`` (a crush profile), typed as text: numbers separated by commas,
        spaces or tabs (a row pasted from a spreadsheet). Every token is written as typed (a number, or the
        text that is not one, for the case layer to name); emptying the field removes it."""
        key = self.key(path)
        self.shown_paths.append(path)
        if key not in st.session_state:
            st.session_state[key] = numbers_text(self.raw(path))
        spec = spec_for(path)
        unit = unit_text(spec.kind, self.system)
        where = container if container is not None else st
        where.text_input(f"{label} [{unit}]" if unit else label, key=key, help=help, placeholder="e.g. 10, 14, 16, 16",
                         on_change=_commit_numbers, args=(self.entry.id, self.entry.revision, path, key, self.page))
        self.problem(path, where, kind="numbers")

    def select(self, path: str, label: str, options: dict[str, str], *, container=None):
        """A choice of value (a crushed face) bound to ``path``; empty (the declared default applies) until chosen."""
        key = self.key(path)
        self.shown_paths.append(path)
        spec = spec_for(path)
        if key not in st.session_state:
            v = self.raw(path)
            st.session_state[key] = v if v in options else None
        where = container if container is not None else st
        placeholder = f"{options.get(spec.default, spec.default)} if empty" if spec.default is not None else None
        where.selectbox(label, tuple(options), format_func=options.get, key=key, index=None, placeholder=placeholder,
                        on_change=_commit, args=(self.entry.id, self.entry.revision, path, key, self.page))
        self.problem(path, where, kind="text")

    # ------------------------------------------------------------------ problems --

    def problems_at(self, path: str) -> list[cs.InputError]:
        """The problems of the field at ``path``, of what it is part of, or of its parts."""
        return [e for e in self.solution.problems
                if e.field == path or path.startswith(e.field + ".") or e.field.startswith(path + ".")]

    def problem(self, path: str, where=st, kind: str | None = None) -> None:
        """The field's problems, in red beside it (each shown once per page), and a value typed into it that
        could not be applied (with its reason and a button that applies it), all in one container: the
        field's slot keeps its place on the page whether there is anything to say or not."""
        slot = where.container()
        for err in self.problems_at(path):
            if err.field in self.shown and err.field != path:
                continue
            self.shown.add(err.field)
            slot.caption(f":red[{plain(field_message(err))}]")
        kept = self.ws.unapplied.get((self.entry.id, path))
        if kept is not None:
            unapplied_note(slot, kept, kind or spec_for(path).kind, self.page)

    def unshown(self) -> list[cs.InputError]:
        """The problems not shown beside any field of this page (fields of another form or method)."""
        return [e for e in self.solution.problems if e.field not in self.shown]


# ------------------------------------------------------------------ values kept aside --

def typed_text(value, kind: str, units: str) -> str:
    """A value kept aside as the note shows it: the number (or text) with its unit in the units typed."""
    if isinstance(value, float):
        unit = unit_text(kind, units) if kind not in ("text", "numbers") else ""
        return f"{value:.12g}" + (f" {unit}" if unit else "")
    if isinstance(value, list):
        return numbers_text(value) if all(cs.is_number(v) or isinstance(v, str) for v in value) else \
            f"{len(value)} rows"
    return "empty" if value is None else str(value)


def unapplied_note(where, kept, kind: str, page: str) -> None:
    """What was typed into a field and could not be applied: the value, why, and Apply / Dismiss."""
    text = typed_text(kept.value, kind, kept.units)
    where.caption(f":orange[You typed **{plain(text)}** here; it was not applied because {plain(kept.reason)}.]")
    a, b = where.columns(2)
    a.button(f"Apply {text}"[:60], key=f"unapplied:apply:{kept.entry_id}:{kept.path}", width="stretch",
             **events.on_click(apply_kept, kept.entry_id, kept.path, page))
    b.button("Dismiss", key=f"unapplied:dismiss:{kept.entry_id}:{kept.path}", width="stretch",
             **events.on_click(dismiss_kept, kept.entry_id, kept.path, page))


@events.handler
def apply_kept(entry_id: str, path: str, page: str) -> None:
    """Apply a typed value that was kept aside"""
    navigation.note_commit(page)
    session.workspace().apply_kept(entry_id, path)


@events.handler
def dismiss_kept(entry_id: str, path: str, page: str) -> None:
    """Forget a typed value that was kept aside"""
    navigation.note_commit(page)
    session.workspace().dismiss(entry_id, path)


# ------------------------------------------------------------------ callbacks --
#
# Each records the value typed and the revision it was typed on (workbench.events.edit); the run applies
# them, in order, before its actions. A callback may run without the user changing its widget: when a page
# is left with a value still being committed, Streamlit no longer knows the old page's widget values and
# calls every callback of that page with the value the widget shows. So a value equal to the draft's
# changes nothing (Workspace.apply_typed compares).

def _current(entry_id: str, path: str):
    try:
        return cs.get_path(session.workspace().entry(entry_id).draft, path)
    except (KeyError, IndexError, TypeError):
        return None


@events.safe
def _commit(entry_id: str, revision: int, path: str, key: str, page: str, sae: bool = False) -> None:
    """A field's value typed (None or "" removes the field); a field shown in SAE axes (``sae``) is written
    back in crashcalc's (:func:`sae_value`)."""
    navigation.note_commit(page)
    value = st.session_state.get(key)
    if isinstance(value, str):
        value = value if value.strip() else None
    if sae:
        value = sae_value(path, value)
    events.edit(entry_id, revision, path, value, key)


def numbers_text(value) -> str:
    """A list of numbers as its text field shows it ("10, 14, 16"); what is not a number shows as it is."""
    if not isinstance(value, list):
        return "" if value is None else str(value)
    return ", ".join(f"{v:.12g}" if cs.is_number(v) else str(v) for v in value)


def parse_numbers(text):
    """The list a numbers field writes: each token a number when it reads as one, else the token itself
    (the case layer then names it); None for an empty field.

    >>> parse_numbers("10, 14\t16 16"), parse_numbers(" "), parse_numbers("10, x")
    ([10.0, 14.0, 16.0, 16.0], None, [10.0, 'x'])
    """
    tokens = [t for t in re.split(r"[,;\s]+", text or "") if t]
    if not tokens:
        return None
    out = []
    for t in tokens:
        try:
            x = float(t)
        except ValueError:
            out.append(t)
            continue
        out.append(x if math.isfinite(x) else t)
    return out


@events.safe
def _commit_numbers(entry_id: str, revision: int, path: str, key: str, page: str) -> None:
    """A list of numbers typed (see :meth:`Form.numbers`), recorded as :func:`_commit` records a value."""
    navigation.note_commit(page)
    events.edit(entry_id, revision, path, parse_numbers(st.session_state.get(key)), key)


def switched(draft: dict, kind: str, form: str, solution: session.Solution | None = None, forms=None) -> dict:
    """A copy of ``draft`` with the fields of ``kind`` given in ``form`` (:func:`workbench.workspace.converted`);
    ``ValueError`` saying which field stops the conversion (a half-entered vector, a missing mass, an
    unsolved case)."""
    return converted(draft, kind, form, forms or {}, _solved(solution))[0]


def _solved(solution):
    """The worksheet result a switch of the impulse ratio's form reads (the PIM part of a compare case)."""
    if solution is None or not solution.ok:
        return None
    res = solution.result
    return res["pim"] if isinstance(res, dict) else res


@events.safe
def _switch_form(entry_id: str, revision: int, kind: str, key: str, page: str) -> None:
    navigation.note_commit(page)
    events.action(switch_form, entry_id, revision, kind, st.session_state.get(key))


@events.handler
def switch_form(entry_id: str, revision: int, kind: str, form: str) -> None:
    """Switch an input form"""
    ws = session.workspace()
    entry = ws.entry(entry_id)
    if form is None or form == entry.forms.get(kind):     # called with the form it shows: nothing to do
        return
    if entry.revision != revision:               # the case was replaced since: the choice is redrawn anew
        return
    try:
        note = ws.switch_form(entry_id, kind, form, _solved(session.solve(entry.draft)))
    except ValueError as exc:
        session.flash("error", f"The input form was not switched: {plain(exc)}.")
        ws.update(entry_id, entry.draft, cause=("same",))    # the choice shows the form the fields are in again
        return
    if note:
        session.flash("info", plain(note[0].upper() + note[1:] + "."))


# ------------------------------------------------------------------ the grid --
#
# A grid's number cells are text cells, read as numbers here. Streamlit's number cells (1.68 and 1.69) drop a
# leading decimal point as the keys arrive (".75" became 75: a hundredfold error, silent), and the first
# keys typed into a cell before its editor has loaded are lost ("0.55" became 5); a text cell keeps what
# is typed once its editor is open. A cell that does not read as a number is written as the text typed, for
# the case layer to name ("must be a number"). The grid's help says how to type into a cell.

#: What every grid's help says about typing into a cell (there is no supported way to make a Streamlit
#: grid take keys typed into a selected cell before its editor opens).
GRID_TYPING = ("Double-click a cell, or select it and press Enter, then type; Enter or Tab keeps the value. Typing "
               "straight into a selected cell can lose the first keys while its editor opens (a limitation of "
               "Streamlit's grid), so check the cell after typing. A column pasted from a spreadsheet fills its "
               "cells.")


def cell_text(value) -> str | None:
    """A number as a grid cell shows it: six significant digits (a unit switch's 1474.1752025 kg shows as
    1474.18; the case keeps every digit until the cell is typed into); text as it is.

    >>> cell_text(1474.1752025), cell_text(2500.0), cell_text(0.5640148), cell_text(-3.0e-7), cell_text(None)
    ('1474.18', '2500', '0.564015', '-3e-07', None)
    """
    if value is None:
        return None
    if cs.is_number(value):
        x = finite(value)
        return f"{x:.6g}" if x is not None else None
    return str(value)


def finite(value) -> float | None:
    """A draft's number as a field shows it: None for what is no finite float (text, NaN, an integer of
    hundreds of digits from a hand-edited link: the field shows empty, its problem beside it).

    >>> finite(2500), finite(float("nan")), finite(10 ** 400), finite("0.7"), finite(True)
    (2500.0, None, None, None, None)
    """
    if not cs.is_number(value):
        return None
    try:
        x = float(value)
    except OverflowError:
        return None
    return x if math.isfinite(x) else None


def parse_cell(value):
    """What a typed grid cell writes: a number when its text reads as one (".75", "1e3", "−2"), the text
    itself when not (the case layer names it), None when empty.

    >>> parse_cell(".75"), parse_cell(" 1e3 "), parse_cell("−2"), parse_cell("1,5"), parse_cell(" ")
    (0.75, 1000.0, -2.0, '1,5', None)
    """
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return None
    if cs.is_number(value):
        return float(value)
    text = str(value).strip().replace("−", "-")
    if not text:
        return None
    try:
        x = float(text)
    except ValueError:
        return text
    return x if math.isfinite(x) else text


def _number_column(label: str, help: str | None = None, width=None, disabled: bool | None = None):
    return st.column_config.TextColumn(label, help=" ".join(h for h in (help, GRID_TYPING) if h), width=width,
                                       alignment="right", disabled=disabled)


def grid(form: Form, key_name: str, rows: list[tuple[str, list]], columns: list[str], container=None) -> None:
    """A spreadsheet-style entry of numbers (``st.data_editor``): one row per quantity, one column per
    vehicle (or one "Value" column), each cell bound to a case path (None: a cell that quantity does not
    have for that column, shown empty and not written).

    Typed with the keyboard (arrows, Enter), a column pasted from a spreadsheet fills its cells; values
    show as typed ("plain" format); an emptied cell removes its field. Each edited cell is written once,
    through :meth:`workbench.workspace.Workspace.set_value`, and its problems are listed under the grid
    with the form's wording.
    """
    import pandas as pd

    key = form.key(f"grid:{key_name}")
    labels, paths = [], []
    for label, row_paths in rows:
        first = next(p for p in row_paths if p is not None)
        spec = spec_for(first)
        unit = unit_text(spec.kind, form.system)
        text = form.label(first, label)
        labels.append(f"{text} [{unit}]" if unit else text)
        paths.append(row_paths)
        form.shown_paths.extend(p for p in row_paths if p is not None)
    data = {}
    for j, col in enumerate(columns):
        values = []
        for row_paths in paths:
            v = form.value(row_paths[j]) if j < len(row_paths) and row_paths[j] is not None else None
            values.append(cell_text(v))
        data[col] = values
    frame = pd.DataFrame(data, index=labels, dtype="object")   # lists, not Series: nothing realigned to NaN
    where = container if container is not None else st
    where.data_editor(frame, key=key, num_rows="fixed", width="stretch",
                      column_config={"_index": st.column_config.TextColumn("Quantity", disabled=True),
                                     **{c: _number_column(c) for c in columns}},
                      on_change=_grid_commit, args=(form.entry.id, form.entry.revision, key, paths, columns,
                                                    form.page, form.sae))
    problems = []
    for label, row_paths in zip(labels, paths):
        for j, path in enumerate(row_paths):
            if path is None:
                continue
            for err in form.problems_at(path):
                if err.field in form.shown and err.field != path:
                    continue
                form.shown.add(err.field)
                problems.append(f"{label}, {columns[j]}: {field_message(err)}")
    slot = where.container()                   # the problems' place under the grid, kept when there are none
    for text in problems:
        slot.caption(f":red[{plain(text)}]")


@events.safe
def _grid_commit(entry_id: str, revision: int, key: str, paths: list[list], columns: list[str],
                 page: str, sae: bool = False) -> None:
    """The grid's cells typed, each recorded as a value of its field (a cell with no field is refused,
    with a word)."""
    navigation.note_commit(page)
    edits = (st.session_state.get(key) or {}).get("edited_rows", {})
    for row, cells in edits.items():
        for col, value in cells.items():
            if col not in columns or not str(row).isdigit() or int(row) >= len(paths):
                continue
            j = columns.index(col)
            row_paths = paths[int(row)]
            if j >= len(row_paths) or row_paths[j] is None:
                if value is not None:
                    session.flash("warning", f"{plain(col)} has no such field in its input form: that cell was "
                                             "not written (choose the form above the grid to enter it).")
                continue
            path = row_paths[j]
            value = parse_cell(value)
            if sae:
                value = sae_value(path, value)
            events.edit(entry_id, revision, path, value, key, order=1)


# ------------------------------------------------------------------ block fields and list-of-records grids --
#
# A case's optional blocks (``reconstruct``, ``uncertainty``) hold scalars that are not case fields (a
# sample size, a seed) and lists of records (unknowns, evidence, input distributions). The functions below
# bind them to widgets with the same discipline as the sheets' fields: seeded from the draft when new, each
# change written once through :meth:`workbench.workspace.Workspace.set_value`, idempotently.

def number_at(form: Form, path: str, label: str, *, kind: str = "dimensionless", whole: bool = False,
              container=None, placeholder: str | None = None, help: str | None = None) -> None:
    """A number field bound to a block path that is not a case field (``uncertainty.n``), labelled
    ``label`` with the unit of ``kind``; ``whole``: typed as a whole number (no float rounding of a seed)."""
    key = form.key(path)
    if key not in st.session_state:
        v = form.value(path)
        x = finite(v)
        st.session_state[key] = (int(v) if whole and v == int(v) else x) if x is not None else None
    unit = unit_text(kind, form.system)
    where = container if container is not None else st
    where.number_input(f"{label} [{unit}]" if unit else label, value=None, key=key, step=1 if whole else
                       STEP[form.system].get(kind, 1.0), format="%d" if whole else
                       number_format(st.session_state[key], kind), placeholder=placeholder, help=help,
                       on_change=_commit, args=(form.entry.id, form.entry.revision, path, key, form.page))
    form.problem(path, where)


def choice_at(form: Form, path: str, label: str, options: dict[str, str], default: str, *, container=None,
              help: str | None = None) -> None:
    """A radio bound to a text field of a block (``uncertainty.sampling``); the field's declared
    ``default`` is what an absent field means, so the radio shows it and writes only a change."""
    key = form.key(path)
    if key not in st.session_state:
        v = form.value(path)
        st.session_state[key] = v if v in options else default
    where = container if container is not None else st
    where.radio(label, tuple(options), format_func=options.get, key=key, horizontal=True, help=help,
                on_change=_commit_choice, args=(form.entry.id, form.entry.revision, path, key, default, form.page))
    form.problem(path, where)


def toggle_at(form: Form, path: str, label: str, default: bool, *, container=None, help: str | None = None) -> None:
    """A checkbox bound to a yes/no field of a block (``uncertainty.sample_evidence``, default ``default``)."""
    key = form.key(path)
    if key not in st.session_state:
        v = form.value(path)
        st.session_state[key] = v if isinstance(v, bool) else default
    where = container if container is not None else st
    where.checkbox(label, key=key, help=help,
                   on_change=_commit_choice, args=(form.entry.id, form.entry.revision, path, key, default, form.page))
    form.problem(path, where)


@events.safe
def _commit_choice(entry_id: str, revision: int, path: str, key: str, default, page: str) -> None:
    """A choice into the draft: the value chosen, or no field when it is the default and none was given."""
    navigation.note_commit(page)
    value = st.session_state.get(key)
    current = _current(entry_id, path)
    if value == current or (current is None and value == default):
        return
    events.edit(entry_id, revision, path, value, key)


@dataclass(frozen=True)
class Column:
    """One column of a :func:`records` grid: a field of the block's records and how a cell shows it.

    ``name`` is the record's field (dotted for a vector component: ``rest.0``); ``kind`` is "number",
    "choice" (one of ``options``, values as the case stores them, shown as ``labels`` says) or "text".
    ``read`` (record -> cell) and ``write`` (record, cell -> None, changing the record) replace the plain
    field binding for a column that stands for several fields (an evidence item's kind and vehicle);
    ``fields`` then names them, so that their problems are shown against this column.
    """

    name: str
    label: str
    kind: str = "number"
    options: tuple = ()
    labels: dict | None = None
    help: str | None = None
    read: Callable | None = None
    write: Callable | None = None
    fields: tuple = ()
    width: str | None = None

    def cell(self, record: dict):
        if self.read is not None:
            return self.read(record)
        try:
            value = cs.get_path(record, self.name)
        except KeyError:
            return None
        if self.kind == "number":
            return cell_text(value) if cs.is_number(value) or isinstance(value, str) else None
        return value if isinstance(value, str) else None

    def put(self, record: dict, value) -> None:
        """Write one cell into ``record`` (an emptied cell removes the field; a number cell's text is read as
        a number, :func:`parse_cell`)."""
        if self.kind == "number":
            value = parse_cell(value)
        elif isinstance(value, str):
            value = value if value.strip() else None
        if self.write is not None:
            self.write(record, value)
            return
        head, _, part = self.name.partition(".")
        if not part:
            if value is None:
                record.pop(head, None)
            else:
                record[head] = value
            return
        vec = record.get(head)
        vec = list(vec) if isinstance(vec, list) and len(vec) == 2 else [None, None]
        vec[int(part)] = value
        if all(v is None for v in vec):
            record.pop(head, None)
        else:
            record[head] = vec

    def owns(self, field: str) -> bool:
        """Whether a problem of the record's field ``field`` belongs to this column."""
        head = self.name.partition(".")[0]
        return field in self.fields or field == self.name or field == head


def _records_of(form: Form, path: str) -> list[dict]:
    value = form.value(path)
    return [copy.deepcopy(r) if isinstance(r, dict) else {} for r in value] if isinstance(value, list) else []


#: Widths of a records grid's columns [px], by the size a :class:`Column` asks for (a number column: "small").
#: Fixed widths keep a grid's layout the same whatever its cells hold, and say where each cell is.
CELL_WIDTHS = {"small": 112, "medium": 220, "large": 320}


def cell_width(col: Column) -> int:
    """The width [px] of a records grid's column."""
    return CELL_WIDTHS[col.width or ("small" if col.kind == "number" else "medium")]


def _column_config(col: Column):
    width = cell_width(col)
    if col.kind == "number":     # a text cell read as a number (see the grid's notes above)
        return _number_column(col.label, col.help, width)
    if col.kind == "choice":
        labels = col.labels or {}
        return st.column_config.SelectboxColumn(col.label, options=list(col.options), help=col.help,
                                                format_func=lambda v: labels.get(v, "" if v is None else str(v)),
                                                width=width)
    return st.column_config.TextColumn(col.label, help=col.help, width=width)


def records(form: Form, path: str, columns: list[Column], *, container=None, height: int | str = "auto") -> None:
    """A grid (``st.data_editor``) whose rows are the records of the list at ``path`` (a block's unknowns,
    its evidence, its input distributions): cells typed, rows added and deleted.

    The grid is seeded with the draft's records when its widget is new (the entry's revision is part of its
    key; a grid whose page was left is new when the page is shown again) and shows those records plus the
    edits Streamlit keeps for it; each change records the whole list once (:func:`workbench.events.edit`),
    and nothing when the draft already holds it. An emptied list removes the field (and an emptied block
    the block). The problems of the records are listed under the grid, by row and column, in a container of
    their own.
    """
    import pandas as pd

    key = form.key(f"records:{path}")
    seeded = f"_seed:{key}"
    if seeded not in st.session_state or key not in st.session_state:
        # A grid's edits live in its widget, relative to the records and columns it was first drawn with: the
        # widget must stay the same widget while it is being typed into (a new one would lose what is being
        # typed), so both are kept with it. A widget Streamlit forgot (its page was left) is drawn anew, from
        # the draft as it is now, with the columns as they are now.
        st.session_state[seeded] = (_records_of(form, path), list(columns))
    base, columns = st.session_state[seeded]
    data = {}
    for col in columns:
        cells = [col.cell(r) for r in base]
        data[col.name] = pd.Series(cells, dtype="object")
    where = container if container is not None else st
    where.data_editor(pd.DataFrame(data), key=key, num_rows="dynamic", hide_index=True, width="content",
                      height=height, placeholder="", column_config={c.name: _column_config(c) for c in columns},
                      on_change=_records_commit, args=(form.entry.id, form.entry.revision, key, path, columns,
                                                       form.page))
    slot = where.container()                   # the problems' place under the grid, kept when there are none
    for text in record_problems(form, path, columns):
        slot.caption(f":red[{plain(text)}]")


def record_problems(form: Form, path: str, columns: list[Column]) -> list[str]:
    """The problems of the list at ``path`` worded for its grid ("Row 2, Standard deviation: ..."), each
    marked as shown."""
    out = []
    for err in form.problems_at(path):
        if err.field in form.shown:
            continue
        form.shown.add(err.field)
        if not err.field.startswith(path + "."):
            out.append(str(err) if err.field != path else field_message(err))
            continue
        row, _, field = err.field[len(path) + 1:].partition(".")
        if not row.isdigit():
            out.append(field_message(err))
            continue
        col = next((c for c in columns if field and (c.owns(field) or c.owns(field.split(".")[0]))), None)
        where = f"Row {int(row) + 1}" + (f", {col.label}" if col is not None else f", {field}" if field else "")
        out.append(f"{where}: {field_message(err)}")
    return out


def applied(base: list[dict], state: dict, columns: list[Column]) -> list[dict]:
    """The records a grid shows: ``base`` with the grid's edits (Streamlit's ``edited_rows``, ``added_rows``
    and ``deleted_rows``, by row position in ``base``) applied, in order."""
    by_name = {c.name: c for c in columns}
    edited = {int(k): v for k, v in (state.get("edited_rows") or {}).items()}
    deleted = {int(k) for k in state.get("deleted_rows") or ()}
    out = []
    for k, rec in enumerate(base):
        if k in deleted:
            continue
        rec = copy.deepcopy(rec)
        for name, value in (edited.get(k) or {}).items():
            if name in by_name:
                by_name[name].put(rec, value)
        out.append(rec)
    for row in state.get("added_rows") or ():
        rec = {}
        for name, value in row.items():
            if name in by_name:
                by_name[name].put(rec, value)
        out.append(rec)
    return out


@events.safe
def _records_commit(entry_id: str, revision: int, key: str, path: str, columns: list[Column], page: str) -> None:
    """The grid's records as they now stand (its seed with every edit the grid holds), recorded as the
    list's value; an emptied list removes the field (and :meth:`Workspace.apply_typed` an emptied block)."""
    navigation.note_commit(page)
    base = st.session_state.get(f"_seed:{key}", ([], columns))[0]
    rows = applied(base, st.session_state.get(key) or {}, columns)
    current = _current(entry_id, path)
    if rows == (current if isinstance(current, list) else []):
        return
    events.edit(entry_id, revision, path, rows or None, key, order=1)


# ------------------------------------------------------------------ travel segments --

#: The columns of a travel-segment table: (field of a segment, header, what it means).
SEGMENT_COLUMNS = (("distance", "Distance", "length of the stretch"),
                   ("drag_factor", "Drag factor f", "of the surface (locked wheels, level)"),
                   ("grade", "Grade", "rise/run, positive uphill in the direction of travel"),
                   ("braking", "Braking", "share of the drag factor the tires develop (1: all wheels locked)"))
#: Widths of the segment table's columns [px]: the index first; all fit a vehicle's column of the form.
SEGMENT_WIDTHS = {"_index": 72, "distance": 130, "drag_factor": 100, "grade": 76, "braking": 76}


def segments(form: Form, vehicle: int, container=None) -> None:
    """Vehicle ``vehicle``'s travel from separation to rest as segments, in the order driven: a table with a
    row per segment (distance, drag factor, grade, braking share) and one empty row to add the next.

    The whole list is written at once (``vehicles.i.travel``); rows after the last filled one are left out,
    an emptied row in between stays as an empty segment (the case layer names what it lacks), and an empty
    table removes the field. Rows keep their places, so the table's edits apply idempotently. The table
    always has :data:`SEGMENT_ROWS` rows (about five in view, the rest a scroll away): a table that grew a
    row as one was filled would be a new widget, and what was being typed into its next cell would be lost.
    """
    import pandas as pd

    path = f"vehicles.{vehicle}.travel"
    form.shown_paths.extend(f"{path}.0.{name}" for name, _, _ in SEGMENT_COLUMNS)
    current = form.raw(path)
    given = current if isinstance(current, list) else []
    n = SEGMENT_ROWS
    key = form.key(f"segments:{vehicle}")
    unit = unit_text("length", form.system)
    data = {}
    for name, _, _ in SEGMENT_COLUMNS:
        col = [cell_text(seg.get(name)) if isinstance(seg, dict) else None for seg in given[:n]]
        data[name] = col + [None] * (n - len(col))
    frame = pd.DataFrame(data, index=[str(k + 1) for k in range(n)], dtype="object")
    config = {"_index": st.column_config.TextColumn("Segment", disabled=True, width=SEGMENT_WIDTHS["_index"],
                                                    help="In the order driven, from separation to rest")}
    for name, header, meaning in SEGMENT_COLUMNS:
        default = spec_for(f"{path}.0.{name}").default
        config[name] = _number_column(
            f"{header} [{unit}]" if name == "distance" else header, width=SEGMENT_WIDTHS[name],
            help=meaning[0].upper() + meaning[1:] + (f"; empty: {default:g}." if default is not None else "."))
    where = container if container is not None else st
    where.data_editor(frame, key=key, num_rows="fixed", width="stretch", column_config=config,
                      height=SEGMENT_HEIGHT,
                      on_change=_segments_commit, args=(form.entry.id, form.entry.revision, key, vehicle, n,
                                                        form.page))
    headers = {name: header for name, header, _ in SEGMENT_COLUMNS}
    slot = where.container()                   # the problems' place under the table, kept when there are none
    for err in form.problems_at(path):
        if err.field in form.shown:
            continue
        form.shown.add(err.field)
        rest = err.field[len(path) + 1:].split(".") if err.field != path else []
        at = f"Segment {int(rest[0]) + 1}, {headers.get(rest[1], rest[1])}: " if len(rest) == 2 else \
            f"Segment {int(rest[0]) + 1}: " if len(rest) == 1 and rest[0].isdigit() else ""
        slot.caption(f":red[{plain(at + field_message(err))}]")


#: Rows of a segment table (the case layer takes at most 10 segments), and its height [px]: the header and
#: about five rows in view.
SEGMENT_ROWS = 10
SEGMENT_HEIGHT = 35 * 6 + 3


def segment_list(before: list, edits: dict, rows: int) -> list | None:
    """The segments a table of ``rows`` rows holds after ``edits`` (``edited_rows`` of ``st.data_editor``)
    to the segments ``before``: rows after the last filled one left out; None when every row is empty.

    >>> segment_list([{"distance": 40.0, "drag_factor": 0.7}], {"1": {"distance": 26.8, "drag_factor": 0.7}}, 2)
    [{'distance': 40.0, 'drag_factor': 0.7}, {'distance': 26.8, 'drag_factor': 0.7}]
    >>> segment_list([{"distance": 40.0, "drag_factor": 0.7}], {"0": {"distance": None, "drag_factor": None}}, 2)
    """
    table = [dict(seg) if isinstance(seg, dict) else {} for seg in before[:rows]]
    table += [{} for _ in range(rows - len(table))]
    for row, cells in edits.items():
        seg = table[int(row)]
        for name, value in cells.items():
            if name not in {c[0] for c in SEGMENT_COLUMNS}:
                continue
            value = parse_cell(value)
            if value is None:
                seg.pop(name, None)
            else:
                seg[name] = value
    while table and not table[-1]:
        table.pop()
    return table or None


@events.safe
def _segments_commit(entry_id: str, revision: int, key: str, vehicle: int, rows: int, page: str) -> None:
    """The one writer of a vehicle's travel segments (see :func:`segments`), idempotent as :func:`_commit`."""
    navigation.note_commit(page)
    path = f"vehicles.{vehicle}.travel"
    edits = (st.session_state.get(key) or {}).get("edited_rows", {})
    before = _current(entry_id, path)
    value = segment_list(before if isinstance(before, list) else [], edits, rows)
    if value == before:
        return
    events.edit(entry_id, revision, path, value, key, order=1)
