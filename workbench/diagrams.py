"""The diagrams of a page: a selector, the chosen diagram (drawn only when what it shows changes) with its
key beside it, and a PNG of every diagram for a report (drawn when its button is clicked).

The drawing is :mod:`workbench.plots` (matplotlib, no Streamlit); this module decides what to draw, caches
the PNGs on what they show, and lays them out.
"""

from __future__ import annotations

import html
import json
import logging
from functools import partial
from typing import Callable

import streamlit as st

from crashcalc import case as cs

from . import export, navigation, plots, session
from .plots import helper
from .sheets import dims_of, vehicle_names
from .text import plain


def _solved(case: dict):
    """The worksheet result of a (valid) case, from the session's shared solutions."""
    solution = session.solve(case)
    if not solution.ok:
        raise ValueError(solution.refusal or "the case has input problems")
    return solution.result


#: The diagrams of each page, in the selector's order (the first is shown first):
#: key -> (title, figure kind of :func:`draw_figure`, file tag of the PNG download).
DIAGRAMS = {
    "colm": {"impulse": ("Impulse and PDOF", "impulse", "impulse"),
             "velocity": ("Velocities before and after", "velocity", "velocities"),
             "momentum": ("Momentum diagram", "momentum", "momentum")},
    "pim": {"configuration": ("Collision configuration", "configuration", "configuration"),
            "impulse": ("Impulse and PDOF", "impulse", "impulse"),
            "velocity": ("Velocities before and after", "velocity", "velocities")},
    "compare": {"compare_impulse": ("Impulses and PDOF: COLM and PIM", "compare_impulse", "compare_impulse"),
                "configuration": ("Collision configuration (PIM)", "configuration", "configuration"),
                "velocity_colm": ("Velocities, COLM", "velocity", "velocities_colm"),
                "velocity_pim": ("Velocities, PIM", "velocity", "velocities_pim")},
}


def draw_figure(kind: str, results: list, dims: tuple, names: tuple, system: str, legend: bool = True,
                view: dict | None = None):
    """A new matplotlib Figure of ``kind`` for solved results (no Streamlit here): :func:`workbench.plots.figure`
    (this name is the page's seam, counted by the app tests)."""
    return plots.figure(kind, results, dims, names, system, legend=legend, view=view)


def figure_png(kind: str, results: list, dims: tuple, names: tuple, system: str, dpi: int,
               legend: bool = True, view: dict | None = None) -> tuple[bytes, list[dict]]:
    """The diagram as PNG bytes at ``dpi`` and its legend as data: :func:`workbench.plots.figure_png`,
    drawn through :func:`draw_figure`."""
    return plots.figure_png(kind, results, dims, names, system, dpi, legend=legend, view=view, make=draw_figure)


def _results_of(sources_json: str, solve: Callable[[dict], object]) -> list:
    results = []
    for case, part in json.loads(sources_json):
        res = solve(case)
        results.append(res[part] if part else res)
    return results


def figure_key(kind: str, sources_json: str, results: list) -> str:
    """What a diagram shows, as text: its cases; for the configuration only the geometry it draws
    (:data:`workbench.plots.DRAWN_FIELDS`), so stepping e, mu or the speeds with it shown draws nothing."""
    return plots.drawn_key(results[0], "configuration") if kind == "configuration" else sources_json


#: Width of the diagrams on a phone (a browser whose user agent says "Mobi", as MDN recommends testing) and
#: in presentation mode, as a share of the usual: narrower figures with the same type, so the text stays
#: legible once the picture is scaled to the screen.
PHONE_SCALE, PRESENTATION_SCALE = 0.6, 0.8


def screen_scale() -> float:
    """The width share of this browser's diagrams (1 on a desktop)."""
    if navigation.on_phone():
        return PHONE_SCALE
    return PRESENTATION_SCALE if st.session_state.get("presentation") else 1.0


