"""Responsiveness benchmark of the Streamlit workbench (a script, not a test).

Measures, on this machine:

1. **Worksheet reruns on the server**, per page (COLM, PIM, Compare) and per
   diagram shown: a user changes one input and the page script reruns,
   diagrams included. Each rerun changes the input to a value it never had
   before, so no cache can answer: drag factor f1 on COLM; on PIM the
   distance d2 from the CG of vehicle 2 to C (the configuration diagram is
   cached on the geometry alone, so e would not redraw it); for Compare, which
   has no inputs of its own and reruns with whatever the two sheets hold, the
   PIM sheet's d2 as if edited there, and the COLM sheet's f1 (both panels of
   the impulse diagram change). In-process with
   ``streamlit.testing.v1.AppTest``, each page in a fresh process; two times per
   rerun: ``AppTest.run()`` (what a test sees) and the script run alone
   (``ScriptRunner._run_script``, timed by a wrapper: what the server spends;
   AppTest is made to keep compiled scripts between runs, as the server does).
   AppTest's own overhead is reported as the difference, and by a trivial
   script (one number input and one line of text). Reruns with nothing
   changed, and the first view of each diagram after switching, are timed too.
2. **How a figure is shown** (skip with ``--no-display``): one rerun of a
   minimal page that draws the configuration diagram and shows it with
   ``st.pyplot(fig)`` (Streamlit's defaults: dpi 200, ``bbox_inches="tight"``),
   ``st.pyplot`` with ``dpi``/``bbox_inches`` (deprecated in Streamlit 1.68),
   ``st.image`` of our own PNG, and ``st.image`` of a cached PNG (miss, hit).
3. **First page load** in a real browser: ``streamlit run app.py`` on a free
   port (through a wrapper that times every script run of the server), Debian's
   Chromium driven by Playwright; time from navigation to
   ``[data-testid="stApp"][data-test-script-state="notRunning"]`` with the
   results tables present (and, separately, until the diagram's image has
   loaded). *Cold*: the first load after a server start (a fresh server each
   time); *warm*: later loads in new browser contexts (new sessions) on the same
   server. Also reruns on that server driven from the browser: type a new
   value, press Enter, until the new diagram image has loaded, with the
   server's script time of each.
4. **What-ifs** outside the app's files (skip with ``--no-what-if``): the cold
   load when a launcher imports the app's modules before starting the server,
   and reruns with ``runner.postScriptGC = false``.

Writes ``benchmarks/results/app.json`` and prints markdown tables for
benchmarks/README.md. Usage::

    .venv/bin/python benchmarks/bench_app.py                  # full run, about 5 minutes
    .venv/bin/python benchmarks/bench_app.py --quick          # smoke run, writes nothing
    .venv/bin/python benchmarks/bench_app.py --root /tmp/old --no-display --no-what-if \\
        --label before --out /tmp/before.json
    .venv/bin/python benchmarks/bench_app.py --baseline /tmp/before.json

``--root`` points at another copy of the app (same venv), to measure a
baseline the same way; ``--baseline`` adds a before/after table.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.metadata as metadata
import json
import os
import platform
import runpy
import socket
import statistics
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
TARGET_RERUN_S = 0.150
TARGET_LOAD_S = 3.0

#: page -> (URL path, the input changed per rerun: (slot, case path), first value, step). Every diagram of
#: the page depends on it (the PIM configuration is cached on the geometry alone, so not on e, say).
PAGES = {
    "colm": ("", ("colm", "vehicles.0.drag_factor"), 0.55, 0.0004),
    "pim": ("pim", ("pim", "vehicles.1.impact_distance"), 2.45, 0.001),
    "compare": ("compare", ("pim", "vehicles.1.impact_distance"), 2.45, 0.001),
}
#: For Compare, also: the COLM sheet's f1 (both panels of the impulse diagram change).
COMPARE_COLM_INPUT = ("colm", "vehicles.0.drag_factor", 0.55, 0.0004)
PAGE_TITLES = {"colm": "Point mass (COLM)", "pim": "Planar impact (PIM)", "compare": "Compare COLM vs PIM"}

TRIVIAL_SCRIPT = """
import streamlit as st
x = st.number_input("x", key="x", value=1.0)
st.write(f"x = {x}")
"""


def summary(samples: list[float]) -> dict:
    """Median, p90, min, max [s] and the samples."""
    xs = sorted(samples)
    p90 = xs[min(len(xs) - 1, max(0, round(0.9 * len(xs)) - 1))] if xs else None
    return {"n": len(xs), "median": statistics.median(xs) if xs else None, "p90": p90,
            "min": xs[0] if xs else None, "max": xs[-1] if xs else None, "samples": samples}


def machine() -> dict:
    def version(name):
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return None

    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor())
    try:
        chromium = subprocess.run([CHROMIUM, "--version"], capture_output=True, text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        chromium = None
    try:
        commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, timeout=10).stdout.strip()
    except OSError:
        commit = None
    return {"nproc": os.cpu_count(), "cpu_model": cpu, "python": platform.python_version(),
            "platform": platform.platform(), "streamlit": version("streamlit"),
            "matplotlib": version("matplotlib"), "numpy": version("numpy"), "pandas": version("pandas"),
            "pillow": version("pillow"), "playwright": version("playwright"), "chromium": chromium,
            "commit": commit, "loadavg_start": list(os.getloadavg()),
            "date": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())}


# ============================================================ in-process reruns ==

def _install_script_timer() -> list[float]:
    """Wrap ScriptRunner._run_script so that every script run's wall time is appended to the list."""
    from streamlit.runtime.scriptrunner.script_runner import ScriptRunner

    times: list[float] = []
    original = ScriptRunner._run_script

    def timed(self, rerun_data):
        t0 = time.perf_counter()
        try:
            return original(self, rerun_data)
        finally:
            times.append(time.perf_counter() - t0)

    ScriptRunner._run_script = timed
    return times


