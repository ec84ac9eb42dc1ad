"""Plots (optional: ``pip install 'hydrocreep[plot]'`` for matplotlib).

- :func:`plot_critical_line`: the zeta-Z0 diagram of Fig. 8 with the creep zone shaded and a
  design's operating points marked;
- :func:`plot_sweep`: Z and Z0 against a swept parameter, the creep boundary marked;
- :func:`plot_creep_map`: a 2-D sweep as a map of creep / no creep;
- :func:`plot_rating`: the nameplate's omega_L and Q_BL against swash angle.

Axes name the quantity, the paper's symbol and the unit (:mod:`hydrocreep.model.parameters`), titles name
the design; the gate is drawn wherever a margin or a probability is (its artist's gid is
:data:`GATE_GID`); colours are Okabe and Ito's, told apart with any colour vision
(:data:`PALETTE`); files are PNG, SVG or PDF by their suffix.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hydrocreep.errors import HydrocreepError
from hydrocreep.model.assessment import VERDICTS, Verdict
from hydrocreep.report.boundaries import axis_value_text, gate_boundary_text

if TYPE_CHECKING:
    from hydrocreep.studies.nameplate import Rating
    from hydrocreep.studies.sweep import Sweep

__all__ = [
    "PlotUnavailable",
    "plot_creep_map",
    "plot_critical_line",
    "plot_fit",
    "plot_probability_curve",
    "plot_rating",
    "plot_sensitivity",
    "plot_simulation",
    "plot_sweep",
    "require_matplotlib",
]

SUFFIXES = (".png", ".svg", ".pdf")

#: Okabe and Ito's palette (2008): its colours stay apart with any colour-vision deficiency,
#: so no red/green pair tells a verdict. Every colour of a plot is one of these (or a grey).
PALETTE = {"black": "#000000", "orange": "#E69F00", "sky blue": "#56B4E9", "bluish green": "#009E73",
           "yellow": "#F0E442", "blue": "#0072B2", "vermillion": "#D55E00", "reddish purple": "#CC79A7"}
CREEPS = PALETTE["vermillion"]
STABLE = PALETTE["blue"]
NO_BREAKAWAY = PALETTE["reddish purple"]
GATE = PALETTE["orange"]
SIMULATED = PALETTE["blue"]
MEASURED = PALETTE["black"]
#: The artist of the gate (a line or contour) carries this gid, and a label saying which gate.
GATE_GID = "gate"

def axis_label(path: str) -> str:
    """``rotor inertia $J$ [kg·m²]``: the field's quantity, the paper's symbol typeset by
    mathtext (:func:`math_symbol`) and the unit as printed (:func:`typographic_unit`), as
    :mod:`hydrocreep.model.parameters` declares them.

    Parameters
    ----------
    path
        the field's dotted spec path

    Returns
    -------
    label : str
        the axis label (mathtext)
    """
    from hydrocreep.model.parameters import BY_PATH

    q = BY_PATH[path]
    return f"{q.short or q.name} {math_symbol(q.symbol)} [{typographic_unit(q.display_unit) or '-'}]"


def _swept_label(axis: Any) -> str:
    """:func:`axis_label` of a swept field in its unit in the system in force, as the text's
    table heads it (``load flow $Q_\\mathrm{B}$ [gpm]`` with ``--units imperial``)."""
    from hydrocreep.report.unit_systems import parameter_unit

    q = axis.parameter
    return f"{q.short or q.name} {math_symbol(q.symbol)} [{typographic_unit(parameter_unit(q).label) or '-'}]"


def _shown(axis: Any, values: Any) -> Any:
    """SI ``values`` of a swept field (a number or an array) in its unit in the system in force,
    value by value as the text converts them."""
    from hydrocreep.report.unit_systems import parameter_unit

    unit = parameter_unit(axis.parameter)
    if np.ndim(values) == 0:
        return float(unit.from_si(float(values)))
    return np.array([unit.from_si(float(v)) for v in np.ravel(values)]).reshape(np.shape(values))


_GREEK = {"alpha", "beta", "gamma", "delta", "zeta", "theta", "mu", "omega", "nu", "rho"}


def math_symbol(symbol: str) -> str:
    """A symbol as the registry spells it, typeset by matplotlib's mathtext: ``Q_B`` as
    ``$Q_\\mathrm{B}$`` (an upright subscript: a label, not a variable), ``alpha_A`` as
    ``$\\alpha_\\mathrm{A}$``, ``V0`` as ``$V_0$``, ``1/beta`` as ``$1/\\beta$``.

    Parameters
    ----------
    symbol
        the symbol as the registry spells it

    Returns
    -------
    symbol : str
        the mathtext
    """
    import re

    def one(part: str) -> str:
        found = re.fullmatch(r"([A-Za-z]+?)(?:_([A-Za-z0-9]+)|([0-9]+))?", part)
        if found is None:
            return part
        base, label, digits = found.groups()
        base = f"\\{base}" if base in _GREEK else base
        if label:
            return f"{base}_\\mathrm{{{label}}}"
        return f"{base}_{{{digits}}}" if digits else base

    return "$" + "/".join(one(part) for part in symbol.split("/")) + "$"


def typographic_unit(unit: str) -> str:
    """A unit as printed, not as typed: ``kg*m^2`` as ``kg·m²``, ``m^3/s`` as ``m³/s``, ``degC``
    as ``°C``, ``deg`` as ``°``; a power other than 2 or 3 stays as written.

    Parameters
    ----------
    unit
        the unit as typed

    Returns
    -------
    unit : str
        the unit as printed
    """
    shown = unit.replace("degC", "°C").replace("degF", "°F")
    shown = "°" if shown == "deg" else shown
    return shown.replace("*", "·").replace("^2", "²").replace("^3", "³")


def _readable_log_ticks(axes: Any, low: float, high: float, which: str = "x") -> None:
    """Labels of a log axis from ``low`` to ``high`` that do not collide: matplotlib labels the
    minor ticks of an axis spanning less than two decades, which overlap. Labelled here: 1, 2
    and 5 of each decade over at most one decade, 1 and 3 over at most two and a half, the
    decades alone beyond; the other ticks unlabelled. Within 0.001 to 10,000 the labels are
    plain decimals (``0.8``, ``2``, ``4``), as an engineer reads a scale; beyond, powers of ten."""
    from matplotlib.ticker import FuncFormatter, LogFormatterSciNotation, LogLocator, NullFormatter

    decades = np.log10(high / low)
    subs = (1.0, 2.0, 5.0) if decades <= 1.0 else (1.0, 3.0) if decades <= 2.5 else (1.0,)
    axis = axes.xaxis if which == "x" else axes.yaxis
    axis.set_major_locator(LogLocator(base=10, subs=subs))
    plain = PLAIN_TICKS[0] <= low and high <= PLAIN_TICKS[1]
    axis.set_major_formatter(FuncFormatter(_plain_tick) if plain else LogFormatterSciNotation(labelOnlyBase=False))
    axis.set_minor_locator(LogLocator(base=10, subs=[float(k) for k in range(2, 10)]))
    axis.set_minor_formatter(NullFormatter())


#: The span of a log axis labelled in plain decimals (:func:`_readable_log_ticks`).
PLAIN_TICKS = (1e-3, 1e4)


def _plain_tick(value: float, _position: Any = None) -> str:
    """``0.002``, ``0.5``, ``20``: a tick value as a plain decimal (its shortest form)."""
    return f"{value:.10g}"


def _log_data_ticks(axes: Any, which: str, *values: Any) -> None:
    """:func:`_readable_log_ticks` over the span of the positive finite ``values`` drawn."""
    data = np.concatenate([np.ravel(np.asarray(v, dtype=float)) for v in values])
    data = data[np.isfinite(data) & (data > 0)]
    if data.size:
        _readable_log_ticks(axes, float(data.min()), float(data.max()), which)


INSTALL_HINT = "pip install 'hydrocreep[plot]'"


class PlotUnavailable(HydrocreepError, RuntimeError):
    """Plotting was asked for but cannot be done: no matplotlib, or an unknown file type."""


def require_matplotlib(path: Path) -> None:
    """Raise :class:`PlotUnavailable` with a message for the user unless ``path`` can be plotted.

    Parameters
    ----------
    path
        the file the plot is to be saved to
    """
    if Path(path).suffix.lower() not in SUFFIXES:
        raise PlotUnavailable(f"--plot {path}: the file must end in {', '.join(SUFFIXES)}")
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise PlotUnavailable(f"--plot needs matplotlib, which is not installed; install it with: {INSTALL_HINT}") from None


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(figure: Any, path: Path | None, own: bool = True) -> Any:
    """The finished ``figure``, saved to ``path`` (through a temporary file beside it, renamed
    into place when complete) and then closed where it is ``own`` (not a caller's axes'); with
    no ``path``, returned open, for a notebook to show or a caller to go on drawing on."""
    from hydrocreep.report.outputs import atomic_path

    if own:
        figure.tight_layout()
    if path is None:
        return figure
    try:
        with atomic_path(path) as temporary:
            figure.savefig(temporary, dpi=150, format=Path(path).suffix.lower().lstrip("."), bbox_inches="tight")
    finally:
        if own:
            _pyplot().close(figure)
    return figure


def _figure(ax: Any, figsize: tuple[float, float]) -> tuple[Any, Any, bool]:
    """The figure and axes to draw on: the caller's ``ax`` (and its figure), or new ones of
    ``figsize``; and whether the figure is this module's own."""
    if ax is not None:
        return ax.figure, ax, False
    figure, axes = _pyplot().subplots(figsize=figsize)
    return figure, axes, True


