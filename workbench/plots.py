"""Diagrams of a solved collision: configuration, impulse and PDOF, velocities, momentum.

matplotlib only (never streamlit). Every figure is a :class:`matplotlib.figure.Figure`
made here without pyplot, so no global figure state is touched and the module
works under any backend, including ``matplotlib.use("Agg")``. Pass a figure to
``st.pyplot(fig)`` or :func:`png_bytes`, then close it (:func:`close`, or
``plt.close(fig)``, which is harmless). Every ``plot_*`` function draws into
``ax`` (a new figure when None) and returns the Axes; every ``*_figure``
function returns a new Figure.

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

from __future__ import annotations

import io

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Arc, Circle, Patch, Polygon, Wedge
from matplotlib.ticker import StrMethodFormatter
from matplotlib.transforms import offset_copy

from crashcalc.geometry import cosd, sind, wrap180
from crashcalc.results import COLMResult, PIMResult
from crashcalc.units import check_system, display_factor, label

#: Vehicle colours (Okabe-Ito blue and vermillion: distinct for colour-blind readers).
COLORS = ("#0072B2", "#D55E00")
INK = "#222222"
GUIDE = "#808080"
TOTAL = "#b0b0b0"
FIGSIZE = (7.0, 6.4)
FONT = 9.5
SUB = "₁₂"
#: Default length of the largest impulse arrow, as a share of the mean vehicle length.
ARROW_SHARE = 0.7
PDOF_NOTE = "PDOF: clockwise + from the front, 0° = head-on at the front"


# ------------------------------------------------------------------ helpers --

def _u(deg) -> np.ndarray:
    """Unit vector in direction ``deg``."""
    return np.array([float(cosd(deg)), float(sind(deg))])


def _angle_of(vec) -> float:
    return float(np.degrees(np.arctan2(vec[1], vec[0])))


def _new_axes(ax, figsize=FIGSIZE):
    if ax is not None:
        return ax
    return Figure(figsize=figsize, layout="constrained").subplots()


def _require_one(result, what, per_vehicle, scalar=()):
    """Refuse a result that holds many cases: the diagrams draw one case at a time."""
    bad = [(n, np.shape(getattr(result, n))) for n in per_vehicle if np.shape(getattr(result, n)) != (2,)]
    bad += [(n, np.shape(getattr(result, n))) for n in scalar if np.ndim(getattr(result, n)) != 0]
    if bad:
        name, shape = bad[0]
        raise ValueError(f"{what}: the diagrams draw one case at a time; this result holds many cases "
                         f"({name} has shape {shape})")


def _one_case(result, what="result"):
    """Refuse a broadcast result (the diagrams draw one case) or a masked, invalid one."""
    _require_one(result, what, ("heading", "pdof", "delta_v"), ("crush_angle", "valid"))
    if not bool(np.all(result.valid)):
        raise ValueError(f"{what}: not a valid collision (valid is False, its outputs are NaN), so there is "
                         "nothing to draw; see the calculation's error message")


def _check_system(system, *results):
    """The unit system for the labels; it must be the one the results were computed in."""
    system = check_system(system)
    for res in results:
        if getattr(res, "system", system) != system:
            raise ValueError(f"system: the result is in {res.system} units, so its diagram cannot be labelled "
                             f"in {system} units; convert the case (crashcalc.case.convert_case) and solve again")
    return system


def _check_dims(dims):
    try:
        pairs = tuple((float(dims[i][0]), float(dims[i][1])) for i in (0, 1))
    except (TypeError, IndexError, ValueError):
        raise ValueError(f"dims: must be ((length1, width1), (length2, width2)); got {dims!r}") from None
    for i, pair in enumerate(pairs):
        for k, what in enumerate(("length", "width")):
            if not (np.isfinite(pair[k]) and pair[k] > 0):
                raise ValueError(f"dims[{i}][{k}]: the {what} of vehicle {i + 1} must be a finite number > 0; "
                                 f"got {pair[k]!r}")
    return pairs


def _names(names):
    if names is None:
        return ("Veh 1", "Veh 2")
    if isinstance(names, str) or len(names) != 2:
        raise ValueError(f"names: must be two labels; got {names!r}")
    return tuple(str(n) for n in names)


def _fmt(x: float) -> str:
    """Thousands separators for large values, 3 significant digits for small ones."""
    return f"{x:,.0f}" if abs(x) >= 100 else f"{x:.3g}"


def _arrow(ax, tail, head, color, gid=None, lw=2.2, ls="-", zorder=6, head_size=16):
    """An arrow in data coordinates from ``tail`` to ``head``; returns the Annotation."""
    props = dict(arrowstyle="-|>", color=color, lw=lw, linestyle=ls, shrinkA=0, shrinkB=0,
                 mutation_scale=head_size)
    return ax.annotate("", xy=tuple(map(float, head)), xytext=tuple(map(float, tail)), xycoords="data",
                       textcoords="data", arrowprops=props, zorder=zorder, gid=gid)


def _text_beyond(ax, point, direction, text, color=INK, gid=None, boxed=True, **kw):
    """Text anchored at ``point`` and extending away from it along ``direction`` [deg]."""
    u = _u(direction)
    ha = "left" if u[0] > 0.38 else "right" if u[0] < -0.38 else "center"
    va = "bottom" if u[1] > 0.38 else "top" if u[1] < -0.38 else "center"
    box = dict(boxstyle="round,pad=0.2", fc="white", ec=color, lw=0.6, alpha=0.9) if boxed else None
    kw.setdefault("bbox", box)
    kw.setdefault("fontsize", FONT)
    return ax.text(float(point[0]), float(point[1]), text, color=color, ha=ha, va=va, zorder=12, gid=gid, **kw)


def _angle_arc(ax, center, start, sweep, radius, color, text, gid=None, text_radius=1.3, fontsize=FONT):
    """An arc from direction ``start`` sweeping ``sweep`` deg (CCW +), labelled at its middle."""
    lo, hi = sorted((float(start), float(start + sweep)))
    ax.add_patch(Arc(tuple(center), 2 * radius, 2 * radius, theta1=lo, theta2=hi, color=color, lw=1.3, zorder=7,
                     gid=f"{gid}-arc" if gid else None))
    at = np.asarray(center) + text_radius * radius * _u(start + sweep / 2)
    return _text_beyond(ax, at, start + sweep / 2, text, color=color, gid=gid, boxed=False, fontsize=fontsize,
                        bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.85))


def _fit(ax, points, pad):
    """Limits around ``points`` with ``pad`` margin, equal aspect."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    lo, hi = pts.min(axis=0) - pad, pts.max(axis=0) + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal", adjustable="box")


