"""Where jobs run: a local process pool (:class:`ProcessBackend`, the default) or a ``dask.distributed``
cluster (:class:`DaskBackend`, when ``CRASHCALC_SCHEDULER`` names its scheduler), behind one API.

A backend runs a task, a module-level function ``call(*args, progress=..., cancel=..., **kwargs)``, and
gives a :class:`Handle`: :meth:`~Handle.done`, :meth:`~Handle.outcome`, :meth:`~Handle.progress`,
:meth:`~Handle.cancel` (a request the task sees at its next chunk), :meth:`~Handle.kill` (the last resort of
a task that does not stop) and :meth:`~Handle.release`. The task reports its progress and asks whether it
is cancelled through a *channel* on its side:

* the process pool: a block of shared memory (:func:`multiprocessing.RawArray`) made before the pool's
  processes, given to each of them as it starts; one slot per process (a job runs in one process at a
  time), each slot a cancel flag and the progress, written under a sequence number so that a reader never
  sees half an update;
* dask: a ``distributed.Event`` per job for the cancel flag and a ``distributed.Variable`` for the
  progress, both kept on the scheduler; the task looks at them at most every :data:`DASK_LOOK` s.

The task runs inside :func:`run_task`, which turns what it raised into an :class:`Outcome`: a refused input
(``InputError``, ``CollisionError``, ``ValueError``) is a failure whose message names the field; anything
else is a failure saying what went wrong (and its traceback goes to the worker's log), never an exception
in the server. A result comes back pickled (its size bounds the store of results).

The process pool uses the ``forkserver`` start method where there is one (Linux; else ``spawn``): a
Streamlit server is multi-threaded, and ``fork`` there can copy a lock held by another thread. The
fork server imports :data:`PRELOAD` once; each process forked from it runs :func:`_init_worker`, which
solves a tiny Monte Carlo of every kind so that its first job does not pay the first uses.
"""

from __future__ import annotations

import abc
import contextlib
import importlib
import logging
import multiprocessing
import os
import pickle
import threading
import time
import traceback
import uuid
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

_LOG = logging.getLogger(__name__)

#: Modules the fork server imports once, for every process it forks.
PRELOAD = ("workbench.jobs.tasks", "workbench.plots")
#: Niceness added to a pool process (Unix): under contention for the cores, the server's page runs come first
#: and the jobs take what is left (an idle core is still the job's in full).
NICE = 10
#: Seconds between a dask task's looks at its cancel flag and progress (each is a round trip to the scheduler).
DASK_LOOK = 0.2
#: int64 words of a pool slot: sequence number, cancel flag, done, total, step, steps.
_SLOT = 6
_SEQ, _CANCEL, _DONE, _TOTAL, _STEP, _STEPS = range(_SLOT)


@dataclass(frozen=True)
class Progress:
    """A job's progress: ``done`` of ``total`` units (samples, points) of step ``step`` of ``steps``
    (a Monte Carlo's second pass for the exact percentiles is step 2 of 2)."""

    done: int = 0
    total: int = 0
    step: int = 1
    steps: int = 1

    @property
    def fraction(self) -> float:
        """Of the whole job, the steps counted equal [-], in [0, 1]."""
        if self.total <= 0:
            return 0.0
        part = min(max(self.done / self.total, 0.0), 1.0)
        return min(max((self.step - 1 + part) / max(self.steps, 1), 0.0), 1.0)


@dataclass(frozen=True)
class Outcome:
    """How a task ended: ``state`` "done" (``payload`` the pickled result), "cancelled" (it saw its cancel
    flag), "failed" (``error`` says why; ``field`` and ``message`` when an input was refused) or "lost" (the
    process or worker running it went away)."""

    state: str
    payload: bytes = b""
    error: str = ""
    field: str = ""
    message: str = ""


class Channel:
    """The task's side of a job: report progress, ask whether it is cancelled (a channel of no backend:
    progress is dropped and nothing cancels; what a test or the command line gives a task)."""

    def progress(self, done: int, total: int, step: int = 1, steps: int = 1) -> None:
        pass

    def cancelled(self) -> bool:
        return False


