"""The Uncertainty page's parts: the ``uncertainty`` block as a grid, the Monte Carlo run as a job on the
server's executor (its place in the queue, then a progress bar, and a Cancel button), the results kept by
the run's key, their tables, histograms and downloads.

The engine is :func:`crashcalc.montecarlo.run` (chunked; progress after each chunk, a cancel flag polled
between chunks), run by :func:`workbench.jobs.tasks.montecarlo` in a worker process of the server's job
executor (:mod:`workbench.jobs`): never in the script's thread nor in the server's process, at most so many
at a time server-wide, one per session, within a time budget, stopped when the tab closes. Its result is
kept by the run's key (the case's JSON, which holds N and the seed, and the outputs) and shared by the
sessions. The page shows the job in a fragment that refreshes itself (:func:`workbench.jobs.panel.
progress_panel`), so the rest of the page, and every other page, stays usable meanwhile.

N is capped by a server setting (``CRASHCALC_MAX_SAMPLES``, default 10^6; a reconstruction, every sample
solved again, ``CRASHCALC_MAX_SAMPLES_RECONSTRUCTION``, 10^4): a larger N, typed or from a link, is
refused on the page with the range; the case format and the command line take up to 10^7.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import streamlit as st

from crashcalc import case as cs
from crashcalc import montecarlo
from crashcalc.case.blocks import DEFAULT_SAMPLES, DISTRIBUTIONS, MAX_SAMPLES, Distribution, Uncertainty
from crashcalc.case.schema import fields_of
from crashcalc.checks import CHECKS

from . import analysis, events, jobs, navigation, plots, session, tables
from .jobs import panel, tasks
from .sheets import F0, Fmt, Row, Table
from .text import plain
from .widgets import Column, Form, choice_at, number_at, records, toggle_at
from .workspace import canonical_json

BLOCK = "uncertainty"
#: The first word of a run's key (the session's job may be another page's).
KIND = "montecarlo"
#: Seconds the run right after Run waits for the job (a small run then shows its results at once).
FIRST_WAIT = 0.3
#: Most samples a samples download holds.
SAMPLES_CAP = 100_000
DISTRIBUTION_LABELS = {"normal": "Normal (mean, sd)", "uniform": "Uniform (low, high)",
                       "triangular": "Triangular (low, mode, high)",
                       "truncated_normal": "Truncated normal (mean, sd, low, high)"}
SAMPLING = {"random": "Random", "sobol": "Sobol' points"}
_JUST_STARTED = "_montecarlo_just_started"
_RUN_ASKED = "_montecarlo_run_asked"      # the entry whose Run was pressed in this rerun


# ------------------------------------------------------------------ the block --

def input_columns(form: Form) -> list[Column]:
    value = form.value("uncertainty.inputs")
    kept = [d.get("path") for d in value if isinstance(d, dict)] if isinstance(value, list) else []
    options = analysis.input_options(form.entry.draft, form.sheet, form.system, kept)
    system = form.system
    return [analysis.declared(Distribution, "path", system, kind="choice", options=tuple(options), labels=options,
                              width="medium", help="A case input given a distribution, in the input's unit."),
            analysis.declared(Distribution, "distribution", system, kind="choice", options=DISTRIBUTIONS,
                              labels={d: DISTRIBUTION_LABELS.get(d, d) for d in DISTRIBUTIONS}, width="medium"),
            *(analysis.declared(Distribution, name, system) for name in ("mean", "sd", "low", "high", "mode"))]


def editor(form: Form) -> None:
    """The block: the uncertain inputs, N, the seed, the sampling and, for a reconstruction, whether its
    evidence is sampled."""
    st.markdown("**Uncertain inputs**: each a distribution in the input's unit; every sample is a valid "
                "value of its field")
    records(form, "uncertainty.inputs", input_columns(form))
    analysis.remove_button(form, BLOCK, "uncertainty block")
    cols = st.columns([1.5, 1.3, 1.4, 1.8])      # N and seed keep their +/- on a 1024 px projector
    spec = fields_of(Uncertainty)
    number_at(form, "uncertainty.n", spec["n"].label, whole=True, container=cols[0],
              placeholder=f"{spec['n'].default:,.0f} if empty", help=_n_help(form.entry.draft))
    _cap_note(form, cols[0])
    number_at(form, "uncertainty.seed", spec["seed"].label, whole=True, container=cols[1],
              placeholder=f"{spec['seed'].default:g} if empty", help="The same seed draws the same samples, bit for bit.")
    with cols[2]:
        choice_at(form, "uncertainty.sampling", spec["sampling"].label, SAMPLING, spec["sampling"].default,
                  help="Sobol' points (scrambled, seeded) spread the samples more evenly; best for N a power of 2.")
    if isinstance(form.entry.draft.get("reconstruct"), dict):
        with cols[3]:
            toggle_at(form, "uncertainty.sample_evidence", spec["sample_evidence"].label,
                      spec["sample_evidence"].default,
                      help="Each sample's evidence values drawn from normals of their standard deviations; the "
                           "unknowns are solved again for every sample.")


def _cap_note(form: Form, where) -> None:
    """Beside the N field: this server's range, when the draft's N is beyond it (and the block is valid)."""
    if form.problems_at("uncertainty.n"):
        return                          # the field's own problem is shown beside it already
    try:
        problem = cap_problem(form.entry.draft)
    except jobs.SettingsError:
        return                          # said where the Run button would be
    if problem:
        text = problem.removeprefix("Samples N: ")
        where.caption(f":red[{plain(text[0].upper() + text[1:])}]")


def reconstructing(draft: dict) -> bool:
    return isinstance(draft.get("reconstruct"), dict)


def output_options(form: Form) -> dict[str, str]:
    """What a run can report: for a reconstruction its unknowns first, then every value the sheet shows."""
    draft = form.entry.draft
    out = {}
    if reconstructing(draft):
        for u in draft["reconstruct"].get("unknowns") or ():
            if isinstance(u, dict) and isinstance(u.get("path"), str):
                path = u["path"]
                try:
                    out[path] = analysis.bracket(analysis.input_label(path), analysis.input_kind(path), form.system)
                except ValueError:
                    out[path] = path
    for path, label in analysis.result_options(form.sheet, form.system).items():
        out.setdefault(path, label)         # a reconstruction's unknown (restitution, say) is reported as such
    return out


def default_outputs(form: Form, options: dict[str, str]) -> list[str]:
    draft = form.entry.draft
    if reconstructing(draft):
        wanted = [u.get("path") for u in draft["reconstruct"].get("unknowns") or () if isinstance(u, dict)]
    else:
        wanted = list(montecarlo.DEFAULT_OUTPUTS[form.sheet])
    return [p for p in wanted if p in options]


def outputs(form: Form) -> list[str]:
    """The outputs chosen (kept per sheet and kind of run while the session lasts)."""
    options = output_options(form)
    kind = "reconstruction" if reconstructing(form.entry.draft) else "forward"
    store, key = f"_mc_outputs:{form.sheet}:{kind}", f"mc_outputs:{form.sheet}:{kind}"
    ss = st.session_state
    kept = [p for p in ss.get(store) or () if p in options] or default_outputs(form, options)
    ss[key] = kept
    st.multiselect("Outputs", tuple(options), format_func=options.get, key=key, on_change=_keep_outputs,
                   args=(key, store, form.page), help="The results whose distributions are reported.")
    return list(ss[key])


@events.safe
def _keep_outputs(key: str, store: str, page: str) -> None:
    navigation.note_commit(page)
    st.session_state[store] = list(st.session_state[key])


# ------------------------------------------------------------------ runs --

def run_key(draft: dict, outs: list[str]) -> str:
    """What a run's result depends on: the case (its block holds N, the seed and the sampling) and the
    outputs."""
    return f"{KIND}:" + json.dumps([canonical_json(draft), list(outs)], separators=(",", ":"))


def stored(key: str):
    """The result of the run ``key`` if some session has made it (None if not)."""
    found = panel.result(key)
    return found.result if isinstance(found, tasks.Drawn) else found


def stored_png(key: str, per_row: int) -> bytes | None:
    """The histograms of the run ``key`` as its job drew them, if drawn ``per_row`` panels to a row."""
    found = panel.result(key)
    return found.png if isinstance(found, tasks.Drawn) and found.per_row == per_row else None


def samples(draft: dict) -> int | None:
    """The N of the draft's block (the format's default when it gives none; None if it is not a number)."""
    block = draft.get("uncertainty")
    n = block.get("n") if isinstance(block, dict) else None
    if n is None:
        return DEFAULT_SAMPLES
    return int(n) if cs.is_number(n) and n == int(n) else None


def sample_cap(draft: dict) -> int:
    """The largest N this server's page runs for the draft (a reconstruction's cap, or a forward run's)."""
    return jobs.settings().sample_cap(reconstructing(draft))


