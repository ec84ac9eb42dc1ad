"""``hydrocreep simulate``: the time response of an operating point."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
from pathlib import Path
from typing import Annotated, Any

import typer

from hydrocreep.cli.base import _command
from hydrocreep.cli.options import (
    SUMMARY_FORMATS,
    _breakaway_option,
    _check_outputs,
    _check_plot,
    _choice,
    _emit,
    _emit_renderables,
    _format_option,
    _json_to_stdout,
    _load,
    _output_option,
    _progress,
    _quantity_option,
    _report_on_stderr,
    _spec_argument,
    _units_option,
    _written,
)
from hydrocreep.model.modes import CAVITATION_MODES, MODELS, Model


@_command()
def simulate(
    spec: Annotated[str, _spec_argument()],
    point: Annotated[str | None, typer.Option(metavar="NAME", help="Operating point (default: the first).")] = None,
    duration: Annotated[
        str | None, typer.Option(metavar="TIME", help="Simulated time with its unit, e.g. '0.5 s' (default: "
                                    "the spec's).")
    ] = None,
    model: Annotated[
        str, typer.Option(metavar="[" + "|".join(MODELS) + "]", callback=_choice("--model", MODELS),
                          help="stick-slip (static friction), linear (the closed form) or piston "
                               "(discrete pistons).")
    ] = "stick-slip",
    cavitation: Annotated[
        str | None, typer.Option(metavar="[" + "|".join(CAVITATION_MODES) + "]",
                                    callback=_choice("--cavitation", CAVITATION_MODES),
                                    help="While P_B is at tank pressure: cavity (the load keeps drawing its flow, the "
                                         "void must refill: mass-conserving), clamp (the load yields its flow), "
                                         "ignore (the paper's linear model as written). Default: the spec's "
                                         "load.cavitation (cavity).")
    ] = None,
    output_format: Annotated[str, _format_option(SUMMARY_FORMATS, "text or json (SI).")] = "text",
    output: Annotated[str | None, _output_option()] = None,
    trace: Annotated[bool, typer.Option("--trace", help="Include the time trace in the JSON output.")] = False,
    samples: Annotated[
        int | None, typer.Option(min=2, max=2_000_001, metavar="N", help="Samples in the trace (default: "
                                    "400 per period, at most 2,000,001).")
    ] = None,
    csv_file: Annotated[
        str | None, typer.Option("--csv", metavar="FILE", help="Write the trace (t, omega, P_B, state) as CSV, "
                                    "SI ('-': standard output).")
    ] = None,
    plot: Annotated[
        Path | None, typer.Option(metavar="FILE", help="Plot speed [rpm] and load pressure against time "
                                     "(.png, .svg, .pdf).")
    ] = None,
    start_angle: Annotated[
        str | None, typer.Option(metavar="ANGLE", help="Piston model: the rotor angle at breakaway, e.g. '10 deg' "
                                    "(the rotor breaks away there in its own start state).")
    ] = None,
    worst_angle: Annotated[bool, typer.Option("--worst-angle", help="Piston model: break away at the angle with the "
                                              "deepest first trough (searched over one piston pitch).")] = False,
    compare: Annotated[
        str | None, typer.Option(metavar="RUN.csv", help="A start-up measured on the rig at this point: overlay it "
                                    "and report the errors (the simulation runs as long as the run).")
    ] = None,
    breakaway_time: Annotated[
        str | None, typer.Option(metavar="TIME|auto", help="Breakaway on the run's time axis ('0.12 s', or auto "
                                    "from the speed leaving zero; default: the run's t = 0).")
    ] = None,
    supply_trace: Annotated[
        str | None, typer.Option("--supply-trace", metavar="RUN.csv", help="Drive the supply pressure P_A(t) by the "
                                    "run's supply_pressure column (linear between samples, on the numerical engine): "
                                    "t = 0 is its first sample, the rotor at rest there.")
    ] = None,
    step: Annotated[
        list[str] | None, typer.Option("--step", metavar="'TIME: FLOW'", help="Step the load flow at a time, "
                                          "such as '0.5 s: 20 L/min', or ramp it, '1 s: 30 L/min over 0.2 s' "
                                          "(repeatable; the stick-slip and piston models; replaces the point's load_steps).")
    ] = None,
    from_steady: Annotated[bool, typer.Option("--from-steady", help="Start from the steady state at the point's "
                                              "load flow instead of breakaway (a running machine).")] = False,
    units: Annotated[str | None, _units_option("the table, sentences and --csv trace (CSV: SI unless named; the "
                                               "config's 'units' key otherwise)")] = None,
) -> None:
    """Time response after breakaway: the start-up curve, and creep as it happens.

    \f
    Parameters
    ----------
    spec
        SPEC, the design spec ('-': standard input)
    point
        ``--point``, the operating point simulated (default: the first)
    duration
        ``--duration``, the simulated time with its unit, e.g. '0.5 s' (default: the spec's, or the
        ``--compare`` run's length)
    model
        ``--model``, ``stick-slip`` (the exact engine, Eq. 2-22 with friction switching), ``linear`` (the
        closed form, Eq. 18) or ``piston`` (discrete pistons, numerical)
    cavitation
        ``--cavitation``, the load's model while P_B is at tank pressure: ``cavity``, ``clamp`` or
        ``ignore`` (default: the spec's ``load.cavitation``)
    output_format
        ``--format``, ``text`` or ``json`` (SI)
    output
        ``--output``, the file the report is written to ('-': standard output)
    trace
        ``--trace``, whether the JSON report holds the time trace (t [s], omega [rad/s], P_B [Pa], phase)
    samples
        ``--samples``, the samples in the trace (default: 400 per damped period), [-]
    csv_file
        ``--csv``, the file the trace is written to as CSV, SI unless ``--units`` ('-': standard output)
    plot
        ``--plot``, the file speed [rpm] and load pressure are plotted to against time (.png, .svg, .pdf)
    start_angle
        ``--start-angle``, the rotor angle at breakaway with its unit, e.g. '10 deg' (piston model)
    worst_angle
        ``--worst-angle``, whether the rotor breaks away at the angle of the deepest first trough
        (piston model)
    compare
        ``--compare``, a run measured on the rig at the point (RUN.csv), overlaid and compared
    breakaway_time
        ``--breakaway-time``, the breakaway on the run's time axis with its unit, or ``auto``
        (default: the run's t = 0)
    supply_trace
        ``--supply-trace``, a run (RUN.csv) whose ``supply_pressure`` column drives P_A(t), on the
        numerical engine
    step
        ``--step``, the load changes, ``'TIME: FLOW'`` or ``'TIME: FLOW over TIME'`` each (replacing the
        point's ``load_steps``)
    from_steady
        ``--from-steady``, whether the run starts from the steady state at the point's load flow
    units
        ``--units``, the unit system of the table, the sentences and the ``--csv`` trace: ``si``,
        ``engineering`` or ``imperial`` (JSON stays SI)
    """
    from hydrocreep.gate.project_config import chosen_units
    from hydrocreep.studies.simulate import needs_numerical_engine, run_simulation

    _check_plot(plot)
    loaded = _load(spec)
    units, config = chosen_units([spec], units)
    on_stderr = _report_on_stderr(output, output_format, csv_file)
    # the measured run (and the config) is read as well: nothing may be written over it
    _check_outputs(loaded.files | {path for path in (compare, config, supply_trace) if path is not None}, csv=csv_file,
                   plot=plot, output=output, report_on_stderr=on_stderr)
    from hydrocreep.studies.supply import compared_run

    measured = compared_run(compare, point, _breakaway_option(breakaway_time), supply_trace,
                            switched_on=loaded.spec.supply is not None)
    seconds = _duration_seconds(duration, measured)
    angle = _quantity_option(start_angle, "angle", "--start-angle") if start_angle is not None else None
    from hydrocreep.engines.load_changes import parse_load_step

    steps = [parse_load_step(text) for text in step] if step else None   # None: the point's own load_steps
    options: dict[str, Any] = {"point": point, "model": model, "cavitation": cavitation, "duration": seconds,
                               "samples": samples, "start_angle": angle, "worst_angle": worst_angle,
                               "steady_start": from_steady, "load_steps": steps, "supply_trace": supply_trace}
    # it advances with the simulated time, in % of the run
    shown = needs_numerical_engine(loaded.spec, Model(model)) and not _json_to_stdout(output_format, output)
    with _progress("simulating", "% of the time", shown) as progress:
        told = None if progress is None else (lambda done: progress(100.0 * done, 100.0))
        result = run_simulation(loaded, **options, progress=told)
    comparison = None
    if measured is not None:
        from hydrocreep.studies.rig import compare_run, point_inputs

        comparison = compare_run(measured, result.time, result.speed, result.pressure,
                                 point_inputs(loaded.spec, result.point))
    _emit_simulation(result, loaded.spec.name, comparison, csv_file, output_format, output, trace, units, on_stderr)
    if plot is not None:
        from hydrocreep.report.plots import plot_simulation

        plot_simulation(result, loaded.spec.name, plot, comparison)
        _written(plot)


def _duration_seconds(duration: str | None, measured: Any) -> float | None:
    """The simulated time [s] of ``--duration`` (None: the spec's), refused unless positive; with a
    measured run, the run's length (a shorter ``--duration`` refused)."""
    seconds = _quantity_option(duration, "time", "--duration") if duration is not None else None
    if seconds is not None and seconds <= 0:
        from hydrocreep.errors import InputError

        raise InputError("--duration must be positive")
    if measured is not None:
        from hydrocreep.studies.rig import comparison_duration

        seconds = comparison_duration(measured, seconds)
    return seconds


def _emit_simulation(result: Any, name: str, comparison: Any, csv_file: str | None, output_format: str,
                     output: str | None, trace: bool, units: str | None, on_stderr: bool) -> None:
    """Write the simulation's trace to ``--csv`` and its report (JSON, or the tables with the
    comparison's) to ``--output`` or the terminal."""
    from hydrocreep.report.simulation import iter_simulation_json, iter_trace_csv, simulation_renderables
    from hydrocreep.report.unit_systems import using

    if csv_file is not None:
        _emit(iter_trace_csv(result, units or "si"), csv_file, "--csv")
    if output_format == "json":
        _emit(iter_simulation_json(result, name, result.point, trace, comparison), output)
    else:
        with using(units):
            renderables = simulation_renderables(result, name)
            if comparison is not None:
                from hydrocreep.report.rig import comparison_renderables

                renderables += comparison_renderables(comparison)
            _emit_renderables(renderables, output, on_stderr)
