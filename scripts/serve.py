"""Start the workbench exactly as ``streamlit run app.py [ARGS]``, with its imports done first.

About 1 s of the first visitor's page load is importing pandas, pyarrow,
matplotlib, pint's unit registry and crashcalc (benchmarks/README.md, "App
responsiveness"). Importing them here, before the server starts listening,
moves that second out of the first page load; so does a warm-up
(:func:`workbench.runtime.warm_up`: the default example solved, tabled and
drawn once, some 0.1-0.3 s of first uses). Nothing else differs from
``streamlit run``: the modules imported here are the ones app.py imports.

    .venv/bin/python scripts/serve.py --server.port 8600
"""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: Imported before the server starts (the workbench's Streamlit modules are left to app.py).
PRELOAD = (
    "pyarrow",            # st.table's serializer, imported lazily by Streamlit
    "crashcalc.case",     # numpy, scipy, pint and its unit registry
    "crashcalc.seek",
    "workbench.export",   # openpyxl
    "workbench.plots",    # matplotlib
    "workbench.sheets",   # pandas
)


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(ROOT))
    for name in PRELOAD:
        importlib.import_module(name)
    try:
        from workbench import runtime

        runtime.warm_up()
    except Exception as exc:     # a warm-up is an optimisation: never a reason not to serve  # noqa: BLE001
        print(f"serve.py: warm-up skipped ({type(exc).__name__}: {exc})", file=sys.stderr)
    from streamlit.web import cli

    sys.argv = ["streamlit", "run", str(ROOT / "app.py"), *argv]
    return cli.main()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