def _fixed_values_text(sweep: Sweep) -> str:
    """The operating point's values that a sweep holds fixed, for a title."""
    from hydrocreep.report.display import degrees, significant
    from hydrocreep.report.unit_systems import value_text

    index = [p.name for p in sweep.spec.operating_points].index(sweep.point)
    point = sweep.spec.operating_points[index]
    swept = {axis.parameter.field for axis in sweep.axes}
    flow = float(np.asarray(sweep.spec.operating_conditions().load_flow)[index])
    shown = [(field, text) for field, text in (
        ("swash_angle", f"δ = {significant(degrees(point.swash_angle))}°"),
        ("supply_pressure", f"{math_symbol('P_A')} = {value_text(point.supply_pressure, 'Pa')}"),
        ("load_flow", f"{math_symbol('Q_B')} = {value_text(flow, 'm^3/s')}"),
    ) if field not in swept]
    return ", ".join(text for _, text in shown)


def _design_title(name: str, point: str | None = None) -> str:
    from hydrocreep.specfile.safe_text import printable

    parts = [printable(name)] if name else []
    parts += [f"point {printable(point)!r}"] if point is not None else []
    return ", ".join(parts)


def _design_marks(design: Any) -> tuple[list[tuple[str, float, float, str]], list[tuple[str, float, str]]]:
    """A judged design's points: (name, zeta, Z, verdict) of those on the diagram, and (name,
    zeta, verdict) of those without a creep index there (no breakaway, zeta >= 1), which are
    marked along the bottom, never dropped. The verdict is the one the gate used, with the
    point's margin at its fidelity (``stable, margin Z/Z₀ = 1.29``; the engine's k* at another)."""
    on, off = [], []
    a = design.assessment
    for k, point in enumerate(design.loaded.spec.operating_points):
        zeta, Z, verdict = float(a.damping_ratio[k]), float(a.creep_index[k]), design.verdict_of(k).value
        margin = design.margin_of(k)
        if np.isfinite(margin):
            verdict += f", margin {'Z/Z₀' if design.fidelity == 'linear' else 'k*'} = {margin:.3g}"
        if np.isfinite(Z) and 0 < zeta < 1 and Z > 0:
            on.append((point.name, zeta, Z, verdict))
        else:
            off.append((point.name, zeta, verdict))
    return on, off


