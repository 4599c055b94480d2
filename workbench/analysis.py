"""What the analysis pages (Reconstruct, Uncertainty, What-if) share: the inputs and results they name, in
the sheets' words; how their numbers are shown; the article's examples they start from.

No widgets here but the example buttons: the pages are :mod:`pages.reconstruct`, :mod:`pages.uncertainty`
and :mod:`pages.whatif`; the blocks they edit are declared in :mod:`crashcalc.case.blocks`.

Labels. A case path is labelled from its field's declaration (``vehicles.0.speed`` -> "Initial speed v,
veh 1"), a result path from the sheet table that shows it (``velocity.0.0`` -> "Vx, veh 1 · Final
velocity"), so that a page names every quantity as the sheets do; units follow in brackets.
"""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass
from functools import lru_cache

import streamlit as st

from crashcalc import case as cs
from crashcalc.case.blocks import PER_VEHICLE_KINDS, kind_path
from crashcalc.case.model import TOP_FIELDS, VEHICLE_FIELDS

from . import events, examples, navigation, session, sheet_choice, sheets
from .sheets import Fmt
from .text import plain
from .workspace import SHEET_TITLES, canonical_json

#: Numeric case fields the analysis pages do not offer: the outlines only draw the vehicles, g is physics.
NOT_OFFERED = ("length", "width", "g")
#: Names of the components of a vector field.
COMPONENTS = {"rest": ("x", "y"), "velocity": ("vx", "vy"), "impact_point": ("forward", "left")}
#: Decimals a value of each unit kind is shown with on the analysis pages.
DECIMALS = {"speed": 2, "speed_display": 1, "angle": 1, "yaw_rate": 1, "dimensionless": 3, "percent": 1,
            "energy": 0, "length": 2, "mass": 2, "weight": 0, "inertia": 0, "acceleration": 3, "impulse": 1,
            "length^2": 3, "mass^2": 0, "momentum": 0}
#: Each named evidence kind: its label and unit kind (:data:`crashcalc.case.blocks.EVIDENCE_KINDS`).
KIND_LABELS = {"speed": ("Separation speed", "speed"), "direction": ("Separation direction", "angle"),
               "yaw_rate": ("Post-impact yaw rate", "yaw_rate"), "delta_v": ("\u0394V", "speed"),
               "edr_delta_v": ("EDR \u0394V, \u0394V cos(PDOF) (Eq. 33)", "speed"),
               "energy_loss": ("Kinetic energy loss", "energy")}


def fmt(kind: str, extra: int = 0) -> Fmt:
    """How a value of unit kind ``kind`` is shown (``extra`` more decimals)."""
    decimals = DECIMALS.get(kind, 3) + extra
    return Fmt(decimals, thousands=kind in ("energy", "weight", "inertia", "mass^2", "momentum"))


def unit(kind: str, system: str) -> str:
    return sheets.unit_text(kind, system)


def bracket(text: str, kind: str, system: str) -> str:
    """``text [unit]`` (no brackets for a quantity without a unit)."""
    u = unit(kind, system)
    return f"{text} [{u}]" if u else text


# ------------------------------------------------------------------ block columns --

def declared(record: type, name: str, system: str, **kw):
    """A grid :class:`~workbench.widgets.Column` for field ``name`` of a block's record type (dotted for a
    vector component: ``rest.0``), its label, unit and help taken from the field's declaration
    (:mod:`crashcalc.case.blocks`); ``kw`` overrides what the column is."""
    from crashcalc.case.schema import fields_of

    from .widgets import Column

    head, _, part = name.partition(".")
    spec = fields_of(record)[head]
    label = spec.label + (f" {('x', 'y')[int(part)]}" if part else "")
    if spec.kind not in ("dimensionless", "text", "choice", "bool"):
        label = bracket(label, spec.kind, system)
    options = dict(label=label, help=spec.doc[0].upper() + spec.doc[1:] + ".")
    options.update(kw)
    return Column(name, **options)


# ------------------------------------------------------------------ inputs --

def input_kind(path: str) -> str:
    return cs.field_for(path).kind


def input_label(path: str) -> str:
    """A case path in words: its field's label, the component and the vehicle ("Travel to rest, x, veh 1")."""
    try:
        spec = cs.field_for(path)
    except ValueError:
        return path
    parts = path.split(".")
    text = spec.label or parts[-1]
    if spec.vector and parts[-1] in ("0", "1"):
        text += f", {COMPONENTS.get(parts[2], ('x', 'y'))[int(parts[-1])]}"
    if parts[0] == "vehicles":
        text += f", veh {int(parts[1]) + 1}"
    return text


def _given(value) -> bool:
    return cs.is_number(value)


