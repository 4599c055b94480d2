"""Hypothesis strategies for hostile input: case files and worksheet arguments (a plain module).

The case-file strategies make the bytes of a file, as an upload, a link or ``solve -`` would get
them: the project's examples mutated field by field (wrong types, nesting, huge and tiny numbers,
NaN and Infinity literals, integers of hundreds or thousands of digits, unicode, fields of other
methods, unknown fields, duplicate keys, huge strings), then written as JSON that may itself be
hostile (truncated, a byte-order mark, bytes that are not UTF-8, deep nesting, trailing garbage),
and random JSON that is no case at all. :func:`case_files` draws from all of them;
:func:`hostile_case` gives the mutated object with the text it is written as.

The worksheet strategies (:func:`worksheet_calls`) take the article's arguments of
:func:`crashcalc.colm`, :func:`crashcalc.pim` and :func:`crashcalc.point_mass_impact` and replace
one or two of them with a hostile value (text, None, booleans, complex, dates, ragged and nested
lists, arrays of other shapes, NaN, huge magnitudes, objects).

Used by ``tests/fuzz`` (the command line and the package API) and meant for the workbench's upload
and link fuzz as well: nothing here imports Streamlit or pytest.
"""

from __future__ import annotations

import copy
import datetime
import decimal
import fractions
import json
from pathlib import Path

import numpy as np
from hypothesis import strategies as st

from crashcalc.case import TOP_FIELDS, VEHICLE_FIELDS

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
#: The project's example cases, parsed (the seeds every mutation starts from).
SEEDS = {p.stem: json.loads(p.read_text()) for p in sorted(EXAMPLES.glob("*.json"))}


# ------------------------------------------------------------------ JSON text with anything in it --

class Raw:
    """A JSON token written as is: ``NaN``, ``-Infinity``, ``1e999``, an integer of 5,000 digits."""

    def __init__(self, text: str):
        self.text = text

    def __repr__(self) -> str:
        return f"Raw({self.text[:40]!r}{'...' if len(self.text) > 40 else ''})"


class Pairs:
    """A JSON object written from a list of (key, value) pairs: keys may repeat."""

    def __init__(self, pairs: list):
        self.pairs = pairs

    def __repr__(self) -> str:
        return f"Pairs({self.pairs!r})"


def dumps(obj, ensure_ascii: bool = False) -> str:
    """JSON text of ``obj``, which may hold :class:`Raw` tokens, :class:`Pairs` and NaN floats."""
    if isinstance(obj, Raw):
        return obj.text
    if isinstance(obj, Pairs):
        return "{" + ", ".join(f"{dumps(str(k), ensure_ascii)}: {dumps(v, ensure_ascii)}" for k, v in obj.pairs) + "}"
    if isinstance(obj, dict):
        return dumps(Pairs(list(obj.items())), ensure_ascii)
    if isinstance(obj, (list, tuple)):
        return "[" + ", ".join(dumps(v, ensure_ascii) for v in obj) + "]"
    return json.dumps(obj, ensure_ascii=ensure_ascii, allow_nan=True)


# ------------------------------------------------------------------ values --

HUGE_FLOATS = [1e308, -1e308, 1.7976931348623157e308, 1e300, 1e200, 1e154, 1e38, 5e-324, -5e-324, 1e-308, 1e-200,
               2.2250738585072014e-308, 0.0, -0.0]
RAW_NUMBERS = ["NaN", "-NaN", "Infinity", "-Infinity", "1e999", "-1e999", "1E400", "1e-999", "-0", "0e0",
               "1" * 309, "9" * 400, "-" + "9" * 401, "1" * 5000, "1" * 4301, "0.000000000000000000001",
               "1." + "0" * 1000 + "1", "123456789012345678901234567890"]
TEXTS = ["", " ", "x", "\u00fcberholunfall", "\u202e\u0645\u0631\u062d\u0628\u0627", "\U0001f697\U0001f4a5",
         "\u0000", "a\u0000b", "\ufeff", "\ud7ff\ue000", "=cmd|' /C calc'!A0", "![t](http://host/track.png)",
         "<script>alert(1)</script>", "{{7*7}}", "0.7", "NaN", "1e308", "\n\r\t", "\\", '"']

