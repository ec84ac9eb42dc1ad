"""What the figures show, asserted on their artists: the gate's boundary on a sweep located
and labelled, the figure returned by the library for these checks (no file written)."""

from __future__ import annotations

import pytest

import hydrocreep
from conftest import CONFIGS

PROTOTYPE = str(CONFIGS / "prototype.yaml")   # gate min_margin 1.1; low-flow creeps below 31.07 L/min


def _starting(folder) -> str:
    """The prototype with eleven pistons, which starts at every rotor angle (its gate is its
    margin's) on a constant-flow load (a throttle's flow is no parameter to sweep)."""
    from conftest import STARTING_PROTOTYPE

    spec = folder / "eleven.yaml"
    spec.write_text(STARTING_PROTOTYPE)
    return str(spec)

pytest.importorskip("matplotlib")


@pytest.fixture(autouse=True)
def _close_figures():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    yield
    plt.close("all")


def _gid(figure, gid: str) -> list:
    return [artist for axes in figure.axes for artist in (*axes.lines, *axes.collections, *axes.patches)
            if artist.get_gid() == gid]


def test_margin_crossings_are_where_the_closed_form_meets_the_level() -> None:
    """The crossing of the margin 1 is the lowest stable flow of Eq. 36 (judge's Q_BL, computed
    by its own closed form), and at the gate's crossing the margin is the gate's 1.1 (to 1e-9:
    Brent's method stops within 1e-12 relative in the flow; dZ/dQ is of order 1/Q)."""
    import numpy as np

    from hydrocreep.model.assessment import assess_points
    from hydrocreep.model.parameters import SWEEPABLE, with_values
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.sweep import margin_crossings

    swept = hydrocreep.sweep(PROTOTYPE, {"load_flow": "10..60 L/min"}, fidelity="linear")
    spec = load_spec(PROTOTYPE).spec
    q_bl = float(assess_points(*spec.judge_inputs()).lowest_stable_flow[0])
    (at_one, rising), = margin_crossings(swept, 1.0)
    assert rising and at_one == pytest.approx(q_bl, rel=1e-9)
    (at_gate, rising), = margin_crossings(swept, 1.1)
    inputs = with_values(spec.point_inputs(0), [(SWEEPABLE["load_flow"], np.array([at_gate]))])
    assert rising and float(assess_points(*inputs).margin[0]) == pytest.approx(1.1, rel=1e-9)
    assert at_gate * 60_000 == pytest.approx(34.2, abs=0.05)   # the number the issue quotes


def test_the_sweep_locates_and_labels_the_gates_boundary(tmp_path) -> None:
    """The gate's boundary is drawn where the margin meets it on the prototype with eleven pistons,
    which starts at every rotor angle; on the prototype, which cannot start at 34.5 % of them at
    any load flow, the gate fails throughout and no boundary is drawn (tests/test_sweep_gate.py)."""
    from hydrocreep.studies.sweep import margin_crossings

    swept = hydrocreep.sweep(_starting(tmp_path), {"load_flow": "10..60 L/min"}, fidelity="linear")
    figure = swept.plot()
    marked = _gid(figure, "gate-boundary")
    assert len(marked) == 1
    (at, _), = margin_crossings(swept, 1.1)
    assert marked[0].get_xdata()[0] == pytest.approx(at * 60_000, rel=1e-12)
    assert marked[0].get_label() == f"passes the gate above load_flow = {at * 60_000:.3f} L/min"
    legend = [text.get_text() for text in figure.axes[0].get_legend().texts]
    assert f"passes the gate above load_flow = {at * 60_000:.3f} L/min" in legend
    assert not _gid(hydrocreep.sweep(PROTOTYPE, {"load_flow": "10..60 L/min"}, fidelity="linear").plot(), "gate-boundary")


def test_no_gate_boundary_where_the_gate_is_the_creep_boundary() -> None:
    """With min_margin 1 the gate passes exactly where the rotor stops creeping: one line, the
    creep boundary's, not a second at the same flow."""
    figure = hydrocreep.sweep({**_prototype_mapping(), "gate": {"min_margin": 1.0}},
                              {"load_flow": "10..60 L/min"}).plot()
    assert not _gid(figure, "gate-boundary")


def _prototype_mapping() -> dict:
    from ruamel.yaml import YAML

    return dict(YAML(typ="safe").load(open(PROTOTYPE, encoding="utf-8")))


