"""Load benchmark of the Streamlit workbench: N concurrent sessions over Streamlit's websocket (a script, not a test).

Each simulated user is one websocket session on ``/_stcore/stream``, speaking
the protocol Streamlit's own frontend speaks (``BackMsg`` / ``ForwardMsg``
protobufs from ``streamlit.proto``), without a browser: on this 2-core
machine 20 Chromium tabs would take the CPU the server is being measured on.
A session's **first load** is what the server does for a new visitor: the
page's HTML (``GET /``), the websocket, the first script run (until
``script_finished``) and the diagram's PNG (``GET /media/...``). The browser's
own work (parsing the JavaScript bundle, rendering) is not in it:
benchmarks/bench_app.py measures that in Chromium (about 0.7-0.8 s of a load).
A **rerun** is one edited number field: a ``rerun_script`` message carrying
that widget's new value (as the frontend sends on Enter), timed until
``script_finished``, then the new diagram's PNG fetched. Every value is one the
field never had, so no cache answers the solve or the diagram.

The sessions arrive spread over ``--ramp`` seconds, then each edits its field
every ``--think`` seconds (uniform between the two bounds): a class working on
the same example. Sessions alternate between the COLM sheet (drag factor f1)
and the PIM sheet (distance d2 to C). Server memory (VmRSS of the server
process(es), from /proc) is sampled every 0.5 s.

**The attack** (``--attack``, issue 15): meanwhile one visitor's two tabs run the
largest Monte Carlo runs the Uncertainty page allows, again and again with a new
seed each time, as a browser does (Run, then the job panel's fragment rerun at
the interval the server gives until the results show): a reconstruction at
``CRASHCALC_MAX_SAMPLES_RECONSTRUCTION`` and a forward run at
``CRASHCALC_MAX_SAMPLES``, read from the same environment as the server's. The
attack starts ``--attack-lead`` s before the class, whose reruns are measured as
above; when the class has left, the attacker's tabs close while one of their jobs
runs, and the CPU of the server's process tree (the server, its job workers and
their fork server, the drawing helper) is sampled every 0.5 s for ``--after`` s.
Goal: rerun p95 <= 1 s with 10 sessions, and the tree under 10 % of a core within
10 s of the close.

Usage::

    .venv/bin/python benchmarks/bench_load.py                       # 20 sessions, 60 s of reruns
    .venv/bin/python benchmarks/bench_load.py --attack --sessions 10 --out benchmarks/results/load_attack.json
    .venv/bin/python benchmarks/bench_load.py --sessions 1 --duration 30
    .venv/bin/python benchmarks/bench_load.py --reruns 1000 --sessions 20   # memory over 1,000 reruns
    .venv/bin/python benchmarks/bench_load.py --url http://127.0.0.1:8080 --pids 123,124   # a running server

With no ``--url`` it starts ``scripts/serve.py`` (the README's run command) on
a free port and stops it at the end. Writes ``benchmarks/results/load.json``
(or ``--out``) and prints a markdown summary.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import random
import re
import socket
import statistics
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
#: page url_path -> (case path edited, first value, step per edit)
EDITS = {"colm": ("vehicles.0.drag_factor", 0.55, 0.0005), "pim": ("vehicles.1.impact_distance", 2.45, 0.002)}
TARGETS = {"rerun_p95_s": 1.0, "first_load_p95_s": 4.0}


def pct(xs: list[float], q: float) -> float | None:
    """The q-quantile (nearest rank) of xs."""
    if not xs:
        return None
    s = sorted(xs)
    return s[min(len(s) - 1, max(0, int(round(q * len(s) + 0.5)) - 1))]


def summary(xs: list[float]) -> dict:
    return {"n": len(xs), "median": statistics.median(xs) if xs else None, "p95": pct(xs, 0.95),
            "max": max(xs) if xs else None, "min": min(xs) if xs else None}


def rss_mb(pids: list[int]) -> float:
    total = 0
    for pid in pids:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                total += int(line.split()[1])
    return total / 1024


def cpu_s(pids: list[int]) -> float:
    """User + system CPU time of the processes [s]."""
    tick = os.sysconf("SC_CLK_TCK")
    total = 0
    for pid in pids:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        total += int(fields[11]) + int(fields[12])
    return total / tick


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(port: int, log: Path, root: Path = ROOT) -> subprocess.Popen:
    cmd = [sys.executable, str(root / "scripts" / "serve.py"), "--server.headless", "true",
           "--server.address", "127.0.0.1", "--server.port", str(port), "--browser.gatherUsageStats", "false"]
    proc = subprocess.Popen(cmd, cwd=root, stdout=open(log, "ab"), stderr=subprocess.STDOUT)
    deadline = time.time() + 90
    while time.time() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"the server exited with {proc.returncode}; see {log}")
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/_stcore/health", timeout=2) as r:
                if r.read().strip() == b"ok":
                    return proc
        except OSError:
            time.sleep(0.1)
    proc.kill()
    raise RuntimeError("the server did not start within 90 s")


def http_get(url: str, headers: dict | None = None) -> tuple[bytes, list[str]]:
    """The body and the Set-Cookie headers of a GET."""
    req = urllib.request.Request(url, headers=headers or {})
    with urllib.request.urlopen(req, timeout=120) as r:
        return r.read(), r.headers.get_all("Set-Cookie") or []


class Session:
    """One simulated user on one page (see the module docstring)."""

    #: Whether a run must show a diagram and an edit must change the results tables (the worksheet pages).
    checks = True

    def __init__(self, base: str, page: str, index: int):
        self.base, self.page, self.index = base, page, index
        self.ws, self.page_hash, self.cookies = None, "", {}
        self.ids: dict[str, str] = {}           # case path -> widget id of its number field
        self.ints: set[str] = set()             # number fields of whole numbers (sent as int_value)
        self.buttons: dict[str, str] = {}       # button key -> widget id
        self.images: list[str] = []
        self.tables = b""                       # the results tables of the last run (their serialized protos)
        self.progress: list[str] = []           # the progress bars' texts of the last run
        self.alerts: list[str] = []             # the alerts' texts of the last run
        self.fragments: dict[str, float] = {}   # fragment id -> seconds between its reruns (st.fragment(run_every))
        self.errors: list[str] = []

    @property
    def cookie(self) -> str:
        return "; ".join(f"{k}={v}" for k, v in self.cookies.items())

    async def _get(self, path: str) -> bytes:
        headers = {"Cookie": self.cookie} if self.cookies else {}
        body, set_cookies = await asyncio.to_thread(http_get, self.base + path, headers)
        for c in set_cookies:                  # a proxy's sticky-session cookie, Streamlit's XSRF cookie
            name, _, value = c.split(";", 1)[0].partition("=")
            if value:
                self.cookies[name.strip()] = value.strip()
        return body

    async def _run(self, widget_states=(), fragment_id: str = "") -> None:
        """Send one rerun_script (of the fragment ``fragment_id``, if given) and read the ForwardMsgs until the
        run finishes. ``widget_states``: (widget id, value) pairs; True presses a button."""
        from streamlit.proto.BackMsg_pb2 import BackMsg
        from streamlit.proto.ForwardMsg_pb2 import ForwardMsg

        msg = BackMsg()
        cs = msg.rerun_script
        cs.query_string, cs.page_script_hash = "", self.page_hash
        if not self.page_hash:                # the default page (COLM) is the app's root address
            cs.page_name = "" if self.page == "colm" else self.page
        if fragment_id:
            cs.fragment_id, cs.is_auto_rerun = fragment_id, True
        cs.widget_states.SetInParent()
        for wid, value in widget_states:
            w = cs.widget_states.widgets.add()
            w.id = wid
            if value is True:
                w.trigger_value = True
            elif wid in self.ints:
                w.int_value = int(value)
            else:
                w.double_value = value
        await self.ws.send(msg.SerializeToString())
        images, tables, progress, alerts = [], [], [], []
        full = not fragment_id                # a fragment's run may end in a full one (st.rerun)
        while True:
            fwd = ForwardMsg()
            fwd.ParseFromString(await self.ws.recv())
            kind = fwd.WhichOneof("type")
            if kind == "navigation":
                self.page_hash = fwd.navigation.page_script_hash
            elif kind == "new_session" and not fwd.metadata.run.fragment_ids:
                self.fragments, full = {}, True   # a full run: the fragments it shows register again
            elif kind == "stop_auto_rerun":
                for fragment in fwd.stop_auto_rerun.fragment_ids:
                    self.fragments.pop(fragment, None)
            elif kind == "auto_rerun":
                self.fragments[fwd.auto_rerun.fragment_id] = fwd.auto_rerun.interval
            elif kind == "delta" and fwd.delta.WhichOneof("type") == "new_element":
                el = fwd.delta.new_element
                what = el.WhichOneof("type")
                if what == "number_input":
                    m = re.search(r"-in:[^:]+:\d+:(.+)$", el.number_input.id)
                    if m:
                        self.ids[m.group(1)] = el.number_input.id
                        if el.number_input.data_type == el.number_input.INT:
                            self.ints.add(el.number_input.id)
                elif what == "button":
                    self.buttons[el.button.id.split("-", 2)[-1]] = el.button.id      # $$ID-hash-key
                elif what == "progress":
                    progress.append(el.progress.text)
                elif what == "alert":
                    alerts.append(el.alert.body)
                elif what == "imgs":
                    images += [i.url for i in el.imgs.imgs]
                elif what == "table":
                    tables.append(el.table.SerializeToString())
                elif what == "exception":
                    self.errors.append(el.exception.message)
            elif kind == "script_finished":
                if fwd.script_finished == ForwardMsg.FINISHED_EARLY_FOR_RERUN:     # a rerun follows at once
                    images, tables, progress, alerts = [], [], [], []
                    continue
                if fwd.script_finished not in (ForwardMsg.FINISHED_SUCCESSFULLY,
                                               ForwardMsg.FINISHED_FRAGMENT_RUN_SUCCESSFULLY):
                    self.errors.append(f"script_finished {fwd.script_finished}")
                break
        self.progress, self.alerts = progress, alerts
        if not full:                          # a fragment's own run: the rest of the page is as it was
            return
        if self.checks and widget_states and b"".join(tables) == self.tables:
            self.errors.append("an edit left the results tables as they were")
        self.images, self.tables = images, b"".join(tables)
        if self.checks and not images:
            self.errors.append("a run showed no diagram")

    async def _fetch_images(self) -> None:
        for url in self.images:
            await self._get(url if url.startswith("/") else "/" + url)

    async def load(self) -> float:
        """First load [s]: HTML, websocket, first script run, the diagram's PNG."""
        from websockets.asyncio.client import connect

        t0 = time.perf_counter()
        await self._get("/" + ("" if self.page == "colm" else self.page))
        ws_url = self.base.replace("http", "ws", 1) + "/_stcore/stream"
        headers = {"Cookie": self.cookie} if self.cookies else None
        self.ws = await connect(ws_url, subprotocols=["streamlit"], max_size=None, compression=None,
                                additional_headers=headers, open_timeout=120, ping_interval=None)
        await self._run()
        await self._fetch_images()
        return time.perf_counter() - t0

    async def rerun(self, value: float) -> float:
        """One edit of the session's field [s], until the run finished and the new PNG arrived."""
        path = EDITS[self.page][0]
        t0 = time.perf_counter()
        await self._run([(self.ids[path], value)])
        await self._fetch_images()
        return time.perf_counter() - t0

    async def close(self) -> None:
        if self.ws is not None:
            await self.ws.close()


