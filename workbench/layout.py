"""The parts every sheet page shares: its header, the case's name and notes, the vehicle outlines, the
field reference, and the results area (the results, or what stands in for them)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import streamlit as st

from crashcalc import case as cs
from crashcalc.case.model import FIXED_HAS_NO
from crashcalc.checks import PARALLEL_LIMIT_DEG

from . import events, navigation, session, tables
from .text import plain
from .widgets import Form, grid, spec_for, unit_text


def header(title: str, intro: str) -> None:
    """A page's first lines (after routing through app.py when Streamlit ran the page alone)."""
    navigation.ensure_routed()
    st.title(title)
    st.caption(intro)
    session.show_flash(None)


def case_fields(form: Form) -> None:
    """The case's name and its notes (plain text, editable)."""
    form.text("name", "Case name")
    with st.expander("Case notes", expanded=False):
        form.text("notes", "Notes (plain text: where the numbers come from, what was assumed)", area=True)


def size_choice(form: Form, container=st) -> None:
    """US: weight or mass, chosen by the user; SI: always mass (a weight in newtons invites kg mistakes)."""
    if form.system == "US":
        form.choice("size", "Vehicles given by", {"weight": "Weight W", "mass": "Mass m"}, container=container)
    else:
        container.caption("SI: vehicles are given by their mass m.")


def size_input(form: Form, vehicle: str, container=None) -> None:
    """The weight or mass field of ``vehicle`` ("vehicles.0."), in the form chosen by :func:`size_choice`."""
    if form.system == "US" and form.forms["size"] == "weight":
        form.number(vehicle + "weight", "Weight W", container=container)
    else:
        form.number(vehicle + "mass", "Mass m", container=container)


def outlines(form: Form, title: str = "Vehicle outlines for the diagrams") -> None:
    """Vehicle outlines for the diagrams (length, width); empty fields take the usual car's. A fixed
    vehicle 2 has its size beside its other inputs (:func:`fixed_items`), not here."""
    default = cs.DEFAULT_DIMENSIONS[form.system]
    with st.expander(title):
        cols = st.columns(4)
        for i in (0, 1) if not is_fixed(form) else (0,):
            form.number(f"vehicles.{i}.length", f"Length, veh {i + 1}", container=cols[2 * i],
                        placeholder=f"{default[0]:g} if empty")
            form.number(f"vehicles.{i}.width", f"Width, veh {i + 1}", container=cols[2 * i + 1],
                        placeholder=f"{default[1]:g} if empty")


def field_reference(form: Form, paths: list[str]) -> None:
    """What each field of the form means, its unit and valid range, and its name in case files."""
    with st.expander("What the fields mean"):
        rows, seen = [], set()
        for path in paths:
            parts = path.split(".")
            segment = len(parts) > 3 and parts[2] == "travel"
            generic = ".".join("N" if part in ("0", "1") and k == 1 else "K" if segment and k == 3 else part
                               for k, part in enumerate(parts))
            if generic in seen:
                continue
            seen.add(generic)
            spec = spec_for(path)
            rows.append((spec.label, spec.doc, unit_text(spec.kind, form.system) or "-", _valid_text(spec, form.system),
                         generic))
        st.table({"Field": [plain(r[0]) for r in rows], "Meaning": [plain(r[1]) for r in rows],
                  "Unit": [plain(r[2]) for r in rows], "Valid": [plain(r[3]) for r in rows],
                  "In case files": [plain(r[4]) for r in rows]}, hide_index=True)


def _valid_text(spec: cs.Field, system: str) -> str:
    """The valid values of a field as the reference lists them."""
    if spec.kind == "choice":
        return ", ".join(spec.choices)
    text = spec.range_text(system).removeprefix("in ")
    if spec.lengths:
        counts = f"{', '.join(map(str, spec.lengths[:-1]))} or {spec.lengths[-1]}" if len(spec.lengths) > 1 else \
            str(spec.lengths[0])
        return f"{counts} numbers" + (f", each {text}" if text else "")
    return text


