"""Session state of the workbench: the cases, the sidebar, the URL, upload and download.

The session holds ONE case per sheet family, each a valid crashcalc case dict
in the current unit system: ``cases["colm"]`` (method colm, the article's
Fig. 3 inputs) and ``cases["pim"]`` (method pim, Figs. 8 and 10). The case
dicts are the source of truth; widgets are views of them.

Widgets are keyed ``w{generation}:{slot}:{path}`` (``w3:colm:vehicles.0.drag_factor``)
and seeded from the case when their key is new. Whatever replaces a case
(an example, an upload, a unit switch, goal seek, a change of input form)
bumps the generation, so that every widget is seeded afresh from the new case
on the next run. At the start of every run :func:`pull_widgets` writes the
current widget values back into the cases, so the sidebar's download and the
URL always hold what the page shows.

The cases also live in the page URL (``?units=US&colm=...&pim=...``: base64url
of zlib-compressed JSON) so that a link reopens the same session. A link that
cannot be read shows an error and the defaults, never a traceback.
"""

from __future__ import annotations

import base64
import binascii
import copy
import json
import math
import zlib
from pathlib import Path
from typing import Mapping

import streamlit as st

from crashcalc import case as cs
from crashcalc.geometry import direction, polar
from crashcalc.units import standard_gravity

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES_DIR = ROOT / "examples"
SLOTS = ("colm", "pim")

#: Sidebar examples: name -> (COLM sheet case, PIM sheet case), files in examples/.
EXAMPLES = {
    "Example 1": ("colm_example1", "pim_example1"),
    "Example 1 continued": ("colm_example1_continued", "pim_example1"),
    "Example 2": ("colm_example1_continued", "pim_example2"),
}
EXAMPLE_NOTES = {
    "Example 1": "COLM with f = 0.70 for both vehicles (e < 0); PIM sheet of Fig. 8",
    "Example 1 continued": "COLM sheet of Fig. 3 (f1 solved for e = 0); PIM sheet of Fig. 8",
    "Example 2": "COLM sheet of Fig. 3; PIM sheet of Fig. 10 (C over the rear wheel of Veh 2)",
}
DEFAULT_EXAMPLE = "Example 1 continued"

#: Longest encoded case accepted from the URL [characters].
MAX_URL_PARAM = 16_384

#: Fields that only one sheet family uses (moved apart when a compare case is split).
COLM_ONLY = ("drag_factor", "rest", "rest_distance", "departure_angle", "approach_angle", "rotation")
PIM_ONLY = ("yaw_inertia", "radius_of_gyration", "impact_distance", "impact_angle", "yaw_rate",
            "velocity", "speed", "direction")
PIM_TOP = ("restitution", "impulse_ratio", "impulse_ratio_pct")
#: PIM fields a compare case takes from the PIM sheet (the rest comes from the COLM sheet).
PIM_INTO_COMPARE = ("yaw_inertia", "radius_of_gyration", "heading", "impact_distance", "impact_angle",
                    "yaw_rate", "length", "width")


# ============================================================ pure functions ==

def load_example(name: str) -> dict[str, dict]:
    """The two cases of a sidebar example, as read from examples/*.json."""
    if name not in EXAMPLES:
        raise ValueError(f"example: must be one of {', '.join(EXAMPLES)}; got {name!r}")
    colm_file, pim_file = EXAMPLES[name]
    return {"colm": cs.load(EXAMPLES_DIR / f"{colm_file}.json"), "pim": cs.load(EXAMPLES_DIR / f"{pim_file}.json")}


def canonical_json(case: dict) -> str:
    """Compact JSON of a case (the cache key of its solution)."""
    return json.dumps(case, separators=(",", ":"), allow_nan=False, ensure_ascii=False)


def encode_case(case: dict) -> str:
    """URL-safe text of a case: base64url (no padding) of zlib-compressed compact JSON."""
    raw = zlib.compress(canonical_json(case).encode("utf-8"), 9)
    return base64.urlsafe_b64encode(raw).decode("ascii").rstrip("=")


def decode_case(text: str) -> dict:
    """Inverse of :func:`encode_case`; ``ValueError`` for anything that is not an encoded case."""
    if not isinstance(text, str) or not text:
        raise ValueError("empty")
    if len(text) > MAX_URL_PARAM:
        raise ValueError(f"{len(text):,} characters; the limit is {MAX_URL_PARAM:,}")
    try:
        raw = base64.urlsafe_b64decode(text + "=" * (-len(text) % 4))
    except (binascii.Error, ValueError):
        raise ValueError("not base64url text") from None
    inflater = zlib.decompressobj()
    try:
        data = inflater.decompress(raw, cs.MAX_CASE_BYTES + 1)
    except zlib.error:
        raise ValueError("not zlib-compressed data") from None
    if len(data) > cs.MAX_CASE_BYTES or inflater.unconsumed_tail:
        raise ValueError(f"expands beyond the 1 MB ({cs.MAX_CASE_BYTES:,} bytes) case limit")
    if not inflater.eof:
        raise ValueError("truncated")
    return cs.parse(data)


