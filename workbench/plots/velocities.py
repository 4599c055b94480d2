"""The CG velocities before and after the impact, drawn from the origin (and the yaw rates, PIM)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from crashcalc.results import COLMResult, PIMResult

from ._checks import check_names, check_system, of_type, one_case
from ._draw import INK, SUB, angle_of, span, speed_text, u, vector
from ._figure import FONT, axes_for, fit, frame, legend_below, set_title


def _velocities(result):
    """(pre-impact, post-impact) CG velocities (rows: vehicles) [speed]."""
    of_type(result, "result", COLMResult, PIMResult)
    if isinstance(result, COLMResult):
        return np.asarray(result.impact_velocity, float), np.asarray(result.separation_velocity, float)
    return np.asarray(result.initial_velocity, float), np.asarray(result.velocity, float)


def plot_velocities(result, names, system, ax=None, legend=True):
    """Pre-impact (solid) and post-impact (dashed) CG velocities drawn from the origin. Returns the Axes."""
    pre, post = _velocities(result)
    one_case(result)
    system, names = check_system(system, result), check_names(names)
    with axes_for(ax) as ax:
        pts = np.vstack([pre, post, [[0, 0]]])
        reach = span(pts)
        handles = []
        for i in (0, 1):
            for vel, ls, sym, when in ((pre[i], "-", "v", "pre"), (post[i], "--", "V", "post")):
                side = angle_of(vel) + (35.0 if i == 0 else -35.0)   # 1 left of its arrow, 2 right: no clash
                handles.append(vector(ax, i, (0, 0), vel, ls, f"velocity-{when}-{i + 1}", f"{sym}{SUB[i]}",
                                      vel + 0.02 * reach * u(side), side, FONT + 2,
                                      f"{sym}{SUB[i]}  {names[i]}, {when}-impact: {speed_text(vel, system)}"))
        ax.plot(0, 0, "o", color=INK, ms=4)
        title = "solid: pre-impact (start of contact), dashed: post-impact (separation)"
        if isinstance(result, PIMResult):
            w0, w = np.asarray(result.initial_yaw_rate, float), np.asarray(result.yaw_rate, float)
            title += "\nyaw rates (counter-clockwise +), initial → final:" + "".join(
                f"\n    {names[i]}: {w0[i]:.1f} → {w[i]:.1f} deg/s" for i in (0, 1))
        legend_below(ax, handles, title=title, visible=legend)
        fit(ax, pts, 0.12 * reach)
        frame(ax, system, "speed", prefix="velocity ")
        set_title(ax, "CG velocities (from the origin)", fontsize=FONT + 2)
    return ax


def velocity_figure(result, names, system, legend=True) -> Figure:
    """A new Figure with :func:`plot_velocities`."""
    return plot_velocities(result, names, system, legend=legend).figure
