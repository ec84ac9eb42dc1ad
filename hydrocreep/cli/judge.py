"""``hydrocreep judge``: judge spec files and apply the gate."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, cast

import typer

from hydrocreep.cli.base import _command

if TYPE_CHECKING:
    from rich.console import Console

    from hydrocreep.gate.adoption import JudgeOptions
    from hydrocreep.gate.results import JudgeReport
    from hydrocreep.report.streamed import Written
from hydrocreep.cli.options import (
    COLOR_MODES,
    JUDGE_FORMATS,
    _check_plot,
    _choice,
    _cluster,
    _console,
    _emit,
    _fidelity_option,
    _format_option,
    _output_option,
    _progress,
    _scheduler_option,
    _units_option,
    _workers_option,
    _working,
    _written,
)

if TYPE_CHECKING:
    from hydrocreep.gate.results import JudgeReport


@_command()
def judge(
    paths: Annotated[
        list[str],
        typer.Argument(metavar="PATH", help="Spec files, or folders searched recursively for *.yaml / *.yml "
                       "('-' reads one spec from standard input).", show_default=False),
    ],
    output_format: Annotated[
        str | None,
        _format_option(JUDGE_FORMATS, "text: tables; json: one JSON document in SI units; github: tables plus "
                       "workflow annotations (the default under GitHub Actions); junit, sarif, gitlab: CI reports; "
                       "markdown: the changes against --baseline (or the full result), for a pull request; csv: a row "
                       "per point (SI, units in the header).",
                       default=None),
    ] = None,
    output: Annotated[
        str | None, _output_option("Write the report to FILE ('-': standard output); the terminal still gets "
                                      "the tables.")
    ] = None,
    reports: Annotated[
        list[str] | None,
        typer.Option("--report", metavar="FORMAT=FILE", help="Also write the FORMAT report of the same judgement to "
                     "FILE, byte for byte what --format FORMAT prints (text, json, junit, sarif, gitlab, markdown, "
                     "csv); repeatable: --report sarif=judge.sarif --report junit=judge.xml.", show_default=False),
    ] = None,
    min_margin: Annotated[
        float | None,
        typer.Option("--min-margin", min=0.0, metavar="NUMBER",
                     help="Pass only points with Z/Z0 >= this; overrides each spec's gate."),
    ] = None,
    max_creep_probability: Annotated[
        float | None,
        typer.Option("--max-creep-probability", min=0.0, max=1.0, metavar="P",
                     help="With tolerances: pass only points where at most this fraction of units creeps or cannot "
                          "start (the upper end of the 95 % interval); overrides each spec's "
                          "gate.max_creep_probability. Each unit is judged at the gating --fidelity: nonlinear "
                          "simulates every unit drawn (gate.samples, 20,000 by default: about 5-20 ms each, "
                          "minutes a point); piston is refused."),
    ] = None,
    units: Annotated[
        str | None, _units_option("the tables, sentences, CSV, Markdown and JUnit system-out (CSV and JUnit: SI "
                                  "unless named; the config's 'units' key otherwise)")
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Print only the failures and the summary line (no notes, no advice).")] = False,
    color: Annotated[
        str, typer.Option("--color", metavar="[auto|always|never]", callback=_choice("--color", COLOR_MODES),
                          help="Colour the tables (auto honours NO_COLOR).")
    ] = "auto",
    exclude: Annotated[
        list[str] | None,
        typer.Option("--exclude", metavar="GLOB", help="Leave out files whose path (relative to the folder "
                     "judged) or name matches GLOB; repeatable.", show_default=False),
    ] = None,
    advise: Annotated[bool, typer.Option("--advise", help="What to change for every point, not only the failing ones.")] = False,
    fidelity: Annotated[
        str | None, _fidelity_option(metavar="[linear|nonlinear|piston]", help="nonlinear: every point through the exact engine of its load (the cavity model "
                               "for a constant flow, the throttle's own law), its margin k* located on it where the start-up "
                               "leaves the linear model (the closed form where it does not); linear: the paper's "
                               "closed-form criterion (margin Z/Z0); piston: through the discrete-piston model at the "
                               "worst breakaway angle (seconds a point). The chosen one's verdict and margin gate; the "
                               "closed form's Z/Z0 is reported beside. [default: nonlinear, or the project config's]")
    ] = None,
    workers: Annotated[int | None, _workers_option("Run the simulations of --fidelity and the creep-probability "
                                                      "study")] = None,
    scheduler: Annotated[str | None, _scheduler_option()] = None,
    force: Annotated[bool, typer.Option("--force", help="Allow writing a .yaml report into a folder being judged.")] = False,
    extends_root: Annotated[
        Path | None,
        typer.Option("--extends-root", metavar="DIR", help="Folder that 'extends' may read base specs from "
                     "(default: the folder judged, or a named file's own folder).", show_default=False),
    ] = None,
    baseline: Annotated[
        str | None, typer.Option("--baseline", metavar="OLD.json", help="An earlier 'judge --format json' report: "
                                    "only new failures, and known ones whose margin fell by more than --ratchet, "
                                    "fail.", show_default=False),
    ] = None,
    ratchet: Annotated[
        float, typer.Option("--ratchet", min=0.0, metavar="NUMBER", help="With --baseline: the relative fall of a "
                            "known failure's margin that fails the gate.")
    ] = 1e-3,
    strict_waivers: Annotated[bool, typer.Option("--strict-waivers", help="An unused waiver fails the gate (a warning "
                                                 "without this).")] = False,
    exit_zero: Annotated[bool, typer.Option("--exit-zero", help="Report, but exit with 0 when points fail the gate "
                                            "(2 still means an input could not be read).")] = False,
    config: Annotated[
        str | None, typer.Option("--config", metavar="FILE", help="Read the defaults from this pyproject.toml "
                                    "([tool.hydrocreep]) or hydrocreep.toml (default: the nearest above the paths).",
                                    show_default=False),
    ] = None,
    no_config: Annotated[bool, typer.Option("--no-config", help="Read no project config.")] = False,
    select: Annotated[
        list[str] | None,
        typer.Option("--select", metavar="RULE,...", help="Make these rules errors (a note that fails the run); "
                     "repeatable. Rule ids: docs/ci.md, 'Rules and severities'.", show_default=False),
    ] = None,
    warn: Annotated[
        list[str] | None,
        typer.Option("--warn", metavar="RULE,...", help="Make these rules warnings: reported, and they do not fail "
                     "the run; repeatable. A rule that is not waivable (invalid-spec, not-checked) is refused.",
                     show_default=False),
    ] = None,
    ignore: Annotated[
        list[str] | None,
        typer.Option("--ignore", metavar="RULE,...", help="Do not report these rules (every report lists the rules "
                     "it ignored); repeatable. A rule that is not waivable is refused.", show_default=False),
    ] = None,
    dependents: Annotated[bool, typer.Option("--dependents", help="Also judge the specs under --extends-root that "
                                             "extend a named file, directly or not (a base changed in a commit).")
                          ] = False,
    plot: Annotated[Path | None, typer.Option(metavar="FILE", help="Also plot the spec's points on the critical "
                                                 "line with their margins and the gate (Fig. 8; one spec judged; "
                                                 ".png, .svg, .pdf).")] = None,
) -> None:
    """Judge each operating point of the designs: does the rotor creep, and by what margin?

    Exit code 0 when every point is stable with enough margin (or its failure is waived, or
    known from --baseline and no worse, or of a rule --warn or --ignore makes no error), 1 when
    a point fails the gate or a note --select makes an error (never with --exit-zero), 2 when
    an input could not be read or validated.

    \f
    Parameters
    ----------
    paths
        PATH, spec files, or folders searched for ``*.yaml``/``*.yml`` ('-': one spec from standard input)
    output_format
        ``--format``, the report: ``text``, ``json`` (SI), ``github``, ``junit``, ``sarif``, ``gitlab``, ``markdown`` or ``csv`` (SI unless ``--units``)
    output
        ``--output``, the file the report is written to ('-': standard output)
    reports
        ``--report FORMAT=FILE``, further reports of the same judgement, each to its file
    min_margin
        ``--min-margin``, the gate's least margin k* (Z/Z0 at linear fidelity), [-]
    max_creep_probability
        ``--max-creep-probability``, the gate's largest fraction of units that creep or cannot start, [-]
    units
        ``--units``, the unit system of the human formats: ``si``, ``engineering`` or ``imperial`` (JSON stays SI)
    quiet
        ``--quiet``, whether only the failures and the summary line are printed
    color
        ``--color``, ``auto``, ``always`` or ``never``
    exclude
        ``--exclude``, globs of files a folder's judgement leaves out
    advise
        ``--advise``, whether every point is advised, not only the failing ones
    fidelity
        ``--fidelity``, what gates: ``nonlinear`` (the exact engine), ``linear`` (the closed form) or ``piston``
    workers
        ``--workers``, the workers of a local Dask cluster
    scheduler
        ``--scheduler``, the address of a running Dask scheduler
    force
        ``--force``, whether a ``.yaml`` report may be written into a folder being judged
    extends_root
        ``--extends-root``, the folder ``extends`` may read base specs from
    baseline
        ``--baseline``, an earlier ``judge --format json`` report
    ratchet
        ``--ratchet``, the relative fall of a known failure's margin that fails the gate, [-]
    strict_waivers
        ``--strict-waivers``, whether an unused waiver fails the gate
    exit_zero
        ``--exit-zero``, whether the run exits 0 when points fail the gate
    config
        ``--config``, the project config read (a ``pyproject.toml`` or ``hydrocreep.toml``)
    no_config
        ``--no-config``, whether no project config is read
    select, warn, ignore
        ``--select``, ``--warn``, ``--ignore``, the rules made errors, warnings, or not reported
    dependents
        ``--dependents``, whether the specs that extend a named file are judged too
    plot
        ``--plot``, the file the spec's points on the critical line are plotted to (Fig. 8)
    """
    from hydrocreep.gate.adoption import adopt, judge_options, with_dependents
    from hydrocreep.gate.judge import judge_paths
    from hydrocreep.report.outputs import check_outputs
    from hydrocreep.report.registry import advice_wanted, report_requests, reporter
    from hydrocreep.report.streamed import streams

    requests = report_requests(reports or [])
    _check_plot(plot)
    if output_format is None:
        output_format = "github" if os.environ.get("GITHUB_ACTIONS") == "true" else "text"
    options = judge_options(paths, config, no_config, min_margin=min_margin, max_creep_probability=max_creep_probability,
                            fidelity=fidelity, exclude=exclude, extends_root=extends_root, baseline=baseline,
                            select=select, warn=warn, ignore=ignore, strict_waivers=strict_waivers, units=units)
    if dependents:
        paths = with_dependents(paths, options)
    step_summary = os.environ.get("GITHUB_STEP_SUMMARY") if output_format == "github" else None
    folders = [p for p in paths if os.path.isdir(p)]

    def check(inputs: set[str]) -> None:
        # every output is checked once the specs are read and before any is judged: none over
        # a spec (nor the baseline or config read), none half-done, none after the work
        check_outputs({"--output": output, "GITHUB_STEP_SUMMARY": step_summary or None, "--plot": plot,
                       **{_report_label(name, path, requests): path for name, path in requests}},
                      inputs | options.files_read(), folders, force)

    slow = options.fidelity in ("nonlinear", "piston") or options.max_creep_probability is not None
    quiet_stdout = quiet or (reporter(output_format).document and output in (None, "-"))
    spinner = _working(f"judging ({options.fidelity} fidelity)", slow)
    if streams(output_format, output, requests, plot):
        with _cluster(workers, scheduler) as map_chunks, spinner:
            document = _streamed(output_format, paths, options, advise, map_chunks, check, (strict_waivers, ratchet, exit_zero))
        raise typer.Exit(_write_streamed(document, output_format, quiet, color))
    with _cluster(workers, scheduler) as map_chunks, spinner, \
            _progress("creep-probability gate: units drawn", "chunks", not quiet_stdout, spinner) as progress:
        report = judge_paths(paths, options.min_margin, options.extends_root, exclude=options.exclude,
                             advise=advice_wanted(advise, output_format, not quiet_stdout, requests),
                             fidelity=options.fidelity, max_creep_probability=options.max_creep_probability,
                             map_chunks=map_chunks, before_work=check, progress=progress, engine_progress=progress)
    adopt(report, strict_waivers=strict_waivers, baseline=options.baseline_points, root=options.root, ratchet=ratchet,
          exit_zero=exit_zero, config=options.config, config_min_margin=options.config_min_margin,
          severities=options.severities)
    out, err = _console(False, color), _console(True, color)

    if plot is not None and len(report.designs) > 1:
        from hydrocreep.errors import InputError

        raise InputError(f"--plot {plot}: the plot is of one design's points, and {len(report.designs)} were judged; "
                         "judge one spec with --plot")
    from hydrocreep.report.workflow_log import guarded_output

    with guarded_output(always=output_format == "github"):
        _render(report, output_format, output, options.units, quiet, step_summary, out, err)
    _write_reports(report, requests, options.units, quiet)
    if plot is not None and report.designs:   # without a design, the problems printed say why
        from hydrocreep.report.plots import plot_critical_line

        plot_critical_line(plot, report.designs[0])
        _written(plot)
    raise typer.Exit(report.exit_code)


def _streamed(output_format: str, paths: list[str], options: "JudgeOptions", advise: bool, map_chunks: Any,
              check: Any, gate: tuple[bool, float, bool]) -> "Written":
    """The ``--format`` document of ``paths`` judged in chunks (:mod:`hydrocreep.report.streamed`),
    adopted as :func:`judge` adopts a report (``gate``: --strict-waivers, --ratchet, --exit-zero)."""
    from hydrocreep.report.streamed import streamed_document

    strict_waivers, ratchet, exit_zero = gate
    adoption = {"strict_waivers": strict_waivers, "baseline": options.baseline_points, "root": options.root,
                "ratchet": ratchet, "exit_zero": exit_zero, "config": options.config,
                "config_min_margin": options.config_min_margin, "severities": options.severities}

    judging = {"min_margin": options.min_margin, "extends_root": options.extends_root, "exclude": options.exclude,
               "advise": advise, "fidelity": options.fidelity, "max_creep_probability": options.max_creep_probability,
               "map_chunks": map_chunks}
    return streamed_document(output_format, paths, judging, adoption, check, options.units)


def _write_streamed(document: "Written", output_format: str, quiet: bool, color: str) -> int:
    """A document judged in chunks to standard output, then its problems; the exit code."""
    from hydrocreep.report.text import render_problems
    from hydrocreep.report.workflow_log import guarded_output

    with guarded_output(always=output_format == "github"):
        document.write(sys.stdout)
        render_problems(document.report, _console(True, color), quiet)
    return document.report.exit_code


def _render(report: "JudgeReport", output_format: str, output: str | None, units: str | None, quiet: bool,
            step_summary: str | None, out: "Console", err: "Console") -> None:
    """The report in its format, to standard output or ``output``, the tables to the terminal."""
    from hydrocreep.report.outputs import STDOUT, append_atomically, write_output
    from hydrocreep.report.registry import reporter
    from hydrocreep.report.text import render_problems, render_text
    from hydrocreep.report.unit_systems import using

    to_file = output is not None and output != STDOUT
    if not reporter(output_format).document:
        render_text(report, out, err, quiet=quiet, groups=output_format == "github", units=units)
        if output_format == "github":
            from hydrocreep.report.github import render_github
            from hydrocreep.report.workflow_log import write_commands

            sys.stdout.flush()
            with using(units):
                write_commands(render_github(report), out.file)
            summary = reporter("markdown").render(report, units)
            if step_summary:
                append_atomically(step_summary, summary, "GITHUB_STEP_SUMMARY")
            if output is not None:
                _emit(summary, output)
        elif to_file:
            write_output(cast(str, output), _plain_text(report, quiet, units), "--output")
    else:
        rendered = reporter(output_format).render(report, units)
        if not to_file:
            sys.stdout.write(rendered)
            render_problems(report, err, quiet)
        else:
            write_output(cast(str, output), rendered, "--output")
            render_text(report, out, err, quiet=quiet, units=units)


def _write_reports(report: "JudgeReport", requests: list[tuple[str, str]], units: str | None, quiet: bool) -> None:
    """Each ``--report FORMAT=FILE``: the bytes ``--format FORMAT --output FILE`` would write."""
    from hydrocreep.report.outputs import write_output
    from hydrocreep.report.registry import reporter

    for name, path in requests:
        text = _plain_text(report, quiet, units) if name == "text" else reporter(name).render(report, units)
        write_output(path, text, f"--report {name}")


def _report_label(name: str, path: str, requests: list[tuple[str, str]]) -> str:
    """How messages name a ``--report``: ``--report sarif``, with its file where two write one format."""
    return f"--report {name}" if sum(other == name for other, _ in requests) == 1 else f"--report {name}={path}"


def _plain_text(report: "JudgeReport", quiet: bool, units: str | None) -> str:
    """The text report as ``--output FILE`` writes it: no colour, the tables and the problems."""
    from io import StringIO

    from hydrocreep.report.text import render_text

    buffer = StringIO()
    render_text(report, _console(file=buffer), _console(file=buffer), quiet=quiet, units=units)
    return buffer.getvalue()
