"""Case files: JSON in, validated worksheet inputs, results out, in the case's units.

A case is a JSON object::

    {"method": "colm", "units": "US", "crush_angle": 0,
     "vehicles": [{"weight": 2500, "drag_factor": 0.7, "rest": [42, 52], "approach_angle": 0},
                  {"weight": 2500, "drag_factor": 0.7, "rest": [32, 36], "approach_angle": 90}]}

Every field, its unit and its valid range are listed in :data:`VEHICLE_FIELDS`
and :data:`TOP_FIELDS` (and in README). A vehicle may carry the fields of
every method, so one file can describe a collision for the COLM, PIM and
compare pages; ``method`` says which worksheet :func:`solve` runs. Unknown
fields are refused, so that a misspelt name is never silently ignored.

Every problem is a ``ValueError`` whose message starts with the path of the
field (``vehicles.1.drag_factor: must be in (0, 2]; got 0``).
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import planar, pointmass
from .units import DISPLAY_SUFFIX, check_system, convert, label, standard_gravity, to_display_speed
from .validation import describe_range, number

#: Largest case file accepted [bytes].
MAX_CASE_BYTES = 1_048_576
#: Deepest nesting of arrays and objects accepted (a valid case needs 3).
MAX_DEPTH = 8

METHODS = ("colm", "pim", "compare", "point_mass")


@dataclass(frozen=True)
class Field:
    """One case-file field: its unit kind, valid range and search range for goal seek."""

    kind: str                       # unit kind (see crashcalc.units), "text" or "angle"
    doc: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    vector: bool = False            # a two-element [x, y] list
    default: Any = None
    methods: tuple[str, ...] = METHODS
    search: tuple[float, float] | None = None   # goal-seek range in US units, when not bounded

    def range_text(self, system: str) -> str:
        return describe_range(self.low, self.high, low_open=self.low_open, high_open=self.high_open,
                              unit=label(self.kind, system) if self.kind not in ("text",) else "")


POS = dict(low=0.0, low_open=True)
NONNEG = dict(low=0.0)
COLM_LIKE = ("colm", "compare")
PIM_LIKE = ("pim", "compare")

VEHICLE_FIELDS: dict[str, Field] = {
    "name": Field("text", "label shown in tables"),
    "weight": Field("weight", "weight, US only (in SI give mass)", **POS),
    "mass": Field("mass", "mass (instead of weight)", **POS),
    "drag_factor": Field("dimensionless", "drag factor f from separation to rest", low=0.0, high=2.0,
                         low_open=True, methods=COLM_LIKE),
    "rest": Field("length", "[x, y] CG travel from separation to rest", vector=True, methods=COLM_LIKE),
    "rest_distance": Field("length", "CG travel to rest as a distance (with departure_angle)", **NONNEG,
                           methods=COLM_LIKE),
    "departure_angle": Field("angle", "direction of the travel to rest (with rest_distance)", methods=COLM_LIKE),
    "approach_angle": Field("angle", "pre-impact direction of motion", methods=COLM_LIKE),
    "rotation": Field("angle", "heading change from separation to rest (rotation check only)", default=0.0,
                      methods=COLM_LIKE),
    "heading": Field("angle", "direction the front points (COLM: default approach_angle)"),
    "yaw_inertia": Field("inertia", "yaw moment of inertia", **POS, methods=PIM_LIKE),
    "radius_of_gyration": Field("length", "yaw radius of gyration (instead of yaw_inertia)", **POS,
                                methods=PIM_LIKE),
    "impact_distance": Field("length", "distance d from the CG to the impact center C", **NONNEG,
                             methods=PIM_LIKE),
    "impact_angle": Field("angle", "angle phi from the forward axis to CG->C", methods=PIM_LIKE),
    "velocity": Field("speed", "[vx, vy] initial CG velocity", vector=True, methods=("pim", "point_mass"),
                      search=(-300.0, 300.0)),
    "speed": Field("speed", "initial speed (with direction, instead of velocity)", **NONNEG,
                   methods=("pim", "point_mass")),
    "direction": Field("angle", "initial direction of motion (with speed)", methods=("pim", "point_mass")),
    "yaw_rate": Field("yaw_rate", "initial yaw rate, counter-clockwise positive", default=0.0,
                      methods=PIM_LIKE, search=(-720.0, 720.0)),
    "length": Field("length", "overall length, for diagrams", **POS),
    "width": Field("length", "overall width, for diagrams", **POS),
}

TOP_FIELDS: dict[str, Field] = {
    "name": Field("text", "case title"),
    "notes": Field("text", "free text"),
    "method": Field("text", "colm, pim, compare or point_mass"),
    "units": Field("text", "US (default) or SI"),
    "vehicles": Field("text", "exactly two vehicle objects"),
    "crush_angle": Field("angle", "crush plane angle Gamma: direction of n, from vehicle 1 into vehicle 2",
                         default=0.0),
    "g": Field("acceleration", "gravity (default standard gravity)", **POS),
    "restitution": Field("dimensionless", "coefficient of restitution e", low=0.0, high=1.0,
                         methods=("pim", "compare", "point_mass")),
    "impulse_ratio": Field("dimensionless", "impulse ratio mu (instead of impulse_ratio_pct)",
                           methods=("pim", "compare", "point_mass"), search=(-3.0, 3.0)),
    "impulse_ratio_pct": Field("percent", "mu as a percent of the critical ratio (default 100)",
                               methods=("pim", "compare", "point_mass"), search=(-200.0, 200.0)),
}

DEFAULT_DIMENSIONS = {"US": (15.0, 6.0), "SI": (4.6, 1.8)}   # length, width for diagrams


# --------------------------------------------------------------- file level --

def load(path) -> dict:
    """Read a case file (at most 1 MB) and parse it; ``ValueError`` on any problem."""
    p = Path(path)
    try:
        size = p.stat().st_size
    except FileNotFoundError:
        raise ValueError(f"case file not found: {p}") from None
    except OSError as exc:
        raise ValueError(f"case file cannot be read: {p}: {exc.strerror}") from None
    if p.is_dir():
        raise ValueError(f"case file is a directory, not a file: {p}")
    if size > MAX_CASE_BYTES:
        raise ValueError(f"case file is {size:,} bytes; the limit is 1 MB ({MAX_CASE_BYTES:,} bytes)")
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise ValueError(f"case file cannot be read: {p}: {exc.strerror}") from None
    return parse(data)


def parse(data: bytes | str) -> dict:
    """Parse case JSON text (at most 1 MB, nesting at most :data:`MAX_DEPTH`)."""
    if isinstance(data, str):
        data = data.encode("utf-8")
    if len(data) > MAX_CASE_BYTES:
        raise ValueError(f"case is {len(data):,} bytes; the limit is 1 MB ({MAX_CASE_BYTES:,} bytes)")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"case: not UTF-8 text (byte {exc.start})") from None
    _check_depth(text)
    try:
        obj = json.loads(text, object_pairs_hook=_no_duplicates)
    except json.JSONDecodeError as exc:
        raise ValueError(f"case: not valid JSON: {exc.msg} at line {exc.lineno}, column {exc.colno}") from None
    except RecursionError:
        raise ValueError(f"case: nested deeper than {MAX_DEPTH} levels") from None
    if not isinstance(obj, dict):
        raise ValueError(f"case: must be a JSON object {{...}}; got {type(obj).__name__}")
    return obj


def _check_depth(text: str) -> None:
    """Refuse deep nesting before json.loads recurses into it (strings are skipped)."""
    depth, in_str, esc = 0, False, False
    for ch in text:
        if in_str:
            if esc:
                esc = False
            elif ch == "\\":
                esc = True
            elif ch == '"':
                in_str = False
        elif ch == '"':
            in_str = True
        elif ch in "[{":
            depth += 1
            if depth > MAX_DEPTH:
                raise ValueError(f"case: nested deeper than {MAX_DEPTH} levels")
        elif ch in "]}":
            depth -= 1


def _no_duplicates(pairs):
    out = {}
    for k, v in pairs:
        if k in out:
            raise ValueError(f"case: the key {k!r} appears twice in one object")
        out[k] = v
    return out


# ------------------------------------------------------------ field reading --

def _is_number(v) -> bool:
    return (isinstance(v, (int, float)) and not isinstance(v, bool)) or isinstance(v, np.ndarray)


class _Reader:
    """Reads and checks fields of a case, naming each by its path."""

    def __init__(self, case: dict):
        self.case = case
        self.system = self._units()
        self.method = self._method()

    def _units(self) -> str:
        u = self.case.get("units", "US")
        if u not in ("US", "SI"):
            raise ValueError(f"units: must be \"US\" or \"SI\"; got {u!r}")
        return u

    def _method(self) -> str:
        if "method" not in self.case:
            raise ValueError(f"method: missing; must be one of {', '.join(METHODS)}")
        m = self.case["method"]
        if m not in METHODS:
            raise ValueError(f"method: must be one of {', '.join(METHODS)}; got {m!r}")
        return m

    def value(self, path: str, obj: dict, key: str, spec: Field, required: bool):
        if key not in obj or obj[key] is None:
            if required:
                raise ValueError(f"{path}: missing; {spec.doc}, {spec.range_text(self.system)}")
            return spec.default
        v = obj[key]
        rng = spec.range_text(self.system)
        if spec.vector:
            if isinstance(v, np.ndarray) and v.ndim >= 1 and v.shape[0] == 2:
                parts = [v[0], v[1]]
            elif isinstance(v, list) and len(v) == 2:
                parts = v
            else:
                raise ValueError(f"{path}: must be a list of two numbers [x, y] ({label(spec.kind, self.system)}); "
                                 f"got {_short(v)}")
            out = []
            for k, item in enumerate(parts):
                if not _is_number(item):
                    raise ValueError(f"{path}.{k}: must be a number; got {_short(item)}")
                out.append(number(f"{path}.{k}", item, low=spec.low, high=spec.high,
                                  low_open=spec.low_open, high_open=spec.high_open, unit=label(spec.kind, self.system)))
            return tuple(out)
        if spec.kind == "text":
            if not isinstance(v, str):
                raise ValueError(f"{path}: must be text; got {_short(v)}")
            return v
        if not _is_number(v):
            raise ValueError(f"{path}: must be a number ({rng}); got {_short(v)}")
        return number(path, v, low=spec.low, high=spec.high, low_open=spec.low_open, high_open=spec.high_open,
                      unit=label(spec.kind, self.system))

    def top(self, key: str, required=False):
        return self.value(key, self.case, key, TOP_FIELDS[key], required)

    def vehicles(self) -> list[dict]:
        vs = self.case.get("vehicles")
        if vs is None:
            raise ValueError("vehicles: missing; must be a list of exactly two vehicle objects")
        if not isinstance(vs, list):
            raise ValueError(f"vehicles: must be a list of exactly two vehicle objects; got {_short(vs)}")
        if len(vs) != 2:
            raise ValueError(f"vehicles: must hold exactly two vehicles; got {len(vs)}")
        for i, v in enumerate(vs):
            if not isinstance(v, dict):
                raise ValueError(f"vehicles.{i}: must be an object {{...}}; got {_short(v)}")
            for k in v:
                if k not in VEHICLE_FIELDS:
                    raise ValueError(f"vehicles.{i}.{k}: unknown field; known fields are "
                                     f"{', '.join(VEHICLE_FIELDS)}")
        return vs

    def veh(self, i: int, key: str, required=False):
        return self.value(f"vehicles.{i}.{key}", self.case["vehicles"][i], key, VEHICLE_FIELDS[key], required)

    def either(self, i: int, a: str, b: str):
        """Exactly one of two alternative vehicle fields; returns (name, value)."""
        obj = self.case["vehicles"][i]
        has_a, has_b = obj.get(a) is not None, obj.get(b) is not None
        if has_a == has_b:
            which = "both" if has_a else "neither"
            raise ValueError(f"vehicles.{i}.{a}: give {a} or {b}, not {which} "
                             f"({VEHICLE_FIELDS[a].doc}, {VEHICLE_FIELDS[a].range_text(self.system)})")
        return (a, self.veh(i, a)) if has_a else (b, self.veh(i, b))


def _short(v) -> str:
    s = json.dumps(v) if not isinstance(v, np.ndarray) else repr(v)
    return s if len(s) <= 60 else s[:57] + "..."


# ---------------------------------------------------------------- preparing --

@dataclass(frozen=True)
class Prepared:
    """A validated case: the method, the unit system and the worksheet keyword arguments."""

    method: str
    system: str
    kwargs: dict
    name: str = ""
    extra: dict = field(default_factory=dict)   # second worksheet's kwargs for compare


def _mass(r: _Reader, i: int, g):
    key, val = r.either(i, "weight", "mass")
    if key == "weight" and r.system == "SI":
        raise ValueError(f"vehicles.{i}.weight: in SI units give mass in kg (weight, in lb, is for US units)")
    return val / g if key == "weight" else val


def _colm_kwargs(r: _Reader, g) -> dict:
    m = [_mass(r, i, g) for i in (0, 1)]
    f = [r.veh(i, "drag_factor", True) for i in (0, 1)]
    th = [r.veh(i, "approach_angle", True) for i in (0, 1)]
    kw = dict(mass=tuple(m), drag_factor=tuple(f), approach_angle=tuple(th), g=g, system=r.system,
              crush_angle=r.top("crush_angle"))
    travel = []                                   # per vehicle: ("rest", [x, y]) or ("polar", (d, phi))
    for i in (0, 1):
        key, val = r.either(i, "rest", "rest_distance")
        if key == "rest":
            if r.case["vehicles"][i].get("departure_angle") is not None:
                raise ValueError(f"vehicles.{i}.departure_angle: give it with rest_distance, not with rest")
            travel.append(("rest", val))
        else:
            travel.append(("polar", (val, r.veh(i, "departure_angle", True))))
    forms = {form for form, _ in travel}
    if forms == {"polar"}:
        kw["rest_distance"] = tuple(d for _, (d, _) in travel)
        kw["departure_angle_deg"] = tuple(a for _, (_, a) in travel)
    else:                                         # x, y offsets (mixed forms are written as offsets too)
        from .geometry import polar
        kw["rest"] = tuple(val if form == "rest" else polar(*val) for form, val in travel)
    heads = [r.veh(i, "heading") for i in (0, 1)]
    kw["heading"] = tuple(h if h is not None else t for h, t in zip(heads, th))
    kw["rotation"] = tuple(r.veh(i, "rotation") for i in (0, 1))
    return kw


def _ratio_kwargs(r: _Reader) -> dict:
    mu, pct = r.top("impulse_ratio"), r.top("impulse_ratio_pct")
    if mu is not None and pct is not None:
        raise ValueError("impulse_ratio: give impulse_ratio or impulse_ratio_pct, not both")
    return {"impulse_ratio": mu} if mu is not None else {"impulse_ratio_pct": 100.0 if pct is None else pct}


def _velocity(r: _Reader, i: int):
    key, val = r.either(i, "velocity", "speed")
    if key == "velocity":
        if r.case["vehicles"][i].get("direction") is not None:
            raise ValueError(f"vehicles.{i}.direction: give it with speed, not with velocity")
        return val
    from .geometry import polar
    return polar(val, r.veh(i, "direction", True))


def _pim_kwargs(r: _Reader, g, velocity=None, heading_default=None) -> dict:
    m = [_mass(r, i, g) for i in (0, 1)]
    kw = dict(mass=tuple(m), g=g, system=r.system, crush_angle=r.top("crush_angle"),
              restitution=r.top("restitution", True), **_ratio_kwargs(r))
    inert = [r.either(i, "yaw_inertia", "radius_of_gyration") for i in (0, 1)]
    if all(k == "yaw_inertia" for k, _ in inert):
        kw["yaw_inertia"] = tuple(v for _, v in inert)
    else:
        kw["yaw_inertia"] = tuple(v if k == "yaw_inertia" else m[i] * v * v for i, (k, v) in enumerate(inert))
    heads = []
    for i in (0, 1):
        h = r.veh(i, "heading", heading_default is None)
        heads.append(h if h is not None else heading_default[i])
    kw["heading"] = tuple(heads)
    kw["impact_distance"] = tuple(r.veh(i, "impact_distance", True) for i in (0, 1))
    kw["impact_angle"] = tuple(r.veh(i, "impact_angle", True) for i in (0, 1))
    kw["velocity"] = velocity if velocity is not None else tuple(_velocity(r, i) for i in (0, 1))
    kw["yaw_rate"] = tuple(r.veh(i, "yaw_rate") for i in (0, 1))
    return kw


def _point_mass_kwargs(r: _Reader, g) -> dict:
    m = [_mass(r, i, g) for i in (0, 1)]
    vel = tuple(_velocity(r, i) for i in (0, 1))
    kw = dict(mass=tuple(m), g=g, system=r.system, crush_angle=r.top("crush_angle"), velocity=vel,
              restitution=r.top("restitution", True), **_ratio_kwargs(r))
    heads = [r.veh(i, "heading") for i in (0, 1)]
    if any(h is not None for h in heads):
        from .geometry import direction
        kw["heading"] = tuple(h if h is not None else direction(*vel[i]) for i, h in enumerate(heads))
    return kw


def prepare(case: dict) -> Prepared:
    """Validate a parsed case and turn it into worksheet keyword arguments."""
    if not isinstance(case, dict):
        raise ValueError(f"case: must be a JSON object; got {_short(case)}")
    for k in case:
        if k not in TOP_FIELDS:
            raise ValueError(f"{k}: unknown field; known top-level fields are {', '.join(TOP_FIELDS)}")
    r = _Reader(case)
    r.vehicles()
    name = r.top("name") or ""
    r.top("notes")
    for i in (0, 1):
        for k in ("name",):
            r.veh(i, k)
        for k in ("length", "width"):
            r.veh(i, k)
    g = r.top("g")
    g = standard_gravity(r.system) if g is None else g
    if r.method == "colm":
        return Prepared("colm", r.system, _colm_kwargs(r, g), name)
    if r.method == "pim":
        return Prepared("pim", r.system, _pim_kwargs(r, g), name)
    if r.method == "point_mass":
        return Prepared("point_mass", r.system, _point_mass_kwargs(r, g), name)
    ckw = _colm_kwargs(r, g)
    return Prepared("compare", r.system, ckw, name, extra={"pim": _pim_kwargs(r, g, velocity=(), heading_default=ckw["approach_angle"])})


# ------------------------------------------------------------------ solving --

def run(prep: Prepared, invalid: str = "raise"):
    """Run the worksheet(s) of a prepared case; returns a result, or a dict of two for compare."""
    if prep.method == "colm":
        return pointmass.colm(**prep.kwargs, invalid=invalid)
    if prep.method == "pim":
        return planar.pim(**prep.kwargs, invalid=invalid)
    if prep.method == "point_mass":
        return pointmass.impact(**prep.kwargs, invalid=invalid)
    colm_res = pointmass.colm(**prep.kwargs, invalid=invalid)
    v = colm_res.impact_velocity
    pim_kw = dict(prep.extra["pim"], velocity=((v[0, 0], v[0, 1]), (v[1, 0], v[1, 1])))
    return {"colm": colm_res, "pim": planar.pim(**pim_kw, invalid=invalid)}


def solve(case: dict, invalid: str = "raise") -> dict:
    """Validate, solve and report a parsed case as a JSON-ready dict in the case's units."""
    prep = prepare(case)
    return report(prep, run(prep, invalid))


