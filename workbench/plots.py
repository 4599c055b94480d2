"""Diagrams of a solved collision: configuration, impulse and PDOF, velocities, momentum.

matplotlib only (never streamlit). Every figure is a :class:`matplotlib.figure.Figure`
made here without pyplot (on its own Agg canvas), so no global figure state is
touched and the module works under any backend, including ``matplotlib.use("Agg")``.
Render a figure with :func:`png_bytes` (or pass it to ``st.pyplot``), then close it
(:func:`close`, or ``plt.close(fig)``, which is harmless). Every ``plot_*`` function
draws into ``ax`` (a new figure when None) and returns the Axes; every ``*_figure``
function returns a new Figure.

Speed: a figure made here is laid out once, by arithmetic, when it is made
(:func:`_layout`): the axes box gets the data's aspect ratio, fixed margins sized
from the measured tick labels, and the legend goes under the x axis. So no layout
engine runs at draw time and :func:`png_bytes` draws once (no
``bbox_inches="tight"``, which draws twice). A diagram costs about 50-80 ms at
:data:`SCREEN_DPI`, against 130-300 ms with constrained layout and a tight box.
Axes given by the caller are left where they are (the legend then sits under the
axes, for the caller's layout engine).

Conventions are those of :mod:`crashcalc.geometry`: angles in degrees
counter-clockwise from +x; heading = where the front points; the impact center
C is located from each CG by d and phi (from the forward axis), so
``CG_i = C - r_i`` with r_i of length d_i in the direction heading_i + phi_i;
``n = (cos G, sin G)``, ``t = (-sin G, cos G)``, G = crush angle; the impulse P
acts on vehicle 1 and -P on vehicle 2; PDOF is clockwise positive from the
front, 0 = force arriving head-on at the front.

Arguments shared by the functions:

dims : ((length1, width1), (length2, width2))
    Overall vehicle sizes [length, in the case's unit system].
names : (str, str)
    Vehicle labels (shown in the legend).
system : {"US", "SI"}
    Unit system of the result, for the unit labels only.

Artists that tests (and anyone post-processing a figure) may look for carry a
``gid``: ``vehicle-1``/``vehicle-2`` (outline polygons, corners front-left,
front-right, rear-right, rear-left), ``front-i`` (front edge line), ``cg-i``
(CG circle), ``impact-center``, ``crush-plane``, ``axis-n``/``axis-t``,
``gamma``, ``impulse-i`` (annotations: ``xyann`` is the tail, ``xy`` the head),
``impulse-label-i`` (text: magnitude, then "PDOF x.x°"), ``pdof-i-arc`` (the PDOF
angle: from the vehicle's axis to the arrow), ``velocity-pre-i``/``velocity-post-i``,
``momentum-pre-i``/``momentum-post-i``/``momentum-total``.
"""

from __future__ import annotations

import dataclasses
import io
import json

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Arc, Circle, Patch, Polygon, Wedge
from matplotlib.ticker import MaxNLocator, StrMethodFormatter
from matplotlib.transforms import offset_copy

from crashcalc.geometry import cosd, sind, wrap180
from crashcalc.results import COLMResult, PIMResult
from crashcalc.units import check_system, display_factor, label

#: Vehicle colours (Okabe-Ito blue and vermillion: distinct for colour-blind readers).
COLORS = ("#0072B2", "#D55E00")
INK = "#222222"
GUIDE = "#808080"
TOTAL = "#b0b0b0"
FIGSIZE = (7.0, 6.4)
#: Most intervals between the ticks of an axis (MaxNLocator's nbins).
TICKS = 8
#: The same for the two panels of :func:`compare_impulse_figure`.
COMPARE_TICKS = 5
#: Resolution of the diagrams on the page [dots per inch]; a 7 in wide diagram is 700 px.
SCREEN_DPI = 100
#: Resolution of the PNG downloads (for reports) [dots per inch].
PRINT_DPI = 200
#: zlib level of the page PNGs (1: fastest, a third larger than the default 6) and of the downloads.
SCREEN_PNG_COMPRESSION = 1
PRINT_PNG_COMPRESSION = 6
#: Fixed parts of a diagram's layout [in]: space for the title above the axes, to the right of
#: each axes, between the x axis and the legend, below the legend, and around measured labels.
TITLE_SPACE = 0.42
RIGHT_SPACE = 0.25
LEGEND_GAP = 0.1
BOTTOM_SPACE = 0.1
LABEL_PAD = 0.1
#: Height / width of an axes box is kept in this range; beyond it the data limits grow instead.
ASPECT_RANGE = (0.45, 1.35)
FONT = 9.5
SUB = "₁₂"
#: Default length of the largest impulse arrow, as a share of the mean vehicle length.
ARROW_SHARE = 0.7
PDOF_NOTE = "PDOF: clockwise + from the front, 0° = head-on at the front"


# ------------------------------------------------------------------ helpers --

def _u(deg) -> np.ndarray:
    """Unit vector in direction ``deg``."""
    return np.array([float(cosd(deg)), float(sind(deg))])


def _angle_of(vec) -> float:
    return float(np.degrees(np.arctan2(vec[1], vec[0])))


def new_figure(figsize=FIGSIZE) -> Figure:
    """A Figure of its own (not pyplot's) on an Agg canvas, at :data:`SCREEN_DPI`, with no layout engine."""
    fig = Figure(figsize=figsize, dpi=SCREEN_DPI)
    FigureCanvasAgg(fig)
    return fig


def _new_axes(ax, figsize=FIGSIZE):
    """``ax``, or the axes of a new figure (the caller lays it out with :func:`_layout` when done)."""
    if ax is not None:
        return ax
    return new_figure(figsize).add_axes((0.12, 0.35, 0.83, 0.55))


def _legend_size(legend) -> tuple[float, float]:
    """(width, height) of a legend as drawn [in]; (0, 0) for None. Lays out its text once (the draw reuses it)."""
    if legend is None:
        return 0.0, 0.0
    box = legend.get_window_extent(legend.figure.canvas.get_renderer())
    return box.width / legend.figure.dpi, box.height / legend.figure.dpi


def _y_label_space(ax) -> float:
    """Width left of an axes for its y tick labels and y label [in], from the tick labels' text.

    The labels are not laid out (creating the ticks is much of a draw's cost):
    every character is taken as wide as the widest one used in numbers
    (the minus sign, 0.84 em of DejaVu Sans); the tick labels are :data:`FONT` (:func:`_frame`).
    """
    axis = ax.yaxis
    lo, hi = sorted(ax.get_ylim())
    locs = [v for v in axis.get_major_locator()() if lo <= v <= hi]
    texts = axis.get_major_formatter().format_ticks(locs) if locs else [""]
    chars = max(len(t) for t in texts)
    label = axis.label.get_size() * 1.2 if axis.label.get_text() else 0.0
    return (chars * 0.84 * FONT + label + 3.5 + 4.0 + 6.0) / 72.0      # + tick length, tick pad, label pad