def _frame(ax, system, kind, prefix=""):
    unit = label(kind, system)
    ax.set_xlabel(f"{prefix}x [{unit}]", fontsize=FONT + 0.5)
    ax.set_ylabel(f"{prefix}y [{unit}]", fontsize=FONT + 0.5)
    ax.grid(True, lw=0.4, alpha=0.4)
    ax.tick_params(labelsize=FONT)


def _legend_below(ax, handles, title=None, ncol=1):
    """Legend under the x label (kept out of the drawing); constrained layout makes room for it."""
    where = offset_copy(ax.transAxes, fig=ax.figure, y=-36, units="points")
    leg = ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=where,
                    ncol=ncol, fontsize=FONT, title=title, title_fontsize=FONT, frameon=False,
                    handlelength=2.4, alignment="left")
    return leg


def _vehicle_handle(i, text):
    return Patch(fc=COLORS[i] + "33", ec=COLORS[i], lw=1.6, label=text)


def _cg_handle():
    return Line2D([], [], ls="", marker="o", ms=8, mfc=INK, mfcalt="white", mec=INK, fillstyle="left",
                  label="CG (centre of gravity)")


def _c_handle():
    return Line2D([], [], ls="", marker="o", ms=9, mfc="white", mec=INK, mew=2, label="C (impact center)")


# ------------------------------------------------------------------ geometry --

def vehicle_corners(cg, heading, length, width) -> np.ndarray:
    """Corners of a length x width rectangle centred on ``cg``, front along ``heading`` [deg].

    Order: front-left, front-right, rear-right, rear-left (left = counter-clockwise side).

    >>> vehicle_corners((0, 0), 90, 4, 2).round(6).tolist()
    [[-1.0, 2.0], [1.0, 2.0], [1.0, -2.0], [-1.0, -2.0]]
    """
    f, left = _u(heading) * length / 2, _u(heading + 90) * width / 2
    c = np.asarray(cg, dtype=float)
    return np.array([c + f + left, c + f - left, c - f - left, c - f + left]) + 0.0


def cg_positions(pim_result) -> np.ndarray:
    """CG of each vehicle (rows) with the impact center C at the origin: CG_i = C - r_i [length].

    r_i has length ``impact_distance[i]`` and direction ``heading[i] + impact_angle[i]``.
    """
    h, phi, d = (np.asarray(getattr(pim_result, k), dtype=float)
                 for k in ("heading", "impact_angle", "impact_distance"))
    return np.array([-d[i] * _u(h[i] + phi[i]) for i in (0, 1)]) + 0.0


def _cg_symbol(ax, xy, r, gid):
    """The usual quartered CG symbol, radius ``r`` [data units]."""
    for k in range(4):
        ax.add_patch(Wedge(tuple(xy), r, 90 * k, 90 * (k + 1), fc=INK if k % 2 == 0 else "white", ec="none",
                           zorder=12.5))                     # above the labels: never hidden
    ax.add_patch(Circle(tuple(xy), r, fill=False, ec=INK, lw=1.0, zorder=12.5, gid=gid))