def plot_critical_line(path: Path | None = None, design: Any = None, zeta_min: float = 1e-3, zeta_max: float = 0.99,
                       ax: Any = None) -> Any:
    """Z0(zeta) with the creep zone (Z < Z0) shaded and, with a judged ``design``, its points
    and its gate Z = min_margin * Z0 (Eq. 33, Fig. 8).

    The axes span the curve over ``[zeta_min, zeta_max]`` (widened to hold the points) but no
    more, so that a point's distance to the curve can be seen; a point without a creep index
    (no breakaway) is marked at its zeta along the bottom; the legend stands outside.

    Parameters
    ----------
    path
        the file to save it to, or None
    design
        DesignJudgement, the points to mark, or None
    zeta_min, zeta_max
        the span of zeta drawn, [-]
    ax
        matplotlib Axes to draw on, or None (a figure of its own)

    Returns
    -------
    figure : Any
        matplotlib.figure.Figure
    """
    from hydrocreep.model.creep import creep_threshold
    from hydrocreep.specfile.safe_text import printable

    marks, unplaced = _design_marks(design) if design is not None else ([], [])
    gate = float(design.min_margin) if design is not None else None
    if marks:  # around the design's points, so that their distance to the line shows
        damping = [z for _, z, _, _ in marks]
        low, high = min(damping) / 4, min(max(damping) * 4, 0.999)
        at_points = [float(creep_threshold(z)) for z in damping] + [Z for _, _, Z, _ in marks]
        bottom, top = min(at_points) / 2.5, max(at_points) * 2.5 * max(gate or 1.0, 1.0)
    else:
        low, high = zeta_min, zeta_max
    placed = [z for _, z, _ in unplaced if np.isfinite(z) and 0 < z < 1]
    if placed:
        low, high = min([low, *placed]) / 1.5, min(max([high, *placed]) * 1.5, 0.999)
    zeta = np.geomspace(low, high, 400)
    threshold = creep_threshold(zeta)
    if not marks:
        values = [float(v) for v in threshold if v > 0]
        bottom, top = max(min(values) / 3, max(values) * 1e-4), max(values) * 3
    figure, axes, own = _figure(ax, (8, 4.5))
    axes.plot(zeta, threshold, color=PALETTE["black"], label="critical line Z₀(ζ)")
    axes.fill_between(zeta, bottom, np.clip(threshold, bottom, top), color=CREEPS, alpha=0.15,
                      label="creep zone (Z < Z₀)")
    if gate is not None:
        axes.plot(zeta, gate * threshold, color=GATE, linestyle="--", gid=GATE_GID,
                  label=f"gate Z = {gate:g} Z₀ (min_margin)")
    markers = "ovs^D<>p*h"
    colours = {"creeps": CREEPS, "stable": STABLE}
    for k, (label, z, Z, verdict) in enumerate(marks):
        axes.scatter([z], [Z], marker=markers[k % len(markers)], color=colours.get(verdict.split(",")[0], NO_BREAKAWAY),
                     edgecolors="black", zorder=3, gid="point", label=f"{printable(label)}: {verdict}")
    for label, z, verdict in unplaced:
        where = f"ζ = {z:.3g}" if np.isfinite(z) else "ζ undefined"
        text = f"{printable(label)}: {verdict}, no creep index ({where})"
        if np.isfinite(z) and 0 < z < 1:  # at its damping ratio, along the bottom of the axes
            axes.scatter([z], [0.04], marker="X", s=70, color=NO_BREAKAWAY, edgecolors="black", zorder=3,
                         transform=axes.get_xaxis_transform(), clip_on=False, gid="no-breakaway", label=text)
        else:  # off the diagram: named in the legend
            axes.scatter([], [], marker="X", s=70, color=NO_BREAKAWAY, edgecolors="black", gid="no-breakaway",
                         label=text + ", off the diagram")
    axes.set_ylim(bottom, top)
    axes.set_xlim(low, high)
    axes.set_xscale("log")
    axes.set_yscale("log")
    _readable_log_ticks(axes, low, high, "x")
    _readable_log_ticks(axes, bottom, top, "y")
    axes.set_xlabel("damping ratio ζ [-]")
    axes.set_ylabel("creep index Z, threshold Z₀ [-]")
    title = "Critical line (Fig. 8)"
    judged = f", judged at {design.fidelity} fidelity" if design is not None and design.fidelity != "linear" else ""
    axes.set_title(title + (f": {_design_title(design.loaded.spec.name)}{judged}" if design is not None else ""))
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0.0)
    return _save(figure, path, own)


def _spec_value(spec: Any, point: str, parameter: Any) -> float | None:
    """The spec's own value of a swept ``parameter`` at ``point``, SI as the spec writes it
    (None for the oil temperature, which the solver does not hold)."""
    if parameter.transform is not None or parameter.path == "temperature":
        return None
    index = [p.name for p in spec.operating_points].index(point)
    given = parameter.value_in(spec.point_inputs(index))
    value = np.ravel(np.asarray(np.nan if given is None else given, dtype=float))
    if value.size != 1 or not np.isfinite(value[0]):
        return None
    return float(value[0])


def _mark_spec_value(axes: Any, sweep: Sweep, axis: Any) -> None:
    """A vertical line at the spec's own value of the swept field, labelled with it."""
    value = _spec_value(sweep.spec, sweep.point, axis.parameter)
    if value is not None:
        axes.axvline(float(_shown(axis, value)), color=PALETTE["black"], linestyle=":", linewidth=1.2,
                     gid="spec-value", label=typographic_unit(f"the spec's value: {axis_value_text(axis, value)}"))


#: The marker of each of the spec's other operating points on a sweep's plot carries this gid.
OTHER_POINT_GID = "other-point"