def cap_problem(draft: dict) -> str:
    """Why the page does not run the draft's N ("" if it does): the field, this server's range for this kind
    of run, and what the command line takes."""
    n, cap = samples(draft), sample_cap(draft)
    if n is None or n <= cap:
        return ""
    kind = "a reconstruction (every sample solved again)" if reconstructing(draft) else "a forward run"
    return (f"Samples N: this server runs N from 1 to {cap:,} for {kind}; got {n:,}. The command line "
            f"(python -m crashcalc montecarlo) runs up to {MAX_SAMPLES:,}.")


def _n_help(draft: dict) -> str:
    try:
        cap = sample_cap(draft)
    except jobs.SettingsError:
        return f"1 to {MAX_SAMPLES:,}, drawn in chunks."
    kind = "a reconstruction" if reconstructing(draft) else "a forward run"
    return f"1 to {cap:,} on this server for {kind}, drawn in chunks; the command line runs up to {MAX_SAMPLES:,}."


@events.handler
def start_run(entry_id: str, page: str) -> None:
    """Start the Monte Carlo run

    Run pressed: the run is started by :func:`run_panel` of this rerun, after every value typed with the
    click has been applied, so it runs the inputs on screen (and only when they are valid). The first line
    is what a failure message says failed (:func:`workbench.events.guarded`)."""
    navigation.note_commit(page)
    st.session_state[_RUN_ASKED] = entry_id


