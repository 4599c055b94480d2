"""The job manager: the server's heavy work (Monte Carlo, sweeps) run as jobs in a bounded executor.

A page submits a job for its *owner* (one browser session) under a *key*, what the result depends on
(the case's JSON and the outputs, say): :meth:`Manager.submit`. The manager

* runs at most ``settings.running`` jobs at once, server-wide, on its backend
  (:mod:`workbench.jobs.backends`); the others wait in one queue, first come first served, whose length is
  bounded (``settings.queue``): a submission beyond it is refused (:class:`Busy`), never queued unbounded;
* lets an owner follow one job at a time: a new submission of another key stops following the old one;
* shares a job between the owners that submit the same key while it is queued or running (a class that
  presses Run on the same example runs it once), and keeps every finished job's result in a
  :class:`Store` shared by the sessions, read-only, so the same key later is answered without a job;
* stops a job (cooperatively: the task polls its cancel flag between chunks) when its last owner cancels it,
  when its owner's session has been gone for :attr:`Manager.gone_after` s (a closed tab: the session's
  liveness is asked of the ``alive`` function the Streamlit side gives, by session id), or when it has run
  for longer than its time budget (``settings.seconds``); a job that has not stopped :attr:`Manager.kill_after`
  s after it was asked is killed (the local pool restarts its processes; a job that was running beside it
  is queued again, once);
* reports each owner's job as a :class:`Status`: the state, the progress, the place in the queue, the
  budget, and why it ended.

Everything the backend does (start a job, read its progress, see it end) happens in the manager's own
thread, every :attr:`Manager.tick` s; a page's call only reads or changes the manager's state under its lock,
so a script run never waits for a backend. Nothing here imports Streamlit (:mod:`workbench.jobs.panel`
binds it).

>>> from workbench.jobs.settings import Settings
>>> def total(values, progress, cancel):
...     return sum(values)
>>> m = Manager(Settings(workers=1, running=1), InlineBackend())
>>> m.submit("session-a", "total:1..4", total, [1, 2, 3, 4]).state
'queued'
>>> m.step(); m.step()
>>> m.status("session-a").state, m.result("total:1..4")
('done', 10)
"""

from __future__ import annotations

import itertools
import logging
import pickle
import threading
import time
from collections import OrderedDict, deque
from dataclasses import dataclass, field

from .backends import Channel, Handle, Outcome, Progress, run_task
from .settings import Settings

_LOG = logging.getLogger(__name__)

QUEUED, RUNNING, DONE, CANCELLED, FAILED, TIMED_OUT = "queued", "running", "done", "cancelled", "failed", "timed_out"
ACTIVE = (QUEUED, RUNNING)
#: Why a job an owner followed stopped without a result (:attr:`Status.reason`).
BY_OWNER, SESSION_GONE, BUDGET, REPLACED, SHUTDOWN = "cancelled", "session", "budget", "replaced", "shutdown"
#: Results kept, and most bytes they take (pickled), whichever bound is met first.
KEEP, KEEP_BYTES = 64, 256 * 2 ** 20
#: Owners remembered after their session went away [s] (a tab that reconnects sees what became of its job).
FORGET_AFTER = 300.0
#: Most owners remembered at all (the oldest with no active job forgotten first).
MOST_OWNERS = 10_000


class Busy(RuntimeError):
    """A submission the queue has no room for: the message says so, for the page to show."""


@dataclass(frozen=True)
class Status:
    """An owner's job as a page shows it.

    ``state``: "queued", "running", "done", "cancelled", "failed" or "timed_out". ``position``: 1 for the
    next job to run, while queued. ``queued``, ``running``, ``cap``: the server's queue, its running jobs
    and how many may run at once. ``elapsed``: seconds it has run [s]; ``budget``: its time budget [s].
    ``stopping``: asked to stop, not stopped yet. ``reason``: why it stopped without a result
    ("cancelled": by its owner, "session": the owner's session went away, "budget": the time budget, or
    "replaced", "shutdown"). ``error``: a failure's message (``field`` and ``message`` when a task refused
    an input).
    """

    key: str
    state: str
    progress: Progress = Progress()
    position: int = 0
    queued: int = 0
    running: int = 0
    cap: int = 1
    elapsed: float = 0.0
    budget: float = 0.0
    stopping: bool = False
    reason: str = ""
    error: str = ""
    field: str = ""
    message: str = ""

    @property
    def active(self) -> bool:
        return self.state in ACTIVE