def _share_script_cache() -> None:
    """Make AppTest keep compiled scripts between runs, as the server does (AppTest makes a new
    ScriptCache per run, so it parses and compiles app.py and the page again every time)."""
    import streamlit.testing.v1.app_test as app_test
    from streamlit.runtime.scriptrunner.script_cache import ScriptCache

    shared = ScriptCache()
    app_test.ScriptCache = lambda: shared


class Runner:
    """One AppTest session of the app with timed runs."""

    def __init__(self, root: Path):
        from streamlit.testing.v1 import AppTest

        _share_script_cache()

        self.script_times = _install_script_timer()
        self.at = AppTest.from_file(str(root / "app.py"), default_timeout=120)
        self.run()
        with contextlib.suppress(ImportError):          # the drawing helper (started by the first run), ready
            from workbench.plots import helper           # as on a server that has been up a second or two

            helper.shared().wait_ready(60)

    def run(self) -> tuple[float, float]:
        """(AppTest.run() time, script time) [s]; the run must not raise."""
        del self.script_times[:]
        t0 = time.perf_counter()
        self.at.run()
        total = time.perf_counter() - t0
        if self.at.exception:
            raise RuntimeError(f"the page raised: {[e.value for e in self.at.exception]}")
        return total, sum(self.script_times)

    def workspace(self):
        return self.at.session_state["workspace"]

    def widget(self, slot: str, path: str):
        """The number field bound to ``path`` of the sheet's draft (keyed ``in:{entry}:{revision}:{path}``)."""
        entry = self.workspace().entry(slot)
        return self.at.number_input(key=f"in:{entry.id}:{entry.revision}:{path}")

    def images(self) -> int:
        return len(self.at.image)


def _selector(at, page: str):
    """The diagram selector of the page (None in a version of the app that draws every diagram)."""
    for key in (f"diagram:{page}",):
        with contextlib.suppress(KeyError):
            return at.button_group(key=key)
        with contextlib.suppress(KeyError):
            return at.radio(key=key)
    return None


