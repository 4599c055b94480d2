"""Point mass (COLM) sheet, as the article's Fig. 3: skid to stop, then conservation of linear momentum."""

import streamlit as st

from workbench import diagrams, layout, seek_panel, session, tables, widgets
from workbench.layout import In
from workbench.widgets import Form

layout.header("Point mass (COLM)",
              "Post-impact travel to rest \u2192 separation speeds (skid to stop) \u2192 impact speeds "
              "(conservation of linear momentum), with restitution, impulse, energy, \u0394V and PDOF: the sheet "
              "of Fig. 3 of Brach & Brach (2007).")
form = Form("colm")
sources = diagrams.sheet_sources("colm", form.entry.draft)
diagrams.prefetch("colm", form.entry.draft, sources)       # drawn on the other core while the page shows the rest
SEPARATION = {"rest": "Travel to rest", "speed": "Separation speed", "travel": "Travel segments"}
fixed = layout.is_fixed(form)
closure = layout.colm_closure(form)
movers = (0,) if fixed else (0, 1)


def vehicle_items(i: int) -> list:
    """Vehicle i's numbers in its input forms (a fixed vehicle 2 has its size only)."""
    if i not in movers:
        return layout.fixed_items(form)
    size = In("Weight W", "weight") if form.system == "US" and form.forms["size"] == "weight" else In("Mass m", "mass")
    separation = form.forms[f"separation.{i}"]
    items = [size]
    if separation == "rest":
        items += [In("Drag factor f", "drag_factor"),
                  (In("Travel to rest x", "rest.0"), In("Travel to rest y", "rest.1")) if form.forms["rest"] == "xy"
                  else (In("Travel to rest d", "rest_distance"), In("Direction \u03c6", "departure_angle"))]
    elif separation == "speed":
        items.append((In("Separation speed V", "separation_speed"), In("Direction \u03c6", "departure_angle")))
    else:
        items.append(In("Direction \u03c6 after impact", "departure_angle"))
    items.append(In("Approach angle \u03b8", "approach_angle"))
    if form.forms["heading"] == "given":
        items.append(In("Heading", "heading"))
    items.append(In("Rotation, separation to rest", "rotation"))
    if closure:
        items.append(In("Known impact speed v", "impact_speed", "optional"))
    return items + layout.crush_items(form, i, mode)


def before(i: int) -> None:
    layout.vehicle_kind(form, i)
    if i in movers:
        form.choice(f"separation.{i}", "Separation given by", SEPARATION,
                    help="Travel to rest with one drag factor (skid to stop, Eq. 3-4); a separation speed entered "
                         "directly (from video or a trajectory study); or the travel as segments of their own drag "
                         "factor, grade and braking share, in the order driven.")


def after(i: int) -> None:
    if i in movers and form.forms[f"separation.{i}"] == "travel":
        widgets.segments(form, i)
    form.problem(f"vehicles.{i}.rest")              # a separation in none (or two) of its forms
    layout.crush_extra(form, i, mode)


# ------------------------------------------------------------------ inputs --
with st.container(border=True):
    layout.case_fields(form)
    mode = layout.entry_mode("colm")
    rest = any(form.forms[f"separation.{i}"] == "rest" for i in movers)
    layout.choice_rows([
        lambda c: layout.size_choice(form, c),
        *([lambda c: form.choice("rest", "Travel to rest given as",
                                 {"xy": "x, y offsets", "polar": "Distance and direction"}, container=c)] if rest else []),
        lambda c: form.choice("heading", "Headings (for PDOF)", {"approach": "Along the approach", "given": "Given"},
                              container=c),
        lambda c: layout.crush_choice(form, c),
        lambda c: layout.axes_choice(form, c),
    ])
    layout.axes_note(form)
    gamma = "needed: n into the object" if fixed else "0 if empty (assumed)"
    impact = [In("Crush angle \u0393", "crush_angle", gamma),
              In("Gravity g", "g", f"{form.solution_gravity:.5g} if empty")]
    if closure:
        impact.append(In("Restitution e (assumed)", "restitution", "or a known speed"))
    layout.inputs(form, (vehicle_items(0), vehicle_items(1)), impact, mode, before=before, after=after)
    if closure and not fixed:
        st.caption("Collinear approach (rear-end, head-on): momentum along the line gives one equation, so give an "
                   "assumed restitution e or one vehicle's known impact speed; \u0393 is then taken along the line.")
    elif fixed:
        st.caption("Against a fixed object: give \u0393 (n from vehicle 1 into the object) and an assumed "
                   "restitution e or vehicle 1's known impact speed.")
    layout.outlines(form)
    layout.field_reference(form, form.shown_paths)

vary, targets = seek_panel.colm_choices(form)
seek_panel.panel(form, vary, targets, "vehicles.0.drag_factor", "restitution")

# ----------------------------------------------------------------- results --
result = layout.results(form)
if result is not None:
    tables.show_warnings(result.warnings)
    table_list = session.sheet_tables("colm", form.entry.draft, form.forms.get("axes", "crashcalc"))
    st.subheader("Results")
    layout.axes_note(form, "results")
    tables.show_tables(table_list)
    diagrams.diagrams("colm", form.entry.draft, sources)
    tables.downloads(form.entry.draft, table_list, result.warnings, page="colm")