def input_paths(draft: dict, method: str) -> list[str]:
    """The numeric case paths the method uses and the draft gives a value (what can be solved for, sampled
    or swept), vehicle by vehicle, then the impact's."""
    out = []
    vehicles = draft.get("vehicles") if isinstance(draft.get("vehicles"), list) else []
    for i, veh in enumerate(vehicles[:2]):
        if not isinstance(veh, dict):
            continue
        for name, spec in VEHICLE_FIELDS.items():
            if not spec.numeric or name in NOT_OFFERED or method not in spec.methods:
                continue
            value = veh.get(name)
            if spec.vector:
                if isinstance(value, list) and len(value) == 2:
                    out += [f"vehicles.{i}.{name}.{j}" for j in (0, 1) if _given(value[j])]
            elif _given(value):
                out.append(f"vehicles.{i}.{name}")
    for name, spec in TOP_FIELDS.items():
        if spec.numeric and name not in NOT_OFFERED and method in spec.methods and _given(draft.get(name)):
            out.append(name)
    return out


def input_options(draft: dict, method: str, system: str, keep=()) -> dict[str, str]:
    """Case path -> label with unit, for a choice of input; the paths in ``keep`` (those a block names
    already) are offered too, so that a cell always shows what the case holds."""
    paths = input_paths(draft, method)
    paths += [p for p in keep if isinstance(p, str) and p not in paths]
    out = {}
    for p in paths:
        try:
            out[p] = bracket(input_label(p), input_kind(p), system)
        except ValueError:
            out[p] = p
    return out


# ------------------------------------------------------------------ results --

_EXAMPLE_OF = {"colm": "colm_example1_continued", "pim": "pim_example2"}
#: The sheet tables whose values a choice of result lists first (what evidence and outputs mostly are).
_TABLE_ORDER = {"pim": ("final", "speeds", "energy", "impulse", "initial", "constants"),
                "colm": ("pre_impact", "coefficients", "delta_v", "energy", "post_impact", "impulse", "n_t",
                         "intermediate")}


@lru_cache(maxsize=8)
def _result_labels(method: str, system: str) -> tuple[tuple[str, str, str, str], ...]:
    """(path, label, table title, unit kind) of every value the method's sheet shows, the tables in
    :data:`_TABLE_ORDER`."""
    case = cs.load(examples.EXAMPLES_DIR / f"{_EXAMPLE_OF[method]}.json")
    if system != case.get("units", "US"):
        case = cs.convert_case(case, system)
    res = cs.run(cs.prepare(case))
    layout = sheets.colm_tables(res, case) if method == "colm" else sheets.pim_tables(res, case)
    order = _TABLE_ORDER[method]
    layout = sorted(layout, key=lambda t: order.index(t.key) if t.key in order else len(order))
    names = sheets.vehicle_names(case)
    out, seen = [], set()
    for table in layout:
        per_vehicle = tuple(table.columns) == tuple(names)
        for row in table.rows:
            for j, (col, path) in enumerate(zip(table.columns, row.paths)):
                if path is None or path in seen:
                    continue
                seen.add(path)
                where = f", veh {j + 1}" if per_vehicle else (f", {col.lower()}" if j else "")
                out.append((path, f"{row.label}{where}", table.title, _kind_of(method, path)))
    return tuple(out)


def _kind_of(method: str, path: str) -> str:
    from crashcalc.sweep import output_kind
    return output_kind(method, path)


def result_kind(method: str, path: str) -> str:
    """The unit kind of a result path (``"speed_display"`` for mph or km/h); a kind's ``direction.i``
    is an angle."""
    parts = path.split(".")
    if parts[0] == "direction" and method != "colm":
        return "angle"
    return _kind_of(method, path)


def result_label(method: str, path: str, system: str, with_unit: bool = True) -> str:
    """A result path in the words of the sheet that shows it, with its unit."""
    for p, label, title, kind in _result_labels(method, system):
        if p == path:
            return f"{bracket(label, kind, system)} \u00b7 {title}" if with_unit else f"{label} \u00b7 {title}"
    parts = path.split(".")
    if parts[0] == "direction" and len(parts) == 2:
        label = f"Separation direction, veh {int(parts[1]) + 1}"
    else:
        label = path
    try:
        return bracket(label, result_kind(method, path), system) if with_unit else label
    except ValueError:
        return label


