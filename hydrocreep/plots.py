"""Plots (optional: ``pip install 'hydrocreep[plot]'`` for matplotlib).

- :func:`plot_critical_line`: the zeta-Z0 diagram of Fig. 8 with the creep zone shaded and a
  design's operating points marked;
- :func:`plot_sweep`: Z and Z0 against a swept parameter, the creep boundary marked;
- :func:`plot_creep_map`: a 2-D sweep as a map of creep / no creep;
- :func:`plot_rating`: the nameplate's omega_L and Q_BL against swash angle.

Axes carry units, titles name the design; files are PNG, SVG or PDF by their suffix.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hydrocreep.errors import HydrocreepError

if TYPE_CHECKING:
    from hydrocreep.rating import Rating
    from hydrocreep.sweep import Sweep

__all__ = ["PlotUnavailable", "require_matplotlib", "plot_critical_line", "plot_sweep", "plot_creep_map",
           "plot_rating", "plot_simulation", "plot_sensitivity", "plot_probability_curve"]

SUFFIXES = (".png", ".svg", ".pdf")
INSTALL_HINT = "pip install 'hydrocreep[plot]'"


class PlotUnavailable(HydrocreepError, RuntimeError):
    """Plotting was asked for but cannot be done: no matplotlib, or an unknown file type."""


def require_matplotlib(path: Path) -> None:
    """Raise :class:`PlotUnavailable` with a message for the user unless ``path`` can be plotted."""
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


def _save(figure: Any, path: Path) -> None:
    """Save through a temporary file beside ``path``, renamed into place when complete."""
    from hydrocreep.outputs import atomic_path

    figure.tight_layout()
    try:
        with atomic_path(path) as temporary:
            figure.savefig(temporary, dpi=150, format=Path(path).suffix.lower().lstrip("."), bbox_inches="tight")
    finally:
        _pyplot().close(figure)


def _fixed_values_text(sweep: Sweep) -> str:
    """The operating point's values that a sweep holds fixed, for a title."""
    from hydrocreep.report.display import degrees, litres_per_minute, megapascal, significant

    index = [p.name for p in sweep.spec.operating_points].index(sweep.point)
    point = sweep.spec.operating_points[index]
    swept = {axis.parameter.field for axis in sweep.axes}
    shown = [(field, text) for field, text in (
        ("swash_angle", f"δ = {significant(degrees(point.swash_angle))} deg"),
        ("supply_pressure", f"P_A = {significant(megapascal(point.supply_pressure))} MPa"),
        ("load_flow", f"Q_B = {significant(litres_per_minute(float(np.asarray(sweep.spec.operating_conditions().load_flow)[index])))} L/min"),
    ) if field not in swept]
    return ", ".join(text for _, text in shown)


def _design_title(name: str, point: str | None = None) -> str:
    from hydrocreep.report.safe_text import printable

    return printable(name) + (f", point {printable(point)!r}" if point is not None else "")


def plot_critical_line(path: Path, design: Any = None, zeta_min: float = 1e-3, zeta_max: float = 0.99) -> None:
    """Z0(zeta) with the creep zone (Z < Z0) shaded and, with a judged ``design``, its points.

    The axes span the curve over ``[zeta_min, zeta_max]`` (widened to hold the points) but no
    more, so that a point's distance to the curve can be seen; the legend stands outside.
    """
    from hydrocreep.creep import creep_threshold

    marks = []
    if design is not None:
        a = design.assessment
        for k, point in enumerate(design.loaded.spec.operating_points):
            point_zeta, Z = float(a.damping_ratio[k]), float(a.creep_index[k])
            if np.isfinite(Z) and 0 < point_zeta < 1 and Z > 0:
                marks.append((point.name, point_zeta, Z, a.verdict(k).value == "creeps"))
    if marks:  # around the design's points, so that their distance to the line shows
        damping = [z for _, z, _, _ in marks]
        low, high = min(damping) / 4, min(max(damping) * 4, 0.999)
        at_points = [float(creep_threshold(z)) for z in damping] + [Z for _, _, Z, _ in marks]
        bottom, top = min(at_points) / 2.5, max(at_points) * 2.5
    else:
        low, high = zeta_min, zeta_max
    zeta = np.geomspace(low, high, 400)
    threshold = creep_threshold(zeta)
    if not marks:
        values = [float(v) for v in threshold if v > 0]
        bottom, top = max(min(values) / 3, max(values) * 1e-4), max(values) * 3
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(8, 4.5))
    axes.plot(zeta, threshold, color="black", label="critical line Z₀(ζ)")
    axes.fill_between(zeta, bottom, np.clip(threshold, bottom, top), color="tab:red", alpha=0.15,
                      label="creep zone (Z < Z₀)")
    markers = "ovs^D<>p*h"
    from hydrocreep.report.safe_text import printable

    for k, (label, z, Z, creeps) in enumerate(marks):
        axes.scatter([z], [Z], marker=markers[k % len(markers)], color="tab:red" if creeps else "tab:green",
                     edgecolors="black", zorder=3, label=f"{printable(label)}: {'creeps' if creeps else 'stable'}")
    axes.set_ylim(bottom, top)
    axes.set_xlim(low, high)
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("damping ratio ζ [-]")
    axes.set_ylabel("creep index Z, threshold Z₀ [-]")
    title = "Critical line (Fig. 8)"
    axes.set_title(title + (f": {_design_title(design.loaded.spec.name)}" if design is not None else ""))
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0.0)
    _save(figure, path)


