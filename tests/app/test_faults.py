"""Issue 15, "nothing typed is lost, no click breaks the page": every failure ends in a plain message.

Each registered action handler (:data:`workbench.events.HANDLERS`), each widget callback
(:data:`workbench.events.CALLBACKS`) and each page body is made to fail with a ``RuntimeError`` *after* doing
its real work with the arguments its real widget sends. Whatever failed, the page shows no exception and no
traceback but the message of :func:`workbench.events._fault_box` ("Something went wrong in ... Nothing was
changed by it"), offers the page's cases for download, and the session's workspace is exactly what it was
before the failing step: what the step had changed is undone, what a failing callback had recorded is
dropped. The next run goes on as usual.

The registries are checked against the source: every function decorated with ``@events.handler`` or
``@events.safe`` in ``workbench/`` (imported here) and ``pages/`` (registered when its page runs, under the
module name Streamlit runs a page as, ``__main__``) is a registry entry and is tested here; a new one
without a scenario below fails with its name.

Widgets AppTest cannot drive (the data editors, the job panels' Cancel buttons) have their callback called at
the start of a run with the arguments the page registered with Streamlit, as Streamlit calls a changed
widget's callback before the script runs. Streamlit has no public API for a widget's registered callback, so
:func:`registered` reads the test session's widget registry (Streamlit is pinned in requirements.txt).
"""

from __future__ import annotations

import copy
import functools
import importlib
import pkgutil
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest
import streamlit as st
from streamlit.runtime.state.common import user_key_from_element_id

import workbench
from tests.app.helpers import (errors, form_choice, load_example, open_page, rendered, run, start, widget,
                               workspace)
from tests.helpers import EXAMPLES, ROOT
from workbench import events, examples, link, navigation, uncertainty, whatif
from workbench import sheet_choice
from workbench.sheet_choice import AnalysisPage

# ------------------------------------------------------------------ the registries and the source --

_DECORATOR = re.compile(r"(?P<indent>[ \t]*)@(?P<name>(?:events\.)?(?:handler|safe))[ \t]*(?:#.*)?")
_DEF = re.compile(r"[ \t]*(?:async[ \t]+)?def[ \t]+(?P<fn>\w+)")


def _module_of(path: Path) -> str:
    if path.parent == ROOT / "pages":
        return "__main__"                       # Streamlit runs a page file as the module __main__
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def decorated(kind: str) -> dict[str, Path]:
    """Registry name (module:function) -> file, of every function of ``workbench/`` and ``pages/`` decorated
    with ``@events.<kind>`` (or ``@<kind>`` in events.py itself)."""
    found: dict[str, Path] = {}
    files = sorted((ROOT / "workbench").rglob("*.py")) + sorted((ROOT / "pages").glob("*.py"))
    for path in files:
        lines = path.read_text(encoding="utf-8").splitlines()
        for k, line in enumerate(lines):
            m = _DECORATOR.fullmatch(line)
            if m is None or m["name"].split(".")[-1] != kind:
                continue
            if "." not in m["name"] and path.name != "events.py":
                continue
            assert not m["indent"], f"{path}:{k + 1}: a decorated function inside another is not found by name"
            j = k + 1
            while lines[j].lstrip().startswith("@"):
                j += 1
            fn = _DEF.match(lines[j])
            assert fn is not None, f"{path}:{k + 1}: @{m['name']} on something that is not a function"
            name = f"{_module_of(path)}:{fn['fn']}"
            assert name not in found, f"{name} is decorated in {found[name]} and {path}: one would replace the other"
            found[name] = path
    return found


def import_workbench() -> list[str]:
    """Import every module of the workbench package (each registers its handlers and callbacks)."""
    names = []
    for info in pkgutil.walk_packages(workbench.__path__, "workbench."):
        importlib.import_module(info.name)
        names.append(info.name)
    return names