def results(form: Form):
    """The worksheet result of the form's case, or None after showing what stands in for it: every input
    problem (the ones not already shown beside a field named too), or why the case cannot be solved."""
    solution = form.solution
    if solution.sheet_problems:
        tables.show_problems(solution.sheet_problems, "This case")
        return None
    if not solution.ok:
        st.error(session.refusal_text(solution))
        return None
    if solution.block_problems:
        blocks = sorted({e.field.split(".")[0] for e in solution.block_problems})
        st.warning(f"The case's {' and '.join(blocks)} block{'s have' if len(blocks) > 1 else ' has'} "
                   f"{len(solution.block_problems)} problem(s); the sheet's results do not depend on "
                   f"{'them' if len(blocks) > 1 else 'it'}: fix them on the "
                   f"{' and '.join(b.capitalize() for b in blocks)} page (the case is saved once they are).")
    return solution.result


# ------------------------------------------------------------------ the inputs of a sheet --

@dataclass(frozen=True)
class In:
    """One number input of a sheet: its label and its field (a vehicle field such as "drag_factor" or
    "rest.0", or, for the impact's inputs, a case path such as "crush_angle")."""

    label: str
    name: str
    placeholder: str | None = None


ENTRY_MODES = {"form": "Form", "grid": "Grid (spreadsheet)"}
_MODE = "entry_mode"


def entry_mode(page: str) -> str:
    """Form or grid entry, chosen on the page (kept across pages and cases)."""
    ss = st.session_state
    key = f"{_MODE}:{page}"
    ss[key] = ss.get(_MODE, "form")
    st.segmented_control("Entry", tuple(ENTRY_MODES), format_func=ENTRY_MODES.get, key=key, required=True,
                         on_change=_keep_mode, args=(key, page), label_visibility="collapsed")
    return ss.get(_MODE, "form")


@events.safe
def _keep_mode(key: str, page: str) -> None:
    navigation.note_commit(page)
    st.session_state[_MODE] = st.session_state[key]


def _flat(items) -> list[In]:
    return [x for item in items for x in (item if isinstance(item, tuple) else (item,))]


def _per_vehicle(vehicle) -> tuple[list, list]:
    """The items of each vehicle: ``vehicle`` is one list for both, or a pair of lists."""
    if isinstance(vehicle, tuple) and len(vehicle) == 2 and all(isinstance(v, list) for v in vehicle):
        return vehicle
    return vehicle, vehicle


def _grid_rows(per: tuple[list, list]) -> list[tuple[str, list]]:
    """One grid row per quantity either vehicle has, a cell per vehicle that has it: vehicle 1's in its
    order, vehicle 2's others each after the quantity it follows in vehicle 2's order."""
    order = list(_flat(per[0]))
    last = -1
    for x in _flat(per[1]):
        known = [k for k, o in enumerate(order) if o.name == x.name]
        if known:
            last = known[0]
        else:
            last += 1
            order.insert(last, x)
    names = [{x.name for x in _flat(items)} for items in per]
    return [(x.label, [f"vehicles.{i}.{x.name}" if x.name in names[i] else None for i in (0, 1)]) for x in order]


def inputs(form: Form, vehicle, impact: list[In], mode: str, before=None, after=None) -> None:
    """A sheet's number inputs, declared once: per vehicle (an item, or a pair of items side by side) and
    for the impact; shown as a form (two vehicle columns, then the impact) or as two grids.

    ``vehicle`` is one list of items for both vehicles, or a pair of lists (a fixed vehicle 2, a vehicle in
    another input form). ``before(i)`` and ``after(i)`` draw more of vehicle i's inputs above and below its
    numbers (a form choice, a table of travel segments, a crush profile): in its column of the form, and
    above and below the grid.
    """
    per = _per_vehicle(vehicle)
    names = st.columns(2)
    for i in (0, 1):
        form.text(f"vehicles.{i}.name", f"Name, vehicle {i + 1}", container=names[i])
    if mode == "grid":
        _around_grid(before)
        grid(form, "vehicles", _grid_rows(per), ["Vehicle 1", "Vehicle 2"])
        _around_grid(after)
        if impact:
            grid(form, "impact", [(x.label, [x.name]) for x in impact], ["Value"])
        return
    cols = st.columns(2)
    for i, col in enumerate(cols):
        with col:
            st.markdown(f"**Vehicle {i + 1}**")
            if before is not None:
                before(i)
            for item in per[i]:
                parts = item if isinstance(item, tuple) else (item,)
                where = st.columns(len(parts)) if len(parts) > 1 else [st]
                for x, w in zip(parts, where):
                    form.number(f"vehicles.{i}.{x.name}", x.label, container=w, placeholder=x.placeholder)
            if after is not None:
                after(i)
    if impact:
        st.markdown("**Impact**")
        per_row = 4
        for start in range(0, len(impact), per_row):
            row = st.columns(per_row)
            for x, w in zip(impact[start:start + per_row], row):
                form.number(x.name, x.label, container=w, placeholder=x.placeholder)


