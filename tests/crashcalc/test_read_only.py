"""Results are read-only (issue 15): the workbench shares one result between sessions (``st.cache_resource``),
so no consumer may change its arrays or flags in place. Every record however built -- the general path,
the scalar fast paths, a masked batch of cases, ``dataclasses.replace`` -- holds read-only views only,
while the caller's own input arrays keep their flags."""

from __future__ import annotations

import copy
import dataclasses
import pickle

import numpy as np
import pytest

import crashcalc
from crashcalc import case as cs
from crashcalc import planar, pointmass, scalar
from crashcalc.results import Frozen, ReadOnlyFlags, read_only
from tests.helpers import EXAMPLES

NAMES = sorted(p.stem for p in EXAMPLES.glob("*.json"))


def arrays(record, prefix: str = ""):
    """(path, array) of every numpy array a result record holds: its fields, its groups' fields, its flags."""
    for f in dataclasses.fields(record):
        v = getattr(record, f.name)
        if dataclasses.is_dataclass(v):
            yield from arrays(v, f"{prefix}{f.name}.")
        elif f.name == "flags":
            assert type(v) is ReadOnlyFlags, f"{prefix}flags is {type(v).__name__}"
            yield from ((f"{prefix}flags.{k}", m) for k, m in v.items() if isinstance(m, np.ndarray))
        elif isinstance(v, np.ndarray):
            yield prefix + f.name, v


def results_of(result):
    return list(result.values()) if isinstance(result, dict) else [result]


def assert_read_only(result) -> int:
    """Every array of the result (a dict of two for compare) read-only, and a write to it refused."""
    count = 0
    for res in results_of(result):
        for path, arr in arrays(res):
            assert not arr.flags.writeable, path
            if arr.size:
                with pytest.raises(ValueError, match="read-only"):
                    arr.flat[0] = 1.0
            count += 1
        with pytest.raises(TypeError, match="read-only"):
            res.flags["negative_restitution"] = np.True_
        with pytest.raises(dataclasses.FrozenInstanceError):
            res.valid = np.False_
    return count


@pytest.mark.parametrize("name", NAMES)
def test_every_example_gives_a_read_only_result(name):
    result = cs.run(cs.prepare(cs.load(EXAMPLES / f"{name}.json")))
    assert assert_read_only(result) > 10


@pytest.mark.parametrize("name", ["pim_example2", "pim_tree_impact", "colm_example1_continued",
                                  "colm_example1_continued_separation_speed"])
def test_the_fast_path_and_the_general_path_both_give_read_only_results(name):
    prep = cs.prepare(cs.load(EXAMPLES / f"{name}.json"))
    worksheet = planar.pim if prep.method == "pim" else pointmass.colm
    fast = (scalar.pim if prep.method == "pim" else scalar.colm)(**prep.kwargs)
    assert fast is not None, "the example is one the fast path covers"
    assert_read_only(fast)
    with np.errstate(all="ignore"):
        assert_read_only(worksheet.__wrapped__(**prep.kwargs))


def test_the_point_mass_impact_fast_path_gives_a_read_only_result():
    kw = dict(velocity=((20.0, 0.0), (0.0, 15.0)), restitution=0.2, mass=(1500.0, 1200.0), system="SI")
    fast = scalar.impact(**kw)
    assert fast is not None
    assert_read_only(fast)
    assert_read_only(pointmass.impact(**kw, impulse_ratio=0.1))


def test_a_batch_of_cases_with_refused_ones_is_read_only():
    """Masked cases (invalid="mask") go through results._mask and dataclasses.replace: read-only too."""
    res = crashcalc.pim(mass=(77.71, 77.71), yaw_inertia=(1575.0, 1575.0), heading=(0.0, 90.0),
                        impact_distance=(7.1, 6.9), impact_angle=(0.0, 159.4),
                        velocity=((np.array([61.9, -61.9, 30.0]), 0.0), (0.0, 73.14)), restitution=0.0,
                        system="US", invalid="mask")
    assert res.valid.tolist() == [True, False, True]
    assert_read_only(res)
    assert_read_only(dataclasses.replace(res, restitution=np.zeros(3)))


def test_a_compare_case_masked_by_its_colm_sheet_is_read_only():
    case = cs.load(EXAMPLES / "compare_example2.json")
    prep = cs.prepare(case)
    assert_read_only(cs.run(prep, invalid="mask"))


def test_the_callers_arrays_keep_their_flags():
    heading = np.array([0.0, 90.0])
    velocity = np.array([61.9, 50.0])
    res = crashcalc.pim(mass=(77.71, 77.71), yaw_inertia=(1575.0, 1575.0), heading=heading,
                        impact_distance=(7.1, 6.9), impact_angle=(0.0, 159.4), velocity=((velocity, 0.0), (0.0, 73.14)),
                        restitution=0.0, system="US")
    assert heading.flags.writeable and velocity.flags.writeable
    heading[0] = 5.0                                    # the caller may still change their own inputs
    assert not res.heading.flags.writeable


def test_a_result_is_changed_by_deriving_or_copying():
    res = cs.run(cs.prepare(cs.load(EXAMPLES / "pim_example2.json")))
    doubled = res.speed * 2
    mine = res.speed.copy()
    mine[0] = 0.0
    assert doubled.flags.writeable and mine[0] == 0.0 and res.speed[0] > 0
    with pytest.raises(ValueError, match="read-only"):
        res.speed *= 2
    with pytest.raises(ValueError, match="read-only"):
        np.multiply(res.speed, 2, out=res.speed)


def test_read_only_results_pickle_copy_and_compare_as_before():
    res = cs.run(cs.prepare(cs.load(EXAMPLES / "colm_example1_continued.json")))
    for other in (pickle.loads(pickle.dumps(res)), copy.deepcopy(res), copy.copy(res)):
        assert type(other.flags) is ReadOnlyFlags
        assert_read_only(other)                          # numpy unpickles writable arrays: frozen again
        assert other.to_dict().keys() == res.to_dict().keys()
        assert np.array_equal(other.impact_speed, res.impact_speed)
        assert {k: bool(v) for k, v in other.flags.items()} == {k: bool(v) for k, v in res.flags.items()}
    assert cs.solve(cs.load(EXAMPLES / "colm_example1_continued.json"))["impact_speed"] == res.impact_speed.tolist()


def test_read_only_flags_refuse_every_change_and_copy_to_a_plain_dict():
    flags = ReadOnlyFlags({"a": np.zeros(2, bool)})
    for change in (lambda: flags.__setitem__("b", 1), lambda: flags.__delitem__("a"), flags.clear,
                   lambda: flags.pop("a"), flags.popitem, lambda: flags.setdefault("b", 1),
                   lambda: flags.update(b=1)):
        with pytest.raises(TypeError, match="read-only"):
            change()
    with pytest.raises(TypeError, match="read-only"):
        flags |= {"b": 1}
    assert not flags["a"].flags.writeable
    assert type(flags.copy()) is dict and {**flags, "b": 1}.keys() == {"a", "b"}


def test_read_only_is_a_new_view_and_leaves_read_only_arrays_alone():
    a = np.arange(3.0)
    v = read_only(a)
    assert v is not a and v.base is a and a.flags.writeable and not v.flags.writeable
    assert read_only(v) is v and read_only(1.5) == 1.5 and read_only(None) is None


def test_every_result_record_and_group_freezes_its_arrays():
    from crashcalc import results
    for cls in (*results.RESULT_TYPES, results.Impulse, results.Energy, results.LeverArms):
        assert issubclass(cls, Frozen) and cls.__post_init__ is Frozen.__post_init__, cls.__name__