def _draw_vehicle(ax, i, cg, heading, length, width):
    """Outline, front mark (thick front edge and a chevron), CG symbol and number of vehicle ``i``."""
    color = COLORS[i]
    corners = vehicle_corners(cg, heading, length, width)
    ax.add_patch(Polygon(corners, closed=True, fc=color, alpha=0.12, lw=0, zorder=2))
    ax.add_patch(Polygon(corners, closed=True, fill=False, ec=color, lw=1.7, zorder=3, gid=f"vehicle-{i + 1}"))
    ax.plot(*corners[:2].T, color=color, lw=5, solid_capstyle="butt", zorder=3, gid=f"front-{i + 1}")
    f, left = _u(heading), _u(heading + 90)
    tip = np.asarray(cg) + f * 0.3 * length
    back = tip - f * min(0.1 * length, 0.35 * width)
    chevron = np.array([back + left * 0.22 * width, tip, back - left * 0.22 * width])
    ax.plot(*chevron.T, color=color, lw=2.2, solid_joinstyle="miter", zorder=3)
    _cg_symbol(ax, cg, 0.028 * max(length, 4 * width), gid=f"cg-{i + 1}")
    num = np.asarray(cg) - f * 0.34 * length
    ax.text(*num, str(i + 1), color=color, fontsize=FONT + 6, weight="bold", ha="center", va="center", zorder=4,
            alpha=0.9)
    return corners


def _free_direction(taken) -> float:
    """Of 24 directions [deg], the one farthest (in angle) from every direction in ``taken``."""
    cands = np.arange(0.0, 360.0, 15.0) + 7.5
    gaps = [min(abs(float(wrap180(c - t))) for t in taken) for c in cands]
    return float(cands[int(np.argmax(gaps))])


def _draw_center(ax, size, taken):
    """C marked at the origin, its label in the direction least used by lines leaving C."""
    ax.plot(0.0, 0.0, "o", ms=10, mfc="white", mec=INK, mew=2.2, zorder=13, gid="impact-center")
    ax.plot(0.0, 0.0, "o", ms=2.5, color=INK, zorder=14)
    where = _free_direction(taken)
    _text_beyond(ax, 0.05 * size * _u(where), where, "C", boxed=False, fontsize=FONT + 3, weight="bold",
                 bbox=dict(boxstyle="round,pad=0.08", fc="white", ec="none", alpha=0.75))


def _draw_plane(ax, gamma, size, cgs):
    """The crush plane: a line through C along t, labelled near the end farther from both CGs."""
    n, t = _u(gamma), _u(gamma + 90)
    ends = np.array([-0.8 * size * t, 0.8 * size * t])
    ax.plot(*ends.T, ls=(0, (6, 3)), color=GUIDE, lw=1.3, zorder=4, gid="crush-plane")
    rot = (gamma + 90.0) % 180.0
    rot = rot - 180.0 if rot > 90.0 else rot
    spots = [k * 0.68 * size * t - 0.07 * size * n for k in (1.0, -1.0)]
    at = max(spots, key=lambda p: min(np.hypot(*(p - c)) for c in cgs))
    ax.text(*at, "crush plane", fontsize=FONT - 1, color=GUIDE, ha="center", va="center", rotation=rot,
            rotation_mode="anchor", zorder=4)
    return ends


def _draw_nt(ax, gamma, size):
    """n and t arrows at C, and Gamma from +x to n."""
    n, t = _u(gamma), _u(gamma + 90)
    for vec, name in ((n, "n"), (t, "t")):
        _arrow(ax, (0, 0), 0.28 * size * vec, INK, gid=f"axis-{name}", lw=1.6, zorder=11, head_size=13)
        _text_beyond(ax, 0.3 * size * vec, _angle_of(vec), name, boxed=False, fontsize=FONT + 3, style="italic",
                     weight="bold")
    g = float(wrap180(gamma))
    ax.plot([0, 0.22 * size], [0, 0], color=GUIDE, lw=0.9, ls=":", zorder=4)
    text = _angle_arc(ax, (0, 0), 0.0, g, 0.17 * size, INK, f"Γ = {g:.1f}°", gid="gamma")
    text.set_position(tuple(0.2 * size * _u(g / 2 - 25 if g >= 0 else g / 2 + 25)))
    text.set_ha("left")
    text.set_va("top" if g >= 0 else "bottom")
    return text


def _draw_pair(ax, res, dims):
    """Both vehicles at C (origin) with the crush plane; returns (cgs, size, points to fit)."""
    cgs, heads = cg_positions(res), np.asarray(res.heading, dtype=float)
    size = max(d[0] for d in dims)
    corners = [_draw_vehicle(ax, i, cgs[i], heads[i], *dims[i]) for i in (0, 1)]
    for i in (0, 1):
        ax.plot([cgs[i][0], 0], [cgs[i][1], 0], ls=":", color=COLORS[i], lw=1.3, zorder=4)
    plane = _draw_plane(ax, float(res.crush_angle), size, cgs)
    return cgs, size, np.vstack(corners + [plane])


