"""The job executor without Streamlit (workbench.jobs): the server settings; then, against both backends
through the same tests -- a local process pool and a dask.distributed LocalCluster (in-process) -- the
server-wide cap and the queue's positions, the queue's bound, one job per session, a job shared by two
sessions, cancel, the time budget, a session's end (queued jobs dropped, running ones stopped), progress
counted per Monte Carlo pass, failures as plain messages, a task that ignores its cancel flag, results
shared by the sessions."""

from __future__ import annotations

import os
import time

import pytest

from crashcalc import case as cs
from crashcalc import montecarlo
from tests.helpers import EXAMPLES
from tests.workbench import job_tasks as jt
from workbench import jobs
from workbench.jobs import backends, tasks
from workbench.jobs.manager import Manager
from workbench.jobs.settings import Settings, SettingsError

# ------------------------------------------------------------------------------------------ settings --


def test_settings_defaults():
    s = Settings.from_env({})
    assert s.scheduler == "" and s.workers == s.running >= 1 and s.queue == 32 and s.seconds == 120.0
    assert (s.max_samples, s.max_samples_reconstruction) == (1_000_000, 10_000)
    assert s.sample_cap(False) == 1_000_000 and s.sample_cap(True) == 10_000


@pytest.mark.parametrize("env, message", [
    ({"CRASHCALC_JOB_WORKERS": "0"}, "CRASHCALC_JOB_WORKERS: must be a whole number from 1 to 256; got '0'"),
    ({"CRASHCALC_JOB_WORKERS": "two"}, "CRASHCALC_JOB_WORKERS: must be a whole number from 1 to 256; got 'two'"),
    ({"CRASHCALC_JOB_WORKERS": "2", "CRASHCALC_JOBS_RUNNING": "3"},
     "CRASHCALC_JOBS_RUNNING: must be a whole number from 1 to 2 (CRASHCALC_JOB_WORKERS: the local pool runs one "
     "job per process); got '3'"),
    ({"CRASHCALC_JOB_QUEUE": "-1"}, "CRASHCALC_JOB_QUEUE: must be a whole number from 0 to 10,000; got '-1'"),
    ({"CRASHCALC_JOB_SECONDS": "nan"}, "CRASHCALC_JOB_SECONDS: must be a number of seconds from 1 to 86,400; "
                                       "got 'nan'"),
    ({"CRASHCALC_MAX_SAMPLES": "20000000"},
     "CRASHCALC_MAX_SAMPLES: must be a whole number from 1 to 10,000,000; got '20000000'"),
    ({"CRASHCALC_MAX_SAMPLES_RECONSTRUCTION": "1.5"},
     "CRASHCALC_MAX_SAMPLES_RECONSTRUCTION: must be a whole number from 1 to 10,000,000; got '1.5'"),
    ({"CRASHCALC_SCHEDULER": "http://host:8786"},
     "CRASHCALC_SCHEDULER: must be a dask scheduler's address such as tcp://10.0.0.5:8786 (or empty for the "
     "local process pool); got 'http://host:8786'"),
])
def test_a_bad_setting_names_the_variable_and_its_range(env, message):
    with pytest.raises(SettingsError) as err:
        Settings.from_env(env)
    assert str(err.value) == message


def test_a_scheduler_lifts_the_pools_cap_on_running_jobs():
    s = Settings.from_env({"CRASHCALC_SCHEDULER": "10.0.0.5:8786", "CRASHCALC_JOB_WORKERS": "1",
                           "CRASHCALC_JOBS_RUNNING": "8"})
    assert s.scheduler == "tcp://10.0.0.5:8786" and s.running == 8


def test_the_servers_settings_are_read_once_and_a_bad_one_is_said_every_time(monkeypatch):
    monkeypatch.setattr(jobs, "_SETTINGS", None)
    monkeypatch.setattr(jobs, "_SHARED", None)
    monkeypatch.setenv("CRASHCALC_JOB_QUEUE", "many")
    for _ in range(2):
        with pytest.raises(SettingsError, match="CRASHCALC_JOB_QUEUE: must be a whole number"):
            jobs.shared()
    monkeypatch.setattr(jobs, "_SETTINGS", None)
    monkeypatch.setenv("CRASHCALC_JOB_QUEUE", "3")
    assert jobs.settings().queue == 3
    monkeypatch.setenv("CRASHCALC_JOB_QUEUE", "4")
    assert jobs.settings().queue == 3                   # read once


# ------------------------------------------------------------------------------------------ backends --

@pytest.fixture(scope="module")
def pool():
    backend = backends.ProcessBackend(2, warm=False)
    backend.start()
    yield backend
    backend.shutdown()


@pytest.fixture(scope="module")
def cluster():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as lc, \
            Client(lc, set_as_default=False) as client:
        yield backends.DaskBackend(client=client)