def _tick_texts(axis) -> list[str]:
    lower, upper = sorted(axis.get_view_interval())
    return [label.get_text() for label, tick in zip(axis.get_ticklabels(), axis.get_ticklocs())
            if label.get_text().strip() and lower <= tick <= upper]


@pytest.mark.parametrize("figure_of", ["sweep", "critical-line"])
def test_narrow_log_axes_are_labelled_in_plain_decimals(figure_of: str) -> None:
    """Z from about 0.2 to 5 is labelled 0.2, 0.5, 1, 2, 5 (it was 10^0 with unlabelled or
    4x10^0 minor ticks); the critical line's ζ and Z axes likewise."""
    if figure_of == "sweep":
        figure = hydrocreep.sweep(PROTOTYPE, {"transformer.rotor_inertia": "0.002..0.05 kg*m^2"}).plot()
    else:
        figure = hydrocreep.judge(PROTOTYPE).plot()
    figure.canvas.draw()
    axes = figure.axes[0]
    for axis in (axes.yaxis, axes.xaxis) if figure_of == "critical-line" else (axes.yaxis,):
        texts = _tick_texts(axis)
        assert len(texts) >= 2, texts
        for text in texts:
            assert "10^" not in text and "$" not in text, texts
            float(text.replace("−", "-"))   # a plain decimal


def test_the_creep_map_has_labelled_margin_contours() -> None:
    """Besides the line (margin 1) and the gate (1.1), contours of the margin at the levels the
    map reaches, labelled on the lines with their margins (matplotlib leaves a label off a
    contour too short to hold it)."""
    import numpy as np

    from hydrocreep.report.plots import MARGIN_GID, MARGIN_LEVELS

    swept = hydrocreep.sweep(PROTOTYPE, {"load_flow": np.linspace(5, 60, 30) / 60_000,
                                         "supply_pressure": np.linspace(5e6, 25e6, 20)})
    figure = swept.plot()
    contours = _gid(figure, MARGIN_GID)
    assert len(contours) == 1
    margins = np.asarray(swept.assessment.margin)
    reached = [v for v in MARGIN_LEVELS if np.nanmin(margins) < v < np.nanmax(margins[np.isfinite(margins)])]
    assert sorted(round(float(np.exp(level)), 6) for level in contours[0].levels) == sorted(reached)
    labels = {text.get_text() for text in figure.axes[0].texts}
    assert len(labels) >= 3 and labels <= {f"{v:g}" for v in reached}, labels
    legend = [text.get_text() for text in figure.axes[0].get_legend().texts]
    assert "margin Z/Z₀ (as labelled)" in legend and any("gate" in text and "1.1" in text for text in legend)


def _data_area(axes):
    return axes.get_window_extent()


def test_a_simulations_legends_stand_beside_the_data() -> None:
    """Each panel's legend lies outside its axes (it stood over the curves and the stop markers,
    in the lower right corner)."""
    figure = hydrocreep.simulate(PROTOTYPE, duration="0.3 s").plot()
    figure.tight_layout()
    figure.canvas.draw()
    legends = [(axes, axes.get_legend()) for axes in figure.axes if axes.get_legend() is not None]
    assert len(legends) == 2
    for axes, legend in legends:
        box, data = legend.get_window_extent(), _data_area(axes)
        assert box.x0 >= data.x1 and not box.overlaps(data), (box, data)


@pytest.mark.slow
def test_the_plates_worst_flow_is_on_its_curve() -> None:
    """The plate's worst lowest stable flow lies between two rows of swash angle: the star is a
    point of the curve drawn (it stood off it, the curve joining the rows only)."""
    import numpy as np

    rating = hydrocreep.nameplate(PROTOTYPE, rows=8)
    figure = rating.plot(design="prototype")
    for axes in figure.axes:
        stars = [c for c in axes.collections if c.get_label().startswith("plate:")]
        for star in stars:
            x, y = star.get_offsets()[0]
            line = axes.get_lines()[0]
            points = np.column_stack([line.get_xdata(), line.get_ydata()])
            assert any(np.allclose(point, (x, y), rtol=1e-12, atol=0) for point in points), (x, y)
    assert sum(1 for axes in figure.axes for c in axes.collections if c.get_label().startswith("plate:")) == 2


