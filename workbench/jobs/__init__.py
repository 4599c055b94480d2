"""Heavy work off the script thread, bounded: Monte Carlo runs, Monte Carlo reconstructions and large
sweeps as jobs in an executor with server-wide caps, a queue, a time budget and cancellation.

* :mod:`~workbench.jobs.settings`: the server settings (environment variables, read once, validated);
* :mod:`~workbench.jobs.manager`: the caps, the queue, one job per session, the budget, cancellation,
  progress, the results shared by the sessions;
* :mod:`~workbench.jobs.backends`: a local process pool (default) or a ``dask.distributed`` cluster;
* :mod:`~workbench.jobs.tasks`: the work itself, as the workers run it;
* :mod:`~workbench.jobs.panel`: the Streamlit side (the session's binding, the progress, queue and Cancel
  panel). It is the only module here that imports Streamlit.

:func:`shared` is the server's one manager, made from the settings on first use; ``scripts/serve.py`` and
:func:`workbench.runtime.setup` start it (its processes warm up before the first job).
"""

from __future__ import annotations

import atexit
import threading

from .backends import Progress
from .manager import ACTIVE, Busy, Manager, Status
from .settings import Settings, SettingsError

__all__ = ["ACTIVE", "Busy", "Manager", "Progress", "Settings", "SettingsError", "Status", "install", "settings",
           "shared"]

_LOCK = threading.Lock()
_SETTINGS: Settings | SettingsError | None = None
_SHARED: Manager | None = None


def settings() -> Settings:
    """The server's settings, read from the environment once; raises :class:`SettingsError` (every time)
    when one is not valid."""
    global _SETTINGS
    with _LOCK:
        if _SETTINGS is None:
            try:
                _SETTINGS = Settings.from_env()
            except SettingsError as exc:
                _SETTINGS = exc
        if isinstance(_SETTINGS, SettingsError):
            raise _SETTINGS
        return _SETTINGS


def shared() -> Manager:
    """The server's job manager (made on first use, not started: :meth:`Manager.start`); raises
    :class:`SettingsError` when a setting is not valid."""
    global _SHARED
    current = settings()
    with _LOCK:
        if _SHARED is None:
            _SHARED = Manager(current)
            atexit.register(_SHARED.shutdown)
        return _SHARED


def install(manager: Manager | None) -> Manager | None:
    """Make ``manager`` the server's (its settings the server's too); None: the next :func:`shared` makes
    one from the environment again. Returns the one it replaces (not stopped). For tests, and for a
    program that embeds the workbench with settings of its own."""
    global _SHARED, _SETTINGS
    with _LOCK:
        old, _SHARED = _SHARED, manager
        _SETTINGS = None if manager is None else manager.settings
    return old
