"""Impulse and PDOF: the impulse on each vehicle as an arrow, its PDOF as an arc, COLM or PIM, and the
COLM-vs-PIM figure whose two panels share one view (:func:`compare_impulse_view`)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Arc
from matplotlib.ticker import MaxNLocator

from crashcalc.results import COLMResult, PIMResult
from crashcalc.units import label

from ._checks import check_dims, check_names, check_system, of_type, one_case
from ._draw import (COLORS, angle_of, arrow, c_handle, cg_handle, cg_positions, draw_center, draw_obstacle, draw_pair,
                    draw_vehicle, fmt, is_fixed, longest, obstacle_points, obstacle_shape, obstacle_text, plane_ends,
                    speed_text, text_beyond, u, vehicle_corners, vehicle_handle)
from ._figure import (ASPECT_RANGE, FONT, LABEL_FONT, TICK_STEPS, TITLE_SPACE, axes_for, bounds, fit, frame,
                      legend_below, locate_ticks, set_title, y_label_width)

#: The same as :data:`workbench.plots._figure.TICKS` for the two panels of :func:`compare_impulse_figure`.
COMPARE_TICKS = 5
#: Default length of the largest impulse arrow, as a share of the mean vehicle length.
ARROW_SHARE = 0.7
PDOF_NOTE = "PDOF: clockwise + from the front, 0° = head-on at the front"
#: Width of one panel of the compare diagram when drawn as a figure of its own [in] (two make the 12 in
#: of :func:`compare_impulse_figure`).
PANEL_WIDTH = 6.0


def _arrows(result, scale):
    """(headings [deg], impulse arrows [length]): the impulse on vehicle 1 and on vehicle 2 (rows) times
    ``scale`` [length / impulse]."""
    p = np.array([float(result.impulse.x), float(result.impulse.y)])
    return np.asarray(result.heading, float), np.array([p, -p]) * scale


def default_impulse_scale(results, dims) -> float:
    """Length per unit impulse making the largest impulse arrow :data:`ARROW_SHARE` of the mean vehicle length."""
    biggest = max(float(r.impulse.magnitude) for r in results)
    mean_len = 0.5 * (dims[0][0] + dims[1][0])
    return ARROW_SHARE * mean_len / biggest if biggest > 0 else 1.0


def _impulse_arrow(ax, i, tail, vec, ref, pdof, arc_at, text, size, turn=0.0):
    """Arrow of the impulse on vehicle ``i``, its PDOF arc from the reference axis ``ref``, and one label
    (magnitude and PDOF) at the arrow's free end, where it cannot collide with the arc or the CG. A fixed
    object (``pdof`` None) has no PDOF: its arrow and magnitude only. ``turn`` [deg] turns the label off the
    arrow's line (two arrows whose free ends meet, as in a collinear collision)."""
    length = float(np.hypot(*vec))
    radius = max(0.45 * length, 0.14 * size)
    arrow(ax, tail, tail + vec, COLORS[i], gid=f"impulse-{i + 1}", lw=3.0, zorder=12, head_size=20)
    if pdof is None:                  # beside the arrow's middle, clear of vehicle 1's label and of the object
        side = angle_of(vec) + 90.0
        text_beyond(ax, tail + 0.5 * vec + 0.04 * size * u(side), side, text, color=COLORS[i],
                    gid=f"impulse-label-{i + 1}", weight="bold")
        return tail + vec
    ref_end = arc_at + max(0.85 * length, 1.2 * radius) * u(ref)
    ax.plot(*np.array([arc_at, ref_end]).T, ls=":", color=COLORS[i], lw=1.4, zorder=5)
    lo, hi = sorted((ref, ref - pdof))
    ax.add_patch(Arc(tuple(arc_at), 2 * radius, 2 * radius, theta1=lo, theta2=hi, color=COLORS[i], lw=1.6,
                     zorder=7, gid=f"pdof-{i + 1}-arc"))
    far = tail + vec if np.allclose(arc_at, tail) else tail
    away = (angle_of(vec) if np.allclose(arc_at, tail) else angle_of(-vec)) + turn
    text_beyond(ax, far + 0.06 * length * u(away), away, f"{text}\nPDOF {pdof:.1f}°", color=COLORS[i],
                gid=f"impulse-label-{i + 1}", weight="bold", linespacing=1.25)
    return far