# --------------------------------------------------------------- configuration --

def plot_configuration(pim_result, dims, names, system, ax=None):
    """The collision configuration to scale, C at the origin (equal aspect). Returns the Axes."""
    if not isinstance(pim_result, PIMResult):
        raise ValueError(f"pim_result: the configuration needs a PIMResult (C, d, phi); "
                         f"got {type(pim_result).__name__}")
    _require_one(pim_result, "pim_result", ("heading", "impact_distance", "impact_angle"), ("crush_angle",))
    system, dims, names = _check_system(system, pim_result), _check_dims(dims), _names(names)
    ax = _new_axes(ax)
    cgs, size, pts = _draw_pair(ax, pim_result, dims)
    _draw_nt(ax, float(pim_result.crush_angle), size)
    g = float(pim_result.crush_angle)
    _draw_center(ax, size, [g, g + 90, g - 90, 0.0] + [_angle_of(c) for c in cgs])
    unit = label("length", system)
    d, phi, h = (np.asarray(getattr(pim_result, k), float) for k in ("impact_distance", "impact_angle", "heading"))
    handles = [_vehicle_handle(i, f"{i + 1}: {names[i]}, heading {h[i]:.1f}°; C at d = {d[i]:.2f} {unit}, "
                                  f"φ = {phi[i]:.1f}°") for i in (0, 1)]
    _legend_below(ax, handles + [_cg_handle(), _c_handle()], ncol=1)
    _fit(ax, pts, 0.12 * size)
    _frame(ax, system, "length")
    ax.set_title("Collision configuration to scale (C at the origin)", fontsize=FONT + 2)
    return ax


def configuration_figure(pim_result, dims, names, system) -> Figure:
    """A new Figure with :func:`plot_configuration`."""
    return plot_configuration(pim_result, dims, names, system).figure


# --------------------------------------------------------------------- impulse --

def _impulse_vectors(result) -> np.ndarray:
    """Impulse on vehicle 1 and on vehicle 2 (rows) [impulse]."""
    p = np.array([float(result.impulse.x), float(result.impulse.y)])
    return np.array([p, -p])


def default_impulse_scale(results, dims) -> float:
    """Length per unit impulse making the largest impulse arrow :data:`ARROW_SHARE` of the mean vehicle length."""
    biggest = max(float(r.impulse.magnitude) for r in results)
    mean_len = 0.5 * (dims[0][0] + dims[1][0])
    return ARROW_SHARE * mean_len / biggest if biggest > 0 else 1.0


def _impulse_arrow(ax, i, tail, vec, ref, pdof, arc_at, text, size):
    """Arrow of the impulse on vehicle ``i``, its PDOF arc from the reference axis ``ref``, and one label
    (magnitude and PDOF) at the arrow's free end, where it cannot collide with the arc or the CG."""
    length = float(np.hypot(*vec))
    radius = max(0.45 * length, 0.14 * size)
    _arrow(ax, tail, tail + vec, COLORS[i], gid=f"impulse-{i + 1}", lw=3.0, zorder=12, head_size=20)
    ref_end = arc_at + max(0.85 * length, 1.2 * radius) * _u(ref)
    ax.plot(*np.array([arc_at, ref_end]).T, ls=":", color=COLORS[i], lw=1.4, zorder=5)
    lo, hi = sorted((ref, ref - pdof))
    ax.add_patch(Arc(tuple(arc_at), 2 * radius, 2 * radius, theta1=lo, theta2=hi, color=COLORS[i], lw=1.6,
                     zorder=7, gid=f"pdof-{i + 1}-arc"))
    far = tail + vec if np.allclose(arc_at, tail) else tail
    away = _angle_of(vec) if np.allclose(arc_at, tail) else _angle_of(-vec)
    _text_beyond(ax, far + 0.06 * length * _u(away), away, f"{text}\nPDOF {pdof:.1f}°", color=COLORS[i],
                 gid=f"impulse-label-{i + 1}", weight="bold", linespacing=1.25)
    return far