def worker_reruns(root: Path, page: str, n: int, warmup: int) -> dict:
    """Every measurement of one page, in this (fresh) process."""
    sys.path.insert(0, str(root))
    os.chdir(root)
    from crashcalc import case as cs

    url, (slot, path), first, step = PAGES[page]
    r = Runner(root)
    if page != "colm":
        r.at.switch_page(f"pages/{page}.py")
        r.run()
    assert r.at.title[0].value == PAGE_TITLES[page], r.at.title[0].value
    counter = iter(range(10 ** 6))

    def change(slot=slot, path=path, first=first, step=step) -> float:
        value = round(first + step * next(counter), 6)
        if page == "compare":        # no inputs on the page: a sheet's case changes underneath, through the
            r.workspace().set_value(slot, path, value)      # workspace's one writer, as the sheet's field does
        else:
            r.widget(slot, path).set_value(value)
        return value

    def changed_run(slot=slot, path=path, first=first, step=step) -> tuple[float, float]:
        value = change(slot, path, first, step)
        out = r.run()
        got = cs.get_path(r.workspace().draft(slot), path)
        if got != value:
            raise RuntimeError(f"{slot} {path} is {got}, expected {value}: the change did not reach the case")
        if not r.at.table or r.images() < 1:
            raise RuntimeError("a rerun showed no table or no diagram")
        return out

    sel = _selector(r.at, page)
    values = _option_values(r, sel, page) if sel is not None else [None]
    labels = list(sel.options) if sel is not None else ["all diagrams"]
    out = {"page": page, "input": f"{slot}: {path}", "diagram_selector": sel is not None,
           "changed": {}, "unchanged": None, "switch": None}
    for _ in range(warmup):
        changed_run()
    for k, (value, label) in enumerate(zip(values, labels)):
        if sel is not None:
            _selector(r.at, page).set_value(value)
            r.run()
        for _ in range(warmup if k else 0):
            changed_run()
        totals, scripts = [], []
        for _ in range(n):
            t, s = changed_run()
            totals.append(t)
            scripts.append(s)
        out["changed"][label] = {"apptest": summary(totals), "script": summary(scripts), "images": r.images()}
    if sel is not None:                  # back to the default diagram
        _selector(r.at, page).set_value(values[0])
        r.run()
    if page == "compare":                # a COLM input: both results change, both panels are drawn
        cslot, cpath, cfirst, cstep = COMPARE_COLM_INPUT
        for _ in range(warmup):
            changed_run(cslot, cpath, cfirst, cstep)
        totals, scripts = [], []
        for _ in range(n):
            t, s_ = changed_run(cslot, cpath, cfirst, cstep)
            totals.append(t)
            scripts.append(s_)
        out["changed"][f"{labels[0]}, the COLM sheet's f1 changed"] = {
            "apptest": summary(totals), "script": summary(scripts), "images": r.images()}
    totals, scripts = [], []
    for _ in range(n):
        t, s = r.run()
        totals.append(t)
        scripts.append(s)
    out["unchanged"] = {"apptest": summary(totals), "script": summary(scripts)}
    if sel is not None:                  # first view of each diagram after a change: a switch that must draw
        totals, scripts = [], []
        for _ in range(max(1, n // len(values))):
            change()
            r.run()
            for value in values[1:] + values[:1]:
                _selector(r.at, page).set_value(value)
                t, s = r.run()
                totals.append(t)
                scripts.append(s)
        out["switch"] = {"apptest": summary(totals), "script": summary(scripts)}
    return out


def _option_values(r: Runner, sel, page: str) -> list:
    """The selector's option values (the labels are what the widget shows)."""
    import streamlit.testing.v1.element_tree as et

    fmt = r.at.session_state[et.TESTING_KEY][sel.id]
    from workbench import diagrams    # the app's own list of diagrams

    values = list(diagrams.DIAGRAMS[page])
    labels = [fmt(v) for v in values]
    if labels != list(sel.options):
        raise RuntimeError(f"selector options {sel.options} do not match {labels}")
    return values


def worker_trivial(n: int, warmup: int) -> dict:
    """AppTest's own overhead: a script with one number input and one line of text."""
    from streamlit.testing.v1 import AppTest

    times = _install_script_timer()
    at = AppTest.from_string(TRIVIAL_SCRIPT, default_timeout=60)
    at.run()
    totals, scripts = [], []
    for k in range(warmup + n):
        at.number_input(key="x").set_value(2.0 + k)
        del times[:]
        t0 = time.perf_counter()
        at.run()
        t = time.perf_counter() - t0
        if k >= warmup:
            totals.append(t)
            scripts.append(sum(times))
    return {"apptest": summary(totals), "script": summary(scripts)}


DISPLAY_SCRIPT = """
import matplotlib
matplotlib.use("Agg")
import streamlit as st
from crashcalc import case as cs
from workbench import plots

MODE = {mode!r}
e = st.number_input("e", key="e", value=0.0, step=0.001, format="%.4f")

@st.cache_data(max_entries=16)
def cached_png(e):
    return plots.png_bytes(make(e))

def make(e):
    case = cs.load("examples/pim_example2.json")
    case["restitution"] = e
    res = cs.run(cs.prepare(case))
    return plots.configuration_figure(res, ((15.0, 6.0), (15.0, 6.0)), ("Veh 1", "Veh 2"), "US")

if MODE == "pyplot_default":
    fig = make(e)
    st.pyplot(fig)
    plots.close(fig)
elif MODE == "pyplot_kwargs":
    fig = make(e)
    st.pyplot(fig, dpi=plots.SCREEN_DPI, bbox_inches=None)
    plots.close(fig)
elif MODE == "image":
    fig = make(e)
    st.image(plots.png_bytes(fig), width="stretch")
    plots.close(fig)
elif MODE in ("image_cached_miss", "image_cached_hit"):
    st.image(cached_png(e), width="stretch")
"""


def worker_display(root: Path, n: int, warmup: int) -> dict:
    """One rerun of a page showing one diagram, by each way of showing it."""
    sys.path.insert(0, str(root))
    os.chdir(root)
    from streamlit.testing.v1 import AppTest

    times = _install_script_timer()
    out = {}
    for mode in ("pyplot_default", "pyplot_kwargs", "image", "image_cached_miss", "image_cached_hit"):
        at = AppTest.from_string(DISPLAY_SCRIPT.format(mode=mode), default_timeout=60)
        at.run()
        scripts = []
        for k in range(warmup + n):
            if mode != "image_cached_hit":
                at.number_input(key="e").set_value(round(0.001 * (k + 1), 4) + (0.5 if "cached" in mode else 0))
            del times[:]
            at.run()
            if at.exception:
                raise RuntimeError(f"{mode}: {[e.value for e in at.exception]}")
            if k >= warmup:
                scripts.append(sum(times))
        out[mode] = summary(scripts)
    return out


def in_process(args, root: Path) -> dict:
    """Run each worker in a fresh process (its own caches, fonts and imports)."""
    def child(*extra) -> dict:
        cmd = [sys.executable, str(Path(__file__).resolve()), "--root", str(root), "--reruns", str(args.reruns),
               "--warmup", str(args.warmup), *extra]
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=3600)
        if res.returncode != 0:
            raise RuntimeError(f"worker {extra} failed:\n{res.stderr[-4000:]}")
        return json.loads(res.stdout.strip().splitlines()[-1])

    out = {"trivial": child("--worker", "trivial")}
    print(f"  trivial script: AppTest {out['trivial']['apptest']['median'] * 1e3:.1f} ms median", flush=True)
    for page in PAGES:
        out[page] = child("--worker", f"reruns:{page}")
        for name, block in out[page]["changed"].items():
            print(f"  {page:8s} {name:32s} script {block['script']['median'] * 1e3:6.1f} ms median, "
                  f"p90 {block['script']['p90'] * 1e3:6.1f} ms; AppTest {block['apptest']['median'] * 1e3:6.1f} ms",
                  flush=True)
    if args.display:
        out["display"] = child("--worker", "display")
        for mode, block in out["display"].items():
            print(f"  display {mode:20s} {block['median'] * 1e3:6.1f} ms median", flush=True)
    return out


# ================================================================== browser ==

def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


#: Runs ``streamlit`` with its arguments, after wrapping ``ScriptRunner._run_script`` so that every script
#: run of the server appends one JSON line to the file $BENCH_APP_RUNLOG: "seconds" from the start of the
#: run to its end (the script done, the finished message about to be sent), "cleanup" for what Streamlit
#: does after that (widget cleanup, media files, ``gc.collect(2)`` when ``runner.postScriptGC``), "total".
SERVER_WRAPPER = """
import json, os, sys, time
from streamlit.runtime.scriptrunner.script_runner import ScriptRunner
_log, _run, _finished = os.environ["BENCH_APP_RUNLOG"], ScriptRunner._run_script, ScriptRunner._on_script_finished
def _timed_finish(self, *args, **kwargs):
    self._bench_finish = time.perf_counter()
    try:
        return _finished(self, *args, **kwargs)
    finally:
        self._bench_cleanup = time.perf_counter() - self._bench_finish
def _timed(self, rerun_data):
    t0, wall = time.perf_counter(), time.time()
    try:
        return _run(self, rerun_data)
    finally:
        t1 = time.perf_counter()
        finish = getattr(self, "_bench_finish", t1)
        with open(_log, "a") as f:
            f.write(json.dumps({"session": self._session_id, "start": wall, "seconds": finish - t0,
                                "cleanup": getattr(self, "_bench_cleanup", 0.0), "total": t1 - t0}) + "\\n")
ScriptRunner._run_script, ScriptRunner._on_script_finished = _timed, _timed_finish
if os.environ.get("BENCH_APP_LAUNCHER"):     # the run command's launcher: its imports, then its warm-up
    import importlib, runpy
    sys.path.insert(0, os.getcwd())
    _launcher = runpy.run_path(os.environ["BENCH_APP_LAUNCHER"])
    for _name in _launcher["PRELOAD"]:
        importlib.import_module(_name)
    _launcher.get("warm", lambda: None)()     # (an older serve.py has no warm-up)
from streamlit.web.cli import main
sys.argv = ["streamlit", *sys.argv[1:]]
main()
"""


class RunLog:
    """The script runs a server recorded (see :data:`SERVER_WRAPPER`), read as they come."""

    def __init__(self, path: Path):
        self.path, self.seen = path, 0
        path.write_text("")

    def new(self, wait: float = 2.0) -> list[dict]:
        """Runs recorded since the last call (waiting up to ``wait`` s for at least one)."""
        deadline = time.perf_counter() + wait
        while True:
            lines = self.path.read_text().splitlines()
            if len(lines) > self.seen or time.perf_counter() > deadline:
                break
            time.sleep(0.02)
        out = [json.loads(line) for line in lines[self.seen:]]
        self.seen = len(lines)
        return out


#: The run command's launcher: what it imports, then warms up (``warm``), before starting the server.
LAUNCHER = Path(__file__).resolve().parent.parent / "scripts" / "serve.py"
PRELOAD = ",".join(runpy.run_path(str(LAUNCHER))["PRELOAD"])


@contextlib.contextmanager
def server(root: Path, log: Path, extra_args=(), launcher: bool = False):
    """``streamlit run app.py`` on a free port, its script runs timed (:data:`SERVER_WRAPPER`), with
    ``launcher`` as scripts/serve.py starts it (its imports and warm-up first); yields (base URL, seconds
    until /_stcore/health answered, :class:`RunLog`)."""
    port = free_port()
    cmd = [sys.executable, "-c", SERVER_WRAPPER, "run", "app.py", "--server.headless", "true",
           "--server.address", "127.0.0.1", "--server.port", str(port), "--browser.gatherUsageStats", "false",
           *extra_args]
    runs = RunLog(log.with_suffix(".runs.jsonl"))
    with open(log, "ab") as out:
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, cwd=root, stdout=out, stderr=subprocess.STDOUT,
                                env={**os.environ, "BENCH_APP_RUNLOG": str(runs.path),
                                     "BENCH_APP_LAUNCHER": str(root / "scripts" / "serve.py") if launcher else ""})
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.perf_counter() + 90
        while True:
            if proc.poll() is not None:
                raise RuntimeError(f"streamlit exited with {proc.returncode}; see {log}")
            try:
                with urllib.request.urlopen(base + "/_stcore/health", timeout=2) as resp:
                    if resp.read().strip() == b"ok":
                        break
            except OSError:
                pass
            if time.perf_counter() > deadline:
                raise RuntimeError(f"streamlit did not answer on {base} within 90 s; see {log}")
            time.sleep(0.05)
        yield base, time.perf_counter() - t0, runs
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=15)


