"""The collision configuration to scale: both vehicles at the impact center C, the crush plane, n and t."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from crashcalc.geometry import wrap180
from crashcalc.results import PIMResult
from crashcalc.units import label

from ._checks import check_dims, check_names, check_system, require_one
from ._draw import (GUIDE, INK, angle_arc, angle_of, arrow, c_handle, cg_handle, draw_center, draw_pair, is_fixed,
                    obstacle_shape, obstacle_text, text_beyond, u, vehicle_handle)
from ._figure import FONT, axes_for, fit, frame, legend_below, set_title


def _draw_nt(ax, gamma, size):
    """n and t arrows at C, and Gamma from +x to n."""
    n, t = u(gamma), u(gamma + 90)
    for vec, name in ((n, "n"), (t, "t")):
        arrow(ax, (0, 0), 0.28 * size * vec, INK, gid=f"axis-{name}", lw=1.6, zorder=11, head_size=13)
        text_beyond(ax, 0.3 * size * vec, angle_of(vec), name, boxed=False, fontsize=FONT + 3, style="italic",
                    weight="bold")
    g = float(wrap180(gamma))
    ax.plot([0, 0.22 * size], [0, 0], color=GUIDE, lw=0.9, ls=":", zorder=4)
    text = angle_arc(ax, (0, 0), 0.0, g, 0.17 * size, INK, f"Γ = {g:.1f}°", gid="gamma")
    text.set_position(tuple(0.2 * size * u(g / 2 - 25 if g >= 0 else g / 2 + 25)))
    text.set_ha("left")
    text.set_va("top" if g >= 0 else "bottom")
    return text


def plot_configuration(pim_result, dims, names, system, ax=None, legend=True, obstacle=None):
    """The collision configuration to scale, C at the origin (equal aspect). Returns the Axes.

    With ``legend=False`` the legend is made but hidden (see :func:`workbench.plots.legend_key`); so in
    the others. A fixed vehicle 2 is drawn as ``obstacle``: "wall" (a barrier whose face runs along t
    through C, n pointing into it) or "pole" (a circle of its width, touching C); None decides from its
    outline (:func:`workbench.plots._draw.obstacle_shape`).
    """
    if not isinstance(pim_result, PIMResult):
        raise ValueError(f"pim_result: the configuration needs a PIMResult (C, d, phi); "
                         f"got {type(pim_result).__name__}")
    require_one(pim_result, "pim_result", ("heading", "impact_distance", "impact_angle"), ("crush_angle",))
    system, dims, names = check_system(system, pim_result), check_dims(dims), check_names(names)
    with axes_for(ax) as ax:
        cgs, size, pts = draw_pair(ax, pim_result, dims, obstacle)
        _draw_nt(ax, float(pim_result.crush_angle), size)
        g = float(pim_result.crush_angle)
        draw_center(ax, size, [g, g + 90, g - 90, 0.0] + [angle_of(c) for c in cgs])
        unit = label("length", system)
        d, phi, h = (np.asarray(getattr(pim_result, k), float)
                     for k in ("impact_distance", "impact_angle", "heading"))
        handles = [vehicle_handle(i, f"{i + 1}: {names[i]}, heading {h[i]:.1f}°; C at d = {d[i]:.2f} {unit}, "
                                     f"φ = {phi[i]:.1f}°") for i in (0, 1)]
        if is_fixed(pim_result):
            text = obstacle_text(obstacle_shape(dims, system, obstacle), dims[1][1], system)
            handles[1] = vehicle_handle(1, f"2: {names[1]}, {text}")
        legend_below(ax, handles + [cg_handle(), c_handle()], ncol=1, visible=legend)
        fit(ax, pts, 0.12 * size)
        frame(ax, system, "length")
        set_title(ax, "Collision configuration to scale (C at the origin)", fontsize=FONT + 2)
    return ax


def configuration_figure(pim_result, dims, names, system, legend=True, obstacle=None) -> Figure:
    """A new Figure with :func:`plot_configuration`."""
    return plot_configuration(pim_result, dims, names, system, legend=legend, obstacle=obstacle).figure