def _x_label_space(ax) -> float:
    """Height below an axes for its x tick labels (:data:`FONT`, see :func:`_frame`) and x label [in]."""
    label = ax.xaxis.label.get_size() * 1.25 if ax.xaxis.label.get_text() else 0.0
    return (FONT * 1.25 + label + 3.5 + 3.5 + 4.0 + 2.0) / 72.0      # + tick length, tick pad, label pad


def _layout(fig, axes, width=FIGSIZE[0], top=TITLE_SPACE, left=None) -> None:
    """Size ``fig`` and place ``axes`` (side by side, one row) and their legends, without a layout engine.

    Each axes gets a left margin for its y tick labels and label, the same
    width as the others, and a height from its data aspect ratio (equal aspect:
    the box shows the data limits exactly; beyond :data:`ASPECT_RANGE` the
    shorter side's limits are widened to fill the box). Each legend (measured)
    hangs under its axes' x axis, centred on it. The figure is as tall as that
    needs and at least ``width`` wide (wider if a legend needs it). ``left`` [in] fixes the left
    margin instead of measuring it (so that figures drawn apart get equal boxes).
    """
    legends = [lg if lg is not None and lg.get_visible() else None for lg in (ax.get_legend() for ax in axes)]
    sizes = [_legend_size(lg) for lg in legends]
    width = max(width, len(axes) * (max(w for w, _ in sizes) + 0.3))
    leg_h = max(h for _, h in sizes)
    below = max(_x_label_space(ax) for ax in axes)
    ratios = [np.ptp(ax.get_ylim()) / np.ptp(ax.get_xlim()) for ax in axes]
    ratio = float(np.clip(max(ratios), *ASPECT_RANGE))
    lefts = [0.8 if left is None else left] * len(axes)
    for _ in range(1 if left is not None else 2):   # y ticks depend on the box height: a guess, then the result
        box_w = (width - sum(lefts) - RIGHT_SPACE * len(axes)) / len(axes)
        box_h = box_w * ratio
        height = top + box_h + below + (LEGEND_GAP + leg_h if leg_h else 0.0) + BOTTOM_SPACE
        fig.set_size_inches(width, height)
        x = 0.0
        for ax, margin in zip(axes, lefts):
            ax.set_position(((x + margin) / width, (height - top - box_h) / height, box_w / width, box_h / height))
            x += margin + box_w + RIGHT_SPACE
        lefts = [_y_label_space(ax) for ax in axes] if left is None else lefts
    for ax, lg in zip(axes, legends):
        if ax.get_aspect() == 1.0:
            _fill_box(ax, ratio)
        if lg is not None:
            pos = ax.get_position()
            lg.set_loc("upper center")
            lg.set_bbox_to_anchor(((pos.x0 + pos.x1) / 2, (height - top - box_h - below - LEGEND_GAP) / height),
                                  transform=fig.transFigure)


def _fill_box(ax, ratio) -> None:
    """Widen the x or the y limits (about their middle) so that equal-aspect data fill a box of height /
    width ``ratio`` (matplotlib would shrink the box instead)."""
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    dx, dy = x1 - x0, y1 - y0
    if dy > ratio * dx:
        grow = (dy / ratio - dx) / 2
        ax.set_xlim(x0 - grow, x1 + grow)
    elif dy < ratio * dx:
        grow = (ratio * dx - dy) / 2
        ax.set_ylim(y0 - grow, y1 + grow)


def _require_one(result, what, per_vehicle, scalar=()):
    """Refuse a result that holds many cases: the diagrams draw one case at a time."""
    bad = [(n, np.shape(getattr(result, n))) for n in per_vehicle if np.shape(getattr(result, n)) != (2,)]
    bad += [(n, np.shape(getattr(result, n))) for n in scalar if np.ndim(getattr(result, n)) != 0]
    if bad:
        name, shape = bad[0]
        raise ValueError(f"{what}: the diagrams draw one case at a time; this result holds many cases "
                         f"({name} has shape {shape})")


def _one_case(result, what="result"):
    """Refuse a broadcast result (the diagrams draw one case) or a masked, invalid one."""
    _require_one(result, what, ("heading", "pdof", "delta_v"), ("crush_angle", "valid"))
    if not bool(np.all(result.valid)):
        raise ValueError(f"{what}: not a valid collision (valid is False, its outputs are NaN), so there is "
                         "nothing to draw; see the calculation's error message")


def _check_system(system, *results):
    """The unit system for the labels; it must be the one the results were computed in."""
    system = check_system(system)
    for res in results:
        if getattr(res, "system", system) != system:
            raise ValueError(f"system: the result is in {res.system} units, so its diagram cannot be labelled "
                             f"in {system} units; convert the case (crashcalc.case.convert_case) and solve again")
    return system


def _check_dims(dims):
    try:
        pairs = tuple((float(dims[i][0]), float(dims[i][1])) for i in (0, 1))
    except (TypeError, IndexError, ValueError):
        raise ValueError(f"dims: must be ((length1, width1), (length2, width2)); got {dims!r}") from None
    for i, pair in enumerate(pairs):
        for k, what in enumerate(("length", "width")):
            if not (np.isfinite(pair[k]) and pair[k] > 0):
                raise ValueError(f"dims[{i}][{k}]: the {what} of vehicle {i + 1} must be a finite number > 0; "
                                 f"got {pair[k]!r}")
    return pairs


def _names(names):
    if names is None:
        return ("Veh 1", "Veh 2")
    if isinstance(names, str) or len(names) != 2:
        raise ValueError(f"names: must be two labels; got {names!r}")
    return tuple(str(n) for n in names)


def _fmt(x: float) -> str:
    """Thousands separators for large values, 3 significant digits for small ones."""
    return f"{x:,.0f}" if abs(x) >= 100 else f"{x:.3g}"


def _arrow(ax, tail, head, color, gid=None, lw=2.2, ls="-", zorder=6, head_size=16):
    """An arrow in data coordinates from ``tail`` to ``head``; returns the Annotation."""
    props = dict(arrowstyle="-|>", color=color, lw=lw, linestyle=ls, shrinkA=0, shrinkB=0,
                 mutation_scale=head_size)
    return ax.annotate("", xy=tuple(map(float, head)), xytext=tuple(map(float, tail)), xycoords="data",
                       textcoords="data", arrowprops=props, zorder=zorder, gid=gid)


def _text_beyond(ax, point, direction, text, color=INK, gid=None, boxed=True, **kw):
    """Text anchored at ``point`` and extending away from it along ``direction`` [deg]."""
    u = _u(direction)
    ha = "left" if u[0] > 0.38 else "right" if u[0] < -0.38 else "center"
    va = "bottom" if u[1] > 0.38 else "top" if u[1] < -0.38 else "center"
    box = dict(boxstyle="round,pad=0.2", fc="white", ec=color, lw=0.6, alpha=0.9) if boxed else None
    kw.setdefault("bbox", box)
    kw.setdefault("fontsize", FONT)
    return ax.text(float(point[0]), float(point[1]), text, color=color, ha=ha, va=va, zorder=12, gid=gid, **kw)


