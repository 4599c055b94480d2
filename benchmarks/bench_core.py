"""Performance benchmark of crashcalc's calculation core (a script, not a test).

Measures, on ONE core:

1. cases per second of the COLM and PIM worksheets at N = 10^6 random variants
   of the article's examples: through :func:`crashcalc.batch.evaluate`
   (chunked), the worksheet called per chunk without batch, one direct call on
   all N cases, and a plain Python loop of scalar worksheet calls (per-case rate);
2. the rate of ``evaluate`` against the chunk size;
3. peak memory as N grows (10^5, 10^6, 10^7), each (worksheet, mode, N) in a
   fresh subprocess: tracemalloc peak of the computation (numpy registers its
   buffers with tracemalloc) and ``ru_maxrss`` of the process;
4. a cProfile of one chunk-sized call (which functions dominate).

Writes ``benchmarks/results/core.json`` and prints markdown tables for
benchmarks/README.md. Usage::

    .venv/bin/python benchmarks/bench_core.py            # full run, a few minutes
    .venv/bin/python benchmarks/bench_core.py --quick    # smoke run, nothing written
"""

from __future__ import annotations

import os

# One core, one thread: before numpy is imported (here or in a child process).
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMEXPR_NUM_THREADS",
             "VECLIB_MAXIMUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import cProfile  # noqa: E402
import gc  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import pstats  # noqa: E402
import resource  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402
from pathlib import Path  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from crashcalc.batch import DEFAULT_CHUNK, evaluate, iter_chunks  # noqa: E402
from crashcalc.planar import pim  # noqa: E402
from crashcalc.pointmass import colm  # noqa: E402

TARGET_PIM_PER_S = 2.0e6           # the target, one core
RESULTS = ROOT / "benchmarks" / "results"

# Outputs kept by the batch runs: what a sensitivity study typically reads.
OUTPUTS = {
    "pim": ["velocity", "yaw_rate", "delta_v", "pdof", "energy.loss", "impulse_ratio", "valid"],
    "pim_fixed": ["velocity", "yaw_rate", "delta_v", "pdof", "energy.loss", "impulse_ratio", "valid"],
    "colm": ["impact_speed", "restitution", "impulse_ratio", "delta_v", "energy.loss", "valid"],
}
# Scenarios: "pim" and "colm" vary every input the brief lists; "pim_fixed" keeps
# Example 2's geometry, headings and Gamma (scalars), as a what-if for the
# cost of the degree trigonometry (throughput only).
WORKSHEETS = {"pim": pim, "pim_fixed": pim, "colm": colm}
LABELS = {"pim": "PIM", "pim_fixed": "PIM, fixed geometry", "colm": "COLM"}


# ------------------------------------------------------------------ inputs --

PIM_VARIANTS = ("Example 2 of the article (Fig. 10, US units; masses 77.71 slug, I 1575 slug-ft^2 fixed) with "
                "h1 = U(-15, 15) deg, h2 = 90 + U(-15, 15) deg, d1 = 7.1 U(0.8, 1.2) ft, d2 = 6.9 U(0.8, 1.2) ft, "
                "phi1 = U(-10, 10) deg, phi2 = 159.4 + U(-10, 10) deg, speeds 61.9 U(0.6, 1.4) and "
                "73.14 U(0.6, 1.4) ft/s along heading + U(-5, 5) deg, yaw rates U(-30, 30) deg/s, "
                "Gamma = U(-20, 20) deg, e = U(0, 1), mu = U(0, 100) % of mu_0")
PIM_FIXED_VARIANTS = ("Example 2 of the article with its geometry, headings, masses, inertias and Gamma = 0 "
                      "fixed (scalars); random speeds 61.9 U(0.6, 1.4) and 73.14 U(0.6, 1.4) ft/s along "
                      "heading + U(-5, 5) deg, yaw rates U(-30, 30) deg/s, e = U(0, 1), mu = U(0, 100) % of mu_0")