import_workbench()
#: Every handler and callback: the registries once the workbench is imported, and the pages' (registered
#: when their page runs).
HANDLER_NAMES = sorted(set(events.HANDLERS) | set(decorated("handler")))
CALLBACK_NAMES = sorted(set(events.CALLBACKS) | set(decorated("safe")))


def test_the_registries_hold_every_decorated_function_of_the_workbench_and_its_pages():
    modules = import_workbench()
    assert {"workbench.events", "workbench.sidebar", "workbench.widgets"} <= set(modules)
    pages = {p for kind in ("handler", "safe") for p in decorated(kind).values() if p.parent == ROOT / "pages"}
    at = start()
    for page in sorted(pages):                   # a page's handlers are registered when it runs
        at = open_page(at, f"pages/{page.name}")
    for kind, registry in (("handler", events.HANDLERS), ("safe", events.CALLBACKS)):
        source = decorated(kind)
        assert source and registry, f"no @events.{kind} found: the scan or the registry is broken"
        assert sorted(set(source) - set(registry)) == [], f"decorated with @events.{kind} but not registered"
        assert sorted(set(registry) - set(source)) == [], f"registered but not found in the source by the scan"
    for name, fn in events.HANDLERS.items():     # what the message says failed: a plain phrase
        what = events._describe(fn)
        assert re.fullmatch(r"[a-z][A-Za-z0-9 ,'()-]{2,58}[A-Za-z0-9)]", what), (name, what)
    assert sorted(set(HANDLER_NAMES) - set(SCENARIOS)) == [], "handlers without a scenario in this module"
    assert sorted(set(CALLBACK_NAMES) - set(TRIGGERS)) == [], "callbacks without a trigger in this module"


# ------------------------------------------------------------------ reading the page --

FAULT = "Something went wrong in "              # workbench.events._fault_box


def faults(at) -> list[str]:
    return [e for e in errors(at) if e.startswith(f"**{FAULT}")]


def page_texts(at) -> list[str]:
    """Every text the page shows (markdown, captions, alerts, code)."""
    out = [m.value for m in (*at.markdown, *at.caption, *at.error, *at.warning, *at.info, *at.success)]
    return out + [c.value for c in at.code] + [e.value for e in at.exception]


def assert_fault_shown(at, what: str) -> None:
    """The page carries on after a failure in ``what``: no exception or traceback, the plain message once,
    and each of the page's cases offered for download."""
    assert not at.exception, [e.value for e in at.exception]
    assert not [t for t in page_texts(at) if "Traceback" in t]
    said = faults(at)
    assert said == [f"**{FAULT}{what}.** Nothing was changed by it: the case is as it was before. The problem "
                    "was written to the server's log. Download the case to keep your work, then carry on or "
                    "reload the page."], errors(at)
    offered = [b for b in at.get("download_button") if (b.key or "").startswith("fault_download_")]
    page = navigation.BY_PATH[page_of(at)]
    if isinstance(page, AnalysisPage):          # the sheet chosen for the analysis pages (sheet_choice.chosen)
        kept = at.session_state[sheet_choice._KEPT] if sheet_choice._KEPT in at.session_state else None
        sheet = kept if kept in sheet_choice.SHEETS else sheet_choice.DEFAULT
    else:
        sheet = page.sheet
    expected = [sheet] if sheet is not None else list(workspace(at).selected)
    assert sorted(b.key.removeprefix("fault_download_") for b in offered) == sorted(expected)
    assert all(b.label.startswith("Download the ") for b in offered)


def page_of(at) -> str:
    return at.button_group(key=navigation.MENU).value


def registered(at, key: str) -> tuple[Callable, tuple, dict]:
    """(callback, args, kwargs) the page registered with Streamlit for the widget with user key ``key``."""
    metadata = at._session_state._state._new_widget_state.widget_metadata     # no public API for this
    hits = [m for wid, m in metadata.items() if user_key_from_element_id(wid) == key]
    assert len(hits) == 1, f"{len(hits)} widgets with the key {key!r}"
    return hits[0].callback, tuple(hits[0].callback_args or ()), dict(hits[0].callback_kwargs or {})


