"""A second process that draws a diagram while the page's own thread does the rest of its run.

Drawing is pure Python in matplotlib, under the GIL: a thread of its own would not draw any sooner. A process
of its own draws on the machine's other core. A worksheet page asks it for its diagram as soon as it knows its
results (:func:`workbench.diagrams.prefetch`) and shows its inputs and tables meanwhile; the Compare page, after
a COLM edit, has it draw one of its two new panels while it draws the other. A rerun then waits for about the
longer of the two halves instead of their sum (benchmarks/README.md, "App responsiveness").

The helper is only ever an optimisation, never a reason for a diagram to be missing or different: whenever it is
switched off, not started, not yet ready, busy (with another session's panel), broken, or slower than
:data:`TIMEOUT`, :meth:`Helper.submit` returns None or the job's :meth:`Job.png` raises
:class:`HelperUnavailable`, and the caller draws the diagram itself. It draws with the same function the page
does (:func:`workbench.plots.figure_png`), so its PNG is byte for byte the caller's. A helper that fails is
stopped; it is started again at the next request, at most :data:`RESTARTS` times in a row without a
drawing made.

Messages on the helper's pipes are pickles (the parent's own child process, nothing else writes there), each
after its length as 8 bytes. The helper exits when its standard input closes, so it never outlives the server.

``CRASHCALC_DRAW_HELPER=0`` in the environment switches it off (the page then draws everything itself).
"""

from __future__ import annotations

import atexit
import contextlib
import os
import pickle
import struct
import subprocess
import sys
import threading
from concurrent.futures import Future
from concurrent.futures import TimeoutError as FutureTimeout
from pathlib import Path

#: Longest wait for the helper's drawing [s]; a helper slower than this is stopped and the caller draws.
TIMEOUT = 10.0
#: Times a failed helper is started again, without a drawing made in between, before the server draws
#: everything itself.
RESTARTS = 3
#: Environment variable that switches the helper off ("0", "off", "false", "no").
SWITCH = "CRASHCALC_DRAW_HELPER"

_ROOT = Path(__file__).resolve().parents[2]
_LENGTH = struct.Struct("<Q")


class HelperUnavailable(RuntimeError):
    """The helper did not draw (not running, failed or too slow): draw the diagram yourself."""


def _send(stream, message) -> None:
    data = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(_LENGTH.pack(len(data)) + data)
    stream.flush()


def _receive(stream):
    """The next message, or None at the end of the stream."""
    head = stream.read(_LENGTH.size)
    if len(head) < _LENGTH.size:
        return None
    size = _LENGTH.unpack(head)[0]
    data = stream.read(size)
    if len(data) < size:
        return None
    return pickle.loads(data)


def enabled() -> bool:
    """Whether the environment lets the helper run (:data:`SWITCH`)."""
    return os.environ.get(SWITCH, "1").strip().lower() not in ("0", "off", "false", "no")


class Job:
    """A diagram the helper is drawing: :meth:`png` waits for it."""

    def __init__(self, helper: "Helper", future: Future, proc=None):
        self._helper, self._future, self._proc = helper, future, proc

    def when_done(self, callback) -> None:
        """Call ``callback(value)`` once the job ends (in the helper's reader thread, or here if it has ended):
        ``value`` is what :meth:`png` returns, or None if the helper failed."""
        def call(future: Future) -> None:
            callback(None if future.exception() is not None else future.result())

        self._future.add_done_callback(call)

    def png(self, timeout: float = TIMEOUT) -> tuple[bytes, list]:
        """(PNG bytes, legend key) as :func:`workbench.plots.figure_png` returns them; raises
        :class:`HelperUnavailable` if the helper failed or did not answer within ``timeout`` [s]."""
        try:
            return self._future.result(timeout)
        except FutureTimeout:
            self._helper.stop(f"no answer within {timeout:g} s", only=self._proc)
            raise HelperUnavailable("the drawing helper did not answer in time") from None