finite_floats = st.floats(allow_nan=False, allow_infinity=False)
#: Values where the mechanics has an edge: parallel approach, opposite crush normals, zero travel.
EDGES = [180.0, -180.0, 90.0, -90.0, 0.5, 1.0, 2.0, 360.0, 179.5, 1e-9]
numbers = st.one_of(
    st.sampled_from(HUGE_FLOATS),
    st.sampled_from(EDGES),
    finite_floats,
    st.integers(-10**6, 10**6),
    st.integers(-(10**400), 10**400).map(lambda n: Raw(str(n))),
    st.sampled_from(RAW_NUMBERS).map(Raw),
    st.floats(-1e3, 1e3, allow_nan=False),
)
#: Floats only (a seek's target value, say): the huge, tiny and edge ones, NaN and infinities too.
floats = st.one_of(st.sampled_from(HUGE_FLOATS + EDGES), st.floats(), st.floats(-1e3, 1e3, allow_nan=False))
texts = st.one_of(st.sampled_from(TEXTS), st.text(max_size=30),
                  st.sampled_from(["\\ud800", "\\udfff", "\\ud83d", "\\u0000"]).map(lambda e: Raw(f'"{e}"')))
json_scalars = st.one_of(st.none(), st.booleans(), numbers, texts)
json_values = st.recursive(json_scalars, lambda kids: st.one_of(
    st.lists(kids, max_size=4), st.dictionaries(st.text(max_size=8), kids, max_size=4)), max_leaves=12)
#: A wrong-type value for any field: text for a number, a list for a text, an object, nesting ...
wrong_types = st.one_of(
    json_values,
    st.lists(numbers, min_size=0, max_size=5),
    st.lists(st.lists(numbers, max_size=3), max_size=3),
    st.just([[[[[1]]]]]),
    st.dictionaries(st.sampled_from(["x", "y", "value", "0"]), numbers, max_size=2),
)
vectors = st.one_of(st.lists(numbers, min_size=2, max_size=2), st.lists(numbers, max_size=4), wrong_types)

#: Every field a case or a vehicle may hold (whatever the method), and its unknown look-alikes.
ALL_VEHICLE_KEYS = list(VEHICLE_FIELDS)
ALL_TOP_KEYS = [k for k in TOP_FIELDS if k != "vehicles"]
UNKNOWN_KEYS = ["wieght", "Weight", "drag", "gamma", "__proto__", "constructor", "", " ", "rest ", "mass\u200b",
                "vehicles ", "x" * 300]


def field_value(spec) -> st.SearchStrategy:
    """A value for a declared field: mostly of its kind, hostile in magnitude; sometimes any type."""
    if spec.kind == "text":
        good = texts | st.text(max_size=5000).map(lambda s: s * 3)
    elif spec.kind == "choice":
        good = st.sampled_from(list(spec.choices) + ["", "COLM", "us", "metric", "momentum"])
    elif spec.vector:
        good = vectors
    else:
        good = numbers
    return st.one_of(good, good, good, wrong_types)


# ------------------------------------------------------------------ mutations of a case --

def _set_vehicle_field(draw, case):
    vehicles = case.get("vehicles")
    if not (isinstance(vehicles, list) and vehicles and isinstance(vehicles[0], dict)):
        return
    i = draw(st.integers(0, len(vehicles) - 1))
    if not isinstance(vehicles[i], dict):
        return
    key = draw(st.sampled_from(ALL_VEHICLE_KEYS))
    vehicles[i][key] = draw(field_value(VEHICLE_FIELDS[key]))


def _set_top_field(draw, case):
    key = draw(st.sampled_from(ALL_TOP_KEYS))
    case[key] = draw(field_value(TOP_FIELDS[key]))


def _delete_field(draw, case):
    vehicles = case.get("vehicles")
    if isinstance(vehicles, list) and vehicles and isinstance(vehicles[0], dict) and draw(st.booleans()):
        veh = vehicles[draw(st.integers(0, len(vehicles) - 1))]
        if isinstance(veh, dict) and veh:
            del veh[draw(st.sampled_from(sorted(veh)))]
    elif case:
        del case[draw(st.sampled_from(sorted(case)))]