def plot_sweep(sweep: Sweep, path: Path) -> None:
    """Z and Z0 against the swept parameter (1-D sweep); each boundary is a vertical line,
    labelled above the plot so that the label crosses no curve."""
    from hydrocreep.report.sweep import boundary_text

    plt = _pyplot()
    axis = sweep.axes[0]
    x = axis.display_values()
    figure, axes = plt.subplots(figsize=(7.5, 4.8))
    axes.plot(x, sweep.assessment.creep_index, label="creep index Z")
    axes.plot(x, sweep.assessment.creep_threshold, label="threshold Z₀(ζ)", linestyle="--")
    for boundary in sweep.boundaries():
        at = float(axis.to_display(boundary.value))
        axes.axvline(at, color="tab:red", alpha=0.6, label=boundary_text(boundary))
    creeping = np.array([v.value == "creeps" for v in np.ravel(sweep.assessment.verdicts())])
    if creeping.any():
        axes.fill_between(x, 0, 1, where=creeping, transform=axes.get_xaxis_transform(), color="tab:red",
                          alpha=0.1, label="creeps")
    if axis.log:
        axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel(axis.label())
    axes.set_ylabel("Z, Z₀ [-]")
    axes.set_title(f"{_design_title(sweep.spec.name, sweep.point)}\n{_fixed_values_text(sweep)}", fontsize=10)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    _save(figure, path)


