"""crashcalc workbench (Streamlit entry point): the sidebar, then the page the user chose.

Run with ``streamlit run app.py`` (or ``bash scripts/run.sh``). The pages are
thin: inputs -> one crashcalc call -> tables and diagrams; the session state,
sidebar and URL are in :mod:`workbench.state`.
"""

import streamlit as st

from workbench import state

st.set_page_config(page_title="crashcalc: COLM and PIM", layout="wide")

state.init()
SLOT_OF = {"Point mass (COLM)": "colm", "Planar impact (PIM)": "pim", "Compare COLM vs PIM": "compare"}
page = st.navigation([
    st.Page("pages/colm.py", title="Point mass (COLM)", default=True),
    st.Page("pages/pim.py", title="Planar impact (PIM)"),
    st.Page("pages/compare.py", title="Compare COLM vs PIM"),
    st.Page("pages/help.py", title="Help"),
])
state.sidebar(SLOT_OF.get(page.title))
page.run()
state.write_query_params()