def _begin(form: Form, key: str, outs: list[str]) -> None:
    draft = form.entry.draft
    problem = cap_problem(draft)
    if problem:                                  # the button is not shown then; a stale click is refused too
        session.flash("error", plain(problem), "montecarlo")
        return
    figure = tasks.Figure(histogram_labels(form.entry.method, outs, draft, form.entry.units),
                          analysis.panels_per_row(3))
    try:
        panel.submit(key, tasks.montecarlo, json.loads(canonical_json(draft)), list(outs), figure=figure)
    except jobs.Busy as exc:
        session.flash("warning", plain(str(exc)), "montecarlo")
        return
    st.session_state[_JUST_STARTED] = True


@events.safe
def cancel_run(page: str) -> None:
    """Cancel, in the job panel's fragment (whose reruns do not apply recorded actions): called at once."""
    navigation.note_commit(page)
    panel.cancel()


def progress_text(status: jobs.Status, reconstruction: bool) -> str:
    """The progress bar's text of a running Monte Carlo: samples of N in its pass."""
    p = status.progress
    if p.total <= 0:
        return "Monte Carlo: starting\u2026"
    verb = "solved" if reconstruction else "evaluated"
    if p.step > 1:
        return f"Monte Carlo, second pass for the exact percentiles: {p.done:,} of {p.total:,} samples"
    return f"Monte Carlo: {p.done:,} of {p.total:,} samples {verb}"