def _unknown_field(draw, case):
    target = case
    vehicles = case.get("vehicles")
    if isinstance(vehicles, list) and vehicles and isinstance(vehicles[0], dict) and draw(st.booleans()):
        target = vehicles[0]
    target[draw(st.sampled_from(UNKNOWN_KEYS) | st.text(max_size=12))] = draw(json_scalars)


def _other_method(draw, case):
    case["method"] = draw(st.sampled_from(["colm", "pim", "compare", "point_mass"]))


def _other_units(draw, case):
    case["units"] = draw(st.sampled_from(["SI", "US"]))


def _vehicles(draw, case):
    vehicles = case.get("vehicles") if isinstance(case.get("vehicles"), list) else []
    case["vehicles"] = draw(st.one_of(
        st.just(vehicles[:1]), st.just(vehicles + vehicles[:1]), st.just([]), wrong_types,
        st.just([vehicles[0] if vehicles else {}, draw(wrong_types)])))


def _huge_string(draw, case):
    size = draw(st.sampled_from([10_000, 200_000, 1_000_000, 1_048_576, 1_100_000]))
    case[draw(st.sampled_from(["notes", "name"]))] = draw(st.sampled_from(["x", "\u00fc", "\U0001f697", "["])) * size


MUTATIONS = [_set_vehicle_field, _set_vehicle_field, _set_vehicle_field, _set_top_field, _set_top_field,
             _delete_field, _unknown_field, _other_method, _other_units, _vehicles, _huge_string]


@st.composite
def hostile_case(draw, max_mutations: int = 3):
    """(the case object, its seed's name): an example with 0 to ``max_mutations`` hostile edits."""
    seed = draw(st.sampled_from(sorted(SEEDS)))
    case = copy.deepcopy(SEEDS[seed])
    for _ in range(draw(st.integers(0, max_mutations))):
        draw(st.sampled_from(MUTATIONS))(draw, case)
    return case, seed


# ------------------------------------------------------------------ the text of a file --

def _duplicate_key(draw, case):
    """The case as Pairs with one key written twice (at the top or in a vehicle)."""
    pairs = list(case.items())
    if not pairs:
        return Pairs([("method", "colm"), ("method", "pim")])
    k, v = pairs[draw(st.integers(0, len(pairs) - 1))]
    return Pairs(pairs + [(k, draw(st.sampled_from([v, None, "other", 1])))])


@st.composite
def case_text(draw, case) -> bytes:
    """The bytes of a file holding ``case``: mostly plain JSON, sometimes broken on purpose."""
    obj = _duplicate_key(draw, case) if draw(st.integers(0, 9)) == 0 else case
    text = dumps(obj, ensure_ascii=draw(st.booleans()))
    data = text.encode("utf-8", "surrogatepass")
    how = draw(st.integers(0, 19))
    if how == 0:                                         # truncated
        data = data[:draw(st.integers(0, max(0, len(data) - 1)))]
    elif how == 1:                                       # a byte-order mark
        data = b"\xef\xbb\xbf" + data
    elif how == 2:                                       # bytes that are not UTF-8
        at = draw(st.integers(0, len(data)))
        data = data[:at] + draw(st.sampled_from([b"\xff", b"\xc3", b"\xed\xa0\x80", b"\x80\x80"])) + data[at:]
    elif how == 3:                                       # trailing garbage
        data = data + draw(st.sampled_from([b"}", b" x", b"\x00", b"{}", b"\n\n"]))
    elif how == 4:                                       # deep nesting in place of a value
        depth = draw(st.sampled_from([9, 50, 10_000]))
        data = data.replace(b'"notes"', b'"deep": ' + b"[" * depth + b"]" * depth + b', "notes"', 1)
    elif how == 5:                                       # a JSON value that is no object
        data = dumps(draw(json_values)).encode("utf-8", "surrogatepass")
    return data


@st.composite
def case_files(draw) -> bytes:
    """The bytes of a hostile case file (see the module docstring)."""
    case, _ = draw(hostile_case())
    return draw(case_text(case))


# ------------------------------------------------------------------ command-line options and blocks --