def resolve(call):
    """A task given as ``"module:function"`` or as the function itself -> the function."""
    if callable(call):
        return call
    module, _, name = str(call).partition(":")
    return getattr(importlib.import_module(module), name)


def run_task(call, args: tuple, kwargs: dict, channel: Channel) -> Outcome:
    """Run one task in a worker and say how it ended (never raises)."""
    from crashcalc.batch import Cancelled
    from crashcalc.checks import CollisionError
    from crashcalc.validation import InputError

    try:
        result = resolve(call)(*args, progress=channel.progress, cancel=channel.cancelled, **kwargs)
        return Outcome("done", pickle.dumps(result, protocol=pickle.HIGHEST_PROTOCOL))
    except Cancelled:
        return Outcome("cancelled")
    except InputError as exc:
        return Outcome("failed", error=str(exc), field=exc.field, message=exc.message)
    except (CollisionError, ValueError) as exc:
        return Outcome("failed", error=str(exc))
    except MemoryError:
        return Outcome("failed", error="the job ran out of memory")
    except Exception as exc:  # noqa: BLE001 -- a task's failure is the page's message, its traceback the log's
        _LOG.error("job %s failed:\n%s", getattr(call, "__name__", call), traceback.format_exc())
        return Outcome("failed", error=f"the job failed: {type(exc).__name__}: {exc}")


class Handle(abc.ABC):
    """A job handed to a backend (see the module docstring)."""

    @abc.abstractmethod
    def done(self) -> bool:
        """(each backend's own)"""

    @abc.abstractmethod
    def outcome(self) -> Outcome:
        """(each backend's own)"""

    @abc.abstractmethod
    def progress(self) -> Progress | None:
        """(each backend's own)"""

    @abc.abstractmethod
    def cancel(self) -> None:
        """(each backend's own)"""

    @abc.abstractmethod
    def kill(self) -> None:
        """(each backend's own)"""

    def release(self) -> None:
        pass

    def on_done(self, callback) -> None:
        """Call ``callback()`` (in some thread) when the job ends: the manager looks at once, not at its next
        tick."""


# ------------------------------------------------------------------------------------------ process pool --

_SLOTS = None           # in a pool process: the shared slots


def _init_worker(slots, warm: bool, nice: int = NICE) -> None:
    """A pool process starts: keep the shared slots, yield the cores to the server (:data:`NICE`), and warm
    up (imports, first solves)."""
    global _SLOTS
    _SLOTS = slots
    if nice and hasattr(os, "nice"):
        with contextlib.suppress(OSError):
            os.nice(nice)
    if warm:
        try:
            from workbench.jobs import tasks
            tasks.warm_up()
        except Exception:  # noqa: BLE001 -- a warm-up is an optimisation, never a reason not to work
            _LOG.warning("job worker warm-up failed:\n%s", traceback.format_exc())


def _noop() -> int:
    return os.getpid()


class SlotChannel(Channel):
    """A pool task's channel: its slot of the shared array."""

    def __init__(self, slots, slot: int):
        self._a, self._base = slots, slot * _SLOT

    def progress(self, done: int, total: int, step: int = 1, steps: int = 1) -> None:
        a, b = self._a, self._base
        a[b + _SEQ] += 1                    # odd: being written
        a[b + _DONE], a[b + _TOTAL], a[b + _STEP], a[b + _STEPS] = int(done), int(total), int(step), int(steps)
        a[b + _SEQ] += 1

    def cancelled(self) -> bool:
        return bool(self._a[self._base + _CANCEL])


def _pool_entry(slot: int, call, args: tuple, kwargs: dict) -> Outcome:
    return run_task(call, args, kwargs, SlotChannel(_SLOTS, slot))


class PoolHandle(Handle):
    def __init__(self, backend: "ProcessBackend", future, slot: int):
        self._backend, self._future, self._slot = backend, future, slot
        self._released = False

    def done(self) -> bool:
        return self._future.done()

    def outcome(self) -> Outcome:
        try:
            return self._future.result(timeout=0)
        except BrokenProcessPool as exc:
            return Outcome("lost", error=f"its worker process stopped ({exc or 'the pool was restarted'})")
        except Exception as exc:  # noqa: BLE001 -- an outcome that did not unpickle, a cancelled future
            return Outcome("lost", error=f"its worker process did not answer ({type(exc).__name__}: {exc})")

    def progress(self) -> Progress | None:
        return self._backend.read(self._slot)

    def cancel(self) -> None:
        self._backend.flag(self._slot)

    def kill(self) -> None:
        self._backend.restart(f"a job did not stop (slot {self._slot})")

    def on_done(self, callback) -> None:
        self._future.add_done_callback(lambda _: callback())

    def release(self) -> None:
        if not self._released:
            self._released = True
            self._backend.free(self._slot)


