"""Shared page pieces: bounded input widgets, choices of input form, results, diagrams, downloads.

Every input widget is a view of one case field (see :mod:`workbench.state`):
its bounds come from :data:`crashcalc.case.VEHICLE_FIELDS` / ``TOP_FIELDS``,
its help text is the field's documentation and valid range, and its value is
written back into the case. Pages call these helpers and nothing else.
"""

from __future__ import annotations

import copy
import json
import logging
from typing import Callable

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import streamlit as st  # noqa: E402

from crashcalc import case as cs  # noqa: E402
from crashcalc.units import DISPLAY_SUFFIX, label  # noqa: E402

from . import export, state  # noqa: E402
from .sheets import Table, unit_text, vehicle_names  # noqa: E402

#: Smallest value a widget offers for a field whose valid range is open at 0, per unit kind.
SMALL_POSITIVE = {"dimensionless": 0.001, "weight": 1.0, "mass": 0.01, "inertia": 0.01, "length": 0.01,
                  "acceleration": 0.01}
#: +/- step of a widget, per unit kind and system.
STEP = {"US": {"weight": 50.0, "mass": 1.0, "length": 0.5, "speed": 1.0, "angle": 1.0, "dimensionless": 0.01,
               "inertia": 25.0, "yaw_rate": 5.0, "acceleration": 0.01, "percent": 5.0},
        "SI": {"mass": 10.0, "length": 0.1, "speed": 0.5, "angle": 1.0, "dimensionless": 0.01,
               "inertia": 50.0, "yaw_rate": 5.0, "acceleration": 0.01, "percent": 5.0}}
#: Display format of a widget, per unit kind.
FORMAT = {"weight": "%.1f", "mass": "%.2f", "length": "%.2f", "speed": "%.2f", "angle": "%.2f",
          "dimensionless": "%.4f", "inertia": "%.1f", "yaw_rate": "%.2f", "acceleration": "%.4f",
          "percent": "%.1f"}

WARNING_TITLES = {
    "negative_restitution": "Negative restitution",
    "restitution_above_one": "Restitution above 1",
    "impulse_ratio_beyond_critical": "Impulse ratio beyond critical",
    "impulse_ratio_opposite": "Impulse ratio of the wrong sign",
    "energy_gained": "Energy gained",
    "low_closing_speed": "Low closing speed",
    "ill_conditioned": "Ill-conditioned COLM",
    "reversed_approach": "Reversed approach",
    "significant_rotation": "Significant rotation",
}


# ------------------------------------------------------------------ widgets --

def case_value(case: dict, path: str, default=None):
    try:
        return cs.get_path(case, path)
    except KeyError:
        return default


def widget_bounds(spec: cs.Field, value: float) -> tuple[float | None, float | None]:
    """Widget min and max for a field: its valid range, an open bound at 0 replaced by a small
    positive value (never above the current value)."""
    lo = None if spec.low is None else float(spec.low)
    hi = None if spec.high is None else float(spec.high)
    if lo is not None and spec.low_open:
        small = SMALL_POSITIVE.get(spec.kind, 1e-3)
        lo = min(small, value) if value > spec.low else small
    if hi is not None and spec.high_open:
        hi = None
    return lo, hi


def number(case: dict, slot: str, path: str, label: str, *, default: float | None = None, help: str = "",
           container=None) -> float:
    """A number input bound to case field ``path``; writes its value back into the case."""
    spec = cs.field_for(path)
    system = case.get("units", "US")
    value = case_value(case, path, default)
    value = float(default if value is None else value)
    key = state.widget_key(slot, path)
    if key not in st.session_state:
        st.session_state[key] = value
    lo, hi = widget_bounds(spec, float(st.session_state[key]))
    unit = unit_text(spec.kind, system) if spec.kind not in ("text",) else ""
    text = f"{label} [{unit}]" if unit else label
    tip = f"{help + ' ' if help else ''}`{path}`: {spec.doc}; {spec.range_text(system)}."
    where = container if container is not None else st
    out = where.number_input(text, min_value=lo, max_value=hi, step=STEP[system].get(spec.kind, 1.0),
                             format=FORMAT.get(spec.kind, "%.4f"), key=key, help=tip)
    cs.set_path(case, path, float(out))
    return out


