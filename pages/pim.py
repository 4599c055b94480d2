"""Planar impact (PIM) sheet, as the article's Figs. 8 and 10: final velocities and yaw rates from
initial ones, with e and mu at the impact center C."""

import streamlit as st

from workbench import diagrams, layout, session, tables
from workbench.layout import In
from workbench.widgets import Form

layout.header("Planar impact (PIM)",
              "Initial velocities and yaw rates, impact center C, crush plane \u0393, restitution e and impulse "
              "ratio \u03bc \u2192 final velocities, yaw rates, energy loss, impulse, \u0394V and PDOF: the "
              "sheets of Figs. 8 and 10 of Brach & Brach (2007).")
form = Form("pim")
sources = diagrams.sheet_sources("pim", form.entry.draft)
diagrams.prefetch("pim", form.entry.draft, sources)       # drawn on the other core while the page shows the rest
fixed = layout.is_fixed(form)
RATIO = {"percent": "% of \u03bc0", "absolute": "Value", "friction": "Available friction \u03bcf"}
RATIO_HELP = ("\u03bc0 is the critical ratio: the tangential relative velocity at C ends at zero. With the available "
              "friction \u03bcf at C, \u03bc = sign(\u03bc0) min(|\u03bc0|, \u03bcf): C sticks when |\u03bc0| \u2264 "
              "\u03bcf and slides throughout otherwise.")
POINT_HELP = ("C from the vehicle's CG: distance d and angle \u03c6 from its forward axis, or forward and lateral "
              "coordinates in the vehicle's frame (lateral to its left; to its right in SAE axes). With the "
              "vehicle's length and width given, C is checked against its outline.")


def vehicle_items(i: int) -> list:
    """Vehicle i's numbers in its input forms (a fixed vehicle 2 has its size only)."""
    if i == 1 and fixed:
        return layout.fixed_items(form)
    size = In("Weight W", "weight") if form.system == "US" and form.forms["size"] == "weight" else In("Mass m", "mass")
    inertia = (In("Yaw inertia I", "yaw_inertia") if form.forms["inertia"] == "inertia"
               else In("Radius of gyration k", "radius_of_gyration"))
    point = ((In("Distance d to C", "impact_distance"), In("Angle \u03c6 to C", "impact_angle"))
             if form.forms["point"] == "polar" else
             (In("C forward of the CG", "impact_point.0"),
              In("C right of the CG" if form.sae else "C left of the CG", "impact_point.1")))
    velocity = ((In("Initial vx", "velocity.0"), In("Initial vy", "velocity.1")) if form.forms["velocity"] == "xy"
                else (In("Initial speed v", "speed"), In("Direction of motion", "direction")))
    return [(size, inertia), In("Heading \u03b8 (front)", "heading"), point, velocity,
            In("Initial yaw rate \u03c9", "yaw_rate"), *layout.crush_items(form, i, mode)]


def before(i: int) -> None:
    layout.vehicle_kind(form, i)


def after(i: int) -> None:
    layout.crush_extra(form, i, mode)


# ------------------------------------------------------------------ inputs --
with st.container(border=True):
    layout.case_fields(form)
    mode = layout.entry_mode("pim")
    layout.choice_rows([
        lambda c: layout.size_choice(form, c),
        lambda c: form.choice("inertia", "Yaw inertia given as", {"inertia": "Inertia I", "radius": "Gyration radius k"},
                              container=c),
        lambda c: form.choice("velocity", "Initial velocity given as", {"xy": "vx, vy", "polar": "Speed, direction"},
                              container=c),
        lambda c: form.choice("ratio", "Impulse ratio \u03bc given as", RATIO, container=c, help=RATIO_HELP),
        lambda c: form.choice("point", "Impact center C given as", {"polar": "d, \u03c6", "frame": "Forward, lateral"},
                              container=c, help=POINT_HELP),
        lambda c: layout.crush_choice(form, c),
        lambda c: layout.axes_choice(form, c),
    ])
    layout.axes_note(form)
    ratio = {"percent": In("Impulse ratio \u03bc, % of \u03bc0", "impulse_ratio_pct"),
             "absolute": In("Impulse ratio \u03bc", "impulse_ratio", "empty: 100 % of \u03bc0"),
             "friction": In("Available friction \u03bcf", "available_friction", "empty: \u03bc = \u03bc0")}
    impact = [In("Restitution e", "restitution"), ratio[form.forms["ratio"]], In("Crush angle \u0393", "crush_angle")]
    if form.system == "US" and form.forms["size"] == "weight":
        impact.append(In("Gravity g", "g", f"{form.solution_gravity:.5g} if empty"))
    layout.inputs(form, (vehicle_items(0), vehicle_items(1)), impact, mode, before=before, after=after)
    layout.outlines(form, "Vehicle outlines (the diagrams, and the check that C lies on the outline)")
    layout.field_reference(form, form.shown_paths)

# ----------------------------------------------------------------- results --
result = layout.results(form)
if result is not None:
    tables.show_warnings(result.warnings)
    table_list = session.sheet_tables("pim", form.entry.draft, form.forms.get("axes", "crashcalc"))
    by_key = {t.key: t for t in table_list}
    st.subheader("Results")
    layout.axes_note(form, "results")
    left, right = st.columns(2)
    with left:
        tables.show_table(by_key["constants"])
    with right:
        for key in ("initial", "final"):
            tables.show_table(by_key[key])
    tables.show_tables([by_key["speeds"], by_key["impulse"]])
    tables.show_table(by_key["energy"])
    diagrams.diagrams("pim", form.entry.draft, sources)
    tables.downloads(form.entry.draft, table_list, result.warnings, page="pim")