class Helper:
    """One helper process, shared by the server's sessions, one diagram at a time."""

    def __init__(self, command: list[str] | None = None):
        self._command = command or [sys.executable, "-m", "workbench.plots.helper"]
        self._lock = threading.Lock()
        self._proc: subprocess.Popen | None = None
        self._ready = threading.Event()
        self._pending: Future | None = None
        self._starts = 0            # starts since the last drawing made
        self._started = False
        self.stopped_because = ""

    # -- life ------------------------------------------------------------------------------------------------
    def start(self) -> bool:
        """Start the helper if it is not running (and may run); True if it runs. Returns at once: the helper
        imports matplotlib and draws the default example's Compare panels (about 1 s) before it takes work."""
        with self._lock:
            if self._proc is not None and self._proc.poll() is None:
                return True
            if not enabled() or self._starts > RESTARTS:
                return False
            self._starts += 1
            self._started = True
            self._ready.clear()
            env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(_ROOT), os.environ.get("PYTHONPATH")])))
            try:
                proc = subprocess.Popen(self._command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, cwd=_ROOT,
                                        env=env)
            except OSError as exc:
                self.stopped_because = f"could not start: {exc}"
                return False
            self._proc = proc
            threading.Thread(target=self._read, args=(proc,), name="crashcalc-draw-helper", daemon=True).start()
            return True

    def wait_ready(self, timeout: float) -> bool:
        """Wait until the helper takes work (at most ``timeout`` [s]); whether it does."""
        return self._ready.wait(timeout)

    @property
    def ready(self) -> bool:
        return self._ready.is_set()

    def stop(self, reason: str = "stopped", only=None) -> None:
        """Stop the helper (if ``only`` is given: only if that process is still the helper); a drawing it was
        making fails (its caller draws instead)."""
        with self._lock:
            if only is not None and self._proc is not only:
                return
            proc, self._proc = self._proc, None
            self._ready.clear()
            self.stopped_because = reason
        if proc is not None:
            proc.kill()
            with contextlib.suppress(subprocess.TimeoutExpired):
                proc.wait(5)
        self._fail_pending(reason)

    def _fail_pending(self, reason: str) -> None:
        with self._lock:
            pending, self._pending = self._pending, None
        if pending is not None and not pending.done():
            pending.set_exception(HelperUnavailable(f"the drawing helper stopped ({reason})"))

    def _read(self, proc: subprocess.Popen) -> None:
        """The helper's answers, in a thread of their own: "ready" once, then one answer per job."""
        try:
            while (message := _receive(proc.stdout)) is not None:
                if message == "ready":
                    self._ready.set()
                    continue
                with self._lock:
                    if self._proc is not proc:      # stopped meanwhile: its job has failed already
                        break
                    pending, self._pending = self._pending, None
                if pending is None:
                    continue
                status, value = message
                if status == "ok":
                    self._starts = 0                # it works: a later failure may restart it again
                    pending.set_result(value)
                else:
                    pending.set_exception(HelperUnavailable(f"the drawing helper failed: {value}"))
        except Exception as exc:  # noqa: BLE001 -- a broken pipe or pickle: the helper is done
            reason = f"unreadable answer ({type(exc).__name__})"
        else:
            reason = "it exited"
        with self._lock:
            mine = self._proc is proc           # not a helper stop() already replaced
            if mine:
                self._proc = None
                self._ready.clear()
                self.stopped_because = reason
        proc.kill()
        with contextlib.suppress(subprocess.TimeoutExpired):
            proc.wait(5)
        if mine:
            self._fail_pending(reason)

    # -- work ------------------------------------------------------------------------------------------------
    def submit(self, kind: str, results: list, dims, names, system: str, dpi: int, legend: bool = True,
               view: dict | None = None, scale: float = 1.0) -> Job | None:
        """Ask the helper to draw :func:`workbench.plots.figure_png` of these arguments, in the narrow-diagram
        ``scale`` (:func:`workbench.plots.narrow`); None when it cannot take the job now (draw it yourself).
        A helper that was started and has stopped is started again (ready for a later job)."""
        with self._lock:
            proc = self._proc
            free = proc is not None and self._ready.is_set() and self._pending is None
            if free:
                future: Future = Future()
                self._pending = future          # the helper is this job's, until it answers or stops
            again = proc is None and self._started and self._starts <= RESTARTS
        if not free:
            if again:
                self.start()
            return None
        try:                                    # written outside the lock: the answers' reader never waits for it
            _send(proc.stdin, (kind, results, dims, names, system, dpi, legend, view, scale))
        except Exception as exc:  # noqa: BLE001 -- a closed pipe, an argument pickle refuses: the caller draws
            self.stop(f"the job could not be sent ({type(exc).__name__})", only=proc)
            return None
        return Job(self, future, proc)


_SHARED = Helper()
atexit.register(lambda: _SHARED.stop("the server exits"))


def shared() -> Helper:
    """The process's helper (started by :func:`workbench.runtime.setup` and by scripts/serve.py)."""
    return _SHARED


# ---------------------------------------------------------------------------------------------- the helper --

def _warm_up() -> None:
    """The default example's two Compare panels, drawn once: matplotlib's fonts and first drawing cost
    a few hundred ms that the first job would otherwise wait for. Only what drawing needs is imported
    (not pandas: the helper is some 80 MB)."""
    from crashcalc import case as cs
    from crashcalc.case.model import DEFAULT_DIMENSIONS
    from workbench import examples, plots

    cases = examples.load_example(examples.DEFAULT_EXAMPLE)
    both = cs.run(cs.prepare(cs.compare_case(cases["colm"], cases["pim"])))
    system = cases["pim"].get("units", "US")
    dims = (tuple(DEFAULT_DIMENSIONS[system]),) * 2
    view = plots.compare_impulse_view(both["colm"], both["pim"], dims)
    for res in (both["colm"], both["pim"]):
        plots.figure_png("compare_panel", [res], dims, ("1", "2"), system, plots.SCREEN_DPI, legend=False, view=view)


def serve(inp, out) -> None:
    """The helper's loop: draw each job read from ``inp``, answer on ``out``, until ``inp`` ends."""
    import gc

    import matplotlib

    matplotlib.use("Agg")
    from workbench import plots

    _warm_up()
    gc.collect()
    gc.freeze()
    _send(out, "ready")
    while (job := _receive(inp)) is not None:
        kind, results, dims, names, system, dpi, legend, view, scale = job
        try:
            with plots.narrow(scale):
                answer = ("ok", plots.figure_png(kind, results, dims, names, system, dpi, legend=legend, view=view))
        except Exception as exc:  # noqa: BLE001 -- the caller draws it again, and shows the error its way
            answer = ("error", f"{type(exc).__name__}: {exc}")
        _send(out, answer)


def main() -> int:
    # The pipe to the parent is this process's standard output as it started; anything printed later
    # (a library's warning) goes to standard error instead, never into the answers.
    out = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    try:
        serve(sys.stdin.buffer, out)
    except (BrokenPipeError, KeyboardInterrupt):
        pass
    except Exception as exc:  # noqa: BLE001 -- one line in the server's log; the server draws by itself
        print(f"crashcalc drawing helper stopped: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
