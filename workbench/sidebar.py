"""The sidebar, kept across pages: units, the case a sheet shows, examples, files, undo, download, link.

Whatever replaces the cases a user has edited (an example, a case file, a case
library) asks first, and one level of undo restores them afterwards; a new or
duplicated case is added to the library instead. Every button and choice here
records an action (:mod:`workbench.events`), applied after the values typed in
the same rerun. The address bar always holds what the sheets show, valid or not
(:func:`write_link`); a case too large for a link is left out of it, and the
sidebar says so beside the copy button; a library of more cases than the sheets
show is shared as a file. What appears and disappears here (the question before
a replacement, Undo, the link's notes) sits in a container of its own, so the
widgets below keep their places.
"""

from __future__ import annotations

import streamlit as st

from crashcalc import case as cs

from . import events, examples, export, link, navigation, session
from .text import plain
from .workspace import SHEET_TITLES, is_library, read_library, unique_labels

_PENDING = "_pending_replacement"     # what waits for the user's "Replace": (kind, what, cases, units)
_UPLOAD_REV = "_upload_revision"      # bumped to clear the file uploader after each file
#: The uploader lets the browser send up to this many megabytes; the case reader's own limit of 1 MiB
#: (crashcalc.case.MAX_CASE_BYTES) is the one enforced, with its message (Streamlit's widget counts
#: megabytes of 10^6 bytes and could not express 1,048,576).
UPLOAD_MB = 2


def sidebar(sheet: str | None) -> None:
    """The sidebar for a page showing ``sheet``'s case ("colm", "pim"), or none (compare, help)."""
    ws = session.workspace()
    with st.sidebar:
        st.session_state["units_choice"] = ws.units
        st.radio("Units", ("US", "SI"), horizontal=True, key="units_choice", on_change=_on_units,
                 help="US: lb, ft, ft/s (mph). SI: kg, m, m/s (km/h). Switching converts every case; the physics "
                      "stays the same.")
        st.toggle("Presentation (larger type)", key="presentation",
                  help="For a projector or a classroom: larger text, larger diagram labels.")
        _pending(st.container())
        if sheet is not None:
            _case_choice(ws, sheet)
        st.selectbox("Example to load", tuple(examples.EXAMPLES), key="example_choice",
                     index=tuple(examples.EXAMPLES).index(examples.DEFAULT_EXAMPLE),
                     help="\n".join(f"{k}: {v}." for k, v in examples.EXAMPLE_NOTES.items()))
        st.button("Load example", **events.on_click(load_selected_example), width="stretch", key="load_example",
                  help="Puts the article's example on the COLM and the PIM sheet (asks first if you edited them).")
        key = f"upload:{st.session_state.get(_UPLOAD_REV, 0)}"
        st.file_uploader("Open a case or library file (JSON)", type=["json"], key=key, on_change=_on_upload,
                         args=(key,), max_upload_size=UPLOAD_MB,
                         help=f"A crashcalc case or case library of at most {cs.LIMIT_TEXT}. A colm case fills the "
                              "COLM sheet, a pim case the PIM sheet, a compare case both; a library replaces the "
                              "library.")
        st.caption(f"Case and library files: JSON, at most {cs.LIMIT_TEXT}.")
        undo = st.container()
        if ws.undo_snapshot is not None:
            undo.button(f"Undo: restore the cases before {ws.undo_snapshot.what}", **events.on_click(undo_replacement),
                        width="stretch", key="undo")
        _download(sheet, st.container())
        st.download_button(f"Save the library ({len(ws.entries)} cases, JSON)", data=lambda: cs.dumps(ws.library()),
                           file_name="crashcalc_library.json", mime="application/json", on_click="ignore",
                           width="stretch", key="download_library",
                           help="Every case of the session in one file; open it again with the file box above.")
        _link_box(st.container())
        navigation.close_sidebar_on_phone()


# ------------------------------------------------------------------ replacing --

def _ask_or_replace(kind: str, what: str, cases: dict, units: str | None = None) -> None:
    """Replace the sheets' cases, or, when one of them was edited, ask first."""
    ws = session.workspace()
    sheets = SHEET_TITLES if kind == "library" else cases
    if (any(e.edited for e in ws.entries) if kind == "library" else any(ws.entry(s).edited for s in sheets)):
        st.session_state[_PENDING] = (kind, what, cases, units)
        return
    _replace(kind, what, cases, units)


def _replace(kind: str, what: str, cases: dict, units: str | None) -> None:
    ws = session.workspace()
    st.session_state.pop(_PENDING, None)
    if kind == "library":
        ws.open_library(cases["library"], what)
        session.flash("success", f"Opened the case library {plain(what)}: {len(ws.entries)} cases. The **Undo** "
                                 "button in the sidebar restores the library shown before.")
        return
    ws.replace(cases, what, units=units)
    filled = " and ".join(SHEET_TITLES[s] for s in cases)
    verb = {"example": "Loaded", "file": "Opened", "new": "Started"}[kind]
    tail = {"example": f": {examples.EXAMPLE_NOTES.get(what, '')}.", "file": f" on the {filled} "
            f"sheet{'s' if len(cases) > 1 else ''}.", "new": "."}[kind]
    session.flash("success", f"{verb} {plain(what)}{plain(tail)} The **Undo** button in the sidebar restores the "
                             "cases shown before.")