def text(case: dict, slot: str, path: str, label: str, container=None) -> str:
    """A text input bound to case field ``path`` (names)."""
    key = state.widget_key(slot, path)
    if key not in st.session_state:
        st.session_state[key] = str(case_value(case, path, "") or "")
    where = container if container is not None else st
    out = where.text_input(label, key=key)
    cs.set_path(case, path, out)
    return out


def choice(slot: str, name: str, label: str, options: dict[str, str], current: str,
           convert: Callable[[dict, str], None], help: str = "") -> str:
    """A radio choosing how some fields are given; switching converts the case (physics unchanged)."""
    key = state.control_key(slot, name)
    if key not in st.session_state:
        st.session_state[key] = current
    st.radio(label, tuple(options), format_func=options.get, key=key, horizontal=True, help=help or None,
             on_change=_on_choice, args=(slot, key, convert))
    return st.session_state[key]


def _on_choice(slot: str, key: str, convert: Callable[[dict, str], None]) -> None:
    state.pull_widgets()
    case = state.cases()[slot]
    new = st.session_state[key]
    try:
        convert(case, new)
        cs.prepare(case)
    except ValueError as exc:
        state.flash("error", f"Could not switch the input form: {exc}", slot)
    state.bump()


# ------------------------------------------------------------------ page parts --

def header(title: str, slot: str | None, intro: str) -> None:
    state.require_app()
    st.html(TABLE_CSS)
    st.title(title)
    st.caption(intro)
    state.show_flash(slot)


def case_name(case: dict, slot: str) -> None:
    text(case, slot, "name", "Case name", container=st)
    if case.get("notes"):
        with st.expander("Case notes"):
            st.write(case["notes"])


def dims_inputs(case: dict, slot: str) -> None:
    """Vehicle outlines for the diagrams (length, width)."""
    default = cs.DEFAULT_DIMENSIONS[case.get("units", "US")]
    with st.expander("Vehicle outlines for the diagrams"):
        cols = st.columns(4)
        for i in (0, 1):
            number(case, slot, f"vehicles.{i}.length", f"Length, veh {i + 1}", default=default[0],
                   container=cols[2 * i])
            number(case, slot, f"vehicles.{i}.width", f"Width, veh {i + 1}", default=default[1],
                   container=cols[2 * i + 1])


def solved(case: dict):
    """The crashcalc result, or None after showing crashcalc's message as an error."""
    try:
        return state.solve(case)
    except ValueError as exc:
        st.error(f"**This case cannot be solved.** {exc}")
        return None


def show_warnings(warnings, prefix: str = "") -> None:
    for w in warnings:
        title = WARNING_TITLES.get(w.code, w.code.replace("_", " ").capitalize())
        st.warning(f"**{prefix}{title}.** {w.message}", icon="\u26a0\ufe0f")


def show_table(table: Table) -> None:
    st.markdown(f"**{table.title}**")
    shown = table.display()
    _dataframe(shown, table.key)
    if table.caption:
        st.caption(table.caption)


#: Right-aligns the value columns of every results table (all but the first and the last, Unit).
TABLE_CSS = ('<style>[data-testid="stTable"] :is(td, th):not(:first-child):not(:last-child) '
             '{text-align: right !important; font-variant-numeric: tabular-nums;}</style>')


def _dataframe(data, key: str) -> None:
    """A static table: every row visible, nothing cut (the value columns are right-aligned by TABLE_CSS)."""
    st.table(data, hide_index=True)


def show_tables(tables: list[Table], per_row: int = 2) -> None:
    for start in range(0, len(tables), per_row):
        cols = st.columns(per_row)
        for col, table in zip(cols, tables[start:start + per_row]):
            with col:
                show_table(table)


def downloads(case: dict, tables: list[Table], warnings=(), inputs: list[tuple[str, dict]] | None = None,
              page: str = "") -> None:
    """The Excel workbook (made when clicked) and every table as CSV."""
    st.subheader("Downloads")
    snapshot = copy.deepcopy(case)
    frozen = (list(tables), tuple(warnings), copy.deepcopy(inputs))
    cols = st.columns(4)
    cols[0].download_button("Excel workbook (all tables)",
                            data=lambda: export.workbook_bytes(snapshot, *frozen),
                            file_name=export.xlsx_name(case), mime=export.XLSX_MIME, on_click="ignore",
                            key=f"download_xlsx:{page}", type="primary")
    for k, table in enumerate(tables):
        cols[(k + 1) % 4].download_button(f"CSV: {export.SHEET_NAMES.get(table.key, table.title)}",
                                          data=table.to_csv(), help=table.title,
                                          file_name=export.csv_name(case, table), mime="text/csv",
                                          on_click="ignore", key=f"csv:{page}:{table.key}")