def _pim_impulse(ax, res, dims, scale):
    """PIM: both vehicles in configuration, each arrow from C into the vehicle it acts on."""
    cgs, size, pts = _draw_pair(ax, res, dims)
    heads, vecs = np.asarray(res.heading, float), _impulse_vectors(res) * scale
    g = float(res.crush_angle)
    _draw_center(ax, size, [g + 90, g - 90, _angle_of(vecs[0]), _angle_of(vecs[1])]
                 + [h + 180 for h in heads] + [_angle_of(c) for c in cgs])
    unit, mag = label("impulse", res.system), _fmt(float(res.impulse.magnitude))
    for i in (0, 1):
        # the arc at C runs from the rearward axis (PDOF 0: force pointing to the rear) to the arrow
        _impulse_arrow(ax, i, np.zeros(2), vecs[i], heads[i] + 180.0, float(res.pdof[i]), np.zeros(2),
                       f"on {i + 1}: {mag} {unit}", size)
    reach = [v * (1 + 0.6 * size / max(np.hypot(*v), 1e-9)) for v in vecs]   # room for the labels
    return np.vstack([pts, reach]), size


def _colm_places(heads, dims, vecs):
    """CG positions for the side-by-side COLM diagram: vehicle 2 right of vehicle 1, no overlap."""
    ext = []
    for i in (0, 1):
        pts = np.vstack([vehicle_corners((0, 0), heads[i], *dims[i]), -vecs[i] * 1.3])
        ext.append((pts[:, 0].min(), pts[:, 0].max()))
    gap = 0.3 * max(d[0] for d in dims)
    return np.array([[0.0, 0.0], [ext[0][1] - ext[1][0] + gap, 0.0]])


def _colm_impulse(ax, res, dims, scale):
    """COLM: the two outlines side by side, each arrow pointing at the CG."""
    heads, vecs = np.asarray(res.heading, float), _impulse_vectors(res) * scale
    cgs = _colm_places(heads, dims, vecs)
    size = max(d[0] for d in dims)
    unit, mag = label("impulse", res.system), _fmt(float(res.impulse.magnitude))
    pts = []
    for i in (0, 1):
        pts.append(_draw_vehicle(ax, i, cgs[i], heads[i], *dims[i]))
        # the arc at the CG runs from the forward axis to the direction the force comes from
        _impulse_arrow(ax, i, cgs[i] - vecs[i], vecs[i], heads[i], float(res.pdof[i]), cgs[i],
                       f"on {i + 1}: {mag} {unit}", size)
        pts.append([cgs[i] - vecs[i] * 1.35])
    return np.vstack(pts), size


def plot_impulse(result, dims, names, system, ax=None, title=None, scale=None):
    """Impulse on each vehicle and its PDOF; COLMResult or PIMResult. Returns the Axes.

    PIM: both vehicles in configuration, each impulse arrow acting at C and
    pointing into the vehicle it acts on. COLM (no C): the two outlines side by
    side, each arrow pointing at the CG. ``scale`` is the arrow length per unit
    of impulse [length / impulse]; by default the arrow is 0.7 of the mean
    vehicle length (give two diagrams one scale to compare magnitudes, as
    :func:`compare_impulse_figure` does).
    """
    if not isinstance(result, (COLMResult, PIMResult)):
        raise ValueError(f"result: must be a COLMResult or a PIMResult; got {type(result).__name__}")
    _one_case(result)
    system, dims, names = _check_system(system, result), _check_dims(dims), _names(names)
    ax = _new_axes(ax)
    scale = default_impulse_scale([result], dims) if scale is None else float(scale)
    is_pim = isinstance(result, PIMResult)
    pts, size = (_pim_impulse if is_pim else _colm_impulse)(ax, result, dims, scale)
    _fit(ax, pts, 0.1 * size)
    _frame(ax, system, "length")
    handles = [_vehicle_handle(i, f"{i + 1}: {names[i]}: PDOF {float(result.pdof[i]):.1f}°, "
                                  f"ΔV {_speed_text(float(result.delta_v[i]), system)}") for i in (0, 1)]
    where = "at C" if is_pim else "at the CG (point mass)"
    _legend_below(ax, handles + [_cg_handle()] + ([_c_handle()] if is_pim else []),
                  title=f"Arrows: impulse on each vehicle, acting {where}; equal and opposite.\n{PDOF_NOTE}")
    ax.set_title(title or f"Impulse and PDOF ({'PIM' if is_pim else 'COLM'})", fontsize=FONT + 2)
    return ax


def impulse_figure(result, dims, names, system, title=None) -> Figure:
    """A new Figure with :func:`plot_impulse`."""
    return plot_impulse(result, dims, names, system, title=title).figure


def _same_span(axes):
    """Give every axes the same data span (centred on its own content): equal aspect then means equal scale."""
    spans = [(np.ptp(a.get_xlim()), np.ptp(a.get_ylim())) for a in axes]
    w, h = max(s[0] for s in spans), max(s[1] for s in spans)
    for a in axes:
        cx, cy = np.mean(a.get_xlim()), np.mean(a.get_ylim())
        a.set_xlim(cx - w / 2, cx + w / 2)
        a.set_ylim(cy - h / 2, cy + h / 2)