def plot_creep_map(sweep: Sweep, path: Path) -> None:
    """A 2-D sweep: which points creep, with the margin Z/Z0 = 1 contour; the axes carry the
    fields' units, the title the values held fixed."""
    plt = _pyplot()
    first, second = sweep.axes
    X, Y = np.meshgrid(first.display_values(), second.display_values(), indexing="ij")
    codes = sweep.assessment.verdict_code.astype(float)
    figure, axes = plt.subplots(figsize=(7.5, 5))
    from matplotlib.colors import ListedColormap

    from hydrocreep.assessment import VERDICTS

    colours = {"stable": "#b7e4c7", "creeps": "#f4a3a3", "no-breakaway": "#d7c8f0", "unstable": "#555555",
               "invalid-friction": "#ffe08a"}
    cmap = ListedColormap([colours[v.value] for v in VERDICTS])
    axes.pcolormesh(X, Y, codes, cmap=cmap, vmin=-0.5, vmax=len(VERDICTS) - 0.5, shading="auto")
    with np.errstate(divide="ignore", invalid="ignore"):
        log_margin = np.log(sweep.assessment.margin)
    if np.isfinite(log_margin).sum() > 3:
        axes.contour(X, Y, np.where(np.isfinite(log_margin), log_margin, np.nan), levels=[0.0], colors="black",
                     linewidths=1.2)
    present = sorted({int(c) for c in np.unique(sweep.assessment.verdict_code)})
    handles = [plt.Rectangle((0, 0), 1, 1, color=colours[VERDICTS[c].value]) for c in present]
    labels = [VERDICTS[c].value for c in present]
    handles.append(plt.Line2D([0], [0], color="black"))
    labels.append("margin Z/Z₀ = 1")
    axes.legend(handles, labels, fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    if first.log:
        axes.set_xscale("log")
    if second.log:
        axes.set_yscale("log")
    axes.set_xlabel(first.label())
    axes.set_ylabel(second.label())
    axes.set_title(f"{_design_title(sweep.spec.name, sweep.point)}\n{_fixed_values_text(sweep)}", fontsize=10)
    _save(figure, path)


def plot_simulation(run: Any, design: str, path: Path, comparison: Any = None) -> None:
    """Speed [rpm] and load pressure [MPa] against time, stops marked; with a ``comparison``
    (``simulate --compare``) the measured run beside it and the speed residual below."""
    from hydrocreep.report.display import rpm

    plt = _pyplot()
    rows = 3 if comparison is not None else 2
    figure, panels = plt.subplots(rows, 1, figsize=(7, 2.75 * rows), sharex=True)
    top, bottom = panels[0], panels[1]
    t_ms = run.time * 1000.0
    top.plot(t_ms, rpm(run.speed), color="tab:blue", label="simulated")
    if comparison is not None:
        measured = comparison.run
        top.plot(measured.time * 1000.0, rpm(measured.speed), color="black", linewidth=0.6, zorder=3, label="measured")
        if measured.load_pressure is not None:
            bottom.plot(measured.time * 1000.0, measured.load_pressure / 1e6, color="black", linewidth=0.6,
                        zorder=3, label="measured")
        panels[2].plot(measured.time * 1000.0, rpm(measured.speed - comparison.simulated_speed), color="tab:red")
        panels[2].axhline(0.0, color="black", linewidth=0.8)
        panels[2].set_ylabel("measured − simulated [rpm]")
        panels[2].grid(True, alpha=0.3)
    top.axhline(rpm(run.summary.steady_speed), color="gray", linestyle=":", label="steady speed ω₀")
    stuck = run.state == "stick"
    if stuck.any():
        top.fill_between(t_ms, 0, 1, where=stuck, transform=top.get_xaxis_transform(), color="tab:red", alpha=0.15,
                         label="stuck")
    top.set_ylabel("speed [rpm]")
    top.set_title(f"{_design_title(design, run.point)}: {run.summary.model}, {run.summary.verdict}")
    top.grid(True, alpha=0.3)
    top.legend(fontsize=8, loc="lower right")
    bottom.plot(t_ms, run.pressure / 1e6, color="tab:orange")
    bottom.axhline(0.0, color="black", linewidth=0.8)
    panels[-1].set_xlabel("time since breakaway [ms]")
    bottom.set_ylabel("load pressure P_B [MPa]")
    bottom.grid(True, alpha=0.3)
    _save(figure, path)


def plot_rating(rating: Rating, design: str, path: Path) -> None:
    """omega_L and Q_BL (worst over the pressure range) against swash angle, with the plate's
    two worst values marked where they occur. Shaded: the angles at which even the highest
    rated pressure cannot break the rotor away (from the dense breakaway curve, not the rows)."""
    from hydrocreep.report.display import degrees, litres_per_minute, rpm, significant

    plt = _pyplot()
    angles = np.array([degrees(row.swash_angle) for row in rating.rows])
    speed = np.array([rpm(row.lowest_stable_speed) for row in rating.rows])
    flow = np.array([litres_per_minute(row.lowest_stable_flow) for row in rating.rows])
    figure, left = plt.subplots(figsize=(7.5, 4.8))
    left.plot(angles, speed, marker="o", color="tab:blue", label="lowest stable speed ω_L")
    left.set_xlabel("swash angle δ [deg]")
    left.set_ylabel("lowest stable speed ω_L [rpm]", color="tab:blue")
    right = left.twinx()
    right.plot(angles, np.maximum(flow, 0.0), marker="s", color="tab:orange", label="lowest stable flow Q_BL")
    right.set_ylabel("lowest stable flow Q_BL [L/min]", color="tab:orange")
    if np.isfinite(rating.lowest_stable_speed):
        left.scatter([degrees(rating.speed_at[0])], [rpm(rating.lowest_stable_speed)], marker="*", s=160,
                     color="tab:blue", edgecolors="black", zorder=4,
                     label=f"plate: {significant(rpm(rating.lowest_stable_speed))} rpm")
    if np.isfinite(rating.lowest_stable_flow):
        right.scatter([degrees(rating.flow_at[0])], [max(litres_per_minute(rating.lowest_stable_flow), 0.0)],
                      marker="*", s=160, color="tab:orange", edgecolors="black", zorder=4,
                      label=f"plate: {significant(litres_per_minute(rating.lowest_stable_flow))} L/min")
    dense, needed = rating.breakaway_curve
    P_max = rating.supply_pressure_range[1]
    never = needed >= P_max
    if never.any():
        left.fill_between(np.degrees(dense), 0, 1, where=never, transform=left.get_xaxis_transform(),
                          color="tab:purple", alpha=0.15, label="no breakaway in the pressure range")
    handles = [*left.get_lines(), *right.get_lines(), *left.collections, *right.collections]
    left.legend(handles, [h.get_label() for h in handles], fontsize=8, loc="upper center",
                bbox_to_anchor=(0.5, -0.14), ncol=2)
    P = rating.supply_pressure_range
    pressures = f"{P[0] / 1e6:g} MPa" if P[0] == P[1] else f"{P[0] / 1e6:g}–{P[1] / 1e6:g} MPa"
    left.set_title(f"{_design_title(design)}: rating over {pressures}")
    left.grid(True, alpha=0.3)
    _save(figure, path)


def plot_sensitivity(study: Any, path: Path) -> None:
    """A tornado of the Sobol' indices per operating point: total (the bar) and first-order (the
    inner bar) index of each tolerance, largest first, with the bootstrap 95 % intervals."""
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
        ax.barh(rows, [s.total for s in ranked], xerr=[s.total_confidence for s in ranked], color="tab:blue",
                alpha=0.45, label="total index S_T")
        ax.barh(rows, [s.first_order for s in ranked], height=0.4, xerr=[s.first_order_confidence for s in ranked],
                color="tab:blue", label="first-order index S_1")
        ax.set_yticks(rows, names, fontsize=8)
        ax.set_xlim(0, 1.05)
        ax.set_xlabel(f"share of the variance of the {point.sensitivity_of} [-]")
        ax.set_title(f"{point.point}: P(creep) = {100 * point.creep_probability:.3g} %", fontsize=9)
        ax.grid(True, axis="x", alpha=0.3)
    axes[0][0].legend(fontsize=8, loc="lower right")
    figure.suptitle(f"{_design_title(study.spec.name)}: which tolerance matters")
    _save(figure, path)


def plot_probability_curve(curve: Any, design: str, path: Path) -> None:
    """The creep probability against the field's value with its 95 % interval as a band, and
    the nominal design's verdict (creeps where its margin is below 1) along the bottom."""
    from hydrocreep.sweep import PARAMETERS

    plt = _pyplot()
    field = PARAMETERS[curve.parameter]
    unit = field.display_unit
    x = np.asarray(field.shown(curve.values), dtype=float)
    p = np.array([s.creep_probability for s in curve.studies]) * 100
    low = np.array([s.creep_probability_interval[0] for s in curve.studies]) * 100
    high = np.array([s.creep_probability_interval[1] for s in curve.studies]) * 100
    nominal = np.array([s.nominal_margin for s in curve.studies])
    figure, ax = plt.subplots(figsize=(7.5, 4.5))
    ax.fill_between(x, low, high, color="tab:red", alpha=0.2, label="95 % interval")
    ax.plot(x, p, marker="o", color="tab:red", label="P(creep) of the units built")
    creeps = nominal < 1.0
    if creeps.any():
        ax.fill_between(x, 0, 1, where=creeps, transform=ax.get_xaxis_transform(), color="tab:gray", alpha=0.12,
                        label="the nominal design creeps (Z/Z₀ < 1)")
    ax.set_xlabel(f"{curve.parameter} [{unit}]" if unit else curve.parameter)
    ax.set_ylabel("units that creep [%]")
    ax.set_ylim(0, 100)
    ax.set_title(f"{_design_title(design, curve.point)}: creep probability, {curve.samples:,} units a value", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    _save(figure, path)