#: In the page: performance.now() [ms since navigation started] once the script is done and the tables are
#: shown (and, with images=True, every diagram image has loaded); false until then.
READY_JS = """([tables, images]) => {
  const app = document.querySelector('[data-testid="stApp"]');
  if (!app || app.getAttribute('data-test-script-state') !== 'notRunning') return false;
  if (document.querySelectorAll('[data-testid="stTable"]').length < tables) return false;
  if (images) {
    const imgs = [...document.querySelectorAll('[data-testid="stImage"] img, [data-testid="stFullScreenFrame"] img')];
    if (!imgs.length || !imgs.every(i => i.complete && i.naturalWidth > 0)) return false;
  }
  return performance.now();
}"""

#: Tables each page shows with the default example (the check that the results are there).
MIN_TABLES = {"colm": 4, "pim": 6, "compare": 1}


NAV_JS = """() => { const n = performance.getEntriesByType('navigation')[0];
  return n ? [n.responseEnd, n.domContentLoadedEventEnd, n.loadEventEnd] : null; }"""


def load_once(browser, url: str, page_name: str, runs: RunLog, ctx=None) -> dict:
    """One navigation in a new tab (a new session), in a new browser context (empty HTTP cache) unless
    ``ctx`` is given: times to ready and to images loaded, and the navigation timing [s]."""
    own = ctx is None
    ctx = ctx or browser.new_context(viewport={"width": 1500, "height": 1100})
    try:
        page = ctx.new_page()
        t0 = time.perf_counter()
        page.goto(url, wait_until="commit", timeout=120_000)
        ready = page.wait_for_function(READY_JS, arg=[MIN_TABLES[page_name], False], timeout=120_000,
                                       polling=20).json_value()
        wall_ready = time.perf_counter() - t0
        shown = page.wait_for_function(READY_JS, arg=[MIN_TABLES[page_name], True], timeout=120_000,
                                       polling=20).json_value()
        nav = page.evaluate(NAV_JS) or [None] * 3
        page.close()
        return {"ready": ready / 1e3, "images": shown / 1e3, "wall_ready": wall_ready,
                "html": nav[0] and nav[0] / 1e3, "dom_content_loaded": nav[1] and nav[1] / 1e3,
                "load_event": nav[2] and nav[2] / 1e3, "server_script": sum(r["seconds"] for r in runs.new())}
    finally:
        if own:
            ctx.close()


