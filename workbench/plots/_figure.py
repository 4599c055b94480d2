"""Figures, axes and their layout: made without pyplot and laid out once, by arithmetic.

A figure made here is laid out when it is made (:func:`layout`): the axes box gets the data's
aspect ratio, fixed margins sized from the measured tick labels, and the legend goes under the
x axis. So no layout engine runs at draw time and :func:`workbench.plots.png_bytes` draws once.
"""

from __future__ import annotations

import contextlib
import contextvars

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from matplotlib.transforms import offset_copy

from crashcalc.units import label

from .export import SCREEN_DPI

FIGSIZE = (7.0, 6.4)
#: Most intervals between the ticks of an axis (MaxNLocator's nbins), and the steps the ticks may take.
TICKS = 8
TICK_STEPS = [1, 2, 2.5, 5, 10]
#: Fixed parts of a diagram's layout [in]: space for the title above the axes, to the right of
#: each axes, between the x axis and the legend, and below the legend.
TITLE_SPACE = 0.42
RIGHT_SPACE = 0.25
LEGEND_GAP = 0.1
BOTTOM_SPACE = 0.1
#: Height / width of an axes box is kept in this range; beyond it the data limits grow instead.
ASPECT_RANGE = (0.45, 1.35)
#: Size of the tick labels and legend texts [pt]; the others are sized from it. The axis labels' size.
FONT = 9.5
LABEL_FONT = FONT + 0.5


#: Width of the diagrams made in this context, as a share of their usual width: a phone's narrow
#: diagrams keep the same type size, so their text is larger next to them (a context variable, so
#: each session's thread sees its own).
WIDTH_SCALE: contextvars.ContextVar[float] = contextvars.ContextVar("diagram_width_scale", default=1.0)


@contextlib.contextmanager
def narrow(scale: float):
    """Diagrams made inside this block are ``scale`` times as wide as usual (same type size)."""
    token = WIDTH_SCALE.set(float(scale))
    try:
        yield
    finally:
        WIDTH_SCALE.reset(token)


def new_figure(figsize=FIGSIZE) -> Figure:
    """A Figure of its own (not pyplot's) on an Agg canvas, at :data:`SCREEN_DPI`, with no layout engine."""
    fig = Figure(figsize=figsize, dpi=SCREEN_DPI)
    FigureCanvasAgg(fig)
    return fig


@contextlib.contextmanager
def axes_for(ax=None, panels=1, figsize=FIGSIZE, **placement):
    """The axes a diagram draws on: ``ax`` as given, or new ones, laid out once the block has drawn.

    The one place that decides whether a diagram makes its figure (as python-control's
    ``_process_ax_keyword`` does for its plots): ``with axes_for(ax) as ax: <draw>``, then ``return ax``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        The caller's axes: drawn on and left where they are (the figure and its layout are the
        caller's; the legend then hangs under the axes, for the caller's layout engine). None: a
        new figure (:func:`new_figure`) whose axes :func:`layout` sizes and places when the block
        ends (not when it raises: nothing registers the figure, so it is simply dropped).
    panels : int
        Number of axes side by side in a new figure [-]; one is yielded as an Axes, more as a list.
    figsize : (float, float)
        Size of a new figure until :func:`layout` sets it [in].
    **placement
        ``width``, ``top`` and ``left`` for :func:`layout` [in].

    Yields
    ------
    matplotlib.axes.Axes or list of matplotlib.axes.Axes

    Examples
    --------
    >>> with axes_for() as ax:                    # a new figure, 7 in wide and as tall as its data need
    ...     _ = ax.plot([0, 4], [0, 2])
    >>> ax.figure.get_size_inches().round(2).tolist(), ax.figure.get_layout_engine()
    ([7.0, 3.93], None)
    >>> mine = new_figure().add_axes((0.1, 0.1, 0.8, 0.8))
    >>> with axes_for(mine) as ax:                # the caller's axes: drawn on, left where they are
    ...     _ = ax.plot([0, 4], [0, 2])
    >>> ax is mine, ax.figure.get_size_inches().tolist(), np.round(ax.get_position().bounds, 6).tolist()
    (True, [7.0, 6.4], [0.1, 0.1, 0.8, 0.8])
    """
    if ax is not None:
        yield ax
        return
    scale = WIDTH_SCALE.get()
    fig = new_figure((figsize[0] * scale, figsize[1]))
    axes = [fig.add_axes((0.12, 0.35, 0.83, 0.55)) for _ in range(panels)]    # layout() places them
    yield axes[0] if panels == 1 else axes
    placement["width"] = placement.get("width", FIGSIZE[0]) * scale
    layout(fig, axes, **placement)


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
    (the minus sign, 0.84 em of DejaVu Sans); the tick labels are :data:`FONT` (:func:`frame`).
    """
    axis = ax.yaxis
    lo, hi = sorted(ax.get_ylim())
    locs = [v for v in axis.get_major_locator()() if lo <= v <= hi]
    texts = axis.get_major_formatter().format_ticks(locs) if locs else [""]
    return y_label_width(max(len(t) for t in texts), axis.label.get_size() if axis.label.get_text() else 0.0)


def y_label_width(chars, label_size) -> float:
    """Width of ``chars`` characters of :data:`FONT` tick labels and a y label of ``label_size`` [pt]
    (0: none) [in], each character as wide as a minus sign (0.84 em of DejaVu Sans)."""
    return (chars * 0.84 * FONT + label_size * 1.2 + 3.5 + 4.0 + 6.0) / 72.0   # + tick length, tick pad, label pad


def _x_label_space(ax) -> float:
    """Height below an axes for its x tick labels (:data:`FONT`, see :func:`frame`) and x label [in]."""
    label = ax.xaxis.label.get_size() * 1.25 if ax.xaxis.label.get_text() else 0.0
    return (FONT * 1.25 + label + 3.5 + 3.5 + 4.0 + 2.0) / 72.0      # + tick length, tick pad, label pad


def layout(fig, axes, width=FIGSIZE[0], top=TITLE_SPACE, left=None) -> None:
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
            fill_box(ax, ratio)
        if lg is not None:
            pos = ax.get_position()
            lg.set_loc("upper center")
            lg.set_bbox_to_anchor(((pos.x0 + pos.x1) / 2, (height - top - box_h - below - LEGEND_GAP) / height),
                                  transform=fig.transFigure)


def fill_box(ax, ratio) -> None:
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


def bounds(points, pad):
    """(lowest, highest) corner of the box around ``points`` with a ``pad`` margin."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    return pts.min(axis=0) - pad, pts.max(axis=0) + pad