@pytest.fixture(params=["pool", "dask"])
def backend(request):
    return request.getfixturevalue("pool" if request.param == "pool" else "cluster")


@pytest.fixture
def make(backend):
    """``make(**settings) -> Manager`` on the backend under test, started; stopped after the test (the
    backend stays, shared by the module's tests)."""
    made = []

    def new(alive=None, gone_after=1.0, kill_after=5.0, **kw) -> Manager:
        settings = Settings(**{"workers": 2, "running": 1, "queue": 4, "seconds": 60.0, **kw})
        m = Manager(settings, backend, alive=alive, tick=0.05, gone_after=gone_after, kill_after=kill_after)
        made.append(m)
        return m.start()

    yield new
    for m in made:
        m.shutdown(backend=False)
        assert until(lambda: not m.counts()["running"], 15), "a job of the test was still running"


def until(test, seconds: float) -> bool:
    deadline = time.monotonic() + seconds
    while not test():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.02)
    return True


def running(m: Manager, owner: str, seconds: float = 30) -> jobs.Status:
    """Wait until the owner's job runs and has said how far it is."""
    assert until(lambda: (s := m.status(owner)).state == "running" and s.progress.total > 0, seconds), m.status(owner)
    return m.status(owner)


def test_a_job_runs_and_its_result_is_shared(make):
    m = make()
    assert m.submit("a", "k", jt.count, 3, 0.01).state == "queued"
    status = m.wait("a", 30)
    assert status.state == "done" and m.result("k") == 3
    again = m.submit("b", "k", jt.count, 3, 0.01)          # another session, the same key: no job
    assert again.state == "done" and m.counts()["finished"] == 1


def test_the_server_wide_cap_and_the_queues_positions(make):
    m = make(running=1, queue=4)
    m.submit("a", "ka", jt.count, 400, 0.05)
    running(m, "a")
    m.submit("b", "kb", jt.count, 2, 0.01)
    m.submit("c", "kc", jt.count, 2, 0.01)
    b, c = m.status("b"), m.status("c")
    assert (b.state, b.position, c.state, c.position) == ("queued", 1, "queued", 2)
    assert (c.running, c.queued, c.cap) == (1, 2, 1)
    m.cancel("b")                                           # a queued job leaves the queue at once
    assert m.status("b").state == "cancelled" and m.status("c").position == 1
    m.cancel("a")
    assert m.wait("c", 30).state == "done"


def test_a_full_queue_refuses_with_a_message(make):
    m = make(running=1, queue=1)
    m.submit("a", "ka", jt.count, 400, 0.05)
    running(m, "a")
    m.submit("b", "kb", jt.count, 2, 0.01)
    with pytest.raises(jobs.Busy) as err:
        m.submit("c", "kc", jt.count, 2, 0.01)
    assert str(err.value) == ("The server is busy: 1 job is waiting, the most it queues, for the 1 running (at "
                              "most 1 at a time). Try again in a minute.")
    assert m.status("c") is None
    m.submit("b", "kb2", jt.count, 2, 0.01)                 # replacing one's own queued job takes no room
    assert m.status("b").key == "kb2" and m.counts()["queued"] == 1
    m.submit("c", "kb2", jt.count, 2, 0.01)                 # nor does joining a job
    assert m.status("c").state == "queued" and m.counts()["queued"] == 1
    m.cancel("a")


def test_one_job_per_session_a_new_one_replaces_the_old(make):
    m = make(running=2)
    m.submit("a", "k1", jt.count, 400, 0.05)
    running(m, "a")
    m.submit("a", "k2", jt.count, 2, 0.01)
    assert m.status("a").key == "k2"
    assert until(lambda: m.counts()["running"] <= 1 and m.status("a").state == "done", 10), m.counts()
    assert m.result("k1") is None and m.result("k2") == 2


def test_two_sessions_share_one_job_until_both_leave(make):
    m = make(running=1)
    m.submit("a", "k", jt.count, 400, 0.05)
    m.submit("b", "k", jt.count, 400, 0.05)
    assert m.counts()["queued"] + m.counts()["running"] == 1
    running(m, "b")
    m.cancel("a")
    time.sleep(0.3)
    assert m.status("a").state == "cancelled" and m.status("b").state == "running"
    t0 = time.monotonic()
    m.cancel("b")
    assert until(lambda: not m.counts()["running"], 5)
    assert time.monotonic() - t0 < 2.0
    assert m.status("b").state == "cancelled" and m.status("b").reason == "cancelled"


def test_cancel_stops_a_running_job_at_its_next_chunk(make):
    m = make()
    m.submit("a", "k", jt.count, 400, 0.05)
    before = running(m, "a").progress
    t0 = time.monotonic()
    m.cancel("a")
    assert until(lambda: not m.counts()["running"], 5)
    assert time.monotonic() - t0 < 1.5
    status = m.status("a")
    assert status.state == "cancelled" and 0 < before.done <= status.progress.done < 400


