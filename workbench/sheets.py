"""Worksheet results as pandas tables, grouped and rounded like the article's sheets.

Every number comes from a crashcalc result, read through its declared schema
(:mod:`crashcalc.results`: a path no result declares is an error, not an empty
cell); this module only picks, labels and
formats. A :class:`Table` keeps full-precision values (for CSV and Excel) and
knows how each cell is shown on the page, at the precision the article's
sheets print it (Fig. 3 for COLM, Figs. 8 and 10 for PIM, Table 1 for the
comparison). Each cell remembers the result path it came from, so a test can
find the cell showing, say, ``impact_speed.0``.

No Streamlit here: the pages call :func:`colm_tables`, :func:`pim_tables` and
:func:`compare_table` and show ``table.display()``.
"""

from __future__ import annotations

import math
from decimal import ROUND_HALF_UP, Decimal
from dataclasses import dataclass

import numpy as np
import pandas as pd

from crashcalc import frames
from crashcalc import results as rs
from crashcalc.case.model import DEFAULT_DIMENSIONS, DEFAULT_UNITS
from crashcalc.case.paths import result_getter
from crashcalc.results import method_of
from crashcalc.geometry import wrap180
from crashcalc.units import DISPLAY_SUFFIX, label

#: Relative difference between COLM and PIM beyond which the compare table highlights a row.
HIGHLIGHT_RELATIVE = 0.10
#: For angles (PDOF) the difference is highlighted beyond this many degrees instead.
HIGHLIGHT_DEGREES = 10.0
#: Background of a highlighted cell (a light amber that keeps black text readable).
HIGHLIGHT_CSS = "background-color: #ffe3a3"

DASH = "\u2014"   # shown where a method has no such quantity (COLM has no yaw rate)


# ---------------------------------------------------------------- formatting --

@dataclass(frozen=True)
class Fmt:
    """How a number is shown: decimals, thousands separators, scientific notation."""

    decimals: int = 2
    thousands: bool = False
    sci: bool = False

    def __call__(self, value) -> str:
        return format_number(value, self)


@dataclass(frozen=True)
class Words(Fmt):
    """A yes/no quantity (a result flag) shown as words; files keep it as 0 or 1 (the row's label says which)."""

    no: str = "no"
    yes: str = "yes"
    decimals: int = 0


def format_number(value, fmt: Fmt) -> str:
    """``value`` as the sheet shows it; "" for no value, never "-0.00", never "nan".

    >>> format_number(-4.5e-05, Fmt(2)), format_number(356608.006, Fmt(1, thousands=True))
    ('0.00', '356,608.0')
    >>> format_number(6037.66, Fmt(2, sci=True)), format_number(None, Fmt(2))
    ('6.04E+03', '')

    Halves round away from zero, after dropping round-off below 12 significant
    digits, so that the same quantity computed two ways (30.95 and
    30.950000000000006) always shows the same digits:

    >>> format_number(30.95, Fmt(1)), format_number(30.950000000000006, Fmt(1)), format_number(-2404.5, Fmt(0))
    ('31.0', '31.0', '-2405')

    Any finite value shows, past 10^15 in scientific notation:

    >>> format_number(1e308, Fmt(2)), format_number(-4.2e50, E1)
    ('1.000E+308', '-4.200E+50')
    """
    if value is None:
        return ""
    x = float(value)
    if isinstance(fmt, Words):
        return fmt.yes if x else fmt.no
    if not math.isfinite(x):
        return "n/a"
    clean = Decimal(f"{x:.12g}")
    if abs(x) >= FIXED_LIMIT and not fmt.sci:
        return format_number(x, Fmt(3, sci=True))   # past the table's fixed-point range: 1.235E+30
    if fmt.sci:
        text = f"{float(clean):.{fmt.decimals}E}"
        mantissa = text.split("E")[0]
    else:
        q = clean.quantize(Decimal(1).scaleb(-fmt.decimals), rounding=ROUND_HALF_UP)
        text = f"{q:,.{fmt.decimals}f}" if fmt.thousands else f"{q:.{fmt.decimals}f}"
        mantissa = text
    if text.startswith("-") and not any(c in "123456789" for c in mantissa):
        text = text[1:]     # -0.00 -> 0.00
    return text


#: Magnitude from which a fixed-point cell is shown in scientific notation instead (any finite value shows).
FIXED_LIMIT = 1e15

F0, F1, F2, F3 = Fmt(0), Fmt(1), Fmt(2), Fmt(3)
E1 = Fmt(1, thousands=True)          # energies: 356,608.0
E0 = Fmt(0, thousands=True)          # Table 1 energies: 178,066
SCI = Fmt(2, sci=True)               # Fig. 3 det, R1, R2: 6.04E+03