def _other_points(sweep: Sweep) -> list[tuple[str, int, list[float]]]:
    """The spec's operating points other than the swept one, each with its index and its own
    values of the swept fields (SI); a point without one (the oil temperature) is left out."""
    found = []
    for k, point in enumerate(sweep.spec.operating_points):
        if point.name == sweep.point:
            continue
        values = [_spec_value(sweep.spec, point.name, axis.parameter) for axis in sweep.axes]
        if all(value is not None for value in values):
            found.append((point.name, k, [float(value) for value in values if value is not None]))
    return found


def _mark_other_points(axes: Any, sweep: Sweep, y_of: Any) -> None:
    """Each other operating point of the spec (:func:`_other_points`) at its own value(s) of the
    swept field(s) (and ``y_of(index)`` on a 1-D sweep: its own creep index), named in the legend;
    one outside the swept range is named there alone, as outside it."""
    from hydrocreep.specfile.safe_text import printable

    markers = "Ds^v<>ph"
    for number, (name, k, values) in enumerate(_other_points(sweep)):
        shown = [float(_shown(axis, value)) for axis, value in zip(sweep.axes, values)]
        inside = all(min(_shown(axis, axis.values)) <= v <= max(_shown(axis, axis.values)) for axis, v in zip(sweep.axes, shown))
        where = ", ".join(axis_value_text(axis, value) for axis, value in zip(sweep.axes, values))
        label = typographic_unit(f"point {printable(name)!r}: {where}" + ("" if inside else ", outside the sweep"))
        xs: list[float] = []
        ys: list[float] = []
        if inside:
            xs, ys = [shown[0]], [shown[1] if len(shown) == 2 else y_of(k)]
        axes.scatter(xs, ys, marker=markers[number % len(markers)], s=60,
                     color=PALETTE["bluish green"], edgecolors="black", zorder=5, gid=OTHER_POINT_GID, label=label)


#: The artist of each place a 1-D sweep's margin crosses the gate carries this gid.
GATE_BOUNDARY_GID = "gate-boundary"


def _mark_gate_boundaries(axes: Any, sweep: Sweep) -> None:
    """A vertical line where the sweep's gate changes (located by
    :func:`hydrocreep.report.sweep.gate_boundaries`: the margin's gate, the breakaway margin's,
    the start-up), labelled with the side that passes: ``passes the gate above load_flow =
    34.2 L/min``, the value a designer sizes with; none for a gate of 1 or less bounded by the
    margin alone (the creep boundary, drawn already), nor where it was not located."""
    from hydrocreep.report.sweep import gate_boundaries

    axis = sweep.axes[0]
    for boundary in gate_boundaries(sweep):
        if boundary.bracket is None:
            axes.axvline(float(_shown(axis, boundary.value)), color=GATE, linestyle=(0, (1, 1)), linewidth=1.6,
                         gid=GATE_BOUNDARY_GID, label=typographic_unit(gate_boundary_text(axis, boundary)))


def located_intervals(x: Any, flags: Any, boundaries: Any) -> list[tuple[float, float]]:
    """The spans of ``x`` where ``flags`` hold, each ended at the located boundary between its
    last flagged value and the next one (not at a grid value); the grid's ends where the span
    reaches them, the midpoint where no boundary was located between two values.

    Parameters
    ----------
    x
        the grid's values, SI, in order (ascending or descending)
    flags
        whether each value is in a span (bool)
    boundaries
        the located boundaries, SI

    Returns
    -------
    spans : list[tuple[float, float]]
        list of (start, end), SI
    """
    x, flags = np.asarray(x, dtype=float), np.asarray(flags, dtype=bool)
    located = np.sort(np.asarray(list(boundaries), dtype=float))
    ascending = x[-1] >= x[0]

    def between(a: float, b: float) -> float:
        low, high = min(a, b), max(a, b)
        inside = located[(located >= low) & (located <= high)]
        return float(inside[0]) if inside.size else (a + b) / 2

    spans = []
    k = 0
    while k < x.size:
        if not flags[k]:
            k += 1
            continue
        end = k
        while end + 1 < x.size and flags[end + 1]:
            end += 1
        start_at = float(x[k]) if k == 0 else between(x[k - 1], x[k])
        end_at = float(x[end]) if end == x.size - 1 else between(x[end], x[end + 1])
        spans.append((start_at, end_at) if ascending else (end_at, start_at))
        k = end + 1
    return spans


def plot_sweep(sweep: Sweep, path: Path | None = None, ax: Any = None) -> Any:
    """Z and Z0 against the swept parameter (1-D sweep), and the gate Z = min_margin * Z0; each
    boundary is a vertical line at its located value, the creeping spans shaded up to it, the
    spec's own value marked; labels above the plot so that they cross no curve.

    Parameters
    ----------
    sweep
        Sweep, a 1-D sweep
    path
        the file to save it to, or None
    ax
        matplotlib Axes to draw on, or None (a figure of its own)

    Returns
    -------
    figure : Any
        matplotlib.figure.Figure
    """
    from hydrocreep.report.boundaries import boundary_text

    axis = sweep.axes[0]
    x = _shown(axis, axis.values)
    gate = float(sweep.spec.gate.min_margin)
    figure, axes, own = _figure(ax, (7.5, 5.2))
    axes.plot(x, sweep.assessment.creep_index, color=STABLE, label="creep index Z")
    axes.plot(x, sweep.assessment.creep_threshold, color=PALETTE["black"], label="threshold Z₀(ζ)", linestyle="--")
    axes.plot(x, gate * np.asarray(sweep.assessment.creep_threshold), color=GATE, linestyle="-.", gid=GATE_GID,
              label=f"gate Z = {gate:g} Z₀ (min_margin)")
    boundaries = sweep.boundaries()
    for boundary in boundaries:
        at = float(_shown(axis, boundary.value))
        axes.axvline(at, color=CREEPS, alpha=0.7, label=typographic_unit(boundary_text(boundary)))
    creeping = np.ravel(sweep.verdict_code) == VERDICTS.index(Verdict.CREEPS)   # the gating fidelity's
    spans = located_intervals(x, creeping, [_shown(axis, b.value) for b in boundaries])
    for number, (start, end) in enumerate(spans):
        axes.axvspan(start, end, color=CREEPS, alpha=0.1, gid="creeps", label="creeps" if number == 0 else None)
    _mark_spec_value(axes, sweep, axis)
    _mark_gate_boundaries(axes, sweep)
    _mark_other_points(axes, sweep, lambda k: _own_creep_index(sweep, k))
    if axis.log:
        axes.set_xscale("log")
        _log_data_ticks(axes, "x", x)
    axes.set_yscale("log")
    _log_data_ticks(axes, "y", sweep.assessment.creep_index, gate * np.asarray(sweep.assessment.creep_threshold),
                    sweep.assessment.creep_threshold)
    axes.set_xlabel(_swept_label(axis))
    axes.set_ylabel("creep index Z, threshold Z₀ [-]")
    axes.set_title(f"{_design_title(sweep.spec.name, sweep.point)}\n{_fixed_values_text(sweep)}", fontsize=10)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    return _save(figure, path, own)


