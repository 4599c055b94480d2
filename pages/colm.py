"""Point mass (COLM) sheet, as the article's Fig. 3: skid to stop, then conservation of linear momentum."""

import streamlit as st

from workbench import sheets, state, ui

SLOT = "colm"
ui.header("Point mass (COLM)", SLOT,
          "Post-impact travel to rest \u2192 separation speeds (skid to stop) \u2192 impact speeds (conservation "
          "of linear momentum), with restitution, impulse, energy, \u0394V and PDOF: the sheet of Fig. 3 of "
          "Brach & Brach (2007).")
case = state.cases()[SLOT]

# ------------------------------------------------------------------ inputs --
with st.container(border=True):
    ui.case_name(case, SLOT)
    forms = st.columns(3)
    with forms[0]:
        ui.size_choice(case, SLOT)
    with forms[1]:
        ui.choice(SLOT, "rest", "Travel to rest given as", {"xy": "x, y offsets", "polar": "Distance and direction"},
                  state.rest_form(case), state.to_rest_form)
    with forms[2]:
        ui.choice(SLOT, "heading", "Headings (for PDOF)", {"approach": "Along the approach", "given": "Given"},
                  state.heading_form(case), state.to_heading_form)
    cols = st.columns(3)
    for i, col in enumerate(cols[:2]):
        with col:
            st.markdown(f"**Vehicle {i + 1}**")
            v = f"vehicles.{i}."
            ui.text(case, SLOT, v + "name", "Name")
            ui.size_input(case, SLOT, v)
            ui.number(case, SLOT, v + "drag_factor", "Drag factor f")
            xy = st.columns(2)
            if state.rest_form(case) == "xy":
                ui.number(case, SLOT, v + "rest.0", "Travel to rest x", container=xy[0])
                ui.number(case, SLOT, v + "rest.1", "Travel to rest y", container=xy[1])
            else:
                ui.number(case, SLOT, v + "rest_distance", "Travel to rest d", container=xy[0])
                ui.number(case, SLOT, v + "departure_angle", "Direction \u03c6", container=xy[1])
            ui.number(case, SLOT, v + "approach_angle", "Approach angle \u03b8")
            if state.heading_form(case) == "given":
                ui.number(case, SLOT, v + "heading", "Heading")
            ui.number(case, SLOT, v + "rotation", "Rotation, separation to rest", default=0.0,
                      help="Only for the rotation check.")
    with cols[2]:
        st.markdown("**Impact**")
        ui.number(case, SLOT, "crush_angle", "Crush angle \u0393", default=0.0)
        ui.number(case, SLOT, "g", "Gravity g", default=state.gravity(case))
    ui.dims_inputs(case, SLOT)

vary, targets = ui.colm_seek_choices(case)
ui.seek_control(case, SLOT, vary, targets, "vehicles.0.drag_factor", "restitution")

# ----------------------------------------------------------------- results --
result = ui.solved(case)
if result is not None:
    ui.show_warnings(result.warnings)
    tables = sheets.colm_tables(result, case)
    st.subheader("Results")
    ui.show_tables(tables)
    ui.diagrams("colm", case, {key: [(case, None)] for key in ui.DIAGRAMS["colm"]})
    ui.downloads(case, tables, result.warnings, page="colm")