COLM_VARIANTS = ("Example 1 of the article (US units, Gamma = 0) with weights 2500 U(0.8, 1.2) lb, "
                 "f = U(0.5, 0.9), rest positions (42, 52) and (32, 36) ft + U(-6, 6) ft per coordinate, "
                 "approach angles U(-15, 15) and 90 + U(-15, 15) deg")


def pim_inputs(n: int, seed: int) -> dict:
    """Random variants around the article's Example 2 (see PIM_VARIANTS)."""
    rng = np.random.default_rng(seed)
    u = lambda lo, hi: rng.uniform(lo, hi, n)  # noqa: E731
    h1, h2 = u(-15, 15), 90.0 + u(-15, 15)
    s1, s2 = 61.9 * u(0.6, 1.4), 73.14 * u(0.6, 1.4)
    c1, c2 = np.deg2rad(h1 + u(-5, 5)), np.deg2rad(h2 + u(-5, 5))
    return dict(mass=(77.71, 77.71), yaw_inertia=(1575.0, 1575.0), heading=(h1, h2),
                impact_distance=(7.1 * u(0.8, 1.2), 6.9 * u(0.8, 1.2)),
                impact_angle=(u(-10, 10), 159.4 + u(-10, 10)),
                velocity=((s1 * np.cos(c1), s1 * np.sin(c1)), (s2 * np.cos(c2), s2 * np.sin(c2))),
                yaw_rate=(u(-30, 30), u(-30, 30)), crush_angle=u(-20, 20),
                restitution=u(0, 1), impulse_ratio_pct=u(0, 100), system="US")


def pim_fixed_inputs(n: int, seed: int) -> dict:
    """Example 2 with only the speeds, yaw rates, e and mu random (see PIM_FIXED_VARIANTS)."""
    rng = np.random.default_rng(seed)
    u = lambda lo, hi: rng.uniform(lo, hi, n)  # noqa: E731
    s1, s2 = 61.9 * u(0.6, 1.4), 73.14 * u(0.6, 1.4)
    c1, c2 = np.deg2rad(u(-5, 5)), np.deg2rad(90.0 + u(-5, 5))
    return dict(mass=(77.71, 77.71), yaw_inertia=(1575.0, 1575.0), heading=(0.0, 90.0),
                impact_distance=(7.1, 6.9), impact_angle=(0.0, 159.4),
                velocity=((s1 * np.cos(c1), s1 * np.sin(c1)), (s2 * np.cos(c2), s2 * np.sin(c2))),
                yaw_rate=(u(-30, 30), u(-30, 30)), restitution=u(0, 1), impulse_ratio_pct=u(0, 100), system="US")


def colm_inputs(n: int, seed: int) -> dict:
    """Random variants around the article's Example 1 (see COLM_VARIANTS)."""
    rng = np.random.default_rng(seed)
    u = lambda lo, hi: rng.uniform(lo, hi, n)  # noqa: E731
    return dict(weight=(2500.0 * u(0.8, 1.2), 2500.0 * u(0.8, 1.2)), drag_factor=(u(0.5, 0.9), u(0.5, 0.9)),
                rest=((42.0 + u(-6, 6), 52.0 + u(-6, 6)), (32.0 + u(-6, 6), 36.0 + u(-6, 6))),
                approach_angle=(u(-15, 15), 90.0 + u(-15, 15)), system="US")


INPUTS = {"pim": pim_inputs, "pim_fixed": pim_fixed_inputs, "colm": colm_inputs}


def tree_map(fn, kw: dict) -> dict:
    """Apply ``fn`` to every array leaf of a worksheet's kwargs (pairs are tuples)."""
    def walk(v):
        if isinstance(v, tuple):
            return tuple(walk(x) for x in v)
        return fn(v) if isinstance(v, np.ndarray) else v

    return {k: walk(v) for k, v in kw.items()}


def nbytes(kw: dict) -> int:
    total = [0]
    tree_map(lambda a: total.__setitem__(0, total[0] + a.nbytes), kw)
    return total[0]


# ------------------------------------------------------------------ timing --

class Timing(list):
    """Wall times [s] of the repeats, with the page faults and kernel time they cost."""

    minor_faults = 0
    sys_s = 0.0


