"""What one rerun carries, applied in one defined order, each step guarded (issue 15).

A browser sends several widget changes in one rerun: a number typed without Enter and the click that
blurred it, two fields filled back to back while a run was under way. Streamlit calls their callbacks in
an order it does not define. So no widget callback of the workbench changes the session: each *records*
what the user did, and :func:`apply`, the first thing every run does, applies what was recorded in one
order:

1. every typed value (:func:`edit`: fields first, then grids), in the order received, against the revision
   of the case it was typed on. A value typed on a revision since replaced by a change that can be
   replayed (a unit switch, a switch of input form) is taken as typed and carried through the same
   change, so 2600 lb typed before a click on SI becomes 1179.34 kg. A value that cannot be applied (its
   case was replaced by an example or a file, or deleted) is kept, shown beside its field with the reason
   and a button that applies it (:class:`workbench.workspace.Unapplied`);
2. then every action (:func:`action`: units, New case, Duplicate, Load example, uploads, page changes,
   presets, runs), in the order received.

Each step runs on its own, guarded (:func:`guarded`): an unexpected exception restores the workspace to
what it was before the step, is logged with its traceback, and the page shows a plain message with a
"Download this case" button (:func:`show_fault`) instead of Streamlit's error page. The page body is
guarded the same way (:func:`guarded_page`).

Handlers are registered with :func:`handler` (a plain decorator), so tests can list every callback and
force an exception in each.
"""

from __future__ import annotations

import copy
import functools
import logging
import traceback
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass, field

import streamlit as st

_LOG = logging.getLogger("crashcalc.workbench")
_QUEUE = "_events"              # what the callbacks of this rerun recorded, in arrival order
_FAULT = "_fault"               # the last unexpected failure: (what, when) for the message
KEY = "workspace"               # the session's workspace (workbench.session.KEY)

#: Every registered action handler, by name (module:qualname).
HANDLERS: dict[str, Callable] = {}
#: Every widget callback (a recorder, or a callback that only keeps a choice of the page), by name.
CALLBACKS: dict[str, Callable] = {}


def handler(fn: Callable) -> Callable:
    """Register ``fn`` as an action handler (the function a button or choice asks for), unchanged."""
    HANDLERS[f"{fn.__module__}:{fn.__qualname__}"] = fn
    return fn


def safe(fn: Callable) -> Callable:
    """A widget callback that can never take the page down: an unexpected exception is logged with its
    traceback and reported by :func:`show_fault`, and what the callback had recorded before it failed is
    dropped (a grid's first cells, say), so the message's "nothing was changed" holds; nothing else happens
    (a callback here only records or keeps a choice, so there is nothing to restore)."""
    @functools.wraps(fn)
    def callback(*args, **kwargs):
        mark = len(st.session_state.get(_QUEUE, ()))
        try:
            return fn(*args, **kwargs)
        except Exception:               # noqa: BLE001
            _LOG.error("unexpected failure in the callback %s:\n%s", fn.__qualname__, traceback.format_exc())
            del st.session_state.get(_QUEUE, [])[mark:]
            st.session_state[_FAULT] = "taking in what you did"
            return None

    CALLBACKS[f"{fn.__module__}:{fn.__qualname__}"] = callback
    return callback


def _name(fn: Callable) -> str:
    name = f"{fn.__module__}:{fn.__qualname__}"
    known = HANDLERS.get(name)
    if known is not fn and not _same_definition(known, fn):
        raise ValueError(f"{name} is not a registered handler (decorate it with workbench.events.handler)")
    return name


def _same_definition(a, b) -> bool:
    """Whether two functions are one definition run twice. A page's handlers (the Cases page's) are defined
    anew by every run of the page, in every session: a button one session drew names the function of its
    run, which another session's run of the page has replaced in :data:`HANDLERS` since (so such a handler
    uses only what its page imports, never the page's own variables)."""
    ca, cb = getattr(a, "__code__", None), getattr(b, "__code__", None)
    return ca is not None and cb is not None and (ca.co_filename, ca.co_firstlineno) == (cb.co_filename,
                                                                                       cb.co_firstlineno)


@dataclass
class Edit:
    """A value typed into a field or a grid: the entry and revision it was typed on, the path, the value
    (in crashcalc's axes; None removes the field), the widget that sent it, and its order (0 a field,
    1 a grid)."""

    entry_id: str
    revision: int
    path: str
    value: object
    widget: str = ""
    order: int = 0
    seq: int = 0


@dataclass
class Action:
    """Anything else a widget asks for: a registered handler and its arguments."""

    name: str
    args: tuple = ()
    kwargs: dict = field(default_factory=dict)
    seq: int = 0


def _queue() -> list:
    return st.session_state.setdefault(_QUEUE, [])


def edit(entry_id: str, revision: int, path: str, value, widget: str = "", order: int = 0) -> None:
    """Record a typed value (called by the input widgets' callbacks; applied by :func:`apply`)."""
    q = _queue()
    q.append(Edit(entry_id, revision, path, copy.deepcopy(value), widget, order, len(q)))


def action(fn: Callable, *args, **kwargs) -> None:
    """Record an action: the registered handler ``fn`` with its arguments, applied after the edits."""
    q = _queue()
    q.append(Action(_name(fn), args, kwargs, len(q)))