def test_the_time_budget_stops_a_job(make):
    m = make(seconds=0.6)
    m.submit("a", "k", jt.count, 400, 0.05)
    status = m.wait("a", 10)
    assert status.state == "timed_out" and status.reason == "budget" and status.budget == 0.6
    assert until(lambda: not m.counts()["running"], 5) and m.result("k") is None


def test_a_gone_session_stops_its_job_and_its_queued_job_is_dropped(make):
    here = {"s1", "s2"}
    m = make(running=1, alive=lambda sid: sid in here, gone_after=1.0)
    m.submit("a", "ka", jt.count, 400, 0.05, session="s1")
    running(m, "a")
    m.submit("b", "kb", jt.count, 2, 0.01, session="s2")
    assert m.status("b").state == "queued"
    here.clear()                                            # both tabs closed
    t0 = time.monotonic()
    assert until(lambda: not m.counts()["running"] and not m.counts()["queued"], 10)
    stopped = time.monotonic() - t0
    assert 1.0 <= stopped < 3.0, stopped                    # gone_after, then one chunk
    assert (m.status("a").state, m.status("a").reason) == ("cancelled", "session")
    assert (m.status("b").state, m.status("b").reason) == ("cancelled", "session")
    assert m.result("kb") is None


def test_a_session_back_within_the_grace_keeps_its_job(make):
    here = {"s1"}
    m = make(alive=lambda sid: sid in here, gone_after=1.0)
    m.submit("a", "k", jt.count, 30, 0.05, session="s1")
    running(m, "a")
    here.clear()
    time.sleep(0.4)
    here.add("s1")                                          # the websocket reconnected
    assert m.wait("a", 30).state == "done"


def test_progress_counts_the_samples_of_each_pass(make):
    m = make()
    case = cs.load(EXAMPLES / "colm_example1_continued_montecarlo.json")
    case["uncertainty"]["n"] = 200_000
    seen = []
    m.submit("a", "k", tasks.montecarlo, case, ["restitution"], chunk=4096, memory_budget=1)
    while (status := m.wait("a", 0.05)).active:
        if status.progress.total:
            seen.append(status.progress)
    assert status.state == "done" and m.result("k").passes == 2
    assert seen and all(p.total == 200_000 and p.steps == 2 and 0 < p.done <= 200_000 for p in seen), seen[:3]
    assert seen == sorted(seen, key=lambda p: (p.step, p.done))
    direct = montecarlo.run(case, ["restitution"], chunk=4096, memory_budget=1)
    assert m.result("k").outputs == direct.outputs


def test_a_refused_input_fails_naming_the_field(make):
    m = make()
    m.submit("a", "k", jt.refuse)
    status = m.wait("a", 30)
    assert status.state == "failed" and status.error == "vehicles.1.speed: must be in [0, 300] ft/s; got 400"
    assert (status.field, status.message) == ("vehicles.1.speed", "must be in [0, 300] ft/s; got 400")


def test_a_crash_fails_with_a_plain_message(make):
    m = make()
    m.submit("a", "k", jt.crash)
    status = m.wait("a", 30)
    assert status.state == "failed" and status.error == "the job failed: ZeroDivisionError: division by zero"


def test_a_job_that_ignores_its_cancel_flag_is_killed(make, backend):
    m = make(kill_after=0.5)
    m.submit("a", "k", jt.stubborn, 3.0)
    assert until(lambda: m.status("a").state == "running", 30)
    time.sleep(0.2)
    t0 = time.monotonic()
    m.cancel("a")
    assert until(lambda: not m.counts()["running"], 10)
    assert time.monotonic() - t0 < 2.5 and m.status("a").state == "cancelled" and m.result("k") is None
    m.submit("b", "k2", jt.pid)
    assert m.wait("b", 60).state == "done"                   # the executor works on


def test_an_unreachable_scheduler_fails_jobs_with_a_message():
    backend = backends.DaskBackend("tcp://127.0.0.1:9", timeout=0.5)
    m = Manager(Settings(scheduler="tcp://127.0.0.1:9"), backend, tick=0.05).start()
    try:
        m.submit("a", "k", jt.pid)
        status = m.wait("a", 10)
        assert status.state == "failed" and status.error.startswith("the dask cluster cannot be used: ")
    finally:
        m.shutdown()


def test_the_pool_uses_a_start_method_safe_in_a_threaded_server(pool):
    assert pool.method in ("forkserver", "spawn")


def test_the_pools_workers_yield_the_cores_to_the_server(pool):
    m = Manager(Settings(workers=2, running=1), pool, tick=0.05).start()
    try:
        m.submit("a", "k", jt.niceness)
        assert m.wait("a", 30).state == "done"
        assert m.result("k") == min(19, os.nice(0) + backends.NICE)
    finally:
        m.shutdown(backend=False)