CHANGE_JS = """([old]) => {
  const app = document.querySelector('[data-testid="stApp"]');
  if (!app || app.getAttribute('data-test-script-state') !== 'notRunning') return false;
  const text = [...document.querySelectorAll('[data-testid="stTable"]')].map(t => t.innerText).join("|");
  if (text === old) return false;
  const imgs = [...document.querySelectorAll('[data-testid="stImage"] img, [data-testid="stFullScreenFrame"] img')];
  return imgs.length > 0 && imgs.every(i => i.complete && i.naturalWidth > 0);
}"""

TABLES_TEXT_JS = """() => [...document.querySelectorAll('[data-testid="stTable"]')].map(t => t.innerText).join("|")"""

#: page -> (label of the input changed by the browser rerun, which of the inputs with that label, first value, step)
BROWSER_INPUT = {"colm": ("Drag factor f", 0, 0.58, 0.0004), "pim": ("Distance d to C", 1, 2.35, 0.01)}


def browser_reruns(browser, url: str, page_name: str, n: int, runs: RunLog) -> dict:
    """Type a new value into one input, press Enter; time until the new diagram image has loaded, and the
    server's script run of each of these reruns [s]."""
    label, nth, first, step = BROWSER_INPUT[page_name]
    ctx = browser.new_context(viewport={"width": 1500, "height": 1100})
    try:
        page = ctx.new_page()
        page.goto(url, wait_until="commit", timeout=120_000)
        page.wait_for_function(READY_JS, arg=[MIN_TABLES[page_name], True], timeout=120_000, polling=20)
        runs.new(wait=0.5)
        box = page.locator(f'[data-testid="stNumberInput"] input[aria-label^="{label}"]').nth(nth)
        times, scripts, cleanups = [], [], []
        for k in range(n + 2):
            old = page.evaluate(TABLES_TEXT_JS)
            box.fill(f"{first + step * k:.4f}")
            t0 = time.perf_counter()
            box.press("Enter")
            page.wait_for_function(CHANGE_JS, arg=[old], timeout=60_000, polling=10)
            done = runs.new()
            if k >= 2:
                times.append(time.perf_counter() - t0)
                scripts.append(sum(r["seconds"] for r in done))
                cleanups.append(sum(r["cleanup"] for r in done))
        return {"end_to_end": summary(times), "server_script": summary(scripts), "cleanup": summary(cleanups)}
    finally:
        ctx.close()


KEYS = ("ready", "images", "wall_ready", "html", "dom_content_loaded", "load_event", "server_script")