def timed(fn, repeats: int) -> Timing:
    times = Timing()
    for _ in range(repeats):
        gc.collect()
        r0 = resource.getrusage(resource.RUSAGE_SELF)
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
        r1 = resource.getrusage(resource.RUSAGE_SELF)
        times.minor_faults += r1.ru_minflt - r0.ru_minflt
        times.sys_s += r1.ru_stime - r0.ru_stime
    return times


def rate_row(worksheet, path, chunk, n, times: Timing, note=""):
    best, med = min(times), statistics.median(times)
    return dict(worksheet=worksheet, path=path, chunk=chunk, n=n, repeats=len(times),
                best_s=best, median_s=med, best_rate=n / best, median_rate=n / med, times_s=list(times),
                faults_per_case=times.minor_faults / (n * len(times)), sys_share=times.sys_s / sum(times),
                note=note)


def per_chunk_direct(ws, kw, n, chunk):
    """The worksheet called on each slice, results dropped: the floor under batch.evaluate."""
    for start in range(0, n, chunk):
        ws(**tree_map(lambda a, s=start: a[s:s + chunk], kw), invalid="mask")


def scalar_cases(kw: dict, k: int) -> list[dict]:
    """The first k cases as kwargs of Python floats (built outside the timed loop)."""
    return [tree_map(lambda a, i=i: float(a[i]), kw) for i in range(k)]


def path_child(name: str, path: str, chunk: int, n: int, repeats: int) -> dict:
    """Run in a fresh process: time one path on n cases after one untimed warm-up run.

    Every path gets its own process because glibc's allocator adapts to what
    ran before (its mmap and trim thresholds), which changes the number of page
    faults of the next path by a factor of several.
    """
    ws, outputs = WORKSHEETS[name], OUTPUTS[name]
    kw = INPUTS[name](n, seed=2007)
    if path == "batch":
        fn = lambda: evaluate(ws, kw, outputs, chunk=chunk)  # noqa: E731
    elif path == "per_chunk":
        fn = lambda: per_chunk_direct(ws, kw, n, chunk)  # noqa: E731
    elif path == "direct":
        fn = lambda: ws(**kw, invalid="mask")  # noqa: E731
    elif path == "loop":
        cases = scalar_cases(kw, n)
        del kw

        def fn():
            for c in cases:
                ws(**c, invalid="mask")
    else:
        raise SystemExit(f"unknown path {path!r}")
    fn()
    t = timed(fn, repeats)
    return dict(times=list(t), minor_faults=t.minor_faults, sys_s=t.sys_s)


def verify_child(name: str, n: int, chunk: int, loop_cases: int) -> dict:
    """Run in a fresh process: the paths compute the same numbers (not timed)."""
    from crashcalc.batch import _get  # the dotted-name lookup evaluate uses
    ws, outputs = WORKSHEETS[name], OUTPUTS[name]
    kw = INPUTS[name](n, seed=2007)
    out = evaluate(ws, kw, outputs, chunk=chunk)
    res = ws(**kw, invalid="mask")
    identical = all(np.array_equal(out[o], np.asarray(_get(res, o)), equal_nan=True) for o in outputs)
    loss = np.array([float(ws(**c, invalid="mask").energy.loss) for c in scalar_cases(kw, loop_cases)])
    agrees = bool(np.allclose(loss, out["energy.loss"][:loop_cases], rtol=1e-12, atol=1e-9, equal_nan=True))
    return dict(identical_to_direct=bool(identical), scalar_loop_agrees=agrees, valid_share=float(np.mean(res.valid)),
                warnings={w.code: w.count for w in res.warnings}, input_bytes=nbytes(kw))


#: glibc allocator settings for the "malloc tuned" rows: keep freed memory in the
#: heap instead of returning it to the OS after every worksheet call (which
#: page-faults it back in on the next call). Read by glibc at process start.
MALLOC_TUNED = {"MALLOC_MMAP_THRESHOLD_": str(32 * 2**20), "MALLOC_TRIM_THRESHOLD_": str(256 * 2**20)}