def offered(at, key: str) -> tuple[str, tuple, dict]:
    """The action the button ``key`` of the page records when clicked: (handler name, args, kwargs)."""
    callback, args, _ = registered(at, key)
    assert callback is events.CALLBACKS["workbench.events:_record"], key
    fn, fargs, fkwargs = args
    return f"{fn.__module__}:{fn.__qualname__}", fargs, fkwargs


def key_like(at, pattern: str) -> str:
    """The one widget key of the page that matches ``pattern`` (a regular expression, whole)."""
    metadata = at._session_state._state._new_widget_state.widget_metadata
    keys = sorted({k for k in map(user_key_from_element_id, metadata) if k and re.fullmatch(pattern, k)})
    assert len(keys) == 1, (pattern, keys)
    return keys[0]


@pytest.fixture(autouse=True)
def no_jobs(app_jobs):
    """Runs started by a scenario (the Monte Carlo's Run) are stopped and forgotten after it."""
    yield
    for owner in list(app_jobs._tickets):
        app_jobs.cancel(owner)
    app_jobs.forget()


# ------------------------------------------------------------------ the actions --

@dataclass(frozen=True)
class Scenario:
    """How to reach a handler: the page, what to do first and the action's arguments (``prepare(at)``:
    (handler name, args, kwargs) of the page's real button, or (None, ...) for arguments written here), and
    whether the real handler changes the workspace (then the restore is what is tested)."""

    page: str
    prepare: Callable
    changes: bool


def _by_hand(*args, **kwargs):
    return lambda at: (None, args, kwargs)


def _button(key: str, before: Callable | None = None):
    def prepare(at):
        if before is not None:
            before(at)
        return offered(at, key)
    return prepare


def _typed(at) -> None:
    """A value typed into the COLM sheet (so a replacement asks first)."""
    widget(at, "colm", "vehicles.0.drag_factor").set_value(0.61)
    run(at)


def _asked(at) -> None:
    _typed(at)
    load_example(at, "Example 2", confirm=False)
    assert [b for b in at.button if b.key == "pending_replace"]


def _example_chosen(at) -> None:
    at.selectbox(key="example_choice").select("Example 2")
    run(at)


def _two_colm_cases(at) -> str:
    """A second COLM case (the sheet shows it); returns the first one's id."""
    first = workspace(at).selected["colm"]
    at.button(key="new_case").click()
    run(at)
    assert workspace(at).selected["colm"] != first
    return first


def _other_colm_case(at):
    return None, ("colm", _two_colm_cases(at)), {}


def _show_first_on_cases_page(at):
    first = _two_colm_cases(at)
    open_page(at, "pages/cases.py")
    return offered(at, f"show:{first}")


def _replaced(at) -> None:
    load_example(at, "Example 2")
    assert [b for b in at.button if b.key == "undo"]


def _kept_aside(at) -> str:
    """A value typed on a revision of the COLM case that was replaced since: kept aside beside its field."""
    entry = workspace(at).entry("colm")
    at.session_state["_events"] = [events.Edit(entry.id, 0, "vehicles.0.drag_factor", 0.61, "test")]
    run(at)
    assert (entry.id, "vehicles.0.drag_factor") in workspace(at).unapplied
    return entry.id


def _kept_button(which: str):
    def prepare(at):
        return offered(at, f"unapplied:{which}:{_kept_aside(at)}:vehicles.0.drag_factor")
    return prepare


def _switch_to_mass(at):
    entry = workspace(at).entry("colm")
    return None, (entry.id, entry.revision, "size", "mass"), {}


def _run_again(at):
    """Run (again) appears only once a sweep was stopped; with a case text that is not the case's, the real
    handler does what it does when the case changed since the button was drawn: nothing."""
    entry = workspace(at).entry("pim")
    return None, (entry.id, "whatif:none", "{}", "[]", "whatif"), {}


