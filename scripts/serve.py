"""Start the workbench exactly as ``streamlit run app.py [ARGS]``, with its imports done first.

About 1 s of the first visitor's page load is importing pandas, pyarrow,
matplotlib, pint's unit registry and crashcalc (benchmarks/README.md, "App
responsiveness"). Importing them here, before the server starts listening,
moves that second out of the first page load. Nothing else differs from
``streamlit run``: the modules imported here are the ones app.py imports.

    .venv/bin/python scripts/serve.py --server.port 8600
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(ROOT))
    import pyarrow  # noqa: F401  (st.table's serializer, imported lazily by Streamlit)

    import crashcalc.case  # noqa: F401  (numpy, scipy, pint and its unit registry)
    import crashcalc.seek  # noqa: F401
    import workbench.export  # noqa: F401  (openpyxl)
    import workbench.plots  # noqa: F401  (matplotlib)
    import workbench.sheets  # noqa: F401  (pandas)
    from streamlit.web import cli
    # workbench.ui and workbench.state are left to app.py: their st.cache_data functions must be
    # created inside Streamlit's runtime.

    sys.argv = ["streamlit", "run", str(ROOT / "app.py"), *argv]
    return cli.main()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
