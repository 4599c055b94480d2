"""The server's process-wide set-up (workbench.runtime) and the launcher's warm-up (scripts/serve.py)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys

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


def test_serve_starts_the_app_even_when_the_warm_up_fails(monkeypatch, capsys):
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
