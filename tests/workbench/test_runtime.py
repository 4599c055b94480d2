"""The server's process-wide set-up (workbench.runtime) and the launcher's warm-up (scripts/serve.py)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys

import pytest

from tests.helpers import ROOT


def _serve():
    spec = importlib.util.spec_from_file_location("serve", ROOT / "scripts" / "serve.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_warm_up_runs_without_streamlit():
    """It runs before the server exists: it must not import Streamlit (whose caches belong to the runs)."""
    code = ("import sys; from workbench import runtime; runtime.warm_up(); "
            "print('streamlit' in sys.modules, 'pyarrow.pandas_compat' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["False", "True"]      # no Streamlit; pyarrow's pandas conversion was used


@pytest.fixture
def inline_jobs():
    """The server's job manager runs its jobs inline (no worker processes started by these tests)."""
    from workbench import jobs
    from workbench.jobs.manager import InlineBackend, Manager

    old = jobs.install(Manager(jobs.Settings(), InlineBackend()))
    yield
    jobs.install(old).shutdown()


def test_serve_starts_the_app_even_when_the_warm_up_fails(monkeypatch, capsys, inline_jobs):
    from streamlit.web import cli

    from workbench import runtime

    calls = []

    def broken():
        raise OSError("examples/ is not readable")

    monkeypatch.setattr(runtime, "warm_up", broken)
    monkeypatch.setattr(cli, "main", lambda: calls.append(list(sys.argv)) or 0)
    monkeypatch.setattr(sys, "argv", list(sys.argv))
    assert _serve().main(["--server.port", "8765"]) == 0
    assert calls and calls[0][:2] == ["streamlit", "run"] and calls[0][2].endswith("app.py")
    assert calls[0][3:] == ["--server.port", "8765"]
    assert "warm-up skipped (OSError: examples/ is not readable)" in capsys.readouterr().err


def test_serve_refuses_a_bad_job_setting_with_one_line_and_status_2():
    env = {"CRASHCALC_MAX_SAMPLES_RECONSTRUCTION": "0", "PATH": "/usr/bin:/bin"}
    out = subprocess.run([sys.executable, str(ROOT / "scripts" / "serve.py"), "--server.port", "8766"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120, env=env)
    assert out.returncode == 2
    assert out.stderr == ("serve.py: CRASHCALC_MAX_SAMPLES_RECONSTRUCTION: must be a whole number from 1 to "
                          "10,000,000; got '0' (docs/deployment.md)\n")


def test_serve_starts_the_job_workers_before_the_server(monkeypatch, inline_jobs):
    from workbench import jobs, runtime

    monkeypatch.setattr(runtime, "warm_up", lambda: None)
    manager = jobs.shared()
    assert not manager.started
    _serve().warm()
    assert manager.started