@pytest.mark.parametrize("path", ["transformer.rotor_inertia", "load_flow", "transformer.port_wrap_angles.A",
                                  "fluid.viscosity", "temperature", "transformer.fluid_volume"])
def test_axis_labels_are_typeset(path: str) -> None:
    """A symbol in mathtext, its subscript upright (Q_B as $Q_\\mathrm{B}$, not a literal
    underscore); a unit as printed (kg·m², °C), no pint spelling (kg*m^2, degC); and matplotlib
    renders it (a mathtext error would raise on drawing)."""
    import re

    import matplotlib.pyplot as plt

    from hydrocreep.report.plots import axis_label

    label = axis_label(path)
    outside_math = re.sub(r"\$[^$]*\$", "", label)
    assert "_" not in outside_math and "*" not in label and "^" not in label and "degC" not in label, label
    assert re.search(r"\$[^$]+\$", label), label
    figure, axes = plt.subplots()
    axes.set_xlabel(label)
    figure.canvas.draw()
    assert axes.xaxis.label.get_window_extent().width > 0


def test_the_expected_typesetting() -> None:
    from hydrocreep.report.plots import axis_label

    assert axis_label("load_flow") == r"load flow $Q_\mathrm{B}$ [L/min]"
    assert axis_label("transformer.rotor_inertia") == "rotor inertia $J$ [kg·m²]"
    assert axis_label("temperature") == r"oil temperature $\theta$ [°C]"


def _judged(fidelity: str):
    from hydrocreep.gate.judge import judge_paths

    (design,) = judge_paths([PROTOTYPE], fidelity=fidelity).designs
    return design


def test_judges_plot_marks_each_point_with_its_verdict_and_margin_and_the_gate() -> None:
    """``judge --plot``'s figure: each point at its (zeta, Z), labelled with the gate's verdict
    and margin (Z/Z0 at linear fidelity, the engine's k* at nonlinear), the gate's line Z =
    1.1 Z0, and the legend beside the data."""
    import numpy as np

    from hydrocreep.report.plots import plot_critical_line

    design = _judged("linear")
    figure = plot_critical_line(None, design)
    points = _gid(figure, "point")
    assert len(points) == 2
    a = design.assessment
    for k, artist in enumerate(points):
        np.testing.assert_allclose(artist.get_offsets()[0], [a.damping_ratio[k], a.creep_index[k]], rtol=1e-12)
    axes = figure.axes[0]
    legend = [text.get_text() for text in axes.get_legend().texts]
    assert f"low-flow: creeps, margin Z/Z₀ = {float(a.margin[0]):.3g}" in legend
    assert f"rated: stable, margin Z/Z₀ = {float(a.margin[1]):.3g}" in legend
    (gate,) = _gid(figure, "gate")
    assert "1.1" in gate.get_label()
    figure.tight_layout()
    figure.canvas.draw()
    box, data = axes.get_legend().get_window_extent(), _data_area(axes)
    assert box.x0 >= data.x1 and not box.overlaps(data), (box, data)
    engine = plot_critical_line(None, _judged("nonlinear"))
    texts = [text.get_text() for text in engine.axes[0].get_legend().texts]
    assert any(text.startswith("rated: stable, margin k* = ") for text in texts), texts
    assert "judged at nonlinear fidelity" in engine.axes[0].get_title()


def test_judge_plot_writes_one_designs_figure(tmp_path) -> None:
    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    runner = CliRunner()
    figure = tmp_path / "points.png"
    result = runner.invoke(app, ["judge", "--fidelity", "linear", "--no-config", PROTOTYPE, "--plot", str(figure)])
    assert result.exit_code == 1 and figure.read_bytes().startswith(b"\x89PNG")
    several = runner.invoke(app, ["judge", "--fidelity", "linear", "--no-config", str(CONFIGS), "--plot",
                                  str(tmp_path / "all.png")])
    assert several.exit_code == 2 and "the plot is of one design's points" in several.stderr
    assert not (tmp_path / "all.png").exists() and several.stdout == ""
    wrong = runner.invoke(app, ["judge", "--fidelity", "linear", PROTOTYPE, "--plot", str(tmp_path / "p.txt")])
    assert wrong.exit_code == 2 and "--plot" in wrong.stderr