# ---------------------------------------------------------------- reporting --

SPEED_KEYS = ("separation_speed", "impact_speed", "initial_speed", "speed", "delta_v", "edr_delta_v")
HIDDEN = ("system", "flags", "valid")


def _plain(v):
    """numpy -> JSON-ready Python values; -0.0 becomes 0.0."""
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, np.ndarray):
        return _plain(v.tolist()) if v.ndim else _plain(v.item())
    if isinstance(v, (np.floating, float)):
        f = float(v)
        return f + 0.0 if math.isfinite(f) else None
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    return v


def result_dict(result, system: str) -> dict:
    """A worksheet result as a dict (numpy values kept), with display speeds added."""
    d = {k: v for k, v in result.to_dict().items() if k not in HIDDEN}
    suffix = DISPLAY_SUFFIX[system]
    for k in SPEED_KEYS:
        if k in d:
            d[k + suffix] = to_display_speed(d[k], system)
    return d


def body_dict(prep: Prepared, result) -> dict:
    """The result part of a report (numpy values kept): one result dict, or colm, pim and both warnings."""
    if prep.method != "compare":
        return result_dict(result, prep.system)
    body = {"colm": result_dict(result["colm"], prep.system), "pim": result_dict(result["pim"], prep.system)}
    body["warnings"] = ([dict(w, source="colm") for w in body["colm"]["warnings"]]
                        + [dict(w, source="pim") for w in body["pim"]["warnings"]])
    return body


