"""Planar impact (PIM) sheet, as the article's Figs. 8 and 10: final velocities and yaw rates from
initial ones, with e and mu at the impact center C."""

import streamlit as st

from workbench import sheets, state, ui

SLOT = "pim"
ui.header("Planar impact (PIM)", SLOT,
          "Initial velocities and yaw rates, impact center C, crush plane \u0393, restitution e and impulse "
          "ratio \u03bc \u2192 final velocities, yaw rates, energy loss, impulse, \u0394V and PDOF: the sheets "
          "of Figs. 8 and 10 of Brach & Brach (2007).")
case = state.cases()[SLOT]

# ------------------------------------------------------------------ inputs --
with st.container(border=True):
    ui.case_name(case, SLOT)
    forms = st.columns(4)
    with forms[0]:
        ui.size_choice(case, SLOT)
    with forms[1]:
        ui.choice(SLOT, "inertia", "Yaw inertia given as", {"inertia": "Inertia I", "radius": "Gyration radius k"},
                  state.inertia_form(case), state.to_inertia_form)
    with forms[2]:
        ui.choice(SLOT, "velocity", "Initial velocity given as", {"xy": "vx, vy", "polar": "Speed, direction"},
                  state.velocity_form(case), state.to_velocity_form)
    with forms[3]:
        ui.choice(SLOT, "ratio", "Impulse ratio \u03bc given as", {"percent": "% of \u03bc0", "absolute": "Value"},
                  state.ratio_form(case), state.to_ratio_form,
                  help="\u03bc0 is the critical ratio: the tangential relative velocity at C ends at zero.")
    cols = st.columns(3)
    for i, col in enumerate(cols[:2]):
        with col:
            st.markdown(f"**Vehicle {i + 1}**")
            v = f"vehicles.{i}."
            ui.text(case, SLOT, v + "name", "Name")
            pair = st.columns(2)
            ui.size_input(case, SLOT, v, container=pair[0])
            if state.inertia_form(case) == "inertia":
                ui.number(case, SLOT, v + "yaw_inertia", "Yaw inertia I", container=pair[1])
            else:
                ui.number(case, SLOT, v + "radius_of_gyration", "Radius of gyration k", container=pair[1])
            ui.number(case, SLOT, v + "heading", "Heading \u03b8 (front)")
            pair = st.columns(2)
            ui.number(case, SLOT, v + "impact_distance", "Distance d to C", container=pair[0])
            ui.number(case, SLOT, v + "impact_angle", "Angle \u03c6 to C", container=pair[1])
            pair = st.columns(2)
            if state.velocity_form(case) == "xy":
                ui.number(case, SLOT, v + "velocity.0", "Initial vx", container=pair[0])
                ui.number(case, SLOT, v + "velocity.1", "Initial vy", container=pair[1])
            else:
                ui.number(case, SLOT, v + "speed", "Initial speed v", container=pair[0])
                ui.number(case, SLOT, v + "direction", "Direction of motion", container=pair[1])
            ui.number(case, SLOT, v + "yaw_rate", "Initial yaw rate \u03c9", default=0.0)
    with cols[2]:
        st.markdown("**Impact**")
        ui.number(case, SLOT, "restitution", "Restitution e", default=0.0)
        if state.ratio_form(case) == "percent":
            ui.number(case, SLOT, "impulse_ratio_pct", "Impulse ratio \u03bc, % of \u03bc0", default=100.0)
        else:
            ui.number(case, SLOT, "impulse_ratio", "Impulse ratio \u03bc")
        ui.number(case, SLOT, "crush_angle", "Crush angle \u0393", default=0.0)
        if state.size_form(case) == "weight":
            ui.number(case, SLOT, "g", "Gravity g", default=state.gravity(case))
    ui.dims_inputs(case, SLOT)

# ----------------------------------------------------------------- results --
result = ui.solved(case)
if result is not None:
    ui.show_warnings(result.warnings)
    tables = sheets.pim_tables(result, case)
    by_key = {t.key: t for t in tables}
    st.subheader("Results")
    left, right = st.columns(2)
    with left:
        ui.show_table(by_key["constants"])
    with right:
        for key in ("initial", "final"):
            ui.show_table(by_key[key])
    ui.show_tables([by_key["speeds"], by_key["impulse"]])
    ui.show_table(by_key["energy"])
    ui.diagrams("pim", case, {key: [(case, None)] for key in ui.DIAGRAMS["pim"]})
    ui.downloads(case, tables, result.warnings, page="pim")