def _angle_arc(ax, center, start, sweep, radius, color, text, gid=None, text_radius=1.3, fontsize=FONT):
    """An arc from direction ``start`` sweeping ``sweep`` deg (CCW +), labelled at its middle."""
    lo, hi = sorted((float(start), float(start + sweep)))
    ax.add_patch(Arc(tuple(center), 2 * radius, 2 * radius, theta1=lo, theta2=hi, color=color, lw=1.3, zorder=7,
                     gid=f"{gid}-arc" if gid else None))
    at = np.asarray(center) + text_radius * radius * _u(start + sweep / 2)
    return _text_beyond(ax, at, start + sweep / 2, text, color=color, gid=gid, boxed=False, fontsize=fontsize,
                        bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.85))


def _fit(ax, points, pad):
    """Limits around ``points`` with ``pad`` margin, equal aspect."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    lo, hi = pts.min(axis=0) - pad, pts.max(axis=0) + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal", adjustable="box")


def _frame(ax, system, kind, prefix=""):
    unit = label(kind, system)
    ax.set_xlabel(f"{prefix}x [{unit}]", fontsize=FONT + 0.5)
    ax.set_ylabel(f"{prefix}y [{unit}]", fontsize=FONT + 0.5)
    ax.grid(True, lw=0.4, alpha=0.4)
    ax.tick_params(labelsize=FONT)
    for axis in (ax.xaxis, ax.yaxis):      # at most ~9 ticks: every tick costs about 1 ms to draw
        axis.set_major_locator(MaxNLocator(nbins=TICKS, steps=[1, 2, 2.5, 5, 10]))


def _legend_below(ax, handles, title=None, ncol=1, visible=True):
    """Legend under the x label (kept out of the drawing); :func:`_layout` places it in a figure made here.
    A legend that is not ``visible`` is neither drawn nor given room: :func:`legend_key` still reads it
    (the page shows it as text beside the diagram)."""
    where = offset_copy(ax.transAxes, fig=ax.figure, y=-42, units="points")
    leg = ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=where,
                    ncol=ncol, fontsize=FONT, title=title, title_fontsize=FONT, frameon=False,
                    handlelength=2.4, alignment="left", borderaxespad=0.0)
    leg.set_visible(visible)
    return leg


def _vehicle_handle(i, text):
    return Patch(fc=COLORS[i] + "33", ec=COLORS[i], lw=1.6, label=text)


def _cg_handle():
    return Line2D([], [], ls="", marker="o", ms=8, mfc=INK, mfcalt="white", mec=INK, fillstyle="left",
                  label="CG (centre of gravity)")


def _c_handle():
    return Line2D([], [], ls="", marker="o", ms=9, mfc="white", mec=INK, mew=2, label="C (impact center)")


# ------------------------------------------------------------------ geometry --

def vehicle_corners(cg, heading, length, width) -> np.ndarray:
    """Corners of a length x width rectangle centred on ``cg``, front along ``heading`` [deg].

    Order: front-left, front-right, rear-right, rear-left (left = counter-clockwise side).

    >>> vehicle_corners((0, 0), 90, 4, 2).round(6).tolist()
    [[-1.0, 2.0], [1.0, 2.0], [1.0, -2.0], [-1.0, -2.0]]
    """
    f, left = _u(heading) * length / 2, _u(heading + 90) * width / 2
    c = np.asarray(cg, dtype=float)
    return np.array([c + f + left, c + f - left, c - f - left, c - f + left]) + 0.0


def cg_positions(pim_result) -> np.ndarray:
    """CG of each vehicle (rows) with the impact center C at the origin: CG_i = C - r_i [length].

    r_i has length ``impact_distance[i]`` and direction ``heading[i] + impact_angle[i]``.
    """
    h, phi, d = (np.asarray(getattr(pim_result, k), dtype=float)
                 for k in ("heading", "impact_angle", "impact_distance"))
    return np.array([-d[i] * _u(h[i] + phi[i]) for i in (0, 1)]) + 0.0


def _cg_symbol(ax, xy, r, gid):
    """The usual quartered CG symbol, radius ``r`` [data units]."""
    # add_artist, not add_patch: the limits are set by _fit, and a wedge's data limits cost 1 ms each
    for k in range(4):
        ax.add_artist(Wedge(tuple(xy), r, 90 * k, 90 * (k + 1), fc=INK if k % 2 == 0 else "white", ec="none",
                            zorder=12.5))                     # above the labels: never hidden
    ax.add_artist(Circle(tuple(xy), r, fill=False, ec=INK, lw=1.0, zorder=12.5, gid=gid))


def _draw_vehicle(ax, i, cg, heading, length, width):
    """Outline, front mark (thick front edge and a chevron), CG symbol and number of vehicle ``i``."""
    color = COLORS[i]
    corners = vehicle_corners(cg, heading, length, width)
    ax.add_patch(Polygon(corners, closed=True, fc=color, alpha=0.12, lw=0, zorder=2))
    ax.add_patch(Polygon(corners, closed=True, fill=False, ec=color, lw=1.7, zorder=3, gid=f"vehicle-{i + 1}"))
    ax.plot(*corners[:2].T, color=color, lw=5, solid_capstyle="butt", zorder=3, gid=f"front-{i + 1}")
    f, left = _u(heading), _u(heading + 90)
    tip = np.asarray(cg) + f * 0.3 * length
    back = tip - f * min(0.1 * length, 0.35 * width)
    chevron = np.array([back + left * 0.22 * width, tip, back - left * 0.22 * width])
    ax.plot(*chevron.T, color=color, lw=2.2, solid_joinstyle="miter", zorder=3)
    _cg_symbol(ax, cg, 0.028 * max(length, 4 * width), gid=f"cg-{i + 1}")
    num = np.asarray(cg) - f * 0.34 * length
    ax.text(*num, str(i + 1), color=color, fontsize=FONT + 6, weight="bold", ha="center", va="center", zorder=4,
            alpha=0.9)
    return corners


def _free_direction(taken) -> float:
    """Of 24 directions [deg], the one farthest (in angle) from every direction in ``taken``."""
    cands = np.arange(0.0, 360.0, 15.0) + 7.5
    gaps = [min(abs(float(wrap180(c - t))) for t in taken) for c in cands]
    return float(cands[int(np.argmax(gaps))])


def _draw_center(ax, size, taken):
    """C marked at the origin, its label in the direction least used by lines leaving C."""
    ax.plot(0.0, 0.0, "o", ms=10, mfc="white", mec=INK, mew=2.2, zorder=13, gid="impact-center")
    ax.plot(0.0, 0.0, "o", ms=2.5, color=INK, zorder=14)
    where = _free_direction(taken)
    _text_beyond(ax, 0.05 * size * _u(where), where, "C", boxed=False, fontsize=FONT + 3, weight="bold",
                 bbox=dict(boxstyle="round,pad=0.08", fc="white", ec="none", alpha=0.75))


def _draw_plane(ax, gamma, size, cgs):
    """The crush plane: a line through C along t, labelled near the end farther from both CGs."""
    n, t = _u(gamma), _u(gamma + 90)
    ends = np.array([-0.8 * size * t, 0.8 * size * t])
    ax.plot(*ends.T, ls=(0, (6, 3)), color=GUIDE, lw=1.3, zorder=4, gid="crush-plane")
    rot = (gamma + 90.0) % 180.0
    rot = rot - 180.0 if rot > 90.0 else rot
    spots = [k * 0.68 * size * t - 0.07 * size * n for k in (1.0, -1.0)]
    at = max(spots, key=lambda p: min(np.hypot(*(p - c)) for c in cgs))
    ax.text(*at, "crush plane", fontsize=FONT - 1, color=GUIDE, ha="center", va="center", rotation=rot,
            rotation_mode="anchor", zorder=4)
    return ends


def _draw_nt(ax, gamma, size):
    """n and t arrows at C, and Gamma from +x to n."""
    n, t = _u(gamma), _u(gamma + 90)
    for vec, name in ((n, "n"), (t, "t")):
        _arrow(ax, (0, 0), 0.28 * size * vec, INK, gid=f"axis-{name}", lw=1.6, zorder=11, head_size=13)
        _text_beyond(ax, 0.3 * size * vec, _angle_of(vec), name, boxed=False, fontsize=FONT + 3, style="italic",
                     weight="bold")
    g = float(wrap180(gamma))
    ax.plot([0, 0.22 * size], [0, 0], color=GUIDE, lw=0.9, ls=":", zorder=4)
    text = _angle_arc(ax, (0, 0), 0.0, g, 0.17 * size, INK, f"Γ = {g:.1f}°", gid="gamma")
    text.set_position(tuple(0.2 * size * _u(g / 2 - 25 if g >= 0 else g / 2 + 25)))
    text.set_ha("left")
    text.set_va("top" if g >= 0 else "bottom")
    return text


def _draw_pair(ax, res, dims):
    """Both vehicles at C (origin) with the crush plane; returns (cgs, size, points to fit)."""
    cgs, heads = cg_positions(res), np.asarray(res.heading, dtype=float)
    size = max(d[0] for d in dims)
    corners = [_draw_vehicle(ax, i, cgs[i], heads[i], *dims[i]) for i in (0, 1)]
    for i in (0, 1):
        ax.plot([cgs[i][0], 0], [cgs[i][1], 0], ls=":", color=COLORS[i], lw=1.3, zorder=4)
    plane = _draw_plane(ax, float(res.crush_angle), size, cgs)
    return cgs, size, np.vstack(corners + [plane])


# --------------------------------------------------------------- configuration --

def plot_configuration(pim_result, dims, names, system, ax=None, legend=True):
    """The collision configuration to scale, C at the origin (equal aspect). Returns the Axes.

    With ``legend=False`` the legend is made but hidden (see :func:`legend_key`); so in the others.
    """
    if not isinstance(pim_result, PIMResult):
        raise ValueError(f"pim_result: the configuration needs a PIMResult (C, d, phi); "
                         f"got {type(pim_result).__name__}")
    _require_one(pim_result, "pim_result", ("heading", "impact_distance", "impact_angle"), ("crush_angle",))
    system, dims, names = _check_system(system, pim_result), _check_dims(dims), _names(names)
    owns, ax = ax is None, _new_axes(ax)
    cgs, size, pts = _draw_pair(ax, pim_result, dims)
    _draw_nt(ax, float(pim_result.crush_angle), size)
    g = float(pim_result.crush_angle)
    _draw_center(ax, size, [g, g + 90, g - 90, 0.0] + [_angle_of(c) for c in cgs])
    unit = label("length", system)
    d, phi, h = (np.asarray(getattr(pim_result, k), float) for k in ("impact_distance", "impact_angle", "heading"))
    handles = [_vehicle_handle(i, f"{i + 1}: {names[i]}, heading {h[i]:.1f}°; C at d = {d[i]:.2f} {unit}, "
                                  f"φ = {phi[i]:.1f}°") for i in (0, 1)]
    _legend_below(ax, handles + [_cg_handle(), _c_handle()], ncol=1, visible=legend)
    _fit(ax, pts, 0.12 * size)
    _frame(ax, system, "length")
    ax.set_title("Collision configuration to scale (C at the origin)", fontsize=FONT + 2)
    if owns:
        _layout(ax.figure, [ax])
    return ax


def configuration_figure(pim_result, dims, names, system, legend=True) -> Figure:
    """A new Figure with :func:`plot_configuration`."""
    return plot_configuration(pim_result, dims, names, system, legend=legend).figure


# --------------------------------------------------------------------- impulse --

def _impulse_vectors(result) -> np.ndarray:
    """Impulse on vehicle 1 and on vehicle 2 (rows) [impulse]."""
    p = np.array([float(result.impulse.x), float(result.impulse.y)])
    return np.array([p, -p])


def default_impulse_scale(results, dims) -> float:
    """Length per unit impulse making the largest impulse arrow :data:`ARROW_SHARE` of the mean vehicle length."""
    biggest = max(float(r.impulse.magnitude) for r in results)
    mean_len = 0.5 * (dims[0][0] + dims[1][0])
    return ARROW_SHARE * mean_len / biggest if biggest > 0 else 1.0


def _impulse_arrow(ax, i, tail, vec, ref, pdof, arc_at, text, size):
    """Arrow of the impulse on vehicle ``i``, its PDOF arc from the reference axis ``ref``, and one label
    (magnitude and PDOF) at the arrow's free end, where it cannot collide with the arc or the CG."""
    length = float(np.hypot(*vec))
    radius = max(0.45 * length, 0.14 * size)
    _arrow(ax, tail, tail + vec, COLORS[i], gid=f"impulse-{i + 1}", lw=3.0, zorder=12, head_size=20)
    ref_end = arc_at + max(0.85 * length, 1.2 * radius) * _u(ref)
    ax.plot(*np.array([arc_at, ref_end]).T, ls=":", color=COLORS[i], lw=1.4, zorder=5)
    lo, hi = sorted((ref, ref - pdof))
    ax.add_patch(Arc(tuple(arc_at), 2 * radius, 2 * radius, theta1=lo, theta2=hi, color=COLORS[i], lw=1.6,
                     zorder=7, gid=f"pdof-{i + 1}-arc"))
    far = tail + vec if np.allclose(arc_at, tail) else tail
    away = _angle_of(vec) if np.allclose(arc_at, tail) else _angle_of(-vec)
    _text_beyond(ax, far + 0.06 * length * _u(away), away, f"{text}\nPDOF {pdof:.1f}°", color=COLORS[i],
                 gid=f"impulse-label-{i + 1}", weight="bold", linespacing=1.25)
    return far