def _own_creep_index(sweep: Sweep, index: int) -> float:
    """The creep index Z of the spec's ``index``-th point at its own inputs (Eq. 33)."""
    from hydrocreep.model.assessment import assess_points

    return float(np.ravel(assess_points(*sweep.spec.point_inputs(index)).creep_index)[0])


#: The fill of each verdict on a creep map (drawn at :data:`MAP_ALPHA`).
MAP_COLOURS = {"stable": PALETTE["sky blue"], "creeps": PALETTE["vermillion"],
               "no-breakaway": PALETTE["reddish purple"], "unstable": PALETTE["black"],
               "invalid-friction": PALETTE["yellow"]}
MAP_ALPHA = 0.45


#: The margins Z/Z0 a creep map draws contours of (besides 1 and the gate), where the map reaches them.
MARGIN_LEVELS = (0.25, 0.5, 0.8, 1.2, 1.5, 2.0, 3.0, 5.0)
#: The contours of :data:`MARGIN_LEVELS` carry this gid.
MARGIN_GID = "margin-contours"


def _margin_contours(axes: Any, X: Any, Y: Any, log_margin: Any, gate: float) -> None:
    """Thin grey contours of the margin Z/Z0 at :data:`MARGIN_LEVELS` within the map's range
    (not at 1 or the gate, drawn apart), each labelled with its margin on the line: how far a
    design is from the line, and which way is safer."""
    low, high = np.nanmin(log_margin), np.nanmax(log_margin)
    levels = [float(np.log(v)) for v in MARGIN_LEVELS if low < np.log(v) < high and not np.isclose(v, gate)]
    if not levels:
        return
    contours = axes.contour(X, Y, log_margin, levels=levels, colors="#808080", linewidths=0.7, linestyles="-")
    contours.set_gid(MARGIN_GID)
    axes.clabel(contours, fmt=lambda level: f"{np.exp(level):.3g}", fontsize=7, inline=True)