def ended_text(status: jobs.Status) -> str:
    """What became of a run that gave no result (cancelled, stopped or failed), for the page."""
    p = status.progress
    where = (f" in the second pass for the exact percentiles, after {p.done:,} of {p.total:,} samples"
             if p.step > 1 else f" after {p.done:,} of {p.total:,} samples" if p.total else "")
    if status.state == "timed_out":
        return (f"Stopped{where}: a run may take at most {status.budget:,.0f} s on this server. Fewer samples "
                "finish sooner; the command line has no such limit.")
    if status.reason == "session":
        return f"Stopped{where}: this tab's connection to the server was lost."
    return f"Cancelled{where}: no results."


def run_panel(form: Form, outs: list[str]):
    """Run button, the job's place in the queue or its progress, or the results; returns the result shown
    (None while there is none)."""
    draft = form.entry.draft
    key = run_key(draft, outs)
    problem = panel.settings_error()
    if problem:
        st.error(plain(problem))
        return None
    if st.session_state.pop(_RUN_ASKED, None) == form.entry.id and outs and stored(key) is None:
        _begin(form, key, outs)
    result = stored(key)
    if result is not None:
        return result
    current = panel.status()
    just_started = st.session_state.pop(_JUST_STARTED, False)
    if current is not None and current.active and current.key != key and current.key.startswith(f"{KIND}:"):
        panel.cancel()                  # a run of inputs no longer those on screen
        current = None
    elif current is not None and current.key != key:
        current = None
    if current is not None and current.active and just_started:
        current = panel.wait(FIRST_WAIT)
        if current is not None and current.state == "done" and stored(key) is not None:
            return stored(key)
    if current is not None and current.active:
        recon = reconstructing(draft)
        panel.progress_panel(current, lambda s: progress_text(s, recon), on_cancel=cancel_run, args=(form.page,),
                             cancel_key="montecarlo_cancel")
        return None
    problem = cap_problem(draft)
    if problem:
        st.error(plain(problem))
        return None
    st.button("Run the Monte Carlo", type="primary", key="montecarlo_run",
              **events.on_click(start_run, form.entry.id, form.page), disabled=not outs,
              help="Runs as a job on the server (it may wait for a free worker): the page stays usable, and "
                   "Cancel stops it.")
    session.show_flash("montecarlo")
    if current is not None and current.state in ("cancelled", "timed_out"):
        st.warning(ended_text(current))
    elif current is not None and current.state == "failed":
        st.error(f"**The Monte Carlo run stopped.** {plain(current.error)}")
    return None


# ------------------------------------------------------------------ results --

def input_names(names, method: str, system: str) -> dict[str, str]:
    """Sampled inputs in words: case paths by their field's label, a reconstruction's evidence values
    (``evidence:<result path>``) by their result's label, short where unique."""
    evidence = [n.removeprefix("evidence:") for n in names if n.startswith("evidence:")]
    short = analysis.short_labels(method, evidence, system)
    return {n: "Evidence: " + short[n.removeprefix("evidence:")] if n.startswith("evidence:")
            else analysis.input_label(n) for n in names}


def output_kind(method: str, path: str, draft: dict) -> str:
    if reconstructing(draft) and path in _unknown_paths(draft):
        return analysis.input_kind(path)
    return analysis.result_kind(method, path)


def output_labels(method: str, paths, draft: dict, system: str) -> dict[str, str]:
    """Output path -> label: an unknown's input label, a result's sheet label (short where unique)."""
    unknowns = _unknown_paths(draft) if reconstructing(draft) else []
    out = analysis.short_labels(method, [p for p in paths if p not in unknowns], system)
    return {p: analysis.input_label(p) if p in unknowns else out[p] for p in paths}


def _unknown_paths(draft: dict) -> list[str]:
    return [u.get("path") for u in draft["reconstruct"].get("unknowns") or () if isinstance(u, dict)]


STAT_COLUMNS = (("mean", "Mean"), ("sd", "sd"), ("p2_5", "2.5 %"), ("p5", "5 %"), ("p50", "Median"),
                ("p95", "95 %"), ("p97_5", "97.5 %"), ("min", "Min"), ("max", "Max"))