def _bodies(res, places, heads, dims, size, obstacle):
    """Points bounding each vehicle's outline (a fixed vehicle 2: the object, its face at ``places[1]``)."""
    out = [vehicle_corners(places[0], heads[0], *dims[0])]
    if is_fixed(res):
        shape = obstacle_shape(dims, res.system, obstacle)
        out.append(obstacle_points(places[1], float(res.crush_angle), shape, dims[1][1], _obstacle_size(res, dims)))
    else:
        out.append(vehicle_corners(places[1], heads[1], *dims[1]))
    return out


def _obstacle_size(res, dims) -> float:
    """The size a fixed object is drawn to: the longer vehicle's length at C (PIM), half of it beside vehicle 1
    (COLM, where the object is drawn apart)."""
    return longest(dims) * (1.0 if isinstance(res, PIMResult) else 0.5)


def _impulse_points(res, dims, scale, obstacle=None):
    """(points, size): what the impulse diagram of ``res`` shows (outlines, crush plane, arrows and room
    for their labels) and the longest vehicle length; no drawing (see :func:`compare_impulse_view`)."""
    heads, vecs = _arrows(res, scale)
    size = longest(dims)
    if isinstance(res, PIMResult):
        places = cg_positions(res)
        if is_fixed(res):
            places = np.array([places[0], [0.0, 0.0]])
        reach = [v * (1 + 0.6 * size / max(np.hypot(*v), 1e-9)) for v in vecs]   # room for the labels
        more = [plane_ends(float(res.crush_angle), size), reach]
    else:
        places = _colm_places(res, heads, dims, vecs, obstacle)
        more = [[places[i] - vecs[i] * 1.35] for i in (0, 1)]
    return np.vstack(_bodies(res, places, heads, dims, size, obstacle) + more), size


def _pim_impulse(ax, res, dims, scale, obstacle=None):
    """PIM: both vehicles in configuration, each arrow from C into the vehicle (or fixed object) it acts on."""
    cgs, size, _ = draw_pair(ax, res, dims, obstacle)
    heads, vecs = _arrows(res, scale)
    g = float(res.crush_angle)
    draw_center(ax, size, [g + 90, g - 90, angle_of(vecs[0]), angle_of(vecs[1])]
                + [h + 180 for h in heads] + [angle_of(c) for c in cgs])
    unit, mag = label("impulse", res.system), fmt(float(res.impulse.magnitude))
    for i in (0, 1):
        # the arc at C runs from the rearward axis (PDOF 0: force pointing to the rear) to the arrow
        pdof = None if i == 1 and is_fixed(res) else float(res.pdof[i])
        _impulse_arrow(ax, i, np.zeros(2), vecs[i], heads[i] + 180.0, pdof, np.zeros(2),
                       f"on {i + 1}: {mag} {unit}", size)


def _colm_places(res, heads, dims, vecs, obstacle=None):
    """Where the side-by-side COLM diagram puts each vehicle (its CG; a fixed object's face): vehicle 2
    right of vehicle 1, no overlap."""
    origin = np.zeros((2, 2))
    size = longest(dims)
    ext = []
    for i, body in enumerate(_bodies(res, origin, heads, dims, size, obstacle)):
        pts = np.vstack([body, -vecs[i] * 1.3])
        ext.append((pts[:, 0].min(), pts[:, 0].max()))
    gap = 0.3 * size
    return np.array([[0.0, 0.0], [ext[0][1] - ext[1][0] + gap, 0.0]])


