"""Plot files: produced, non-empty and of the requested format; a clear message without matplotlib."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

# figures drawn with matplotlib, a second or more each: the slow tier
pytestmark = [pytest.mark.slow,
              # one nameplate drawn into three formats is rated once (tests/conftest.py), and each
              # command's study once for its formats and the figures read from it
              pytest.mark.usefixtures("each_rating_once", "each_study_once")]

runner = CliRunner()
PROTOTYPE = str(CONFIGS / "prototype.yaml")
MAGIC = {".png": b"\x89PNG\r\n\x1a\n", ".pdf": b"%PDF", ".svg": b"<?xml"}
COMMANDS = {
    "critical-line": ["critical-line", "--spec", PROTOTYPE],
    "nameplate": ["nameplate", PROTOTYPE],
    "sweep": ["sweep", PROTOTYPE, "--param", "load_flow", "--range", "5 L/min..60 L/min"],
    "map": ["sweep", PROTOTYPE, "--param", "load_flow", "--range", "5 L/min..60 L/min", "--param2",
            "supply_pressure", "--range2", "5 MPa..25 MPa", "--points", "30", "--points2", "20"],
}


@pytest.mark.parametrize("suffix", sorted(MAGIC))
@pytest.mark.parametrize("command", sorted(COMMANDS))
@pytest.mark.slow
def test_plot_files_have_the_requested_format(tmp_path: Path, command: str, suffix: str) -> None:
    pytest.importorskip("matplotlib", reason="plots need the [plot] extra")
    target = tmp_path / f"plot{suffix}"
    result = runner.invoke(app, [*COMMANDS[command], "--plot", str(target)])
    assert result.exit_code == 0, result.output
    data = target.read_bytes()
    assert len(data) > 2000
    assert data.startswith(MAGIC[suffix])
    if suffix == ".svg":
        assert b"<svg" in data[:2000]


def test_without_matplotlib_plot_says_how_to_install(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # makes `import matplotlib` fail
    result = runner.invoke(app, [*COMMANDS["nameplate"], "--plot", str(tmp_path / "x.png")])
    assert result.exit_code == 2
    assert "pip install 'hydrocreep[plot]'" in result.stderr
    assert not (tmp_path / "x.png").exists()


def test_unknown_plot_format_is_refused(tmp_path: Path) -> None:
    result = runner.invoke(app, [*COMMANDS["sweep"], "--plot", str(tmp_path / "x.bmp")])
    assert result.exit_code == 2 and ".png, .svg, .pdf" in result.stderr


@pytest.mark.slow
def test_simulate_compare_plot_has_both_curves_and_the_residual(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib", reason="plots need the [plot] extra")
    run = CONFIGS.parent / "docs" / "rig" / "prototype-low-flow-synthetic.csv"
    target = tmp_path / "compare.png"
    result = runner.invoke(app, ["simulate", PROTOTYPE, "--compare", str(run), "--breakaway-time", "auto",
                                 "--plot", str(target)])
    assert result.exit_code == 0, result.output
    assert target.read_bytes().startswith(MAGIC[".png"])


# --- what the figures show -------------------------------------------------------------------

LIGHT = str(CONFIGS / "light-rotor.yaml")
TOLERANCED = str(CONFIGS / "prototype-tolerances.yaml")
RUN = str(CONFIGS.parent / "docs" / "rig" / "prototype-low-flow-synthetic.csv")


def _figures(monkeypatch: pytest.MonkeyPatch, command: list[str]) -> list:
    """The figures a command draws, laid out as saved (the file itself is not written)."""
    pytest.importorskip("matplotlib", reason="plots need the [plot] extra")
    import hydrocreep.report.plots

    figures: list = []

    def keep(figure, path, own=True) -> None:
        figure.tight_layout()
        figure.canvas.draw()
        figures.append(figure)

    monkeypatch.setattr(hydrocreep.report.plots, "_save", keep)
    result = runner.invoke(app, [*command, "--plot", "x.png"])
    assert result.exit_code in (0, 1), result.output
    assert figures
    return figures


def _artists(figure) -> list:
    return [artist for axes in figure.axes for artist in (*axes.lines, *axes.collections, *axes.patches)]


def _with_gid(figure, gid: str) -> list:
    return [artist for artist in _artists(figure) if artist.get_gid() == gid]


GATED = {
    "critical-line": ["critical-line", "--spec", PROTOTYPE],
    "sweep": ["sweep", PROTOTYPE, "--param", "transformer.rotor_inertia", "--range", "0.002..0.05 kg*m^2",
              "--points", "40"],
    "map": [*COMMANDS["map"]],
    "probability": ["uncertainty", TOLERANCED, "--samples", "200", "--param", "load_flow", "--range",
                    "15..60 L/min", "--points", "4", "--fidelity", "linear"],
}


@pytest.mark.parametrize("name", sorted(GATED))
def test_the_gate_is_drawn_and_labelled(monkeypatch: pytest.MonkeyPatch, name: str) -> None:
    figure = _figures(monkeypatch, GATED[name])[0]
    gates = _with_gid(figure, "gate")
    assert len(gates) == 1, [a.get_gid() for a in _artists(figure)]
    # the prototype's gate: min_margin 1.1; the toleranced one's probability gate 5 %
    expected = "5 %" if name == "probability" else "1.1"
    legend_texts = [text.get_text() for axes in figure.axes if axes.get_legend() for text in axes.get_legend().texts]
    assert any("gate" in text and expected in text for text in legend_texts), legend_texts


def _overlaps(labels: list) -> list[tuple[str, str]]:
    boxes = [(label.get_text(), label.get_window_extent()) for label in labels
             if label.get_visible() and label.get_text().strip()]
    return [(a, b) for k, (a, box_a) in enumerate(boxes) for b, box_b in boxes[k + 1:] if box_a.overlaps(box_b)]


@pytest.mark.parametrize("spec", [PROTOTYPE, LIGHT, str(CONFIGS / "flywheel-overdamped.yaml")])
@pytest.mark.slow
def test_critical_line_tick_labels_do_not_collide(monkeypatch: pytest.MonkeyPatch, spec: str) -> None:
    figure = _figures(monkeypatch, ["critical-line", "--spec", spec])[0]
    axes = figure.axes[0]
    for axis in (axes.xaxis, axes.yaxis):
        labels = axis.get_ticklabels(which="both")
        assert len([label for label in labels if label.get_text().strip()]) >= 2  # the axis is still read
        assert not _overlaps(labels)


def test_a_point_without_breakaway_is_marked_not_dropped(monkeypatch: pytest.MonkeyPatch) -> None:
    # the light rotor's low-supply point does not break away (judge reports it no-breakaway)
    figure = _figures(monkeypatch, ["critical-line", "--spec", LIGHT])[0]
    marked = _with_gid(figure, "no-breakaway")
    assert len(marked) == 1 and "low-supply" in marked[0].get_label()
    points = {artist.get_label().split(":")[0] for artist in figure.axes[0].collections if ":" in artist.get_label()}
    assert points == {"test-26", "test-40", "high-flow", "low-supply"}


def test_the_nominal_creep_is_shaded_to_its_located_boundary(monkeypatch: pytest.MonkeyPatch) -> None:
    figure = _figures(monkeypatch, GATED["probability"])[0]
    spans = _with_gid(figure, "nominal-creeps")
    assert len(spans) == 1
    right_edge = spans[0].get_x() + spans[0].get_width()  # axvspan: a rectangle, x in data
    from hydrocreep.model.assessment import assess_points
    from hydrocreep.specfile.loader import load_spec

    spec = load_spec(TOLERANCED).spec
    assert spec.operating_points[0].name == "low-flow"
    # the closed form's lowest stable flow of the point (Q_BL, 31.07 L/min, the flow at which
    # Z = Z0), not the grid's 30; the sweep locates the same boundary by a root finder that
    # stops within 1e-9 relative
    q_bl = float(assess_points(*spec.judge_inputs()).lowest_stable_flow[0]) * 60_000
    assert right_edge == pytest.approx(q_bl, rel=1e-6)
    assert abs(right_edge - 30.0) > 1.0


@pytest.mark.slow
def test_axes_are_named_by_quantity_symbol_and_unit_and_the_spec_value_marked(monkeypatch: pytest.MonkeyPatch) -> None:
    figure = _figures(monkeypatch, GATED["sweep"])[0]
    axes = figure.axes[0]
    assert axes.get_xlabel() == "rotor inertia $J$ [kg·m²]"
    marked = _with_gid(figure, "spec-value")
    assert len(marked) == 1
    assert marked[0].get_xdata()[0] == pytest.approx(0.01)  # configs/prototype.yaml: rotor_inertia 0.01 kg*m^2
    curve = _figures(monkeypatch, GATED["probability"])[0]
    assert curve.axes[0].get_xlabel() == r"load flow $Q_\mathrm{B}$ [L/min]"
    creep_map = _figures(monkeypatch, GATED["map"])[0]
    assert (creep_map.axes[0].get_xlabel(), creep_map.axes[0].get_ylabel()) == (
        r"load flow $Q_\mathrm{B}$ [L/min]", r"supply pressure $P_\mathrm{A}$ [MPa]")


def _colour_vision_safe(rgba) -> bool:
    from matplotlib.colors import to_rgb

    from hydrocreep.report.plots import PALETTE

    rgb = tuple(round(c, 3) for c in rgba[:3])
    palette = {tuple(round(c, 3) for c in to_rgb(colour)) for colour in PALETTE.values()}
    grey = max(rgb) - min(rgb) < 1e-3
    return rgb in palette or grey


@pytest.mark.parametrize("command", [
    *GATED.values(), ["critical-line", "--spec", LIGHT], ["nameplate", PROTOTYPE],
    ["simulate", PROTOTYPE, "--point", "low-flow", "--compare", RUN, "--breakaway-time", "auto"],
], ids=[*sorted(GATED), "critical-line-light", "nameplate", "compare"])
def test_every_colour_is_of_the_palette(monkeypatch: pytest.MonkeyPatch, command: list[str]) -> None:
    import numpy as np

    for figure in _figures(monkeypatch, command):
        colours = []
        for artist in _artists(figure):
            if hasattr(artist, "get_color") and not hasattr(artist, "get_facecolor"):
                from matplotlib.colors import to_rgba

                colours.append(to_rgba(artist.get_color()))
            else:
                for getter in ("get_facecolor", "get_edgecolor"):
                    found = np.atleast_2d(getattr(artist, getter)())
                    colours += [tuple(row) for row in found if row.size and row[3] > 0]
        for axes in figure.axes:  # a map's verdicts are the mesh's colours
            for mesh in axes.collections:
                if mesh.get_array() is not None and hasattr(mesh, "get_cmap"):
                    colours += [tuple(c) for c in mesh.get_cmap()(np.linspace(0, 1, mesh.get_cmap().N))]
        unsafe = [c for c in colours if not _colour_vision_safe(c)]
        assert not unsafe, unsafe[:5]


def test_a_simulation_shades_its_phases_and_a_comparison_has_legends_and_errors(monkeypatch: pytest.MonkeyPatch
                                                                              ) -> None:
    figure = _figures(monkeypatch, ["simulate", PROTOTYPE, "--point", "low-flow", "--compare", RUN,
                                    "--breakaway-time", "auto"])[0]
    assert _with_gid(figure, "cavity") and _with_gid(figure, "stick")  # the prototype's cavity-model load
    for axes in figure.axes:
        assert axes.get_legend() is not None
    pressure = [text.get_text() for text in figure.axes[1].get_legend().texts]
    assert "measured" in pressure and "simulated" in pressure
    errors = [text.get_text() for text in figure.texts if text.get_gid() == "errors"]
    assert len(errors) == 1 and "RMS" in errors[0] and "peak" in errors[0] and "rpm" in errors[0]
    # the prototype's low-flow point with the clamp model holds P_B at tank pressure for a while
    clamped = _figures(monkeypatch, ["simulate", PROTOTYPE, "--point", "low-flow", "--cavitation", "clamp",
                                     "--duration", "0.3 s"])[0]
    assert _with_gid(clamped, "clamp")