def report(prep: Prepared, result) -> dict:
    """JSON-ready report of a solved case."""
    head = {"name": prep.name, "method": prep.method, "units": prep.system, "unit_labels": unit_labels(prep.system)}
    return _plain({**head, **body_dict(prep, result)})


def unit_labels(system: str) -> dict:
    kinds = ("mass", "length", "speed", "speed_display", "acceleration", "inertia", "energy", "impulse",
             "angle", "yaw_rate")
    return {k: label(k, system) for k in kinds}


# --------------------------------------------------------------- conversion --

def convert_case(case: dict, units: str) -> dict:
    """The same collision written in the other unit system (pint factors; physics unchanged).

    A US ``weight`` becomes an SI ``mass`` (weight / g); an SI ``mass`` becomes a
    US ``weight`` (mass x g), so that a round trip returns the original fields.
    """
    check_system(units)
    src = case.get("units", "US")
    check_system(src)
    out = copy.deepcopy(case)
    out["units"] = units
    if src == units:
        return out
    g_src = case.get("g")
    g_src = standard_gravity(src) if g_src is None else float(g_src)
    g_dst = convert(g_src, "acceleration", src, units)
    if "g" in case and case["g"] is not None:
        out["g"] = g_dst
    for key, spec in TOP_FIELDS.items():
        if key in out and key != "g" and _is_number(out[key]):
            out[key] = convert(out[key], spec.kind, src, units)
    for i, veh in enumerate(out.get("vehicles", []) if isinstance(out.get("vehicles"), list) else []):
        if not isinstance(veh, dict):
            continue
        for key in list(veh):
            spec = VEHICLE_FIELDS.get(key)
            val = veh[key]
            if spec is None or spec.kind == "text" or val is None:
                continue
            if key == "weight":
                mass = convert(val / g_src, "mass", src, units)
                del veh["weight"]
                if units == "US":
                    veh["weight"] = mass * g_dst
                else:
                    veh["mass"] = mass
            elif key == "mass" and units == "US":
                del veh["mass"]
                veh["weight"] = convert(val, "mass", src, units) * g_dst
            elif spec.vector and isinstance(val, list):
                veh[key] = [convert(x, spec.kind, src, units) if _is_number(x) else x for x in val]
            elif _is_number(val):
                veh[key] = convert(val, spec.kind, src, units)
    return out


