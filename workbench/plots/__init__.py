"""Diagrams of a solved collision: configuration, impulse and PDOF, velocities, momentum.

matplotlib only (never streamlit). Every figure is a :class:`matplotlib.figure.Figure`
made here without pyplot (on its own Agg canvas), so no global figure state is
touched and the package works under any backend, including ``matplotlib.use("Agg")``.
Render a figure with :func:`png_bytes` (or pass it to ``st.pyplot``), then close it
(:func:`close`, or ``plt.close(fig)``, which is harmless). Every ``plot_*`` function
draws into ``ax`` (a new figure when None: ``_figure.axes_for`` decides) and returns the Axes; every ``*_figure``
function returns a new Figure.

Speed: a figure made here is laid out once, by arithmetic, when it is made
(:func:`workbench.plots._figure.layout`): the axes box gets the data's aspect ratio, fixed margins sized
from the measured tick labels, and the legend goes under the x axis. So no layout
engine runs at draw time and :func:`png_bytes` draws once (no
``bbox_inches="tight"``, which draws twice). A diagram costs about 50-80 ms at
:data:`SCREEN_DPI`, against 130-300 ms with constrained layout and a tight box.
Axes given by the caller are left where they are (the legend then sits under the
axes, for the caller's layout engine).

One module per diagram family, and three private ones they share:

- :mod:`.configuration`: :func:`plot_configuration`, :func:`configuration_figure`;
- :mod:`.impulse`: :func:`plot_impulse`, :func:`impulse_figure`, and the COLM-vs-PIM figure
  (:func:`compare_impulse_figure`, its panels :func:`compare_panel_figure`, their shared
  :func:`compare_impulse_view`);
- :mod:`.velocities`: :func:`plot_velocities`, :func:`velocity_figure`;
- :mod:`.momentum`: :func:`plot_momentum`, :func:`momentum_figure`;
- :mod:`.conventions`: :func:`conventions_figure` (the Help page's sketch);
- :mod:`.analysis`: the analysis pages' :func:`histogram_figure` (Monte Carlo), :func:`curves_figure` and
  :func:`heatmap_figure` (what-if sweeps);
- :mod:`.export`: :func:`png_bytes`, :func:`legend_key`, :func:`drawn_key`, :func:`close`;
- :mod:`.helper`: a second process that draws a diagram while the caller does other work (a page its inputs
  and tables, or the Compare page its other new panel), the same PNG as :func:`figure_png`;
- ``_figure`` (new figures, the axes helper every diagram draws through, the layout),
  ``_draw`` (colours, arrows, labels, vehicles) and ``_checks`` (the arguments).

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

import numpy as np

from .analysis import Histogram, Series, curves_figure, heatmap_figure, histogram_figure, plot_histogram
from ._draw import COLORS, cg_positions, vehicle_corners
from ._figure import FIGSIZE, new_figure
from .configuration import configuration_figure, plot_configuration
from .conventions import conventions_figure
from .export import (DRAWN_FIELDS, PRINT_DPI, PRINT_PNG_COMPRESSION, SCREEN_DPI, SCREEN_PNG_COMPRESSION, close,
                     drawn_key, legend_key, png_bytes)
from .impulse import (ARROW_SHARE, PANEL_WIDTH, compare_impulse_figure, compare_impulse_view, compare_panel_figure,
                      default_impulse_scale, impulse_figure, plot_impulse)
from .momentum import momentum_figure, plot_momentum
from ._figure import literal_text, narrow
from .scenarios import SCENARIO_COLORS, plot_scenario_velocities, scenario_velocity_figure
from .velocities import plot_velocities, velocity_figure

__all__ = [
    "figure", "figure_png", "literal_text", "narrow",
    "SCENARIO_COLORS", "plot_scenario_velocities", "scenario_velocity_figure",
    "ARROW_SHARE", "COLORS", "DRAWN_FIELDS", "FIGSIZE", "PANEL_WIDTH", "PRINT_DPI", "PRINT_PNG_COMPRESSION",
    "SCREEN_DPI", "SCREEN_PNG_COMPRESSION",
    "Histogram", "Series",
    "cg_positions", "close", "curves_figure", "heatmap_figure", "histogram_figure", "plot_histogram", "compare_impulse_figure", "compare_impulse_view", "compare_panel_figure",
    "configuration_figure", "conventions_figure", "default_impulse_scale", "drawn_key", "impulse_figure",
    "legend_key", "momentum_figure", "new_figure", "plot_configuration", "plot_impulse", "plot_momentum",
    "plot_velocities", "png_bytes", "vehicle_corners", "velocity_figure",
]


def figure(kind: str, results: list, dims: tuple, names: tuple, system: str, legend: bool = True,
           view: dict | None = None):
    """A new Figure of ``kind`` for solved results: "configuration", "impulse", "compare_impulse",
    "compare_panel" (one panel of "compare_impulse", drawn with the ``view`` both panels share), "velocity",
    "momentum" or "scenarios" (``results`` and ``names`` are then the scenarios'). Text from the case
    (vehicle names) shows as typed, never as math: every text is made with ``text.parse_math`` off."""
    import matplotlib

    with matplotlib.rc_context({"text.parse_math": False}):
        return _figure_of(kind, results, dims, names, system, legend, view)


def figure_png(kind: str, results: list, dims: tuple, names: tuple, system: str, dpi: int, legend: bool = True,
               view: dict | None = None, make=figure) -> tuple[bytes, list[dict]]:
    """The diagram :func:`figure` makes (or ``make``, called with the same arguments) as PNG bytes at ``dpi``,
    and its legend as data (:func:`legend_key`); with ``legend=False`` the legend is left out of the image.
    The figure is closed after. Absurd magnitudes that fail to draw raise, without a warning in the log."""
    import warnings

    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fig = make(kind, results, dims, names, system, legend=legend, view=view)
        try:
            return png_bytes(fig, dpi=dpi), legend_key(fig)
        finally:
            close(fig)


def _figure_of(kind, results, dims, names, system, legend, view):
    if kind == "configuration":
        return configuration_figure(results[0], dims, names, system, legend=legend)
    if kind == "impulse":
        return impulse_figure(results[0], dims, names, system, legend=legend)
    if kind == "compare_impulse":
        return compare_impulse_figure(results[0], results[1], dims, names, system, legend=legend)
    if kind == "compare_panel":
        return compare_panel_figure(results[0], dims, names, system, view, legend=legend)
    if kind == "velocity":
        return velocity_figure(results[0], names, system, legend=legend)
    if kind == "momentum":
        return momentum_figure(results[0], names, system, legend=legend)
    if kind == "scenarios":
        return scenario_velocity_figure(results, names, system, legend=legend)
    raise ValueError(f"figure: unknown kind {kind!r}")
