"""Shared page pieces: bounded input widgets, choices of input form, results, diagrams, downloads.

Every input widget is a view of one case field (see :mod:`workbench.state`):
its bounds come from :data:`crashcalc.case.VEHICLE_FIELDS` / ``TOP_FIELDS``,
its help text is the field's documentation and valid range, and its value is
written back into the case. Pages call these helpers and nothing else.
"""

from __future__ import annotations

import copy
import gc
import html
import json
import logging
from functools import partial
from typing import Callable

import matplotlib

matplotlib.use("Agg")        # no GUI backend on the server (the figures here have their own Agg canvas)

import streamlit as st  # noqa: E402

from crashcalc import case as cs  # noqa: E402
from crashcalc.units import DISPLAY_SUFFIX, label  # noqa: E402

from . import export, plots, state  # noqa: E402
from .sheets import Table, unit_text, vehicle_names  # noqa: E402

# What is imported by now (Streamlit, pandas, matplotlib, pint's registry, ...: about 190,000 objects) lives
# as long as the server. gc.freeze() puts it out of the garbage collector's reach, so the full collection
# Streamlit makes after every script run (runner.postScriptGC) scans only what the runs made: about 15 ms
# instead of 75 ms of CPU per rerun on the 2-core test machine, and the next PNG is served that much sooner
# (benchmarks/README.md, "App responsiveness"). Once per process: a module runs its body once.
gc.freeze()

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

def size_choice(case: dict, slot: str) -> None:
    """US: weight or mass, chosen by the user; SI: always mass (a weight in newtons invites kg mistakes)."""
    if case.get("units", "US") == "US":
        choice(slot, "size", "Vehicles given by", {"weight": "Weight W", "mass": "Mass m"},
               state.size_form(case), state.to_size_form)
    else:
        st.caption("SI: vehicles are given by their mass m.")


def size_input(case: dict, slot: str, vehicle: str, container=None) -> None:
    """The weight or mass field of ``vehicle`` ("vehicles.0."), in the form chosen by :func:`size_choice`."""
    if state.size_form(case) == "weight":
        number(case, slot, vehicle + "weight", "Weight W", container=container)
    else:
        number(case, slot, vehicle + "mass", "Mass m", container=container)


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
    """The Excel workbook and every table as CSV, each made when clicked."""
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
                                          data=table.to_csv, help=table.title,
                                          file_name=export.csv_name(case, table), mime="text/csv",
                                          on_click="ignore", key=f"csv:{page}:{table.key}")


# ------------------------------------------------------------------ diagrams --

#: The diagrams of each page, in the selector's order (the first is shown first):
#: key -> (title, figure kind of :func:`draw_figure`, file tag of the PNG download).
DIAGRAMS = {
    "colm": {"impulse": ("Impulse and PDOF", "impulse", "impulse"),
             "velocity": ("Velocities before and after", "velocity", "velocities"),
             "momentum": ("Momentum diagram", "momentum", "momentum")},
    "pim": {"configuration": ("Collision configuration", "configuration", "configuration"),
            "impulse": ("Impulse and PDOF", "impulse", "impulse"),
            "velocity": ("Velocities before and after", "velocity", "velocities")},
    "compare": {"compare_impulse": ("Impulses and PDOF: COLM and PIM", "compare_impulse", "compare_impulse"),
                "configuration": ("Collision configuration (PIM)", "configuration", "configuration"),
                "velocity_colm": ("Velocities, COLM", "velocity", "velocities_colm"),
                "velocity_pim": ("Velocities, PIM", "velocity", "velocities_pim")},
}


def dims_of(case: dict) -> tuple:
    default = cs.DEFAULT_DIMENSIONS[case.get("units", "US")]
    return tuple((float(v.get("length") or default[0]), float(v.get("width") or default[1]))
                 for v in case["vehicles"][:2])


def draw_figure(kind: str, results: list, dims: tuple, names: tuple, system: str, legend: bool = True,
                view: dict | None = None):
    """A new matplotlib Figure of ``kind`` for solved results (no Streamlit here); "compare_panel" is one
    panel of "compare_impulse", drawn with the ``view`` both panels share."""
    if kind == "configuration":
        return plots.configuration_figure(results[0], dims, names, system, legend=legend)
    if kind == "impulse":
        return plots.impulse_figure(results[0], dims, names, system, legend=legend)
    if kind == "compare_impulse":
        return plots.compare_impulse_figure(results[0], results[1], dims, names, system, legend=legend)
    if kind == "compare_panel":
        return plots.compare_panel_figure(results[0], dims, names, system, view, legend=legend)
    if kind == "velocity":
        return plots.velocity_figure(results[0], names, system, legend=legend)
    if kind == "momentum":
        return plots.momentum_figure(results[0], names, system, legend=legend)
    raise ValueError(f"figure: unknown kind {kind!r}")