def plot_creep_map(sweep: Sweep, path: Path | None = None, ax: Any = None) -> Any:
    """A 2-D sweep: which points creep, with the margin Z/Z0 = 1 contour and the gate's
    Z/Z0 = min_margin; the axes carry the fields' names, symbols and units, the title the
    values held fixed, a cross the spec's own values.

    Parameters
    ----------
    sweep
        Sweep, a 2-D sweep
    path
        the file to save it to, or None
    ax
        matplotlib Axes to draw on, or None (a figure of its own)

    Returns
    -------
    figure : Any
        matplotlib.figure.Figure
    """
    first, second = sweep.axes
    X, Y = np.meshgrid(_shown(first, first.values), _shown(second, second.values), indexing="ij")
    codes = sweep.verdict_code.astype(float)   # the gating fidelity's verdicts; the contours are Z/Z0
    figure, axes, own = _figure(ax, (7.5, 5))
    from matplotlib.colors import ListedColormap

    cmap = ListedColormap([MAP_COLOURS[v.value] for v in VERDICTS])
    axes.pcolormesh(X, Y, codes, cmap=cmap, vmin=-0.5, vmax=len(VERDICTS) - 0.5, shading="auto", alpha=MAP_ALPHA)
    gate = float(sweep.spec.gate.min_margin)
    with np.errstate(divide="ignore", invalid="ignore"):
        log_margin = np.log(sweep.assessment.margin)
    drawn_gate = False
    if np.isfinite(log_margin).sum() > 3:
        finite = np.where(np.isfinite(log_margin), log_margin, np.nan)
        _margin_contours(axes, X, Y, finite, gate)
        axes.contour(X, Y, finite, levels=[0.0], colors=PALETTE["black"], linewidths=1.2)
        if gate != 1.0:
            contour = axes.contour(X, Y, finite, levels=[np.log(gate)], colors=GATE, linewidths=1.4,
                                   linestyles="--")
            contour.set_gid(GATE_GID)
            contour.set_label(f"gate Z/Z₀ = {gate:g} (min_margin)")
            drawn_gate = True
    present = sorted({int(c) for c in np.unique(sweep.verdict_code)})
    plt = _pyplot()
    handles = [plt.Rectangle((0, 0), 1, 1, color=MAP_COLOURS[VERDICTS[c].value], alpha=MAP_ALPHA) for c in present]
    labels = [VERDICTS[c].value for c in present]
    handles.append(plt.Line2D([0], [0], color=PALETTE["black"]))
    labels.append("margin Z/Z₀ = 1")
    if any(artist.get_gid() == MARGIN_GID for artist in axes.collections):
        handles.append(plt.Line2D([0], [0], color="#808080", linewidth=0.7))
        labels.append("margin Z/Z₀ (as labelled)")
    if drawn_gate:
        handles.append(plt.Line2D([0], [0], color=GATE, linestyle="--"))
        labels.append(f"gate Z/Z₀ = {gate:g} (min_margin)")
    at_x, at_y = (_spec_value(sweep.spec, sweep.point, a.parameter) for a in (first, second))
    if at_x is not None and at_y is not None:
        handles.append(axes.scatter([float(_shown(first, at_x))], [float(_shown(second, at_y))],
                                    marker="P", s=90, color=PALETTE["black"], zorder=4, gid="spec-value"))
        labels.append(typographic_unit(f"the spec: {axis_value_text(first, at_x)}, {axis_value_text(second, at_y)}"))
    _mark_other_points(axes, sweep, None)
    others = [artist for artist in axes.collections if artist.get_gid() == OTHER_POINT_GID]
    handles += others
    labels += [artist.get_label() for artist in others]
    axes.legend(handles, labels, fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    if first.log:
        axes.set_xscale("log")
        _log_data_ticks(axes, "x", _shown(first, first.values))
    if second.log:
        axes.set_yscale("log")
        _log_data_ticks(axes, "y", _shown(second, second.values))
    axes.set_xlabel(_swept_label(first))
    axes.set_ylabel(_swept_label(second))
    axes.set_title(f"{_design_title(sweep.spec.name, sweep.point)}\n{_fixed_values_text(sweep)}", fontsize=10)
    return _save(figure, path, own)


#: A legend beside its panel, right of the axes: never over a curve or a stop marker.
_BESIDE: dict[str, Any] = {"fontsize": 8, "loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0.0}

#: The phases of a simulation shaded on its speed panel: (state, colour, label).
_PHASES = (("stick", CREEPS, "stuck"), ("clamp", PALETTE["bluish green"], "clamped (P_B held at tank pressure)"),
           ("cavity", PALETTE["sky blue"], "cavity (P_B at tank pressure, the void refilling)"))


def plot_simulation(run: Any, design: str, path: Path | None, comparison: Any = None) -> Any:
    """Speed [rpm] and load pressure [MPa] against time, the stuck, clamped and cavity
    intervals shaded, each stop marked; with a ``comparison`` (``simulate --compare``) the measured run beside
    it on each panel (each with its legend), the speed residual below and the RMS and peak
    errors written on the figure.

    Parameters
    ----------
    run
        SimulationRun, the simulation (SI)
    design
        the design's name, for the title
    path
        the file to save it to, or None
    comparison
        RunComparison with a measured run, or None

    Returns
    -------
    figure : Any
        matplotlib.figure.Figure
    """
    from hydrocreep.report.display import megapascal, rpm, significant

    plt = _pyplot()
    rows = 3 if comparison is not None else 2
    figure, panels = plt.subplots(rows, 1, figsize=(9.5, 2.75 * rows + (0.4 if comparison is not None else 0)),
                                  sharex=True)
    top, bottom = panels[0], panels[1]
    t_ms = run.time * 1000.0
    top.plot(t_ms, rpm(run.speed), color=SIMULATED, label="simulated")
    bottom.plot(t_ms, run.pressure / 1e6, color=SIMULATED, label="simulated")
    if comparison is not None:
        measured = comparison.run
        top.plot(measured.time * 1000.0, rpm(measured.speed), color=MEASURED, linewidth=0.6, zorder=3,
                 label="measured")
        if measured.load_pressure is not None:
            bottom.plot(measured.time * 1000.0, measured.load_pressure / 1e6, color=MEASURED, linewidth=0.6,
                        zorder=3, label="measured")
        panels[2].plot(measured.time * 1000.0, rpm(measured.speed - comparison.simulated_speed), color=CREEPS,
                       label="measured − simulated")
        panels[2].axhline(0.0, color=PALETTE["black"], linewidth=0.8)
        panels[2].set_ylabel("speed error [rpm]")
        panels[2].grid(True, alpha=0.3)
        panels[2].legend(**_BESIDE)
        errors = (f"speed error: RMS {significant(rpm(comparison.rms_speed))} rpm, "
                  f"peak {significant(rpm(comparison.peak_speed_error))} rpm")
        if np.isfinite(comparison.rms_load_pressure):
            errors += f"; load-pressure error: RMS {significant(megapascal(comparison.rms_load_pressure))} MPa"
        figure.text(0.5, 0.005, errors, ha="center", va="bottom", fontsize=8, gid="errors")
    top.axhline(rpm(run.summary.steady_speed), color="gray", linestyle=":", label="steady speed ω₀")
    for state, colour, label in _PHASES:
        inside = run.state == state
        if inside.any():
            for panel in (top, bottom):
                panel.fill_between(t_ms, 0, 1, where=inside, transform=panel.get_xaxis_transform(), color=colour,
                                   alpha=0.15, gid=state, label=label if panel is top else None)
    stopped = [t for t in run.trace.stop_times if t <= run.summary.duration]
    if stopped:   # each stop the engine found, at its instant (the stuck shading follows it)
        top.plot(np.array(stopped) * 1000.0, np.zeros(len(stopped)), linestyle="none", marker="v", color=CREEPS,
                 zorder=4, gid="stop", label="stop")
    for k, (time, flow, _, stops, over) in enumerate(run.summary.load_changes):
        top.axvline(time * 1000.0, color=PALETTE["black"], linestyle="--", linewidth=0.8,
                    label="load change" if k == 0 else None, gid="load-step")
        if over > 0:   # a ramp: its span shaded up to its end
            top.axvspan(time * 1000.0, (time + over) * 1000.0, color=PALETTE["black"], alpha=0.08, gid="load-ramp")
        top.annotate(f"{flow * 60_000.0:.4g} L/min" + (f", {stops} stop(s)" if stops else ""), (time * 1000.0, 1.0),
                     xycoords=("data", "axes fraction"), fontsize=7, va="top", ha="left", color=PALETTE["black"])
    top.set_ylabel("speed ω [rpm]")
    top.set_title(f"{_design_title(design, run.point)}: {run.summary.model}, {run.summary.verdict}")
    top.grid(True, alpha=0.3)
    top.legend(**_BESIDE)
    bottom.axhline(0.0, color=PALETTE["black"], linewidth=0.8)
    panels[-1].set_xlabel("time from the steady state t [ms]" if run.summary.steady_start
                          else "time from the supply run's first sample t [ms]" if run.summary.supply is not None
                          else "time since breakaway t [ms]")
    bottom.set_ylabel(r"load pressure $P_\mathrm{B}$ [MPa]")
    bottom.grid(True, alpha=0.3)
    bottom.legend(**_BESIDE)
    return _save(figure, path)


def plot_fit(result: Any, runs: Any, design: str, path: Path | None) -> Any:
    """Each measured run's speed [rpm] against the fitted model's on its samples, a panel a run
    with its RMS error, the fitted values in the title (``hydrocreep fit --plot``).

    Parameters
    ----------
    result
        FitResult, the fit (SI)
    runs
        the measured runs
    design
        the design's name, for the title
    path
        the file to save it to, or None

    Returns
    -------
    figure : Any
        matplotlib.figure.Figure
    """
    from hydrocreep.report.display import rpm, significant
    from hydrocreep.specfile.safe_text import printable

    plt = _pyplot()
    figure, panels = plt.subplots(len(runs), 1, figsize=(9.5, 1.2 + 2.6 * len(runs)), squeeze=False)
    for axes, run, model, (file, point, rms) in zip(panels[:, 0], runs, result.model_speeds, result.runs):
        t_ms = run.time * 1000.0
        axes.plot(t_ms, rpm(run.speed), color=MEASURED, linewidth=0.6, gid="measured", label="measured")
        axes.plot(t_ms, rpm(model), color=SIMULATED, linestyle="--", gid="fitted", label="fitted model")
        axes.set_title(f"{printable(file)}, point {printable(point)!r}: RMS speed error {significant(rpm(rms))} rpm",
                       fontsize=9)
        axes.set_ylabel("speed ω [rpm]")
        axes.set_xlabel("time since breakaway t [ms]")
        axes.grid(True, alpha=0.3)
        axes.legend(**_BESIDE)
    fitted = ", ".join(f"{printable(name)} = {value:.4g}" for name, value in zip(result.parameters, result.values))
    figure.suptitle(f"{_design_title(design)}: fitted {fitted} (SI)", fontsize=10)
    return _save(figure, path)


def plot_rating(rating: Rating, design: str, path: Path | None) -> Any:
    """omega_L and Q_BL (worst over the pressure range) against swash angle, with the plate's
    two worst values marked where they occur, in the unit system in force. Shaded: the angles
    at which even the highest rated pressure cannot break the rotor away (from the dense
    breakaway curve, not the rows).

    Parameters
    ----------
    rating
        Rating, the nameplate (SI)
    design
        the design's name, for the title
    path
        the file to save it to, or None

    Returns
    -------
    figure : Any
        matplotlib.figure.Figure
    """
    from hydrocreep.report.display import degrees, significant
    from hydrocreep.report.unit_systems import convert, unit_of

    def rpm(speed: float) -> float:
        return convert(speed, "rad/s")

    def litres_per_minute(flow: float) -> float:
        return convert(flow, "m^3/s")

    plt = _pyplot()
    angles = np.array([degrees(row.swash_angle) for row in rating.rows])
    speed = np.array([rpm(row.lowest_stable_speed) for row in rating.rows])
    flow = np.array([litres_per_minute(row.lowest_stable_flow) for row in rating.rows])
    # the plate's worst values lie between rows: each curve runs through its star
    speed_angles, speed = _through(angles, speed, degrees(rating.speed_at[0]), rpm(rating.lowest_stable_speed))
    flow_angles, flow = _through(angles, flow, degrees(rating.flow_at[0]), litres_per_minute(rating.lowest_stable_flow))
    figure, left = plt.subplots(figsize=(7.5, 4.8))
    left.plot(speed_angles, speed, marker="o", markevery=[k for k, a in enumerate(speed_angles) if a in angles],
              color=PALETTE["blue"], label=r"lowest stable speed $\omega_\mathrm{L}$")
    left.set_xlabel("swash angle δ [°]")
    left.set_ylabel(rf"lowest stable speed $\omega_\mathrm{{L}}$ [{unit_of('rad/s')}]", color=PALETTE["blue"])
    right = left.twinx()
    right.plot(flow_angles, np.maximum(flow, 0.0), marker="s",
               markevery=[k for k, a in enumerate(flow_angles) if a in angles], color=PALETTE["orange"],
               label=r"lowest stable flow $Q_\mathrm{BL}$")
    right.set_ylabel(rf"lowest stable flow $Q_\mathrm{{BL}}$ [{unit_of('m^3/s')}]", color=PALETTE["orange"])
    if np.isfinite(rating.lowest_stable_speed):
        left.scatter([degrees(rating.speed_at[0])], [rpm(rating.lowest_stable_speed)], marker="*", s=160,
                     color=PALETTE["blue"], edgecolors="black", zorder=4,
                     label=f"plate: {significant(rpm(rating.lowest_stable_speed))} {unit_of('rad/s')}")
    if np.isfinite(rating.lowest_stable_flow):
        right.scatter([degrees(rating.flow_at[0])], [max(litres_per_minute(rating.lowest_stable_flow), 0.0)],
                      marker="*", s=160, color=PALETTE["orange"], edgecolors="black", zorder=4,
                      label=f"plate: {significant(litres_per_minute(rating.lowest_stable_flow))} {unit_of('m^3/s')}")
    dense, needed = rating.breakaway_curve
    P_max = rating.supply_pressure_range[1]
    never = needed >= P_max
    if never.any():
        left.fill_between(np.degrees(dense), 0, 1, where=never, transform=left.get_xaxis_transform(),
                          color=NO_BREAKAWAY, alpha=0.15, label="no breakaway in the pressure range")
    handles = [*left.get_lines(), *right.get_lines(), *left.collections, *right.collections]
    left.legend(handles, [h.get_label() for h in handles], fontsize=8, loc="upper center",
                bbox_to_anchor=(0.5, -0.14), ncol=2)
    P = [convert(value, "Pa") for value in rating.supply_pressure_range]
    pressures = (f"{P[0]:.4g} {unit_of('Pa')}" if P[0] == P[1] else f"{P[0]:.4g}–{P[1]:.4g} {unit_of('Pa')}")
    left.set_title(f"{_design_title(design)}: rating over {pressures}")
    left.grid(True, alpha=0.3)
    return _save(figure, path)


def _through(x: Any, y: Any, at: float, value: float) -> tuple[Any, Any]:
    """The curve ``(x, y)`` with the point ``(at, value)`` inserted in order of ``x`` (where
    both are finite and ``at`` is not one of ``x``): a worst value found between the rows drawn
    on its curve, not off it."""
    if not (np.isfinite(at) and np.isfinite(value)) or np.any(np.isclose(x, at, rtol=0, atol=1e-12)):
        return x, y
    order = np.argsort(np.append(x, at), kind="stable")
    return np.append(x, at)[order], np.append(y, value)[order]


def plot_sensitivity(study: Any, path: Path | None) -> Any:
    """A tornado of the Sobol' indices per operating point: total (the bar) and first-order (the
    inner bar) index of each tolerance, largest first, with the bootstrap 95 % intervals.

    Parameters
    ----------
    study
        UncertaintyStudy, run with ``sensitivity=True``
    path
        the file to save it to, or None

    Returns
    -------
    figure : Any
        matplotlib.figure.Figure
    """
    plt = _pyplot()
    points = [p for p in study.points if p.sensitivity]
    if not points:
        from hydrocreep.errors import InputError

        raise InputError("no point has Sobol' indices to plot: every draw has the same verdict and margin")
    figure, axes = plt.subplots(1, max(len(points), 1), figsize=(4.2 * max(len(points), 1) + 1.5, 0.5 * max(
        (len(p.sensitivity) for p in points), default=1) + 1.8), squeeze=False)
    for ax, point in zip(axes[0], points):
        ranked = point.sensitivity[::-1]  # largest at the top
        names = [s.parameter for s in ranked]
        rows = np.arange(len(ranked))
        ax.barh(rows, [s.total for s in ranked], xerr=[s.total_confidence for s in ranked], color=PALETTE["blue"],
                alpha=0.45, label="total index S_T")
        ax.barh(rows, [s.first_order for s in ranked], height=0.4, xerr=[s.first_order_confidence for s in ranked],
                color=PALETTE["blue"], label="first-order index S_1")
        ax.set_yticks(rows, names, fontsize=8)
        ax.set_xlim(0, 1.05)
        ax.set_xlabel(f"share of the variance of the {point.sensitivity_of} [-]")
        ax.set_title(f"{point.point}: P(creep) = {100 * point.creep_probability:.3g} %", fontsize=9)
        ax.grid(True, axis="x", alpha=0.3)
    axes[0][0].legend(fontsize=8, loc="lower right")
    figure.suptitle(f"{_design_title(study.spec.name)}: which tolerance matters")
    return _save(figure, path)


def plot_probability_curve(curve: Any, design: str, path: Path | None, spec: Any = None) -> Any:
    """The creep probability against the field's value with its 95 % interval as a band, the
    gate's probability (``gate.max_creep_probability`` of ``spec``, when it sets one) as a
    line, and where the nominal design creeps (its margin below 1) shaded up to the located
    boundary (a sweep of the nominal ``spec`` over the same values locates it, as ``sweep``
    reports it), not to the nearest value of the curve.

    Parameters
    ----------
    curve
        ProbabilityCurve, the curve (SI)
    design
        the design's name, for the title
    path
        the file to save it to, or None
    spec
        the spec, for its gate and the nominal sweep, or None

    Returns
    -------
    figure : Any
        matplotlib.figure.Figure
    """
    from hydrocreep.model.parameters import BY_PATH

    plt = _pyplot()
    field = BY_PATH[curve.parameter]
    x = np.asarray(field.shown(curve.values), dtype=float)
    p = np.array([s.creep_probability for s in curve.studies]) * 100
    low = np.array([s.creep_probability_interval[0] for s in curve.studies]) * 100
    high = np.array([s.creep_probability_interval[1] for s in curve.studies]) * 100
    nominal = np.array([s.nominal_margin for s in curve.studies])
    figure, ax = plt.subplots(figsize=(7.5, 4.8))
    ax.fill_between(x, low, high, color=CREEPS, alpha=0.2, label="95 % interval")
    ax.plot(x, p, marker="o", color=CREEPS, label="P(creep) of the units built")
    gate = spec.gate.max_creep_probability if spec is not None else None
    if gate is not None:
        ax.axhline(100 * gate, color=GATE, linestyle="--", gid=GATE_GID,
                   label=f"gate: at most {100 * gate:g} % (max_creep_probability)")
    creeps = nominal < 1.0
    if creeps.any():
        located = [float(field.shown(value)) for value in curve.boundaries]
        for number, (start, end) in enumerate(located_intervals(x, creeps, located)):
            ax.axvspan(start, end, color="gray", alpha=0.15, gid="nominal-creeps",
                       label="the nominal design creeps (Z/Z₀ < 1)" if number == 0 else None)
    ax.set_xlabel(axis_label(curve.parameter))
    ax.set_ylabel("units that creep [%]")
    ax.set_ylim(0, 100)
    ax.set_title(f"{_design_title(design, curve.point)}: creep probability, {curve.samples:,} units a value",
                 fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    return _save(figure, path)