# ----------------------------------------------------------------- paths --

def get_path(obj, path: str):
    """Value at a dotted path like ``vehicles.0.drag_factor`` or ``impact_speed.1``."""
    cur = obj
    for part in path.split("."):
        if isinstance(cur, dict):
            if part not in cur:
                raise KeyError(part)
            cur = cur[part]
        elif isinstance(cur, (list, tuple)) or (isinstance(cur, np.ndarray) and cur.ndim):
            try:
                idx = int(part)
            except ValueError:
                raise KeyError(part) from None
            if not 0 <= idx < len(cur):
                raise KeyError(part)
            cur = cur[idx]
        else:
            raise KeyError(part)
    return cur


def set_path(obj, path: str, value):
    """Set the value at a dotted path (the containers must exist)."""
    parts = path.split(".")
    cur = obj
    for part in parts[:-1]:
        cur = cur[int(part)] if isinstance(cur, list) else cur[part]
    last = parts[-1]
    if isinstance(cur, list):
        cur[int(last)] = value
    else:
        cur[last] = value
    return obj


def field_for(path: str) -> Field:
    """The :class:`Field` describing a case path (``vehicles.0.rest.1`` -> rest)."""
    parts = path.split(".")
    if len(parts) >= 3 and parts[0] == "vehicles" and parts[1] in ("0", "1"):
        spec = VEHICLE_FIELDS.get(parts[2])
        if spec is not None and (len(parts) == 3 or (spec.vector and len(parts) == 4 and parts[3] in ("0", "1"))):
            return spec
    elif len(parts) == 1 and parts[0] in TOP_FIELDS:
        return TOP_FIELDS[parts[0]]
    raise ValueError(f"{path}: not a numeric case field (examples: vehicles.0.drag_factor, "
                     "vehicles.1.rest.0, restitution)")