def stats_table(mc, method: str, draft: dict, system: str) -> Table:
    rows = []
    labels = output_labels(method, mc.outputs, draft, system)
    for path, s in mc.outputs.items():
        kind = output_kind(method, path, draft)
        f = analysis.fmt(kind, 1)
        values = tuple(s[k] for k, _ in STAT_COLUMNS) + (float(s["n"]),)
        rows.append(Row(labels[path], analysis.unit(kind, system), values,
                        (f,) * len(STAT_COLUMNS) + (Fmt(0, thousands=True),),
                        tuple(f"outputs.{path}.{k}" for k, _ in STAT_COLUMNS) + (f"outputs.{path}.n",)))
    return Table("statistics", "Distributions of the outputs", tuple(c for _, c in STAT_COLUMNS) + ("Samples",),
                 tuple(rows), "Over the samples the worksheet accepted (a reconstruction: that also converged); "
                              "sd with n \u2212 1; percentiles interpolated between order statistics. Flagged "
                              "samples stay in: a run that gives e < 0 shows it.")


def run_table(mc) -> Table:
    pct = Fmt(2)
    rows = [Row("Samples N", "", (float(mc.n),), (Fmt(0, thousands=True),), ("n",)),
            Row("Seed", "", (float(mc.seed),), (F0,), ("seed",)),
            Row("Accepted (valid) samples", "%", (100 * mc.valid_share,), (pct,), ("valid_share",)),
            Row("Non-physical samples", "%", (100 * mc.nonphysical_share,), (pct,), ("nonphysical_share",))]
    rows += [Row(_check_title(code), "%", (100 * share,), (pct,), (f"checks.{code}",))
             for code, share in mc.checks.items()]
    kind = "reconstruction: every sample solved again" if mc.kind == "reconstruction" else "forward"
    return Table("run", f"Run ({kind}, {SAMPLING.get(mc.sampling, mc.sampling).lower()} sampling)", ("Value",),
                 tuple(rows), "Non-physical: refused (not a collision), not converged, or flagged by a check that "
                              "means the inputs are not physical (marked *). The other checks are about the model "
                              "and are listed for information.")


def _check_title(code: str) -> str:
    name = code.split(".")[-1]
    sheet = code.split(".")[0] + ": " if "." in code else ""
    if name == "refused":
        return "Refused: not a collision"
    if name == "not_converged":
        return "Not converged"
    info = CHECKS.get(name)
    title = info.title if info is not None else name.replace("_", " ").capitalize()
    return f"{sheet}{title}{' *' if name in montecarlo.NON_PHYSICAL else ''}"


def sensitivity_frame(mc, method: str, draft: dict, system: str):
    """Each output's inputs ranked by |Spearman rho| (text, escaped for st.table)."""
    import pandas as pd
    labels = output_labels(method, mc.sensitivity, draft, system)
    names = input_names(mc.inputs, method, system)
    rows = []
    for path, ranked in mc.sensitivity.items():
        items = [f"{k + 1}. {names.get(item['input'], item['input'])}: "
                 f"{'n/a' if item['rho'] is None else format(item['rho'], '+.2f')}" for k, item in enumerate(ranked)]
        rows.append([plain(labels[path]), plain("; ".join(items))])
    return pd.DataFrame(rows, columns=["Output", "Inputs ranked by |\u03c1|, with \u03c1"])


def histogram_labels(method: str, paths, draft: dict, system: str) -> dict[str, tuple[str, str]]:
    """Output path -> (its histogram's title, unit label)."""
    labels = output_labels(method, paths, draft, system)
    return {p: (labels[p], analysis.unit(output_kind(method, p, draft), system)) for p in paths}


def histograms(mc, method: str, draft: dict, system: str) -> list:
    return tasks.histograms(mc, histogram_labels(method, list(mc.outputs), draft, system))


@st.cache_data(max_entries=32, show_spinner=False)
def _histogram_png(key: str, _hists: list, per_row: int = 3) -> bytes | None:
    """The histograms of run ``key`` as a PNG, ``per_row`` panels to a row (cached on the key: ``_hists`` is
    what it names)."""
    return analysis.figure_png(lambda: plots.histogram_figure(_hists, per_row=per_row))


