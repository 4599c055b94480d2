"""The diagrams of a page: a selector, the chosen diagram (drawn only when what it shows changes) with its
key beside it, and a PNG of every diagram for a report (drawn when its button is clicked).

The drawing is :mod:`workbench.plots` (matplotlib, no Streamlit); this module decides what to draw, caches
the PNGs on what they show, and lays them out.
"""

from __future__ import annotations

import dataclasses
import html
import json
import logging
import threading
from collections import OrderedDict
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


class _PNGs:
    """The diagrams shown on the pages, shared by every session of the server: what a diagram shows (a
    :class:`Panel`'s ``ident``) -> (PNG bytes, legend key), the :data:`SIZE` last used. A rerun that does not
    change what it draws, a page switch, or another session on the same case, shows it without drawing.
    A plain LRU dictionary rather than ``st.cache_data``: the page must know whether a diagram is kept
    before asking the drawing helper for it (:func:`prefetch`)."""

    #: PNGs kept (one is about 30-120 kB).
    SIZE = 64

    def __init__(self):
        self._items: OrderedDict = OrderedDict()
        self._lock = threading.Lock()

    def get(self, ident: tuple):
        with self._lock:
            value = self._items.get(ident)
            if value is not None:
                self._items.move_to_end(ident)
            return value

    def __contains__(self, ident: tuple) -> bool:
        with self._lock:
            return ident in self._items

    def put(self, ident: tuple, value) -> None:
        with self._lock:
            self._items[ident] = value
            self._items.move_to_end(ident)
            while len(self._items) > self.SIZE:
                self._items.popitem(last=False)

    def clear(self) -> None:
        with self._lock:
            self._items.clear()


_PNGS = _PNGs()
#: The diagrams the drawing helper is drawing: ident -> Job (each puts its PNG in :data:`_PNGS` when done).
_DRAWING: dict[tuple, helper.Job] = {}
_DRAWING_LOCK = threading.Lock()


@dataclasses.dataclass(frozen=True)
class Panel:
    """One image of a diagram as the page shows it (no legend: the page shows it as text, :func:`key_html`):
    what :func:`figure_png` draws, and ``ident``, what it shows (:func:`figure_key` and the rest of the
    arguments; the results and the view are not in it: the key says what they are)."""
    kind: str
    results: list
    dims: tuple
    names: tuple
    system: str
    view: dict | None
    scale: float
    ident: tuple

    @classmethod
    def of(cls, kind, key, results, dims, names, system, view=None, scale=1.0) -> "Panel":
        return cls(kind, results, dims, names, system, view, scale, (kind, key, dims, names, system, scale))

    @property
    def kept(self) -> bool:
        """Drawn already, or being drawn by the helper."""
        with _DRAWING_LOCK:
            if self.ident in _DRAWING:
                return True
        return self.ident in _PNGS


def _panels(kind: str, sources_json: str, results: list, dims: tuple, names: tuple, system: str) -> list[Panel]:
    """The images of a diagram: one, or the two panels of the COLM-vs-PIM impulse diagram, each drawn (and
    kept) on its own, so that a change that leaves one result and the shared scale alone (a PIM input,
    mostly) draws the other panel only."""
    scale = screen_scale()
    if kind != "compare_impulse":
        return [Panel.of(kind, figure_key(kind, sources_json, results), results, dims, names, system, scale=scale)]
    view = plots.compare_impulse_view(results[0], results[1], dims)
    return [Panel.of("compare_panel", json.dumps({"panel": what, "drawn": plots.drawn_key(res, what), "view": view}),
                     [res], dims, names, system, view, scale)
            for res, what in zip(results, ("impulse_colm", "impulse_pim"))]


def _hand_over(panels: list[Panel], others: int) -> None:
    """Have the drawing helper (:mod:`workbench.plots.helper`) draw the last of ``panels`` that is not kept,
    into :data:`_PNGS`, if at least ``others`` more are left for this thread to draw meanwhile (0: the page
    has other work to do first, :func:`prefetch`). When the helper is busy, off or not ready, the page
    draws it (:func:`_screen_png`)."""
    new = [p for p in panels if not p.kept]
    if len(new) <= others:
        return
    panel = new[-1]
    job = helper.shared().submit(panel.kind, panel.results, panel.dims, panel.names, panel.system, plots.SCREEN_DPI,
                                 legend=False, view=panel.view, scale=panel.scale)
    if job is None:
        return
    with _DRAWING_LOCK:
        _DRAWING[panel.ident] = job

    def done(value):                         # in the helper's reader thread; None: it failed
        if value is not None:
            _PNGS.put(panel.ident, value)
        with _DRAWING_LOCK:
            _DRAWING.pop(panel.ident, None)

    job.when_done(done)