#: First characters that make a spreadsheet read a cell as a formula (or, tab and CR, hide one):
#: the OWASP CSV-injection list.
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def neutralise(text: str) -> str:
    """Text from a case as spreadsheet data: a leading ``= + - @``, tab or CR gets a single quote
    in front (the OWASP CSV-injection rule), so that Excel and LibreOffice show it as text and never
    run it; any other text is unchanged. Numbers are not text: write them as numbers.

    >>> print(neutralise('=HYPERLINK("http://evil.example/?leak="&A1,"Click")'))
    '=HYPERLINK("http://evil.example/?leak="&A1,"Click")
    >>> neutralise("-2 mph"), neutralise("Veh 1 (eastbound)")
    ("'-2 mph", 'Veh 1 (eastbound)')
    """
    text = str(text)
    return "'" + text if text.startswith(FORMULA_STARTS) else text


def csv_cell(text) -> str:
    """Text for a CSV cell: :func:`neutralise`, then a carriage return written as a line break. Python's
    csv writer quotes a field that holds a line feed but not one that holds a lone carriage return,
    which a reader takes for the end of the row (a vehicle named ``"0\\r0"`` split its row in two).

    >>> csv_cell("0\\r0"), csv_cell("\\r=1"), csv_cell("a\\r\\nb")
    ('0\\n0', "'\\n=1", 'a\\nb')
    """
    return neutralise(text).replace("\r\n", "\n").replace("\r", "\n")


def csv_text(frame: pd.DataFrame) -> str:
    """``frame`` as CSV: its headers and text cells through :func:`csv_cell` (text from a case is data,
    never a formula, and stays in its cell), numbers at full precision (the shortest round-trip repr).
    Columns are taken by position, so two vehicles of the same name are two columns."""
    out = frame.copy()
    out.columns = [csv_cell(c) for c in frame.columns]
    for j in range(out.shape[1]):
        col = out.iloc[:, j]
        if col.dtype == object or str(col.dtype) == "string":
            out.isetitem(j, col.map(lambda v: csv_cell(v) if isinstance(v, str) else v))
    return out.to_csv(index=False, float_format=lambda x: repr(float(x)))


# -------------------------------------------------------------------- tables --

@dataclass(frozen=True)
class Row:
    """One quantity: a label, its unit, one value per value column and how each is shown."""

    label: str
    unit: str
    values: tuple
    fmts: tuple
    paths: tuple
    blank: tuple = ()       # per value: True where the quantity has no value by design (shown as a dash)

    def texts(self) -> list[str]:
        blank = self.blank or (False,) * len(self.values)
        return [DASH if b else format_number(v, f) for v, f, b in zip(self.values, self.fmts, blank)]


@dataclass(frozen=True)
class Table:
    """A group of results as one of the article's sheets lays them out."""

    key: str
    title: str
    columns: tuple          # headers of the value columns
    rows: tuple             # Row, ...
    caption: str = ""

    def frame(self) -> pd.DataFrame:
        """Full-precision values (empty cells are NaN): Quantity, Unit, value columns."""
        data = [[r.label, r.unit, *[np.nan if v is None else float(v) for v in r.values]] for r in self.rows]
        return pd.DataFrame(data, columns=["Quantity", "Unit", *self.columns])

    def display(self) -> pd.DataFrame:
        """What the page shows: every value as text at the sheet's precision."""
        data = [[r.label, *r.texts(), r.unit] for r in self.rows]
        return pd.DataFrame(data, columns=["Quantity", *self.columns, "Unit"])

    def to_csv(self, values: list | None = None) -> str:
        """CSV with full-precision numbers (Python's shortest round-trip repr); every text cell and
        header passed through :func:`csv_cell` (vehicle names come from the case). ``values``: the
        numbers to write instead of the rows' own, row by row (:func:`workbench.export.denoised`)."""
        frame = self.frame()
        if values is not None:
            for k, row in enumerate(values):
                frame.iloc[k, 2:] = [np.nan if v is None else float(v) for v in row]
        return csv_text(frame)

    def locate(self, path: str, column: str | None = None) -> tuple[int, str] | None:
        """(row index, column header) of the cell showing result ``path`` (in ``column`` if given)."""
        for k, r in enumerate(self.rows):
            for col, p in zip(self.columns, r.paths):
                if p == path and column in (None, col):
                    return k, col
        return None

    def text(self, path: str, column: str | None = None) -> str:
        """Displayed text of the cell showing result ``path`` (KeyError if none)."""
        where = self.locate(path, column)
        if where is None:
            raise KeyError(path)
        k, col = where
        return str(self.display().loc[k, col])


@dataclass(frozen=True)
class Spec:
    """A row to build: label, unit kind, result path per value column, format per column."""

    label: str
    kind: str
    paths: tuple
    fmts: tuple


