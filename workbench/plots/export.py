"""What leaves a diagram: PNG bytes, its legend as data, the key a cache may store it under, and closing it.

The figures are made without pyplot (:func:`workbench.plots._figure.new_figure`), so they are rendered
with :func:`png_bytes` (or ``st.pyplot``) and released with :func:`close`.
"""

from __future__ import annotations

import dataclasses
import io
import json

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from PIL import Image

#: Resolution of the diagrams on the page [dots per inch]; a 7 in wide diagram is 700 px.
SCREEN_DPI = 100
#: Resolution of the PNG downloads (for reports) [dots per inch].
PRINT_DPI = 200
#: zlib level of the page PNGs (1: fastest, a third larger than the default 6) and of the downloads.
SCREEN_PNG_COMPRESSION = 1
PRINT_PNG_COMPRESSION = 6


# ------------------------------------------------------------- what is drawn --

#: The result fields each diagram reads (with its dims, names and system): a diagram of two results that
#: agree on these is the same picture, so a cache may key it on :func:`drawn_key`.
#: tests/workbench/test_plots.py checks each list by drawing from a result whose other fields are all NaN.
DRAWN_FIELDS = {
    "configuration": ("system", "heading", "impact_distance", "impact_angle", "crush_angle", "fixed"),
    "impulse_colm": ("system", "valid", "heading", "crush_angle", "impulse", "pdof", "delta_v", "fixed"),
    "impulse_pim": ("system", "valid", "heading", "impact_distance", "impact_angle", "crush_angle", "impulse",
                    "pdof", "delta_v", "fixed"),
}


def drawn_key(result, what: str) -> str:
    """The fields ``DRAWN_FIELDS[what]`` of ``result`` as JSON text, every number at full precision."""
    def plain(value):
        if dataclasses.is_dataclass(value):
            return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
        if isinstance(value, str):
            return value
        return np.asarray(value, dtype=float).tolist()

    return json.dumps({name: plain(getattr(result, name)) for name in DRAWN_FIELDS[what]}, allow_nan=True)


# ----------------------------------------------------------------- legend key --

def _swatch(handle) -> dict:
    """How a legend handle looks, as plain data: kind "patch" (face, edge colours), "line" (colour,
    dash, width) or "marker" (edge colour, fill: "full", "left" half, "none")."""
    from matplotlib.colors import to_hex

    if isinstance(handle, Patch):
        return {"kind": "patch", "face": to_hex(handle.get_facecolor(), keep_alpha=True),
                "edge": to_hex(handle.get_edgecolor())}
    if isinstance(handle, Line2D) and handle.get_linestyle() in ("None", "", " ", "none"):
        face = handle.get_markerfacecolor()
        fill = "none" if face in ("white", "none") else handle.get_fillstyle()
        return {"kind": "marker", "edge": to_hex(handle.get_markeredgecolor()), "fill": fill}
    return {"kind": "line", "color": to_hex(handle.get_color()), "dashed": handle.get_linestyle() != "-",
            "width": float(handle.get_linewidth())}


def legend_key(fig) -> list[dict]:
    """What each axes' legend says, visible or not, as plain data for a key outside the figure:
    per axes with a legend, ``{"axes_title", "title", "entries": [(swatch, label), ...]}`` (see
    :func:`_swatch`). The labels are the legend's texts, unchanged."""
    out = []
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is None:
            continue
        entries = [(_swatch(h), t.get_text()) for h, t in zip(leg.legend_handles, leg.get_texts())]
        out.append({"axes_title": ax.get_title(), "title": leg.get_title().get_text(), "entries": entries})
    return out


# ------------------------------------------------------------------------ PNG --

def png_bytes(fig, dpi=SCREEN_DPI, compress_level=None) -> bytes:
    """The figure as an RGB PNG on white, drawn once at its own size (no ``bbox_inches="tight"``: the
    figures made here are laid out to fit). ``compress_level`` (zlib, 0-9) defaults to
    :data:`SCREEN_PNG_COMPRESSION` at :data:`SCREEN_DPI` or below and :data:`PRINT_PNG_COMPRESSION` above.

    The same pixels as ``fig.savefig(..., facecolor="white")`` without its alpha channel: on a white
    figure every pixel is opaque, and a quarter fewer bytes to compress saves some 3 ms a diagram (and a
    tenth of the file). The figure's dpi and face colour are restored after."""
    if compress_level is None:
        compress_level = SCREEN_PNG_COMPRESSION if dpi <= SCREEN_DPI else PRINT_PNG_COMPRESSION
    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    dpi_was, face_was = fig.dpi, fig.get_facecolor()
    fig.set_dpi(dpi)
    fig.set_facecolor("white")
    try:
        canvas.draw()
        rgba = canvas.buffer_rgba()
        image = Image.frombuffer("RGBA", (rgba.shape[1], rgba.shape[0]), rgba, "raw", "RGBA", 0, 1).convert("RGB")
    finally:
        fig.set_dpi(dpi_was)
        fig.set_facecolor(face_was)
    buf = io.BytesIO()
    image.save(buf, format="png", compress_level=int(compress_level), dpi=(dpi, dpi))
    return buf.getvalue()


def close(fig) -> None:
    """Release a figure made here (it is not registered with pyplot): its axes are taken off it. Not
    ``fig.clear()``, which clears every axes first, re-creating its axis and ticks (some 4 ms a figure)
    only for the garbage collector to free them: Streamlit's collection after each script run frees
    the figure and its artists either way."""
    for ax in list(fig.axes):
        fig.delaxes(ax)