class Store:
    """Finished jobs' results by key, the most recently used kept (at most :data:`KEEP`, and
    :data:`KEEP_BYTES` by their pickled size); shared by the sessions: a page reads a result, never
    changes it."""

    def __init__(self, keep: int = KEEP, keep_bytes: int = KEEP_BYTES):
        self.keep, self.keep_bytes = keep, keep_bytes
        self._items: OrderedDict[str, tuple[object, int]] = OrderedDict()
        self._bytes = 0
        self._lock = threading.Lock()

    def get(self, key: str):
        with self._lock:
            item = self._items.get(key)
            if item is None:
                return None
            self._items.move_to_end(key)
            return item[0]

    def put(self, key: str, value, size: int) -> None:
        with self._lock:
            old = self._items.pop(key, None)
            if old is not None:
                self._bytes -= old[1]
            self._items[key] = (value, size)
            self._bytes += size
            while len(self._items) > 1 and (len(self._items) > self.keep or self._bytes > self.keep_bytes):
                _, (_, gone) = self._items.popitem(last=False)
                self._bytes -= gone

    def clear(self) -> None:
        with self._lock:
            self._items.clear()
            self._bytes = 0

    def __len__(self) -> int:
        return len(self._items)


@dataclass(eq=False)
class _Job:
    id: int
    key: str
    call: object
    args: tuple
    kwargs: dict
    owners: dict = field(default_factory=dict)           # owner -> session id (None: not known)
    state: str = QUEUED
    handle: Handle | None = None
    progress: Progress = Progress()
    started: float = 0.0
    stop: str = ""                                       # why it was asked to stop ("" while it was not)
    stop_asked: float = 0.0
    requeued: bool = False
    outcome: Outcome | None = None


@dataclass(eq=False)
class _Ticket:
    """What one owner follows: a job, and whether the owner stopped following it (and why)."""

    owner: str
    session: str | None
    job: _Job
    reason: str = ""
    progress: Progress | None = None                     # the job's progress when the owner left it
    gone_since: float = 0.0                              # the session was found gone at (0: it was not)


