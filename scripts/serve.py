"""Start the workbench exactly as ``streamlit run app.py [ARGS]``, with its imports done first.

About 1 s of the first visitor's page load is importing pandas, pyarrow,
matplotlib, pint's unit registry and crashcalc (benchmarks/README.md, "App
responsiveness"). Importing them here, before the server starts listening,
moves that second out of the first page load. Nothing else differs from
``streamlit run``: the modules imported here are the ones app.py imports.

    .venv/bin/python scripts/serve.py --server.port 8600
"""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: Imported before the server starts. workbench.ui and workbench.state are left to app.py: their
#: st.cache_data functions must be created inside Streamlit's runtime.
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
    from streamlit.web import cli

    sys.argv = ["streamlit", "run", str(ROOT / "app.py"), *argv]
    return cli.main()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