RECONSTRUCT_PRESET = "preset:reconstruct:Example 2 reconstructed"
UNCERTAINTY_PRESET = "preset:uncertainty:Example 1 continued, drag factors uncertain"


def _preset(key: str):
    def press(at):
        at.button(key=key).click()
        run(at)
    return press


SCENARIOS: dict[str, Scenario] = {
    "workbench.sidebar:confirm_replacement": Scenario("pages/colm.py", _button("pending_replace", _asked), True),
    "workbench.sidebar:keep_mine": Scenario("pages/colm.py", _button("pending_keep", _asked), False),
    "workbench.sidebar:load_selected_example": Scenario("pages/colm.py", _button("load_example", _example_chosen),
                                                        True),
    "workbench.sidebar:open_file": Scenario(
        "pages/pim.py", _by_hand("pim_example2.json", (EXAMPLES / "pim_example2.json").read_bytes()), True),
    "workbench.sidebar:show_case": Scenario("pages/colm.py", _other_colm_case, True),
    "workbench.sidebar:new_case": Scenario("pages/colm.py", _button("new_case"), True),
    "workbench.sidebar:duplicate_case": Scenario("pages/pim.py", _button("duplicate_case"), True),
    "workbench.sidebar:undo_replacement": Scenario("pages/colm.py", _button("undo", _replaced), True),
    "workbench.sidebar:set_units": Scenario("pages/colm.py", _by_hand("SI"), True),
    "workbench.seek_panel:goal_seek": Scenario("pages/colm.py", _button("seek_solve"), True),
    "workbench.widgets:apply_kept": Scenario("pages/colm.py", _kept_button("apply"), True),
    "workbench.widgets:dismiss_kept": Scenario("pages/colm.py", _kept_button("dismiss"), True),
    "workbench.widgets:switch_form": Scenario("pages/colm.py", _switch_to_mass, True),
    "workbench.analysis:add_preset": Scenario("pages/reconstruct.py", _button(RECONSTRUCT_PRESET), True),
    "workbench.analysis:remove_block": Scenario("pages/reconstruct.py",
                                                _button("remove:reconstruct", _preset(RECONSTRUCT_PRESET)), True),
    "workbench.reconstruction:apply_solution": Scenario(
        "pages/reconstruct.py", _button("reconstruct_apply", _preset(RECONSTRUCT_PRESET)), True),
    "workbench.uncertainty:start_run": Scenario("pages/uncertainty.py",
                                                _button("montecarlo_run", _preset(UNCERTAINTY_PRESET)), False),
    "workbench.whatif:preset": Scenario("pages/whatif.py", _button("whatif_preset"), False),
    "workbench.whatif:run_again": Scenario("pages/whatif.py", _run_again, False),
    "__main__:show_on_sheet": Scenario("pages/colm.py", _show_first_on_cases_page, True),
    "__main__:library_action": Scenario("pages/cases.py", lambda at: offered(at, "dup:c1"), True),
}


@pytest.mark.parametrize("name", HANDLER_NAMES)
def test_an_action_that_fails_is_undone_and_said_with_the_cases_offered(name, monkeypatch):
    assert name in SCENARIOS, f"add a scenario for the handler {name} to SCENARIOS"
    scenario = SCENARIOS[name]
    at = start(scenario.page)
    asked_for, args, kwargs = scenario.prepare(at)
    assert asked_for in (None, name), (asked_for, name)
    real = events.HANDLERS[name]
    changed = []

    @functools.wraps(real)
    def failing(*a, **k):
        events.HANDLERS[name] = real            # once: the page's buttons name the real handler again
        before = copy.deepcopy(st.session_state["workspace"])
        real(*a, **k)
        changed.append(st.session_state["workspace"] != before)
        raise RuntimeError(f"a failure forced in {name}")

    monkeypatch.setitem(events.HANDLERS, name, failing)
    before = copy.deepcopy(workspace(at))
    at.session_state["_events"] = [events.Action(name, args, kwargs)]
    at.run()
    assert changed == [scenario.changes], "the handler did not do what its scenario says (see SCENARIOS)"
    assert_fault_shown(at, events._describe(real))
    assert workspace(at) == before
    run(at)
    assert not faults(at)                        # said once; the session goes on
    assert workspace(at) == before