def _screen_png(panel: Panel) -> tuple[bytes, list]:
    """The panel's image and legend: kept (:data:`_PNGS`), else the helper's drawing of it if it is making
    one, else drawn here."""
    value = _PNGS.get(panel.ident)
    if value is not None:
        return value
    with _DRAWING_LOCK:
        job = _DRAWING.get(panel.ident)
    if job is not None:
        try:
            return job.png()
        except helper.HelperUnavailable as exc:
            logging.getLogger(__name__).info("drawing %s here: %s", panel.kind, exc)
    with plots.narrow(panel.scale):
        value = figure_png(panel.kind, panel.results, panel.dims, panel.names, panel.system, plots.SCREEN_DPI,
                           legend=False, view=panel.view)
    _PNGS.put(panel.ident, value)
    return value


def _draw(panels: list[Panel]) -> list[tuple[bytes, list]]:
    """Every panel's image; when more than one must be drawn (the Compare page's two after a COLM edit), the
    last one by the helper while this thread draws the others."""
    _hand_over(panels, others=1)
    return [_screen_png(p) for p in panels]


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


def sheet_sources(page: str, case: dict) -> dict[str, list[tuple[dict, None]]]:
    """The ``sources`` of a worksheet page's diagrams (:func:`diagrams`): each shows the sheet's case."""
    return {key: [(case, None)] for key in DIAGRAMS[page]}


def _plan(page: str, case: dict, sources: dict[str, list[tuple[dict, str | None]]]):
    """What :func:`diagrams` needs of its arguments: (units, dims, names, the sources as JSON per diagram)."""
    system, dims, names = case.get("units", "US"), dims_of(case), vehicle_names(case)
    return system, dims, names, {k: json.dumps([[c, p] for c, p in sources[k]]) for k in DIAGRAMS[page]}


def prefetch(page: str, case: dict, sources: dict[str, list[tuple[dict, str | None]]]) -> None:
    """Have the drawing helper start on the diagram :func:`diagrams` will show (the same arguments), if it is
    not kept: called as soon as a page knows its results, before its inputs and tables are shown, so that
    the diagram is drawn on the other core meanwhile. Does nothing if the helper cannot take it, and never
    fails: :func:`diagrams` draws (or explains) whatever is not ready."""
    try:
        system, dims, names, jsons = _plan(page, case, sources)
        choice = _current_choice(page, DIAGRAMS[page])
        kind = DIAGRAMS[page][choice][1]
        _hand_over(_panels(kind, jsons[choice], _results_of(jsons[choice], _solved), dims, names, system), others=0)
    except Exception as exc:  # noqa: BLE001 -- an optimisation; diagrams() reports any problem
        logging.getLogger(__name__).debug("no prefetch of the %s diagram: %r", page, exc)


def diagrams(page: str, case: dict, sources: dict[str, list[tuple[dict, str | None]]]) -> None:
    """The page's diagrams: a selector, the chosen diagram with its key (drawn only when what it shows
    changes), and a PNG download of every diagram (drawn when clicked, at print resolution, with the key).

    ``sources`` gives, per key of :data:`DIAGRAMS` ``[page]``, the solved case(s) the diagram shows:
    (case, None) or (compare case, "colm" / "pim"). ``case`` names the files and gives the units,
    outlines and vehicle names. :func:`prefetch` with the same arguments, earlier in the page, has the
    diagram drawn meanwhile.
    """
    specs = DIAGRAMS[page]
    system, dims, names, jsons = _plan(page, case, sources)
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
        panels = _draw(_panels(kind, sources_json, _results_of(sources_json, _solved), dims, names, system))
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
        ss[key] = _current_choice(page, specs)
    choice = st.segmented_control("Diagram", tuple(specs), format_func=lambda k: specs[k][0], key=key,
                                  required=True, label_visibility="collapsed")
    ss[keep] = choice
    return choice


def _current_choice(page: str, specs: dict) -> str:
    """The diagram the selector shows in this run: its state, else the page's last choice, else the first."""
    ss = st.session_state
    key, keep = f"diagram:{page}", f"diagram_choice:{page}"
    if ss.get(key) in specs:
        return ss[key]
    return ss.get(keep) if ss.get(keep) in specs else next(iter(specs))