class Manager:
    """The server's jobs (see the module docstring).

    Parameters
    ----------
    settings : Settings
        Caps, queue length, time budget.
    backend : backend, optional
        Where jobs run (:class:`~workbench.jobs.backends.ProcessBackend` or
        :class:`~workbench.jobs.backends.DaskBackend`); default: made from ``settings``.
    alive : callable ``(session_id) -> bool``, optional
        Whether a session is still there; None: every session is.
    tick : float
        Seconds between two looks at the running jobs [s].
    gone_after : float
        Seconds a session must have been gone before its jobs stop [s]: a websocket that reconnects at
        once (a network blip) keeps its job.
    kill_after : float
        Seconds a job asked to stop may take before it is killed [s].
    """

    def __init__(self, settings: Settings, backend=None, *, alive=None, tick: float = 0.2,
                 gone_after: float = 3.0, kill_after: float = 5.0, store: Store | None = None):
        self.settings = settings
        self.backend = backend if backend is not None else make_backend(settings)
        self.alive = alive
        self.tick, self.gone_after, self.kill_after = tick, gone_after, kill_after
        self.store = store if store is not None else Store()
        self._lock = threading.RLock()
        self._changed = threading.Condition(self._lock)
        self._queue: deque[_Job] = deque()
        self._running: list[_Job] = []
        self._live: dict[str, _Job] = {}                 # key -> the queued or running job others may join
        self._tickets: OrderedDict[str, _Ticket] = OrderedDict()
        self._ids = itertools.count(1)
        self._thread: threading.Thread | None = None
        self._stopping = False
        self._backend_error = ""
        self._backend_retry = 0.0
        self._next_forget = 0.0
        self._poked = False
        self.finished = 0

    # ------------------------------------------------------------------------------------------ life --
    def start(self) -> "Manager":
        """Start the backend (the local pool's processes warm up meanwhile) and the manager's thread;
        later calls do nothing. A backend that cannot start is said by every job's failure."""
        with self._lock:
            if self._thread is not None or self._stopping:
                return self
            self._thread = threading.Thread(target=self._loop, name="crashcalc-jobs", daemon=True)
        self._start_backend()
        with self._lock:
            if not self._stopping:
                self._thread.start()
        return self

    @property
    def started(self) -> bool:
        """Whether :meth:`start` was called (and not :meth:`shutdown` since)."""
        thread = self._thread
        return thread is not None and thread.is_alive()

    def _start_backend(self) -> bool:
        try:
            self.backend.start()
        except Exception as exc:  # noqa: BLE001 -- an unreachable scheduler: said on the page, retried
            self._backend_error = f"the {self.backend.name} cannot be used: {type(exc).__name__}: {exc}"
            self._backend_retry = time.monotonic() + 10.0
            _LOG.error("jobs: %s", self._backend_error)
            return False
        self._backend_error = ""
        return True

    def shutdown(self, backend: bool = True) -> None:
        """Stop every job, the manager's thread and (``backend``) the backend: the server exits."""
        with self._lock:
            self._stopping = True
            for ticket in list(self._tickets.values()):
                if ticket.job.state in ACTIVE and not ticket.reason:
                    self._leave(ticket, SHUTDOWN)
            self._changed.notify_all()
            thread, self._thread = self._thread, None
        if thread is not None and thread.ident is not None:
            thread.join(timeout=2 * self.tick + 1)
        if backend:
            self.backend.shutdown()

    def watch(self, alive) -> None:
        """Use ``alive(session_id) -> bool`` to find the sessions that went away."""
        self.alive = alive

    # ------------------------------------------------------------------------------------------ pages --
    def submit(self, owner: str, key: str, call, *args, session: str | None = None, **kwargs) -> Status:
        """Run ``call(*args, **kwargs)`` (a task: see :mod:`workbench.jobs.tasks`) for ``owner`` under
        ``key``; returns the owner's status. A result already stored under ``key`` is "done" at once; a job
        of ``key`` already queued or running is joined; the owner's previous job is left (stopped if nobody
        else follows it). Raises :class:`Busy` when the queue is full. ``session``: the owner's session id,
        whose end stops the job."""
        with self._lock:
            ticket = self._tickets.get(owner)
            if ticket is not None and ticket.job.key == key and ticket.job.state in ACTIVE and not ticket.reason:
                return self._status(ticket)                  # pressed twice: the job goes on
            if self.store.get(key) is not None:
                if ticket is not None and ticket.job.state in ACTIVE and not ticket.reason:
                    self._leave(ticket, REPLACED)
                done = _Job(0, key, None, (), {}, state=DONE)
                self._remember(_Ticket(owner, session, done))
                return self._status(self._tickets[owner])
            job = self._live.get(key)
            if job is None:
                mine = ticket is not None and ticket.job.state == QUEUED and not ticket.reason \
                    and set(ticket.job.owners) == {owner}           # leaves the queue as this one joins it
                waiting = len(self._queue) + 1 - mine - max(0, self.settings.running - len(self._running))
                if waiting > self.settings.queue:
                    waiting = len(self._queue)
                    raise Busy(f"The server is busy: {waiting:,} {'job is' if waiting == 1 else 'jobs are'} "
                               f"waiting, the most it queues, for the {len(self._running):,} running (at most "
                               f"{self.settings.running:,} at a time). Try again in a minute.")
                job = _Job(next(self._ids), key, call, tuple(args), dict(kwargs))
                self._queue.append(job)
                self._live[key] = job
            if ticket is not None and ticket.job.state in ACTIVE and not ticket.reason:
                self._leave(ticket, REPLACED)
            job.owners[owner] = session
            self._remember(_Ticket(owner, session, job))
            self._poked = True                       # the manager's thread starts it now, not at its next tick
            self._changed.notify_all()
            return self._status(self._tickets[owner])

    def status(self, owner: str, key: str | None = None) -> Status | None:
        """The owner's job (of ``key``, if given), or None if it has none (of that key)."""
        with self._lock:
            ticket = self._tickets.get(owner)
            if ticket is None or (key is not None and ticket.job.key != key):
                return None
            return self._status(ticket)

    def cancel(self, owner: str, reason: str = BY_OWNER) -> None:
        """The owner stops following its job; the job stops if nobody else follows it (a queued job leaves
        the queue at once, a running one at its next chunk)."""
        with self._lock:
            ticket = self._tickets.get(owner)
            if ticket is not None and ticket.job.state in ACTIVE and not ticket.reason:
                self._leave(ticket, reason)
                self._poked = True
                self._changed.notify_all()

    def end_session(self, owner: str) -> None:
        """The owner's session is gone: its job stops as :meth:`cancel` would, said as "session"."""
        self.cancel(owner, SESSION_GONE)

    def result(self, key: str):
        """The stored result of ``key`` (any owner's), or None."""
        return self.store.get(key)

    def wait(self, owner: str, timeout: float) -> Status | None:
        """Wait until the owner's job is no longer queued or running, at most ``timeout`` [s]; its status."""
        deadline = time.monotonic() + timeout
        with self._lock:
            while True:
                ticket = self._tickets.get(owner)
                if ticket is None:
                    return None
                if ticket.job.state not in ACTIVE or ticket.reason:
                    return self._status(ticket)
                left = deadline - time.monotonic()
                if left <= 0:
                    return self._status(ticket)
                self._changed.wait(min(left, self.tick))

    def counts(self) -> dict:
        """The server's jobs now: running, queued, finished so far, owners remembered."""
        with self._lock:
            return {"running": len(self._running), "queued": len(self._queue), "finished": self.finished,
                    "owners": len(self._tickets), "cap": self.settings.running, "queue": self.settings.queue}

    def forget(self) -> None:
        """Drop every stored result and every finished job's ticket (the tests' clean slate)."""
        with self._lock:
            self.store.clear()
            for owner in [o for o, t in self._tickets.items() if t.job.state not in ACTIVE or t.reason]:
                del self._tickets[owner]

    # ------------------------------------------------------------------------------------- internals --
    def _remember(self, ticket: _Ticket) -> None:
        self._tickets[ticket.owner] = ticket
        self._tickets.move_to_end(ticket.owner)
        if len(self._tickets) > MOST_OWNERS:
            for owner in list(self._tickets)[: len(self._tickets) - MOST_OWNERS]:
                t = self._tickets[owner]
                if t.job.state not in ACTIVE or t.reason:
                    del self._tickets[owner]

    def _status(self, ticket: _Ticket) -> Status:
        job, now = ticket.job, time.monotonic()
        common = dict(queued=len(self._queue), running=len(self._running), cap=self.settings.running,
                      budget=self.settings.seconds)
        if ticket.reason:                                   # the owner left it: stopped, for the owner
            reason = ticket.reason
            state = TIMED_OUT if reason == BUDGET else CANCELLED
            return Status(job.key, state, ticket.progress or job.progress, reason=reason, **common)
        if job.state == QUEUED:
            position = next((k + 1 for k, j in enumerate(self._queue) if j is job), 0)
            return Status(job.key, QUEUED, job.progress, position=position, **common)
        elapsed = (now - job.started) if job.started else 0.0
        if job.state == RUNNING:
            return Status(job.key, RUNNING, job.progress, elapsed=elapsed, stopping=bool(job.stop), **common)
        out = job.outcome or Outcome(job.state)
        reason = {TIMED_OUT: BUDGET, CANCELLED: job.stop or BY_OWNER}.get(job.state, "")
        return Status(job.key, job.state, job.progress, reason=reason, error=out.error, field=out.field,
                      message=out.message, **common)

    def _leave(self, ticket: _Ticket, reason: str) -> None:
        """The owner leaves its job (under the lock); the job stops if it has no owner left."""
        job = ticket.job
        ticket.reason, ticket.progress = reason, job.progress
        job.owners.pop(ticket.owner, None)
        if job.owners:
            return
        if job.state == QUEUED:
            self._queue.remove(job)
            self._live.pop(job.key, None)
            job.state, job.stop = CANCELLED, reason
            self.finished += 1
        elif job.state == RUNNING:
            self._ask_stop(job, reason)

    def _ask_stop(self, job: _Job, reason: str) -> None:
        if job.stop:
            return
        job.stop, job.stop_asked = reason, time.monotonic()
        self._live.pop(job.key, None)
        if job.handle is not None:
            try:
                job.handle.cancel()
            except Exception:  # noqa: BLE001 -- a backend gone: the job ends as lost anyway
                _LOG.exception("jobs: could not ask job %s to stop", job.id)

    def _loop(self) -> None:
        while True:
            with self._lock:
                if self._stopping and not self._running:
                    return
                if not self._poked:
                    self._changed.wait(self.tick)
                self._poked = False
                if self._stopping and not self._running:
                    return
            try:
                self.step()
            except Exception:  # noqa: BLE001 -- the manager's thread must outlive any one job's trouble
                _LOG.exception("jobs: the manager's step failed")

    def step(self) -> None:
        """One look at everything: finished jobs, progress, budgets, gone sessions, then start what may
        start (the manager's thread calls it every :attr:`tick` s; a test may call it itself)."""
        now = time.monotonic()
        with self._lock:
            running = list(self._running)
        for job in running:
            self._look_at(job, now)
        self._check_sessions(now)
        self._dispatch()

    def _look_at(self, job: _Job, now: float) -> None:
        handle = job.handle
        if handle is None:                               # being handed to the backend
            return
        if handle.done():
            outcome = handle.outcome()
            self._finish(job, outcome)
            return
        progress = handle.progress()
        with self._lock:
            if progress is not None:
                job.progress = progress
            if not job.stop and now - job.started > self.settings.seconds:
                for owner in list(job.owners):
                    ticket = self._tickets.get(owner)
                    if ticket is not None and ticket.job is job:
                        ticket.reason, ticket.progress = BUDGET, job.progress
                job.owners.clear()
                self._ask_stop(job, BUDGET)
            kill = bool(job.stop) and now - job.stop_asked > self.kill_after
        if kill:
            _LOG.warning("jobs: job %s did not stop within %.0f s of being asked (%s): killed", job.id,
                         self.kill_after, job.stop)
            job.stop_asked = now                         # once per kill_after, not every tick
            try:
                handle.kill()
            except Exception:  # noqa: BLE001
                _LOG.exception("jobs: could not kill job %s", job.id)

    def _finish(self, job: _Job, outcome: Outcome) -> None:
        value, size = None, 0
        if outcome.state == "done":
            try:
                value, size = pickle.loads(outcome.payload), len(outcome.payload)
            except Exception as exc:  # noqa: BLE001
                outcome = Outcome("failed", error=f"the job's result could not be read: {type(exc).__name__}: {exc}")
        if value is not None:
            self.store.put(job.key, value, size)
        with self._lock:
            if job.handle is not None:
                job.handle.release()
            if job in self._running:
                self._running.remove(job)
            if outcome.state == "lost" and not job.stop and not job.requeued and job.owners:
                job.requeued, job.handle, job.state, job.started = True, None, QUEUED, 0.0
                job.progress = Progress()
                self._queue.appendleft(job)              # a worker lost beside a killed job: run it again, once
                _LOG.warning("jobs: job %s queued again (%s)", job.id, outcome.error)
                self._changed.notify_all()
                return
            if self._live.get(job.key) is job:
                del self._live[job.key]
            if outcome.state == "done":
                job.state = DONE
            elif outcome.state == "failed" or (outcome.state == "lost" and not job.stop):
                job.state = FAILED
                if outcome.state == "lost":
                    outcome = Outcome("failed", error=f"the job stopped before it ended: {outcome.error}")
            else:
                job.state = TIMED_OUT if job.stop == BUDGET else CANCELLED
            job.outcome = outcome
            self.finished += 1
            self._changed.notify_all()

    def _check_sessions(self, now: float) -> None:
        alive = self.alive
        if alive is None:
            return
        with self._lock:
            every = now >= self._next_forget                 # all owners every 10 s, those with a job every tick
            if every:
                self._next_forget = now + 10.0
            tickets = [t for t in self._tickets.values() if every or (t.job.state in ACTIVE and not t.reason)]
        for ticket in tickets:
            if ticket.session is None:
                continue
            try:
                here = bool(alive(ticket.session))
            except Exception:  # noqa: BLE001 -- a runtime that cannot answer: assume the session is there
                here = True
            with self._lock:
                if here:
                    ticket.gone_since = 0.0
                    continue
                ticket.gone_since = ticket.gone_since or now
                gone = now - ticket.gone_since
                if ticket.job.state in ACTIVE and not ticket.reason and gone >= self.gone_after:
                    self._leave(ticket, SESSION_GONE)
                    _LOG.info("jobs: session %s gone for %.1f s: its job %s left", ticket.session, gone,
                              ticket.job.id)
                elif gone >= FORGET_AFTER and self._tickets.get(ticket.owner) is ticket and (
                        ticket.job.state not in ACTIVE or ticket.reason):
                    del self._tickets[ticket.owner]

    def _dispatch(self) -> None:
        while True:
            with self._lock:
                if self._stopping or not self._queue or len(self._running) >= self.settings.running:
                    return
                if self._backend_error and time.monotonic() < self._backend_retry:
                    job = self._queue.popleft()
                    self._live.pop(job.key, None)
                    job.state, job.outcome = FAILED, Outcome("failed", error=self._backend_error)
                    self.finished += 1
                    self._changed.notify_all()
                    continue
                job = self._queue.popleft()
                job.state, job.started = RUNNING, time.monotonic()
                self._running.append(job)
            if self._backend_error and not self._start_backend():
                self._finish(job, Outcome("failed", error=self._backend_error))
                continue
            try:
                handle = self.backend.submit(job.call, job.args, job.kwargs)
            except Exception as exc:  # noqa: BLE001 -- said on the page as the job's failure
                _LOG.exception("jobs: could not start job %s", job.id)
                self._finish(job, Outcome("failed", error=f"the job could not start: {type(exc).__name__}: {exc}"))
                continue
            with self._lock:
                job.handle = handle
                job.started = time.monotonic()
                if job.stop:                              # left while it was being handed over
                    job.stop_asked = job.started
                    handle.cancel()
                self._changed.notify_all()
            handle.on_done(self._poke)

    def _poke(self) -> None:
        """A job ended: the manager's thread looks now."""
        with self._lock:
            self._poked = True
            self._changed.notify_all()


class InlineHandle(Handle):
    """A task already run (by :class:`InlineBackend`)."""

    def __init__(self, outcome: Outcome):
        self._outcome = outcome

    def done(self) -> bool:
        return True

    def outcome(self) -> Outcome:
        return self._outcome

    def progress(self) -> Progress | None:
        return None

    def cancel(self) -> None:
        pass

    def kill(self) -> None:
        pass


class InlineBackend:
    """Runs each task at once in the caller's thread (the doctests' backend; no cancel, no progress)."""

    name = "inline runner"

    def start(self) -> None:
        pass

    def submit(self, call, args: tuple = (), kwargs: dict | None = None) -> InlineHandle:
        return InlineHandle(run_task(call, args, kwargs or {}, Channel()))

    def pids(self) -> list[int]:
        return []

    def shutdown(self) -> None:
        pass


def make_backend(settings: Settings):
    """The backend the settings name: a dask cluster (``settings.scheduler``) or a local process pool."""
    from .backends import DaskBackend, ProcessBackend

    if settings.scheduler:
        return DaskBackend(settings.scheduler)
    return ProcessBackend(settings.workers)
