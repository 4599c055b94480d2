"""The work the pages hand to the job executor, as the executor's workers run it (no Streamlit here).

A task is a module-level function taking plain data (a case as a dict, a plan as lists) and the keywords
``progress(done, total, step, steps)`` and ``cancel() -> bool`` (:mod:`workbench.jobs.backends`); it
returns what the page shows, or raises :class:`crashcalc.batch.Cancelled` when ``cancel`` says so. Called
without them (the page's own thread, a test) it runs to the end.

* :func:`montecarlo`: :func:`crashcalc.montecarlo.run`, its progress counted per pass: samples of N in
  the first pass, then, when the outputs of N samples exceed the memory budget, the second pass that
  regenerates them for the exact percentiles (step 2 of 2), again of N; not one count over 2 N. Given a
  :class:`Figure`, it also draws the run's histograms (the page's figure, byte for byte): drawing them is
  half a second of the server's interpreter otherwise, for every new result.
* :func:`sweep_plan`: a What-if page's sweep (one input, two, or the impact center along a line).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from crashcalc import batch, montecarlo as mc, sweep
from crashcalc.case.blocks import DEFAULT_SAMPLES


def _no_progress(done: int, total: int, step: int = 1, steps: int = 1) -> None:
    pass


def samples_of(case: dict) -> int:
    """The N a Monte Carlo of ``case`` draws: its block's, or the format's default [-].

    >>> samples_of({"uncertainty": {"n": 5000.0}}), samples_of({"uncertainty": {}})
    (5000, 10000)
    """
    block = case.get("uncertainty") if isinstance(case, dict) else None
    n = block.get("n") if isinstance(block, dict) else None
    return DEFAULT_SAMPLES if n is None else int(n)


@dataclass(frozen=True)
class Figure:
    """The histograms a Monte Carlo job draws after its run: each output's title and unit label (the
    page's words), and the panels to a row."""

    labels: dict
    per_row: int = 3


@dataclass(frozen=True)
class Drawn:
    """A Monte Carlo's result and its histograms as a PNG (None: nothing to draw, or it could not be
    drawn), drawn ``per_row`` panels to a row."""

    result: mc.MonteCarlo
    png: bytes | None
    per_row: int


def histograms(result: mc.MonteCarlo, labels: dict) -> list:
    """The run's :class:`workbench.plots.Histogram` of each output that has values, titled and labelled
    with ``labels`` (output path -> (title, unit label))."""
    from workbench import plots

    out = []
    for path, s in result.outputs.items():
        if not s["n"]:
            continue
        title, unit = labels[path]
        h = s["histogram"]
        out.append(plots.Histogram(title, unit, tuple(h["edges"]), tuple(h["counts"]), s["mean"], s["p2_5"],
                                   s["p97_5"]))
    return out


def histogram_png(hists: list, per_row: int) -> bytes | None:
    """The histograms as a PNG, or None when there are none or their values cannot be drawn."""
    import warnings

    from workbench import plots

    if not hists:
        return None
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            fig = plots.histogram_figure(hists, per_row=per_row)
        except (ValueError, OverflowError, RuntimeError):
            return None
        try:
            return plots.png_bytes(fig)
        except (ValueError, OverflowError, RuntimeError):
            return None
        finally:
            plots.close(fig)