@st.cache_data(max_entries=64, show_spinner=False)
def _screen_png(kind: str, key: str, dims: tuple, names: tuple, system: str, _results: list,
                _view: dict | None = None, scale: float = 1.0, _first=None, _job=None) -> tuple[bytes, list]:
    """The diagram shown on the page, without its legend (the page shows it as text beside the image,
    :func:`key_html`), and the legend. Cached on ``key`` (``_results`` and ``_view`` are not hashed: the
    key says what they are, :func:`figure_key`): a rerun that does not change what it draws, a page switch,
    or another session on the same case, shows it without drawing. One PNG is about 30-120 kB; at most
    64 are kept. ``scale``: see :func:`screen_scale`.

    On a cache miss only: ``_first()`` is called before drawing, and ``_job`` (a list holding at most one
    :class:`workbench.plots.helper.Job` or None) is the helper's drawing of this diagram, used unless the helper
    failed (see :func:`_compare_panels`)."""
    if _first is not None:
        _first()
    job = _job[0] if _job else None
    if job is not None:
        try:
            return job.png()
        except helper.HelperUnavailable as exc:
            logging.getLogger(__name__).info("drawing %s here: %s", kind, exc)
    with plots.narrow(scale):
        return figure_png(kind, _results, dims, names, system, plots.SCREEN_DPI, legend=False, view=_view)


def _compare_panels(results: list, dims: tuple, names: tuple, system: str) -> list[tuple[bytes, list]]:
    """The two panels of the COLM-vs-PIM impulse diagram, each drawn (and cached) on its own: a change that
    leaves one result and the shared scale alone (a PIM input, mostly) draws the other panel only.

    When the COLM panel must be drawn, the PIM one nearly always must too (PIM starts from the speeds COLM
    solves): the drawing helper (:mod:`workbench.plots.helper`) is then asked for the PIM panel before this
    thread draws the COLM one, and the two are drawn at once. If the PIM panel turns out to be cached, the
    helper's drawing is simply not used; if the helper cannot take it, this thread draws both."""
    view = plots.compare_impulse_view(results[0], results[1], dims)
    scale = screen_scale()
    keys = [json.dumps({"panel": what, "drawn": plots.drawn_key(res, what), "view": view})
            for res, what in zip(results, ("impulse_colm", "impulse_pim"))]
    job: list = []

    def ask_helper():
        job.append(helper.shared().submit("compare_panel", [results[1]], dims, names, system, plots.SCREEN_DPI,
                                          legend=False, view=view, scale=scale))

    colm = _screen_png("compare_panel", keys[0], dims, names, system, [results[0]], view, scale, _first=ask_helper)
    pim = _screen_png("compare_panel", keys[1], dims, names, system, [results[1]], view, scale, _job=job)
    return [colm, pim]


def print_png(kind: str, sources_json: str, dims: tuple, names: tuple, system: str) -> bytes:
    """The diagram for a report, at :data:`workbench.plots.PRINT_DPI`: what a PNG download button makes when
    clicked. It runs outside the page script, so it solves with crashcalc itself (no Streamlit)."""
    return figure_png(kind, _results_of(sources_json, lambda c: cs.run(cs.prepare(c))), dims, names, system,
                      plots.PRINT_DPI)[0]


def _swatch_html(sw: dict) -> str:
    """A 30 x 14 px picture of a legend handle (:func:`workbench.plots.legend_key`), in CSS (st.html
    keeps inline styles but not SVG)."""
    box = "display:inline-block;flex:none;box-sizing:border-box;"
    if sw["kind"] == "patch":
        return (f'<span style="{box}width:28px;height:11px;background:{sw["face"]};'
                f'border:2px solid {sw["edge"]}"></span>')
    if sw["kind"] == "marker":
        fill = {"left": f"linear-gradient(90deg,{sw['edge']} 50%,#fff 50%)", "full": sw["edge"]}.get(sw["fill"], "#fff")
        return (f'<span style="{box}width:28px;height:12px;text-align:center">'
                f'<span style="{box}width:12px;height:12px;border-radius:50%;border:2px solid {sw["edge"]};'
                f'background:{fill}"></span></span>')
    width = max(2, round(min(sw["width"], 6.0) * 1.1))
    return (f'<span style="{box}width:28px;height:0;border-top:{width}px {"dashed" if sw["dashed"] else "solid"} '
            f'{sw["color"]}"></span>')


