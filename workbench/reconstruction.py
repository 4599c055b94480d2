"""The Reconstruct page's parts: the ``reconstruct`` block as grids, the solution (cached on the case), its
tables, and "Apply the solved values to the case".

The engine is :func:`crashcalc.reconstruct.reconstruct` (bounded weighted least squares); its block is
declared in :mod:`crashcalc.case.blocks` (``Unknown``, ``Evidence``, ``Travel``). Every value is in the
case's unit system: an unknown's bounds in its field's unit, an evidence value in its result's.
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass

import streamlit as st

from crashcalc import case as cs
from crashcalc.case.blocks import Evidence, Reconstruct, Travel, Unknown
from crashcalc.case.schema import fields_of
from crashcalc.checks import CollisionError
from crashcalc.reconstruct import Reconstruction, reconstruct

from . import analysis, events, navigation, session, sheets, tables
from .sheets import F0, Row, Table, Fmt
from .text import plain
from .widgets import Column, Form, number_at, records
from .workspace import SHEET_TITLES, canonical_json

BLOCK = "reconstruct"


# ------------------------------------------------------------------ the block --

def unknown_columns(form: Form) -> list[Column]:
    kept = [u.get("path") for u in block_list(form, "reconstruct.unknowns")]
    options = analysis.input_options(form.entry.draft, form.sheet, form.system, kept)
    system = form.system
    return [analysis.declared(Unknown, "path", system, kind="choice", options=tuple(options), labels=options,
                              width="large", help="A case input to solve for; the case's value is the first start."),
            analysis.declared(Unknown, "low", system), analysis.declared(Unknown, "high", system)]


def evidence_columns(form: Form) -> list[Column]:
    kept = [analysis.evidence_key(e) for e in block_list(form, "reconstruct.evidence")]
    options = analysis.evidence_options(form.sheet, form.system, kept)
    system = form.system
    return [Column("what", "Evidence", "choice", tuple(options), options, width="large",
                   read=analysis.evidence_key, write=analysis.put_evidence_key, fields=("result", "kind", "vehicle"),
                   help="What was observed: a named kind for a vehicle, or any value the sheet shows (its unit "
                        "is in brackets)."),
            analysis.declared(Evidence, "value", system, label="Observed value"),
            analysis.declared(Evidence, "sd", system)]


def travel_columns(form: Form) -> list[Column]:
    vehicles = {"0": "Vehicle 1", "1": "Vehicle 2"}
    system = form.system
    names = ("drag_factor", "drag_factor_sd", "rest.0", "rest.1", "position_sd", "distance", "distance_sd",
             "direction", "direction_sd")
    return [analysis.declared(Travel, "vehicle", system, kind="choice", options=tuple(vehicles), labels=vehicles,
                              read=_vehicle_cell, write=_put_vehicle),
            *(analysis.declared(Travel, name, system) for name in names)]


def _vehicle_cell(record: dict):
    v = record.get("vehicle")
    return str(int(v)) if cs.is_number(v) and v == int(v) else None


def _put_vehicle(record: dict, value) -> None:
    if value is None:
        record.pop("vehicle", None)
    else:
        record["vehicle"] = int(value)


def block_list(form: Form, path: str) -> list[dict]:
    value = form.value(path)
    return [r for r in value if isinstance(r, dict)] if isinstance(value, list) else []


def editor(form: Form) -> None:
    """The block: unknowns, evidence, travels to rest and the number of spread starts."""
    st.markdown("**Unknowns**: the inputs solved for (the case's values are the first start)")
    records(form, "reconstruct.unknowns", unknown_columns(form))
    st.markdown("**Evidence**: observed values with their standard deviations")
    records(form, "reconstruct.evidence", evidence_columns(form))
    if form.sheet in ("colm", "pim"):
        st.markdown("**Travel to rest** (optional): a vehicle's skid to stop as evidence of its separation "
                    "speed and direction, V = \u221a(2 g f d)")
        records(form, "reconstruct.travel", travel_columns(form))
    cols = st.columns(3)
    starts = fields_of(Reconstruct)["starts"]
    number_at(form, "reconstruct.starts", starts.label, whole=True, container=cols[0],
              placeholder=f"{starts.default:g} if empty",
              help="Starts besides the case's values (a Latin hypercube around them), so that a local minimum "
                   "is not taken for the answer.")
    with cols[2]:
        st.write("")
        analysis.remove_button(form, BLOCK, "reconstruction")


# ------------------------------------------------------------------ solving --

@dataclass(frozen=True)
class Outcome:
    """A case's reconstruction, or why there is none (the message names the block field)."""

    rec: Reconstruction | None = None
    error: str = ""


@st.cache_resource(max_entries=256, show_spinner=False)
def _solve_json(text: str) -> Outcome:
    try:
        return Outcome(reconstruct(json.loads(text)))
    except (cs.InputError, CollisionError, ValueError) as exc:
        return Outcome(error=str(exc))


def solve(draft: dict) -> Outcome:
    """The reconstruction of a (valid) draft with a ``reconstruct`` block, computed once per distinct case."""
    return _solve_json(canonical_json(draft))


# ------------------------------------------------------------------ tables --

def _fin(x):
    return x if x is not None and math.isfinite(x) else None


