"""The COLM momentum diagram: m1 v1 + m2 v2 and m1 V1 + m2 V2 head to tail, closing on one total."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import StrMethodFormatter

from crashcalc.results import COLMResult
from crashcalc.units import label

from ._checks import check_names, check_system, of_type, one_case
from ._draw import COLORS, SUB, TOTAL, angle_of, arrow, fmt, is_fixed, span, u, vector
from ._figure import FONT, axes_for, fit, frame, legend_below, set_title


def _momentum_chain(ax, chain, ls, sym, when, names, unit):
    """m1 x1 from the origin, then m2 x2 from its head; returns the legend handles."""
    handles, start = [], np.zeros(2)
    for i in (0, 1):
        mid, name = start + 0.5 * chain[i], f"m{SUB[i]}{sym}{SUB[i]}"
        side = angle_of(chain[i]) + (90 if when == "pre" else -90)
        handles.append(vector(ax, i, start, start + chain[i], ls, f"momentum-{when}-{i + 1}", name,
                              mid + 0.02 * np.hypot(*chain[i]) * u(side), side, FONT + 1,
                              f"{name}  {names[i]}, {when}-impact: {fmt(float(np.hypot(*chain[i])))} {unit}"))
        start = start + chain[i]
    return handles


def _fixed_momentum(ax, res, names, unit):
    """Against a fixed object: m1 v1 and m1 V1 from the origin, and the impulse P from the head of one to the
    head of the other, drawn wide under them (m1 v1 + P = m1 V1: the pair's momentum is not conserved, the
    object takes -P). Returns (legend handles, points to fit)."""
    m1 = float(np.asarray(res.mass, float)[0])
    pre, post = m1 * np.asarray(res.impact_velocity, float)[0], m1 * np.asarray(res.separation_velocity, float)[0]
    p = np.array([float(res.impulse.x), float(res.impulse.y)])
    handles = []
    for vec, ls, sym, when, side in ((pre, "-", "v", "pre", 90.0), (post, "--", "V", "post", -90.0)):
        name = f"m{SUB[0]}{sym}{SUB[0]}"
        at = 0.5 * vec + 0.02 * max(np.hypot(*vec), np.hypot(*p)) * u(angle_of(vec) + side)
        handles.append(vector(ax, 0, (0, 0), vec, ls, f"momentum-{when}-1", name, at, angle_of(vec) + side,
                              FONT + 1, f"{name}  {names[0]}, {when}-impact: {fmt(float(np.hypot(*vec)))} {unit}"))
    arrow(ax, pre, pre + p, COLORS[1], gid="momentum-impulse", lw=7.0, zorder=4, head_size=26)
    handles.append(Line2D([], [], color=COLORS[1], lw=7.0,
                          label=f"P  impulse on {names[0]} from {names[1]}: {fmt(float(np.hypot(*p)))} {unit}"))
    return handles, np.vstack([[0, 0], pre, post, pre + p])


def plot_momentum(colm_result, names, system, ax=None, legend=True):
    """COLM momentum diagram: m1 v1 + m2 v2 and m1 V1 + m2 V2 head to tail, closing on one total. Returns the Axes.

    Against a fixed object (infinite m2) the pair's momentum is not conserved: the diagram shows vehicle 1's
    momentum before and after, and the impulse P that takes one to the other (m1 v1 + P = m1 V1).
    """
    of_type(colm_result, "colm_result", COLMResult)
    one_case(colm_result, "colm_result")
    system, names = check_system(system, colm_result), check_names(names)
    if is_fixed(colm_result):
        with axes_for(ax) as ax:
            handles, pts = _fixed_momentum(ax, colm_result, names, label("impulse", system))
            legend_below(ax, handles, title="Against a fixed object the pair's momentum is not conserved:\n"
                                            "the object takes the impulse, m1 v1 + P = m1 V1.", visible=legend)
            fit(ax, pts, 0.1 * span(pts))
            frame(ax, system, "impulse", prefix="momentum ")
            for axis in (ax.xaxis, ax.yaxis):
                axis.set_major_formatter(StrMethodFormatter("{x:,.0f}"))
            set_title(ax, "Momentum of vehicle 1 and the impulse (fixed object)", fontsize=FONT + 2)
        return ax
    with axes_for(ax) as ax:
        m = np.asarray(colm_result.mass, float)[:, None]
        pre = m * np.asarray(colm_result.impact_velocity, float)
        post = m * np.asarray(colm_result.separation_velocity, float)
        unit = label("impulse", system)
        handles = (_momentum_chain(ax, pre, "-", "v", "pre", names, unit)
                   + _momentum_chain(ax, post, "--", "V", "post", names, unit))
        total = pre.sum(axis=0)
        arrow(ax, (0, 0), total, TOTAL, gid="momentum-total", lw=7.0, zorder=5, head_size=26)
        handles.append(Line2D([], [], color=TOTAL, lw=7.0,
                              label=f"total momentum  {fmt(float(np.hypot(*total)))} {unit}, "
                                    f"direction {angle_of(total):.1f}°"))
        legend_below(ax, handles, title="Both chains end on the same total: linear momentum is conserved.",
                     visible=legend)
        pts = np.vstack([[0, 0], pre[0], post[0], total])
        fit(ax, pts, 0.1 * span(pts))
        frame(ax, system, "impulse", prefix="momentum ")
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_major_formatter(StrMethodFormatter("{x:,.0f}"))
        set_title(ax, "Conservation of linear momentum (COLM)", fontsize=FONT + 2)
    return ax


def momentum_figure(colm_result, names, system, legend=True) -> Figure:
    """A new Figure with :func:`plot_momentum`."""
    return plot_momentum(colm_result, names, system, legend=legend).figure
