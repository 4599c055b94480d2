"""Scenarios: two or more cases of one sheet side by side, differences shaded, velocities overlaid."""

import streamlit as st

from workbench import diagrams, export, layout, navigation, plots, scenarios, session, tables
from workbench.text import plain
from workbench.workspace import SHEET_TITLES, unique_labels

layout.header("Scenarios", "Cases of one sheet side by side: scenario A against scenario B (a drag factor of 0.70 "
                           "against 0.56, C at the front against C at the rear wheel). Add scenarios with "
                           "Duplicate in the sidebar and edit them on their sheet.")
ws = session.workspace()
ss = st.session_state
sheet = st.segmented_control("Sheet", tuple(SHEET_TITLES), format_func=SHEET_TITLES.get, key="scenario_sheet",
                             required=True, default="colm", on_change=navigation.note_commit, args=("scenarios",))
entries = ws.cases_of(sheet)
ids = [e.id for e in entries]
key = f"scenario_cases:{sheet}"
ss[key] = [k for k in ss.get(key, ids[:4]) if k in ids] or ids[:4]
# Each text names one case (a choice comes back as the text shown); one no case has now is dropped above.
names = dict(zip(ids, unique_labels([e.name for e in entries])))
chosen = st.multiselect("Scenarios (the first is the reference)", ids, key=key, max_selections=6,
                        format_func=lambda k: names.get(k, str(k)), on_change=navigation.note_commit,
                        args=("scenarios",))
if len(chosen) < 2:
    st.info(f"Choose two or more {SHEET_TITLES[sheet]} cases. The library has {len(ids)}: the sidebar's Duplicate "
            "on a sheet adds a copy to vary.")
    st.stop()

drafts, results, left_out = [], [], []
for k in chosen:
    draft = ws.entry(k).draft
    solution = session.solve(draft)
    if solution.ok:
        drafts.append(draft)
        results.append(solution.result)
    else:
        left_out.append(ws.entry(k).name)
if left_out:
    st.warning("Left out until they are solved (fix them on their sheet): " + ", ".join(plain(n) for n in left_out))
if len(results) < 2:
    st.stop()

inputs = scenarios.input_table(drafts, ws.units)
outputs = scenarios.result_table(sheet, results, drafts)
st.caption(f"{inputs.differing} input row(s) and {outputs.differing} result row(s) differ from the first scenario.")
tables.show_table(inputs)
tables.show_table(outputs)
for res, draft, name in zip(results, drafts, scenarios.scenario_names(drafts)):
    if res.warnings:
        tables.show_warnings(res.warnings, f"{name}: ")

st.subheader("Velocities of every scenario")
names = scenarios.scenario_names(drafts)
png, key_sections = diagrams.figure_png("scenarios", results, ((15, 6), (15, 6)), names, ws.units,
                                        plots.SCREEN_DPI, legend=True)
st.image(png, width="content", alt="Velocities of every scenario")
cols = st.columns(2)
about = {"name": "Scenarios: " + "; ".join(names), "units": ws.units}
cols[0].download_button("CSV: scenarios' inputs", data=lambda: export.commented(about, "Inputs", inputs.to_csv()),
                        file_name="scenarios_inputs.csv", mime=export.CSV_MIME, on_click="ignore",
                        key="csv:scenario_inputs")
cols[1].download_button("CSV: scenarios' results", data=lambda: export.commented(about, "Results", outputs.to_csv()),
                        file_name="scenarios_results.csv", mime=export.CSV_MIME, on_click="ignore",
                        key="csv:scenario_results")