#: The attacking visitor's two tabs: the Uncertainty page's example each runs, and whether it is a
#: reconstruction (capped at CRASHCALC_MAX_SAMPLES_RECONSTRUCTION) or a forward run (CRASHCALC_MAX_SAMPLES).
ATTACK = {"reconstruction": ("Example 2 reconstructed, evidence uncertain", True),
          "forward": ("Example 1 continued, drag factors uncertain", False)}
#: The attack's goal: after the attacker's tabs close, the server's process tree under 10 % of a core within 10 s.
IDLE_CPU, IDLE_WITHIN_S = 0.10, 10.0


class Attacker(Session):
    """One tab of a visitor who runs the largest Monte Carlo the Uncertainty page allows, again and again
    (a new seed each time), as a browser does: Run, then the job panel's fragment rerun at the interval the
    server gave (``st.fragment(run_every=...)``) until the job ends and the page shows its results."""

    checks = False

    def __init__(self, base: str, kind: str, index: int, n: int):
        super().__init__(base, "uncertainty", index)
        self.kind, self.n = kind, n
        self.runs: list[dict] = []

    async def setup(self) -> None:
        await self.load()
        await self._run([(self.buttons[f"preset:uncertainty:{ATTACK[self.kind][0]}"], True)])
        await self._run([(self.ids["uncertainty.n"], self.n)])

    async def one(self, seed: int, stop: asyncio.Event) -> None:
        """One run: a new seed, Run, the panel's refreshes until the job ends (or ``stop``)."""
        await self._run([(self.ids["uncertainty.seed"], seed)])
        t0 = time.perf_counter()
        await self._run([(self.buttons["montecarlo_run"], True)])
        waited = False
        while self.fragments and not stop.is_set():
            waited |= any(t.startswith("Waiting for a free worker") for t in self.progress)
            fragment, every = next(iter(self.fragments.items()))
            await asyncio.sleep(every)
            await self._run(fragment_id=fragment)
        if stop.is_set():
            return
        outcome = "results" if self.tables else "; ".join(self.alerts) or "nothing shown"
        self.runs.append({"seconds": time.perf_counter() - t0, "waited_in_queue": waited, "outcome": outcome})


