"""The goal seek panel: "Solve [input] so that [result] = [value]" with :func:`crashcalc.seek.seek`.

The solved input is written into the case (the form reseeds), and a message
says what was found; when no value reaches the target, the message says so in
the form's words (labels, not case paths).
"""

from __future__ import annotations

import streamlit as st

from crashcalc import case as cs
from crashcalc.seek import NoSolution, seek
from crashcalc.units import DISPLAY_SUFFIX, label

from . import events, navigation, session
from .text import plain
from .widgets import Form


def colm_choices(form: Form) -> tuple[dict[str, str], dict[str, str]]:
    """Goal-seek inputs (case paths of the COLM sheet's current input forms, per vehicle: only the numbers
    the form shows, so a vehicle whose separation is a speed offers that speed, not a drag factor, and a
    fixed object offers none) and results, with labels."""
    system = form.system
    disp, sp, sd = DISPLAY_SUFFIX[system], label("speed", system), label("speed_display", system)
    size = ("weight", "weight W") if form.forms["size"] == "weight" and system == "US" else ("mass", "mass m")
    rest = ([("rest.0", "travel x"), ("rest.1", "travel y")] if form.forms["rest"] == "xy"
            else [("rest_distance", "travel d"), ("departure_angle", "direction \u03c6")])
    separation = {"rest": [("drag_factor", "drag factor f"), *rest],
                  "speed": [("separation_speed", "separation speed V"), ("departure_angle", "direction \u03c6")],
                  "travel": [("departure_angle", "direction \u03c6")]}
    movers = (0,) if form.forms.get("object") == "fixed" else (0, 1)
    vary = {}
    for i in movers:
        fields = [size, *separation.get(form.forms.get(f"separation.{i}", "rest"), separation["rest"]),
                  ("approach_angle", "approach angle \u03b8")]
        vary.update({f"vehicles.{i}.{k}": f"{name}, veh {i + 1}" for k, name in fields})
    vary["crush_angle"] = "crush angle \u0393"
    outputs = [("impact_speed", "impact speed v", sp), (f"impact_speed{disp}", "impact speed v", sd),
               ("delta_v", "\u0394V", sp), ("pdof", "PDOF", "deg"), ("edr_delta_v", "EDR \u0394V", sp)]
    targets = {"restitution": "e", "impulse_ratio": "\u03bc", "energy.loss_pct": "energy loss [%]",
               **{f"{k}.{i}": f"{name}, veh {i + 1} [{u}]" for i in movers for k, name, u in outputs}}
    return vary, targets


def panel(form: Form, vary: dict[str, str], targets: dict[str, str], default_vary: str,
          default_target: str) -> None:
    ss = st.session_state
    for key, options, default in (("seek_vary", vary, default_vary), ("seek_target", targets, default_target)):
        if ss.get(key) not in options:
            ss[key] = default if default in options else next(iter(options))
    if "seek_value" not in ss:
        ss["seek_value"] = 0.0
    page = form.page
    with st.container(border=True, key="seek_panel"):
        st.markdown("**Goal seek** (the article finds f1 so that e = 0 with a spreadsheet search)")
        c = st.columns([3, 3, 2, 1], vertical_alignment="bottom")
        c[0].selectbox("Solve input", tuple(vary), format_func=vary.get, key="seek_vary",
                       on_change=navigation.note_commit, args=(page,))
        c[1].selectbox("so that result", tuple(targets), format_func=targets.get, key="seek_target",
                       on_change=navigation.note_commit, args=(page,))
        c[2].number_input("equals", key="seek_value", format="%.4f", step=0.01,
                          on_change=navigation.note_commit, args=(page,))
        c[3].button("Solve", **events.on_click(goal_seek, form.entry.id, vary, targets, page),
                    type="primary", width="stretch", key="seek_solve")
        session.show_flash("seek")


@events.handler
def goal_seek(entry_id: str, vary: dict[str, str], targets: dict[str, str], page: str) -> None:
    """Run the goal seek"""
    navigation.note_commit(page)
    ss = st.session_state
    ws = session.workspace()
    entry = ws.entry(entry_id)
    path, target, value = ss["seek_vary"], ss["seek_target"], ss["seek_value"]
    if value is None:
        session.flash("error", "**Goal seek:** enter the value the result should reach.", "seek")
        return
    solution = session.solve(entry.draft)
    if solution.problems:
        session.flash("error", "**Goal seek:** fix the case's inputs first (they are marked in red).", "seek")
        return
    try:
        res = seek(entry.draft, path, target, float(value))
    except NoSolution as exc:
        session.flash("error", f"**Goal seek found no solution.** No value of {plain(vary[path])} in "
                               f"{plain(exc.range_text)} makes {plain(targets[target])} = {value:g}: "
                               f"{plain(exc.span.replace('it ranges', targets[target] + ' ranges'))}.", "seek")
        return
    except (cs.InputError, ValueError) as exc:
        where = vary.get(getattr(exc, "field", ""), "")
        text = exc.for_web(where) if isinstance(exc, cs.InputError) else str(exc)
        session.flash("error", f"**Goal seek found no solution.** {plain(text)}", "seek")
        return
    ws.update(entry_id, res.case)
    achieved = round(res.achieved, 9) + 0.0          # -5.7e-17 is shown as 0
    session.flash("success", f"**Goal seek:** {plain(vary[path])} = {res.value:.6g} gives "
                             f"{plain(targets[target])} = {achieved:.6g} (target {value:g}). The input field now "
                             "holds this value.", "seek")