def _impulse_points(res, dims, scale):
    """(points, size): what the impulse diagram of ``res`` shows (outlines, crush plane, arrows and room
    for their labels) and the longest vehicle length; no drawing (see :func:`compare_impulse_view`)."""
    heads, vecs = np.asarray(res.heading, float), _impulse_vectors(res) * scale
    size = max(d[0] for d in dims)
    if isinstance(res, PIMResult):
        cgs = cg_positions(res)
        t = _u(float(res.crush_angle) + 90)
        reach = [v * (1 + 0.6 * size / max(np.hypot(*v), 1e-9)) for v in vecs]   # room for the labels
        pts = [vehicle_corners(cgs[i], heads[i], *dims[i]) for i in (0, 1)] + [[-0.8 * size * t, 0.8 * size * t],
                                                                                reach]
    else:
        cgs = _colm_places(heads, dims, vecs)
        pts = [vehicle_corners(cgs[i], heads[i], *dims[i]) for i in (0, 1)] + [[cgs[i] - vecs[i] * 1.35]
                                                                                for i in (0, 1)]
    return np.vstack(pts), size


def _pim_impulse(ax, res, dims, scale):
    """PIM: both vehicles in configuration, each arrow from C into the vehicle it acts on."""
    cgs, size, _ = _draw_pair(ax, res, dims)
    heads, vecs = np.asarray(res.heading, float), _impulse_vectors(res) * scale
    g = float(res.crush_angle)
    _draw_center(ax, size, [g + 90, g - 90, _angle_of(vecs[0]), _angle_of(vecs[1])]
                 + [h + 180 for h in heads] + [_angle_of(c) for c in cgs])
    unit, mag = label("impulse", res.system), _fmt(float(res.impulse.magnitude))
    for i in (0, 1):
        # the arc at C runs from the rearward axis (PDOF 0: force pointing to the rear) to the arrow
        _impulse_arrow(ax, i, np.zeros(2), vecs[i], heads[i] + 180.0, float(res.pdof[i]), np.zeros(2),
                       f"on {i + 1}: {mag} {unit}", size)