def short_labels(method: str, paths, system: str, with_unit: bool = False) -> dict[str, str]:
    """Result path -> its label without the table's title ("Vx, veh 1"), unless two of ``paths`` would
    read the same: those get their unit ("\u0394V, veh 1 [mph]"), then their table's title too."""
    paths = list(paths)

    def unique(texts: dict[str, str]) -> set[str]:
        counts: dict[str, int] = {}
        for t in texts.values():
            counts[t] = counts.get(t, 0) + 1
        return {p for p, t in texts.items() if counts[t] == 1}

    levels = [{p: result_label(method, p, system, with_unit=with_unit).split(" \u00b7 ")[0] for p in paths},
              {p: result_label(method, p, system).split(" \u00b7 ")[0] for p in paths},
              {p: result_label(method, p, system) for p in paths}]
    out = {}
    for level in levels:
        for p in unique(level):
            out.setdefault(p, level[p])
    return {p: out.get(p, levels[-1][p]) for p in paths}


def result_options(method: str, system: str) -> dict[str, str]:
    """Result path -> label with unit, every value the method's sheet shows."""
    return {p: f"{bracket(label, kind, system)} \u00b7 {title}" for p, label, title, kind in _result_labels(method, system)}


# ------------------------------------------------------------------ evidence --

def evidence_key(record: dict):
    """The grid's one cell for what an evidence item compares with: ``kind:<kind>[:<vehicle>]`` or
    ``result:<path>`` (None when neither is given)."""
    kind, result, veh = record.get("kind"), record.get("result"), record.get("vehicle")
    if isinstance(kind, str):
        return f"kind:{kind}" + (f":{int(veh)}" if cs.is_number(veh) and veh == int(veh) else "")
    if isinstance(result, str):
        return f"result:{result}"
    return None


def put_evidence_key(record: dict, key) -> None:
    """Write :func:`evidence_key`'s cell back as ``kind`` and ``vehicle``, or ``result``."""
    for name in ("kind", "vehicle", "result"):
        record.pop(name, None)
    if not isinstance(key, str):
        return
    head, _, rest = key.partition(":")
    if head == "result":
        record["result"] = rest
        return
    kind, _, veh = rest.partition(":")
    record["kind"] = kind
    if veh.isdigit():
        record["vehicle"] = int(veh)


def evidence_options(method: str, system: str, keep=()) -> dict[str, str]:
    """Evidence cell -> label with unit: the named kinds the worksheet has (per vehicle), then every
    result its sheet shows."""
    out = {}
    for kind, (label, kind_unit) in KIND_LABELS.items():
        if kind_path(method, kind, 0) is None:
            continue
        if kind in PER_VEHICLE_KINDS:
            for i in (0, 1):
                out[f"kind:{kind}:{i}"] = bracket(f"{label}, veh {i + 1}", kind_unit, system)
        else:
            out[f"kind:{kind}"] = bracket(label, kind_unit, system)
    for path, label in result_options(method, system).items():
        out[f"result:{path}"] = label
    for key in keep:
        if isinstance(key, str) and key not in out:
            out[key] = key
    return out


def evidence_label(method: str, path: str, source: str, system: str, with_unit: bool = False) -> str:
    """A fitted evidence row in words (its result path, from an evidence item or a travel to rest)."""
    text = result_label(method, path, system, with_unit=with_unit)
    if source.startswith("reconstruct.travel."):
        text += f" (travel to rest {int(source.rsplit('.', 1)[1]) + 1})"
    return text


# ------------------------------------------------------------------ figures --

def figure_png(make) -> bytes | None:
    """The PNG of the figure ``make()`` draws (closed after), or None when its values cannot be drawn
    (absurd magnitudes: the page says so instead of showing a traceback)."""
    import warnings

    import numpy as np

    from . import plots

    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            fig = make()
        except (ValueError, OverflowError, RuntimeError):
            return None
        try:
            return plots.png_bytes(fig)
        except (ValueError, OverflowError, RuntimeError):
            return None
        finally:
            plots.close(fig)


def panels_per_row(usual: int) -> int:
    """Panels to a row of an analysis figure: one on a phone (a row of three 200 px panels scaled to a 390 px
    screen left their type at about 3 px), ``usual`` elsewhere."""
    return 1 if navigation.on_phone() else usual


def show_figure(png: bytes | None, what: str) -> None:
    if png is None:
        st.warning(f"The {what} could not be drawn: the values are too large or too many to draw. The table "
                   "holds them.")
    else:
        st.image(png, width="content")


# ------------------------------------------------------------------ the case worked on --

def problems_outside(form, block: str) -> list:
    """The problems of the form's case that are not its ``block``'s (the sheet's inputs, the other block)."""
    return [e for e in form.solution.problems if not (e.field == block or e.field.startswith(block + "."))]


def case_line(form) -> None:
    """Which case the page works on, and where it comes from."""
    entry = form.entry
    st.caption(f"Case: **{plain(entry.name)}**{' (edited)' if entry.edited else ''}, the case the "
               f"{SHEET_TITLES[form.sheet]} sheet shows (the sidebar chooses it). What is set here is saved in "
               "the case: its download, the link and the library carry it.")


