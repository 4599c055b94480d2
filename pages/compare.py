"""COLM vs PIM on the same collision, as the article's Table 1."""

import streamlit as st

from workbench import sheets, state, ui

ui.header("Compare COLM vs PIM", "compare",
          "The point-mass solution of the COLM sheet beside planar impact mechanics on the same collision, "
          "as Table 1 of Brach & Brach (2007). Edit the inputs on the two sheets' pages.")
colm, pim = state.cases()["colm"], state.cases()["pim"]
mode = ui.compare_mode()
try:
    both = state.compare_case(colm, pim)
except ValueError as exc:
    both = None
    st.error(str(exc))

if both is not None and mode == "colm":
    st.caption("Compare case: the COLM sheet's masses, travel to rest and approach directions; the PIM sheet's "
               "yaw inertias, headings, impact center C, yaw rates, e, \u03bc and \u0393 (method \"compare\"). "
               "PIM starts from the COLM impact velocities.")
    if float(colm.get("crush_angle") or 0.0) != float(pim.get("crush_angle") or 0.0):
        st.info(f"The sheets give different crush angles (COLM \u0393 = {colm.get('crush_angle') or 0.0:g}\u00b0, "
                f"PIM \u0393 = {pim.get('crush_angle') or 0.0:g}\u00b0): the comparison uses the PIM sheet's "
                "for both methods.")
    res = ui.solved(both)
    pair = None if res is None else (res["colm"], res["pim"])
    sources, inputs = [(both, "colm"), (both, "pim")], None
elif both is not None:
    st.caption("The COLM sheet's solution beside the PIM sheet's solution, each with its own inputs. With the "
               "article's examples loaded this reproduces Table 1, whose PIM columns used the PIM sheets' inputs "
               "(v2 = 73.14 ft/s, m = 77.71 lb-s\u00b2/ft) rather than the COLM solution's.")
    res_c, res_p = ui.solved(colm), ui.solved(pim)
    pair = None if res_c is None or res_p is None else (res_c, res_p)
    sources, inputs = [(colm, None), (pim, None)], [("COLM sheet", colm), ("PIM sheet", pim)]
else:
    pair = None

if pair is not None:
    ui.show_warnings(pair[0].warnings, "COLM: ")
    ui.show_warnings(pair[1].warnings, "PIM: ")
    table = sheets.compare_table(*pair)
    ui.show_compare(table)
    ui.diagrams("compare", both, {"compare_impulse": sources, "configuration": sources[1:],
                                  "velocity_colm": sources[:1], "velocity_pim": sources[1:]})
    ui.downloads(both, [table], (*pair[0].warnings, *pair[1].warnings), inputs, page="compare")