def unknowns_table(rec: Reconstruction, system: str) -> Table:
    rows = []
    for k, u in enumerate(rec.unknowns):
        kind = analysis.input_kind(u.path)
        f = analysis.fmt(kind, 1)
        label = analysis.input_label(u.path) + (" (at a bound)" if u.at_bound else "")
        rows.append(Row(label, analysis.unit(kind, system), (u.value, _fin(u.sd), _fin(u.low), _fin(u.high)),
                        (f, f, f, f), tuple(f"unknowns.{k}.{c}" for c in ("value", "sd", "low", "high"))))
    return Table("unknowns", "Solved unknowns", ("Solved value", "Standard error", "Lower bound", "Upper bound"),
                 tuple(rows), "Standard errors from the weighted Jacobian J at the solution, \u221a(diag((J\u1d40J)"
                              "\u207b\u00b9)), taking the evidence's standard deviations as known (not scaled by "
                              "\u03c7\u00b2/dof). Empty bounds: the input's valid range is unbounded there.")


def evidence_table(rec: Reconstruction, method: str, system: str) -> Table:
    rows = []
    for k, e in enumerate(rec.evidence):
        kind = analysis.result_kind(method, e.result)
        f = analysis.fmt(kind, 1)
        rows.append(Row(analysis.evidence_label(method, e.result, e.source, system), analysis.unit(kind, system),
                        (e.value, e.sd, e.fitted, e.residual), (f, f, f, Fmt(2)),
                        tuple(f"evidence.{k}.{c}" for c in ("value", "sd", "fitted", "residual"))))
    return Table("evidence", "Evidence and the fit", ("Observed", "Standard deviation", "Fitted", "Residual"),
                 tuple(rows), "Residual = (fitted \u2212 observed) / standard deviation, no unit: beyond \u00b12 an "
                              "item fits worse than its standard deviation says. A travel to rest gives two rows, "
                              "its separation speed (\u221a(2 g f d)) and direction.")


def fit_table(rec: Reconstruction) -> Table:
    det = rec.determined
    rows = [Row("\u03c7\u00b2 = \u03a3 residual\u00b2", "", (rec.chi2,), (Fmt(4),), ("chi2",)),
            Row("Degrees of freedom (evidence values \u2212 unknowns)", "", (float(rec.dof),), (F0,), ("dof",)),
            Row("P(\u03c7\u00b2 at least this large)", "", (rec.chi2_p,), (Fmt(3),), ("chi2_p",)),
            Row("Rank of the weighted Jacobian", "", (float(det.rank),), (F0,), ("determined.rank",)),
            Row("Unknowns", "", (float(det.unknowns),), (F0,), ("determined.unknowns",)),
            Row("Condition number (unit-norm columns)", "", (_fin(det.condition),), (Fmt(2),),
                ("determined.condition",)),
            Row("Starts (the case's values and the spread starts)", "", (float(rec.starts),), (F0,), ("starts",))]
    state = "determined" if det.determined else "not determined"
    return Table("fit", f"Fit: {state} (rank {det.rank} of {det.unknowns})", ("Value",), tuple(rows),
                 "With dof 0 the evidence is matched exactly and \u03c7\u00b2 says nothing about its standard "
                 "deviations (no P). A large condition number means some unknowns are nearly fixed only together.")


# ------------------------------------------------------------------ results --

def results(form: Form) -> None:
    """The solution of the form's case, or the problems, or why it has none."""
    draft = form.entry.draft
    solution = form.solution
    if solution.problems:
        tables.show_problems(solution.problems, "This case")
        return
    if not isinstance(draft.get(BLOCK), dict):
        st.info("This case has no reconstruction yet: add unknowns and evidence above, or start from one of "
                "the article's examples.")
        return
    if not solution.ok:
        st.error(session.refusal_text(solution))
        return
    outcome = solve(draft)
    if outcome.rec is None:
        st.error(f"**No reconstruction.** {plain(outcome.error)}")
        return
    rec = outcome.rec
    method, system = form.sheet, form.system
    st.subheader("Solution")
    st.button("Apply the solved values to the case", type="primary", key="reconstruct_apply",
              **events.on_click(apply_solution, form.entry.id, form.sheet, canonical_json(draft), form.page),
              help="Writes the solved unknowns into the case (the sheets then show the solution); the sidebar's "
                   "Undo restores the case as it was.")
    session.show_flash("reconstruct")
    table_list = [unknowns_table(rec, system), evidence_table(rec, method, system), fit_table(rec)]
    tables.show_table(table_list[0])
    tables.show_table(table_list[1])
    tables.show_table(table_list[2])
    at_solution = session.solve(rec.case)
    if at_solution.ok:
        st.subheader(f"The {SHEET_TITLES[method]} sheet at the solution")
        tables.show_warnings(at_solution.result.warnings)
        sheet_tables = (sheets.colm_tables if method == "colm" else sheets.pim_tables)(at_solution.result, rec.case)
        tables.show_tables(sheet_tables)
        tables.downloads(rec.case, table_list + sheet_tables, at_solution.result.warnings, page="reconstruct")


@events.handler
def apply_solution(entry_id: str, sheet: str, text: str, page: str) -> None:
    """Apply the solved values to the case"""
    navigation.note_commit(page)
    ws = session.workspace()
    entry = ws.entry(entry_id)
    if canonical_json(entry.draft) != text or ws.selected.get(sheet) != entry_id:
        session.flash("warning", "The case changed before the solution was applied: nothing was written. Check "
                                 "the solution shown now and apply it again.", "reconstruct")
        return
    outcome = solve(entry.draft)
    if outcome.rec is None:
        return
    ws.replace({sheet: copy.deepcopy(outcome.rec.case)}, "applying the reconstruction", forms={sheet: entry.forms})
    values = ", ".join(f"{analysis.input_label(u.path)} = {u.value:.6g}" for u in outcome.rec.unknowns)
    session.flash("success", f"**Applied:** {plain(values)}. The sidebar's **Undo** restores the case as it was.",
                  "reconstruct")