def on(fn: Callable, *args, **kwargs) -> dict:
    """The callback arguments of a widget that asks for action ``fn(*args, **kwargs)``: pass them as
    ``on_click=`` / ``on_change=`` with ``**events.on(fn, ...)`` replaced by the keyword the widget takes
    (:func:`on_click`, :func:`on_change`)."""
    _name(fn)
    return {"args": (fn, args, kwargs)}


@safe
def _record(fn: Callable, args: tuple, kwargs: dict) -> None:
    action(fn, *args, **kwargs)


def on_click(fn: Callable, *args, **kwargs) -> dict:
    """``st.button(..., **on_click(handler, arg))``: the click recorded as an action."""
    return {"on_click": _record, **on(fn, *args, **kwargs)}


def on_change(fn: Callable, *args, **kwargs) -> dict:
    """``st.radio(..., **on_change(handler, arg))``: the change recorded as an action."""
    return {"on_change": _record, **on(fn, *args, **kwargs)}


def pending() -> list:
    """What has been recorded and not applied yet (for tests and the fragment runs)."""
    return list(st.session_state.get(_QUEUE, []))


# ------------------------------------------------------------------ applying --

def ordered(items: list) -> list:
    """Edits (fields, then grids, each in arrival order) before actions (in arrival order).

    >>> a, b, c = Action("x", seq=0), Edit("c1", 1, "g", 1.0, seq=1), Edit("c1", 1, "t", [], order=1, seq=2)
    >>> [type(i).__name__ for i in ordered([a, c, b])]
    ['Edit', 'Edit', 'Action']
    >>> ordered([a, c, b])[0] is b
    True
    """
    edits = sorted((i for i in items if isinstance(i, Edit)), key=lambda e: (e.order, e.seq))
    actions = sorted((i for i in items if isinstance(i, Action)), key=lambda a: a.seq)
    return [*edits, *actions]


def apply() -> None:
    """Apply what this rerun's callbacks recorded, in the order of :func:`ordered`, each step guarded."""
    items = st.session_state.pop(_QUEUE, None)
    if not items:
        return
    for item in ordered(items):
        if isinstance(item, Edit):
            guarded(f"the value typed at {item.path}", _apply_edit, item)
        else:
            fn = HANDLERS.get(item.name)
            if fn is None:          # a handler renamed while a session ran: nothing to call
                _LOG.warning("no handler %s for a recorded action", item.name)
                continue
            guarded(_describe(fn), fn, *item.args, **item.kwargs)


def _describe(fn: Callable) -> str:
    doc = (fn.__doc__ or "").strip().split("\n")[0].rstrip(".")
    return doc[0].lower() + doc[1:] if doc else fn.__name__.strip("_").replace("_", " ")


def _apply_edit(e: Edit) -> None:
    message = st.session_state[KEY].apply_typed(e.entry_id, e.revision, e.path, e.value, e.widget)
    if message:
        from . import session

        session.flash("warning", session.plain(message))


def guarded(what: str, fn: Callable, *args, restore: bool = True, **kwargs):
    """Run ``fn``; on an unexpected exception restore the workspace as it was (``restore``: False for a
    part of the page that only draws, such as the sidebar), log the traceback and keep a plain message for
    the page (:func:`show_fault`). Streamlit's own control flow (rerun, stop, page switch) passes through."""
    ss = st.session_state
    before = copy.deepcopy(ss[KEY]) if restore and KEY in ss else None
    try:
        return fn(*args, **kwargs)
    except Exception:                   # noqa: BLE001 -- the point: nothing may take the page down
        _LOG.error("unexpected failure in %s:\n%s", what, traceback.format_exc())
        if before is not None:
            ss[KEY] = before
        ss[_FAULT] = what
        return None


@contextmanager
def guarded_page(download: Callable[[], None] | None = None):
    """The body of a page: an unexpected exception is logged and ends the page with a plain message and
    the case's download (``download`` draws it); the workspace is left as the page found it."""
    ss = st.session_state
    before = copy.deepcopy(ss[KEY]) if KEY in ss else None
    try:
        yield
    except Exception:                   # noqa: BLE001
        _LOG.error("unexpected failure on the page:\n%s", traceback.format_exc())
        if before is not None:
            ss[KEY] = before
        _fault_box("showing this page", download)


def take_fault() -> str | None:
    """The failure recorded by the last guarded step, cleared."""
    return st.session_state.pop(_FAULT, None)


def show_fault(download: Callable[..., None] | None = None) -> None:
    """The message of a failure recorded by a guarded step (once), with the case's download, in a container
    of its own (drawn whether there is a failure or not: what follows keeps its place)."""
    slot = st.container()
    what = take_fault()
    if what is not None:
        _fault_box(what, download, slot)


def _fault_box(what: str, download: Callable[..., None] | None, where=None) -> None:
    from .text import plain

    where = where if where is not None else st.container()
    where.error(f"**Something went wrong in {plain(what)}.** Nothing was changed by it: the case is as it was "
                "before. The problem was written to the server's log. Download the case to keep your work, "
                "then carry on or reload the page.")
    if download is not None:
        download(where)