def in_browser(args, root: Path) -> dict:
    from playwright.sync_api import sync_playwright

    log = Path("/tmp") / f"bench_app_streamlit_{os.getpid()}.log"
    out = {"cold": {}, "warm": {}, "warm_cached": {}, "server_start": [], "rerun": {}, "log": str(log)}
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
        try:
            warm_page = browser.new_context().new_page()      # the browser itself is warm before any timing
            warm_page.goto("about:blank")
            for name in PAGES:
                colds = []
                for _ in range(args.colds):
                    with server(root, log, launcher=True) as (base, started, runs):
                        out["server_start"].append(started)
                        colds.append(load_once(browser, f"{base}/{PAGES[name][0]}", name, runs))
                out["cold"][name] = {k: summary([c[k] for c in colds]) for k in KEYS}
                print(f"  cold  {name:8s} ready {out['cold'][name]['ready']['median']:.2f} s median "
                      f"(server script {out['cold'][name]['server_script']['median']:.2f} s)", flush=True)
            with server(root, log, launcher=True) as (base, started, runs):
                out["server_start"].append(started)
                for name in PAGES:                               # the server's first sessions: not timed
                    load_once(browser, f"{base}/{PAGES[name][0]}", name, runs)
                for name in PAGES:
                    warms = [load_once(browser, f"{base}/{PAGES[name][0]}", name, runs) for _ in range(args.loads)]
                    out["warm"][name] = {k: summary([w[k] for w in warms]) for k in KEYS}
                    ctx = browser.new_context(viewport={"width": 1500, "height": 1100})
                    try:
                        load_once(browser, f"{base}/{PAGES[name][0]}", name, runs, ctx)    # fills the HTTP cache
                        cached = [load_once(browser, f"{base}/{PAGES[name][0]}", name, runs, ctx)
                                  for _ in range(args.loads)]
                    finally:
                        ctx.close()
                    out["warm_cached"][name] = {k: summary([w[k] for w in cached]) for k in KEYS}
                    print(f"  warm  {name:8s} ready {out['warm'][name]['ready']['median']:.2f} s median; "
                          f"browser cache warm {out['warm_cached'][name]['ready']['median']:.2f} s", flush=True)
                for name in BROWSER_INPUT:
                    out["rerun"][name] = browser_reruns(browser, f"{base}/{PAGES[name][0]}", name,
                                                        args.browser_reruns, runs)
                    b = out["rerun"][name]
                    print(f"  rerun {name:8s} server script {b['server_script']['median'] * 1e3:.0f} ms median, "
                          f"end to end {b['end_to_end']['median'] * 1e3:.0f} ms (browser)", flush=True)
            if args.what_if:
                out["what_if"] = what_if(args, root, browser, log)
        finally:
            browser.close()
    out["server_start"] = summary(out["server_start"])
    return out


def what_if(args, root: Path, browser, log: Path) -> dict:
    """Two other ways of starting the server, measured the same way: plain ``streamlit run app.py`` (no
    launcher importing the app's modules first: cold load), and ``runner.postScriptGC = false``
    (Streamlit's gc.collect(2) after every script run; reruns in the browser)."""
    out = {"preload_modules": PRELOAD, "cold_plain": {}, "rerun_no_post_gc": {}}
    for name in PAGES:
        colds = []
        for _ in range(args.colds):
            with server(root, log) as (base, started, runs):
                colds.append(load_once(browser, f"{base}/{PAGES[name][0]}", name, runs))
        out["cold_plain"][name] = {k: summary([c[k] for c in colds]) for k in KEYS}
        print(f"  what-if cold {name:8s} plain streamlit run: ready "
              f"{out['cold_plain'][name]['ready']['median']:.2f} s median", flush=True)
    with server(root, log, extra_args=("--runner.postScriptGC", "false"), launcher=True) as (base, started, runs):
        load_once(browser, base + "/", "colm", runs)
        for name in BROWSER_INPUT:
            out["rerun_no_post_gc"][name] = browser_reruns(browser, f"{base}/{PAGES[name][0]}", name,
                                                           args.browser_reruns, runs)
            b = out["rerun_no_post_gc"][name]
            print(f"  what-if rerun {name:8s} without postScriptGC: server script "
                  f"{b['server_script']['median'] * 1e3:.0f} ms, end to end {b['end_to_end']['median'] * 1e3:.0f} ms",
                  flush=True)
    return out


# ================================================================= markdown ==

def ms(x) -> str:
    return "n/a" if x is None else f"{x * 1e3:.0f}"