def compare_impulse_figure(colm_result, pim_result, dims, names, system) -> Figure:
    """COLM and PIM impulse diagrams side by side (two axes), arrows at one common scale."""
    if not isinstance(colm_result, COLMResult) or not isinstance(pim_result, PIMResult):
        raise ValueError("compare_impulse_figure: needs a COLMResult and a PIMResult, in that order")
    _one_case(colm_result, "colm_result")
    _one_case(pim_result, "pim_result")
    dims = _check_dims(dims)
    fig = Figure(figsize=(12.0, 6.6), layout="constrained")
    axes = fig.subplots(1, 2)
    scale = default_impulse_scale([colm_result, pim_result], dims)
    unit = label("impulse", system)
    for ax, res, which in zip(axes, (colm_result, pim_result), ("COLM (point mass)", "PIM (planar)")):
        plot_impulse(res, dims, names, system, ax=ax, scale=scale,
                     title=f"{which}: |P| = {_fmt(float(res.impulse.magnitude))} {unit}")
    _same_span(axes)
    fig.suptitle("Impulse and PDOF, COLM vs PIM (arrows to the same scale)", fontsize=FONT + 3)
    return fig


# ------------------------------------------------------------------ velocities --

def _velocities(result):
    if isinstance(result, COLMResult):
        return np.asarray(result.impact_velocity, float), np.asarray(result.separation_velocity, float)
    if isinstance(result, PIMResult):
        return np.asarray(result.initial_velocity, float), np.asarray(result.velocity, float)
    raise ValueError(f"result: must be a COLMResult or a PIMResult; got {type(result).__name__}")


def _speed_text(v, system):
    """Speed of a vector (or a speed) with its unit and the display unit: '61.9 ft/s (42.2 mph)'."""
    s = float(np.hypot(*v)) if np.ndim(v) else abs(float(v))
    return f"{s:.1f} {label('speed', system)} ({s * display_factor(system):.1f} {label('speed_display', system)})"


def _span(pts):
    return max(float(np.ptp(pts[:, 0])), float(np.ptp(pts[:, 1])), 1e-9)


def plot_velocities(result, names, system, ax=None):
    """Pre-impact (solid) and post-impact (dashed) CG velocities drawn from the origin. Returns the Axes."""
    pre, post = _velocities(result)
    _one_case(result)
    system, names = _check_system(system, result), _names(names)
    ax = _new_axes(ax)
    span = _span(np.vstack([pre, post, [[0, 0]]]))
    handles = []
    for i in (0, 1):
        for vel, ls, sym, when in ((pre[i], "-", "v", "pre"), (post[i], "--", "V", "post")):
            _arrow(ax, (0, 0), vel, COLORS[i], gid=f"velocity-{when}-{i + 1}", ls=ls, lw=2.4)
            side = _angle_of(vel) + (35.0 if i == 0 else -35.0)   # 1 left of its arrow, 2 right: no clash
            _text_beyond(ax, vel + 0.02 * span * _u(side), side, f"{sym}{SUB[i]}",
                         color=COLORS[i], boxed=False, fontsize=FONT + 2, weight="bold")
            handles.append(Line2D([], [], color=COLORS[i], ls=ls, lw=2.4,
                                  label=f"{sym}{SUB[i]}  {names[i]}, {when}-impact: {_speed_text(vel, system)}"))
    ax.plot(0, 0, "o", color=INK, ms=4)
    title = "solid: pre-impact (start of contact), dashed: post-impact (separation)"
    if isinstance(result, PIMResult):
        w0, w = np.asarray(result.initial_yaw_rate, float), np.asarray(result.yaw_rate, float)
        title += "\nyaw rates (counter-clockwise +), initial → final:" + "".join(
            f"\n    {names[i]}: {w0[i]:.1f} → {w[i]:.1f} deg/s" for i in (0, 1))
    _legend_below(ax, handles, title=title)
    _fit(ax, np.vstack([pre, post, [[0, 0]]]), 0.12 * span)
    _frame(ax, system, "speed", prefix="velocity ")
    ax.set_title("CG velocities (from the origin)", fontsize=FONT + 2)
    return ax


def velocity_figure(result, names, system) -> Figure:
    """A new Figure with :func:`plot_velocities`."""
    return plot_velocities(result, names, system).figure


# -------------------------------------------------------------------- momentum --

def _momentum_chain(ax, chain, ls, sym, when, names, unit):
    """m1 x1 from the origin, then m2 x2 from its head; returns the legend handles."""
    handles, start = [], np.zeros(2)
    for i in (0, 1):
        _arrow(ax, start, start + chain[i], COLORS[i], gid=f"momentum-{when}-{i + 1}", ls=ls, lw=2.4)
        mid = start + 0.5 * chain[i]
        side = _angle_of(chain[i]) + (90 if when == "pre" else -90)
        _text_beyond(ax, mid + 0.02 * np.hypot(*chain[i]) * _u(side), side, f"m{SUB[i]}{sym}{SUB[i]}",
                     color=COLORS[i], boxed=False, fontsize=FONT + 1, weight="bold")
        handles.append(Line2D([], [], color=COLORS[i], ls=ls, lw=2.4,
                              label=f"m{SUB[i]}{sym}{SUB[i]}  {names[i]}, {when}-impact: "
                                    f"{_fmt(float(np.hypot(*chain[i])))} {unit}"))
        start = start + chain[i]
    return handles