def veh(label_: str, kind: str, path: str, fmt: Fmt) -> Spec:
    """A per-vehicle row; ``path`` holds ``{i}`` for the vehicle index."""
    return Spec(label_, kind, (path.format(i=0, disp="{disp}"), path.format(i=1, disp="{disp}")), (fmt, fmt))


def one(label_: str, kind: str, path: str, fmt: Fmt) -> Spec:
    """A row with one value (a system or impact quantity)."""
    return Spec(label_, kind, (path,), (fmt,))


def unit_text(kind: str, system: str) -> str:
    """Unit label of a kind, with a few composites the sheets need."""
    if kind in ("", "dimensionless"):
        return ""
    if kind == "length^2":
        return label("length", system) + "\u00b2"
    if kind == "mass^2":
        return f"({label('mass', system)})\u00b2"
    if kind == "momentum":
        return label("impulse", system)
    return label(kind, system)


def _value(result, path: str) -> float:
    """One value of a single-case result by its path, checked against the declared results
    (:func:`crashcalc.case.paths.result_getter`; display speeds such as ``impact_speed_mph.0`` included);
    a yes/no flag (``fixed.1``, ``sliding``) as 1 or 0."""
    try:
        name, index = rs.split_path(type(result), path)
    except KeyError:
        name, index = None, ()
    if name is not None and rs.schema(type(result))[name].kind == "bool":
        return float(bool(np.asarray(rs.get(result, name))[index]))
    return float(np.asarray(result_getter(method_of(result), path, source="table")(result), dtype=float))


def mirrored(result, path: str) -> bool:
    """Whether the result value at ``path`` reads differently in SAE axes (its declaration's ``mirror``;
    speeds in the display unit, ``impact_speed_mph.0``, never do)."""
    try:
        name, index = rs.split_path(type(result), path)
    except KeyError:
        return False
    q = rs.schema(type(result))[name]
    if not q.mirror or q.kind == "bool":
        return False
    return q.mirror == "negate" or index[q.axes.index(rs.COMPONENT)] == 1


#: What a fixed object has no value of, even where the worksheet holds a number (a rigid object's crush
#: energy is 0, its "PDOF" is taken from the face it is given).
FIXED_HAS_NONE = ("crush_energy", "energy_equivalent_speed", "pdof", "edr_delta_v", "heading")


def not_applicable(result, path: str, value: float) -> bool:
    """Whether a value has none by design (shown as a dash): an entry of a fixed object that is not a
    number (its mass, its approach, COLM's det m1 m2 sin(θ2 − θ1)) or means nothing for it
    (:data:`FIXED_HAS_NONE`), or the drag factor and
    travel of a COLM vehicle whose separation speed was entered directly. Any other value that is not a
    number stays "n/a" (its warning says why)."""
    name, index = rs.split_path(type(result), path.replace(DISPLAY_SUFFIX["US"], "").replace(DISPLAY_SUFFIX["SI"], ""))
    if not rs.schema(type(result))[name].axes[:1] == (rs.VEHICLE,):      # COLM's det has no value against a wall
        return name == "determinant" and not math.isfinite(value) and _fixed(result)
    if bool(np.asarray(result.fixed)[index[0]]):
        return not math.isfinite(value) or name in FIXED_HAS_NONE
    return not math.isfinite(value) and name in ("drag_factor", "travel_distance") and isinstance(result, rs.COLMResult)


def build(key: str, title: str, columns, specs, result, system: str, caption: str = "", sae: bool = False) -> Table:
    """Evaluate row specs against a worksheet result (attributes read through the declared schema). With
    ``sae`` the result is shown in SAE axes (:func:`crashcalc.frames.result_to_sae`): each row whose value
    reads differently there is labelled "(SAE)", and the title says so."""
    suffix = DISPLAY_SUFFIX[system]
    shown = frames.result_to_sae(result) if sae else result
    rows = []
    for s in specs:
        paths = tuple(None if p is None else p.replace("{disp}", suffix) for p in s.paths)
        values = tuple(None if p is None else _value(shown, p) for p in paths)
        blank = tuple(p is not None and not_applicable(result, p, v) for p, v in zip(paths, values))
        values = tuple(None if b else v for v, b in zip(values, blank))
        text = s.label
        if sae and any(p is not None and mirrored(result, p) for p in paths):
            text = text.replace("(CCW +)", "(CW +)") + " (SAE)"
        rows.append(Row(text, unit_text(s.kind, system), values, s.fmts, paths, blank if any(blank) else ()))
    return Table(key, title + (" (SAE axes)" if sae else ""), tuple(columns), tuple(rows), caption)