class ProcessBackend:
    """A local pool of ``workers`` processes (:class:`concurrent.futures.ProcessPoolExecutor`)."""

    name = "local process pool"

    def __init__(self, workers: int, *, method: str | None = None, warm: bool = True,
                 preload: tuple[str, ...] = PRELOAD):
        if not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers: must be a whole number of at least 1; got {workers!r}")
        self.workers = workers
        methods = multiprocessing.get_all_start_methods()
        self.method = method or ("forkserver" if "forkserver" in methods else "spawn")
        self._ctx = multiprocessing.get_context(self.method)
        self._slots = self._ctx.RawArray("q", workers * _SLOT)
        self._free = list(range(workers))
        self._lock = threading.Lock()
        self._executor: ProcessPoolExecutor | None = None
        self._warm, self._preload = warm, preload
        self.restarts = 0

    def start(self) -> None:
        """Start the processes (at once, each warming up in its own time); later calls do nothing."""
        with self._lock:
            if self._executor is not None:
                return
            if self.method == "forkserver":
                self._ctx.set_forkserver_preload(list(self._preload))
            self._executor = self._new_executor()

    def _new_executor(self) -> ProcessPoolExecutor:
        ex = ProcessPoolExecutor(self.workers, mp_context=self._ctx, initializer=_init_worker,
                                 initargs=(self._slots, self._warm))
        for _ in range(self.workers):       # one no-op each: the pool starts its processes now, not at a job
            ex.submit(_noop)
        return ex

    def submit(self, call, args: tuple = (), kwargs: dict | None = None) -> PoolHandle:
        self.start()
        with self._lock:
            if not self._free:
                raise RuntimeError("no free worker: the manager asked for more jobs than the pool's processes")
            slot = self._free.pop(0)
            base = slot * _SLOT
            for k in range(_SLOT):
                self._slots[base + k] = 0
            executor = self._executor
        try:
            future = executor.submit(_pool_entry, slot, call, tuple(args), dict(kwargs or {}))
        except Exception:
            self.free(slot)
            raise
        return PoolHandle(self, future, slot)

    def read(self, slot: int) -> Progress | None:
        a, b = self._slots, slot * _SLOT
        for _ in range(100):
            seq = a[b + _SEQ]
            if seq % 2:
                continue
            values = (a[b + _DONE], a[b + _TOTAL], a[b + _STEP], a[b + _STEPS])
            if a[b + _SEQ] == seq:
                return Progress(*values) if seq else None
        return None

    def flag(self, slot: int) -> None:
        self._slots[slot * _SLOT + _CANCEL] = 1

    def free(self, slot: int) -> None:
        with self._lock:
            if slot not in self._free:
                self._free.append(slot)

    def pids(self) -> list[int]:
        """The pool's processes (for the benchmarks and tests)."""
        ex = self._executor
        procs = getattr(ex, "_processes", None) or {}
        return [p.pid for p in list(procs.values()) if p.pid is not None]

    def restart(self, reason: str) -> None:
        """Kill the pool's processes and start new ones: every job on the pool ends as "lost"."""
        with self._lock:
            old, self._executor = self._executor, None
            self.restarts += 1
        _LOG.warning("restarting the job pool: %s", reason)
        if old is not None:
            for proc in list((getattr(old, "_processes", None) or {}).values()):
                with contextlib.suppress(Exception):
                    proc.kill()
            with contextlib.suppress(Exception):
                old.shutdown(wait=False, cancel_futures=True)
        with self._lock:
            if self._executor is None:
                self._executor = self._new_executor()

    def shutdown(self) -> None:
        """Kill the processes (a job may be long) and wait for the pool's own thread to see them gone, so
        that nothing of the pool is left when the interpreter exits."""
        with self._lock:
            ex, self._executor = self._executor, None
        if ex is not None:
            for proc in list((getattr(ex, "_processes", None) or {}).values()):
                with contextlib.suppress(Exception):
                    proc.kill()
            with contextlib.suppress(Exception):
                ex.shutdown(wait=True, cancel_futures=True)


