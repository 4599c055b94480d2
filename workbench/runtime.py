"""Process-wide set-up of the workbench server, done once by the entry point (app.py).

* matplotlib's Agg backend: no GUI backend on a server (the figures have their own Agg canvas anyway).
* the drawing helper (:mod:`workbench.plots.helper`): a process that draws a page's diagram while the page's
  thread shows the rest, started here (it is ready about 1 s later).
* the job executor (:mod:`workbench.jobs`): its worker processes (Monte Carlo runs, large sweeps) started
  and warmed up here, in a thread of their own, so that the first visitor's page does not wait for them
  nor the first job for their imports; the manager then watches the sessions (a closed tab stops its job).
  A server setting that is not valid is logged here and said on the pages that run jobs.
* ``gc.freeze()``: what is imported by the first run (Streamlit, pandas, matplotlib, pint's registry,
  crashcalc: about 190,000 objects) lives as long as the server. Freezing it puts it out of the garbage
  collector's reach, so the full collection Streamlit makes after every script run scans only what the
  runs made: about 15 ms instead of 75 ms of CPU per rerun on the 2-core test machine
  (benchmarks/README.md, "App responsiveness").

:func:`warm_up` is for the launcher (scripts/serve.py), before the server listens: it does once, with the
default examples, what the first visitor's script run would otherwise do for the first time in the
process (no Streamlit involved).
"""

from __future__ import annotations

import gc
import logging
import threading

_DONE = False
_LOG = logging.getLogger(__name__)


def setup() -> None:
    """Once per process (later calls do nothing)."""
    global _DONE
    if _DONE:
        return
    import matplotlib

    matplotlib.use("Agg")
    import pandas  # noqa: F401 -- imported before the freeze, with the rest of what every run uses

    from workbench import diagrams, export, plots, sheets  # noqa: F401
    from workbench.jobs import panel
    from workbench.plots import helper

    helper.shared().start()         # a second process that draws the diagrams (returns at once)
    threading.Thread(target=start_jobs, args=(panel,), name="crashcalc-jobs-start", daemon=True).start()
    gc.freeze()
    _DONE = True


def start_jobs(panel) -> None:
    """Start the server's job executor (its processes warm up meanwhile), watching the sessions; a setting
    that is not valid is logged (the pages say it where a job would run)."""
    from workbench import jobs

    try:
        panel.manager()
    except jobs.SettingsError as exc:
        _LOG.error("crashcalc jobs: %s (docs/deployment.md)", exc)


def warm_up() -> None:
    """Solve the sidebar's default example on both sheets and compare them, build their tables and the
    Arrow form st.table sends, and draw each page's first diagram to PNG: the first use of matplotlib's
    fonts and text layout, of pyarrow's pandas conversion and of the case layer's validators costs a
    few hundred ms that the first visitor's page load would otherwise wait for (benchmarks/README.md,
    "First page load"). Nothing is kept: the page's caches are Streamlit's, filled by its own runs."""
    import pyarrow as pa

    from crashcalc import case as cs
    from workbench import examples, plots, sheets

    cases = examples.load_example(examples.DEFAULT_EXAMPLE)
    results = {sheet: cs.run(cs.prepare(case)) for sheet, case in cases.items()}
    both = cs.run(cs.prepare(cs.compare_case(cases["colm"], cases["pim"])))
    tables = [*sheets.colm_tables(results["colm"], cases["colm"]), *sheets.pim_tables(results["pim"], cases["pim"]),
              sheets.compare_table(both["colm"], both["pim"])]
    for table in tables:
        pa.Table.from_pandas(table.display())
    pim = cases["pim"]
    dims, names, system = sheets.dims_of(pim), sheets.vehicle_names(pim), pim.get("units", "US")
    view = plots.compare_impulse_view(both["colm"], both["pim"], dims)
    figures = [plots.figure("impulse", [results["colm"]], dims, names, system, legend=False),
               plots.figure("configuration", [results["pim"]], dims, names, system, legend=False),
               *(plots.figure("compare_panel", [r], dims, names, system, legend=False, view=view)
                 for r in (both["colm"], both["pim"]))]
    for fig in figures:
        plots.png_bytes(fig)
        plots.close(fig)