def test_the_fit_plot_draws_each_run_against_the_fitted_model_beside_its_legend() -> None:
    """``fit --plot``: a panel per run, the measured speed and the fitted model's on the run's
    samples, in rpm (x 60 / 2 pi), the run's RMS error in its title, the legend beside the data."""
    import math

    import numpy as np

    from hydrocreep.report.plots import plot_fit
    from hydrocreep.studies.fit import FitResult
    from hydrocreep.studies.rig import MeasuredRun

    t = np.linspace(0.0, 0.2, 201)
    runs = [MeasuredRun(f"run-{k}.csv", "low-flow", t, 50.0 * (k + 1) * np.sin(40 * t) ** 2, None, None, 0.0)
            for k in range(2)]
    models = [run.speed + 0.5 for run in runs]
    result = FitResult(["transformer.rotor_inertia"], [0.01], [0.011], [0.001], ["kg*m^2"], np.eye(1),
                       [(run.file, "low-flow", 0.5) for run in runs], ["transformer.rotor_inertia"], [], [1.0], 0.5,
                       model_speeds=models)
    figure = plot_fit(result, runs, "prototype", None)
    assert len(figure.axes) == 2
    for axes, run, model in zip(figure.axes, runs, models):
        (measured,), (fitted,) = ([line for line in axes.lines if line.get_gid() == gid] for gid in ("measured", "fitted"))
        np.testing.assert_allclose(measured.get_ydata(), run.speed * 60 / (2 * math.pi), rtol=1e-12)
        np.testing.assert_allclose(fitted.get_ydata(), model * 60 / (2 * math.pi), rtol=1e-12)
        np.testing.assert_allclose(fitted.get_xdata(), t * 1000, rtol=1e-12)
        assert f"{run.file}, point 'low-flow': RMS speed error {0.5 * 60 / (2 * math.pi):.3f} rpm" == axes.get_title()
    assert "transformer.rotor_inertia = 0.011" in figure._suptitle.get_text()
    figure.tight_layout()
    figure.canvas.draw()
    for axes in figure.axes:
        box, data = axes.get_legend().get_window_extent(), _data_area(axes)
        assert box.x0 >= data.x1 and not box.overlaps(data), (box, data)


def test_a_sweep_marks_the_specs_other_points_at_their_own_values() -> None:
    """The prototype's 'rated' point (40 L/min, at low-flow's 30 deg and 10 MPa) on a sweep of
    low-flow's load flow: at 40 L/min and its own creep index, which is the swept curve's there
    (the same conditions, to 1e-12: two evaluations of Eq. 33); named in the legend; a point
    outside the swept range is named there alone."""
    import numpy as np

    swept = hydrocreep.sweep(PROTOTYPE, {"load_flow": [20 / 60_000, 40 / 60_000, 50 / 60_000]})
    figure = swept.plot()
    (rated,) = _gid(figure, "other-point")
    x, y = rated.get_offsets()[0]
    assert x == pytest.approx(40.0, rel=1e-12)
    assert y == pytest.approx(float(np.asarray(swept.assessment.creep_index)[1]), rel=1e-12)
    assert "point 'rated': 40.000 L/min" in [text.get_text() for text in figure.axes[0].get_legend().texts]
    narrow = hydrocreep.sweep(PROTOTYPE, {"load_flow": "10..30 L/min"}).plot()
    (outside,) = _gid(narrow, "other-point")
    assert len(outside.get_offsets()) == 0 and outside.get_label().endswith("40.000 L/min, outside the sweep")


def test_a_creep_map_marks_the_specs_other_points() -> None:
    figure = hydrocreep.sweep(PROTOTYPE, {"load_flow": "10..50 L/min",
                                          "transformer.rotor_inertia": "0.005..0.02 kg*m^2"}).plot()
    (rated,) = _gid(figure, "other-point")
    assert tuple(rated.get_offsets()[0]) == pytest.approx((40.0, 0.010), rel=1e-12)
    legend = [text.get_text() for text in figure.axes[0].get_legend().texts]
    assert any(text.startswith("point 'rated': 40.000 L/min, 0.010000 kg") for text in legend), legend