# ------------------------------------------------------------------ the widget callbacks --

def inner(callback: Callable):
    """The closure cell holding the function an :func:`workbench.events.safe` callback wraps."""
    cell = callback.__closure__[callback.__code__.co_freevars.index("fn")]
    assert cell.cell_contents is callback.__wrapped__
    return cell


def at_next_run(monkeypatch, callback: Callable, args: tuple, kwargs: dict | None = None) -> None:
    """Call ``callback`` once at the start of the next run, before the run applies what was recorded (where
    Streamlit calls the callback of a widget whose value changed)."""
    real, done = events.apply, []

    def apply():
        if not done:
            done.append(True)
            callback(*args, **(kwargs or {}))
        real()

    monkeypatch.setattr(events, "apply", apply)


@dataclass(frozen=True)
class Trigger:
    """How to make a widget's callback run: the page, the change of the widget (``fire(at, monkeypatch)``,
    taken in by the next run), whether the real callback records something (then what is dropped is what
    is tested), and what to do first (``prepare(at)``, may run the app)."""

    page: str
    fire: Callable
    records: bool                   # whether the real callback records an edit or an action
    prepare: Callable | None = None


def _other(options, value):
    return next(o for o in options if o != value)


def _editor(at, pattern: str, state: dict, monkeypatch) -> None:
    """A data editor's cells edited (its edit state), and its callback called as Streamlit would."""
    key = key_like(at, pattern)
    callback, args, kwargs = registered(at, key)
    at.session_state[key] = {"edited_rows": {}, "added_rows": [], "deleted_rows": [], **state}
    at_next_run(monkeypatch, callback, args, kwargs)


def _grid_mode(at) -> None:
    at.button_group(key="entry_mode:colm").set_value("grid")
    run(at)


def _segments_form(at) -> None:
    form_choice(at, "colm", "separation.0").set_value("travel")
    run(at)


def _crush_case(at) -> None:
    data = (EXAMPLES / "colm_barrier_crush_energy.json").read_bytes()
    at.file_uploader[0].set_value(("colm_barrier_crush_energy.json", data, "application/json"))
    run(at)
    assert workspace(at).draft("colm")["name"].startswith("Full-width barrier")


def _whatif_key(at, name: str) -> str:
    return f"whatif:pim:{workspace(at).units}:{name}"


def _fire_whatif_mode(at, mp):
    w = at.button_group(key=_whatif_key(at, "mode"))
    w.set_value("two" if w.value != "two" else "one")


def _fire_whatif_path(at, mp):
    key = _whatif_key(at, "a.path")
    at.selectbox(key=key).set_value("restitution" if at.session_state[key] != "restitution" else "crush_angle")


def _fire_outputs(at, mp):
    w = at.multiselect(key=key_like(at, r"mc_outputs:.*"))
    w.set_value(w.value[:1])


def _fire_sampling(at, mp):
    key = key_like(at, r"in:c\d+:\d+:uncertainty\.sampling")
    at.radio(key=key).set_value("sobol" if at.session_state[key] != "sobol" else "random")


def _fire_sheet_choice(at, mp):
    w = at.button_group(key="analysis_sheet:reconstruct")
    w.set_value(_other(("colm", "pim"), w.value))


def _fire_case_choice(at, mp):
    w = at.selectbox(key="case_choice:colm")
    w.set_value(_other(w.options, workspace(at).selected["colm"]))