def _around_grid(draw) -> None:
    """Vehicle 1's and vehicle 2's extra inputs side by side (above or below the grid)."""
    if draw is None:
        return
    cols = st.columns(2)
    for i, col in enumerate(cols):
        with col:
            draw(i)


# ------------------------------------------------------------------ issue 9: new ways in --

AXES = {"crashcalc": "crashcalc (y left, CCW +)", "sae": "SAE (y right, CW +)"}
AXES_HELP = ("crashcalc's axes: x and y of the ground with y to the left of x, angles, headings and yaw rates "
             "counter-clockwise positive, a vehicle's lateral axis to its left. SAE (J670): y to the right, "
             "clockwise positive. The case itself is always kept, saved and linked in crashcalc's axes; SAE only "
             "changes how its fields and results read (the PDOF is clockwise from the front in both).")


def choice_rows(draws: list, per_row: int = 4) -> None:
    """Form choices side by side, ``per_row`` to a row, with no gap where a choice is not shown: each of
    ``draws`` draws one into the container it is given."""
    for start in range(0, len(draws), per_row):
        for draw, col in zip(draws[start:start + per_row], st.columns(per_row)):
            draw(col)


def axes_choice(form: Form, container=st) -> str:
    """The axes the case is shown in (a way of reading it: the case is kept in crashcalc's)."""
    return form.choice("axes", "Axes", AXES, help=AXES_HELP, container=container)


def axes_note(form: Form, where: str = "inputs") -> None:
    """What SAE axes change, said where they change it (``where``: "inputs" or "results")."""
    if not form.sae:
        return
    if where == "inputs":
        st.info("**SAE axes:** y to the right of x; headings, angles and yaw rates clockwise positive; the impact "
                "point's lateral coordinate to the right. Fields marked (SAE) are converted as you type; the case "
                "is kept, saved and linked in crashcalc's axes.")
    else:
        st.caption("Tables in SAE axes (rows marked (SAE) read differently in crashcalc's axes). The warnings and "
                   "the diagrams keep crashcalc's axes: y to the left of x (up in the diagrams), angles "
                   "counter-clockwise.")


def is_fixed(form: Form) -> bool:
    return form.forms.get("object") == "fixed"


def colm_closure(form: Form) -> bool:
    """Whether a COLM case needs what momentum alone cannot give (an assumed restitution or a known impact
    speed): vehicle 2 is a fixed object, the approach directions are within the parallel limit, or the case
    gives one already (then it is shown, to be seen and removed)."""
    draft = form.entry.draft
    vehicles = [v if isinstance(v, dict) else {} for v in (draft.get("vehicles") or [{}, {}])[:2]]
    if is_fixed(form) or draft.get("restitution") is not None or any(v.get("impact_speed") is not None
                                                                      for v in vehicles):
        return True
    th = [v.get("approach_angle") for v in vehicles]
    if len(th) < 2 or not all(cs.is_number(t) for t in th):
        return False
    return abs(math.sin(math.radians(th[1] - th[0]))) < math.sin(math.radians(PARALLEL_LIMIT_DEG))