def _colm_places(heads, dims, vecs):
    """CG positions for the side-by-side COLM diagram: vehicle 2 right of vehicle 1, no overlap."""
    ext = []
    for i in (0, 1):
        pts = np.vstack([vehicle_corners((0, 0), heads[i], *dims[i]), -vecs[i] * 1.3])
        ext.append((pts[:, 0].min(), pts[:, 0].max()))
    gap = 0.3 * max(d[0] for d in dims)
    return np.array([[0.0, 0.0], [ext[0][1] - ext[1][0] + gap, 0.0]])


def _colm_impulse(ax, res, dims, scale):
    """COLM: the two outlines side by side, each arrow pointing at the CG."""
    heads, vecs = np.asarray(res.heading, float), _impulse_vectors(res) * scale
    cgs = _colm_places(heads, dims, vecs)
    size = max(d[0] for d in dims)
    unit, mag = label("impulse", res.system), _fmt(float(res.impulse.magnitude))
    for i in (0, 1):
        _draw_vehicle(ax, i, cgs[i], heads[i], *dims[i])
        # the arc at the CG runs from the forward axis to the direction the force comes from
        _impulse_arrow(ax, i, cgs[i] - vecs[i], vecs[i], heads[i], float(res.pdof[i]), cgs[i],
                       f"on {i + 1}: {mag} {unit}", size)


def plot_impulse(result, dims, names, system, ax=None, title=None, scale=None, legend=True, span=None):
    """Impulse on each vehicle and its PDOF; COLMResult or PIMResult. Returns the Axes.

    PIM: both vehicles in configuration, each impulse arrow acting at C and
    pointing into the vehicle it acts on. COLM (no C): the two outlines side by
    side, each arrow pointing at the CG. ``scale`` is the arrow length per unit
    of impulse [length / impulse]; by default the arrow is 0.7 of the mean
    vehicle length (give two diagrams one scale to compare magnitudes, as
    :func:`compare_impulse_figure` does). ``span`` (width, height) [length]
    sets the data limits' size, centred on the drawing (one span for two
    diagrams: equal aspect then gives them one scale on equal boxes).
    """
    if not isinstance(result, (COLMResult, PIMResult)):
        raise ValueError(f"result: must be a COLMResult or a PIMResult; got {type(result).__name__}")
    _one_case(result)
    system, dims, names = _check_system(system, result), _check_dims(dims), _names(names)
    owns, ax = ax is None, _new_axes(ax)
    scale = default_impulse_scale([result], dims) if scale is None else float(scale)
    is_pim = isinstance(result, PIMResult)
    (_pim_impulse if is_pim else _colm_impulse)(ax, result, dims, scale)
    _fit(ax, *_impulse_limits(result, dims, scale, span))
    _frame(ax, system, "length")
    handles = [_vehicle_handle(i, f"{i + 1}: {names[i]}: PDOF {float(result.pdof[i]):.1f}°, "
                                  f"ΔV {_speed_text(float(result.delta_v[i]), system)}") for i in (0, 1)]
    where = "at C" if is_pim else "at the CG (point mass)"
    _legend_below(ax, handles + [_cg_handle()] + ([_c_handle()] if is_pim else []),
                  title=f"Arrows: impulse on each vehicle, acting {where}; equal and opposite.\n{PDOF_NOTE}",
                  visible=legend)
    ax.set_title(title or f"Impulse and PDOF ({'PIM' if is_pim else 'COLM'})", fontsize=FONT + 2)
    if owns:
        _layout(ax.figure, [ax])
    return ax


def impulse_figure(result, dims, names, system, title=None, legend=True) -> Figure:
    """A new Figure with :func:`plot_impulse`."""
    return plot_impulse(result, dims, names, system, title=title, legend=legend).figure


def _impulse_limits(result, dims, scale, span=None):
    """(points, pad) for :func:`_fit`: the drawing with a margin, or a box of ``span`` about its middle."""
    pts, size = _impulse_points(result, dims, scale)
    pad = 0.1 * size
    if span is None:
        return pts, pad
    mid = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    half = 0.5 * np.asarray(span, dtype=float)
    return np.array([mid - half, mid + half]), 0.0


#: Width of one panel of the compare diagram when drawn as a figure of its own [in] (two make the 12 in
#: of :func:`compare_impulse_figure`), and the steps of its ticks.
PANEL_WIDTH = 6.0
_STEPS = [1, 2, 2.5, 5, 10]