def vehicle_names(case: dict) -> tuple[str, str]:
    """Column headers for the two vehicles: their ``name`` fields, else Veh 1 / Veh 2."""
    names = []
    for i, v in enumerate(case.get("vehicles", [{}, {}])[:2]):
        n = str(v.get("name") or "").strip() if isinstance(v, dict) else ""
        names.append(n or f"Veh {i + 1}")
    if names[0] == names[1]:
        names = [f"Veh {i + 1}: {n}" if n != f"Veh {i + 1}" else n for i, n in enumerate(names)]
        if names[0] == names[1]:
            names = ["Veh 1", "Veh 2"]
    return names[0], names[1]


def dims_of(case: dict) -> tuple:
    """Vehicle outlines (length, width) for the diagrams: the case's, else the defaults of its units."""
    default = DEFAULT_DIMENSIONS[case.get("units") or DEFAULT_UNITS]
    vehicles = [v if isinstance(v, dict) else {} for v in case["vehicles"][:2]]
    return tuple((float(v.get("length") or default[0]), float(v.get("width") or default[1])) for v in vehicles)


# ------------------------------------------------------------------ COLM sheet --

YESNO = Words()
CONTACT = Words(no="sticking", yes="sliding")
AXES_CAPTION = " SAE axes (y right, clockwise +): rows marked (SAE) read with the other sign in crashcalc's axes."


def _has(result, name: str) -> bool:
    return getattr(result, name, None) is not None


def _fixed(result) -> bool:
    return bool(np.asarray(result.fixed)[1])


def _fixed_row():
    return veh("Fixed object (1 = yes)", "", "fixed.{i}", YESNO)


def _crush_rows(result, names, columns_after: int = 0) -> list[Spec]:
    """The crush energy of each vehicle as rows of an energy table (one value per row, beside the loss)."""
    if not _has(result, "crush_energy"):
        return []
    fill = (None,) * columns_after
    return [Spec(f"Crush energy (CRASH3), {names[i]}", "energy", (f"crush_energy.{i}",) + fill,
                 (E1,) * (1 + columns_after)) for i in (0, 1)]


def _ees_rows(result, fmt: Fmt) -> list[Spec]:
    if not _has(result, "energy_equivalent_speed"):
        return []
    return [veh("Energy-equivalent speed EES", "speed", "energy_equivalent_speed.{i}", fmt),
            veh("Energy-equivalent speed EES", "speed_display", "energy_equivalent_speed{disp}.{i}", F1)]


def _colm_post_caption(case: dict) -> str:
    text = "Skid to stop, Eq. 1-4: V = \u221a(2 g f d); \u03c6 is the direction of the travel to rest."
    vehicles = [v for v in case.get("vehicles", [])[:2] if isinstance(v, dict)]
    if any(v.get("travel") is not None for v in vehicles):
        text += (" Over travel segments V is found from rest backwards, segment by segment; f is then the "
                 "equivalent drag factor V\u00b2/(2 g d) over their total distance d.")
    if any(v.get("separation_speed") is not None for v in vehicles):
        text += " A separation speed entered directly has no drag factor or travel (\u2014)."
    return text