def check_slot(case: dict, slot: str) -> dict:
    """``case`` if it is a valid case of the sheet family ``slot`` (``ValueError`` if not)."""
    prep = cs.prepare(case)
    if prep.method != slot:
        raise ValueError(f"method: the {slot} sheet needs method \"{slot}\"; got \"{prep.method}\"")
    return case


def split_case(case: dict) -> dict[str, dict]:
    """An uploaded case -> the sheet cases it fills: colm -> colm, pim -> pim, compare -> both.

    A compare case gives the COLM sheet its COLM fields, and the PIM sheet its
    PIM fields with the COLM solution's impact velocities as initial
    velocities (as the article builds Table 1).
    """
    prep = cs.prepare(case)
    if prep.method in SLOTS:
        return {prep.method: normalize_forms(copy.deepcopy(case))}
    if prep.method != "compare":
        raise ValueError(f"method: \"{prep.method}\" has no sheet in the workbench; "
                         "upload a colm, pim or compare case")
    colm_res = cs.run(prep)["colm"]
    colm = copy.deepcopy(case)
    colm["method"] = "colm"
    for key in PIM_TOP:
        colm.pop(key, None)
    for veh in colm["vehicles"]:
        for key in PIM_ONLY:
            veh.pop(key, None)
    pim = copy.deepcopy(case)
    pim["method"] = "pim"
    for i, veh in enumerate(pim["vehicles"]):
        if veh.get("heading") is None:
            veh["heading"] = veh.get("approach_angle")
        for key in COLM_ONLY:
            veh.pop(key, None)
        veh["velocity"] = [float(colm_res.impact_velocity[i, 0]), float(colm_res.impact_velocity[i, 1])]
    pim["name"] = f"{case.get('name') or 'Uploaded case'} (planar)"
    return {"colm": check_slot(normalize_forms(colm), "colm"), "pim": check_slot(normalize_forms(pim), "pim")}


def compare_case(colm: dict, pim: dict) -> dict:
    """The compare case of the two sheets: COLM fields and masses from the COLM sheet; yaw
    inertia, heading, C, yaw rate, e, mu and Gamma from the PIM sheet."""
    if colm.get("units", "US") != pim.get("units", "US"):
        raise ValueError("units: the COLM and PIM sheets must be in the same unit system")
    out = copy.deepcopy(colm)
    out["method"] = "compare"
    names = [colm.get("name") or "COLM sheet", pim.get("name") or "PIM sheet"]
    out["name"] = f"{names[0]} vs {names[1]}"
    out.pop("notes", None)
    for key in (*PIM_TOP, "crush_angle"):
        out.pop(key, None)
        if pim.get(key) is not None:
            out[key] = pim[key]
    for vc, vp in zip(out["vehicles"], pim["vehicles"]):
        for key in PIM_INTO_COMPARE:
            vc.pop(key, None)
            if vp.get(key) is not None:
                vc[key] = copy.deepcopy(vp[key])
    return out


def convert_cases(cases: Mapping[str, dict], units: str, us_forms: dict | None = None) -> dict[str, dict]:
    """Both cases in ``units`` (crashcalc.case.convert_case: the physics is unchanged).

    ``us_forms`` remembers, per slot and vehicle, whether the US case gave
    ``mass`` rather than ``weight``; converting back to US restores that form.
    """
    out = {}
    for slot, case in cases.items():
        new = cs.convert_case(case, units)
        if units == "US" and us_forms and case.get("units") != "US":
            g = new.get("g") or standard_gravity("US")
            for i, veh in enumerate(new.get("vehicles", [])):
                if us_forms.get(slot, {}).get(i) == "mass" and veh.get("weight") is not None:
                    veh["mass"] = veh.pop("weight") / g
        out[slot] = new
    return out


def us_mass_forms(cases: Mapping[str, dict]) -> dict:
    """Per slot and vehicle: "mass" or "weight", as given in US cases (see :func:`convert_cases`)."""
    forms = {}
    for slot, case in cases.items():
        if case.get("units", "US") == "US":
            forms[slot] = {i: ("mass" if v.get("mass") is not None else "weight")
                           for i, v in enumerate(case.get("vehicles", []))}
    return forms