def _colm_impulse(ax, res, dims, scale, obstacle=None):
    """COLM: the two outlines side by side, each arrow pointing at the CG (at a fixed object's face)."""
    heads, vecs = _arrows(res, scale)
    cgs, size = _colm_places(res, heads, dims, vecs, obstacle), longest(dims)
    unit, mag = label("impulse", res.system), fmt(float(res.impulse.magnitude))
    fixed = is_fixed(res)
    tails, along = cgs - vecs, [v / max(float(np.hypot(*v)), 1e-12) for v in vecs]
    level = abs(float(along[0][0] * along[1][1] - along[0][1] * along[1][0])) < 0.2 and abs(along[0][1]) < 0.2
    close = np.hypot(*(tails[0] - tails[1])) < 1.5 * size
    turn = 70.0 if not fixed and level and close else 0.0    # a collinear collision: the labels would meet
    for i in (0, 1):
        if i == 1 and fixed:
            draw_obstacle(ax, cgs[1], float(res.crush_angle), obstacle_shape(dims, res.system, obstacle),
                          dims[1][1], _obstacle_size(res, dims))
            _impulse_arrow(ax, 1, cgs[1] - vecs[1], vecs[1], heads[1], None, cgs[1],
                           f"on {i + 1}: {mag} {unit}", size)
            continue
        draw_vehicle(ax, i, cgs[i], heads[i], *dims[i])
        # the arc at the CG runs from the forward axis to the direction the force comes from
        _impulse_arrow(ax, i, cgs[i] - vecs[i], vecs[i], heads[i], float(res.pdof[i]), cgs[i],
                       f"on {i + 1}: {mag} {unit}", size, turn)


def plot_impulse(result, dims, names, system, ax=None, title=None, scale=None, legend=True, span=None,
                 obstacle=None):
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
    of_type(result, "result", COLMResult, PIMResult)
    one_case(result)
    system, dims, names = check_system(system, result), check_dims(dims), check_names(names)
    with axes_for(ax) as ax:
        scale = default_impulse_scale([result], dims) if scale is None else float(scale)
        is_pim = isinstance(result, PIMResult)
        (_pim_impulse if is_pim else _colm_impulse)(ax, result, dims, scale, obstacle)
        fit(ax, *_impulse_limits(result, dims, scale, span, obstacle))
        frame(ax, system, "length")
        handles = [vehicle_handle(i, f"{i + 1}: {names[i]}: PDOF {float(result.pdof[i]):.1f}°, "
                                     f"ΔV {speed_text(float(result.delta_v[i]), system)}") for i in (0, 1)]
        if is_fixed(result):
            text = obstacle_text(obstacle_shape(dims, system, obstacle), dims[1][1], system)
            handles[1] = vehicle_handle(1, f"2: {names[1]}, {text}: ΔV 0")
        where = "at C" if is_pim else "at the CG (point mass)"
        legend_below(ax, handles + [cg_handle()] + ([c_handle()] if is_pim else []),
                     title=f"Arrows: impulse on each vehicle, acting {where}; equal and opposite.\n{PDOF_NOTE}",
                     visible=legend)
        set_title(ax, title or f"Impulse and PDOF ({'PIM' if is_pim else 'COLM'})", fontsize=FONT + 2)
    return ax


def impulse_figure(result, dims, names, system, title=None, legend=True, obstacle=None) -> Figure:
    """A new Figure with :func:`plot_impulse`."""
    return plot_impulse(result, dims, names, system, title=title, legend=legend, obstacle=obstacle).figure


def _impulse_limits(result, dims, scale, span=None, obstacle=None):
    """(points, pad) for :func:`fit`: the drawing with a margin, or a box of ``span`` about its middle."""
    pts, size = _impulse_points(result, dims, scale, obstacle)
    pad = 0.1 * size
    if span is None:
        return pts, pad
    mid = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    half = 0.5 * np.asarray(span, dtype=float)
    return np.array([mid - half, mid + half]), 0.0


# ----------------------------------------------------------- COLM vs PIM --