def compare_impulse_view(colm_result, pim_result, dims) -> dict:
    """What the two panels of the COLM-vs-PIM impulse diagram share, computed without drawing: the arrow
    ``scale`` [length / impulse], the data ``span`` (width, height) [length] of both (equal aspect on
    equal boxes: one scale for the outlines too), and the ``left`` margin [in] their y tick labels need.
    Each panel can then be drawn alone (:func:`compare_panel_figure`), and one that did not change kept."""
    dims = _check_dims(dims)
    scale = default_impulse_scale([colm_result, pim_result], dims)
    boxes = []
    for res in (colm_result, pim_result):
        pts, size = _impulse_points(res, dims, scale)
        boxes.append((pts.min(axis=0) - 0.1 * size, pts.max(axis=0) + 0.1 * size))
    span = np.max([hi - lo for lo, hi in boxes], axis=0)
    ratio = float(np.clip(span[1] / span[0], *ASPECT_RANGE))
    span = np.array([max(span[0], span[1] / ratio), max(span[1], span[0] * ratio)])     # as _fill_box does
    chars = 1
    for lo, hi in boxes:
        mid = 0.5 * (lo[1] + hi[1])
        ticks = MaxNLocator(nbins=COMPARE_TICKS, steps=_STEPS).tick_values(mid - span[1] / 2, mid + span[1] / 2)
        chars = max(chars, *(len(f"{t:g}") for t in ticks if mid - span[1] / 2 <= t <= mid + span[1] / 2))
    left = (chars * 0.84 * FONT + (FONT + 0.5) * 1.2 + 13.5) / 72.0       # as _y_label_space
    return {"scale": float(scale), "span": [float(span[0]), float(span[1])], "left": float(left)}


def _compare_panel(ax, res, dims, names, system, view, legend):
    which = "COLM (point mass)" if isinstance(res, COLMResult) else "PIM (planar)"
    unit = label("impulse", system)
    plot_impulse(res, dims, names, system, ax=ax, scale=view["scale"], span=view["span"], legend=legend,
                 title=f"{which}: |P| = {_fmt(float(res.impulse.magnitude))} {unit}")
    for axis in (ax.xaxis, ax.yaxis):       # narrower panels: fewer ticks (and half the cost of the ticks)
        axis.set_major_locator(MaxNLocator(nbins=COMPARE_TICKS, steps=_STEPS))


def _check_pair(colm_result, pim_result):
    if not isinstance(colm_result, COLMResult) or not isinstance(pim_result, PIMResult):
        raise ValueError("compare_impulse_figure: needs a COLMResult and a PIMResult, in that order")
    _one_case(colm_result, "colm_result")
    _one_case(pim_result, "pim_result")


def compare_impulse_figure(colm_result, pim_result, dims, names, system, legend=True) -> Figure:
    """COLM and PIM impulse diagrams side by side (two axes), arrows and outlines at one common scale."""
    _check_pair(colm_result, pim_result)
    dims = _check_dims(dims)
    view = compare_impulse_view(colm_result, pim_result, dims)
    fig = new_figure((2 * PANEL_WIDTH, 6.6))
    axes = [fig.add_axes((0.05 + 0.5 * k, 0.35, 0.42, 0.55)) for k in (0, 1)]
    for ax, res in zip(axes, (colm_result, pim_result)):
        _compare_panel(ax, res, dims, names, system, view, legend)
    _layout(fig, axes, width=2 * PANEL_WIDTH, top=TITLE_SPACE + 0.4)
    fig.suptitle("Impulse and PDOF, COLM vs PIM (arrows to the same scale)", fontsize=FONT + 3,
                 y=1 - 0.12 / fig.get_size_inches()[1], va="top")
    return fig


def compare_panel_figure(result, dims, names, system, view, legend=True) -> Figure:
    """One panel of :func:`compare_impulse_figure` (the COLM or the PIM one, by the result's type) as a
    figure of its own, :data:`PANEL_WIDTH` wide. Two panels made with the same ``view``
    (:func:`compare_impulse_view`) have equal boxes and one scale."""
    if not isinstance(result, (COLMResult, PIMResult)):
        raise ValueError(f"result: must be a COLMResult or a PIMResult; got {type(result).__name__}")
    _one_case(result)
    ax = _new_axes(None)
    _compare_panel(ax, result, _check_dims(dims), names, system, view, legend)
    _layout(ax.figure, [ax], width=PANEL_WIDTH, left=view["left"])
    return ax.figure


# ------------------------------------------------------------------ velocities --

def _velocities(result):
    if isinstance(result, COLMResult):
        return np.asarray(result.impact_velocity, float), np.asarray(result.separation_velocity, float)
    if isinstance(result, PIMResult):
        return np.asarray(result.initial_velocity, float), np.asarray(result.velocity, float)
    raise ValueError(f"result: must be a COLMResult or a PIMResult; got {type(result).__name__}")


def _speed_text(v, system):
    """Speed of a vector (or a speed) with its unit and the display unit: '61.9 ft/s (42.2 mph)'."""
    s = float(np.hypot(*v)) if np.ndim(v) else abs(float(v))
    return f"{s:.1f} {label('speed', system)} ({s * display_factor(system):.1f} {label('speed_display', system)})"


def _span(pts):
    return max(float(np.ptp(pts[:, 0])), float(np.ptp(pts[:, 1])), 1e-9)


def plot_velocities(result, names, system, ax=None, legend=True):
    """Pre-impact (solid) and post-impact (dashed) CG velocities drawn from the origin. Returns the Axes."""
    pre, post = _velocities(result)
    _one_case(result)
    system, names = _check_system(system, result), _names(names)
    owns, ax = ax is None, _new_axes(ax)
    span = _span(np.vstack([pre, post, [[0, 0]]]))
    handles = []
    for i in (0, 1):
        for vel, ls, sym, when in ((pre[i], "-", "v", "pre"), (post[i], "--", "V", "post")):
            _arrow(ax, (0, 0), vel, COLORS[i], gid=f"velocity-{when}-{i + 1}", ls=ls, lw=2.4)
            side = _angle_of(vel) + (35.0 if i == 0 else -35.0)   # 1 left of its arrow, 2 right: no clash
            _text_beyond(ax, vel + 0.02 * span * _u(side), side, f"{sym}{SUB[i]}",
                         color=COLORS[i], boxed=False, fontsize=FONT + 2, weight="bold")
            handles.append(Line2D([], [], color=COLORS[i], ls=ls, lw=2.4,
                                  label=f"{sym}{SUB[i]}  {names[i]}, {when}-impact: {_speed_text(vel, system)}"))
    ax.plot(0, 0, "o", color=INK, ms=4)
    title = "solid: pre-impact (start of contact), dashed: post-impact (separation)"
    if isinstance(result, PIMResult):
        w0, w = np.asarray(result.initial_yaw_rate, float), np.asarray(result.yaw_rate, float)
        title += "\nyaw rates (counter-clockwise +), initial → final:" + "".join(
            f"\n    {names[i]}: {w0[i]:.1f} → {w[i]:.1f} deg/s" for i in (0, 1))
    _legend_below(ax, handles, title=title, visible=legend)
    _fit(ax, np.vstack([pre, post, [[0, 0]]]), 0.12 * span)
    _frame(ax, system, "speed", prefix="velocity ")
    ax.set_title("CG velocities (from the origin)", fontsize=FONT + 2)
    if owns:
        _layout(ax.figure, [ax])
    return ax


def velocity_figure(result, names, system, legend=True) -> Figure:
    """A new Figure with :func:`plot_velocities`."""
    return plot_velocities(result, names, system, legend=legend).figure


# -------------------------------------------------------------------- momentum --

