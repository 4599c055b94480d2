"""The What-if page's parts: one input over a range (a curve of the chosen outputs), two (a heat map), or the
impact center moved along a straight line on a vehicle (the article's Example 1 -> Example 2); the sweep
cached on what it evaluates; its figure, table and CSV.

The engine is :func:`crashcalc.sweep.sweep` (vectorized, chunked), through
:func:`workbench.jobs.tasks.sweep_plan`. A sweep of at most :data:`SYNC_POINTS` points is computed in the
script's thread (some milliseconds) and cached on the case and the plan; a larger one runs as a job on the
server's executor (:mod:`workbench.jobs`), its result kept by the same key and shared by the sessions, with a
progress bar and Cancel while it runs. The sweep's settings are the page's, kept for the session per sheet
and unit system; they are not part of the case (the case is what is swept).
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np
import streamlit as st

from crashcalc import case as cs
from crashcalc import sweep
from crashcalc.checks import CHECKS, CollisionError
from crashcalc.geometry import cosd, sind
from crashcalc.units import convert

from . import analysis, events, jobs, navigation, plots, session, sheet_choice
from .jobs import panel, tasks
from .text import plain
from .widgets import Form
from .workspace import canonical_json

MODES = {"one": "One input (curves)", "two": "Two inputs (heat map)", "line": "C along a line (curves)"}
#: Most steps of an axis, and most points of a grid, that the page offers.
MAX_STEPS = 2001
MAX_GRID = 251
#: Most points of a sweep computed in the script's thread (about 10 ms: a 100 x 100 PIM grid took 9 ms,
#: benchmarks/README.md); a larger one is a job on the server's executor, with progress and Cancel (the
#: largest, 251 x 251 PIM points, took 43 ms on an idle core).
SYNC_POINTS = 10_000
#: Seconds a page waits for its new sweep job before it shows the job's panel (most end sooner).
FIRST_WAIT = 0.5
#: The first word of a sweep job's key.
KIND = "sweep"
#: The article's impact centers of vehicle 2: Example 1 (Fig. 8), C 2.6 ft left of the CG, and Example 2
#: (Fig. 10), C over the rear wheel, as (distance d [ft], angle phi [deg]) from the CG.
EXAMPLE1_C, EXAMPLE2_C = (2.6, 90.0), (6.9, 159.4)
PRESET_OUTPUTS = ("delta_v.0", "delta_v.1", "energy.loss", "yaw_rate.0", "yaw_rate.1")
DEFAULT_AXES = {"pim": ("restitution", "impulse_ratio_pct"), "colm": ("vehicles.0.drag_factor",
                                                                       "vehicles.1.drag_factor")}


# ------------------------------------------------------------------ page state --
#
# The settings are kept per scope, the sheet and the unit system ("pim:US"): a range typed in feet is never
# read in metres after a switch of units.

def scope(form: Form) -> str:
    return f"{form.sheet}:{form.system}"


def _keys(where: str, name: str) -> tuple[str, str]:
    return f"whatif:{where}:{name}", f"_whatif:{where}:{name}"


def value(where: str, name: str, default=None):
    """A setting of the page in scope ``where`` (kept for the session)."""
    _, store = _keys(where, name)
    return st.session_state.get(store, default)


def _set(where: str, name: str, v) -> None:
    st.session_state[_keys(where, name)[1]] = v


def kept(widget, where: str, name: str, default, page: str, *args, **kwargs):
    """A page-setting widget whose value outlives the page (Streamlit forgets the state of a widget that a
    run does not show); returns its value."""
    key, store = _keys(where, name)
    ss = st.session_state
    ss[key] = ss.get(store, default)
    widget(*args, key=key, on_change=_keep, args=(key, store, page), **kwargs)
    return ss[key]


@events.safe
def _keep(key: str, store: str, page: str) -> None:
    navigation.note_commit(page)
    st.session_state[store] = st.session_state[key]


def suggested_range(path: str, current: float | None) -> tuple[float, float]:
    """A range around an input's value, inside its valid range: [0, 1] for e, +-30 deg for an angle,
    +-50 % otherwise (the field's bounds where the range would leave them)."""
    f = cs.field_for(path)
    v = 0.0 if current is None else float(current)
    if f.kind == "angle":
        lo, hi = v - 30.0, v + 30.0
    elif v == 0.0:
        lo, hi = 0.0, 1.0
    else:
        lo, hi = v - 0.5 * abs(v), v + 0.5 * abs(v)
    if path == "restitution":
        lo, hi = 0.0, 1.0
    if f.low is not None:
        lo = max(lo, f.low)
    if f.high is not None:
        hi = min(hi, f.high)
    return float(f"{lo:.6g}"), float(f"{hi:.6g}")


def _current(draft: dict, path: str):
    try:
        v = cs.get_path(draft, path)
    except KeyError:
        return None
    return float(v) if cs.is_number(v) else None


@events.safe
def _on_path(where: str, axis: str, page: str, draft_text: str) -> None:
    """A new input for an axis: its range suggested around the case's value."""
    navigation.note_commit(page)
    key, store = _keys(where, f"{axis}.path")
    path = st.session_state[key]
    if path == st.session_state.get(store):
        return
    st.session_state[store] = path
    lo, hi = suggested_range(path, _current(json.loads(draft_text), path))
    _set(where, f"{axis}.low", lo)
    _set(where, f"{axis}.high", hi)


# ------------------------------------------------------------------ the settings --

@dataclass(frozen=True)
class Plan:
    """What a sweep evaluates: the mode, its axes (path, low, high, steps) or line, and the outputs."""

    mode: str
    axes: tuple[tuple[str, float, float, int], ...] = ()
    line: tuple = ()                   # (vehicle, forward0, left0, forward1, left1, steps)
    outputs: tuple[str, ...] = ()

    def to_json(self) -> str:
        return json.dumps([self.mode, self.axes, self.line, self.outputs])


def _axis_inputs(form: Form, axis: str, options: dict[str, str], default: str, mode: str) -> tuple | None:
    where, page = scope(form), form.page
    draft = form.entry.draft
    path = value(where, f"{axis}.path")
    if path not in options:
        path = default if default in options else next(iter(options), None)
        if path is None:
            return None
        _set(where, f"{axis}.path", path)
        lo, hi = suggested_range(path, _current(draft, path))
        _set(where, f"{axis}.low", lo)
        _set(where, f"{axis}.high", hi)
    cols = st.columns([3, 2, 2, 1.7])             # the number fields keep their +/- at 1024 px
    key, _ = _keys(where, f"{axis}.path")
    st.session_state[key] = path
    cols[0].selectbox(f"Input {1 if axis == 'a' else 2}", tuple(options), format_func=options.get, key=key,
                      on_change=_on_path, args=(where, axis, page, canonical_json(draft)))
    lo = kept(cols[1].number_input, where, f"{axis}.low", None, page, "From", value=None, format="%.6g")
    hi = kept(cols[2].number_input, where, f"{axis}.high", None, page, "To", value=None, format="%.6g")
    most, usual = (MAX_STEPS, 51) if mode == "one" else (MAX_GRID, 31)
    steps = kept(cols[3].number_input, where, f"{axis}.steps.{mode}", usual, page, "Steps", value=None,
                 min_value=1, max_value=most, step=1)
    if lo is None or hi is None or steps is None:
        return None
    return (path, float(lo), float(hi), int(steps))


def _line_inputs(form: Form) -> tuple | None:
    where, page = scope(form), form.page
    unit = analysis.unit("length", form.system)
    top = st.columns(2)                           # two rows: six fields in one lost their +/- at 1024 px
    vehicle = kept(top[0].selectbox, where, "line.vehicle", 1, page, "C of", (0, 1),
                   format_func=lambda i: f"Vehicle {i + 1}")
    steps = kept(top[1].number_input, where, "line.steps", 41, page, "Steps", value=None, min_value=2,
                 max_value=MAX_STEPS, step=1)
    cols = st.columns(4)
    names = (("f0", "From: forward"), ("l0", "From: left"), ("f1", "To: forward"), ("l1", "To: left"))
    vals = [kept(col.number_input, where, f"line.{n}", None, page, f"{label} [{unit}]", value=None, format="%.4g")
            for col, (n, label) in zip(cols, names)]
    st.caption("C's position in the vehicle's frame, from its CG: forward along its heading, left positive. The "
               "case's C (d and \u03c6) is replaced along the line; everything else stays.")
    if any(v is None for v in vals) or steps is None:
        return None
    return (int(vehicle), *(float(v) for v in vals), int(steps))


def settings(form: Form) -> Plan | None:
    """The sweep's settings on the page; None while one is missing."""
    where, page = scope(form), form.page
    draft = form.entry.draft
    modes = MODES if form.sheet == "pim" else {k: v for k, v in MODES.items() if k != "line"}
    if value(where, "mode") not in modes:
        _set(where, "mode", "one")
    mode = kept(st.segmented_control, where, "mode", "one", page, "Sweep", tuple(modes), format_func=modes.get,
                required=True)
    options = analysis.input_options(draft, form.sheet, form.system)
    a_default, b_default = DEFAULT_AXES[form.sheet]
    if mode == "line":
        line, axes = _line_inputs(form), ()
        if line is None:
            return None
    else:
        line = ()
        one = _axis_inputs(form, "a", options, a_default, mode)
        two = _axis_inputs(form, "b", options, b_default, mode) if mode == "two" else None
        if one is None or (mode == "two" and two is None):
            return None
        axes = (one,) if mode == "one" else (one, two)
    outs = output_choice(form)
    return Plan(mode, axes, line, tuple(outs)) if outs else None


def output_choice(form: Form) -> list[str]:
    options = analysis.result_options(form.sheet, form.system)
    default = [p for p in sweep.DEFAULT_OUTPUTS[form.sheet] if p in options]
    chosen = [p for p in value(scope(form), "outputs", default) or () if p in options] or default
    _set(scope(form), "outputs", chosen)
    return list(kept(st.multiselect, scope(form), "outputs", chosen, form.page, "Outputs", tuple(options),
                     format_func=options.get))


def preset_button(form: Form) -> None:
    st.button("Example 1 \u2192 Example 2: C along vehicle 2's side", key="whatif_preset", **events.on_click(preset, form.page),
              help="The article's two PIM examples differ only in where C is on vehicle 2: "
                                      "2.6 ft left of its CG (Fig. 8), then over its rear wheel (Fig. 10). This "
                                      "moves C on the straight line between them and plots \u0394V, the energy "
                                      "loss and the yaw rates (on the PIM sheet's case: load Example 1 or 2 for "
                                      "the article's).")


def example_line() -> tuple[float, float, float, float]:
    """Vehicle 2's C in Example 1 and in Example 2 as (forward, left) [ft] in its frame."""
    (d1, p1), (d2, p2) = EXAMPLE1_C, EXAMPLE2_C
    return (d1 * float(cosd(p1)), d1 * float(sind(p1)), d2 * float(cosd(p2)), d2 * float(sind(p2)))


@events.handler
def preset(page: str) -> None:
    """Set up the article's example of C along vehicle 2's side"""
    navigation.note_commit(page)
    sheet_choice.choose("pim")
    ws = session.workspace()
    factor = 1.0 if ws.units == "US" else float(convert(1.0, "length", "US", "SI"))
    f0, l0, f1, l1 = (x * factor for x in example_line())
    for name, v in (("mode", "line"), ("line.vehicle", 1), ("line.f0", f0), ("line.l0", l0), ("line.f1", f1),
                    ("line.l1", l1), ("line.steps", 41), ("outputs", list(PRESET_OUTPUTS))):
        _set(f"pim:{ws.units}", name, v)


# ------------------------------------------------------------------ evaluating --

@dataclass(frozen=True)
class Swept:
    """A sweep's table and the x of a line sweep (distance along it), or why there is none."""

    table: sweep.Table | None = None
    x: tuple = ()
    error: str = ""


def _failure(field: str, message: str, text: str) -> Swept:
    label = analysis.input_label(field) if field else ""
    return Swept(error=f"{label}: {message}" if label and label != field else text)


@st.cache_resource(max_entries=64, show_spinner=False)
def _sweep_json(draft_text: str, plan_text: str) -> Swept:
    try:
        table, x = tasks.sweep_plan(json.loads(draft_text), json.loads(plan_text))
    except (cs.InputError, CollisionError, ValueError) as exc:
        return _failure(getattr(exc, "field", ""), getattr(exc, "message", str(exc)), str(exc))
    return Swept(table, x)


def evaluate(draft: dict, plan: Plan) -> Swept:
    """The sweep of a (valid) draft in the script's thread, computed once per distinct case and plan (a
    sweep of at most :data:`SYNC_POINTS` points)."""
    return _sweep_json(canonical_json(draft), plan.to_json())


def points(plan: Plan) -> int:
    """The points a plan evaluates [-]."""
    return tasks.sweep_points(json.loads(plan.to_json()))


def job_key(draft: dict, plan: Plan) -> str:
    """What a sweep job's result depends on: the case and the plan."""
    return f"{KIND}:" + json.dumps([canonical_json(draft), plan.to_json()], separators=(",", ":"))


def _submit(key: str, draft_text: str, plan_text: str) -> str:
    """Hand the sweep to the job executor; "" or why it could not (the queue is full)."""
    try:
        panel.submit(key, tasks.sweep_plan, json.loads(draft_text), json.loads(plan_text))
    except jobs.Busy as exc:
        return str(exc)
    return ""


@events.handler
def run_again(entry_id: str, key: str, draft_text: str, plan_text: str, page: str) -> None:
    """Run the sweep

    Run (again) pressed. Applied after the values typed with the click: when they changed the case, the
    page starts the sweep of the case on screen by itself, so this one is not submitted. The first line is
    what a failure message says failed (:func:`workbench.events.guarded`)."""
    navigation.note_commit(page)
    if canonical_json(session.workspace().entry(entry_id).draft) != draft_text:
        return
    problem = _submit(key, draft_text, plan_text)
    if problem:
        session.flash("warning", plain(problem), "whatif")


@events.safe
def cancel_sweep(page: str) -> None:
    """Cancel, in the job panel's fragment (whose reruns do not apply recorded actions): called at once."""
    navigation.note_commit(page)
    panel.cancel()


def progress_text(status: jobs.Status) -> str:
    p = status.progress
    return f"Sweep: {p.done:,} of {p.total:,} points evaluated" if p.total else "Sweep: starting\u2026"


def swept(form: Form, plan: Plan) -> Swept | None:
    """The sweep the page shows: at once for a small one; a large one as a job (None while it waits or runs,
    the job's panel shown meanwhile)."""
    draft = form.entry.draft
    if points(plan) <= SYNC_POINTS:
        return evaluate(draft, plan)
    problem = panel.settings_error()
    if problem:
        return Swept(error=problem)
    key, draft_text, plan_text = job_key(draft, plan), canonical_json(draft), plan.to_json()
    if (done := panel.result(key)) is not None:
        return Swept(*done)
    current = panel.status()
    if current is None or current.key != key or current.state == "done":     # (done: its result since dropped)
        if current is not None and current.active and not current.key.startswith(f"{KIND}:"):
            st.info("This session's Monte Carlo is running (Uncertainty page): a session runs one job at a time. "
                    "The sweep starts when you press the button below, which stops the Monte Carlo.")
            st.button("Stop the Monte Carlo and sweep", key="whatif_run",
                      **events.on_click(run_again, form.entry.id, key, draft_text, plan_text, form.page))
            return None
        problem = _submit(key, draft_text, plan_text)
        if problem:
            st.warning(plain(problem))
            return None
        current = panel.wait(FIRST_WAIT)
        if (done := panel.result(key)) is not None:
            return Swept(*done)
    if current.active:
        panel.progress_panel(current, progress_text, on_cancel=cancel_sweep, args=(form.page,), cancel_key="whatif_cancel")
        return None
    if current.state == "failed":
        return _failure(current.field, current.message, current.error)
    session.show_flash("whatif")
    st.warning(f"The sweep of {points(plan):,} points was "
               + ("stopped: it ran for longer than a job may on this server." if current.state == "timed_out"
                  else "cancelled."))
    st.button("Run the sweep", key="whatif_run", type="primary",
              **events.on_click(run_again, form.entry.id, key, draft_text, plan_text, form.page))
    return None


# ------------------------------------------------------------------ results --

def axis_paths(plan: Plan) -> list[str]:
    """The case paths a plan moves (a line: C's forward and lateral coordinates)."""
    if plan.mode == "line":
        base = f"vehicles.{plan.line[0]}.impact_point"
        return [f"{base}.0", f"{base}.1"]
    return [a[0] for a in plan.axes]


def labels(table: sweep.Table, plan: Plan, method: str, system: str) -> dict[str, str]:
    """Column -> label with unit: the inputs moved by their field's label, the outputs by the sheet's
    (without its table's title where that is unique)."""
    moved = axis_paths(plan)
    outs = analysis.short_labels(method, [c for c in table.columns if c not in moved and c != "valid"], system)
    out = {}
    for c in table.columns:
        text = analysis.input_label(c) if c in moved else "Collision (valid)" if c == "valid" else outs[c]
        unit = table.units.get(c, "")
        out[c] = f"{text} [{unit}]" if unit else text
    return out


def frame(swept: Swept, plan: Plan, method: str, system: str):
    """The sweep's table with the columns labelled (and, for a line, the distance along it first)."""
    table = swept.table
    df = table.to_frame()
    names = labels(table, plan, method, system)
    df.columns = [names[c] for c in table.columns]
    if swept.x:
        df.insert(0, f"Along the line [{analysis.unit('length', system)}]", list(swept.x))
    return df


def show(form: Form, plan: Plan) -> None:
    shown = swept(form, plan)
    if shown is None:
        return
    if shown.table is None:
        st.error(f"**No sweep.** {plain(shown.error)}")
        return
    _show(form, plan, shown)


def _show(form: Form, plan: Plan, swept: Swept) -> None:
    table, method, system = swept.table, form.sheet, form.system
    invalid = int(np.count_nonzero(~table.data["valid"]))
    if plan.mode == "two":
        _heat_map(form, plan, swept)
    else:
        _curves(form, plan, swept)
    notes = []
    if invalid:
        notes.append(f"{invalid:,} of {table.data['valid'].size:,} points are not collisions (no values).")
    for code, count in table.warnings.items():
        info = CHECKS.get(code)
        notes.append(f"{info.title if info else code}: {count:,} points.")
    if notes:
        st.caption("Checks: " + " ".join(plain(n) for n in notes))
    with st.expander(f"Table ({table.data['valid'].size:,} points)"):
        st.dataframe(frame(swept, plan, method, system), hide_index=True, width="stretch")
    from . import export
    draft = form.entry.draft
    st.download_button("CSV of the sweep", data=lambda: export.commented(draft, "What-if sweep", table.to_csv()),
                       file_name=f"{export.file_stem(draft)}_whatif.csv", mime=export.CSV_MIME, on_click="ignore", key="whatif_csv",
                       help="Full precision, one row per point: the inputs, the outputs, valid.")


def _x_axis(plan: Plan, swept: Swept, names: dict[str, str], system: str):
    if plan.mode == "line":
        return list(swept.x), f"C moved along the line [{analysis.unit('length', system)}]"
    path = plan.axes[0][0]
    return swept.table.data[path].tolist(), names[path]


def _curves(form: Form, plan: Plan, swept: Swept) -> None:
    method, system, table = form.sheet, form.system, swept.table
    names = labels(table, plan, method, system)
    x, x_label = _x_axis(plan, swept, names, system)
    short = analysis.short_labels(method, plan.outputs, system)
    series = [plots.Series(short[o], table.units.get(o, ""), tuple(table.data[o].tolist())) for o in plan.outputs]
    marks = (x[0], x[-1]) if plan.mode == "line" else ()
    analysis.show_figure(_png("curves", canonical_json(form.entry.draft) + plan.to_json(), x, x_label, series,
                              marks, analysis.panels_per_row(2)), "curves")
    if plan.mode == "line":
        st.caption("Dotted: the ends of the line. With the article's Example 1 or 2 on the PIM sheet and the "
                   "Example 1 \u2192 Example 2 line, the left end is Example 1 (Fig. 8) and the right end "
                   "Example 2 (Fig. 10).")


def _heat_map(form: Form, plan: Plan, swept: Swept) -> None:
    method, system, table = form.sheet, form.system, swept.table
    options = {o: analysis.result_label(method, o, system) for o in plan.outputs}
    shown = kept(st.selectbox, scope(form), "heat", plan.outputs[0], form.page, "Heat map of", tuple(options),
                 format_func=options.get)
    if shown not in options:
        shown = plan.outputs[0]
    names = labels(table, plan, method, system)
    (pa, *_), (pb, *_) = plan.axes
    n1, n2 = table.shape
    y = table.data[pa].reshape(n1, n2)[:, 0]
    x = table.data[pb].reshape(n1, n2)[0, :]
    z = table.data[shown].reshape(n1, n2)
    analysis.show_figure(_png("heat", canonical_json(form.entry.draft) + plan.to_json() + shown, x.tolist(),
                              names[pb], [y.tolist(), z, names[pa], names[shown]], ()), "heat map")
    if np.isnan(z).any():
        st.caption("Grey: points that are not collisions.")


@st.cache_data(max_entries=32, show_spinner=False)
def _png(kind: str, key: str, _x, _x_label, _series, _marks, per_row: int = 2) -> bytes | None:
    """The sweep's figure as a PNG (curves: ``per_row`` panels to a row), cached on ``key`` (what it shows)."""
    if kind == "curves":
        return analysis.figure_png(lambda: plots.curves_figure(_x, _x_label, _series, _marks, per_row=per_row))
    y, z, y_label, z_label = _series
    return analysis.figure_png(lambda: plots.heatmap_figure(_x, y, z, _x_label, y_label, z_label))
