"""The session: the workspace in ``st.session_state``, the solution of a draft, messages shown once.

The workspace (:class:`workbench.workspace.Workspace`) is made on a session's
first run, from the page address (a shared link) or the default example. A
draft's solution (its checked case and, when valid, the worksheet result) is
computed once per distinct case, whatever the session: :func:`solve` keeps it
keyed on the case's canonical JSON. Results are frozen records whose arrays
are read-only (:class:`crashcalc.results.Frozen`: an in-place write raises
``ValueError``), so sessions can share them: one session cannot change what
another is shown. The results tables of a sheet (:func:`sheet_tables`, frozen
:class:`workbench.sheets.Table` records) are kept the same way, on the same
key: a rerun that leaves the case as it was, a return to the page, or another
session on the same case shows them without building them again, and any
change of the case is a new key.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import streamlit as st

from crashcalc import case as cs
from crashcalc.checks import CollisionError

from . import examples, link, sheets
from .text import plain
from .workspace import Workspace, canonical_json

KEY = "workspace"
_FLASH = "_flash"


def init() -> None:
    """First run of a session: the cases of the address, or the default example."""
    ss = st.session_state
    if KEY in ss:
        return
    ss[_FLASH] = []
    defaults = examples.load_example(examples.DEFAULT_EXAMPLE)
    params = {k: st.query_params.get(k) for k in ("units", "forms", *defaults) if k in st.query_params}
    cases, units, errors = link.cases_from_query(params) if params else ({}, None, [])
    if errors:
        flash("error", "The link's cases could not all be read, so the default example is shown for: "
              + plain("; ".join(errors)) + f". Default: {examples.DEFAULT_EXAMPLE}.")
    first = next(iter(cases.values()), None)
    units = units or (first.get("units") if first else None) or defaults["colm"].get("units")
    ws = Workspace.from_sheets({**defaults, **cases}, units)
    for sheet, forms in link.forms_from_query(params).items():
        if sheet in cases:
            ws.entry(sheet).forms.update(forms)
    ss[KEY] = ws
    marked = [sheet for sheet in cases if solve(ws.draft(sheet)).problems]
    if marked:
        from .workspace import SHEET_TITLES

        flash("warning", "The link holds " + " and ".join(f"a {SHEET_TITLES[s]} case" for s in marked)
              + " with input problems, as it was on the screen when the link was made: they are marked at "
                "their fields.")


def workspace() -> Workspace:
    return st.session_state[KEY]


# ------------------------------------------------------------------ messages --

def flash(kind: str, text: str, scope: str | None = None) -> None:
    """A message shown once at the top of the next run of a page (kind: success, info, warning, error).
    ``text`` is markdown written by the program; anything from a case or a file in it goes through
    :func:`workbench.text.plain` first."""
    st.session_state.setdefault(_FLASH, []).append({"kind": kind, "text": text, "scope": scope})


def show_flash(scope: str | None = None) -> None:
    """Show (once) the messages for ``scope`` (and, with ``scope`` None, the global ones), in a container of
    their own: whether there are messages or not, what follows keeps its place on the page (a field being
    typed into must never move, see :mod:`workbench.widgets`)."""
    slot = st.container()
    keep = []
    for msg in st.session_state.get(_FLASH, []):
        if msg["scope"] == scope:
            getattr(slot, msg["kind"])(msg["text"])
        else:
            keep.append(msg)
    st.session_state[_FLASH] = keep


# ------------------------------------------------------------------ solving --

#: The analysis blocks of a case: a problem in one of them does not stop its sheet's results.
BLOCKS = ("reconstruct", "uncertainty")


@dataclass(frozen=True)
class Solution:
    """A draft's checked case and, when its sheet's inputs are valid, the worksheet result or the refusal.

    ``problems`` are every problem of the case (a file is only written of a case without any);
    ``sheet_problems`` leave out those of its analysis blocks (:data:`BLOCKS`), which the sheet's
    results do not depend on: a half-filled reconstruction still shows the sheet.
    """

    checked: cs.Checked
    result: object = None
    refusal: str = ""               # why a valid case is not a collision the method can describe

    @property
    def ok(self) -> bool:
        return self.result is not None

    @property
    def problems(self):
        return self.checked.errors

    @property
    def sheet_problems(self):
        return tuple(e for e in self.checked.errors if e.field.split(".")[0] not in BLOCKS)

    @property
    def block_problems(self):
        return tuple(e for e in self.checked.errors if e.field.split(".")[0] in BLOCKS)


@st.cache_resource(max_entries=512, show_spinner=False)
def _solve_json(text: str) -> Solution:
    raw = json.loads(text)
    checked = cs.check(raw)
    prepared = checked.prepared
    if not checked.ok:
        if any(e.field.split(".")[0] not in BLOCKS for e in checked.errors) or not isinstance(raw, dict):
            return Solution(checked)
        alone = cs.check({k: v for k, v in raw.items() if k not in BLOCKS})        # the sheet alone
        if not alone.ok:            # the block's problems hid the sheet's own: every problem is the case's
            seen = {(e.field, e.message) for e in checked.errors}
            return Solution(cs.Checked(None, None, checked.errors + tuple(
                e for e in alone.errors if (e.field, e.message) not in seen)))
        prepared = alone.prepared
    try:
        return Solution(checked, cs.run(prepared))
    except (CollisionError, ValueError) as exc:
        return Solution(checked, refusal=str(exc))


def solve(draft: dict) -> Solution:
    """The solution of a draft (computed once per distinct case, shared by sessions)."""
    try:
        text = canonical_json(draft)
    except (TypeError, ValueError):
        return Solution(cs.Checked(None, None, (cs.InputError("case", "holds a value that is not a number "
                                                                       "or text"),)))
    return _solve_json(text)


def refusal_text(solution: Solution) -> str:
    """The refusal of a solved case as page markdown (its text escaped)."""
    return f"**This case cannot be solved.** {plain(solution.refusal)}"


# ------------------------------------------------------------------ tables --

_TABLE_BUILDERS = {"colm": sheets.colm_tables, "pim": sheets.pim_tables}


@st.cache_resource(max_entries=512, show_spinner=False)
def _tables_json(kind: str, text: str, axes: str) -> tuple:
    solution = _solve_json(text)
    if not solution.ok:
        raise ValueError("the case has no results to tabulate")
    return tuple(_TABLE_BUILDERS[kind](solution.result, json.loads(text), axes))


def sheet_tables(kind: str, draft: dict, axes: str = "crashcalc") -> list:
    """The results tables of a solved sheet case (``kind`` "colm" or "pim"), as
    :func:`workbench.sheets.colm_tables` / :func:`workbench.sheets.pim_tables` build them, in ``axes``:
    built once per distinct case and axes (keyed on the case's canonical JSON, as :func:`solve`), so a
    cached table never outlives a change of its case. ValueError if the case has no result."""
    return list(_tables_json(kind, canonical_json(draft), axes))