def _fire_upload(at, mp):
    data = (EXAMPLES / "pim_example2.json").read_bytes()
    at.file_uploader[0].set_value(("pim_example2.json", data, "application/json"))


def _fire_editor(pattern: str, state: dict):
    return lambda at, mp: _editor(at, pattern, state, mp)


def _fire(get: Callable, how: str, *args):
    """``get(at).<how>(*args)``: a widget changed the way a user changes it."""
    return lambda at, mp: getattr(get(at), how)(*args)


def _cancel(callback: Callable, page: str):
    """A job panel's Cancel (drawn only while a job runs): its callback called as Streamlit would."""
    return lambda at, mp: at_next_run(mp, callback, (page,))


TRIGGERS: dict[str, Trigger] = {
    "workbench.events:_record": Trigger("pages/colm.py", _fire(lambda at: at.button(key="new_case"), "click"), True),
    "workbench.layout:_keep_mode": Trigger(
        "pages/pim.py", _fire(lambda at: at.button_group(key="entry_mode:pim"), "set_value", "grid"), False),
    "workbench.navigation:_go": Trigger(
        "pages/colm.py", _fire(lambda at: at.button_group(key=navigation.MENU), "set_value", "pim"), False),
    "workbench.navigation:note_commit": Trigger(
        "pages/colm.py", _fire(lambda at: at.number_input(key="seek_value"), "set_value", 0.5), False),
    "workbench.sheet_choice:_keep": Trigger("pages/reconstruct.py", _fire_sheet_choice, False),
    "workbench.sidebar:_on_case_choice": Trigger("pages/colm.py", _fire_case_choice, True, _two_colm_cases),
    "workbench.sidebar:_on_units": Trigger(
        "pages/colm.py", _fire(lambda at: at.radio(key="units_choice"), "set_value", "SI"), True),
    "workbench.sidebar:_on_upload": Trigger("pages/pim.py", _fire_upload, True),
    "workbench.uncertainty:_keep_outputs": Trigger("pages/uncertainty.py", _fire_outputs, False),
    "workbench.uncertainty:cancel_run": Trigger("pages/uncertainty.py",
                                                _cancel(uncertainty.cancel_run, "uncertainty"), False),
    "workbench.whatif:_keep": Trigger("pages/whatif.py", _fire_whatif_mode, False),
    "workbench.whatif:_on_path": Trigger("pages/whatif.py", _fire_whatif_path, False),
    "workbench.whatif:cancel_sweep": Trigger("pages/whatif.py", _cancel(whatif.cancel_sweep, "whatif"), False),
    "workbench.widgets:_commit": Trigger(
        "pages/colm.py", _fire(lambda at: widget(at, "colm", "vehicles.0.drag_factor"), "set_value", 0.61), True),
    "workbench.widgets:_commit_choice": Trigger("pages/uncertainty.py", _fire_sampling, True),
    "workbench.widgets:_commit_numbers": Trigger(
        "pages/colm.py", _fire(lambda at: at.text_input(key=_crush_profile_key(at)), "set_value", "10, 12"), True,
        _crush_case),
    "workbench.widgets:_grid_commit": Trigger(
        "pages/colm.py", _fire_editor(r"in:c\d+:\d+:grid:vehicles", {"edited_rows": {0: {"Vehicle 1": 2600}}}),
        True, _grid_mode),
    "workbench.widgets:_records_commit": Trigger(
        "pages/reconstruct.py", _fire_editor(r"in:c\d+:\d+:records:reconstruct\.unknowns",
                                             {"added_rows": [{"path": "vehicles.0.speed"}]}), True),
    "workbench.widgets:_segments_commit": Trigger(
        "pages/colm.py", _fire_editor(r"in:c\d+:\d+:segments:0", {"edited_rows": {0: {"distance": 30.0}}}), True,
        _segments_form),
    "workbench.widgets:_switch_form": Trigger(
        "pages/colm.py", _fire(lambda at: form_choice(at, "colm", "size"), "set_value", "mass"), True),
}