def colm_tables(result, case: dict, axes: str = "crashcalc") -> list[Table]:
    """The COLM sheet (Fig. 3) as tables, in the sheet's order and precision (``axes`` "sae": in SAE axes)."""
    system = result.system
    rep = result
    sae = axes == "sae"
    names = vehicle_names(case)
    speed_disp = label("speed_display", system)
    gamma = format_number(_value(frames.result_to_sae(rep) if sae else rep, "crush_angle"), F1)
    assumed = bool(np.any(rep.flags.get("crush_angle_assumed", False)))
    note = AXES_CAPTION if sae else ""
    return [
        build("post_impact", "Post-impact: separation to rest", names, [
            *([_fixed_row()] if _fixed(rep) else []),
            veh("Drag factor f", "", "drag_factor.{i}", F2),
            veh("Travel to rest d", "length", "travel_distance.{i}", F2),
            veh("Separation speed V", "speed", "separation_speed.{i}", F2),
            veh("Separation speed V", "speed_display", "separation_speed{disp}.{i}", F2),
            veh("Departure angle \u03c6", "angle", "departure_angle.{i}", F1),
            veh("Separation velocity Vx", "speed", "separation_velocity.{i}.0", F2),
            veh("Separation velocity Vy", "speed", "separation_velocity.{i}.1", F2),
        ], rep, system, _colm_post_caption(case) + note, sae),
        build("pre_impact", "Pre-impact: at the start of contact", names, [
            veh("Impact speed v", "speed", "impact_speed.{i}", F2),
            veh("Impact speed v", "speed_display", "impact_speed{disp}.{i}", F1),
            veh("Approach angle \u03b8", "angle", "approach_angle.{i}", F1),
            veh("Impact velocity vx", "speed", "impact_velocity.{i}.0", F2),
            veh("Impact velocity vy", "speed", "impact_velocity.{i}.1", F2),
        ], rep, system, _colm_pre_caption(case, rep) + note, sae),
        build("n_t", f"n-t components for \u0393 = {gamma}\u00b0", names, [
            veh("vn (pre-impact)", "speed", "impact_velocity_nt.{i}.0", F2),
            veh("vt (pre-impact)", "speed", "impact_velocity_nt.{i}.1", F2),
            veh("Vn (post-impact)", "speed", "separation_velocity_nt.{i}.0", F2),
            veh("Vt (post-impact)", "speed", "separation_velocity_nt.{i}.1", F2),
        ], rep, system, "Eq. A8-A15: n is normal to the crush plane, from vehicle 1 into vehicle 2." + note, sae),
        build("coefficients", "Impact coefficients", ("Value",), [
            one("Coefficient of restitution e", "", "restitution", F2),
            one("Impulse ratio \u03bc = Pt/Pn", "", "impulse_ratio", F2),
            one("Critical impulse ratio \u03bcc = r/(1+e)", "", "critical_impulse_ratio", F2),
            one("Velocity ratio r = vrt/vrn", "", "velocity_ratio", F3),
            one("Closing velocity vrn = v2n \u2212 v1n", "speed", "closing_velocity.0", F2),
            one("Tangential relative velocity vrt = v2t \u2212 v1t", "speed", "closing_velocity.1", F2),
            one("Crush angle \u0393", "angle", "crush_angle", F1),
        ], rep, system, "Eq. 7, 14, 15. A realistic collision has 0 \u2264 e \u2264 1 and |\u03bc| \u2264 |\u03bcc|."
           + (" No crush angle was given: e, \u03bc and \u03bcc assume \u0393 = 0 (the impact speeds do not "
              "depend on it)." if assumed else "") + note, sae),
        build("energy", "System kinetic energy", ("Value",), [
            one("Initial", "energy", "energy.initial", E1),
            one("Final", "energy", "energy.final", E1),
            one("Loss", "energy", "energy.loss", E1),
            one("Loss, % of initial", "percent", "energy.loss_pct", F1),
            one("Loss by Eq. 12 (cross-check)", "energy", "energy.loss_eq12", E1),
            *_crush_rows(rep, names),
        ], rep, system, "Loss = initial \u2212 final kinetic energy; Eq. 12 (A7) computes it from e, \u03bc and r."
           + (CRUSH_CAPTION if _has(rep, "crush_energy") else "") + note, sae),
        build("impulse", "Impulse on vehicle 1 (vehicle 2 receives the opposite)", ("Value",), [
            one("Px", "impulse", "impulse.x", F1),
            one("Py", "impulse", "impulse.y", F1),
            one("Pn", "impulse", "impulse.n", F1),
            one("Pt", "impulse", "impulse.t", F1),
            one("P (magnitude)", "impulse", "impulse.magnitude", F1),
            one("Direction \u03b1 of P", "angle", "impulse.direction", F1),
        ], rep, system, "Eq. 8-11, A3-A6, 16-17." + note, sae),
        build("delta_v", "Velocity change, PDOF and EDR", names, [
            veh("\u0394V", "speed", "delta_v.{i}", F2),
            veh("\u0394V", "speed_display", "delta_v{disp}.{i}", F1),
            veh("Heading (for PDOF)", "angle", "heading.{i}", F1),
            veh("PDOF (clockwise from the front)", "angle", "pdof.{i}", F1),
            veh("EDR \u0394V = \u0394V cos(PDOF)", "speed", "edr_delta_v.{i}", F2),
            veh("EDR \u0394V", "speed_display", "edr_delta_v{disp}.{i}", F1),
            *_ees_rows(rep, F2),
        ], rep, system, f"Speeds also in {speed_disp}. EDR \u0394V is Eq. 33: the component along the heading."
           + (EES_CAPTION if _has(rep, "energy_equivalent_speed") else "") + note, sae),
        build("intermediate", "Intermediate values", ("Value",), [
            one("Mass m1", "mass", "mass.0", F2),
            one("Mass m2", "mass", "mass.1", F2),
            one("Gravity g", "acceleration", "gravity", F2),
            one("Reduced mass m\u0304 = m1 m2/(m1 + m2)", "mass", "reduced_mass", F3),
            one("det = m1 m2 sin(\u03b82 \u2212 \u03b81)", "mass^2", "determinant", SCI),
            one("R1 = system momentum, x", "momentum", "momentum.0", SCI),
            one("R2 = system momentum, y", "momentum", "momentum.1", SCI),
        ], rep, system, "Appendix A: det is the denominator of Eq. A1-A2."
           + (FIXED_CAPTION if _fixed(rep) else "") + note, sae),
    ]