def comparison(before: dict, after: dict) -> list[str]:
    """Markdown rows: per page, the rerun and load figures of two runs of this script."""
    def rerun(r, page, which):
        blocks = r.get("in_process", {}).get(page, {}).get("changed", {})
        if not blocks:
            return "n/a"
        if which == "first":
            b = next(iter(blocks.values()))["script"]
        else:
            b = max((v["script"] for v in blocks.values()), key=lambda x: x["median"])
        return f"{ms(b['median'])} / {ms(b['p90'])}"

    def load(r, page, kind):
        b = r.get("browser", {}).get(kind, {}).get(page, {}).get("ready")
        return "n/a" if not b else f"{b['median']:.2f}"

    out = [f"**Before and after** ({before['label']} against {after['label']}; rerun = script run after one "
           "changed input, median / p90 [ms]; first load = tables shown, median [s]; the two runs one after "
           "the other, not interleaved):", "",
           "| page | rerun before | rerun after, default diagram | rerun after, slowest diagram | "
           "cold load before | cold load after | warm load before | warm load after |",
           "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for page in PAGES:
        out.append(f"| {PAGE_TITLES[page]} | {rerun(before, page, 'first')} | {rerun(after, page, 'first')} | "
                   f"{rerun(after, page, 'max')} | {load(before, page, 'cold')} | {load(after, page, 'cold')} | "
                   f"{load(before, page, 'warm')} | {load(after, page, 'warm')} |")
    return out


def markdown(res: dict) -> str:
    m = res["machine"]
    lines = [f"Machine: {m['nproc']} cores ({m['cpu_model']}), Python {m['python']}, Streamlit {m['streamlit']}, "
             f"matplotlib {m['matplotlib']}, numpy {m['numpy']}, pandas {m['pandas']}, {m['chromium']} with "
             f"Playwright {m['playwright']}; load average {m['loadavg_start'][0]:.1f} at the start, "
             f"{res['loadavg_end'][0]:.1f} at the end; commit {m['commit']} ({res['label']}), {m['date']}.", ""]
    if res.get("baseline"):
        lines += comparison(res["baseline"], res) + [""]
    ip = res.get("in_process")
    if ip:
        lines += ["**Reruns after one changed input** (server side, in-process; "
                  f"{ip['colm']['changed'][next(iter(ip['colm']['changed']))]['script']['n']} reruns each; "
                  "script = the page script's run, AppTest = `AppTest.run()`) [ms]:", "",
                  "| page | diagram shown | script median | script p90 | AppTest median | AppTest p90 |",
                  "|---|---|---:|---:|---:|---:|"]
        for page in PAGES:
            for name, b in ip[page]["changed"].items():
                lines.append(f"| {PAGE_TITLES[page]} | {name} | {ms(b['script']['median'])} | "
                             f"{ms(b['script']['p90'])} | {ms(b['apptest']['median'])} | {ms(b['apptest']['p90'])} |")
        lines += ["", "| page | rerun, nothing changed: script median / p90 | switch to another diagram "
                      "(drawn): script median / p90 |", "|---|---:|---:|"]
        for page in PAGES:
            u, s = ip[page]["unchanged"]["script"], (ip[page].get("switch") or {}).get("script")
            sw = f"{ms(s['median'])} / {ms(s['p90'])}" if s else "n/a"
            lines.append(f"| {PAGE_TITLES[page]} | {ms(u['median'])} / {ms(u['p90'])} | {sw} |")
        t = ip["trivial"]
        lines += ["", f"AppTest overhead: a trivial script (one number input, one line) takes "
                      f"{ms(t['apptest']['median'])} ms per `AppTest.run()` (script {ms(t['script']['median'])} ms)."]
        if "display" in ip:
            d = ip["display"]
            lines += ["", "**One diagram shown by each way** (script run of a minimal page, median [ms]):", "",
                      "| `st.pyplot(fig)` (dpi 200, tight) | `st.pyplot(fig, dpi=100, bbox_inches=None)` "
                      "(deprecated) | `st.image(png)` | `st.image(cached png)`, miss | hit |",
                      "|---:|---:|---:|---:|---:|",
                      f"| {ms(d['pyplot_default']['median'])} | {ms(d['pyplot_kwargs']['median'])} | "
                      f"{ms(d['image']['median'])} | {ms(d['image_cached_miss']['median'])} | "
                      f"{ms(d['image_cached_hit']['median'])} |"]
    br = res.get("browser")
    if br:
        lines += ["", f"**First page load in Chromium** [s] (the server started by `scripts/serve.py`, the README's "
                      f"run command; cold: first load after a server start, "
                      f"{br['cold']['colm']['ready']['n']} server starts per page; warm: a new session on a "
                      f"running server, {br['warm']['colm']['ready']['n']} loads; median (max)):", "",
                  "| page | cold: tables shown | cold: diagram loaded | warm: tables shown | warm: diagram loaded "
                  "| warm, browser cache warm: tables / diagram |",
                  "|---|---:|---:|---:|---:|---:|"]
        for page in PAGES:
            c, w, wc = br["cold"][page], br["warm"][page], br.get("warm_cached", {}).get(page)
            cached = (f"{wc['ready']['median']:.2f} / {wc['images']['median']:.2f}" if wc else "n/a")
            lines.append(f"| {PAGE_TITLES[page]} | {c['ready']['median']:.2f} ({c['ready']['max']:.2f}) | "
                         f"{c['images']['median']:.2f} ({c['images']['max']:.2f}) | "
                         f"{w['ready']['median']:.2f} ({w['ready']['max']:.2f}) | "
                         f"{w['images']['median']:.2f} ({w['images']['max']:.2f}) | {cached} |")
        srv = "; ".join(f"{PAGE_TITLES[p]} {br['cold'][p]['server_script']['median']:.2f} s cold, "
                        f"{br['warm'][p]['server_script']['median'] * 1e3:.0f} ms warm" for p in PAGES)
        lines += ["", f"Of which the server's script run: {srv}."]
        dcl = "; ".join(f"{PAGE_TITLES[p]} {br['warm'][p]['dom_content_loaded']['median']:.2f} s"
                        for p in PAGES if br["warm"][p].get("dom_content_loaded", {}).get("median") is not None)
        if dcl:
            lines += ["", f"Of a warm load, the HTML and the JavaScript bundle alone (DOMContentLoaded, new browser "
                          f"context): {dcl}."]
        lines += ["", f"Server start (process start to `/_stcore/health`): {br['server_start']['median']:.1f} s median."]
        if br.get("rerun"):
            lines += ["", f"**Reruns on the real server, driven from the browser** ({br['rerun']['colm']['server_script']['n']} "
                          "each, default diagram; server script = the page script's run in `streamlit run`, "
                          "end to end = from Enter in the input until the new diagram has loaded) [ms]:", "",
                      "| page | input | server script median | p90 | then Streamlit's cleanup (gc) median | "
                      "end to end median | p90 |", "|---|---|---:|---:|---:|---:|---:|"]
            for p, b in br["rerun"].items():
                lines.append(f"| {PAGE_TITLES[p]} | {BROWSER_INPUT[p][0]} | {ms(b['server_script']['median'])} | "
                             f"{ms(b['server_script']['p90'])} | {ms(b['cleanup']['median'])} | "
                             f"{ms(b['end_to_end']['median'])} | {ms(b['end_to_end']['p90'])} |")
    wi = (br or {}).get("what_if")
    if wi:
        cold = "; ".join(f"{PAGE_TITLES[p]} {wi['cold_plain'][p]['ready']['median']:.2f} s (server script "
                         f"{wi['cold_plain'][p]['server_script']['median']:.2f} s)" for p in PAGES)
        lines += ["", "**Without the run command's launcher, and a what-if** (same measurements):", "",
                  f"- Cold first load with plain `streamlit run app.py` (no launcher importing "
                  f"`{wi['preload_modules']}` before the server starts): {cold}."]
        for p, b in wi["rerun_no_post_gc"].items():
            base = br["rerun"][p]
            lines.append(f"- {PAGE_TITLES[p]} rerun with `runner.postScriptGC = false`: end to end "
                         f"{ms(b['end_to_end']['median'])} ms median (p90 {ms(b['end_to_end']['p90'])}) against "
                         f"{ms(base['end_to_end']['median'])} ms; server script {ms(b['server_script']['median'])} "
                         f"against {ms(base['server_script']['median'])} ms.")
    return "\n".join(lines)


# ===================================================================== main ==

def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", type=Path, default=ROOT, help="the app's directory (default: this repository)")
    ap.add_argument("--reruns", type=int, default=30, help="timed reruns per page and diagram (default 30)")
    ap.add_argument("--warmup", type=int, default=3, help="untimed reruns before timing (default 3)")
    ap.add_argument("--colds", type=int, default=3, help="server starts per page for the cold load (default 3)")
    ap.add_argument("--loads", type=int, default=5, help="warm loads per page (default 5)")
    ap.add_argument("--browser-reruns", type=int, default=10, help="end-to-end reruns in the browser (default 10)")
    ap.add_argument("--no-browser", action="store_true", help="skip the browser measurements")
    ap.add_argument("--no-in-process", action="store_true", help="skip the in-process (AppTest) measurements")
    ap.add_argument("--no-what-if", dest="what_if", action="store_false",
                    help="skip the what-ifs (modules preloaded by a launcher; runner.postScriptGC = false)")
    ap.add_argument("--no-display", dest="display", action="store_false", help="skip the st.pyplot/st.image comparison")
    ap.add_argument("--quick", action="store_true", help="smoke run: few repeats, nothing written")
    ap.add_argument("--label", default="after", help="name of this version in the JSON (default 'after')")
    ap.add_argument("--out", type=Path, default=RESULTS / "app.json")
    ap.add_argument("--baseline", type=Path, help="JSON of an earlier run (another --root) to compare with")
    ap.add_argument("--remake", action="store_true",
                    help="measure nothing: read --out, attach --baseline, print and write its markdown again")
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    args = ap.parse_args()
    root = args.root.resolve()

    if args.worker:
        if args.worker == "trivial":
            res = worker_trivial(args.reruns, args.warmup)
        elif args.worker == "display":
            res = worker_display(root, args.reruns, args.warmup)
        elif args.worker.startswith("reruns:"):
            res = worker_reruns(root, args.worker.split(":", 1)[1], args.reruns, args.warmup)
        else:
            raise SystemExit(f"unknown worker {args.worker!r}")
        print(json.dumps(res))
        return

    if args.remake:
        res = json.loads(args.out.read_text())
        if args.baseline:
            res["baseline"] = {k: v for k, v in json.loads(args.baseline.read_text()).items() if k != "markdown"}
        res["markdown"] = markdown(res)
        print(res["markdown"])
        args.out.write_text(json.dumps(res, indent=1) + "\n")
        return

    if args.quick:
        args.reruns, args.warmup, args.colds, args.loads, args.browser_reruns = 5, 1, 1, 2, 3
    res = {"label": args.label, "root": str(root), "machine": machine(),
           "config": {k: getattr(args, k) for k in ("reruns", "warmup", "colds", "loads", "browser_reruns")},
           "targets": {"rerun_median_s": TARGET_RERUN_S, "first_load_s": TARGET_LOAD_S}}
    if not args.no_in_process:
        print("in-process reruns (AppTest):", flush=True)
        res["in_process"] = in_process(args, root)
    if not args.no_browser:
        print("browser (streamlit run + Chromium):", flush=True)
        res["browser"] = in_browser(args, root)
    res["loadavg_end"] = list(os.getloadavg())
    if args.baseline:
        res["baseline"] = {k: v for k, v in json.loads(args.baseline.read_text()).items() if k != "markdown"}
    res["markdown"] = markdown(res)
    print()
    print(res["markdown"])
    if not args.quick:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(res, indent=1) + "\n")
        print(f"\nwrote {args.out}")


if __name__ == "__main__":
    main()
