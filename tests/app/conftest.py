"""Fixtures of the AppTest suites (helpers are in tests/app/helpers.py)."""

from __future__ import annotations

import pytest
from streamlit.runtime.media_file_manager import MediaFileManager


@pytest.fixture
def deferred(monkeypatch) -> dict:
    """file name -> the callable a download button registered to make the file when clicked
    (Streamlit's ``data=callable``), recorded as the page registers it."""
    made = {}
    real = MediaFileManager.add_deferred

    def record(self, data_callable, mimetype, coordinates, file_name=None, **kwargs):
        made[file_name] = data_callable
        return real(self, data_callable, mimetype, coordinates, file_name, **kwargs)

    monkeypatch.setattr(MediaFileManager, "add_deferred", record)
    return made


class Drawn(list):
    """The kinds of the diagrams drawn, in order, wherever they were drawn; ``helper`` lists the ones the
    drawing helper took (workbench.plots.helper), ``here`` the ones drawn in the page's thread."""

    def __init__(self):
        super().__init__()
        self.helper, self.here = [], []


@pytest.fixture
def drawn(monkeypatch) -> Drawn:
    """The kinds of every diagram drawn for the page (cache misses), in order (:class:`Drawn`)."""
    from workbench import diagrams as ui
    from workbench.plots import helper

    kinds = Drawn()
    real, real_submit = ui.draw_figure, helper.Helper.submit

    def counting(kind, *args, **kwargs):
        kinds.append(kind)
        kinds.here.append(kind)
        return real(kind, *args, **kwargs)

    def submitting(self, kind, *args, **kwargs):
        job = real_submit(self, kind, *args, **kwargs)
        if job is not None:
            kinds.append(kind)
            kinds.helper.append(kind)
        return job

    monkeypatch.setattr(ui, "draw_figure", counting)
    monkeypatch.setattr(helper.Helper, "submit", submitting)
    return kinds


#: The app tests' job executor: one worker process, one job at a time (so that a second session waits in
#: the queue), a page cap on N of 10^7 (a run long enough to be seen running and cancelled; the tests of
#: the server's default caps set those).
APP_JOBS = dict(workers=1, running=1, queue=4, seconds=120.0, max_samples=10_000_000,
                max_samples_reconstruction=10_000)


@pytest.fixture(scope="session", autouse=True)
def app_jobs():
    """The server's job manager during the app tests (:data:`APP_JOBS`), stopped at their end."""
    from workbench import jobs

    manager = jobs.Manager(jobs.Settings(**APP_JOBS))
    old = jobs.install(manager)
    yield manager
    jobs.install(old)
    manager.shutdown()