CRUSH_CAPTION = (" Crush energy: CRASH3, from each vehicle's stiffness A, B and crush profile, with the force "
                 "correction (1 + tan\u00b2 \u03b1) for a PDOF off the crushed face; the crush_energy_mismatch "
                 "check compares their total with the loss.")
EES_CAPTION = " EES = \u221a(2 E / m): the speed whose kinetic energy equals the vehicle's crush energy E."
FIXED_CAPTION = (" Against a fixed object m2 is infinite (\u2014): m\u0304 is m1, the pair's momentum is not "
                 "conserved (the object takes the impulse) and the object's \u0394V is 0.")


def _colm_pre_caption(case: dict, result) -> str:
    text = "Conservation of linear momentum, Eq. 5-6 solved as Eq. A1-A2."
    vehicles = [v for v in case.get("vehicles", [])[:2] if isinstance(v, dict)]
    if _fixed(result):
        text = "Against a fixed object: the impact speed from the restitution along n, or as given."
    elif any(v.get("impact_speed") is not None for v in vehicles) or case.get("restitution") is not None:
        text += (" A collinear collision: momentum along the line with an assumed restitution or one known impact "
                 "speed; \u0393 along the line of motion.")
    return text


# ------------------------------------------------------------------- PIM sheet --

ENERGY_CAPTION = (
    "Loss = initial \u2212 final kinetic energy (translation and yaw). It splits into the work of the "
    "normal impulse at C (crush) and of the tangential impulse (sliding, shearing), computed for an "
    "impulse that grows in the fixed ratio \u03bc, as the article's sheets do. The range columns bound "
    "that split over every impulse history in which neither impulse component reverses; the total "
    "does not depend on the history. Yaw energy after impact is the rotational part of the final energy, "
    "which a point-mass (COLM) analysis leaves out."
)