def _momentum_chain(ax, chain, ls, sym, when, names, unit):
    """m1 x1 from the origin, then m2 x2 from its head; returns the legend handles."""
    handles, start = [], np.zeros(2)
    for i in (0, 1):
        _arrow(ax, start, start + chain[i], COLORS[i], gid=f"momentum-{when}-{i + 1}", ls=ls, lw=2.4)
        mid = start + 0.5 * chain[i]
        side = _angle_of(chain[i]) + (90 if when == "pre" else -90)
        _text_beyond(ax, mid + 0.02 * np.hypot(*chain[i]) * _u(side), side, f"m{SUB[i]}{sym}{SUB[i]}",
                     color=COLORS[i], boxed=False, fontsize=FONT + 1, weight="bold")
        handles.append(Line2D([], [], color=COLORS[i], ls=ls, lw=2.4,
                              label=f"m{SUB[i]}{sym}{SUB[i]}  {names[i]}, {when}-impact: "
                                    f"{_fmt(float(np.hypot(*chain[i])))} {unit}"))
        start = start + chain[i]
    return handles


def plot_momentum(colm_result, names, system, ax=None, legend=True):
    """COLM momentum diagram: m1 v1 + m2 v2 and m1 V1 + m2 V2 head to tail, closing on one total. Returns the Axes."""
    if not isinstance(colm_result, COLMResult):
        raise ValueError(f"colm_result: must be a COLMResult; got {type(colm_result).__name__}")
    _one_case(colm_result, "colm_result")
    system, names = _check_system(system, colm_result), _names(names)
    owns, ax = ax is None, _new_axes(ax)
    m = np.asarray(colm_result.mass, float)[:, None]
    pre = m * np.asarray(colm_result.impact_velocity, float)
    post = m * np.asarray(colm_result.separation_velocity, float)
    unit = label("impulse", system)
    handles = (_momentum_chain(ax, pre, "-", "v", "pre", names, unit)
               + _momentum_chain(ax, post, "--", "V", "post", names, unit))
    total = pre.sum(axis=0)
    _arrow(ax, (0, 0), total, TOTAL, gid="momentum-total", lw=7.0, zorder=5, head_size=26)
    handles.append(Line2D([], [], color=TOTAL, lw=7.0,
                          label=f"total momentum  {_fmt(float(np.hypot(*total)))} {unit}, "
                                f"direction {_angle_of(total):.1f}°"))
    _legend_below(ax, handles, title="Both chains end on the same total: linear momentum is conserved.",
                  visible=legend)
    pts = np.vstack([[0, 0], pre[0], post[0], total])
    _fit(ax, pts, 0.1 * _span(pts))
    _frame(ax, system, "impulse", prefix="momentum ")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(StrMethodFormatter("{x:,.0f}"))
    ax.set_title("Conservation of linear momentum (COLM)", fontsize=FONT + 2)
    if owns:
        _layout(ax.figure, [ax])
    return ax


def momentum_figure(colm_result, names, system, legend=True) -> Figure:
    """A new Figure with :func:`plot_momentum`."""
    return plot_momentum(colm_result, names, system, legend=legend).figure


# ----------------------------------------------------------------- conventions --

_SK = dict(length=4.0, width=1.7)


def _panel(ax, title, lo=(-3.0, -2.6), hi=(3.0, 2.6)):
    _fit(ax, [lo, hi], 0.0)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=FONT, loc="left")


def _sketch_heading(ax):
    """Panel: ground x-y and the heading angle."""
    o, head, cg = np.array([-2.6, -2.2]), 30.0, np.array([0.4, 0.2])
    for vec, name in ((np.array([1.0, 0]), "x"), (np.array([0, 1.0]), "y")):
        _arrow(ax, o, o + 1.4 * vec, INK, lw=1.5, head_size=13)
        _text_beyond(ax, o + 1.45 * vec, _angle_of(vec), name, boxed=False, fontsize=FONT + 3, style="italic")
    _draw_vehicle(ax, 0, cg, head, _SK["length"], _SK["width"])
    ax.plot([cg[0], cg[0] + 2.5], [cg[1], cg[1]], ls=":", color=GUIDE, lw=1.2)
    ax.plot(*np.array([cg, cg + 2.6 * _u(head)]).T, ls="-.", color=INK, lw=1.0)
    _angle_arc(ax, cg, 0.0, head, 2.2, INK, "θ", text_radius=1.1, fontsize=FONT + 3)
    _panel(ax, "1. Ground frame x-y: angles counter-clockwise\n"
               "   + from +x. Heading θ: the direction the front\n   points.")


def _sketch_center(ax, system):
    """Panel: C located from the CG by d and phi."""
    phi, d = 28.0, 2.25
    _draw_vehicle(ax, 0, (0.0, 0.0), 0.0, _SK["length"], _SK["width"])
    c = d * _u(phi)
    ax.plot([0, 2.8], [0, 0], ls="-.", color=INK, lw=1.0)
    ax.text(2.85, 0, "forward\naxis", fontsize=FONT - 1, va="center", ha="left", color=INK)
    ax.plot(*np.array([[0, 0], c]).T, color=INK, lw=1.6)
    _text_beyond(ax, 0.4 * c + 0.1 * _u(phi + 90), phi + 90, "d", boxed=False, fontsize=FONT + 3, style="italic",
                 bbox=dict(boxstyle="round,pad=0.05", fc="white", ec="none", alpha=0.85))
    _angle_arc(ax, (0, 0), 0.0, phi, 1.3, INK, "φ", text_radius=1.12, fontsize=FONT + 3)
    ax.plot(*c, "o", ms=9, mfc="white", mec=INK, mew=2, zorder=13)
    _text_beyond(ax, c + [0.12, 0.12], 45, "C", boxed=False, fontsize=FONT + 3, weight="bold")
    _panel(ax, f"2. Impact center C: distance d [{label('length', system)}] and\n"
               "   angle φ from the CG, counter-clockwise + from\n   the forward axis.",
           lo=(-2.6, -2.4), hi=(4.0, 2.4))


def _sketch_plane(ax):
    """Panel: crush plane, Gamma, n and t, and which vehicle is on which side."""
    g = 25.0
    n, t = _u(g), _u(g + 90)
    ax.plot(*np.array([-2.3 * t, 2.3 * t]).T, ls=(0, (6, 3)), color=GUIDE, lw=1.3)
    _text_beyond(ax, 2.0 * t - 0.15 * n, g + 180, "crush plane", color=GUIDE, boxed=False, fontsize=FONT - 0.5)
    for i, side in ((0, -1.0), (1, 1.0)):
        corners = np.array([side * 0.1 * n + 1.2 * t, side * 0.1 * n - 1.2 * t,
                            side * 1.7 * n - 1.2 * t, side * 1.7 * n + 1.2 * t])
        ax.add_patch(Polygon(corners, closed=True, fc=COLORS[i], alpha=0.12, ec=COLORS[i], lw=1.4))
        at = side * 1.05 * n - 0.75 * t
        ax.text(*at, f"Veh {i + 1}", color=COLORS[i], weight="bold", fontsize=FONT + 1, ha="center", va="center")
    for vec, name in ((n, "n"), (t, "t")):
        _arrow(ax, (0, 0), 1.3 * vec, INK, lw=1.7, head_size=13, zorder=11)
        _text_beyond(ax, 1.35 * vec, _angle_of(vec), name, boxed=False, fontsize=FONT + 3, style="italic",
                     weight="bold")
    ax.plot([0, 2.1], [0, 0], ls=":", color=GUIDE, lw=1.2)
    _angle_arc(ax, (0, 0), 0.0, g, 1.9, INK, "Γ", text_radius=1.08, fontsize=FONT + 3)
    ax.plot(0, 0, "o", ms=9, mfc="white", mec=INK, mew=2, zorder=13)
    _text_beyond(ax, (-0.12, -0.15), 225, "C", boxed=False, fontsize=FONT + 3, weight="bold")
    _panel(ax, "3. Crush plane at angle Γ: n = (cos Γ, sin Γ)\n"
               "   points from Veh 1 into Veh 2, t = (-sin Γ, cos Γ).\n"
               "   The vehicles close when v_rn < 0.")