# ----------------------------------------------------------------------------------------------- dask --

class DaskChannel(Channel):
    """A dask task's channel: an Event (cancel) and a Variable (progress) on the scheduler, named after the
    job, looked at every :data:`DASK_LOOK` s at most."""

    def __init__(self, name: str):
        from distributed import Event, Variable

        self._event, self._var = Event(f"{name}-cancel"), Variable(f"{name}-progress")
        self._said = self._looked = 0.0
        self._cancelled = False

    def progress(self, done: int, total: int, step: int = 1, steps: int = 1) -> None:
        now = time.monotonic()
        if now - self._said >= DASK_LOOK or (done >= total and step >= steps):
            self._said = now
            self._var.set((int(done), int(total), int(step), int(steps)))

    def cancelled(self) -> bool:
        now = time.monotonic()
        if not self._cancelled and now - self._looked >= DASK_LOOK:
            self._looked = now
            self._cancelled = self._event.is_set()
        return self._cancelled


def _dask_entry(name: str, call, args: tuple, kwargs: dict) -> Outcome:
    return run_task(call, args, kwargs, DaskChannel(name))


class DaskHandle(Handle):
    def __init__(self, client, future, name: str):
        from distributed import Event, Variable

        self._client, self._future, self.name = client, future, name
        self._event = Event(f"{name}-cancel", client)
        self._var = Variable(f"{name}-progress", client)
        self._released = False

    def done(self) -> bool:
        return self._future.done()

    def outcome(self) -> Outcome:
        try:
            return self._future.result(timeout=5)
        except Exception as exc:  # noqa: BLE001 -- a worker lost (KilledWorker), a cancelled future
            return Outcome("lost", error=f"its dask worker did not finish it ({type(exc).__name__}: {exc})")

    def progress(self) -> Progress | None:
        try:
            value = self._var.get(timeout=0.5)
        except Exception:  # noqa: BLE001 -- not set yet (a TimeoutError), or the scheduler is away for a moment
            return None
        return Progress(*value)

    def cancel(self) -> None:
        self._event.set()

    def on_done(self, callback) -> None:
        self._future.add_done_callback(lambda _: callback())

    def kill(self) -> None:
        """Forget the task (dask cannot stop a running task: its thread ends when it sees the flag)."""
        self._event.set()
        with contextlib.suppress(Exception):
            self._client.cancel(self._future, force=True)

    def release(self) -> None:
        if self._released:
            return
        self._released = True
        with contextlib.suppress(Exception):
            self._event.clear()             # an Event cleared with no waiter leaves the scheduler
        with contextlib.suppress(Exception):
            self._var.delete()


class DaskBackend:
    """A ``dask.distributed`` cluster: its scheduler at ``address``, or an existing ``client``."""

    name = "dask cluster"

    def __init__(self, address: str = "", *, client=None, timeout: float = 10.0):
        self.address, self._client, self._timeout = address, client, timeout
        self._own = client is None
        self._lock = threading.Lock()

    def start(self) -> None:
        """Connect to the scheduler (raises OSError or TimeoutError when it does not answer)."""
        with self._lock:
            if self._client is not None:
                return
            from distributed import Client

            self._client = Client(self.address, timeout=self._timeout, set_as_default=False)

    def submit(self, call, args: tuple = (), kwargs: dict | None = None) -> DaskHandle:
        self.start()
        name = f"crashcalc-job-{uuid.uuid4().hex}"
        future = self._client.submit(_dask_entry, name, call, tuple(args), dict(kwargs or {}), key=name, pure=False)
        return DaskHandle(self._client, future, name)

    def pids(self) -> list[int]:
        return []

    def shutdown(self) -> None:
        with self._lock:
            client, self._client = self._client, None
        if client is not None and self._own:
            with contextlib.suppress(Exception):
                client.close()