def pim_tables(result, case: dict, axes: str = "crashcalc") -> list[Table]:
    """The PIM sheets (Figs. 8 and 10) as tables, in the sheets' order and precision (``axes`` "sae": in SAE
    axes)."""
    system = result.system
    rep = result
    sae = axes == "sae"
    note = AXES_CAPTION if sae else ""
    names = vehicle_names(case)
    lever = [one(f"d{k}", "length", f"lever_arms.{k}", F3) for k in "abcdef"]
    friction = [one("Available friction \u03bcf", "", "available_friction", F3),
                one("Contact at C (1 = sliding)", "", "sliding", CONTACT)] if _has(rep, "available_friction") else []
    return [
        build("constants", "Constants of the impact", ("Value",), [
            one("Reduced mass m\u0304", "mass", "reduced_mass", F3),
            one("k1\u00b2 = I1/m1", "length^2", "radius_of_gyration_squared.0", F3),
            one("k2\u00b2 = I2/m2", "length^2", "radius_of_gyration_squared.1", F3),
            one("q", "", "q", F3),
            one("vrn (normal closing velocity at C)", "speed", "closing_velocity.0", F3),
            one("vrt (tangential relative velocity at C)", "speed", "closing_velocity.1", F3),
            one("r = vrt/vrn", "", "velocity_ratio", F3),
            *lever,
            one("A", "", "A", F3),
            one("B", "", "B", F3),
            one("C", "", "C", F3),
            one("D = 1 + C", "", "D", F3),
            one("Coefficient of restitution e", "", "restitution", F3),
            one("Critical impulse ratio \u03bc0", "", "critical_impulse_ratio", F3),
            one("\u03bc as % of \u03bc0", "percent", "impulse_ratio_pct", F1),
            one("Impulse ratio \u03bc", "", "impulse_ratio", F3),
            *friction,
            one("Crush angle \u0393", "angle", "crush_angle", F3),
        ], rep, system, "Appendix B. da, db locate C from CG2 and dc, dd from C to CG1 in n-t; "
                        "de = dc \u2212 \u03bc dd, df = da \u2212 \u03bc db."
           + (FRICTION_CAPTION if friction else "") + (PIM_FIXED_CAPTION if _fixed(rep) else "") + note, sae),
        build("initial", "Initial velocity", names, [*([_fixed_row()] if _fixed(rep) else []),
                                                     *_velocity_specs("initial_velocity", "initial_yaw_rate",
                                                                      "initial_speed", "initial_velocity_nt",
                                                                      "initial_velocity_c_nt", lower=True)],
              rep, system, "vC: velocity of the impact center C as a point of each vehicle." + note, sae),
        build("final", "Final velocity", names, _velocity_specs("velocity", "yaw_rate", "speed", "velocity_nt",
                                                               "velocity_c_nt", lower=False),
              rep, system, "Eq. 26-31. With e = 0 the normal velocities of C end equal; with \u03bc = \u03bc0 "
                           "the tangential ones too. Direction: of the CG's motion after impact." + note, sae),
        build("speeds", "Speeds, velocity change, PDOF and EDR", names, [
            veh("Initial speed", "speed_display", "initial_speed{disp}.{i}", F1),
            veh("Final speed", "speed_display", "speed{disp}.{i}", F1),
            veh("\u0394V", "speed_display", "delta_v{disp}.{i}", F1),
            veh("\u0394V", "speed", "delta_v.{i}", F1),
            veh("\u0394\u03c9 = \u03a9 \u2212 \u03c9 (CCW +)", "yaw_rate", "delta_yaw_rate.{i}", F1),
            veh("PDOF (clockwise from the front)", "angle", "pdof.{i}", F1),
            veh("EDR \u0394V = \u0394V cos(PDOF)", "speed", "edr_delta_v.{i}", F1),
            veh("EDR \u0394V", "speed_display", "edr_delta_v{disp}.{i}", F1),
            *_ees_rows(rep, F1),
        ], rep, system, "EDR \u0394V is Eq. 33: the component of \u0394V along the vehicle's heading. "
                        "\u0394\u03c9 is the change of yaw rate."
           + (EES_CAPTION if _has(rep, "energy_equivalent_speed") else "") + note, sae),
        build("energy", "System kinetic energy", ("Value", "% of initial", "Range from", "Range to"), [
            Spec("Initial", "energy", ("energy.initial", None, None, None), (E1, F1, E1, E1)),
            Spec("Final", "energy", ("energy.final", None, None, None), (E1, F1, E1, E1)),
            Spec("Loss (total)", "energy", ("energy.loss", "energy.loss_pct", None, None), (E1, F1, E1, E1)),
            Spec("Normal (crush) part of the loss", "energy",
                 ("energy.normal", "energy.normal_pct", "energy.normal_range.0", "energy.normal_range.1"),
                 (E1, F1, E1, E1)),
            Spec("Tangential part of the loss", "energy",
                 ("energy.tangential", "energy.tangential_pct", "energy.tangential_range.0",
                  "energy.tangential_range.1"), (E1, F1, E1, E1)),
            Spec("Yaw energy after impact", "energy", ("energy.rotational_final", None, None, None),
                 (E1, F1, E1, E1)),
            *_crush_rows(rep, names, columns_after=3),
        ], rep, system, ENERGY_CAPTION + (CRUSH_CAPTION if _has(rep, "crush_energy") else "") + note, sae),
        build("impulse", "Impulse on vehicle 1 (vehicle 2 receives the opposite)", ("Value",), [
            one("Px", "impulse", "impulse.x", F1),
            one("Py", "impulse", "impulse.y", F1),
            one("P (magnitude)", "impulse", "impulse.magnitude", F1),
            one("Pn", "impulse", "impulse.n", F1),
            one("Pt = \u03bc Pn", "impulse", "impulse.t", F1),
            one("Direction \u03b1 of P", "angle", "impulse.direction", F1),
        ], rep, system, "Pn = m\u0304 (1 + e) vrn q, Pt = \u03bc Pn." + note, sae),
    ]


FRICTION_CAPTION = (" With available friction \u03bcf: \u03bc = sign(\u03bc0) min(|\u03bc0|, \u03bcf); C slides "
                    "throughout where |\u03bc0| > \u03bcf, and sticks (\u03bc = \u03bc0) otherwise.")
PIM_FIXED_CAPTION = (" Against a fixed object m2 and I2 are infinite (\u2014): m\u0304 is m1, and the "
                     "coefficients are the limit of Appendix B; the object does not move.")


def _velocity_specs(vel: str, yaw: str, speed: str, nt: str, cnt: str, lower: bool) -> list[Spec]:
    v, w = ("v", "\u03c9") if lower else ("V", "\u03a9")
    return [
        veh(f"{v}x", "speed", vel + ".{i}.0", F2),
        veh(f"{v}y", "speed", vel + ".{i}.1", F2),
        veh(f"{w} yaw rate (CCW +)", "yaw_rate", yaw + ".{i}", F2),
        veh(f"{v} speed", "speed", speed + ".{i}", F2),
        *([] if lower else [veh("Direction of travel", "angle", "direction.{i}", F1)]),
        veh(f"{v}n", "speed", nt + ".{i}.0", F2),
        veh(f"{v}t", "speed", nt + ".{i}.1", F2),
        veh(f"{v}Cn at C", "speed", cnt + ".{i}.0", F2),
        veh(f"{v}Ct at C", "speed", cnt + ".{i}.1", F2),
    ]


