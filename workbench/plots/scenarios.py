"""Scenarios overlaid: the CG velocities and the impulse of several cases of one sheet, one colour each."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from crashcalc.results import COLMResult, PIMResult

from ._checks import check_system, of_type, one_case
from ._draw import INK, span
from ._figure import FONT, axes_for, fit, frame, legend_below, set_title

#: One colour per scenario (colour-blind safe, Okabe-Ito), then repeated.
SCENARIO_COLORS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000")


def _velocities(result):
    of_type(result, "result", COLMResult, PIMResult)
    if isinstance(result, COLMResult):
        return np.asarray(result.impact_velocity, float), np.asarray(result.separation_velocity, float)
    return np.asarray(result.initial_velocity, float), np.asarray(result.velocity, float)


def plot_scenario_velocities(results, scenarios, system, ax=None, legend=True):
    """Every scenario's pre-impact (solid) and post-impact (dashed) CG velocities from the origin, one
    colour per scenario, vehicle 1 with round and vehicle 2 with square arrow tails. Returns the Axes."""
    if not results:
        raise ValueError("results: give at least one scenario")
    for res in results:
        one_case(res)
    system = check_system(system, *results)
    pts = [np.zeros(2)]
    with axes_for(ax) as ax:
        handles = []
        for k, (res, name) in enumerate(zip(results, scenarios)):
            color = SCENARIO_COLORS[k % len(SCENARIO_COLORS)]
            pre, post = _velocities(res)
            for i, marker in ((0, "o"), (1, "s")):
                for vel, ls in ((pre[i], "-"), (post[i], "--")):
                    ax.annotate("", xy=vel, xytext=(0, 0), gid=f"scenario-{k + 1}-{i + 1}",
                                arrowprops=dict(arrowstyle="-|>", color=color, lw=2.0, ls=ls, mutation_scale=14))
                    ax.plot(*vel, marker, color=color, ms=5, mfc="white" if ls == "--" else color)
                    pts.append(vel)
            handles.append(Line2D([], [], color=color, lw=2.5, label=str(name)))
        handles += [Line2D([], [], color=INK, ls="-", label="pre-impact"),
                    Line2D([], [], color=INK, ls="--", label="post-impact"),
                    Line2D([], [], color=INK, marker="o", ls="", label="vehicle 1 (arrow end)"),
                    Line2D([], [], color=INK, marker="s", ls="", label="vehicle 2 (arrow end)")]
        pts = np.vstack(pts)
        reach = span(pts)
        ax.plot(0, 0, "o", color=INK, ms=4)
        legend_below(ax, handles, title="scenarios overlaid: CG velocities from the origin", ncol=2,
                     visible=legend)
        fit(ax, pts, 0.12 * reach)
        frame(ax, system, "speed", prefix="velocity ")
        set_title(ax, "Velocities of every scenario", fontsize=FONT + 2)
    return ax


def scenario_velocity_figure(results, scenarios, system, legend=True) -> Figure:
    """A new Figure with :func:`plot_scenario_velocities`."""
    return plot_scenario_velocities(results, scenarios, system, legend=legend).figure