#: Texts of a number option as a user, a script or a paste may give it: integers of any size, numbers in
#: every notation, infinities, NaN, fractions, other scripts' digits, what is no number at all.
OPTION_TEXTS = ["0", "1", "-1", "-0", "+3", "2.5", "1e5", "1E400", "-1e400", "1e-3", "1e999999999", "inf", "-inf",
                "nan", "NaN", "Infinity", "-Infinity", "1" + "0" * 400, "9" * 5000, "", " ", "x", "0x10", "1_000",
                "\u0661\u0662", "\uff11", "1e", "--", "-x", "3.0", "9223372036854775807", "9223372036854775808",
                "9223372036854775807.0", "1.0000000000000000001", "10000000", "10000001", "32", "33", "16", "17"]
option_texts = st.one_of(st.sampled_from(OPTION_TEXTS), st.integers(-(10 ** 30), 10 ** 30).map(str),
                         st.floats().map(repr), st.floats(-1e3, 1e3).map(lambda f: f"{f:e}"), st.text(max_size=12))

#: Paths an uncertainty block may name: inputs of the examples' methods, fields they do not give, no field.
DISTRIBUTION_PATHS = ["vehicles.0.drag_factor", "vehicles.1.drag_factor", "vehicles.0.approach_angle",
                      "vehicles.1.approach_angle", "vehicles.0.weight", "restitution", "crush_angle",
                      "vehicles.0.speed", "vehicles.0.rest.0", "vehicles.1.heading", "vehicles.2.mass", "name",
                      "vehicles.0", "", "x" * 300]


def _plausible_distribution(draw, plausible):
    """A distribution of one of ``plausible`` ((path, lowest, highest) of a seed's inputs): uniform,
    triangular or normal inside that span, which may still refuse many samples (directions near parallel)."""
    path, lo, hi = draw(st.sampled_from(plausible))
    a, b = sorted(draw(st.tuples(st.floats(lo, hi), st.floats(lo, hi))))
    assume_b = b if b > a else a + (hi - lo) * 1e-3
    kind = draw(st.sampled_from(["uniform", "triangular", "normal", "truncated_normal"]))
    item = {"path": path, "distribution": kind}
    if kind in ("uniform", "triangular", "truncated_normal"):
        item.update(low=a, high=assume_b)
    if kind in ("normal", "truncated_normal"):
        item.update(mean=(a + assume_b) / 2, sd=max((assume_b - a) / 4, 1e-6))
    return item


@st.composite
def uncertainty_blocks(draw, plausible=()) -> dict:
    """An ``uncertainty`` block: sizes, seeds and distributions, each field mostly plausible, often hostile.
    ``plausible``: (path, lowest, highest) of inputs of the case the block is for; half the blocks draw
    their distributions from them (runs that give statistics, or warn), the others anything."""
    block = {}
    tame = bool(plausible) and draw(st.booleans())
    for key, good in (("n", st.integers(1, 50)), ("seed", st.integers(0, 2 ** 63 - 1))):
        if draw(st.booleans()):
            block[key] = draw(good if tame else st.one_of(good, numbers, wrong_types))
    if draw(st.integers(0, 3)) == 0:
        choices = st.sampled_from(["random", "sobol"])
        block["sampling"] = draw(choices if tame else st.one_of(choices, st.sampled_from(["Sobol", ""]), wrong_types))
    inputs = []
    for _ in range(draw(st.integers(1 if tame else 0, 3))):
        if tame:
            item = _plausible_distribution(draw, plausible)
            if any(i["path"] == item["path"] for i in inputs):
                continue
        else:
            item = {"path": draw(st.one_of(st.sampled_from(DISTRIBUTION_PATHS), texts)),
                    "distribution": draw(st.one_of(st.sampled_from(["normal", "uniform", "triangular",
                                                                    "truncated_normal"]), texts))}
            for key in draw(st.sets(st.sampled_from(["mean", "sd", "low", "high", "mode", "other"]))):
                item[key] = draw(st.one_of(st.floats(-200, 200), numbers, wrong_types))
        inputs.append(item)
    block["inputs"] = inputs if tame else draw(st.one_of(st.just(inputs), st.just(inputs), wrong_types))
    return block


# ------------------------------------------------------------------ worksheet arguments --