def cases_from_query(params: Mapping[str, str], defaults: dict[str, dict]) -> tuple[dict[str, dict], list[str]]:
    """Cases from the URL's query parameters, each slot falling back to its default; plus errors."""
    out, errors = {}, []
    for slot in SLOTS:
        text = params.get(slot)
        if text is None:
            out[slot] = defaults[slot]
            continue
        try:
            out[slot] = normalize_forms(check_slot(decode_case(text), slot))
        except ValueError as exc:
            errors.append(f"{slot}: {exc}")
            out[slot] = defaults[slot]
    units = params.get("units")
    if units is not None and units not in ("US", "SI"):
        errors.append(f"units: must be US or SI; got {units[:20]!r}")
        units = None
    units = units or out["colm"].get("units", "US")
    return convert_cases(out, units), errors


def query_params_for(cases: Mapping[str, dict], units: str) -> dict[str, str]:
    return {"units": units, **{slot: encode_case(cases[slot]) for slot in SLOTS}}


# ================================================== forms of the inputs ==

def gravity(case: dict) -> float:
    g = case.get("g")
    return float(g) if g is not None else standard_gravity(case.get("units", "US"))


def size_form(case: dict) -> str:
    return "mass" if case["vehicles"][0].get("mass") is not None or case.get("units") == "SI" else "weight"


def to_size_form(case: dict, form: str) -> None:
    """Every vehicle given by weight (US only) or by mass; m = W / g."""
    g = gravity(case)
    for veh in case["vehicles"]:
        if form == "mass" and veh.get("weight") is not None:
            veh["mass"] = veh.pop("weight") / g
        elif form == "weight" and veh.get("mass") is not None:
            veh["weight"] = veh.pop("mass") * g


def rest_form(case: dict) -> str:
    return "polar" if case["vehicles"][0].get("rest_distance") is not None else "xy"


def _to_polar_or_xy(case: dict, form: str, xy: str, length: str, angle: str) -> None:
    """Write each vehicle's ``xy`` pair as ``length`` and ``angle`` (form "polar"), or back (form "xy")."""
    for veh in case["vehicles"]:
        if form == "polar" and veh.get(xy) is not None:
            x, y = veh.pop(xy)
            veh[length] = float(math.hypot(x, y))
            veh[angle] = float(direction(x, y))
        elif form == "xy" and veh.get(length) is not None:
            x, y = polar(veh.pop(length), veh.pop(angle, 0.0))
            veh[xy] = [float(x), float(y)]


def to_rest_form(case: dict, form: str) -> None:
    """Travel to rest as [x, y] or as distance and departure angle (crashcalc.geometry)."""
    _to_polar_or_xy(case, form, "rest", "rest_distance", "departure_angle")


def velocity_form(case: dict) -> str:
    return "polar" if case["vehicles"][0].get("speed") is not None else "xy"


def to_velocity_form(case: dict, form: str) -> None:
    """Initial velocity as [vx, vy] or as speed and direction."""
    _to_polar_or_xy(case, form, "velocity", "speed", "direction")


def inertia_form(case: dict) -> str:
    return "radius" if case["vehicles"][0].get("radius_of_gyration") is not None else "inertia"


def to_inertia_form(case: dict, form: str) -> None:
    """Yaw inertia I or radius of gyration k; I = m k^2 with the mass crashcalc uses."""
    masses = cs.prepare(case).kwargs["mass"]
    for m, veh in zip(masses, case["vehicles"]):
        if form == "radius" and veh.get("yaw_inertia") is not None:
            veh["radius_of_gyration"] = float(math.sqrt(veh.pop("yaw_inertia") / float(m)))
        elif form == "inertia" and veh.get("radius_of_gyration") is not None:
            veh["yaw_inertia"] = float(m) * float(veh.pop("radius_of_gyration")) ** 2


def ratio_form(case: dict) -> str:
    return "absolute" if case.get("impulse_ratio") is not None else "percent"


def to_ratio_form(case: dict, form: str) -> None:
    """mu as a percent of mu_0 or as a value: the other form is read from crashcalc's solution."""
    if form == ratio_form(case):
        return
    res = cs.run(cs.prepare(case))
    if form == "absolute":
        case.pop("impulse_ratio_pct", None)
        case["impulse_ratio"] = float(res.impulse_ratio)
    else:
        case.pop("impulse_ratio", None)
        case["impulse_ratio_pct"] = float(res.impulse_ratio_pct)


