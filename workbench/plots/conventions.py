"""The Help page's sketch of the conventions: x-y and heading, C by d and phi, Gamma with n-t, PDOF."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from crashcalc.units import check_system, label

from ._draw import COLORS, GUIDE, INK, angle_arc, angle_of, arrow, draw_vehicle, text_beyond, u
from ._figure import FONT, fill_box, fit, new_figure, set_title

#: Length and width of the sketched vehicle [sketch units].
_VEHICLE = (4.0, 1.7)


def _forward_axis(ax, cg, heading, length):
    """The vehicle's forward axis, dash-dotted, ``length`` from its CG."""
    ax.plot(*np.array([cg, cg + length * u(heading)]).T, ls="-.", color=INK, lw=1.0)


def _mark_c(ax, at, label_at, direction):
    """The impact center C, drawn as the diagrams' legend shows it, and its bold label."""
    ax.plot(*at, "o", ms=9, mfc="white", mec=INK, mew=2, zorder=13)
    text_beyond(ax, label_at, direction, "C", boxed=False, fontsize=FONT + 3, weight="bold")


def _panel(ax, title, lo=(-3.0, -2.6), hi=(3.0, 2.6)):
    """A sketch panel: the box from ``lo`` to ``hi`` [sketch units], no ticks, a left-aligned title."""
    fit(ax, [lo, hi], 0.0)
    ax.set_xticks([])
    ax.set_yticks([])
    set_title(ax, title, fontsize=FONT, loc="left")


def _sketch_heading(ax):
    """Panel: ground x-y and the heading angle."""
    o, head, cg = np.array([-2.6, -2.2]), 30.0, np.array([0.4, 0.2])
    for vec, name in ((np.array([1.0, 0]), "x"), (np.array([0, 1.0]), "y")):
        arrow(ax, o, o + 1.4 * vec, INK, lw=1.5, head_size=13)
        text_beyond(ax, o + 1.45 * vec, angle_of(vec), name, boxed=False, fontsize=FONT + 3, style="italic")
    draw_vehicle(ax, 0, cg, head, *_VEHICLE)
    ax.plot([cg[0], cg[0] + 2.5], [cg[1], cg[1]], ls=":", color=GUIDE, lw=1.2)
    _forward_axis(ax, cg, head, 2.6)
    angle_arc(ax, cg, 0.0, head, 2.2, INK, "θ", text_radius=1.1, fontsize=FONT + 3)
    _panel(ax, "1. Ground frame x-y: angles counter-clockwise\n"
               "   + from +x. Heading θ: the direction the front\n   points.")


def _sketch_center(ax, system):
    """Panel: C located from the CG by d and phi."""
    phi, d = 28.0, 2.25
    draw_vehicle(ax, 0, (0.0, 0.0), 0.0, *_VEHICLE)
    c = d * u(phi)
    _forward_axis(ax, np.zeros(2), 0.0, 2.8)
    ax.text(2.85, 0, "forward\naxis", fontsize=FONT - 1, va="center", ha="left", color=INK)
    ax.plot(*np.array([[0, 0], c]).T, color=INK, lw=1.6)
    text_beyond(ax, 0.4 * c + 0.1 * u(phi + 90), phi + 90, "d", boxed=False, fontsize=FONT + 3, style="italic",
                bbox=dict(boxstyle="round,pad=0.05", fc="white", ec="none", alpha=0.85))
    angle_arc(ax, (0, 0), 0.0, phi, 1.3, INK, "φ", text_radius=1.12, fontsize=FONT + 3)
    _mark_c(ax, c, c + [0.12, 0.12], 45)
    _panel(ax, f"2. Impact center C: distance d [{label('length', system)}] and\n"
               "   angle φ from the CG, counter-clockwise + from\n   the forward axis.",
           lo=(-2.6, -2.4), hi=(4.0, 2.4))


def _sketch_plane(ax):
    """Panel: crush plane, Gamma, n and t, and which vehicle is on which side."""
    g = 25.0
    n, t = u(g), u(g + 90)
    ax.plot(*np.array([-2.3 * t, 2.3 * t]).T, ls=(0, (6, 3)), color=GUIDE, lw=1.3)
    text_beyond(ax, 2.0 * t - 0.15 * n, g + 180, "crush plane", color=GUIDE, boxed=False, fontsize=FONT - 0.5)
    for i, side in ((0, -1.0), (1, 1.0)):
        corners = np.array([side * 0.1 * n + 1.2 * t, side * 0.1 * n - 1.2 * t,
                            side * 1.7 * n - 1.2 * t, side * 1.7 * n + 1.2 * t])
        ax.add_patch(Polygon(corners, closed=True, fc=COLORS[i], alpha=0.12, ec=COLORS[i], lw=1.4))
        at = side * 1.05 * n - 0.75 * t
        ax.text(*at, f"Veh {i + 1}", color=COLORS[i], weight="bold", fontsize=FONT + 1, ha="center", va="center")
    for vec, name in ((n, "n"), (t, "t")):
        arrow(ax, (0, 0), 1.3 * vec, INK, lw=1.7, head_size=13, zorder=11)
        text_beyond(ax, 1.35 * vec, angle_of(vec), name, boxed=False, fontsize=FONT + 3, style="italic",
                    weight="bold")
    ax.plot([0, 2.1], [0, 0], ls=":", color=GUIDE, lw=1.2)
    angle_arc(ax, (0, 0), 0.0, g, 1.9, INK, "Γ", text_radius=1.08, fontsize=FONT + 3)
    _mark_c(ax, (0, 0), (-0.12, -0.15), 225)
    _panel(ax, "3. Crush plane at angle Γ: n = (cos Γ, sin Γ)\n"
               "   points from Veh 1 into Veh 2, t = (-sin Γ, cos Γ).\n"
               "   The vehicles close when v_rn < 0.")


def _sketch_pdof(ax):
    """Panel: PDOF, clockwise positive from the front."""
    head, pd, cg = 90.0, 40.0, np.array([-0.9, -0.7])
    draw_vehicle(ax, 0, cg, head, *_VEHICLE)
    _forward_axis(ax, cg, head, 3.2)
    frm = head - pd
    tail = cg + 3.1 * u(frm)
    arrow(ax, tail, cg + 0.25 * u(frm), COLORS[1], lw=2.8, head_size=18)
    angle_arc(ax, cg, head, -pd, 2.5, COLORS[1], f"PDOF = +{pd:.0f}°", text_radius=1.08)
    text_beyond(ax, tail + 0.05 * u(frm), frm, "force on\nthe vehicle", color=COLORS[1], boxed=False,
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
        fill_box(ax, box_h / box_w)        # four boxes of one size; the sketches get the spare room
    fig.suptitle("Conventions (sketches, not to scale)", fontsize=FONT + 2, y=1 - 0.1 / height, va="top")
    return fig