# ------------------------------------------------------------------ diagrams --

def dims_of(case: dict) -> tuple:
    default = cs.DEFAULT_DIMENSIONS[case.get("units", "US")]
    return tuple((float(v.get("length") or default[0]), float(v.get("width") or default[1]))
                 for v in case["vehicles"][:2])


@st.cache_data(max_entries=128, show_spinner=False)
def _figure_png(kind: str, sources_json: str, dims: tuple, names: tuple, system: str) -> bytes:
    from . import plots

    results = []
    for case, part in json.loads(sources_json):
        res = state.solve(case)
        results.append(res[part] if part else res)
    if kind == "configuration":
        fig = plots.configuration_figure(results[0], dims, names, system)
    elif kind == "impulse":
        fig = plots.impulse_figure(results[0], dims, names, system)
    elif kind == "compare_impulse":
        fig = plots.compare_impulse_figure(results[0], results[1], dims, names, system)
    elif kind == "velocity":
        fig = plots.velocity_figure(results[0], names, system)
    elif kind == "momentum":
        fig = plots.momentum_figure(results[0], names, system)
    else:
        raise ValueError(f"figure: unknown kind {kind!r}")
    try:
        return plots.png_bytes(fig)
    finally:
        plt.close(fig)


def figure(kind: str, title: str, sources: list[tuple[dict, str | None]], case: dict, file_tag: str,
           page: str = "") -> None:
    """A diagram of solved case(s), shown as a PNG (cached on the cases) with a PNG download."""
    system = case.get("units", "US")
    st.markdown(f"**{title}**")
    try:
        png = _figure_png(kind, json.dumps([[c, p] for c, p in sources]), dims_of(case),
                          vehicle_names(case), system)
    except Exception as exc:    # a diagram must never take the page (and its tables) down
        logging.getLogger(__name__).exception("diagram %s failed", kind)
        st.error(f"The diagram \"{title}\" could not be drawn: {exc}")
        return
    st.image(png, width="stretch")
    st.download_button(f"PNG: {title}", data=png, file_name=f"{export.file_stem(case)}_{file_tag}.png",
                       mime="image/png", on_click="ignore", key=f"png:{page}:{file_tag}")


def diagrams_wanted(page: str) -> bool:
    """The "Draw the diagrams" switch (one per page, its setting kept across pages): drawing costs
    about 0.2 s per diagram whenever the inputs change, so a user stepping through inputs may turn
    it off."""
    ss = st.session_state
    key = f"diagrams_toggle:{page}"       # a widget key is never shared between pages
    if key not in ss:
        ss[key] = ss.get("diagrams_on", True)
    st.toggle("Draw the diagrams", key=key,
              help="Each diagram is drawn again (about 0.2 s) whenever an input changes; turn this off while "
                   "stepping through inputs.")
    ss["diagrams_on"] = ss[key]
    return ss["diagrams_on"]


def figures(specs: list[tuple[str, str, list, str]], case: dict, per_row: int = 2, heading: bool = True,
            page: str = "") -> None:
    if heading:
        st.subheader("Diagrams")
        if not diagrams_wanted(page or specs[0][3]):
            return
    elif not st.session_state.get("diagrams_on", True):
        return
    for start in range(0, len(specs), per_row):
        cols = st.columns(per_row)
        for col, (kind, title, sources, tag) in zip(cols, specs[start:start + per_row]):
            with col:
                figure(kind, title, sources, case, tag, page)


# ---------------------------------------------------------------- goal seek --

