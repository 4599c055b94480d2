"""Start the workbench exactly as ``streamlit run app.py [ARGS]``, with its imports done first.

About 1 s of the first visitor's page load is importing pandas, pyarrow,
matplotlib, pint's unit registry and crashcalc (benchmarks/README.md, "App
responsiveness"). Importing them here, before the server starts listening,
moves that second out of the first page load; so does :func:`warm` (the
default example solved, tabled and drawn once, the heap frozen, inspect's
module cache filled). The job executor's worker processes are started here too,
before the server's threads, and warm up while it starts (its settings checked
first: a setting that is not valid is one line and exit status 2, the server
not started). Nothing else differs from ``streamlit run``: the modules imported
here are the ones app.py imports.

    .venv/bin/python scripts/serve.py --server.port 8600
"""

from __future__ import annotations

import gc
import importlib
import inspect
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: Imported before the server starts (then :func:`warm`).
PRELOAD = (
    "pyarrow",            # st.table's serializer, imported lazily by Streamlit
    "crashcalc.case",     # numpy, scipy, pint and its unit registry
    "crashcalc.seek",
    "workbench.export",   # openpyxl
    "workbench.plots",    # matplotlib
    "workbench.sheets",   # pandas
)


def warm() -> None:
    """Before the server listens: the first uses that the first visitor's page load would otherwise
    wait for (about 0.1-0.4 s of the cold load, benchmarks/README.md "First page load")."""
    from workbench import jobs, runtime
    from workbench.plots import helper

    helper.shared().start()            # the drawing helper warms up in its own process, meanwhile
    jobs.shared().start()              # the job workers too (the sessions are watched from the first run on)
    runtime.warm_up()                  # the default example solved, tabled (Arrow) and drawn once
    import streamlit.web.bootstrap  # noqa: F401 -- the server's own modules, before the freeze

    # What lives as long as the server, out of the collector's reach (as workbench.runtime.setup does in the
    # first run, which then has less to freeze); the warm-up's garbage collected first. The workbench's
    # Streamlit modules are left to app.py: their st.cache_data decorators log a warning outside a runtime.
    gc.collect()
    gc.freeze()
    # Streamlit's first element of a process asks inspect.stack() whether it runs in a REPL; inspect's first
    # look-up reads the file of every loaded module (some 0.1 s). One stack taken here fills inspect's cache.
    inspect.stack()


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(ROOT))
    from workbench import jobs

    try:
        settings = jobs.settings()
    except jobs.SettingsError as exc:
        print(f"serve.py: {exc} (docs/deployment.md)", file=sys.stderr)
        return 2
    print(f"serve.py: {settings.describe()}", file=sys.stderr)
    for name in PRELOAD:
        importlib.import_module(name)
    try:
        warm()
    except Exception as exc:     # a warm-up is an optimisation: never a reason not to serve  # noqa: BLE001
        print(f"serve.py: warm-up skipped ({type(exc).__name__}: {exc})", file=sys.stderr)
    from streamlit.web import cli

    sys.argv = ["streamlit", "run", str(ROOT / "app.py"), *argv]
    return cli.main()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