def _crush_profile_key(at) -> str:
    entry = workspace(at).entry("colm")
    return f"in:{entry.id}:{entry.revision}:vehicles.0.crush.profile"


@pytest.mark.parametrize("name", CALLBACK_NAMES)
def test_a_callback_that_fails_records_nothing_and_is_said_with_the_cases_offered(name, monkeypatch):
    assert name in TRIGGERS, f"add a trigger for the callback {name} to TRIGGERS"
    trigger = TRIGGERS[name]
    at = start(trigger.page)
    if trigger.prepare is not None:
        trigger.prepare(at)
    cell = inner(events.CALLBACKS[name])
    real, recorded = cell.cell_contents, []

    def failing(*a, **k):
        before = len(st.session_state.get("_events", ()))
        real(*a, **k)
        recorded.append(len(st.session_state.get("_events", ())) > before)
        raise RuntimeError(f"a failure forced in {name}")

    before = copy.deepcopy(workspace(at))
    trigger.fire(at, monkeypatch)
    monkeypatch.setattr(cell, "cell_contents", failing)
    at.run()
    assert recorded == [trigger.records], f"the trigger did not call {name}, or it did not do what TRIGGERS says"
    assert_fault_shown(at, "taking in what you did")
    assert workspace(at) == before
    monkeypatch.undo()
    run(at)
    assert not faults(at)
    assert workspace(at) == before


# ------------------------------------------------------------------ the page body --

@pytest.mark.parametrize("page", [p.script for p in navigation.PAGES])
def test_a_page_whose_body_fails_shows_the_message_not_a_traceback(page, monkeypatch):
    at = start()
    at.button(key="duplicate_case").click()     # two COLM cases: the Scenarios page draws them (with one
    run(at)                                     # it ends with st.stop(), after which AppTest runs the page alone)
    at = open_page(at, page)
    before = copy.deepcopy(workspace(at))

    real = navigation.ensure_routed

    def failing() -> None:                      # every page's first call
        real()                                  # a page run alone is routed through app.py (a rerun) first
        st.session_state["workspace"].new_case("colm")         # the page changed the case, then failed
        raise RuntimeError("a failure forced in the page")

    monkeypatch.setattr(navigation, "ensure_routed", failing)
    at.run()
    assert_fault_shown(at, "showing this page")
    assert workspace(at) == before
    assert at.radio(key="units_choice").value == before.units             # the sidebar is still there
    monkeypatch.undo()
    run(at)
    assert not faults(at) and at.title


@pytest.mark.parametrize("module, name, what", [("sidebar", "sidebar", "drawing the sidebar"),
                                                 ("navigation", "menu", "drawing the menu"),
                                                 ("sidebar", "write_link", "writing the link")])
def test_a_part_around_the_page_that_fails_is_said_and_the_page_goes_on(module, name, what, monkeypatch):
    """The sidebar, the menu and the link writer run outside the page's guard: each is guarded on its own, so
    one that fails is said in a line and the page still shows its form and results."""
    import workbench.navigation
    import workbench.sidebar

    at = start()
    before = copy.deepcopy(workspace(at))

    def failing(*args, **kwargs):
        raise RuntimeError(f"a failure forced in {name}")

    monkeypatch.setattr(getattr(workbench, module), name, failing)
    at.run()
    assert not at.exception, [e.value for e in at.exception]
    assert not [t for t in page_texts(at) if "Traceback" in t]
    assert [f for f in faults(at) if f.startswith(f"**{FAULT}{what}.**")], faults(at)
    assert at.title and at.table                        # the page: its title and its results
    assert workspace(at) == before
    monkeypatch.undo()
    run(run(at))                # (a failure at the end of a run, the link written last, is said in the next)
    assert not faults(at)


# ------------------------------------------------------------------ values the case cannot take --

