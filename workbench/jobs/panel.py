"""The Streamlit side of the job executor: the session's binding to the server's job manager, and the panel
a page shows while its job waits or runs (its place in the queue, or a progress bar, and Cancel).

A page's job belongs to its *owner*, a token kept in the session's state (AppTest's sessions all share
one session id; a token never collides), and is bound to the session's id, whose end the manager watches:
:func:`session_alive` asks Streamlit's runtime whether the session still has its websocket
(``Runtime.is_active_session``: false from the moment the tab closes or its connection drops). That is
not a heartbeat: a browser slows the timers of a tab in the background, never its connection.

How a page uses it (the Uncertainty page; the What-if page's large sweeps alike)::

    key = run_key(draft, outputs)                       # what the result depends on
    result = panel.result(key)                          # a finished job's, whichever session ran it
    status = panel.status(key)                          # this session's job of that key, or None
    if status is not None and status.active:
        panel.progress_panel(status, describe, on_cancel=_cancel, args=(page,))   # refreshes itself
    ...
    # in the Run button's on_click callback:
    panel.submit(key, tasks.montecarlo, case, outputs)  # may raise jobs.Busy (the queue is full)
    # in the Cancel button's callback:
    panel.cancel()
"""

from __future__ import annotations

import logging
import uuid

import streamlit as st

from . import Busy, Manager, SettingsError, Status, shared
from .manager import QUEUED, RUNNING

#: Seconds between two refreshes of the panel: while the job runs, and while it waits in the queue (each
#: refresh is a fragment run on the server: the queue's sessions refresh less often).
POLL_RUNNING = 0.5
POLL_QUEUED = 2.0
#: The session state's key of the session's owner token.
OWNER = "_jobs_owner"
_LOG = logging.getLogger(__name__)


def session_alive(session_id: str) -> bool:
    """Whether the Streamlit session ``session_id`` still has its websocket (True outside a server: AppTest,
    a bare script)."""
    from streamlit.runtime import Runtime

    if not Runtime.exists():
        return True
    return Runtime.instance().is_active_session(session_id)


def session_id() -> str | None:
    """This script run's session id (None outside a script run)."""
    from streamlit.runtime.scriptrunner import get_script_run_ctx

    ctx = get_script_run_ctx()
    return None if ctx is None else ctx.session_id


def owner() -> str:
    """This session's owner token (made on first use)."""
    ss = st.session_state
    if OWNER not in ss:
        ss[OWNER] = uuid.uuid4().hex
    return ss[OWNER]


def manager() -> Manager:
    """The server's job manager, started, watching the sessions; raises :class:`~workbench.jobs.SettingsError`
    when a server setting is not valid."""
    m = shared()
    if m.alive is None:
        m.watch(session_alive)
    return m.start()


def submit(key: str, call, *args, **kwargs) -> Status:
    """Submit ``call(*args, **kwargs)`` for this session under ``key`` (see
    :meth:`workbench.jobs.Manager.submit`); raises :class:`~workbench.jobs.Busy` when the queue is full."""
    return manager().submit(owner(), key, call, *args, session=session_id(), **kwargs)


def status(key: str | None = None) -> Status | None:
    """This session's job (of ``key``), or None."""
    return manager().status(owner(), key)


def result(key: str):
    """The stored result of ``key`` (a finished job's, any session's), or None."""
    return manager().result(key)


def cancel() -> None:
    """Stop this session's job (it goes on if another session follows it too)."""
    manager().cancel(owner())


def wait(timeout: float) -> Status | None:
    """Wait at most ``timeout`` [s] for this session's job to end (a small job then shows in the same run)."""
    return manager().wait(owner(), timeout)


def ordinal(k: int) -> str:
    """1 -> "1st", 2 -> "2nd", 11 -> "11th".

    >>> [ordinal(k) for k in (1, 2, 3, 4, 11, 12, 13, 21, 22, 101)]
    ['1st', '2nd', '3rd', '4th', '11th', '12th', '13th', '21st', '22nd', '101st']
    """
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


def jobs_text(k: int) -> str:
    """``k`` jobs in words.

    >>> jobs_text(1), jobs_text(3)
    ('1 job', '3 jobs')
    """
    return f"{k:,} job" + ("" if k == 1 else "s")


def queue_text(s: Status) -> str:
    """A waiting job's line: its place in the queue and what runs meanwhile.

    >>> queue_text(Status("k", "queued", position=2, queued=3, running=1, cap=1))
    'Waiting for a free worker: 2nd in the queue (this server runs 1 job at a time: 1 running, 3 waiting)'
    """
    ahead = "next to run" if s.position == 1 else f"{ordinal(s.position)} in the queue"
    return (f"Waiting for a free worker: {ahead} (this server runs {jobs_text(s.cap)} at a time: "
            f"{s.running:,} running, {s.queued:,} waiting)")


def budget_text(s: Status) -> str:
    return f"Running for {s.elapsed:,.0f} s of the {s.budget:,.0f} s a job may take on this server."


def settings_error() -> str:
    """The message of a server setting that is not valid ("" when they all are)."""
    try:
        shared()
    except SettingsError as exc:
        return f"The server's job settings are not valid: {exc}. Ask whoever runs the server (docs/deployment.md)."
    return ""


def progress_panel(current: Status, describe, *, on_cancel, args: tuple = (), cancel_key: str = "job_cancel") -> None:
    """The panel of this session's waiting or running job: a fragment that refreshes itself every
    :data:`POLL_RUNNING` s (:data:`POLL_QUEUED` s while it waits) and reruns the whole page when the job
    starts or ends. ``describe(status) -> str``: the progress bar's text while it runs; ``on_cancel(*args)``:
    the Cancel button's callback (which calls :func:`cancel`)."""
    every = POLL_QUEUED if current.state == QUEUED else POLL_RUNNING
    st.fragment(_panel, run_every=every)(current.key, current.state, describe, on_cancel, tuple(args), cancel_key)


def _panel(key: str, state: str, describe, on_cancel, args: tuple, cancel_key: str) -> None:
    now = status(key)
    if now is None or now.state != state:
        st.rerun()                                   # it started (a new refresh rate) or it ended: the page
    if now.state == QUEUED:
        st.progress(0.0, text=queue_text(now))
    else:
        st.progress(now.progress.fraction, text="Stopping\u2026" if now.stopping else describe(now))
        if now.state == RUNNING:
            st.caption(budget_text(now))
    st.button("Cancel", key=cancel_key, on_click=on_cancel, args=args, disabled=now.stopping)


__all__ = ["Busy", "cancel", "manager", "owner", "progress_panel", "queue_text", "result", "session_alive",
           "session_id", "settings_error", "status", "submit", "wait"]