def fit(ax, points, pad):
    """Limits around ``points`` with ``pad`` margin, equal aspect."""
    lo, hi = bounds(points, pad)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal", adjustable="box")


def frame(ax, system, kind, prefix=""):
    """Axis labels "<prefix>x [unit]" for quantity ``kind`` in ``system``, a light grid, tick sizes and counts."""
    unit = label(kind, system)
    ax.set_xlabel(f"{prefix}x [{unit}]", fontsize=LABEL_FONT)
    ax.set_ylabel(f"{prefix}y [{unit}]", fontsize=LABEL_FONT)
    ax.grid(True, lw=0.4, alpha=0.4)
    ax.tick_params(labelsize=FONT)
    locate_ticks(ax, TICKS)


def set_title(ax, text, **kwargs):
    """``ax.set_title`` at a fixed height (``y=1``, the default place): matplotlib then skips placing it
    at each draw, which lays out the y axis' ticks once more (some 1-2 ms a figure) to learn whether tick
    labels or an offset text sit above the axes. The diagrams put nothing there (their coordinates are
    lengths or momenta about C, under a million); the histograms, whose values can need an offset text
    ("1e6" above the axis), keep matplotlib's placement."""
    return ax.set_title(text, y=1.0, **kwargs)


def locate_ticks(ax, nbins):
    """At most ``nbins`` intervals between the ticks of each axis, in :data:`TICK_STEPS` (every tick costs
    about 1 ms to draw)."""
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(MaxNLocator(nbins=nbins, steps=TICK_STEPS))


def legend_below(ax, handles, title=None, ncol=1, visible=True):
    """Legend under the x label (kept out of the drawing); :func:`layout` places it in a figure made here.
    A legend that is not ``visible`` is neither drawn nor given room: :func:`workbench.plots.legend_key`
    still reads it (the page shows it as text beside the diagram)."""
    where = offset_copy(ax.transAxes, fig=ax.figure, y=-42, units="points")
    leg = ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=where,
                    ncol=ncol, fontsize=FONT, title=title, title_fontsize=FONT, frameon=False,
                    handlelength=2.4, alignment="left", borderaxespad=0.0)
    leg.set_visible(visible)
    return leg


def literal_text(fig):
    """Every text of ``fig`` shown as its characters: matplotlib would typeset ``$...$`` in a vehicle name as
    math (the diagrams use none), so a name such as ``$\\alpha$`` shows as typed. Returns ``fig``."""
    from matplotlib.text import Text

    for artist in fig.findobj(Text):
        artist.set_parse_math(False)
    return fig
