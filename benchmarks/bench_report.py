"""Benchmark of the case report (``workbench.report.report_pdf``; a script, not a test).

Measures, on this machine, how long one report takes (issue 10's target: at most 2 s for one case):

1. **Warm**: in one process, after one untimed report of the same case, ``--repeats`` reports of each
   case; the median, p90 and best wall time of the whole ``report_pdf`` call, and of its parts:
   solving the case (``report.solve``), drawing the diagrams as SVG (``report.figures_of``), the rest of
   the document (inputs, tables, warnings, method text: ``report.report_data`` minus the two) and
   typesetting (``report.typeset``, Typst).
2. **Cold**: a fresh interpreter per run (``--cold`` runs per case) that imports ``workbench.report``
   and makes one report: the import time and the first report, as ``python -m crashcalc report`` pays
   them (the CLI's own start is included in the command's time, measured too).

Cases: the article's examples (COLM Fig. 3, PIM Fig. 10, the compare case of Example 2) and the Compare
page's "as entered" mode (COLM Example 1 continued beside PIM Example 2); and issue 15's case of text too
long to print: Example 2 with 20,000-character vehicle names and case name and 100,000 characters of notes
(target: at most 5 s from the command line; it took 40 s before its text fields were cut). Writes
``benchmarks/results/report.json`` and prints markdown tables for benchmarks/README.md. Usage::

    .venv/bin/python benchmarks/bench_report.py              # about 2 minutes
    .venv/bin/python benchmarks/bench_report.py --quick      # smoke run, writes nothing
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

CASES = {
    "COLM, Example 1 continued (Fig. 3)": ("colm_example1_continued", None),
    "PIM, Example 2 (Fig. 10)": ("pim_example2", None),
    "Compare, Example 2 (compare case)": ("compare_example2", None),
    "Compare, as entered (Ex. 1 cont. + PIM Ex. 2)": ("colm_example1_continued", "pim_example2"),
}
#: Issue 15: a case whose text fields are far longer than a report prints (label -> the case, made by
#: :func:`long_text_case`).
LONG_TEXT = "PIM, Example 2 with 20,000-character names (issue 15)"
DATE = "2025-01-31"
COLD = """
import json, sys, time
t0 = time.perf_counter()
from workbench import report
t1 = time.perf_counter()
sys.path.insert(0, "benchmarks")
from bench_report import load
pdf = report.report_pdf(load(sys.argv[1]), load(sys.argv[2] or None), date="2025-01-31")
t2 = time.perf_counter()
print(json.dumps({"import_s": t1 - t0, "first_report_s": t2 - t1, "bytes": len(pdf)}))
"""


def load(name: str | None):
    if name == LONG_TEXT:
        return long_text_case()
    return json.loads((ROOT / "examples" / f"{name}.json").read_text()) if name else None


def long_text_case() -> dict:
    case = json.loads((ROOT / "examples" / "pim_example2.json").read_text())
    case["vehicles"][0]["name"] = "A" * 20_000
    case["vehicles"][1]["name"] = "B" * 20_000
    case["name"] = "N" * 20_000
    case["notes"] = "x" * 100_000
    return case


def stats(times: list[float]) -> dict:
    s = sorted(times)
    return {"median_s": statistics.median(s), "p90_s": s[min(len(s) - 1, int(0.9 * len(s)))], "best_s": s[0],
            "runs": len(s)}


def warm(name: str, pim: str | None, repeats: int) -> dict:
    """Whole report and its parts, ``repeats`` times each after one untimed report."""
    from workbench import report

    case, other = load(name), load(pim)
    pdf = report.report_pdf(case, other, date=DATE)
    parts = {"total": [], "solve": [], "diagrams": [], "document": [], "typeset": []}
    for _ in range(repeats):
        t0 = time.perf_counter()
        report.report_pdf(case, other, date=DATE)
        t1 = time.perf_counter()
        solved = report.solve(case, other)
        t2 = time.perf_counter()
        report.figures_of(solved)
        t3 = time.perf_counter()
        data = report.report_data(case, other, date=DATE)
        t4 = time.perf_counter()
        report.typeset(data)
        t5 = time.perf_counter()
        parts["total"].append(t1 - t0)
        parts["solve"].append(t2 - t1)
        parts["diagrams"].append(t3 - t2)
        parts["document"].append(max(0.0, (t4 - t3) - (t3 - t1)))    # report_data minus solve and diagrams
        parts["typeset"].append(t5 - t4)
    import io

    import pypdf
    pages = len(pypdf.PdfReader(io.BytesIO(pdf)).pages)
    return {"pages": pages, "kbytes": len(pdf) / 1e3, **{k: stats(v) for k, v in parts.items()}}


def cold(name: str, pim: str | None, runs: int) -> dict:
    """Fresh interpreters: import, first report; and the CLI command end to end."""
    out, cli = [], []
    for _ in range(runs):
        done = subprocess.run([sys.executable, "-c", COLD, name, pim or ""], cwd=ROOT, capture_output=True,
                              text=True, check=True)
        out.append(json.loads(done.stdout))
        if pim is None:
            import tempfile
            with tempfile.TemporaryDirectory() as tmp:
                path = Path(tmp) / "case.json"
                path.write_text(json.dumps(load(name)))
                t0 = time.perf_counter()
                subprocess.run([sys.executable, "-m", "crashcalc", "report", str(path), "-o", os.devnull,
                                "--date", DATE], cwd=ROOT, check=True, capture_output=True)
                cli.append(time.perf_counter() - t0)
    res = {"import": stats([o["import_s"] for o in out]), "first_report": stats([o["first_report_s"] for o in out])}
    if cli:
        res["cli"] = stats(cli)
    return res


def machine() -> dict:
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor())
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short=12", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    from importlib.metadata import version
    return {"nproc": os.cpu_count(), "cpu_model": cpu, "python": platform.python_version(),
            "typst": version("typst"), "matplotlib": version("matplotlib"), "commit": commit,
            "loadavg_start": list(os.getloadavg())}


def markdown(results: dict) -> str:
    ms = lambda s: f"{1000 * s:.0f}"     # noqa: E731
    lines = ["| case | pages | kB | report median (p90, best) [ms] | solve | diagrams (SVG) | document | "
             "typeset (Typst) |", "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for label, r in results["warm"].items():
        t = r["total"]
        lines.append(f"| {label} | {r['pages']} | {r['kbytes']:.0f} | {ms(t['median_s'])} ({ms(t['p90_s'])}, "
                     f"{ms(t['best_s'])}) | {ms(r['solve']['median_s'])} | {ms(r['diagrams']['median_s'])} | "
                     f"{ms(r['document']['median_s'])} | {ms(r['typeset']['median_s'])} |")
    lines += ["", "| case (fresh process) | import workbench.report [ms] | first report [ms] | "
              "`python -m crashcalc report` [ms] |", "|---|---:|---:|---:|"]
    for label, r in results["cold"].items():
        cli = ms(r["cli"]["median_s"]) if "cli" in r else "-"
        lines.append(f"| {label} | {ms(r['import']['median_s'])} | {ms(r['first_report']['median_s'])} | {cli} |")
    return "\n".join(lines)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--repeats", type=int, default=20, help="warm reports per case (default 20)")
    p.add_argument("--cold", type=int, default=5, help="fresh-process runs per case (default 5)")
    p.add_argument("--quick", action="store_true", help="3 warm and 1 cold run per case; writes nothing")
    p.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "report.json"))
    args = p.parse_args()
    repeats, runs = (3, 1) if args.quick else (args.repeats, args.cold)
    results = {"machine": machine(), "repeats": repeats, "cold_runs": runs, "warm": {}, "cold": {}}
    for label, (name, pim) in {**CASES, LONG_TEXT: (LONG_TEXT, None)}.items():
        results["warm"][label] = warm(name, pim, repeats)
        results["cold"][label] = cold(name, pim, runs)
        print(f"{label}: {results['warm'][label]['total']['median_s'] * 1000:.0f} ms", file=sys.stderr)
    results["machine"]["loadavg_end"] = list(os.getloadavg())
    if not args.quick:
        Path(args.out).write_text(json.dumps(results, indent=2) + "\n")
    print(markdown(results))


if __name__ == "__main__":
    main()