def plot_momentum(colm_result, names, system, ax=None):
    """COLM momentum diagram: m1 v1 + m2 v2 and m1 V1 + m2 V2 head to tail, closing on one total. Returns the Axes."""
    if not isinstance(colm_result, COLMResult):
        raise ValueError(f"colm_result: must be a COLMResult; got {type(colm_result).__name__}")
    _one_case(colm_result, "colm_result")
    system, names = _check_system(system, colm_result), _names(names)
    ax = _new_axes(ax)
    m = np.asarray(colm_result.mass, float)[:, None]
    pre = m * np.asarray(colm_result.impact_velocity, float)
    post = m * np.asarray(colm_result.separation_velocity, float)
    unit = label("impulse", system)
    handles = (_momentum_chain(ax, pre, "-", "v", "pre", names, unit)
               + _momentum_chain(ax, post, "--", "V", "post", names, unit))
    total = pre.sum(axis=0)
    _arrow(ax, (0, 0), total, TOTAL, gid="momentum-total", lw=7.0, zorder=5, head_size=26)
    handles.append(Line2D([], [], color=TOTAL, lw=7.0,
                          label=f"total momentum  {_fmt(float(np.hypot(*total)))} {unit}, "
                                f"direction {_angle_of(total):.1f}°"))
    _legend_below(ax, handles, title="Both chains end on the same total: linear momentum is conserved.")
    pts = np.vstack([[0, 0], pre[0], post[0], total])
    _fit(ax, pts, 0.1 * _span(pts))
    _frame(ax, system, "impulse", prefix="momentum ")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(StrMethodFormatter("{x:,.0f}"))
    ax.set_title("Conservation of linear momentum (COLM)", fontsize=FONT + 2)
    return ax


def momentum_figure(colm_result, names, system) -> Figure:
    """A new Figure with :func:`plot_momentum`."""
    return plot_momentum(colm_result, names, system).figure


# ----------------------------------------------------------------- conventions --

_SK = dict(length=4.0, width=1.7)


def _panel(ax, title, lo=(-3.0, -2.6), hi=(3.0, 2.6)):
    _fit(ax, [lo, hi], 0.0)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=FONT, loc="left")


def _sketch_heading(ax):
    """Panel: ground x-y and the heading angle."""
    o, head, cg = np.array([-2.6, -2.2]), 30.0, np.array([0.4, 0.2])
    for vec, name in ((np.array([1.0, 0]), "x"), (np.array([0, 1.0]), "y")):
        _arrow(ax, o, o + 1.4 * vec, INK, lw=1.5, head_size=13)
        _text_beyond(ax, o + 1.45 * vec, _angle_of(vec), name, boxed=False, fontsize=FONT + 3, style="italic")
    _draw_vehicle(ax, 0, cg, head, _SK["length"], _SK["width"])
    ax.plot([cg[0], cg[0] + 2.5], [cg[1], cg[1]], ls=":", color=GUIDE, lw=1.2)
    ax.plot(*np.array([cg, cg + 2.6 * _u(head)]).T, ls="-.", color=INK, lw=1.0)
    _angle_arc(ax, cg, 0.0, head, 2.2, INK, "θ", text_radius=1.1, fontsize=FONT + 3)
    _panel(ax, "1. Ground frame x-y: angles counter-clockwise\n"
               "   + from +x. Heading θ: the direction the front\n   points.")


def _sketch_center(ax, system):
    """Panel: C located from the CG by d and phi."""
    phi, d = 28.0, 2.25
    _draw_vehicle(ax, 0, (0.0, 0.0), 0.0, _SK["length"], _SK["width"])
    c = d * _u(phi)
    ax.plot([0, 2.8], [0, 0], ls="-.", color=INK, lw=1.0)
    ax.text(2.85, 0, "forward\naxis", fontsize=FONT - 1, va="center", ha="left", color=INK)
    ax.plot(*np.array([[0, 0], c]).T, color=INK, lw=1.6)
    _text_beyond(ax, 0.4 * c + 0.1 * _u(phi + 90), phi + 90, "d", boxed=False, fontsize=FONT + 3, style="italic",
                 bbox=dict(boxstyle="round,pad=0.05", fc="white", ec="none", alpha=0.85))
    _angle_arc(ax, (0, 0), 0.0, phi, 1.3, INK, "φ", text_radius=1.12, fontsize=FONT + 3)
    ax.plot(*c, "o", ms=9, mfc="white", mec=INK, mew=2, zorder=13)
    _text_beyond(ax, c + [0.12, 0.12], 45, "C", boxed=False, fontsize=FONT + 3, weight="bold")
    _panel(ax, f"2. Impact center C: distance d [{label('length', system)}] and\n"
               "   angle φ from the CG, counter-clockwise + from\n   the forward axis.",
           lo=(-2.6, -2.4), hi=(3.4, 2.4))


