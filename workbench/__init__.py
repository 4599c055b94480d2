"""The crashcalc Streamlit workbench: session state, tables, exports, widgets and diagrams of the pages."""