def tree_cpu(root: int) -> dict[int, float]:
    """User + system CPU time [s] of ``root`` and of every process descended from it (the job workers, their
    fork server, the drawing helper), by pid."""
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    out, todo = {}, [root]
    while todo:
        pid = todo.pop()
        try:
            out[pid] = cpu_s([pid])
        except OSError:
            continue
        todo += children.get(pid, [])
    return out


def cpu_fraction(before: dict[int, float], after: dict[int, float], seconds: float) -> float:
    """Cores used between two :func:`tree_cpu` samples (processes in both) [-]."""
    return sum(max(0.0, after[p] - before[p]) for p in after if p in before) / seconds


async def drive_attack(args, base: str, server_pid: int) -> dict:
    """The attack scenario: two attacker tabs running the page's largest Monte Carlo runs throughout, the
    class (``args.sessions`` editing sessions) measured as :func:`drive` measures them; then the class
    leaves, the attacker's tabs close while a job runs, and the process tree's CPU is sampled every 0.5 s."""
    sys.path.insert(0, str(ROOT))
    from workbench.jobs.settings import Settings

    settings = Settings.from_env()                 # the server's caps (the same environment; --root: this copy's)
    sizes = {kind: settings.sample_cap(recon) for kind, (_, recon) in ATTACK.items()}
    if args.attack_n:                              # another server's largest (before the caps: 10^7)
        sizes = dict(zip(ATTACK, args.attack_n))
    attackers = [Attacker(base, kind, 100 + k, sizes[kind]) for k, kind in enumerate(ATTACK)]
    stop = asyncio.Event()
    errors: list[str] = []

    async def attack(a: Attacker) -> None:
        try:
            await a.setup()
            seed = 1
            while not stop.is_set():
                seed += 1
                await a.one(seed, stop)
        except asyncio.CancelledError:
            raise
        except Exception as exc:  # noqa: BLE001 -- recorded
            errors.append(f"attacker {a.kind}: {exc!r}")

    running = [asyncio.create_task(attack(a)) for a in attackers]
    await asyncio.sleep(args.attack_lead)
    t_attack, cpu_attack0 = time.perf_counter(), tree_cpu(server_pid)
    res = await drive(args, base, [server_pid])     # the class, while the attack goes on
    during = cpu_fraction(cpu_attack0, tree_cpu(server_pid), time.perf_counter() - t_attack)
    deadline = time.perf_counter() + 15             # close the tabs while a job of theirs runs
    while time.perf_counter() < deadline and not any(a.fragments for a in attackers):
        await asyncio.sleep(0.1)
    await asyncio.sleep(0.5)
    mid_job = [a.kind for a in attackers if a.fragments]
    stop.set()
    for task in running:
        task.cancel()
    await asyncio.gather(*running, return_exceptions=True)
    for a in attackers:
        await a.close()
    t_close = time.perf_counter()
    series, last, t_last = [], tree_cpu(server_pid), t_close
    while time.perf_counter() - t_close < args.after:
        await asyncio.sleep(0.5)
        now, t_now = tree_cpu(server_pid), time.perf_counter()
        series.append((t_now - t_close, cpu_fraction(last, now, t_now - t_last)))
        last, t_last = now, t_now
    below = next((t for k, (t, _) in enumerate(series) if all(f < IDLE_CPU for _, f in series[k:])), None)
    for a in attackers:
        errors.extend(f"attacker {a.kind}: {e}" for e in a.errors)
    res["attack"] = {
        "tabs": {a.kind: {"n": a.n, "runs": a.runs, "completed": sum(r["outcome"] == "results" for r in a.runs),
                          "waited_in_queue": sum(r["waited_in_queue"] for r in a.runs),
                          "run_s": summary([r["seconds"] for r in a.runs if r["outcome"] == "results"])}
                 for a in attackers},
        "closed_mid_job": mid_job, "tree_cpu_during_class": during, "cpu_after_close": series,
        "below_idle_after_s": below, "idle_cpu": IDLE_CPU, "idle_within_s": IDLE_WITHIN_S,
        "errors": errors, "settings": settings.describe() if not args.attack_n else
        f"the attacker's N given: {args.attack_n[0]:,} (reconstruction), {args.attack_n[1]:,} (forward)"}
    res["error_count"] += len(errors)
    res["errors"] = (res["errors"] + errors)[:50]
    return res