def to_heading_form(case: dict, form: str) -> None:
    """COLM headings: the approach directions (no heading field) or given separately."""
    for veh in case["vehicles"]:
        if form == "approach":
            veh.pop("heading", None)
        elif veh.get("heading") is None:
            veh["heading"] = veh.get("approach_angle", 0.0)


def heading_form(case: dict) -> str:
    return "given" if any(v.get("heading") is not None for v in case["vehicles"]) else "approach"


def normalize_forms(case: dict) -> dict:
    """Give both vehicles the same input form as vehicle 1 (an uploaded file may mix them), so the
    page can show one set of fields; the physics is unchanged."""
    vehicles = case.get("vehicles") or []
    if case.get("units", "US") == "US":
        to_size_form(case, size_form(case))
    if any(v.get("rest") is not None or v.get("rest_distance") is not None for v in vehicles):
        to_rest_form(case, rest_form(case))
    if any(v.get("velocity") is not None or v.get("speed") is not None for v in vehicles):
        to_velocity_form(case, velocity_form(case))
    if any(v.get("yaw_inertia") is not None or v.get("radius_of_gyration") is not None for v in vehicles):
        to_inertia_form(case, inertia_form(case))
    if case.get("method") == "colm":
        to_heading_form(case, heading_form(case))
    return case


# ============================================================ session state ==

def init() -> None:
    """First run of a session: cases from the URL or the default example; then pull widgets."""
    ss = st.session_state
    if "cases" not in ss:
        defaults = load_example(DEFAULT_EXAMPLE)
        ss.gen = 0
        ss.flash = []
        ss.us_forms = {}
        params = {k: st.query_params.get(k) for k in ("units", *SLOTS) if k in st.query_params}
        if params:
            cases, errors = cases_from_query(params, defaults)
            if errors:
                flash("error", "The link's cases could not all be read, so defaults are shown for: "
                      + "; ".join(errors) + f". Defaults: {DEFAULT_EXAMPLE}.")
        else:
            cases = defaults
        ss.cases = cases
        ss.units = cases["colm"].get("units", "US")
        ss.us_forms = us_mass_forms(cases)
    pull_widgets()


def require_app() -> None:
    """Make sure app.py ran in this run (a page's first call).

    Streamlit treats an app that has a ``pages/`` folder as a legacy multipage
    app until some run calls ``st.navigation``. So the first run after a server
    start that opens a page's URL directly (a shared link to /pim, say) would
    run the page alone: no sidebar, no cases. That mode is a class flag of
    Streamlit's PagesManager; switching it off and rerunning makes app.py route
    the same URL. Should the flag ever move, the page still initialises the
    session itself.
    """
    try:
        from streamlit.runtime.pages_manager import PagesManager
    except ImportError:     # pragma: no cover - a future Streamlit without the legacy mode
        PagesManager = None
    if PagesManager is not None and PagesManager.uses_pages_directory:
        PagesManager.uses_pages_directory = False
        st.rerun()
    if "cases" not in st.session_state:
        init()


def cases() -> dict[str, dict]:
    return st.session_state.cases


def units() -> str:
    return st.session_state.units


def widget_key(slot: str, path: str) -> str:
    return f"w{st.session_state.gen}:{slot}:{path}"


def control_key(slot: str, name: str) -> str:
    """Key of a control that is not a case field (a choice of input form, say)."""
    return f"c{st.session_state.gen}:{slot}:{name}"


def bump() -> None:
    """Forget every widget: they are seeded again from the cases on the next run."""
    st.session_state.gen += 1


def pull_widgets() -> None:
    """Write the current widget values of this generation into the cases."""
    ss = st.session_state
    prefix = f"w{ss.gen}:"
    for key in list(ss.keys()):
        if not isinstance(key, str) or not key.startswith(prefix):
            continue
        slot, path = key[len(prefix):].split(":", 1)
        if slot in ss.cases and ss[key] is not None:
            try:
                cs.set_path(ss.cases[slot], path, ss[key])
            except (KeyError, IndexError, TypeError, ValueError):
                pass    # a field of another input form; its widget is gone after this run


def replace_cases(new: Mapping[str, dict], units_: str | None = None) -> None:
    """Put new cases in the session (converted to the session's units) and reseed the widgets."""
    ss = st.session_state
    target = units_ or ss.units
    merged = {**ss.cases, **{k: copy.deepcopy(v) for k, v in new.items()}}
    ss.us_forms = {**ss.us_forms, **us_mass_forms({k: v for k, v in merged.items() if k in new})}
    ss.cases = convert_cases(merged, target, ss.us_forms)
    ss.units = target
    bump()


