"""Session fixtures: the example case files and their reports (helpers are in tests/helpers.py)."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, settings

from crashcalc import case as cs
from tests.helpers import EXAMPLES

# Hypothesis profiles: "ci" (the default, what .ci/run runs: thorough but sized for a 2-core machine),
# "dev" (a quick look while editing) and "nightly" (the long fuzz run, by hand:
# pytest --hypothesis-profile nightly). Property tests take their example count from the profile,
# scaled with tests.helpers.examples(share). "ci" is derandomized: every run draws the same examples, so
# a fresh clone's run is the run CI makes, and a failure is a change's, not a new draw's; the random
# search for new bugs is the nightly run's (it found the CSV carriage return of dc99497).
_COMMON = dict(deadline=None, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
               print_blob=True)
settings.register_profile("ci", max_examples=150, derandomize=True, **_COMMON)
settings.register_profile("dev", max_examples=20, **_COMMON)
settings.register_profile("nightly", max_examples=5000, **_COMMON)
settings.load_profile("ci")


@pytest.fixture(scope="session")
def examples():
    return {p.stem: cs.load(p) for p in EXAMPLES.glob("*.json")}


@pytest.fixture(scope="session")
def reports(examples):
    return {name: cs.solve(case) for name, case in examples.items()}
