"""Several cases of one sheet side by side (scenario A against scenario B ...): inputs and results.

No Streamlit here. Each case's sheet tables (:mod:`workbench.sheets`) give the
rows, in the sheet's order and precision; a row holds every case's value of one
quantity, and a cell differs when it is more than :data:`RELATIVE` away from the
first case's value (angles: :data:`DEGREES`), or the cases do not both have it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from crashcalc import case as cs

from . import sheets
from .sheets import DASH, HIGHLIGHT_CSS, Fmt, format_number, unit_text

#: A result differs from the first scenario's when it is off by more than this share of the larger value.
RELATIVE = 0.01
#: ... or, for an angle, by more than this many degrees (wrapped to [-180, 180)).
DEGREES = 0.5


@dataclass(frozen=True)
class Row:
    label: str
    unit: str
    kind: str
    values: tuple           # one per scenario (None: the scenario has no such value)
    fmt: Fmt

    def texts(self) -> list[str]:
        return [DASH if v is None else format_number(v, self.fmt) for v in self.values]

    def differs(self) -> list[bool]:
        """Per scenario: does it differ from the first one?"""
        ref = self.values[0]
        return [k > 0 and _differs(ref, v, self.kind) for k, v in enumerate(self.values)]


def _differs(a, b, kind: str) -> bool:
    if a is None or b is None:
        return a is not b
    if isinstance(a, str) or isinstance(b, str):
        return a != b
    if not (math.isfinite(a) and math.isfinite(b)):
        return not (a == b or (math.isnan(a) and math.isnan(b)))
    if kind == "angle":
        return abs((b - a + 180.0) % 360.0 - 180.0) > DEGREES
    scale = max(abs(a), abs(b))
    return scale > 0 and abs(b - a) > RELATIVE * scale


@dataclass(frozen=True)
class ScenarioTable:
    """A table of scenarios: a row per quantity, a column per scenario, differing cells shaded."""

    key: str
    title: str
    columns: tuple
    rows: tuple
    caption: str = ""

    def display(self) -> pd.DataFrame:
        data = [[r.label, *r.texts(), r.unit] for r in self.rows]
        return pd.DataFrame(data, columns=["Quantity", *self.columns, "Unit"])

    def highlight(self) -> pd.DataFrame:
        css = pd.DataFrame("", index=range(len(self.rows)), columns=["Quantity", *self.columns, "Unit"])
        for k, row in enumerate(self.rows):
            for j, flag in enumerate(row.differs()):
                if flag:
                    css.iloc[k, 1 + j] = HIGHLIGHT_CSS
        return css

    def frame(self) -> pd.DataFrame:
        data = [[r.label, r.unit, *[np.nan if v is None or isinstance(v, str) else float(v) for v in r.values]]
                for r in self.rows]
        return pd.DataFrame(data, columns=["Quantity", "Unit", *self.columns])

    def to_csv(self) -> str:
        """The table as CSV: the scenario names are the cases' names, text from a user, so every header
        and text cell goes through :func:`workbench.sheets.csv_cell` (never a formula, never a broken row)."""
        return sheets.csv_text(self.frame())

    @property
    def differing(self) -> int:
        return sum(any(r.differs()) for r in self.rows)


def scenario_names(drafts: list[dict]) -> tuple[str, ...]:
    """Column headers: the case names, made unique."""
    out = []
    for k, d in enumerate(drafts):
        name = str(d.get("name") or f"Case {k + 1}").strip() or f"Case {k + 1}"
        while name in out:
            name = f"{name} ({k + 1})"
        out.append(name)
    return tuple(out)


def input_table(drafts: list[dict], system: str) -> ScenarioTable:
    """Every numeric input any scenario gives, one row per field (and vehicle), in declaration order."""
    rows = []
    top = [(k, f) for k, f in cs.TOP_FIELDS.items() if f.numeric]
    veh = [(k, f) for k, f in cs.VEHICLE_FIELDS.items() if f.numeric]
    for key, spec in top:
        rows.append((spec.label or key, key, spec))
    for i in (0, 1):
        for key, spec in veh:
            if spec.vector:
                for j, axis in enumerate("xy"):
                    rows.append((f"{spec.label} {axis}, veh {i + 1}", f"vehicles.{i}.{key}.{j}", spec))
            else:
                rows.append((f"{spec.label}, veh {i + 1}", f"vehicles.{i}.{key}", spec))
    out = []
    for label, path, spec in rows:
        values = []
        for d in drafts:
            try:
                v = cs.get_path(d, path)
            except KeyError:
                v = None
            values.append(float(v) if cs.is_number(v) else None)
        if all(v is None for v in values):
            continue
        decimals = 4 if spec.kind == "dimensionless" else 2
        out.append(Row(label, unit_text(spec.kind, system), spec.kind, tuple(values), Fmt(decimals)))
    return ScenarioTable("inputs", "Inputs", scenario_names(drafts), tuple(out),
                         "Shaded: the scenario's input differs from the first scenario's.")


def result_table(sheet: str, results: list, drafts: list[dict]) -> ScenarioTable:
    """The sheet's results, scenario by scenario: each row of the first scenario's tables."""
    build = sheets.colm_tables if sheet == "colm" else sheets.pim_tables
    per_case = [build(r, d) for r, d in zip(results, drafts)]
    rows = []
    for t_index, table in enumerate(per_case[0]):
        for r_index, row in enumerate(table.rows):
            for j, path in enumerate(row.paths):
                if path is None:
                    continue
                column = table.columns[j] if len(table.columns) > 1 else ""
                where = {0: "veh 1", 1: "veh 2"}.get(j, column) if len(table.columns) == 2 else column
                label = f"{row.label}, {where}" if where and where != "Value" else row.label
                values = []
                for k in range(len(results)):
                    other = per_case[k][t_index].rows[r_index] if len(per_case[k]) > t_index and \
                        len(per_case[k][t_index].rows) > r_index else None
                    values.append(None if other is None or other.paths[j] != path else other.values[j])
                kind = "angle" if row.unit == "deg" else "value"
                rows.append(Row(label, row.unit, kind, tuple(values), row.fmts[j]))
    names = scenario_names(drafts)
    return ScenarioTable("results", "Results, scenario by scenario", names, tuple(rows),
                         f"Shaded: the result differs from the first scenario's by more than {RELATIVE:.0%} "
                         f"(angles: {DEGREES:g}°).")