def warning_texts(form: Form, mc) -> list[str]:
    """The run's warnings (:data:`crashcalc.montecarlo.RUN_WARNINGS`) as the page shows them: titled, an
    output named by its label."""
    labels = output_options(form)
    out = []
    for w in mc.warnings:
        text = w.message
        if w.output:
            text = text.replace(w.output, labels.get(w.output, w.output), 1)
        out.append(f"**{montecarlo.RUN_WARNINGS[w.code]}.** {plain(text)}")
    return out


def show(form: Form, mc, outs: list[str]) -> None:
    """The results of a finished run: the run, the statistics, the histograms, the sensitivity, downloads."""
    draft, method, system = form.entry.draft, form.sheet, form.system
    key = run_key(draft, outs)
    st.subheader("Results")
    for text in warning_texts(form, mc):
        st.warning(text)
    run, stats = run_table(mc), stats_table(mc, method, draft, system)
    tables.show_table(stats)
    hists = histograms(mc, method, draft, system)
    if hists:
        st.markdown("**Histograms** (solid line: the mean; dashed: the 2.5 % and 97.5 % percentiles)")
        per_row = analysis.panels_per_row(3)
        png = stored_png(key, per_row)                    # drawn by the job, off the server's process
        analysis.show_figure(png if png is not None else _histogram_png(key, hists, per_row), "histograms")
    left, right = st.columns([2, 3])
    with left:
        tables.show_table(run)
    with right:
        st.markdown("**Sensitivity**: the inputs ranked by their Spearman rank correlation \u03c1 with each "
                    "output")
        st.table(sensitivity_frame(mc, method, draft, system), hide_index=True)
        st.caption(f"Over the first {mc.sensitivity_samples:,} valid samples. \u03c1 measures monotone influence "
                   "(+: the output grows with the input) whatever the units; it misses an input that raises and "
                   "then lowers an output: the What-if page shows those.")
    downloads(form, mc, outs, [run, stats])


def downloads(form: Form, mc, outs: list[str], table_list: list[Table]) -> None:
    """The tables as CSV and the samples as CSV or Parquet (made when clicked, by running the same seed)."""
    from . import export

    draft = json.loads(canonical_json(form.entry.draft))
    stem = export.file_stem(draft)
    n = min(mc.n, SAMPLES_CAP)
    what = f"all {n:,}" if n == mc.n else f"the first {n:,}"
    cols = st.columns(4)
    for k, table in enumerate(table_list):
        cols[k].download_button(f"CSV: {table.title.split(' (')[0]}", data=lambda t=table: export.commented(draft, t.title, t.to_csv()),
                                mime=export.CSV_MIME,
                                file_name=f"{stem}_{table.key}.csv", on_click="ignore", key=f"mc_csv:{table.key}")
    for k, fmt in enumerate(("csv", "parquet")):
        cols[2 + k].download_button(f"Samples ({what}), {'CSV' if fmt == 'csv' else 'Parquet'}", data=lambda f=fmt: samples_bytes(draft, outs, n, f),
                                    file_name=f"{stem}_samples.{fmt}",
                                    mime="text/csv" if fmt == "csv" else "application/vnd.apache.parquet",
                                    on_click="ignore", key=f"mc_samples:{fmt}",
                                    help="Every sampled input, every output, valid and the flag of each check, "
                                         "one row per sample: the same samples as the run (same seed).")


def samples_bytes(case: dict, outs: list[str], n: int, fmt: str) -> bytes:
    """The first ``n`` samples of the case's run as a CSV or Parquet file (the generators draw the same
    first ``n`` samples whatever the run's N)."""
    with tempfile.TemporaryDirectory(prefix="crashcalc_samples_") as tmp:
        path = Path(tmp) / f"samples.{fmt}"
        montecarlo.run(case, outs, n=n, samples=path)
        return path.read_bytes()