# ---------------------------------------------------------------- comparison --

COMPARE_COLUMNS = ("Point mass (COLM)", "Planar impact (PIM)", "Difference (PIM \u2212 COLM)")

# label, unit kind, COLM path (None: COLM has no such quantity), PIM path, format (Table 1's precision)
COMPARE_ROWS = (
    ("V1n, final", "speed", "separation_velocity_nt.0.0", "velocity_nt.0.0", F2),
    ("V1t, final", "speed", "separation_velocity_nt.0.1", "velocity_nt.0.1", F2),
    ("V2n, final", "speed", "separation_velocity_nt.1.0", "velocity_nt.1.0", F2),
    ("V2t, final", "speed", "separation_velocity_nt.1.1", "velocity_nt.1.1", F2),
    ("\u03a91 (final yaw rate)", "yaw_rate", None, "yaw_rate.0", F1),
    ("\u03a92 (final yaw rate)", "yaw_rate", None, "yaw_rate.1", F1),
    ("KE loss", "energy", "energy.loss", "energy.loss", E0),
    ("KE loss, % of initial", "percent", "energy.loss_pct", "energy.loss_pct", F1),
    ("\u0394V1", "speed", "delta_v.0", "delta_v.0", F1),
    ("\u0394V2", "speed", "delta_v.1", "delta_v.1", F1),
    ("Pn", "impulse", "impulse.n", "impulse.n", F0),
    ("Pt", "impulse", "impulse.t", "impulse.t", F0),
    ("PDOF 1", "angle", "pdof.0", "pdof.0", F1),
    ("PDOF 2", "angle", "pdof.1", "pdof.1", F1),
)


@dataclass(frozen=True)
class CompareTable(Table):
    """Table 1: COLM and PIM side by side, the difference, and which rows differ much."""

    flagged: tuple = ()      # per row: True where the methods differ much or COLM has no such quantity

    def display(self) -> pd.DataFrame:
        data = []
        for r in self.rows:
            texts = r.texts()
            if r.values[0] is None:
                texts[0] = DASH
                texts[2] = DASH
            data.append([r.label, *texts, r.unit])
        return pd.DataFrame(data, columns=["Quantity", *self.columns, "Unit"])

    def highlight(self) -> pd.DataFrame:
        """CSS per displayed cell: the difference column is shaded on flagged rows."""
        css = pd.DataFrame("", index=range(len(self.rows)), columns=["Quantity", *self.columns, "Unit"])
        for k, flag in enumerate(self.flagged):
            if flag:
                css.loc[k, self.columns[2]] = HIGHLIGHT_CSS
        return css

    def styled(self):
        """``display()`` as a pandas Styler with :meth:`highlight` applied."""
        css = self.highlight()
        return self.display().style.apply(lambda _: css, axis=None)


def differs(colm_value: float, pim_value: float, kind: str) -> tuple[float, bool]:
    """PIM - COLM (angles wrapped to [-180, 180)) and whether it counts as a large difference."""
    if kind == "angle":
        d = float(wrap180(pim_value - colm_value))
        return d, abs(d) > HIGHLIGHT_DEGREES
    d = pim_value - colm_value
    scale = max(abs(colm_value), abs(pim_value))
    return d, scale > 0 and abs(d) > HIGHLIGHT_RELATIVE * scale


def compare_table(colm_result, pim_result) -> CompareTable:
    """Table 1 of the article: final velocities, yaw rates, energy, delta-V, impulses, PDOF."""
    system = colm_result.system
    if pim_result.system != system:
        raise ValueError("units: the COLM and PIM results must be in the same unit system")
    crep, prep = colm_result, pim_result
    rows, flags = [], []
    for lab, kind, cpath, ppath, fmt in COMPARE_ROWS:
        p = _value(prep, ppath)
        if cpath is None:
            rows.append(Row(lab, unit_text(kind, system), (None, p, None), (fmt, fmt, fmt),
                            (None, ppath, None)))
            flags.append(True)
            continue
        c = _value(crep, cpath)
        d, big = differs(c, p, kind)
        rows.append(Row(lab, unit_text(kind, system), (c, p, d), (fmt, fmt, fmt), (cpath, ppath, None)))
        flags.append(big)
    caption = ("As the article's Table 1. The difference column is shaded where the two methods differ by "
               f"more than {HIGHLIGHT_RELATIVE:.0%} of the larger value (angles: by more than "
               f"{HIGHLIGHT_DEGREES:g} deg, wrapped to [-180, 180)), and where point-mass mechanics has no "
               f"such quantity ({DASH}: COLM ignores yaw).")
    return CompareTable("table1", "COLM vs PIM, laid out as Table 1", COMPARE_COLUMNS, tuple(rows), caption, tuple(flags))