def montecarlo(case: dict, outputs: list[str], *, chunk: int = batch.DEFAULT_CHUNK,
               memory_budget: int = mc.MEMORY_BUDGET, figure: Figure | None = None, progress=None,
               cancel=None):
    """:func:`crashcalc.montecarlo.run` of ``case`` for ``outputs``, progress per pass (see the module
    docstring); ``chunk`` [-] and ``memory_budget`` [B] as there. Returns the
    :class:`~crashcalc.montecarlo.MonteCarlo`, or with a ``figure`` a :class:`Drawn` (it and its histograms).

    >>> from crashcalc import case as cs
    >>> seen = []
    >>> r = montecarlo(cs.load("examples/colm_example1_continued_montecarlo.json") | {"uncertainty": {
    ...     "n": 3000, "seed": 1, "inputs": [{"path": "vehicles.0.drag_factor", "distribution": "uniform",
    ...     "low": 0.5, "high": 0.8}]}}, ["restitution"], chunk=1000, memory_budget=1,
    ...     progress=lambda *p: seen.append(p))
    >>> r.passes, seen[:3]
    (2, [(1000, 3000, 1, 2), (2000, 3000, 1, 2), (3000, 3000, 1, 2)])
    >>> seen[3:]
    [(1000, 3000, 2, 2), (2000, 3000, 2, 2), (3000, 3000, 2, 2)]
    """
    say = progress or _no_progress
    n = samples_of(case)

    def per_pass(done: int, total: int) -> None:
        passes = max(1, round(total / n)) if n > 0 else 1
        step = min(passes, 1 + (done - 1) // n) if done > 0 and n > 0 else 1
        say(done - (step - 1) * n, n, step, passes)

    result = mc.run(case, outputs, chunk=chunk, memory_budget=memory_budget, progress=per_pass, cancel=cancel)
    if figure is None:
        return result
    return Drawn(result, histogram_png(histograms(result, figure.labels), figure.per_row), figure.per_row)


def line_case(draft: dict, line) -> tuple[dict, list]:
    """The case and axis of a sweep of C along a line: ``line`` (vehicle, forward0, left0, forward1, left1,
    steps) [-, length x 4, -]; the case's C (distance and angle) replaced by its vehicle-frame point."""
    vehicle, f0, l0, f1, l1, steps = line
    case = copy.deepcopy(draft)
    veh = case["vehicles"][vehicle]
    for key in ("impact_distance", "impact_angle"):
        veh.pop(key, None)
    veh["impact_point"] = [f0, l0]
    base = f"vehicles.{vehicle}.impact_point"
    return case, [sweep.axis(f"{base}.0", f0, f1, steps, link={f"{base}.1": (l0, l1)})]


def sweep_points(plan) -> int:
    """Points of a What-if plan ``(mode, axes, line, outputs)`` [-].

    >>> sweep_points(["two", [["restitution", 0, 1, 251], ["impulse_ratio_pct", 50, 150, 251]], [], []])
    63001
    """
    mode, axes, line, _ = plan
    if mode == "line":
        return int(line[-1])
    return int(np.prod([int(a[3]) for a in axes])) if axes else 0


def sweep_plan(draft: dict, plan, *, progress=None, cancel=None) -> tuple[sweep.Table, tuple]:
    """The sweep of a What-if plan ``(mode, axes, line, outputs)`` on ``draft``: its table, and for a line
    the distance of each point along it [length] (else empty)."""
    mode, axes, line, outputs = plan
    if mode == "line":
        case, ax = line_case(draft, line)
    else:
        case, ax = draft, [sweep.axis(p, lo, hi, n) for p, lo, hi, n in axes]
    say = progress or _no_progress
    table = sweep.sweep(case, ax, list(outputs), progress=lambda done, total: say(done, total), cancel=cancel)
    if mode != "line":
        return table, ()
    vehicle, f0, l0 = line[0], line[1], line[2]
    base = f"vehicles.{vehicle}.impact_point"
    return table, tuple(np.hypot(table.data[f"{base}.0"] - f0, table.data[f"{base}.1"] - l0).tolist())


def warm_up() -> None:
    """A job worker's first uses, done when it starts: a forward Monte Carlo on each sheet (one drawn), a
    Monte Carlo reconstruction and a sweep of the article's examples, small (about 1 s)."""
    from crashcalc import case as cs
    from workbench.examples import EXAMPLES_DIR

    colm = cs.load(EXAMPLES_DIR / "colm_example1_continued_montecarlo.json")
    montecarlo(colm | {"uncertainty": dict(colm["uncertainty"], n=2000)}, ["restitution"],
               figure=Figure({"restitution": ("Restitution e", "")}))
    pim = cs.load(EXAMPLES_DIR / "pim_example2.json")
    pim["uncertainty"] = {"n": 2000, "seed": 1, "inputs": [{"path": "restitution", "distribution": "uniform",
                                                            "low": 0.1, "high": 0.3}]}
    montecarlo(pim, list(mc.DEFAULT_OUTPUTS["pim"]))
    rec = cs.load(EXAMPLES_DIR / "pim_example2_reconstruct.json")
    rec["uncertainty"] = {"n": 20, "seed": 1}
    montecarlo(rec, [])
    sweep_plan(pim, ["one", [["restitution", 0.0, 1.0, 11]], [], ["delta_v.0"]])