def colm_seek_choices(case: dict) -> tuple[dict[str, str], dict[str, str]]:
    """Goal-seek inputs (case paths of the COLM sheet's current input form) and outputs, with labels."""
    system = case.get("units", "US")
    disp, sp, sd = DISPLAY_SUFFIX[system], label("speed", system), label("speed_display", system)
    size = ("weight", "weight W") if state.size_form(case) == "weight" else ("mass", "mass m")
    rest = ([("rest.0", "travel x"), ("rest.1", "travel y")] if state.rest_form(case) == "xy"
            else [("rest_distance", "travel d"), ("departure_angle", "direction \u03c6")])
    fields = [("drag_factor", "drag factor f"), size, *rest, ("approach_angle", "approach angle \u03b8")]
    vary = {f"vehicles.{i}.{k}": f"{name}, veh {i + 1}" for i in (0, 1) for k, name in fields}
    vary["crush_angle"] = "crush angle \u0393"
    outputs = [("impact_speed", "impact speed v", sp), (f"impact_speed{disp}", "impact speed v", sd),
               ("delta_v", "\u0394V", sp), ("pdof", "PDOF", "deg"), ("edr_delta_v", "EDR \u0394V", sp)]
    targets = {"restitution": "e", "impulse_ratio": "\u03bc", "energy.loss_pct": "energy loss [%]",
               **{f"{k}.{i}": f"{name}, veh {i + 1} [{u}]" for i in (0, 1) for k, name, u in outputs}}
    return vary, targets


def seek_control(case: dict, slot: str, vary: dict[str, str], targets: dict[str, str],
                 default_vary: str, default_target: str) -> None:
    """ "Solve [input] so that [output] = [value]" with crashcalc.seek; the solved input replaces the
    widget's value and a message says what was found."""
    ss = st.session_state
    for key, options, default in (("seek_vary", vary, default_vary), ("seek_target", targets, default_target)):
        if ss.get(key) not in options:
            ss[key] = default if default in options else next(iter(options))
    if "seek_value" not in ss:
        ss["seek_value"] = 0.0
    with st.container(border=True):
        st.markdown("**Goal seek** (the article finds f1 so that e = 0 with a spreadsheet search)")
        c = st.columns([3, 3, 2, 1], vertical_alignment="bottom")
        c[0].selectbox("Solve input", tuple(vary), format_func=vary.get, key="seek_vary")
        c[1].selectbox("so that result", tuple(targets), format_func=targets.get, key="seek_target")
        c[2].number_input("equals", key="seek_value", format="%.4f", step=0.01)
        c[3].button("Solve", on_click=_on_seek, args=(slot, vary, targets), type="primary", width="stretch",
                    key="seek_solve")
        state.show_flash(f"{slot}:seek", with_global=False)


def _on_seek(slot: str, vary: dict[str, str], targets: dict[str, str]) -> None:
    from crashcalc.seek import seek

    state.pull_widgets()
    ss = st.session_state
    path, target, value = ss["seek_vary"], ss["seek_target"], float(ss["seek_value"])
    try:
        res = seek(state.cases()[slot], path, target, value)
    except ValueError as exc:
        state.flash("error", f"**Goal seek found no solution.** {exc}", f"{slot}:seek")
        return
    state.cases()[slot] = res.case
    state.bump()
    achieved = round(res.achieved, 9) + 0.0          # -5.7e-17 is shown as 0
    state.flash("success", f"**Goal seek:** {vary[path]} = {res.value:.6g} gives {targets[target]} = "
                           f"{achieved:.6g} (target {value:g}). The input field now holds this value.",
                f"{slot}:seek")


# ------------------------------------------------------------------ compare --

COMPARE_MODES = {"colm": "from the COLM solution", "sheet": "as entered on the PIM sheet"}


def compare_mode() -> str:
    """Where the compare page's PIM initial velocities come from (kept across pages)."""
    ss = st.session_state
    key = "compare_mode_radio"
    if key not in ss:
        ss[key] = ss.get("compare_mode", "colm")
    st.radio("PIM initial velocities", tuple(COMPARE_MODES), format_func=COMPARE_MODES.get, key=key,
             horizontal=True,
             help="From the COLM solution: PIM starts from the COLM impact velocities, with the COLM sheet's "
                  "masses (method \"compare\"). As entered: each sheet's own inputs, side by side.")
    ss["compare_mode"] = ss[key]
    return ss[key]


def show_compare(table) -> None:
    st.subheader(table.title)
    _dataframe(table.styled(), table.key)
    st.caption(table.caption)