def figure_png(kind: str, results: list, dims: tuple, names: tuple, system: str, dpi: int,
               legend: bool = True, view: dict | None = None) -> tuple[bytes, list[dict]]:
    """The diagram as PNG bytes at ``dpi``, and its legend as data (:func:`workbench.plots.legend_key`);
    with ``legend=False`` the legend is left out of the image. The figure is closed after."""
    fig = draw_figure(kind, results, dims, names, system, legend=legend, view=view)
    try:
        return plots.png_bytes(fig, dpi=dpi), plots.legend_key(fig)
    finally:
        plots.close(fig)


def _results_of(sources_json: str, solve: Callable[[dict], object]) -> list:
    results = []
    for case, part in json.loads(sources_json):
        res = solve(case)
        results.append(res[part] if part else res)
    return results


def figure_key(kind: str, sources_json: str, results: list) -> str:
    """What a diagram shows, as text: its cases; for the configuration only the geometry it draws
    (:data:`workbench.plots.DRAWN_FIELDS`), so stepping e, mu or the speeds with it shown draws nothing."""
    return plots.drawn_key(results[0], "configuration") if kind == "configuration" else sources_json


@st.cache_data(max_entries=64, show_spinner=False)
def _screen_png(kind: str, key: str, dims: tuple, names: tuple, system: str, _results: list,
                _view: dict | None = None) -> tuple[bytes, list]:
    """The diagram shown on the page, without its legend (the page shows it as text beside the image,
    :func:`key_html`), and the legend. Cached on ``key`` (``_results`` and ``_view`` are not hashed: the
    key says what they are, :func:`figure_key`): a rerun that does not change what it draws, a page switch,
    or another session on the same case, shows it without drawing. One PNG is about 30-120 kB; at most
    64 are kept."""
    return figure_png(kind, _results, dims, names, system, plots.SCREEN_DPI, legend=False, view=_view)


def _compare_panels(results: list, dims: tuple, names: tuple, system: str) -> list[tuple[bytes, list]]:
    """The two panels of the COLM-vs-PIM impulse diagram, each drawn (and cached) on its own: a change that
    leaves one result and the shared scale alone (a PIM input, mostly) draws the other panel only."""
    view = plots.compare_impulse_view(results[0], results[1], dims)
    out = []
    for res, what in zip(results, ("impulse_colm", "impulse_pim")):
        key = json.dumps({"panel": what, "drawn": plots.drawn_key(res, what), "view": view})
        out.append(_screen_png("compare_panel", key, dims, names, system, [res], view))
    return out


def print_png(kind: str, sources_json: str, dims: tuple, names: tuple, system: str) -> bytes:
    """The diagram for a report, at :data:`workbench.plots.PRINT_DPI`: what a PNG download button makes when
    clicked. It runs outside the page script, so it solves with crashcalc itself (no Streamlit)."""
    return figure_png(kind, _results_of(sources_json, lambda c: cs.run(cs.prepare(c))), dims, names, system,
                      plots.PRINT_DPI)[0]


def _swatch_html(sw: dict) -> str:
    """A 30 x 14 px picture of a legend handle (:func:`workbench.plots.legend_key`), in CSS (st.html
    keeps inline styles but not SVG)."""
    box = "display:inline-block;flex:none;box-sizing:border-box;"
    if sw["kind"] == "patch":
        return (f'<span style="{box}width:28px;height:11px;background:{sw["face"]};'
                f'border:2px solid {sw["edge"]}"></span>')
    if sw["kind"] == "marker":
        fill = {"left": f"linear-gradient(90deg,{sw['edge']} 50%,#fff 50%)", "full": sw["edge"]}.get(sw["fill"], "#fff")
        return (f'<span style="{box}width:28px;height:12px;text-align:center">'
                f'<span style="{box}width:12px;height:12px;border-radius:50%;border:2px solid {sw["edge"]};'
                f'background:{fill}"></span></span>')
    width = max(2, round(min(sw["width"], 6.0) * 1.1))
    return (f'<span style="{box}width:28px;height:0;border-top:{width}px {"dashed" if sw["dashed"] else "solid"} '
            f'{sw["color"]}"></span>')