def _pending(where) -> None:
    """The question that stands between an edited case and its replacement (in its own container)."""
    pending = st.session_state.get(_PENDING)
    if pending is None:
        return
    kind, what, cases, units = pending
    if kind == "library":
        where.warning(f"Replace the library, with your edited cases, by the library {plain(what)}? Undo can "
                      "restore it afterwards.")
    else:
        sheets = " and ".join(SHEET_TITLES[s] for s in cases)
        where.warning(f"Replace your edited {sheets} case{'s' if len(cases) > 1 else ''} with {plain(what)}? "
                      "Undo can restore them afterwards.")
    a, b = where.columns(2)
    a.button("Replace", key="pending_replace", type="primary", width="stretch", **events.on_click(confirm_replacement))
    b.button("Keep mine", key="pending_keep", width="stretch", **events.on_click(keep_mine))


@events.handler
def confirm_replacement() -> None:
    """Replace the edited cases as asked"""
    pending = st.session_state.get(_PENDING)
    if pending is not None:
        _replace(*pending)


@events.handler
def keep_mine() -> None:
    """Keep the edited cases"""
    st.session_state.pop(_PENDING, None)


@events.handler
def load_selected_example() -> None:
    """Load the example chosen"""
    name = st.session_state.get("example_choice", examples.DEFAULT_EXAMPLE)
    try:
        cases = examples.load_example(name)
    except ValueError as exc:
        session.flash("error", plain(exc))
        return
    _ask_or_replace("example", name, cases)


@events.safe
def _on_upload(key: str) -> None:
    """The file given to the uploader, read now (the uploader is cleared for the next file) and opened
    as an action."""
    up = st.session_state.get(key)
    st.session_state[_UPLOAD_REV] = st.session_state.get(_UPLOAD_REV, 0) + 1     # a fresh uploader next run
    if up is None:
        return
    try:
        data = up.getvalue()
    except Exception as exc:                # noqa: BLE001 -- a file that cannot be read is a message
        session.flash("error", f"{plain(up.name)} was not loaded: it could not be read ({plain(exc)})")
        return
    events.action(open_file, up.name, data)


@events.handler
def open_file(name: str, data: bytes) -> None:
    """Open the file given"""
    try:
        if len(data) > cs.MAX_CASE_BYTES:
            raise ValueError(f"the file is {len(data):,} bytes; the limit is {cs.LIMIT_TEXT}")
        parsed = cs.parse(data)
        if is_library(parsed):
            read_library(parsed)                  # refused here, whole, before anything is replaced
            _ask_or_replace("library", name, {"library": parsed})
            return
        cases = cs.split_case(parsed)
    except ValueError as exc:
        session.flash("error", f"{plain(name)} was not loaded: {plain(exc)}")
        return
    first = next(iter(cases.values()))
    _ask_or_replace("file", name, cases, first.get("units") or cs.DEFAULT_UNITS)


CASE_CHOICE = "case_choice"


def _case_choice(ws, sheet: str) -> None:
    """Which library case the sheet shows, and the buttons that add one.

    The choice's options are the entries' ids, shown by name (each text names one case:
    :func:`workbench.workspace.unique_labels`). Streamlit sends a choice back as the text it showed, so a
    choice made while a name was changing (the case name typed in the same rerun) may come back as a name
    that no entry has any more: :func:`show_case` then keeps the case shown."""
    entries = ws.cases_of(sheet)
    ids = [e.id for e in entries]
    key = f"{CASE_CHOICE}:{sheet}"
    st.session_state[key] = ws.selected[sheet]
    names = dict(zip(ids, unique_labels([f"{e.name}{' (edited)' if e.edited else ''}" for e in entries])))
    st.selectbox(f"{SHEET_TITLES[sheet]} case shown", ids, format_func=lambda k: names.get(k, str(k)), key=key,
                 on_change=_on_case_choice, args=(sheet, key),
                 help="The cases of the library for this sheet; the Cases page renames, orders and deletes them.")
    a, b = st.columns(2)
    a.button("New case", width="stretch", key="new_case", **events.on_click(new_case, sheet),
             help="Adds an empty case to the library and shows it on this sheet.")
    b.button("Duplicate", width="stretch", key="duplicate_case", **events.on_click(duplicate_case, sheet),
             help="Adds a copy of this case to the library (a scenario to vary) and shows it.")


@events.safe
def _on_case_choice(sheet: str, key: str) -> None:
    events.action(show_case, sheet, st.session_state.get(key))


@events.handler
def show_case(sheet: str, entry_id) -> None:
    """Show the case chosen"""
    ws = session.workspace()
    if any(e.id == entry_id for e in ws.cases_of(sheet)):      # else a name sent back as it was shown: ignored
        ws.select(sheet, entry_id)


