"""The drawing helper (workbench.plots.helper): the same PNG as the page draws, and never a missing diagram.

Each test runs its own helper process (not the shared one), so they can break it.
"""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

from crashcalc import case as cs
from workbench import examples, plots
from workbench.plots import helper
from workbench.sheets import dims_of, vehicle_names

from tests.helpers import ROOT


@pytest.fixture(scope="module")
def panel():
    """The PIM panel of the default example's Compare diagram, as the page asks for it."""
    cases = examples.load_example(examples.DEFAULT_EXAMPLE)
    both = cs.run(cs.prepare(cs.compare_case(cases["colm"], cases["pim"])))
    pim = cases["pim"]
    dims, names, system = dims_of(pim), vehicle_names(pim), pim.get("units", "US")
    view = plots.compare_impulse_view(both["colm"], both["pim"], dims)
    return ("compare_panel", [both["pim"]], dims, names, system, plots.SCREEN_DPI), {"legend": False, "view": view}


def _ready(command=None) -> helper.Helper:
    h = helper.Helper(command)
    assert h.start()
    assert h.wait_ready(60), h.stopped_because
    return h


def _fake(script: str) -> list[str]:
    """A helper command that says "ready", then runs ``script`` (with _send, _receive, inp and out)."""
    return [sys.executable, "-c",
            "import sys; from workbench.plots.helper import _send, _receive; "
            "inp, out = sys.stdin.buffer, sys.stdout.buffer; _send(out, 'ready'); " + script]


def test_the_helper_draws_the_same_png_as_the_page(panel):
    args, kwargs = panel
    h = _ready()
    try:
        mine = plots.figure_png(*args, **kwargs)
        for scale in (1.0, 0.6):
            job = h.submit(*args, **kwargs, scale=scale)
            assert job is not None
            with plots.narrow(scale):
                assert job.png() == plots.figure_png(*args, **kwargs)
        assert h.submit(*args, **kwargs).png() == mine            # byte for byte, and the same key
    finally:
        h.stop()


def test_one_job_at_a_time_and_none_before_it_is_ready(panel):
    args, kwargs = panel
    h = helper.Helper()
    assert h.submit(*args, **kwargs) is None                      # not started
    assert h.start() and h.submit(*args, **kwargs) is None        # started, still importing
    assert h.wait_ready(60)
    try:
        first = h.submit(*args, **kwargs)
        assert first is not None
        assert h.submit(*args, **kwargs) is None                  # busy: the caller draws
        first.png()
        assert h.submit(*args, **kwargs) is not None              # free again
    finally:
        h.stop()


def test_a_failed_drawing_is_the_callers_to_draw(panel):
    _, kwargs = panel
    h = _ready()
    try:
        job = h.submit("no such kind", [], ((15, 6), (15, 6)), ("1", "2"), "US", 100)
        with pytest.raises(helper.HelperUnavailable, match="unknown kind"):
            job.png()
        assert h.ready                                            # a drawing's error does not stop the helper
    finally:
        h.stop()


def test_a_helper_that_dies_fails_its_job_and_can_be_started_again(panel):
    args, kwargs = panel
    h = _ready(_fake("_receive(inp); sys.exit(3)"))              # takes a job, then exits
    job = h.submit(*args, **kwargs)
    with pytest.raises(helper.HelperUnavailable, match="exited"):
        job.png(timeout=30)
    assert not h.ready and h.submit(*args, **kwargs) is None     # this job is the caller's; the helper restarts
    assert h.wait_ready(30)                                       # for the next one
    assert h.submit(*args, **kwargs) is not None
    h.stop()


def test_a_helper_that_works_again_may_fail_again(panel):
    """The restart limit counts failures in a row: one drawing made, and a later failure restarts it."""
    args, kwargs = panel
    h = _ready()
    try:
        for _ in range(helper.RESTARTS + 2):
            assert h.submit(*args, **kwargs).png()                 # a drawing made
            h.stop("a test")
            assert h.submit(*args, **kwargs) is None               # restarts it
            assert h.wait_ready(60), h.stopped_because
    finally:
        h.stop()


def test_a_helper_that_hangs_is_stopped_after_the_timeout(panel):
    args, kwargs = panel
    h = _ready(_fake("import time; time.sleep(600)"))
    job = h.submit(*args, **kwargs)
    t0 = time.monotonic()
    with pytest.raises(helper.HelperUnavailable, match="in time"):
        job.png(timeout=0.5)
    assert time.monotonic() - t0 < 10
    assert not h.ready and "no answer" in h.stopped_because


def test_garbage_on_the_pipe_stops_the_helper(panel):
    args, kwargs = panel
    h = _ready(_fake("_receive(inp); out.write(b'\\x05' + b'\\x00' * 7 + b'junk!'); out.flush(); "
                     "import time; time.sleep(600)"))
    job = h.submit(*args, **kwargs)
    with pytest.raises(helper.HelperUnavailable, match="unreadable answer"):
        job.png(timeout=30)
    assert not h.ready


def test_restarts_are_limited():
    h = helper.Helper([sys.executable, "-c", "import sys; sys.exit(1)"])
    starts = 0
    while h.start():
        starts += 1
        assert starts <= helper.RESTARTS + 1
        deadline = time.monotonic() + 30
        while h._proc is not None and time.monotonic() < deadline:      # the reader sees it exit
            time.sleep(0.01)
    assert starts == helper.RESTARTS + 1


@pytest.mark.parametrize("value", ["0", "off", "false", "no"])
def test_the_environment_can_switch_it_off(monkeypatch, value):
    monkeypatch.setenv(helper.SWITCH, value)
    assert not helper.Helper().start()


def test_the_helper_exits_when_the_server_goes():
    """Its standard input closing (the server gone, however it went) ends it, with status 0."""
    proc = subprocess.Popen([sys.executable, "-m", "workbench.plots.helper"], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    assert helper._receive(proc.stdout) == "ready"
    proc.stdin.close()
    assert proc.wait(timeout=60) == 0
    assert proc.stdout.read() == b""                                 # nothing but answers on the pipe
    assert b"Traceback" not in proc.stderr.read()


def test_a_job_that_cannot_be_sent_is_the_callers(panel):
    """An argument pickle refuses (a function here): None, the caller draws; the helper starts again after."""
    args, kwargs = panel
    h = _ready()
    try:
        assert h.submit("compare_panel", [lambda: 0], *args[2:], **kwargs) is None
        assert "could not be sent" in h.stopped_because
        assert h.submit(*args, **kwargs) is None and h.wait_ready(60)          # restarted for the next job
        assert h.submit(*args, **kwargs).png() == plots.figure_png(*args, **kwargs)
    finally:
        h.stop()
