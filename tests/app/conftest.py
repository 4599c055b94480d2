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


@pytest.fixture
def drawn(monkeypatch) -> list[str]:
    """The kinds of every diagram drawn for the page (cache misses), in order; one the drawing helper
    took (workbench.plots.helper) as "helper:<kind>"."""
    from workbench import diagrams as ui
    from workbench.plots import helper

    kinds = []
    real, real_submit = ui.draw_figure, helper.Helper.submit

    def counting(kind, *args, **kwargs):
        kinds.append(kind)
        return real(kind, *args, **kwargs)

    def submitting(self, kind, *args, **kwargs):
        job = real_submit(self, kind, *args, **kwargs)
        if job is not None:
            kinds.append(f"helper:{kind}")
        return job

    monkeypatch.setattr(ui, "draw_figure", counting)
    monkeypatch.setattr(helper.Helper, "submit", submitting)
    return kinds