def _sketch_plane(ax):
    """Panel: crush plane, Gamma, n and t, and which vehicle is on which side."""
    g = 25.0
    n, t = _u(g), _u(g + 90)
    ax.plot(*np.array([-2.3 * t, 2.3 * t]).T, ls=(0, (6, 3)), color=GUIDE, lw=1.3)
    _text_beyond(ax, 2.0 * t - 0.15 * n, g + 180, "crush plane", color=GUIDE, boxed=False, fontsize=FONT - 0.5)
    for i, side in ((0, -1.0), (1, 1.0)):
        corners = np.array([side * 0.1 * n + 1.2 * t, side * 0.1 * n - 1.2 * t,
                            side * 1.7 * n - 1.2 * t, side * 1.7 * n + 1.2 * t])
        ax.add_patch(Polygon(corners, closed=True, fc=COLORS[i], alpha=0.12, ec=COLORS[i], lw=1.4))
        at = side * 1.05 * n - 0.75 * t
        ax.text(*at, f"Veh {i + 1}", color=COLORS[i], weight="bold", fontsize=FONT + 1, ha="center", va="center")
    for vec, name in ((n, "n"), (t, "t")):
        _arrow(ax, (0, 0), 1.3 * vec, INK, lw=1.7, head_size=13, zorder=11)
        _text_beyond(ax, 1.35 * vec, _angle_of(vec), name, boxed=False, fontsize=FONT + 3, style="italic",
                     weight="bold")
    ax.plot([0, 2.1], [0, 0], ls=":", color=GUIDE, lw=1.2)
    _angle_arc(ax, (0, 0), 0.0, g, 1.9, INK, "Γ", text_radius=1.08, fontsize=FONT + 3)
    ax.plot(0, 0, "o", ms=9, mfc="white", mec=INK, mew=2, zorder=13)
    _text_beyond(ax, (-0.12, -0.15), 225, "C", boxed=False, fontsize=FONT + 3, weight="bold")
    _panel(ax, "3. Crush plane at angle Γ: n = (cos Γ, sin Γ)\n"
               "   points from Veh 1 into Veh 2, t = (-sin Γ, cos Γ).\n"
               "   The vehicles close when v_rn < 0.")


def _sketch_pdof(ax):
    """Panel: PDOF, clockwise positive from the front."""
    head, pd, cg = 90.0, 40.0, np.array([-0.9, -0.7])
    _draw_vehicle(ax, 0, cg, head, _SK["length"], _SK["width"])
    ax.plot(*np.array([cg, cg + 3.2 * _u(head)]).T, ls="-.", color=INK, lw=1.0)
    frm = head - pd
    tail = cg + 3.1 * _u(frm)
    _arrow(ax, tail, cg + 0.25 * _u(frm), COLORS[1], lw=2.8, head_size=18)
    _angle_arc(ax, cg, head, -pd, 2.5, COLORS[1], f"PDOF = +{pd:.0f}°", text_radius=1.08)
    _text_beyond(ax, tail + 0.05 * _u(frm), frm, "force on\nthe vehicle", color=COLORS[1], boxed=False,
                 fontsize=FONT - 0.5)
    _panel(ax, "4. PDOF: direction the force comes from, clockwise +\n"
               "   from the front: 0° head-on, +90° from the right,\n"
               "   -90° from the left, ±180° from the rear.", lo=(-3.0, -3.0), hi=(3.2, 2.8))


def conventions_figure(system="US") -> Figure:
    """A labelled sketch of the conventions: x-y and heading, C by d and phi, Gamma with n-t, PDOF."""
    system = check_system(system)
    fig = Figure(figsize=(8.0, 7.6), layout="constrained")
    axes = fig.subplots(2, 2)
    _sketch_heading(axes[0, 0])
    _sketch_center(axes[0, 1], system)
    _sketch_plane(axes[1, 0])
    _sketch_pdof(axes[1, 1])
    fig.suptitle("Conventions (sketches, not to scale)", fontsize=FONT + 2)
    return fig


# ------------------------------------------------------------------------ PNG --

def png_bytes(fig, dpi=120) -> bytes:
    """The figure as PNG bytes (white background, tight bounding box)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight", facecolor="white")
    return buf.getvalue()


def close(fig) -> None:
    """Release a figure made here (it is not registered with pyplot, so this clears it)."""
    fig.clear()