def vehicle_kind(form: Form, i: int) -> None:
    """What vehicle i is, at the top of its column: vehicle 2 a vehicle or a fixed object
    (:func:`object_choice`); vehicle 1 always a vehicle (shown, so that both columns line up and say so)."""
    if i == 1:
        object_choice(form)
        return
    st.radio("Vehicle 1 is", ("A vehicle",), horizontal=True, disabled=True, key=f"vehicle_1_kind:{form.page}",
             help="Only vehicle 2 can be a fixed object: n points from vehicle 1 into it.")
    form.problem("vehicles.0.fixed")


def object_choice(form: Form) -> None:
    """Vehicle 2 as a vehicle or a fixed object; the fields a fixed object cannot have (from a file) are
    marked here, since its form shows none of them."""
    form.choice("object", "Vehicle 2 is", {"vehicle": "A vehicle", "fixed": "A fixed object (barrier, pole)"},
                help="A fixed object is immovable: no weight, inertia, velocity or travel. Its width is a pole's "
                     "diameter; without a width it is a flat barrier (a wall along t through C, n pointing into it).")
    if is_fixed(form):
        for key in FIXED_HAS_NO:
            form.problem(f"vehicles.1.{key}")


def fixed_items(form: Form) -> list:
    """The inputs of a fixed vehicle 2: its diameter (a pole), and any other field its case gives."""
    items = [In("Pole or tree diameter", "width", "empty: a flat barrier")]
    veh = (form.entry.draft.get("vehicles") or [{}, {}])[1]
    shown = {"heading": "Heading of the object", "impact_distance": "Distance d to C", "impact_angle": "Angle φ to C",
             "length": "Length"}
    for key, text in shown.items():
        if isinstance(veh, dict) and veh.get(key) is not None:
            items.append(In(text, key))
    if isinstance(veh, dict) and veh.get("impact_point") is not None:
        items.append((In("C forward", "impact_point.0"), In("C left", "impact_point.1")))
    return items


CRUSH_FACES = {"front": "Front", "rear": "Rear", "left": "Left side", "right": "Right side"}


def crush_choice(form: Form, container=st) -> str:
    return form.choice("crush", "Crush energy (CRASH3)", {"none": "Not used", "measured": "From crush profiles"},
                       container=container,
                       help="CRASH3: crush energy from the stiffness coefficients A and B and a residual crush "
                            "profile of 2, 4 or 6 points measured at equal spacing over the damage width, with the "
                            "force correction for a PDOF off the crushed face; and the energy-equivalent speed.")


def has_crush(form: Form, i: int) -> bool:
    """Whether vehicle i's crush is entered (crush profiles measured; a fixed object has none)."""
    return form.forms.get("crush") == "measured" and not (i == 1 and is_fixed(form))


CRUSH_ITEMS = [(In("Stiffness A", "crush.A"), In("Stiffness B", "crush.B")), In("Damage width L", "crush.width")]


def crush_items(form: Form, i: int, mode: str) -> list:
    """Vehicle i's crush numbers as grid rows (A, B, damage width), when its crush is measured; the form
    shows them with the profile (:func:`crush_extra`)."""
    return list(CRUSH_ITEMS) if mode == "grid" and has_crush(form, i) else []


def crush_extra(form: Form, i: int, mode: str) -> None:
    """Vehicle i's crush (the numbers too in the form; the grid has them), its profile of 2, 4 or 6 depths
    and the crushed face, when its crush is measured."""
    if not has_crush(form, i):
        return
    st.markdown("*Crush (CRASH3)*")
    if mode != "grid":
        for item in CRUSH_ITEMS:
            parts = item if isinstance(item, tuple) else (item,)
            where = st.columns(len(parts)) if len(parts) > 1 else [st]
            for x, w in zip(parts, where):
                form.number(f"vehicles.{i}.{x.name}", x.label, container=w)
    cols = st.columns([3, 2])
    form.numbers(f"vehicles.{i}.crush.profile", "Crush profile C1..Ck", container=cols[0],
                 help="2, 4 or 6 residual crush depths, equally spaced across the damage width, separated by "
                      "commas or spaces (a row pasted from a spreadsheet works).")
    form.select(f"vehicles.{i}.crush.face", "Crushed face", CRUSH_FACES, container=cols[1])
    form.problem(f"vehicles.{i}.crush")