def remove_button(form, block: str, what: str, container=None) -> None:
    """A button that takes the ``block`` out of the form's case (undoable: the sidebar's Undo)."""
    if not isinstance(form.entry.draft.get(block), dict):
        return
    (container or st).button(f"Remove the {what} from the case", key=f"remove:{block}",
                             **events.on_click(remove_block, form.entry.id, form.sheet, block, what, form.page),
                             help="The sidebar's Undo puts it back.")


@events.handler
def remove_block(entry_id: str, sheet: str, block: str, what: str, page: str) -> None:
    """Remove an analysis block from the case"""
    navigation.note_commit(page)
    ws = session.workspace()
    entry = ws.entry(entry_id)
    if block not in entry.draft or ws.selected.get(sheet) != entry_id:
        return
    draft = copy.deepcopy(entry.draft)
    draft.pop(block)
    ws.replace({sheet: draft}, f"removing the {what}", forms={sheet: entry.forms})
    session.flash("success", f"Removed the {what} from **{plain(entry.name)}**. The sidebar's **Undo** puts it "
                             "back.")


# ------------------------------------------------------------------ the article's examples --

@dataclass(frozen=True)
class Preset:
    """An example a page starts from: a case for one sheet, added to the library and shown."""

    name: str
    sheet: str
    note: str
    file: str
    block: str = ""          # JSON of a block put into the file's case ("" for none)

    def case(self) -> dict:
        case = cs.load(examples.EXAMPLES_DIR / f"{self.file}.json")
        if self.block:
            case.update(json.loads(self.block))
            case["name"] = self.name
        return case


_F1_BLOCK = json.dumps({"reconstruct": {"unknowns": [{"path": "vehicles.0.drag_factor", "low": 0.3, "high": 1.0}],
                                        "evidence": [{"result": "restitution", "value": 0.0, "sd": 0.01}]}})
_MC_BLOCK = json.dumps({"uncertainty": {"n": 2000, "seed": 2007}})

PRESETS = {
    "reconstruct": (
        Preset("Example 2 reconstructed", "pim", "Fig. 10 run backwards: both pre-impact speeds, e and \u03bc "
               "from the printed final velocities and yaw rates", "pim_example2_reconstruct"),
        Preset("Example 2 with EDR \u0394V", "pim", "the same from the final velocities and each vehicle's EDR "
               "\u0394V (Eq. 33), without the yaw rates", "pim_example2_reconstruct_edr"),
        Preset("Example 1: f1 for e = 0", "colm", "Fig. 3's goal seek as a reconstruction: the drag factor of "
               "vehicle 1 for which e = 0 (the article finds 0.564)", "colm_example1", _F1_BLOCK),
    ),
    "uncertainty": (
        Preset("Example 1 continued, drag factors uncertain", "colm", "Fig. 3 with both drag factors uniform "
               "in [0.5, 0.8]: how far the impact speeds, e and \u03bc move, and how often e < 0",
               "colm_example1_continued_montecarlo"),
        Preset("Example 2 reconstructed, evidence uncertain", "pim", "each sample's evidence drawn from its sd "
               "and the pre-impact speeds, e and \u03bc solved again (2,000 samples)", "pim_example2_reconstruct",
               _MC_BLOCK),
    ),
}


def preset_buttons(page: str) -> None:
    """The page's example buttons: each adds its case to the library, shows it on its sheet and works on
    it (nothing is replaced, so nothing is lost)."""
    presets = PRESETS.get(page, ())
    if not presets:
        return
    st.markdown("**Start from the article's examples**")
    cols = st.columns(len(presets))
    for col, preset in zip(cols, presets):
        col.button(preset.name, key=f"preset:{page}:{preset.name}", **events.on_click(add_preset, preset, page),
                   width="stretch", help=f"{preset.note}. Adds the case to the library and shows it on the "
                                         f"{SHEET_TITLES[preset.sheet]} sheet.")


@events.handler
def add_preset(preset: Preset, page: str) -> None:
    """Start from one of the article's examples"""
    navigation.note_commit(page)
    ws = session.workspace()
    case = preset.case()
    if case.get("units", cs.DEFAULT_UNITS) != ws.units:
        case = cs.convert_case(case, ws.units)
    text = canonical_json(case)
    same = next((e for e in ws.cases_of(preset.sheet) if not e.edited and e.base == text), None)
    entry = same if same is not None else ws.add(copy.deepcopy(case))
    if same is None:
        entry.convert(ws.units)
    ws.select(preset.sheet, entry.id)
    sheet_choice.choose(preset.sheet)
    verb = "Showing" if same is not None else "Added"
    session.flash("success", f"{verb} **{plain(entry.name)}** ({plain(preset.note)}) on the "
                             f"{SHEET_TITLES[preset.sheet]} sheet; the library keeps the case you had.")