def key_html(key: list[dict], headings: bool = False) -> str:
    """The legend of a diagram as HTML (its texts escaped): the title, then one row per handle."""
    out = []
    for section in key:
        if headings and section["axes_title"]:
            out.append(f'<div style="font-weight:600;margin-top:0.4rem">{html.escape(section["axes_title"])}</div>')
        if section["title"]:
            out.append(f'<div style="white-space:pre-wrap;margin:0.2rem 0">{html.escape(section["title"])}</div>')
        rows = "".join(f'<div style="display:flex;gap:0.5rem;align-items:center;margin:0.15rem 0">'
                       f'{_swatch_html(sw)}<span>{html.escape(text)}</span></div>' for sw, text in section["entries"])
        out.append(rows)
    return ('<div data-testid="crashcalc-diagram-key" style="font-size:0.875rem;line-height:1.35">'
            + "".join(out) + "</div>")


def diagrams(page: str, case: dict, sources: dict[str, list[tuple[dict, str | None]]]) -> None:
    """The page's diagrams: a selector, the chosen diagram with its key (drawn only when what it shows
    changes), and a PNG download of every diagram (drawn when clicked, at print resolution, with the key).

    ``sources`` gives, per key of :data:`DIAGRAMS` ``[page]``, the solved case(s) the diagram shows:
    (case, None) or (compare case, "colm" / "pim"). ``case`` names the files and gives the units,
    outlines and vehicle names.
    """
    specs = DIAGRAMS[page]
    system, dims, names = case.get("units", "US"), dims_of(case), vehicle_names(case)
    jsons = {k: json.dumps([[c, p] for c, p in sources[k]]) for k in specs}
    st.subheader("Diagrams")
    choice = _diagram_choice(page, specs)
    title, kind, _ = specs[choice]
    wide = kind == "compare_impulse"            # two panels side by side, the key under them
    shown, side = (st.container(), st.container()) if wide else st.columns([3, 2])
    with shown:
        legend = _show_diagram(title, kind, jsons[choice], dims, names, system)
    with side:
        if legend and wide:
            for col, section in zip(st.columns(len(legend)), legend):
                col.html(key_html([section], headings=True))
        elif legend:
            st.markdown("**Key**")
            st.html(key_html(legend))
        st.caption("PNG for a report (200 dpi, with the key), drawn when clicked:")
        cols = st.columns(len(specs)) if wide else [st] * len(specs)
        stem = export.file_stem(case)
        for col, (k, (label_, kind_, tag)) in zip(cols, specs.items()):
            col.download_button(f"PNG: {label_}", data=partial(print_png, kind_, jsons[k], dims, names, system),
                                file_name=f"{stem}_{tag}.png", mime="image/png", on_click="ignore",
                                key=f"png:{page}:{tag}")


def _show_diagram(title: str, kind: str, sources_json: str, dims: tuple, names: tuple, system: str) -> list:
    """The diagram's image(s), or an error message (never an exception: the tables stay); its key."""
    try:
        results = _results_of(sources_json, state.solve)
        if kind == "compare_impulse":
            panels = _compare_panels(results, dims, names, system)
        else:
            panels = [_screen_png(kind, figure_key(kind, sources_json, results), dims, names, system, results)]
    except Exception as exc:    # a diagram must never take the page (and its tables) down
        logging.getLogger(__name__).exception("diagram %s failed", kind)
        st.error(f"The diagram \"{title}\" could not be drawn: {exc}")
        return []
    if len(panels) > 1:
        st.caption("Impulse and PDOF, COLM (left) vs PIM (right): arrows and outlines to the same scale.")
    for col, (png, _) in zip(st.columns(len(panels)) if len(panels) > 1 else [st], panels):
        col.image(png, width="content", alt=title)
    return [section for _, key in panels for section in key]


def _diagram_choice(page: str, specs: dict) -> str:
    """The selector of the diagram shown (one at a time); the choice is kept across pages."""
    ss = st.session_state
    key, keep = f"diagram:{page}", f"diagram_choice:{page}"      # a widget's state ends with its page
    if ss.get(key) not in specs:
        ss[key] = ss.get(keep) if ss.get(keep) in specs else next(iter(specs))
    choice = st.segmented_control("Diagram", tuple(specs), format_func=lambda k: specs[k][0], key=key,
                                  required=True, label_visibility="collapsed")
    ss[keep] = choice
    return choice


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