def compare_impulse_view(colm_result, pim_result, dims) -> dict:
    """What the two panels of the COLM-vs-PIM impulse diagram share, computed without drawing: the arrow
    ``scale`` [length / impulse], the data ``span`` (width, height) [length] of both (equal aspect on
    equal boxes: one scale for the outlines too), and the ``left`` margin [in] their y tick labels need.
    Each panel can then be drawn alone (:func:`compare_panel_figure`), and one that did not change kept."""
    dims = check_dims(dims)
    scale = default_impulse_scale([colm_result, pim_result], dims)
    boxes = [bounds(*_impulse_limits(res, dims, scale)) for res in (colm_result, pim_result)]
    span = np.max([hi - lo for lo, hi in boxes], axis=0)
    ratio = float(np.clip(span[1] / span[0], *ASPECT_RANGE))
    span = np.array([max(span[0], span[1] / ratio), max(span[1], span[0] * ratio)])     # as fill_box does
    chars = 1
    for lo, hi in boxes:
        mid = 0.5 * (lo[1] + hi[1])
        ticks = MaxNLocator(nbins=COMPARE_TICKS, steps=TICK_STEPS).tick_values(mid - span[1] / 2, mid + span[1] / 2)
        chars = max(chars, *(len(f"{t:g}") for t in ticks if mid - span[1] / 2 <= t <= mid + span[1] / 2))
    left = y_label_width(chars, LABEL_FONT)
    return {"scale": float(scale), "span": [float(span[0]), float(span[1])], "left": float(left)}


def _compare_panel(ax, res, dims, names, system, view, legend):
    """One panel of the COLM-vs-PIM figure: :func:`plot_impulse` at the ``view``'s scale and span."""
    which = "COLM (point mass)" if isinstance(res, COLMResult) else "PIM (planar)"
    unit = label("impulse", system)
    plot_impulse(res, dims, names, system, ax=ax, scale=view["scale"], span=view["span"], legend=legend,
                 title=f"{which}: |P| = {fmt(float(res.impulse.magnitude))} {unit}")
    locate_ticks(ax, COMPARE_TICKS)         # narrower panels: fewer ticks (and half the cost of the ticks)


def _check_pair(colm_result, pim_result):
    """Refuse anything but one valid COLMResult and one valid PIMResult, in that order."""
    if not isinstance(colm_result, COLMResult) or not isinstance(pim_result, PIMResult):
        raise ValueError("compare_impulse_figure: needs a COLMResult and a PIMResult, in that order")
    one_case(colm_result, "colm_result")
    one_case(pim_result, "pim_result")


def compare_impulse_figure(colm_result, pim_result, dims, names, system, legend=True) -> Figure:
    """COLM and PIM impulse diagrams side by side (two axes), arrows and outlines at one common scale."""
    _check_pair(colm_result, pim_result)
    dims = check_dims(dims)
    view = compare_impulse_view(colm_result, pim_result, dims)
    with axes_for(panels=2, figsize=(2 * PANEL_WIDTH, 6.6), width=2 * PANEL_WIDTH, top=TITLE_SPACE + 0.4) as axes:
        for ax, res in zip(axes, (colm_result, pim_result)):
            _compare_panel(ax, res, dims, names, system, view, legend)
    fig = axes[0].figure
    fig.suptitle("Impulse and PDOF, COLM vs PIM (arrows to the same scale)", fontsize=FONT + 3,
                 y=1 - 0.12 / fig.get_size_inches()[1], va="top")
    return fig


def compare_panel_figure(result, dims, names, system, view, legend=True) -> Figure:
    """One panel of :func:`compare_impulse_figure` (the COLM or the PIM one, by the result's type) as a
    figure of its own, :data:`PANEL_WIDTH` wide. Two panels made with the same ``view``
    (:func:`compare_impulse_view`) have equal boxes and one scale."""
    of_type(result, "result", COLMResult, PIMResult)
    one_case(result)
    with axes_for(width=PANEL_WIDTH, left=view["left"]) as ax:
        _compare_panel(ax, result, check_dims(dims), names, system, view, legend)
    return ax.figure