async def drive(args, base: str, pids: list[int]) -> dict:
    rng = random.Random(args.seed)
    pages = [p.strip() for p in args.pages.split(",")]
    loads, reruns, series, errors = [], [], [], []
    done = {"reruns": 0}
    stop = asyncio.Event()
    t_start = time.perf_counter()

    async def sampler():
        while not stop.is_set():
            series.append((time.perf_counter() - t_start, done["reruns"], rss_mb(pids)))
            try:
                await asyncio.wait_for(stop.wait(), 0.5)
            except asyncio.TimeoutError:
                pass

    async def user(k: int):
        s = Session(base, pages[k % len(pages)], k)
        await asyncio.sleep(args.ramp * k / max(1, args.sessions - 1) if args.sessions > 1 else 0)
        try:
            loads.append(await s.load())
            path, first, step = EDITS[s.page]
            n = 0
            while not stop.is_set():
                await asyncio.sleep(rng.uniform(*args.think))
                if stop.is_set():
                    break
                n += 1
                value = round(first + step * ((n * args.sessions + k) // len(pages)), 7)   # never the same value twice
                dt = await s.rerun(value)
                reruns.append((time.perf_counter() - t_start, s.page, dt))
                done["reruns"] += 1
                if args.reruns and done["reruns"] >= args.reruns:
                    stop.set()
        except Exception as exc:          # recorded, and the run continues with the other sessions
            errors.append(f"session {k} ({s.page}): {exc!r}")
        finally:
            errors.extend(f"session {k} ({s.page}): {e}" for e in s.errors)
            await s.close()

    cpu0, cpu0_each = cpu_s(pids), [cpu_s([p]) for p in pids]
    samp = asyncio.create_task(sampler())
    users = [asyncio.create_task(user(k)) for k in range(args.sessions)]
    if not args.reruns:
        await asyncio.sleep(args.ramp + args.duration)
        stop.set()
    else:
        await stop.wait()
    await asyncio.gather(*users)
    stop.set()
    await samp
    wall = time.perf_counter() - t_start
    cpu = cpu_s(pids) - cpu0
    cpu_each = [cpu_s([p]) - c for p, c in zip(pids, cpu0_each)]
    steady = [dt for t, _, dt in reruns if t > args.ramp]      # after every session has arrived
    out = {"first_load": summary(loads), "rerun": summary([dt for _, _, dt in reruns]),
           "rerun_after_ramp": summary(steady),
           "rerun_by_page": {p: summary([dt for _, q, dt in reruns if q == p]) for p in pages},
           "reruns_done": len(reruns), "wall_s": wall, "server_cpu_s": cpu,
           "server_cpu_per_rerun_ms": 1e3 * cpu / max(1, len(reruns) + len(loads)),
           "server_cpu_s_per_process": cpu_each,
           "errors": errors[:50], "error_count": len(errors), "memory_mb": memory(series),
           "loads": loads, "reruns": reruns, "rss_series": series}
    return out


def memory(series: list[tuple[float, int, float]]) -> dict:
    """RSS at the start, the peak, the end, and its slope against the reruns done [MB per 100 reruns]."""
    if not series:
        return {}
    rss = [m for _, _, m in series]
    late = [(n, m) for _, n, m in series if n >= max(10, series[-1][1] * 0.2)]
    slope = None
    if len(late) > 2 and late[-1][0] > late[0][0]:
        xs, ys = [n for n, _ in late], [m for _, m in late]
        mx, my = statistics.fmean(xs), statistics.fmean(ys)
        sxx = sum((x - mx) ** 2 for x in xs)
        slope = 100 * sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else None
    return {"start": rss[0], "peak": max(rss), "end": rss[-1], "slope_per_100_reruns": slope,
            "at_20pct_of_reruns": late[0][1] if late else None}


def markdown(res: dict) -> str:
    c, m = res["config"], res["memory_mb"]
    f = lambda x: "n/a" if x is None else f"{x:.2f}"      # noqa: E731
    lines = [f"{c['sessions']} sessions ({c['pages']}), arriving over {c['ramp']:g} s, each editing one field every "
             f"{c['think'][0]:g}-{c['think'][1]:g} s; {res['reruns_done']} reruns in {res['wall_s']:.0f} s; "
             f"server {res['server']}; load average {res['loadavg_start'][0]:.2f} at the start, "
             f"{res['loadavg_end'][0]:.2f} at the end; commit {res['commit']}, {res['date']}.", "",
             "| measure | n | median [s] | p95 [s] | max [s] | target |", "|---|---:|---:|---:|---:|---|"]
    for name, key, target in (("first load", "first_load", f"p95 <= {TARGETS['first_load_p95_s']:g} s"),
                              ("rerun, all", "rerun", f"p95 <= {TARGETS['rerun_p95_s']:g} s"),
                              ("rerun, after the ramp", "rerun_after_ramp", "")):
        s = res[key]
        lines.append(f"| {name} | {s['n']} | {f(s['median'])} | {f(s['p95'])} | {f(s['max'])} | {target} |")
    for page, s in res["rerun_by_page"].items():
        lines.append(f"| rerun, {page} | {s['n']} | {f(s['median'])} | {f(s['p95'])} | {f(s['max'])} | |")
    slope = m.get("slope_per_100_reruns")
    each = res.get("server_cpu_s_per_process") or []
    split = f" (per process: {', '.join(f'{c:.1f}' for c in each)} s)" if len(each) > 1 else ""
    lines += ["", f"Server CPU {res['server_cpu_s']:.1f} s{split}, {res['server_cpu_per_rerun_ms']:.0f} ms per script run; "
                  f"memory (RSS) {m.get('start', 0):.0f} MB at the start, {m.get('at_20pct_of_reruns') or 0:.0f} MB "
                  f"after 20 % of the reruns, peak {m.get('peak', 0):.0f} MB, end {m.get('end', 0):.0f} MB"
                  + (f", slope {slope:+.2f} MB per 100 reruns" if slope is not None else "")
                  + f"; errors: {res['error_count']}."]
    attack = res.get("attack")
    if attack:
        lines += ["", f"Attack: {attack['settings']}."]
        for kind, tab in attack["tabs"].items():
            r = tab["run_s"]
            lines.append(f"- {kind} tab at N = {tab['n']:,}: {tab['completed']} runs completed, "
                         f"{tab['waited_in_queue']} of {len(tab['runs'])} waited in the queue, run (Run to results, "
                         f"the browser's refreshes included) median {f(r['median'])} s, max {f(r['max'])} s.")
        cpu = ", ".join(f"{t:.1f} s: {100 * c:.0f} %" for t, c in attack["cpu_after_close"][:12])
        below = attack["below_idle_after_s"]
        lines.append(f"- server process tree: {100 * attack['tree_cpu_during_class']:.0f} % of a core during the class; "
                     f"tabs closed mid-job ({', '.join(attack['closed_mid_job']) or 'none'}), then {cpu}; under "
                     f"{100 * attack['idle_cpu']:.0f} % for good "
                     + (f"{below:.1f} s after the close" if below is not None else "never in the window")
                     + f" (target {attack['idle_within_s']:g} s).")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sessions", type=int, default=20)
    ap.add_argument("--duration", type=float, default=60, help="seconds of reruns after the ramp (default 60)")
    ap.add_argument("--reruns", type=int, default=0, help="stop after this many reruns instead of --duration")
    ap.add_argument("--ramp", type=float, default=10, help="the sessions arrive over this many seconds (default 10)")
    ap.add_argument("--think", type=float, nargs=2, default=(2.0, 6.0), metavar=("MIN", "MAX"),
                    help="seconds between a session's edits, uniform (default 2 6)")
    ap.add_argument("--pages", default="colm,pim", help="pages the sessions use, in turn (default colm,pim)")
    ap.add_argument("--root", type=Path, default=ROOT, help="the app to serve (another copy, for a baseline)")
    ap.add_argument("--url", help="a running server (or proxy) instead of starting scripts/serve.py")
    ap.add_argument("--pids", help="with --url: the server processes whose memory and CPU are recorded")
    ap.add_argument("--warm", type=int, default=2, help="untimed sessions first, to warm the server (default 2)")
    ap.add_argument("--attack", action="store_true",
                    help="the attack scenario: a visitor's two tabs run the page's largest Monte Carlo runs meanwhile")
    ap.add_argument("--attack-lead", type=float, default=5.0, help="seconds the attack runs before the class arrives")
    ap.add_argument("--attack-n", type=int, nargs=2, metavar=("RECONSTRUCTION", "FORWARD"),
                    help="the attacker's N instead of the server's caps (a copy without them: --root)")
    ap.add_argument("--after", type=float, default=20.0,
                    help="seconds the CPU is sampled after the attacker's tabs close (default 20)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--label", default="")
    ap.add_argument("--out", type=Path, default=RESULTS / "load.json")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args()

    proc, log = None, Path(f"/tmp/bench_load_{os.getpid()}.log")
    if args.url:
        base, pids = args.url.rstrip("/"), [int(p) for p in (args.pids or "").split(",") if p]
        server = f"at {base} (pids {pids or 'not given: no memory or CPU'})"
    else:
        port = free_port()
        proc = start_server(port, log, args.root.resolve())
        base, pids = f"http://127.0.0.1:{port}", [proc.pid]
        server = "one process, started by scripts/serve.py"
    commit = subprocess.run(["git", "-C", str(args.root), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    try:
        async def warm():
            for k in range(args.warm):
                for page in EDITS:
                    s = Session(base, page, -1 - k)
                    await s.load()
                    await s.rerun(EDITS[page][1] - 0.01 * (k + 1))
                    await s.close()
        asyncio.run(warm())
        res = {"label": args.label, "commit": commit, "server": server,
               "date": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()), "loadavg_start": list(os.getloadavg()),
               "config": {"sessions": args.sessions, "duration": args.duration, "reruns": args.reruns,
                          "ramp": args.ramp, "think": list(args.think), "pages": args.pages, "warm": args.warm,
                          "attack": args.attack}}
        if args.attack:
            if proc is None:
                raise SystemExit("--attack needs the server this script starts (the process tree is measured)")
            res.update(asyncio.run(drive_attack(args, base, proc.pid)))
        else:
            res.update(asyncio.run(drive(args, base, pids)))
        res["loadavg_end"] = list(os.getloadavg())
    finally:
        if proc is not None:
            proc.terminate()
            proc.wait(timeout=20)
    res["markdown"] = markdown(res)
    print(res["markdown"])
    if res["errors"]:
        print("errors:", *res["errors"][:10], sep="\n  ")
    if not args.no_write:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(res, indent=1) + "\n")
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