def red_captions(at) -> list[str]:
    """The problems the page shows beside fields."""
    return [rendered(c.value) for c in at.caption if ":red[" in c.value]


@pytest.mark.parametrize("value, shown", [
    ([1, 2], "got [1, 2]"), ({"x": 1}, 'got {"x": 1}'), ("heavy", 'got "heavy"'),
    (10 ** 400, "an integer of 401 digits"), (True, "got true"),
])
def test_a_value_of_the_wrong_type_is_kept_in_the_draft_with_its_problem_shown(value, shown):
    at = start()
    entry = workspace(at).entry("colm")
    at.session_state["_events"] = [events.Edit(entry.id, entry.revision, "vehicles.0.drag_factor", value, "test")]
    run(at)
    assert workspace(at).draft("colm")["vehicles"][0]["drag_factor"] == value     # the form holds what it got
    assert [p for p in red_captions(at) if shown in p], red_captions(at)
    assert not faults(at)
    for page in ("pages/compare.py", "pages/reconstruct.py", "pages/colm.py"):
        at = open_page(at, page)
        assert not faults(at)


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf"), [1.0, float("nan")], object(),
                                   b"0.7", {1, 2}])
def test_a_value_no_case_can_hold_is_refused_with_a_word_and_the_case_unchanged(value):
    at = start()
    entry = workspace(at).entry("colm")
    before = copy.deepcopy(workspace(at))
    at.session_state["_events"] = [events.Edit(entry.id, entry.revision, "vehicles.0.drag_factor", value, "test")]
    run(at)
    assert workspace(at) == before
    said = [w for w in (rendered(w.value) for w in at.warning) if "vehicles.0.drag_factor" in w]
    assert said and "not applied" in said[0], [w.value for w in at.warning]
    assert not faults(at)


@pytest.mark.parametrize("path", ["vehicles.0.drag_factor.3", "vehicles.5.mass", "vehicles.0.rest.7",
                                  "vehicles.0.drag_factor.x.y"])
def test_a_value_for_a_place_the_case_does_not_have_is_kept_aside_and_the_case_unchanged(path):
    at = start()
    entry = workspace(at).entry("colm")
    drafts = copy.deepcopy(workspace(at).sheet_cases())
    at.session_state["_events"] = [events.Edit(entry.id, entry.revision, path, 1.0, "test")]
    run(at)
    assert workspace(at).sheet_cases() == drafts
    kept = workspace(at).unapplied[(entry.id, path)]
    assert kept.value == 1.0 and kept.reason.startswith(path.split(".")[0])
    assert not faults(at)


def test_a_value_typed_where_a_linked_draft_has_no_place_is_kept_aside_and_said_beside_its_field():
    draft = examples.load_example("Example 1")["colm"]
    draft["vehicles"][0]["rest"] = "a"
    at = start(query=link.query_params_for({"colm": draft}, "US")[0])
    widget(at, "colm", "vehicles.0.rest.0").set_value(42.0)
    run(at)
    assert workspace(at).draft("colm") == draft
    notes = [rendered(c.value) for c in at.caption if ":orange[" in c.value]
    assert [n for n in notes if "You typed **42 ft** here; it was not applied because vehicles.0.rest" in n], notes
    assert [b for b in at.button if b.key == f"unapplied:apply:{workspace(at).selected['colm']}:vehicles.0.rest.0"]


# ------------------------------------------------------------------ two sessions --

def test_a_click_on_the_cases_page_counts_when_another_session_drew_the_page_since():
    """The Cases page's handlers are defined by the page, each run anew; another session's run of the page
    registers its own: the click of the first session is still the action it shows."""
    first = start("pages/cases.py")
    start("pages/cases.py")                               # another session draws the page
    n = len(workspace(first).entries)
    first.button(key=f"dup:{workspace(first).selected['colm']}").click()
    run(first)
    assert not faults(first), errors(first)
    assert len(workspace(first).entries) == n + 1
