"""Benchmark of the job executor (workbench.jobs): how soon a job starts, how long the largest jobs the
pages allow take, and how soon they stop when cancelled (a script, not a test).

For each backend -- the local process pool the server uses by default (one worker process, warmed up as
scripts/serve.py warms it) and a dask.distributed LocalCluster of one worker process with one thread --
and for each job:

* the Uncertainty page's largest runs at its default caps: a Monte Carlo reconstruction of
  ``examples/pim_example2_reconstruct.json`` at N = 10^4 (every sample solved again, its evidence
  sampled), and a forward Monte Carlo of Example 2 (eight uncertain inputs, the seven default outputs)
  at N = 10^6;
* the case format's and the command line's largest, 10^7 forward samples (two passes), which a server
  allows only if its CRASHCALC_MAX_SAMPLES is raised;
* the What-if page's largest sweep, a 251 x 251 grid of Example 2 (e x mu, six outputs);

it measures, through the manager's own API (submit, status, cancel, as a page calls them):

* **start**: submit to the first progress the worker reports [s];
* **run**: submit to the result, ``--repeats`` times (median) [s];
* **stop**: cancel, asked when the job has done about a third of its work, to the moment the manager
  reports it ended (its worker free) [s], ``--repeats`` times (the largest is what counts against the
  10 s a closed tab's job has to stop in; the manager adds up to one tick, 0.2 s, of its own).

Usage::

    .venv/bin/python benchmarks/bench_jobs.py                # both backends, 3 repeats; writes results/jobs.json
    .venv/bin/python benchmarks/bench_jobs.py --backends pool --repeats 1 --no-write
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
RESULTS = ROOT / "benchmarks" / "results"
#: Seconds within which a cancelled job must have stopped (a closed tab's, issue 15).
STOP_TARGET_S = 10.0

from bench_reconstruct import MC_INPUTS  # noqa: E402 -- the forward Monte Carlo of bench_reconstruct.py

from crashcalc import case as cs  # noqa: E402
from workbench.jobs import tasks  # noqa: E402
from workbench.jobs.backends import DaskBackend, ProcessBackend  # noqa: E402
from workbench.jobs.manager import Manager  # noqa: E402
from workbench.jobs.settings import Settings  # noqa: E402


def jobs() -> dict:
    """name -> (task, args, kwargs, what it is)."""
    example2 = cs.load(ROOT / "examples" / "pim_example2.json")
    forward = copy.deepcopy(example2)
    forward["uncertainty"] = {"n": 1_000_000, "seed": 1, "inputs": MC_INPUTS}
    big = copy.deepcopy(forward)
    big["uncertainty"]["n"] = 10_000_000
    recon = cs.load(ROOT / "examples" / "pim_example2_reconstruct.json")
    recon["uncertainty"] = {"n": 10_000, "seed": 1}
    grid = ["two", [["restitution", 0.0, 1.0, 251], ["impulse_ratio_pct", 50.0, 150.0, 251]], [],
            ["delta_v.0", "delta_v.1", "energy.loss", "energy.loss_pct", "yaw_rate.0", "yaw_rate.1"]]
    return {
        "montecarlo_reconstruction_1e4": (tasks.montecarlo, (recon, []), {},
                                          "Monte Carlo reconstruction, 10^4 samples (the page's default cap)"),
        "montecarlo_forward_1e6": (tasks.montecarlo, (forward, []), {},
                                   "forward Monte Carlo, 10^6 PIM samples (the page's default cap)"),
        "montecarlo_forward_1e7": (tasks.montecarlo, (big, []), {},
                                   "forward Monte Carlo, 10^7 PIM samples (two passes; the CLI's largest)"),
        "sweep_251x251": (tasks.sweep_plan, (example2, grid), {}, "What-if grid 251 x 251 (the page's largest)"),
    }


def until(test, seconds: float, step: float = 0.002) -> float:
    """Wait until ``test()``; the seconds waited (raises after ``seconds``)."""
    t0 = time.perf_counter()
    while not test():
        if time.perf_counter() - t0 > seconds:
            raise TimeoutError(f"not within {seconds:g} s")
        time.sleep(step)
    return time.perf_counter() - t0


def measure(m: Manager, name: str, job: tuple, repeats: int) -> dict:
    task, args, kwargs, what = job
    owner = f"bench-{name}"
    starts, runs, stops, at = [], [], [], []
    for k in range(repeats):
        m.forget()
        t0 = time.perf_counter()
        m.submit(owner, f"{name}:{k}:run", task, *args, **kwargs)
        starts.append(until(lambda: m.status(owner).progress.total > 0 or not m.status(owner).active, 600))
        until(lambda: not m.status(owner).active, 3600)
        status = m.status(owner)
        if status.state != "done":
            raise RuntimeError(f"{name}: {status.state} {status.error}")
        runs.append(time.perf_counter() - t0)
    for k in range(repeats):
        m.forget()
        m.submit(owner, f"{name}:{k}:stop", task, *args, **kwargs)
        third = max(runs) / 3
        time.sleep(third)
        status = m.status(owner)
        at.append(status.progress.fraction if status.active else 1.0)
        t0 = time.perf_counter()
        m.cancel(owner)
        stops.append(until(lambda: not m.counts()["running"], 60))
    return {"what": what, "start_s": starts, "run_s": runs, "stop_s": stops, "cancelled_at_fraction": at,
            "run_median_s": statistics.median(runs), "stop_max_s": max(stops),
            "stop_met": max(stops) < STOP_TARGET_S}


def backend(name: str):
    if name == "pool":
        b = ProcessBackend(1)
        return b, lambda: b.shutdown()
    import dask
    from distributed import Client, LocalCluster

    # dask's nanny sets MALLOC_TRIM_THRESHOLD_=65536 in its workers' environment, which fixes glibc's
    # thresholds: every chunk's arrays are then mapped and unmapped, and a Monte Carlo takes 2.5-3x as long
    # (docs/deployment.md, "A dask cluster"). Unset, as the deployment guide's dask configuration does.
    with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}):
        cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster, set_as_default=False)
    client.run(tasks.warm_up)                       # as a --preload'ed worker would be warm
    return DaskBackend(client=client), lambda: (client.close(), cluster.close())


def markdown(report: dict) -> str:
    lines = [f"Machine: {report['machine']}; load average {report['load_start'][0]:.2f} at start, "
             f"{report['load_end'][0]:.2f} at end; commit {report['commit']}; {report['utc']} UTC.", "",
             "| backend | job | start [s] | run, median [s] | stop after cancel, each [s] | cancelled at | stop < 10 s |",
             "|---|---|---:|---:|---|---|---|"]
    for b, res in report["backends"].items():
        for name, r in res.items():
            lines.append(f"| {b} | {r['what']} | {statistics.median(r['start_s']):.2f} | {r['run_median_s']:.2f} | "
                         f"{', '.join(f'{x:.2f}' for x in r['stop_s'])} | "
                         f"{', '.join(f'{100 * x:.0f} %' for x in r['cancelled_at_fraction'])} | "
                         f"{'met' if r['stop_met'] else 'NOT met'} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--backends", default="pool,dask")
    ap.add_argument("--jobs", default=",".join(jobs()))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", type=Path, default=RESULTS / "jobs.json")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args(argv)
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    report = {"machine": f"{os.cpu_count()} CPUs, {platform.machine()}, Python {platform.python_version()}",
              "commit": commit, "utc": time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime()),
              "load_start": list(os.getloadavg()), "repeats": args.repeats, "backends": {}}
    table = jobs()
    for name in args.backends.split(","):
        b, close = backend(name)
        m = Manager(Settings(workers=1, running=1, queue=4, seconds=3600.0), b).start()
        try:
            small = table["sweep_251x251"][1][0], ["one", [["restitution", 0.0, 1.0, 3]], [], ["delta_v.0"]]
            m.submit("warm", "warm", tasks.sweep_plan, *small)     # a first job: the workers are up
            until(lambda: not m.status("warm").active, 120, 0.05)
            report["backends"][name] = {j: measure(m, j, table[j], args.repeats) for j in args.jobs.split(",")}
        finally:
            m.shutdown(backend=False)
            close()
    report["load_end"] = list(os.getloadavg())
    report["markdown"] = markdown(report)
    print(report["markdown"])
    if not args.no_write:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(report, indent=1) + "\n")
        print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