@events.handler
def new_case(sheet: str) -> None:
    """Add a new case"""
    session.workspace().new_case(sheet)
    session.flash("success", f"Added a new {SHEET_TITLES[sheet]} case to the library: fill in the fields.")


@events.handler
def duplicate_case(sheet: str) -> None:
    """Duplicate the case shown"""
    ws = session.workspace()
    copy_ = ws.duplicate(ws.selected[sheet])
    session.flash("success", f"Added {plain(copy_.name)} to the library; the sheet shows it.")


@events.handler
def undo_replacement() -> None:
    """Undo the last replacement"""
    what = session.workspace().undo()
    if what is not None:
        session.flash("info", f"Restored the cases shown before {plain(what)}.")


@events.safe
def _on_units() -> None:
    events.action(set_units, st.session_state.get("units_choice"))


@events.handler
def set_units(units) -> None:
    """Switch the units"""
    if units in cs.UNIT_SYSTEMS:
        try:
            session.workspace().convert_units(units)
        except ValueError as exc:             # a case that cannot be written in those units: all stay as typed
            session.flash("error", f"The units were not switched: {plain(exc)}. Correct that field first.")


# ------------------------------------------------------------------ download and link --

def _download(sheet: str | None, where) -> None:
    """The page's case as a file: the sheet's draft (with its problems, if it has any: a draft is never
    kept from its user), or on the compare page the compare case of both sheets."""
    ws = session.workspace()
    if sheet is None:
        if navigation.current().url_path != "compare":
            return
        colm, pim = ws.draft("colm"), ws.draft("pim")
        if session.solve(colm).problems or session.solve(pim).problems:
            where.caption("The compare case can be downloaded once both sheets' inputs are valid; each sheet's "
                          "own page downloads its case as it is.")
            return
        draft, title, sheet = cs.compare_case(colm, pim), "compare", "compare"
    else:
        draft, title = ws.draft(sheet), SHEET_TITLES[sheet]
    download_button(where, draft, title, key=f"download_case_{sheet}")


def download_button(where, draft: dict, title: str, key: str) -> None:
    """A download of ``draft`` as a case file; a draft with problems is offered too, said so (the file
    opens again with its problems marked)."""
    problems = len(session.solve(draft).problems)
    label = f"Download the {title} case (JSON)" if not problems else \
        f"Download the {title} case (JSON, {problems} input problem{'s' if problems > 1 else ''})"
    where.download_button(label, data=cs.dumps(draft), file_name=f"{export.file_stem(draft)}.json",
                          mime="application/json", on_click="ignore", width="stretch", key=key,
                          help=None if not problems else "The case as the form holds it, problems and all: "
                          "open it again to go on where you left off.")


def fault_download(where) -> None:
    """After an unexpected failure: the cases of the page, each as a file, so no work is lost."""
    ws = session.workspace()
    sheet = navigation.current().sheet
    for s in (sheet,) if sheet is not None else tuple(ws.selected):
        download_button(where, ws.draft(s), SHEET_TITLES[s], key=f"fault_download_{s}")


def _link_forms(ws) -> dict[str, dict]:
    """Per sheet, the input forms chosen that the draft's own fields do not tell."""
    from .workspace import derive_forms

    out = {}
    for sheet in ws.selected:
        entry = ws.entry(sheet)
        told = derive_forms(entry.draft)
        chosen = {k: v for k, v in entry.forms.items() if told.get(k) != v}
        if chosen:
            out[sheet] = chosen
    return out


def link_params() -> tuple[dict[str, str], list[str]]:
    """The link's query parameters (every sheet's draft, valid or not) and the sheets too large for it."""
    ws = session.workspace()
    return link.query_params_for(ws.sheet_cases(), ws.units, _link_forms(ws))


def write_link() -> None:
    """Put what the sheets show in the address bar (only when it changed)."""
    try:
        params, _ = link_params()
    except (TypeError, ValueError):          # a draft that is not JSON (never written by a form): no link
        return
    if st.query_params.to_dict() != params:
        st.query_params.from_dict(params)


def _link_box(where) -> None:
    """The link to share, and beside its button what it leaves out."""
    params, too_large = link_params()
    ws = session.workspace()
    with where.popover("Copy a link to these cases", width="stretch"):
        base = st.context.url or ""
        query = "&".join(f"{k}={v}" for k, v in params.items())
        st.code(f"{base}?{query}", language=None, wrap_lines=True)
        st.caption("The copy button is at the top right of the box. The address bar holds the same link: the "
                   "sheets' cases as the forms show them, problems and all.")
    for sheet in too_large:
        where.info(f"The {SHEET_TITLES[sheet]} case is too large for a link (over {link.MAX_LINK_CHARS:,} "
                   "characters once encoded), so the link and the address bar leave it out: download it as a "
                   "file to share it.")
    if len(ws.entries) > len(ws.selected):
        where.caption(f"The link holds the cases the sheets show; the library's other "
                      f"{len(ws.entries) - len(ws.selected)} travel in the library file (Save the library).")
