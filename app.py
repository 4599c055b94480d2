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
    sidebar.write_link()        # the address bar holds the cases now, whatever the page does next
    style.apply()
    navigation.menu()
    sidebar.sidebar(navigation.current().sheet)
    events.show_fault(sidebar.fault_download)
    with events.guarded_page(sidebar.fault_download):
        page.run()
    sidebar.write_link()
