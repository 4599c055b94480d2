"""Small tasks for the job executor's tests (a plain module: the workers import it by name)."""

from __future__ import annotations

import os
import time

from crashcalc.batch import Cancelled
from crashcalc.validation import InputError


def count(steps: int, delay: float, *, progress, cancel) -> int:
    """Count to ``steps``, ``delay`` s a step, saying the progress and stopping when cancelled; ``steps``."""
    for k in range(steps):
        if cancel():
            raise Cancelled("count cancelled")
        time.sleep(delay)
        progress(k + 1, steps)
    return steps


def stubborn(seconds: float, *, progress, cancel) -> str:
    """Ignore the cancel flag for ``seconds`` s (a chunk that runs long)."""
    progress(0, 1)
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        time.sleep(0.01)
    return "finished"


def refuse(*, progress, cancel):
    raise InputError("vehicles.1.speed", "must be in [0, 300] ft/s; got 400")


def crash(*, progress, cancel):
    raise ZeroDivisionError("division by zero")


def pid(*, progress, cancel) -> int:
    return os.getpid()


def niceness(*, progress, cancel) -> int:
    return os.nice(0)
