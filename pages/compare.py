"""COLM vs PIM on the same collision, as the article's Table 1."""

import streamlit as st

from crashcalc import case as cs
from workbench import diagrams, layout, navigation, session, sheets, tables
from workbench.text import plain

layout.header("Compare COLM vs PIM",
              "The point-mass solution of the COLM sheet beside planar impact mechanics on the same collision, "
              "as Table 1 of Brach & Brach (2007). Edit the inputs on the two sheets' pages.")
ws = session.workspace()
colm, pim = ws.draft("colm"), ws.draft("pim")
MODES = {"colm": "from the COLM solution", "sheet": "as entered on the PIM sheet"}
ss = st.session_state
if "compare_mode_radio" not in ss:
    ss["compare_mode_radio"] = ss.get("compare_mode", "colm")
mode = st.radio("PIM initial velocities", tuple(MODES), format_func=MODES.get, key="compare_mode_radio",
                horizontal=True, on_change=navigation.note_commit, args=("compare",),
                help="From the COLM solution: PIM starts from the COLM impact velocities, with the COLM sheet's "
                     "masses (method \"compare\"). As entered: each sheet's own inputs, side by side.")
ss["compare_mode"] = mode

pair, sources, inputs, both = None, None, None, None
broken = [name for name, draft in (("COLM", colm), ("PIM", pim)) if session.solve(draft).sheet_problems]
fixed = {name: cs.convert.object_form(draft) == "fixed" for name, draft in (("COLM", colm), ("PIM", pim))}
if broken:
    st.error(f"The {' and '.join(broken)} sheet{'s have' if len(broken) > 1 else ' has'} input problems: fix "
             "them on the sheet's page (they are marked in red there) to compare.")
elif mode == "colm" and fixed["COLM"] != fixed["PIM"]:
    which = [name for name, f in fixed.items() if f][0]
    other = "PIM" if which == "COLM" else "COLM"
    st.error(f"Vehicle 2 is a fixed object on the {which} sheet and a vehicle on the {other} sheet: one compare "
             "case needs the same collision on both. Make vehicle 2 a fixed object on both sheets (or a vehicle on "
             "both), or compare the sheets as entered.")
elif mode == "colm":
    both = cs.compare_case(colm, pim)
    st.caption("Compare case: the COLM sheet's masses, travel to rest and approach directions; the PIM sheet's "
               "yaw inertias, headings, impact center C, yaw rates, e, \u03bc and \u0393 (method \"compare\"). "
               "PIM starts from the COLM impact velocities."
               + (" Vehicle 2 is a fixed object: COLM takes the PIM sheet's e as its assumed restitution unless "
                  "vehicle 1's impact speed is given." if fixed["COLM"] else ""))
    if float(colm.get("crush_angle") or 0.0) != float(pim.get("crush_angle") or 0.0):
        st.info(f"The sheets give different crush angles (COLM \u0393 = {colm.get('crush_angle') or 0.0:g}\u00b0, "
                f"PIM \u0393 = {pim.get('crush_angle') or 0.0:g}\u00b0): the comparison uses the PIM sheet's "
                "for both methods.")
    solution = session.solve(both)
    if solution.problems:
        tables.show_problems(solution.problems, "The compare case")
    elif not solution.ok:
        st.error(session.refusal_text(solution))
    else:
        pair = (solution.result["colm"], solution.result["pim"])
        sources = [(both, "colm"), (both, "pim")]
else:
    both = colm
    st.caption("The COLM sheet's solution beside the PIM sheet's solution, each with its own inputs. With the "
               "article's examples loaded this reproduces Table 1, whose PIM columns used the PIM sheets' inputs "
               "(v2 = 73.14 ft/s, m = 77.71 lb-s\u00b2/ft) rather than the COLM solution's.")
    sol_c, sol_p = session.solve(colm), session.solve(pim)
    for name, sol in (("COLM", sol_c), ("PIM", sol_p)):
        if not sol.ok:
            st.error(f"{name} sheet: {session.refusal_text(sol)}")
    if sol_c.ok and sol_p.ok:
        pair = (sol_c.result, sol_p.result)
        sources, inputs = [(colm, None), (pim, None)], [("COLM sheet", colm), ("PIM sheet", pim)]

if pair is not None:
    shown = {"compare_impulse": sources, "configuration": sources[1:], "velocity_colm": sources[:1],
             "velocity_pim": sources[1:]}
    diagrams.prefetch("compare", both, shown)          # drawn on the other core while the table is shown
    tables.show_warnings(pair[0].warnings, "COLM: ")
    tables.show_warnings(pair[1].warnings, "PIM: ")
    table = sheets.compare_table(*pair)
    st.subheader(plain(table.title))
    tables.show_table(table)
    diagrams.diagrams("compare", both, shown)
    tables.downloads(both, [table], (*pair[0].warnings, *pair[1].warnings), inputs, page="compare")