def _sketch_pdof(ax):
    """Panel: PDOF, clockwise positive from the front."""
    head, pd, cg = 90.0, 40.0, np.array([-0.9, -0.7])
    _draw_vehicle(ax, 0, cg, head, _SK["length"], _SK["width"])
    ax.plot(*np.array([cg, cg + 3.2 * _u(head)]).T, ls="-.", color=INK, lw=1.0)
    frm = head - pd
    tail = cg + 3.1 * _u(frm)
    _arrow(ax, tail, cg + 0.25 * _u(frm), COLORS[1], lw=2.8, head_size=18)
    _angle_arc(ax, cg, head, -pd, 2.5, COLORS[1], f"PDOF = +{pd:.0f}°", text_radius=1.08)
    _text_beyond(ax, tail + 0.05 * _u(frm), frm, "force on\nthe vehicle", color=COLORS[1], boxed=False,
                 fontsize=FONT - 0.5)
    _panel(ax, "4. PDOF: direction the force comes from, clockwise +\n"
               "   from the front: 0° head-on, +90° from the right,\n"
               "   -90° from the left, ±180° from the rear.", lo=(-3.0, -3.0), hi=(3.2, 2.8))


def conventions_figure(system="US") -> Figure:
    """A labelled sketch of the conventions: x-y and heading, C by d and phi, Gamma with n-t, PDOF."""
    system = check_system(system)
    width, side, gap, box_w, box_h = 8.0, 0.2, 0.4, 3.6, 3.3       # [in]
    top, title_h, bottom = 0.45, 0.62, 0.12                        # suptitle; three-line panel titles
    height = top + 2 * (title_h + box_h) + bottom
    fig = new_figure((width, height))
    axes = np.array([[fig.add_axes(((side + c * (box_w + gap)) / width,
                                    (bottom + (1 - r) * (title_h + box_h)) / height, box_w / width, box_h / height))
                      for c in (0, 1)] for r in (0, 1)])
    _sketch_heading(axes[0, 0])
    _sketch_center(axes[0, 1], system)
    _sketch_plane(axes[1, 0])
    _sketch_pdof(axes[1, 1])
    for ax in axes.flat:
        _fill_box(ax, box_h / box_w)        # four boxes of one size; the sketches get the spare room
    fig.suptitle("Conventions (sketches, not to scale)", fontsize=FONT + 2, y=1 - 0.1 / height, va="top")
    return fig


# ------------------------------------------------------------- what is drawn --

#: The result fields each diagram reads (with its dims, names and system): a diagram of two results that
#: agree on these is the same picture, so a cache may key it on :func:`drawn_key`. tests/test_plots.py
#: checks each list by drawing from a result whose other fields are all NaN.
DRAWN_FIELDS = {
    "configuration": ("system", "heading", "impact_distance", "impact_angle", "crush_angle"),
    "impulse_colm": ("system", "valid", "heading", "crush_angle", "impulse", "pdof", "delta_v"),
    "impulse_pim": ("system", "valid", "heading", "impact_distance", "impact_angle", "crush_angle", "impulse",
                    "pdof", "delta_v"),
}


def drawn_key(result, what: str) -> str:
    """The fields ``DRAWN_FIELDS[what]`` of ``result`` as JSON text, every number at full precision."""
    def plain(value):
        if dataclasses.is_dataclass(value):
            return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
        if isinstance(value, str):
            return value
        return np.asarray(value, dtype=float).tolist()

    return json.dumps({name: plain(getattr(result, name)) for name in DRAWN_FIELDS[what]}, allow_nan=True)


# ----------------------------------------------------------------- legend key --

def _swatch(handle) -> dict:
    """How a legend handle looks, as plain data: kind "patch" (face, edge colours), "line" (colour,
    dash, width) or "marker" (edge colour, fill: "full", "left" half, "none")."""
    from matplotlib.colors import to_hex

    if isinstance(handle, Patch):
        return {"kind": "patch", "face": to_hex(handle.get_facecolor(), keep_alpha=True),
                "edge": to_hex(handle.get_edgecolor())}
    if isinstance(handle, Line2D) and handle.get_linestyle() in ("None", "", " ", "none"):
        face = handle.get_markerfacecolor()
        fill = "none" if face in ("white", "none") else handle.get_fillstyle()
        return {"kind": "marker", "edge": to_hex(handle.get_markeredgecolor()), "fill": fill}
    return {"kind": "line", "color": to_hex(handle.get_color()), "dashed": handle.get_linestyle() != "-",
            "width": float(handle.get_linewidth())}


def legend_key(fig) -> list[dict]:
    """What each axes' legend says, visible or not, as plain data for a key outside the figure:
    per axes with a legend, ``{"axes_title", "title", "entries": [(swatch, label), ...]}`` (see
    :func:`_swatch`). The labels are the legend's texts, unchanged."""
    out = []
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is None:
            continue
        entries = [(_swatch(h), t.get_text()) for h, t in zip(leg.legend_handles, leg.get_texts())]
        out.append({"axes_title": ax.get_title(), "title": leg.get_title().get_text(), "entries": entries})
    return out


# ------------------------------------------------------------------------ PNG --

def png_bytes(fig, dpi=SCREEN_DPI, compress_level=None) -> bytes:
    """The figure as PNG bytes on white, drawn once at its own size (no ``bbox_inches="tight"``: the
    figures made here are laid out to fit). ``compress_level`` (zlib, 0-9) defaults to
    :data:`SCREEN_PNG_COMPRESSION` at :data:`SCREEN_DPI` or below and :data:`PRINT_PNG_COMPRESSION` above."""
    if compress_level is None:
        compress_level = SCREEN_PNG_COMPRESSION if dpi <= SCREEN_DPI else PRINT_PNG_COMPRESSION
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, facecolor="white", pil_kwargs={"compress_level": int(compress_level)})
    return buf.getvalue()


def close(fig) -> None:
    """Release a figure made here (it is not registered with pyplot, so this clears it)."""
    fig.clear()