#: The article's arguments of each worksheet (Example 2, Fig. 10; Example 1 continued, Fig. 3).
ARTICLE_KWARGS = {
    "colm": dict(weight=(2500.0, 2500.0), drag_factor=(0.564, 0.7), rest=((42.0, 52.0), (32.0, 36.0)),
                 approach_angle=(0.0, 90.0), system="US"),
    "pim": dict(mass=(77.71, 77.71), yaw_inertia=(1575.0, 1575.0), heading=(0.0, 90.0), impact_distance=(7.1, 6.9),
                impact_angle=(0.0, 159.4), velocity=((61.9, 0.0), (0.0, 73.14)), restitution=0.0, system="US"),
    "point_mass": dict(mass=(77.71, 77.71), velocity=((61.9, 0.0), (0.0, 73.14)), restitution=0.0, system="US"),
}
#: Optional arguments a probe may add to each worksheet.
EXTRA_KWARGS = {
    "colm": ["heading", "rotation", "crush_angle", "g"],
    "pim": ["yaw_rate", "impulse_ratio", "impulse_ratio_pct", "crush_angle", "g", "weight", "radius_of_gyration"],
    "point_mass": ["impulse_ratio", "impulse_ratio_pct", "heading", "crush_angle", "g", "weight"],
}


class Opaque:
    """An object numpy cannot read as a number."""

    def __repr__(self) -> str:
        return "<Opaque>"


def _scalars():
    return st.one_of(
        st.none(), st.booleans(), st.text(max_size=5), st.sampled_from(["1", "0.7", "nan", "", "US"]),
        st.sampled_from([complex(1, 2), complex(1, 0), np.complex128(2 + 0j), np.datetime64("2024-01-01"),
                         np.timedelta64(5, "s"), datetime.date(2024, 1, 1), decimal.Decimal("0.7"),
                         fractions.Fraction(1, 3), b"0.7", Opaque(), np.float16(1.5), np.int64(2**62),
                         np.uint8(200), np.bool_(True), np.str_("1"), object()]),
        st.sampled_from([float("nan"), float("inf"), -float("inf"), 1e308, -1e308, 5e-324, 0.0, -0.0, 10**400]),
        finite_floats,
    )


def _arrays():
    shapes = st.sampled_from([(0,), (1,), (2,), (3,), (2, 2), (3, 1), (1, 4), (2, 3), (801,), (5, 0)])
    return st.one_of(
        st.builds(lambda s, v: np.full(s, v), shapes, st.sampled_from([1.0, 0.0, -1.0, np.nan, np.inf, 1e308, 70.0])),
        st.builds(lambda s: np.full(s, "x"), shapes),
        st.builds(lambda s: np.zeros(s, dtype=complex), shapes),
        st.builds(lambda s: np.zeros(s, dtype="datetime64[s]"), shapes),
        st.builds(lambda s: np.empty(s, dtype=object), shapes),
        st.just(np.ma.masked_array([1.0, 2.0], mask=[True, False])),
        st.just(np.array([[1.0, 2.0], [3.0]], dtype=object)),
    )


def hostile_arguments() -> st.SearchStrategy:
    """One hostile value for any worksheet argument: a scalar, an array, or a wrongly nested pair."""
    leaf = st.one_of(_scalars(), _arrays())
    return st.one_of(
        leaf,
        st.tuples(leaf, leaf),
        st.tuples(st.tuples(leaf, leaf), st.tuples(leaf, leaf)),
        st.lists(leaf, max_size=4),
        st.lists(st.lists(leaf, max_size=3), max_size=3),
        st.tuples(finite_floats, finite_floats, finite_floats),
        st.dictionaries(st.sampled_from(["x", "y"]), leaf, max_size=2),
        st.just([[1.0, [2.0, 3.0]], [4.0]]),
    )


@st.composite
def worksheet_calls(draw, worksheets=("colm", "pim", "point_mass")):
    """(worksheet name, keyword arguments): the article's call with one to three hostile arguments."""
    name = draw(st.sampled_from(list(worksheets)))
    kw = copy.deepcopy(ARTICLE_KWARGS[name])
    keys = sorted(kw) + EXTRA_KWARGS[name] + ["system", "invalid"]
    for _ in range(draw(st.integers(1, 3))):
        key = draw(st.sampled_from(keys))
        if key == "system":
            kw[key] = draw(st.one_of(st.sampled_from(["SI", "US", "si", "", "imperial"]), _scalars()))
        elif key == "invalid":
            kw[key] = draw(st.one_of(st.sampled_from(["raise", "mask", "ignore", ""]), _scalars()))
        else:
            kw[key] = draw(hostile_arguments())
    return name, kw
