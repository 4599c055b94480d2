"""The case library: every case of the session, renamed, ordered, copied, deleted, shown on its sheet."""

import streamlit as st

from workbench import events, layout, navigation, session
from workbench.text import plain
from workbench.widgets import Form
from workbench.workspace import SHEET_TITLES

layout.header("Cases", "The session's library of named cases. Each sheet shows one of them (chosen here or in the "
                       "sidebar); the Scenarios page lays several cases of one sheet side by side. Save the library "
                       "as one file from the sidebar, and open it again there.")
ws = session.workspace()


@events.handler
def show_on_sheet(entry_id: str, sheet: str) -> None:
    """Show a case on its sheet"""
    session.workspace().select(sheet, entry_id)
    navigation.go(sheet)


@events.handler
def library_action(action: str, entry_id: str) -> None:
    """Change the library"""
    w = session.workspace()
    try:
        if action == "duplicate":
            session.flash("success", f"Added {plain(w.duplicate(entry_id).name)}.")
        elif action == "delete":
            name = w.entry(entry_id).name
            w.delete(entry_id)
            session.flash("success", f"Deleted {plain(name)}.")
        else:
            w.move(entry_id, -1 if action == "up" else 1)
    except ValueError as exc:
        session.flash("error", plain(exc))


for k, entry in enumerate(ws.entries):
    form = Form(entry.id)
    shown = [s for s, e in ws.selected.items() if e == entry.id]
    with st.container(border=True):
        cols = st.columns([5, 2, 3, 1, 1, 2, 2, 2], vertical_alignment="bottom")
        form.text("name", f"Case {k + 1}", container=cols[0])
        cols[1].markdown(f"**{SHEET_TITLES.get(entry.method, plain(entry.method))}**")
        state = ("⚠ " + f"{len(form.solution.problems)} input problem{'s' if len(form.solution.problems) > 1 else ''}"
                 if form.solution.problems else "✓ valid") + (" · edited" if entry.edited else "")
        cols[2].caption(state + (f" · shown on the {SHEET_TITLES[shown[0]]} sheet" if shown else ""))
        cols[3].button("↑", key=f"up:{entry.id}", **events.on_click(library_action, "up", entry.id), disabled=k == 0,
                       help="Move up")
        cols[4].button("↓", key=f"down:{entry.id}", **events.on_click(library_action, "down", entry.id),
                       disabled=k == len(ws.entries) - 1, help="Move down")
        if entry.method in SHEET_TITLES:
            cols[5].button("Show", key=f"show:{entry.id}", **events.on_click(show_on_sheet, entry.id, entry.method),
                           width="stretch", help=f"Show it on the {SHEET_TITLES[entry.method]} sheet")
        cols[6].button("Duplicate", key=f"dup:{entry.id}", **events.on_click(library_action, "duplicate", entry.id),
                       width="stretch")
        cols[7].button("Delete", key=f"del:{entry.id}", **events.on_click(library_action, "delete", entry.id),
                       width="stretch",
                       disabled=entry.method in SHEET_TITLES and len(ws.cases_of(entry.method)) == 1,
                       help="A sheet keeps at least one case.")
