"""crashcalc workbench (Streamlit entry point): app-wide set-up, the sidebar, then the page the user chose.

Run with ``bash scripts/run.sh`` (or ``streamlit run app.py``). The pages are thin: inputs -> one
crashcalc call -> tables and diagrams. The session is :mod:`workbench.session`, the routing
:mod:`workbench.navigation`, the sidebar :mod:`workbench.sidebar`; what a rerun carries (values typed,
then actions) is applied first, in one order, by :mod:`workbench.events`.
"""

import streamlit as st

from workbench import runtime

runtime.setup()

from workbench import events, navigation, session, sidebar, style  # noqa: E402

st.set_page_config(page_title="crashcalc: COLM and PIM", layout="wide")
session.init()
events.apply()                  # this rerun's typed values, then its actions, each guarded
with navigation.routed():
    page = navigation.route()
    # the address bar holds the cases now, whatever the page does next; the parts around the page only
    # draw, and one that fails is said in a line (show_fault) while the rest of the page goes on
    events.guarded("writing the link", sidebar.write_link, restore=False)
    style.apply()
    events.guarded("drawing the menu", navigation.menu, restore=False)
    events.guarded("drawing the sidebar", sidebar.sidebar, navigation.current().sheet, restore=False)
    events.show_fault(sidebar.fault_download)
    with events.guarded_page(sidebar.fault_download):
        page.run()
    events.guarded("writing the link", sidebar.write_link, restore=False)