def child(args: list[str], cpu: int, env: dict | None = None) -> dict:
    cmd = [sys.executable, __file__, *args, "--cpu", str(cpu)]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False,
                          env={**os.environ, **(env or {})})
    if proc.returncode != 0:
        raise SystemExit(f"benchmark child failed: {' '.join(cmd)}\n{proc.stderr}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def as_timing(d: dict) -> Timing:
    t = Timing(d["times"])
    t.minor_faults, t.sys_s = d["minor_faults"], d["sys_s"]
    return t


def throughput(name: str, n: int, chunk: int, repeats: int, loop_cases: int, loop_repeats: int,
               sweep: list[int], cpu: int) -> dict:
    outputs = OUTPUTS[name]
    print(f"  {name}: N = {n:,}", flush=True)

    def run(path, c, k, r, env=None):
        return as_timing(child(["--child-path", name, path, str(c), str(k), str(r)], cpu, env))

    tuned = "glibc malloc tuned: " + ", ".join(f"{k}={int(v) // 2**20} MiB" for k, v in MALLOC_TUNED.items())

    rows = [rate_row(name, "batch.evaluate", chunk, n, run("batch", chunk, n, repeats),
                     f"keeps {len(outputs)} outputs")]
    if chunk != 65536:
        rows.append(rate_row(name, "batch.evaluate", 65536, n, run("batch", 65536, n, repeats),
                             "the issue's chunk size"))
    rows += [rate_row(name, "worksheet per chunk, no batch", chunk, n, run("per_chunk", chunk, n, repeats),
                      "results dropped"),
             rate_row(name, "one direct call", n, n, run("direct", n, n, repeats), "full-size temporaries"),
             rate_row(name, "batch.evaluate, malloc tuned", chunk, n, run("batch", chunk, n, repeats, MALLOC_TUNED),
                      tuned),
             *([rate_row(name, "batch.evaluate, malloc tuned", 65536, n,
                         run("batch", 65536, n, repeats, MALLOC_TUNED), "as above")] if chunk != 65536 else []),
             rate_row(name, "one direct call, malloc tuned", n, n, run("direct", n, n, repeats, MALLOC_TUNED),
                      "as above"),
             rate_row(name, "Python loop of scalar calls", 1, loop_cases, run("loop", 1, loop_cases, loop_repeats),
                      f"{loop_cases:,} cases per repeat")]
    sweep_rows = [rate_row(name, "batch.evaluate", c, n, run("batch", c, n, max(3, repeats - 2))) for c in sweep]
    checks = child(["--child-verify", name, str(n), str(chunk), str(loop_cases)], cpu)
    return dict(rows=rows, sweep=sweep_rows, **checks)


# ------------------------------------------------------------------ memory --

def _status_kb(key: str) -> int:
    """A field of /proc/self/status in kB (VmRSS: resident now, VmHWM: peak resident), 0 if unknown."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(key + ":"):
                return int(line.split()[1])
    except OSError:
        pass
    return 0


def _reset_peak_rss() -> bool:
    """Reset VmHWM to the current RSS (Linux >= 4.0), so it measures what follows."""
    try:
        Path("/proc/self/clear_refs").write_text("5")
        return True
    except OSError:
        return False


def memory_child(name: str, mode: str, n: int, chunk: int) -> dict:
    """Run in a fresh process: peak memory of one computation on n cases.

    Peak RSS is read from /proc/self/status (VmHWM, reset just before the
    computation), not from ``ru_maxrss``: on Linux a child's ``ru_maxrss``
    keeps the RSS of the parent it was forked from.
    """
    ws, outputs = WORKSHEETS[name], OUTPUTS[name]
    ws(**INPUTS[name](4, seed=0), invalid="mask")          # warm imports and caches
    rss_imports = _status_kb("VmRSS") * 1024
    tracemalloc.start()
    held = 0
    kw = None
    if mode != "stream":
        kw = INPUTS[name](n, seed=2007)
        held = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()
    rss_before = _status_kb("VmRSS") * 1024
    hwm_setup = _status_kb("VmHWM") * 1024
    reset = _reset_peak_rss()
    t0 = time.perf_counter()
    if mode == "direct":
        res = ws(**kw, invalid="mask")
    elif mode == "evaluate":
        out = evaluate(ws, kw, outputs, chunk=chunk)
    else:
        def make(start, stop):
            return INPUTS[name](stop - start, seed=start)    # inputs made per chunk, never held
        summary = 0.0
        for _, part in iter_chunks(ws, make, n, outputs, chunk=chunk):
            summary += float(np.nansum(part["energy.loss"]))
    seconds = time.perf_counter() - t0
    current, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    hwm = _status_kb("VmHWM") * 1024
    if mode != "stream":                                     # after the measurement: nansum copies its input
        summary = float(np.nansum(res.energy.loss if mode == "direct" else out["energy.loss"]))
    return dict(worksheet=name, mode=mode, n=n, chunk=chunk if mode != "direct" else n, seconds=seconds,
                inputs_bytes=held, traced_peak_bytes=peak, working_bytes=peak - held, kept_bytes=current - held,
                rss_imports_bytes=rss_imports, rss_before_bytes=rss_before,
                rss_peak_compute_bytes=hwm if reset else None, rss_peak_process_bytes=max(hwm, hwm_setup),
                ru_maxrss_bytes=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024, checksum=summary)


def mem_available() -> int:
    with open("/proc/meminfo") as f:
        for line in f:
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    return 0


def memory_table(names, sizes, chunk, cpu) -> list[dict]:
    rows = []
    for name in names:
        for mode in ("direct", "evaluate", "stream"):
            per_case = None
            for n in sizes:
                if mode == "direct" and per_case is not None:
                    need = per_case * n
                    if need > 0.4 * mem_available():
                        rows.append(dict(worksheet=name, mode=mode, n=n, chunk=n, skipped=True,
                                         estimated_bytes=need,
                                         note=f"not run: needs about {need / 1e9:.1f} GB (linear from smaller N), "
                                              f"over 40 % of the {mem_available() / 1e9:.1f} GB available"))
                        print(f"    {name} {mode} N={n:,}: skipped ({need / 1e9:.1f} GB estimated)", flush=True)
                        continue
                row = child(["--child-memory", name, mode, str(n), str(chunk)], cpu)
                rows.append(row)
                if mode == "direct":
                    per_case = row["traced_peak_bytes"] / n * 1.1
                print(f"    {name} {mode} N={n:,}: traced peak {row['traced_peak_bytes'] / 1e6:,.0f} MB, "
                      f"peak RSS {row['rss_peak_process_bytes'] / 1e6:,.0f} MB, {row['seconds']:.1f} s", flush=True)
    return rows


# ----------------------------------------------------------------- profile --

def profile(name: str, chunk: int, calls: int) -> list[dict]:
    ws = WORKSHEETS[name]
    kw = INPUTS[name](chunk, seed=1)
    ws(**kw, invalid="mask")
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(calls):
        ws(**kw, invalid="mask")
    prof.disable()
    stats = pstats.Stats(prof, stream=io.StringIO())
    total = stats.total_tt
    rows = []
    for (file, line, func), (cc, nc, tt, ct, _) in stats.stats.items():
        rows.append(dict(function=f"{Path(file).name}:{line}({func})" if line else func, calls_per_case_call=nc / calls,
                         tottime_share=tt / total, cumtime_share=ct / total))
    rows.sort(key=lambda r: -r["tottime_share"])
    return [dict(total_s_per_call=total / calls, cases_per_s=chunk * calls / total)] + rows[:12]


def primitives(chunk: int, repeats: int) -> list[dict]:
    """Cost per element of the numpy operations the worksheets are made of, at the chunk size."""
    rng = np.random.default_rng(0)
    deg = rng.uniform(-200.0, 200.0, chunk)
    rad, other = np.deg2rad(deg), rng.uniform(1.0, 2.0, chunk)
    mask = rng.random(chunk) < 0.01
    from crashcalc.geometry import sind
    ops = {
        "crashcalc.geometry.sind (fmod + sin + where)": lambda: sind(deg),
        "np.sin (float64)": lambda: np.sin(rad),
        "np.cos (float64)": lambda: np.cos(rad),
        "np.remainder(x, 360)": lambda: np.remainder(deg, 360.0),
        "np.fmod(x, 360)": lambda: np.fmod(deg, 360.0),
        "np.arctan2": lambda: np.arctan2(rad, other),
        "np.hypot": lambda: np.hypot(rad, other),
        "np.sqrt(x * x + y * y)": lambda: np.sqrt(rad * rad + other * other),
        "x * y": lambda: rad * other,
        "np.where(mask, nan, x)": lambda: np.where(mask, np.nan, rad),
        "np.stack([x, y])": lambda: np.stack([rad, other]),
    }
    def run(fn, loops=20):
        for _ in range(loops):
            fn()                       # result dropped at once, as in a worksheet's temporaries

    rows = []
    for name, fn in ops.items():
        best = min(timed(lambda: run(fn), repeats)) / 20
        rows.append(dict(operation=name, ns_per_element=best / chunk * 1e9, us_per_call=best * 1e6))
    return rows


# ------------------------------------------------------------------ report --

def machine(cpu) -> dict:
    model = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, check=False).stdout.strip()
    except OSError:
        commit = ""
    affinity = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    return dict(nproc=os.cpu_count(), cpu_model=model, pinned_to=affinity, python=platform.python_version(),
                numpy=np.__version__, platform=platform.platform(), loadavg_start=os.getloadavg(),
                commit=commit, date=time.strftime("%Y-%m-%d %H:%M:%S %Z"))


def mps(x: float) -> str:
    return f"{x / 1e6:.2f}" if x >= 1e5 else f"{x / 1e6:.4f}"


def markdown(report: dict) -> str:
    m = report["machine"]
    out = [f"Machine: {m['nproc']} CPUs (`nproc`), {m['cpu_model']}; pinned to CPU {m['pinned_to']}, "
           f"1 thread; Python {m['python']}, numpy {m['numpy']}; load average {m['loadavg_start'][0]:.2f} "
           f"at start, {report['loadavg_end'][0]:.2f} at end; commit {m['commit']}; {m['date']}.", "",
           f"Throughput, N = {report['config']['n']:,} random variants (best and median of "
           f"{report['config']['repeats']}; the scalar loop: {report['config']['loop_cases']:,} cases, "
           f"{report['config']['loop_repeats']} repeats):", "",
           "| worksheet | path | chunk | best [M cases/s] | median [M cases/s] | best [s] | page faults per case "
           "| kernel time | note |",
           "|---|---|---:|---:|---:|---:|---:|---:|---|"]
    for name, t in report["throughput"].items():
        for r in t["rows"]:
            out.append(f"| {LABELS[name]} | {r['path']} | {r['chunk']:,} | {mps(r['best_rate'])} | "
                       f"{mps(r['median_rate'])} | {r['best_s']:.3f} | {r['faults_per_case']:.3f} | "
                       f"{100 * r['sys_share']:.0f} % | {r['note']} |")
    out += ["", "Checks: " + "; ".join(
        f"{LABELS[name]}: chunked outputs identical to the direct call: {t['identical_to_direct']}, scalar loop "
        f"agrees: {t['scalar_loop_agrees']}, valid cases {100 * t['valid_share']:.1f} %"
        for name, t in report["throughput"].items()) + "."]
    if any(t["sweep"] for t in report["throughput"].values()):
        out += ["", "batch.evaluate against chunk size (M cases/s, best / median; page faults per case):", "",
                "| chunk | " + " | ".join(LABELS[n] for n in report["throughput"]) + " |",
                "|---:|" + "---:|" * len(report["throughput"])]
        chunks = [r["chunk"] for r in next(iter(report["throughput"].values()))["sweep"]]
        for i, c in enumerate(chunks):
            cells = [f"{mps(t['sweep'][i]['best_rate'])} / {mps(t['sweep'][i]['median_rate'])}; "
                     f"{t['sweep'][i]['faults_per_case']:.3f}"
                     for t in report["throughput"].values()]
            out.append(f"| {c:,} | " + " | ".join(cells) + " |")
    if report.get("memory"):
        out += ["", "Peak memory, one fresh process per row. traced = tracemalloc peak during the computation "
                "(numpy buffers), inputs held included; working = traced peak minus the inputs; kept = what the "
                "computation leaves (result or outputs); RSS: resident set of the process before the computation "
                "(interpreter, numpy, crashcalc, inputs) and its peak during the computation (VmHWM reset "
                "before it):", "",
                "| worksheet | mode | N | chunk | inputs [MB] | traced peak [MB] | working [MB] | kept [MB] | "
                "RSS before [MB] | peak RSS [MB] | time [s] |",
                "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for r in report["memory"]:
            if r.get("skipped"):
                out.append(f"| {r['worksheet'].upper()} | {r['mode']} | {r['n']:,} | {r['chunk']:,} | | "
                           f"~{r['estimated_bytes'] / 1e6:,.0f} (est.) | | | | | {r['note']} |")
                continue
            peak = r["rss_peak_compute_bytes"] or r["rss_peak_process_bytes"]
            out.append(f"| {r['worksheet'].upper()} | {r['mode']} | {r['n']:,} | {r['chunk']:,} | "
                       f"{r['inputs_bytes'] / 1e6:,.0f} | {r['traced_peak_bytes'] / 1e6:,.0f} | "
                       f"{r['working_bytes'] / 1e6:,.0f} | {r['kept_bytes'] / 1e6:,.0f} | "
                       f"{r['rss_before_bytes'] / 1e6:,.0f} | {peak / 1e6:,.0f} | {r['seconds']:.1f} |")
        first = next(r for r in report["memory"] if not r.get("skipped"))
        out += ["", "RSS after imports (interpreter, numpy, pint, crashcalc): "
                f"{first['rss_imports_bytes'] / 1e6:.0f} MB."]
    for name, rows in report.get("profile", {}).items():
        head = rows[0]
        out += ["", f"Profile of {LABELS[name]} on {report['config']['chunk']:,} cases per call "
                f"({head['total_s_per_call'] * 1e3:.1f} ms per call under cProfile, "
                f"{mps(head['cases_per_s'])} M cases/s):", "",
                "| function | calls per worksheet call | own time | incl. callees |", "|---|---:|---:|---:|"]
        for r in rows[1:9]:
            out.append(f"| `{r['function']}` | {r['calls_per_case_call']:.0f} | {100 * r['tottime_share']:.1f} % | "
                       f"{100 * r['cumtime_share']:.1f} % |")
    if report.get("primitives"):
        out += ["", f"numpy operations on {report['config']['chunk']:,} float64 elements (best of "
                f"{report['config']['repeats']}):", "", "| operation | ns per element |", "|---|---:|"]
        out += [f"| `{r['operation']}` | {r['ns_per_element']:.2f} |" for r in report["primitives"]]
    v = report.get("target")
    if v:
        out += ["", f"Target: {mps(TARGET_PIM_PER_S)} M PIM cases/s on one core. batch.evaluate, chunk "
                f"{v['chunk']:,}: {mps(v['pim_best_rate'])} M/s best, {mps(v['pim_median_rate'])} M/s median; "
                f"chunk 65,536: {mps(v['pim_65536_best_rate'])} best, {mps(v['pim_65536_median_rate'])} median "
                f"-> {'MET' if v['met'] else 'NOT MET'} (judged on the best at chunk {v['chunk']:,})."]
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true",
                    help="smoke run: N = 10^5, 2 repeats, no chunk sweep, memory only at 10^4/10^5; writes nothing "
                         "unless --out is given")
    ap.add_argument("--n", type=int, default=None, help="cases for the throughput runs (default 10^6)")
    ap.add_argument("--chunk", type=int, default=DEFAULT_CHUNK, help=f"chunk size (default {DEFAULT_CHUNK})")
    ap.add_argument("--repeats", type=int, default=None, help="repeats per timing (default 5)")
    ap.add_argument("--loop-cases", type=int, default=None, help="cases in the scalar loop (default 2000)")
    ap.add_argument("--memory-sizes", type=str, default=None, help="comma list (default 100000,1000000,10000000)")
    ap.add_argument("--no-memory", action="store_true", help="skip the memory subprocesses")
    ap.add_argument("--worksheets", default="pim,pim_fixed,colm",
                    help="comma list of scenarios: pim, pim_fixed (throughput only), colm")
    ap.add_argument("--cpu", type=int, default=0, help="CPU to pin to (default 0)")
    ap.add_argument("--out", type=Path, default=None, help="JSON path (default benchmarks/results/core.json)")
    ap.add_argument("--child-memory", nargs=4, metavar=("WORKSHEET", "MODE", "N", "CHUNK"), help=argparse.SUPPRESS)
    ap.add_argument("--child-path", nargs=5, help=argparse.SUPPRESS)
    ap.add_argument("--child-verify", nargs=4, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)

    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {args.cpu})
    if args.child_memory:
        name, mode, n, chunk = args.child_memory
        print(json.dumps(memory_child(name, mode, int(n), int(chunk))))
        return 0
    if args.child_path:
        name, path, chunk, n, reps = args.child_path
        print(json.dumps(path_child(name, path, int(chunk), int(n), int(reps))))
        return 0
    if args.child_verify:
        name, n, chunk, loop_cases = args.child_verify
        print(json.dumps(verify_child(name, int(n), int(chunk), int(loop_cases))))
        return 0

    quick = args.quick
    n = args.n or (100_000 if quick else 1_000_000)
    repeats = args.repeats or (2 if quick else 5)
    loop_cases = args.loop_cases or (200 if quick else 2000)
    loop_repeats = 2 if quick else 3
    sizes = [int(s) for s in (args.memory_sizes or ("10000,100000" if quick else "100000,1000000,10000000")).split(",")]
    sweep = [] if quick else [1024, 4096, 8192, 16384, 32768, 65536, 262144, 1_000_000]
    names = [s.strip() for s in args.worksheets.split(",")]
    for name in names:
        if name not in WORKSHEETS:
            ap.error(f"--worksheets: {name!r} is not one of {', '.join(WORKSHEETS)}")
    out_path = args.out if args.out else (None if quick else RESULTS / "core.json")

    report = dict(machine=machine(args.cpu),
                  config=dict(n=n, chunk=args.chunk, repeats=repeats, loop_cases=loop_cases, loop_repeats=loop_repeats,
                              memory_sizes=sizes, quick=quick, outputs=OUTPUTS,
                              variants=dict(pim=PIM_VARIANTS, pim_fixed=PIM_FIXED_VARIANTS, colm=COLM_VARIANTS)))
    print("throughput", flush=True)
    report["throughput"] = {name: throughput(name, n, args.chunk, repeats, loop_cases, loop_repeats, sweep, args.cpu)
                            for name in names}
    print("profile", flush=True)
    report["profile"] = {name: profile(name, args.chunk, 5 if quick else 20) for name in names if name != "pim_fixed"}
    report["primitives"] = primitives(args.chunk, repeats)
    if not args.no_memory:
        print("memory", flush=True)
        report["memory"] = memory_table([x for x in names if x != "pim_fixed"], sizes, args.chunk, args.cpu)
    report["loadavg_end"] = os.getloadavg()
    if "pim" in report["throughput"]:
        pim_rows = report["throughput"]["pim"]["rows"]
        row = pim_rows[0]
        row64 = next(r for r in pim_rows if r["path"] == "batch.evaluate" and r["chunk"] == 65536)
        report["target"] = dict(pim_per_s=TARGET_PIM_PER_S, chunk=row["chunk"], pim_best_rate=row["best_rate"],
                                pim_median_rate=row["median_rate"], met=row["best_rate"] >= TARGET_PIM_PER_S,
                                pim_65536_best_rate=row64["best_rate"], pim_65536_median_rate=row64["median_rate"])
    text = markdown(report)
    report["markdown"] = text
    if out_path:
        out_path.parent.mkdir(parents=True, exist_ok=True)
        tmp = out_path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(report, indent=1) + "\n")
        tmp.replace(out_path)
        print(f"\nwrote {out_path.relative_to(ROOT) if out_path.is_relative_to(ROOT) else out_path}")
    print()
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