def flash(kind: str, text: str, slot: str | None = None) -> None:
    """A message shown once at the top of the next page run (kind: success, info, warning, error)."""
    st.session_state.flash.append({"kind": kind, "text": text, "slot": slot})


def show_flash(slot: str | None, with_global: bool = True) -> None:
    """Show (once) the messages for ``slot``, and the global ones unless ``with_global`` is False."""
    keep = []
    for msg in st.session_state.get("flash", []):
        if msg["slot"] == slot or (with_global and msg["slot"] is None):
            getattr(st, msg["kind"])(msg["text"])
        else:
            keep.append(msg)
    st.session_state.flash = keep


# ================================================================ solving ==

@st.cache_data(max_entries=256, show_spinner=False)
def _solve_json(case_json: str):
    return cs.run(cs.prepare(json.loads(case_json)))


def solve(case: dict):
    """The crashcalc result of a case (cached on its JSON); ``ValueError`` if refused."""
    return _solve_json(canonical_json(case))


# ================================================================= sidebar ==

def sidebar(page: str | None) -> None:
    """Units, examples, upload, download of the page's case, and the shareable link."""
    with st.sidebar:
        st.radio("Units", ("US", "SI"), key=f"units{st.session_state.gen}", index=("US", "SI").index(units()),
                 horizontal=True, on_change=_on_units, args=(f"units{st.session_state.gen}",),
                 help="US: lb, ft, ft/s (mph). SI: kg, m, m/s (km/h). Switching converts both sheets' cases; "
                      "the physics stays the same.")
        st.selectbox("Example to load", tuple(EXAMPLES), key="example_choice",
                     index=tuple(EXAMPLES).index(DEFAULT_EXAMPLE),
                     help="\n".join(f"{k}: {v}." for k, v in EXAMPLE_NOTES.items()))
        st.button("Load example", on_click=_on_load_example, width="stretch", key="load_example",
                  help="Replaces the COLM and the PIM sheet's cases with the article's example.")
        key = f"upload{st.session_state.gen}"
        st.file_uploader("Open a case file (JSON)", type=["json"], key=key, on_change=_on_upload, args=(key,),
                         help="A crashcalc case (at most 1 MB). A colm case fills the COLM sheet, a pim case "
                              "the PIM sheet, a compare case both.")
        _download(page)
        st.caption("The address bar holds this session's cases: copy it to share or bookmark them.")


def _download(page: str | None) -> None:
    from .export import file_stem

    if page in SLOTS:
        case = cases()[page]
        label = f"Download the {page.upper()} case (JSON)"
    elif page == "compare":
        try:
            case = compare_case(cases()["colm"], cases()["pim"])
        except ValueError:
            return
        label = "Download the compare case (JSON)"
    else:
        return
    st.download_button(label, data=json.dumps(case, indent=2, ensure_ascii=False),
                       file_name=f"{file_stem(case)}.json", mime="application/json",
                       on_click="ignore", width="stretch", key=f"download_case_{page}")


def _on_units(key: str) -> None:
    pull_widgets()
    new = st.session_state[key]
    if new != units():
        ss = st.session_state
        if new == "SI":
            ss.us_forms = us_mass_forms(ss.cases)
        ss.cases = convert_cases(ss.cases, new, ss.us_forms)
        ss.units = new
        bump()


def _on_load_example() -> None:
    name = st.session_state.get("example_choice", DEFAULT_EXAMPLE)
    try:
        new = load_example(name)
    except ValueError as exc:
        flash("error", str(exc))
        return
    replace_cases(new)
    flash("success", f"Loaded {name}: {EXAMPLE_NOTES[name]}.")


def import_upload(data: bytes) -> dict[str, dict]:
    """Parse, validate and split an uploaded case file (``ValueError`` with crashcalc's message)."""
    return split_case(cs.parse(data))


def _on_upload(key: str) -> None:
    pull_widgets()
    up = st.session_state.get(key)
    if up is None:
        return
    try:
        new = import_upload(up.getvalue())
    except ValueError as exc:
        flash("error", f"{up.name} was not loaded: {exc}")
        bump()
        return
    first = next(iter(new.values()))
    replace_cases(new, first.get("units", "US"))
    filled = " and ".join(s.upper() for s in new)
    flash("success", f"Opened {up.name} on the {filled} sheet{'s' if len(new) > 1 else ''}.")


def write_query_params() -> None:
    """Put the cases in the URL (only when they changed)."""
    try:
        params = query_params_for(cases(), units())
    except ValueError:
        return          # a case holding NaN cannot be encoded; keep the last good link
    if st.query_params.to_dict() != params:
        st.query_params.from_dict(params)