def test_a_sweeps_plot_is_in_the_units_of_the_text(tmp_path) -> None:
    """``sweep --units imperial --plot``: the swept flow on the x axis in gpm (1 gpm =
    3.785411784 L/min, the US gallon of 231 in^3 exactly), its label, the located boundaries and
    the title's fixed supply pressure in the system's units (1 psi = 6894.757293168 Pa), the
    numbers those of the text; without --units the plot is in L/min and MPa as before."""
    import matplotlib.image
    import numpy as np

    from hydrocreep.report.plots import plot_sweep
    from hydrocreep.report.unit_systems import using
    from hydrocreep.studies.sweep import margin_crossings

    swept = hydrocreep.sweep(_starting(tmp_path), {"load_flow": "10..60 L/min"}, fidelity="linear")
    gpm = 3.785411784 / 60_000   # [m^3/s]
    with using("imperial"):
        figure = plot_sweep(swept)
    axes = figure.axes[0]
    assert axes.get_xlabel() == r"load flow $Q_\mathrm{B}$ [gpm]"
    (z_line,) = [line for line in axes.lines if line.get_label() == "creep index Z"]
    np.testing.assert_allclose(z_line.get_xdata(), np.asarray(swept.axes[0].values) / gpm, rtol=1e-12)
    (at, _), = margin_crossings(swept, 1.1)
    (marked,) = _gid(figure, "gate-boundary")
    assert marked.get_xdata()[0] == pytest.approx(at / gpm, rel=1e-12)
    assert marked.get_label() == f"passes the gate above load_flow = {at / gpm:#.5g} gpm"
    assert f"= {10e6 / 6894.757293168:.4g} psi" in axes.get_title() and "MPa" not in axes.get_title()  # its 10 MPa
    figure.canvas.draw()
    low, high = axes.get_xlim()
    ticks = [tick.get_text() for tick in axes.get_xticklabels() if low <= tick.get_position()[0] <= high]
    assert 1.5 < low < high < 17.0   # 10..60 L/min is 2.64..15.85 gpm, and 5 % margins
    assert len(ticks) >= 3 and all(1.5 < float(text) < 17.0 for text in ticks), ticks
    default = plot_sweep(swept)
    assert default.axes[0].get_xlabel() == r"load flow $Q_\mathrm{B}$ [L/min]" and "MPa" in default.axes[0].get_title()
    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    path = tmp_path / "sweep.png"
    result = CliRunner().invoke(app, ["sweep", PROTOTYPE, "--param", "load_flow", "--range", "10..60 L/min",
                                      "--fidelity", "linear", "--units", "imperial", "--plot", str(path)])
    assert result.exit_code == 0, result.output
    assert matplotlib.image.imread(path).shape[2] in (3, 4)


@pytest.mark.slow
def test_a_plates_plot_is_in_the_units_of_the_plate() -> None:
    """``nameplate --units imperial --plot``: the flow axis and the plate's star in gpm (1 gpm =
    3.785411784 L/min), the speed in rpm, the title's pressure in psi (1 psi = 6894.757293168
    Pa); in the default system L/min and MPa as before."""
    import numpy as np

    from hydrocreep.report.display import significant
    from hydrocreep.report.plots import plot_rating
    from hydrocreep.report.unit_systems import using
    from hydrocreep.studies.nameplate import nameplate_rating

    rating = nameplate_rating(PROTOTYPE, supply_pressure_range=("10 MPa", "10 MPa"),
                              swash_angle_range=("30 deg", "60 deg"), rows=3)
    gpm = 3.785411784 / 60_000   # [m^3/s]
    with using("imperial"):
        figure = plot_rating(rating, "prototype", None)
    left, right = figure.axes
    assert right.get_ylabel() == r"lowest stable flow $Q_\mathrm{BL}$ [gpm]"
    assert left.get_ylabel() == r"lowest stable speed $\omega_\mathrm{L}$ [rpm]"
    (flows,) = [line for line in right.lines if line.get_label() == r"lowest stable flow $Q_\mathrm{BL}$"]
    rows = np.array([row.lowest_stable_flow for row in rating.rows]) / gpm
    assert all(np.isclose(flows.get_ydata(), value, rtol=1e-12).any() for value in np.maximum(rows, 0.0))
    stars = [c.get_label() for c in right.collections]
    assert f"plate: {significant(rating.lowest_stable_flow / gpm)} gpm" in stars
    assert f"rating over {10e6 / 6894.757293168:.4g} psi" in left.get_title()
    default = plot_rating(rating, "prototype", None)
    assert default.axes[1].get_ylabel().endswith("[L/min]") and "rating over 10 MPa" in default.axes[0].get_title()
