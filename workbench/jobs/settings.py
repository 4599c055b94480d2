"""The job executor's server settings: environment variables, read once, validated with a message naming
the variable and its valid range (docs/deployment.md, "Heavy work: the job executor").

* ``CRASHCALC_SCHEDULER``: a ``dask.distributed`` scheduler's address (``tcp://host:8786``) to run the
  jobs on; empty (the default): a local process pool.
* ``CRASHCALC_JOB_WORKERS``: processes of the local pool; default the cores but one, at least 1.
* ``CRASHCALC_JOBS_RUNNING``: jobs running at once, server-wide; default the workers (the local pool: at
  most its workers, one job per process).
* ``CRASHCALC_JOB_QUEUE``: jobs waiting for a free slot, server-wide; default 32.
* ``CRASHCALC_JOB_SECONDS``: a job's time budget once it runs [s]; default 120.
* ``CRASHCALC_MAX_SAMPLES``: the Uncertainty page's largest N, forward; default 1,000,000.
* ``CRASHCALC_MAX_SAMPLES_RECONSTRUCTION``: the same for a reconstruction (every sample solved again);
  default 10,000.

The command line is not bound by these: ``python -m crashcalc montecarlo`` takes N up to
:data:`crashcalc.case.blocks.MAX_SAMPLES` (10^7), as the case format does.

>>> s = Settings.from_env({"CRASHCALC_JOB_WORKERS": "3", "CRASHCALC_MAX_SAMPLES": "2e6"})
>>> s.workers, s.running, s.max_samples, s.max_samples_reconstruction, s.scheduler
(3, 3, 2000000, 10000, '')
>>> Settings.from_env({"CRASHCALC_JOB_SECONDS": "0"})
Traceback (most recent call last):
...
workbench.jobs.settings.SettingsError: CRASHCALC_JOB_SECONDS: must be a number of seconds from 1 to 86,400; got '0'
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from crashcalc.case.blocks import MAX_SAMPLES

PREFIX = "CRASHCALC_"
SCHEDULER = "CRASHCALC_SCHEDULER"
WORKERS = "CRASHCALC_JOB_WORKERS"
RUNNING = "CRASHCALC_JOBS_RUNNING"
QUEUE = "CRASHCALC_JOB_QUEUE"
SECONDS = "CRASHCALC_JOB_SECONDS"
MAX_N = "CRASHCALC_MAX_SAMPLES"
MAX_N_RECONSTRUCTION = "CRASHCALC_MAX_SAMPLES_RECONSTRUCTION"
#: The variables this module reads, in the order docs/deployment.md lists them.
VARIABLES = (SCHEDULER, WORKERS, RUNNING, QUEUE, SECONDS, MAX_N, MAX_N_RECONSTRUCTION)
#: Most processes or running jobs a setting may ask for, and most waiting jobs.
MOST_WORKERS = 256
MOST_QUEUED = 10_000
MOST_SECONDS = 86_400
DEFAULT_QUEUE = 32
DEFAULT_SECONDS = 120.0
DEFAULT_MAX_SAMPLES = 1_000_000
DEFAULT_MAX_SAMPLES_RECONSTRUCTION = 10_000


class SettingsError(ValueError):
    """A server setting that is not valid: ``variable: must be ...; got '...'``."""

    def __init__(self, variable: str, message: str):
        self.variable, self.message = variable, message
        super().__init__(f"{variable}: {message}")


def default_workers() -> int:
    """One process per core but one (the server's own), at least 1."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return max(1, cores - 1)


def _whole(env, name: str, low: int, high: int, default: int) -> int:
    text = (env.get(name) or "").strip()
    if not text:
        return default
    try:
        value = float(text.replace("_", "").replace(",", ""))
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value == int(value) and low <= value <= high):
        raise SettingsError(name, f"must be a whole number from {low:,} to {high:,}; got {text!r}")
    return int(value)


def _seconds(env, name: str, default: float) -> float:
    text = (env.get(name) or "").strip()
    if not text:
        return default
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and 1 <= value <= MOST_SECONDS):
        raise SettingsError(name, f"must be a number of seconds from 1 to {MOST_SECONDS:,}; got {text!r}")
    return value


def _address(env, name: str) -> str:
    text = (env.get(name) or "").strip()
    if not text:
        return ""
    scheme, sep, rest = text.partition("://")
    if not sep:
        scheme, rest = "tcp", text
    if scheme not in ("tcp", "tls", "inproc", "ws", "wss") or not rest or any(c.isspace() for c in text):
        raise SettingsError(name, "must be a dask scheduler's address such as tcp://10.0.0.5:8786 (or empty for "
                                  f"the local process pool); got {text!r}")
    return f"{scheme}://{rest}"


@dataclass(frozen=True)
class Settings:
    """The executor's settings (see the module docstring for each one's variable and default)."""

    scheduler: str = ""
    workers: int = 1
    running: int = 1
    queue: int = DEFAULT_QUEUE
    seconds: float = DEFAULT_SECONDS
    max_samples: int = DEFAULT_MAX_SAMPLES
    max_samples_reconstruction: int = DEFAULT_MAX_SAMPLES_RECONSTRUCTION

    @staticmethod
    def from_env(env=None) -> "Settings":
        """The settings of the environment ``env`` (default ``os.environ``); raises :class:`SettingsError`
        naming the first variable that is not valid."""
        env = os.environ if env is None else env
        scheduler = _address(env, SCHEDULER)
        workers = _whole(env, WORKERS, 1, MOST_WORKERS, default_workers())
        running = _whole(env, RUNNING, 1, MOST_WORKERS, workers)
        if not scheduler and running > workers:
            raise SettingsError(RUNNING, f"must be a whole number from 1 to {workers:,} ({WORKERS}: the local "
                                         f"pool runs one job per process); got {env.get(RUNNING)!r}")
        return Settings(scheduler, workers, running,
                        _whole(env, QUEUE, 0, MOST_QUEUED, DEFAULT_QUEUE),
                        _seconds(env, SECONDS, DEFAULT_SECONDS),
                        _whole(env, MAX_N, 1, MAX_SAMPLES, DEFAULT_MAX_SAMPLES),
                        _whole(env, MAX_N_RECONSTRUCTION, 1, MAX_SAMPLES, DEFAULT_MAX_SAMPLES_RECONSTRUCTION))

    def sample_cap(self, reconstruction: bool) -> int:
        """The largest N the Uncertainty page runs: a reconstruction's, or a forward run's [-]."""
        return self.max_samples_reconstruction if reconstruction else self.max_samples

    def describe(self) -> str:
        """One line for the server's log."""
        where = f"dask scheduler {self.scheduler}" if self.scheduler else f"a local pool of {self.workers} process(es)"
        return (f"jobs on {where}, {self.running} at once, {self.queue} waiting at most, {self.seconds:g} s each; "
                f"the Uncertainty page's N at most {self.max_samples:,} (a reconstruction: "
                f"{self.max_samples_reconstruction:,})")