def key_html(key: list[dict], headings: bool = False) -> str:
    """The legend of a diagram as HTML (its texts escaped): the title, then one row per handle."""
    out = []
    for section in key:
        if headings and section["axes_title"]:
            out.append(f'<div style="font-weight:600;margin-top:0.4rem">{html.escape(section["axes_title"])}</div>')
        if section["title"]:
            out.append(f'<div style="white-space:pre-wrap;margin:0.2rem 0">{html.escape(section["title"])}</div>')
        rows = "".join(f'<div style="display:flex;gap:0.5rem;align-items:center;margin:0.15rem 0">'
                       f'{_swatch_html(sw)}<span>{html.escape(text)}</span></div>' for sw, text in section["entries"])
        out.append(rows)
    return ('<div data-testid="crashcalc-diagram-key" style="font-size:0.875rem;line-height:1.35">'
            + "".join(out) + "</div>")


def diagrams(page: str, case: dict, sources: dict[str, list[tuple[dict, str | None]]]) -> None:
    """The page's diagrams: a selector, the chosen diagram with its key (drawn only when what it shows
    changes), and a PNG download of every diagram (drawn when clicked, at print resolution, with the key).

    ``sources`` gives, per key of :data:`DIAGRAMS` ``[page]``, the solved case(s) the diagram shows:
    (case, None) or (compare case, "colm" / "pim"). ``case`` names the files and gives the units,
    outlines and vehicle names.
    """
    specs = DIAGRAMS[page]
    system, dims, names = case.get("units", "US"), dims_of(case), vehicle_names(case)
    jsons = {k: json.dumps([[c, p] for c, p in sources[k]]) for k in specs}
    st.subheader("Diagrams")
    choice = _diagram_choice(page, specs)
    title, kind, _ = specs[choice]
    wide = kind == "compare_impulse"            # two panels side by side, the key under them
    shown, side = (st.container(), st.container()) if wide else st.columns([3, 2])
    with shown:
        legend = _show_diagram(title, kind, jsons[choice], dims, names, system)
    with side:
        if legend and wide:
            for col, section in zip(st.columns(len(legend)), legend):
                col.html(key_html([section], headings=True))
        elif legend:
            st.markdown("**Key**")
            st.html(key_html(legend))
        st.caption("PNG for a report (200 dpi, with the key), drawn when clicked:")
        row = st.container(horizontal=True)
        stem = export.file_stem(case)
        for k, (label_, kind_, tag) in specs.items():
            row.download_button(f"PNG: {label_}", data=partial(print_png, kind_, jsons[k], dims, names, system),
                                file_name=f"{stem}_{tag}.png", mime="image/png", on_click="ignore",
                                key=f"png:{page}:{tag}")


def _show_diagram(title: str, kind: str, sources_json: str, dims: tuple, names: tuple, system: str) -> list:
    """The diagram's image(s), or an error message (never an exception: the tables stay); its key."""
    try:
        results = _results_of(sources_json, _solved)
        if kind == "compare_impulse":
            panels = _compare_panels(results, dims, names, system)
        else:
            panels = [_screen_png(kind, figure_key(kind, sources_json, results), dims, names, system, results,
                                  scale=screen_scale())]
    except Exception as exc:    # a diagram must never take the page (and its tables) down
        logging.getLogger(__name__).info("diagram %s not drawn: %r", kind, exc)
        st.error(f"The diagram \"{plain(title)}\" could not be drawn: {plain(exc)}")
        return []
    if len(panels) > 1:
        st.caption("Impulse and PDOF, COLM (left) vs PIM (right): arrows and outlines to the same scale.")
    for col, (png, _) in zip(st.columns(len(panels)) if len(panels) > 1 else [st], panels):
        col.image(png, width="content", alt=title)
    return [section for _, key in panels for section in key]


def _diagram_choice(page: str, specs: dict) -> str:
    """The selector of the diagram shown (one at a time); the choice is kept across pages."""
    ss = st.session_state
    key, keep = f"diagram:{page}", f"diagram_choice:{page}"      # a widget's state ends with its page
    if ss.get(key) not in specs:
        ss[key] = ss.get(keep) if ss.get(keep) in specs else next(iter(specs))
    choice = st.segmented_control("Diagram", tuple(specs), format_func=lambda k: specs[k][0], key=key,
                                  required=True, label_visibility="collapsed")
    ss[keep] = choice
    return choice


