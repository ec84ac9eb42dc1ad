"""Plots (optional: ``pip install 'hydrocreep[plot]'`` for matplotlib).

- :func:`plot_critical_line`: the zeta-Z0 diagram of Fig. 8 with the creep zone shaded and a
  design's operating points marked;
- :func:`plot_sweep`: Z and Z0 against a swept parameter, the creep boundary marked;
- :func:`plot_creep_map`: a 2-D sweep as a map of creep / no creep;
- :func:`plot_rating`: the nameplate's omega_L and Q_BL against swash angle.

Axes carry units, titles name the design; files are PNG, SVG or PDF by their suffix.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hydrocreep.errors import HydrocreepError

if TYPE_CHECKING:
    from hydrocreep.rating import Rating
    from hydrocreep.sweep import Sweep

__all__ = ["PlotUnavailable", "require_matplotlib", "plot_critical_line", "plot_sweep", "plot_creep_map",
           "plot_rating", "plot_simulation"]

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
            figure.savefig(temporary, dpi=150, format=Path(path).suffix.lower().lstrip("."))
    finally:
        _pyplot().close(figure)


def plot_critical_line(
    zeta: np.ndarray, threshold: np.ndarray, path: Path, title: str = "Critical line (Fig. 8)",
    points: Sequence[tuple[str, float, float, bool]] = (),
) -> None:
    """Z0(zeta) with the creep zone (Z < Z0) shaded; ``points`` are ``(label, zeta, Z, creeps)``."""
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(7, 4.5))
    positive = threshold[threshold > 0]
    values = [*positive, *(Z for _, _, Z, _ in points if Z > 0)]
    bottom, top = min(values) / 5, max(values) * 5
    axes.plot(zeta, threshold, color="black", label="critical line Z₀(ζ)")
    axes.fill_between(zeta, bottom, np.maximum(threshold, bottom), color="tab:red", alpha=0.15,
                      label="creep zone (Z < Z₀)")
    markers = "ovs^D<>p*h"
    for k, (label, z, Z, creeps) in enumerate(points):
        axes.scatter([z], [Z], marker=markers[k % len(markers)], color="tab:red" if creeps else "tab:green",
                     edgecolors="black", zorder=3, label=f"{label}: {'creeps' if creeps else 'stable'}")
    axes.set_ylim(bottom, top)
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("damping ratio ζ [-]")
    axes.set_ylabel("creep index Z, threshold Z₀ [-]")
    axes.set_title(title)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(loc="upper right", fontsize=8)
    _save(figure, path)


def plot_sweep(sweep: Sweep, path: Path, title: str) -> None:
    """Z and Z0 against the swept parameter (1-D sweep), boundaries as vertical lines."""
    plt = _pyplot()
    axis = sweep.axes[0]
    x = axis.display_values()
    figure, axes = plt.subplots(figsize=(7, 4.5))
    axes.plot(x, sweep.assessment.creep_index, label="creep index Z")
    axes.plot(x, sweep.assessment.creep_threshold, label="threshold Z₀(ζ)", linestyle="--")
    for boundary in sweep.boundaries():
        axes.axvline(axis.to_display(boundary.value), color="tab:red", alpha=0.6)
        axes.annotate(boundary.text(), (axis.to_display(boundary.value), 0.98), xycoords=("data", "axes fraction"),
                      rotation=90, va="top", ha="right", fontsize=8)
    creeping = np.array([v.value == "creeps" for v in sweep.assessment.verdicts()])
    if creeping.any():
        axes.fill_between(x, 0, 1, where=creeping, transform=axes.get_xaxis_transform(), color="tab:red",
                          alpha=0.1, label="creeps")
    if axis.log:
        axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel(axis.label())
    axes.set_ylabel("Z, Z₀ [-]")
    axes.set_title(title)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8)
    _save(figure, path)


def plot_creep_map(sweep: Sweep, path: Path, title: str) -> None:
    """A 2-D sweep: which points creep, with the margin Z/Z0 = 1 contour."""
    plt = _pyplot()
    first, second = sweep.axes
    X, Y = np.meshgrid(first.display_values(), second.display_values(), indexing="ij")
    codes = sweep.assessment.verdict_code.astype(float)
    figure, axes = plt.subplots(figsize=(7, 4.8))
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
    present = sorted(set(int(c) for c in np.unique(sweep.assessment.verdict_code)))
    handles = [plt.Rectangle((0, 0), 1, 1, color=colours[VERDICTS[c].value]) for c in present]
    axes.legend(handles, [VERDICTS[c].value for c in present], fontsize=8, loc="best")
    if first.log:
        axes.set_xscale("log")
    if second.log:
        axes.set_yscale("log")
    axes.set_xlabel(first.label())
    axes.set_ylabel(second.label())
    axes.set_title(title)
    _save(figure, path)


def plot_simulation(run: Any, title: str, path: Path) -> None:
    """Speed [rpm] and load pressure [MPa] against time, stops marked."""
    from hydrocreep.report.display import rpm

    plt = _pyplot()
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    t_ms = run.time * 1000.0
    top.plot(t_ms, rpm(run.speed), color="tab:blue")
    top.axhline(rpm(run.summary.steady_speed), color="gray", linestyle=":", label="steady speed ω₀")
    stuck = run.state == "stick"
    if stuck.any():
        top.fill_between(t_ms, 0, 1, where=stuck, transform=top.get_xaxis_transform(), color="tab:red", alpha=0.15,
                         label="stuck")
    top.set_ylabel("speed [rpm]")
    top.set_title(f"{title}: {run.summary.model}, {run.summary.verdict}")
    top.grid(True, alpha=0.3)
    top.legend(fontsize=8, loc="lower right")
    bottom.plot(t_ms, run.pressure / 1e6, color="tab:orange")
    bottom.axhline(0.0, color="black", linewidth=0.8)
    bottom.set_xlabel("time since breakaway [ms]")
    bottom.set_ylabel("load pressure P_B [MPa]")
    bottom.grid(True, alpha=0.3)
    _save(figure, path)


def plot_rating(rating: Rating, design: str, path: Path) -> None:
    """omega_L and Q_BL (worst over the pressure range) against swash angle."""
    from hydrocreep.report.display import degrees, litres_per_minute, rpm

    plt = _pyplot()
    angles = np.array([degrees(row.swash_angle) for row in rating.rows])
    speed = np.array([rpm(row.lowest_stable_speed) for row in rating.rows])
    flow = np.array([litres_per_minute(row.lowest_stable_flow) for row in rating.rows])
    figure, left = plt.subplots(figsize=(7, 4.5))
    left.plot(angles, speed, marker="o", color="tab:blue", label="lowest stable speed ω_L")
    left.set_xlabel("swash angle δ [deg]")
    left.set_ylabel("lowest stable speed ω_L [rpm]", color="tab:blue")
    right = left.twinx()
    right.plot(angles, np.maximum(flow, 0.0), marker="s", color="tab:orange", label="lowest stable flow Q_BL")
    right.set_ylabel("lowest stable flow Q_BL [L/min]", color="tab:orange")
    never = [a for a, row in zip(angles, rating.rows) if not row.breaks_away]
    half_step = 0.5 * (angles[1] - angles[0]) if len(angles) > 1 else 0.5
    for angle in never:
        left.axvspan(angle - half_step, angle + half_step, color="tab:purple", alpha=0.15)
    lines = left.get_lines() + right.get_lines()
    left.legend(lines, [line.get_label() for line in lines], fontsize=8, loc="upper center")
    P = rating.supply_pressure_range
    pressures = f"{P[0] / 1e6:g} MPa" if P[0] == P[1] else f"{P[0] / 1e6:g}–{P[1] / 1e6:g} MPa"
    left.set_title(f"{design}: rating over {pressures}" + (" (shaded: no breakaway)" if never else ""))
    left.grid(True, alpha=0.3)
    _save(figure, path)
