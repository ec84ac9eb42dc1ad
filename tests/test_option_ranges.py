"""Every numeric option of every command advertises the range it accepts: each closed end is
accepted and the number just outside it refused as the option's own error; an open end is refused
and the number just inside it accepted (issue: `critical-line --zeta-min` advertised
[0.0<=x<=1.0] but refused 0). The ranges are read from each option's help, as a person sees them."""

from __future__ import annotations

import math
import re
import types
import typing
from pathlib import Path

import pytest
import typer
import yaml
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

PROTOTYPE = str(CONFIGS / "prototype.yaml")
TOLERANCED = str(CONFIGS / "prototype-tolerances.yaml")
LOAD_FLOW = ["--param", "load_flow", "--range", "20..40 L/min"]
ONE_UNIT = ["--swash-angle", "30 deg", "--supply-pressure", "10 MPa", "--rows", "2", "-f", "json"]


def _one_tolerance(folder: Path) -> str:
    """The prototype's first point with one tolerance: the cheapest study with Sobol' indices."""
    data = yaml.safe_load(Path(PROTOTYPE).read_text())
    data["tolerances"] = {"transformer.rotor_inertia": {"distribution": "normal", "sigma": "5 %"}}
    data["operating_points"] = data["operating_points"][:1]
    path = folder / "one.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(path)


#: For each numeric option, the cheapest command line that uses it ({one}: the one-tolerance
#: spec), and the exit codes that accept it (judge exits 1 for a design that fails its gate).
#: An option's range is checked as the command line is read, before any engine runs: the
#: commands that judge run at the closed form (LINEAR), where an accepted end costs a fraction
#: of a second, not the exact engine's seconds to minutes (a creep-probability gate simulates
#: every unit it draws at nonlinear).
LINEAR = ["--fidelity", "linear"]
CONTEXTS: dict[tuple[str, str], tuple[list[str], set[int]]] = {
    ("judge", "--min-margin"): ([PROTOTYPE, *LINEAR], {0, 1}),
    ("judge", "--max-creep-probability"): ([TOLERANCED, *LINEAR], {0, 1}),
    ("judge", "--workers"): ([PROTOTYPE, *LINEAR], {0, 1}),
    ("judge", "--ratchet"): ([PROTOTYPE, *LINEAR], {0, 1}),
    ("nameplate", "--rows"): ([PROTOTYPE, "--swash-angle", "30 deg", "-f", "json", *LINEAR], {0}),
    ("nameplate", "--confidence"): (["{one}", "--samples", "100", *ONE_UNIT, *LINEAR], {0}),
    ("nameplate", "--samples"): (["{one}", "--confidence", "0.9", *ONE_UNIT, *LINEAR], {0}),
    ("nameplate", "--seed"): (["{one}", "--confidence", "0.9", "--samples", "100", *ONE_UNIT, *LINEAR], {0}),
    ("uncertainty", "--samples"): ([TOLERANCED, "-f", "json", *LINEAR], {0}),
    ("uncertainty", "--seed"): ([TOLERANCED, "--samples", "10", "-f", "json", *LINEAR], {0}),
    ("uncertainty", "--sensitivity-samples"): (["{one}", "--samples", "10", "--sensitivity", "-f", "json", *LINEAR], {0}),
    ("uncertainty", "--workers"): ([TOLERANCED, "--samples", "10", "-f", "json", *LINEAR], {0}),
    ("uncertainty", "--points"): ([TOLERANCED, "--samples", "1", *LOAD_FLOW, "-f", "json", *LINEAR], {0}),
    # the grid's advertised ends are the closed form's (MAX_SWEEP_POINTS); the engine's own limit,
    # MAX_ENGINE_SWEEP_POINTS, has its test in tests/test_sweep.py
    ("sweep", "--points"): ([PROTOTYPE, *LOAD_FLOW, "--fidelity", "linear"], {0}),
    ("sweep", "--points2"): ([PROTOTYPE, *LOAD_FLOW, "--points", "2", "--param2", "swash_angle", "--range2",
                              "20..40 deg", "--fidelity", "linear"], {0}),
    ("sweep", "--workers"): ([PROTOTYPE, "--param", "load_flow", "--values", "20 L/min, 30 L/min", *LINEAR], {0}),
    ("critical-line", "--zeta-min"): (["-f", "csv"], {0}),
    ("critical-line", "--zeta-max"): (["-f", "csv"], {0}),
    ("critical-line", "--points"): (["-f", "csv"], {0}),
    ("simulate", "--samples"): ([PROTOTYPE, "-f", "json"], {0}),
}

_TWO_SIDED = re.compile(r"^(?P<low>[-+\d.e]+)(?P<low_op><=|<)x(?P<high_op><=|<)(?P<high>[-+\d.e]+)$")
_ONE_SIDED = re.compile(r"^x(?P<op>>=|>|<=|<)(?P<end>[-+\d.e]+)$")


def numeric_options() -> list[tuple[str, str, type, str]]:
    """(command, option, int or float, its help) of every numeric option of the app."""
    group = typer.main.get_command(app)
    found = []
    for name, command in group.commands.items():
        context = command.make_context(name, [], resilient_parsing=True)
        for parameter in command.params:
            annotation = parameter.type_descriptor.annotation
            kinds = [a for a in typing.get_args(annotation) if a is not type(None)] or [annotation]
            if len(kinds) == 1 and kinds[0] in (int, float) and parameter.opts[0].startswith("--"):
                found.append((name, parameter.opts[0], kinds[0], parameter.get_help_record(context)[1]))
    return found


def advertised_ends(help_text: str, kind: type = float) -> list[tuple[float, bool, int]]:
    """The ends of the range in an option's help, read as ``kind``: (value, open, side), side -1
    for a lower end and +1 for an upper one."""
    ranges = [text for text in re.findall(r"\[([^\[\]]*)\]", help_text) for text in text.split("; ") if "x" in text
              and re.search(r"[<>]", text)]
    assert len(ranges) <= 1, help_text
    if not ranges:
        return []
    text = ranges[0]
    if match := _TWO_SIDED.match(text):
        return [(kind(match["low"]), match["low_op"] == "<", -1), (kind(match["high"]), match["high_op"] == "<", 1)]
    match = _ONE_SIDED.match(text)
    assert match, f"an unreadable range {text!r}"
    side = -1 if match["op"].startswith(">") else 1
    return [(kind(match["end"]), len(match["op"]) == 1, side)]


def _text(value: float, kind: type) -> str:
    return str(value) if kind is int else repr(float(value))


def _beside(value: float, kind: type, towards: int) -> float:
    """The next number of the option's kind from ``value`` towards ``towards`` (+1 or -1)."""
    return value + towards if kind is int else math.nextafter(value, towards * math.inf)


@pytest.fixture
def fake_cluster(monkeypatch: pytest.MonkeyPatch) -> None:
    """A dask.distributed stand-in that runs each chunk here: --workers 256 is checked by the
    cluster module as it is, without starting 256 processes."""
    import hydrocreep.studies.cluster as cluster

    class Future:
        def __init__(self, value: object, key: str) -> None:
            self.value, self.key = value, key

        def result(self) -> object:
            return self.value

    class Client:
        def __init__(self, *arguments: object, **options: object) -> None:
            pass

        def __enter__(self) -> Client:
            return self

        def __exit__(self, *exception: object) -> None:
            return None

        def submit(self, function, *arguments, key: str, **options: object) -> Future:
            return Future(function(*arguments), key)

    fake = types.SimpleNamespace(Client=Client, LocalCluster=Client, as_completed=iter)
    monkeypatch.setattr(cluster, "_distributed", lambda: fake)


#: Ends whose command takes minutes at its limit (100,000 units each searched over the rated
#: ranges; a 2 x 2,000,000 map's report): accepted with the work itself stubbed out, the
#: option's checks kept (the sweep's grid limit is compared with the advertised end below).
SLOW = {("nameplate", "--samples", 100_000), ("sweep", "--points2", 2_000_000)}


def test_every_numeric_option_is_known_here() -> None:
    options = {(command, option) for command, option, _, _ in numeric_options()}
    assert options == set(CONTEXTS), "a numeric option without a command line to try its range in CONTEXTS"


@pytest.mark.slow
def test_every_advertised_end_is_what_the_command_accepts(tmp_path: Path, fake_cluster: None,
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    import hydrocreep.studies.nameplate as rating

    real_confidence = rating.confidence_rating
    one = _one_tolerance(tmp_path)
    runner = CliRunner()
    failures = []
    for command, option, kind, help_text in numeric_options():
        base, accepting = CONTEXTS[(command, option)]
        base = [one if item == "{one}" else item for item in base]
        for end, is_open, side in advertised_ends(help_text, kind):
            inside = _beside(end, kind, -side) if is_open else end
            outside = end if is_open else _beside(end, kind, side)
            if (command, option, end) in SLOW:
                if command == "nameplate":  # the plate of 100 units stands for that of 100,000
                    monkeypatch.setattr(rating, "confidence_rating", lambda spec, nominal, ranges, level, samples,
                                        seed: real_confidence(spec, nominal, ranges, level, 100, seed))
                else:
                    from hydrocreep.studies.sweep import MAX_SWEEP_POINTS

                    assert end * 2 == MAX_SWEEP_POINTS  # the smallest --points (2) times this end
                    continue
            accepted = runner.invoke(app, [command, *base, option, _text(inside, kind)])
            monkeypatch.setattr(rating, "confidence_rating", real_confidence)
            if option in ("--zeta-min", "--zeta-max") and (side > 0) == (option == "--zeta-min"):
                # no --zeta-max lies above the largest number below 1, nor a --zeta-min below the smallest
                # positive one: refused as a pair (the default of the other), not as out of range
                if accepted.exit_code != 2 or "is not below --zeta-max" not in accepted.stderr:
                    failures.append(f"{command} {option} {_text(inside, kind)}: not refused as a pair: "
                                    f"{accepted.stderr.strip()[-200:]}")
            elif accepted.exit_code not in accepting:
                failures.append(f"{command} {option} {_text(inside, kind)}: exit {accepted.exit_code} "
                                f"{accepted.stderr.strip()[-200:]}")
            refused = runner.invoke(app, [command, *base, option, _text(outside, kind)])
            if refused.exit_code != 2 or "Invalid value for" not in refused.stderr or option not in refused.stderr:
                failures.append(f"{command} {option} {_text(outside, kind)} is not refused as out of range: exit "
                                f"{refused.exit_code} {refused.stderr.strip()[-200:]}")
    assert not failures, "\n".join(failures)


def test_the_ranges_are_read_as_typer_and_the_open_ends_write_them() -> None:
    assert advertised_ends("Rows.  [default: 25; 2<=x<=1000000]") == [(2.0, False, -1), (1e6, False, 1)]
    assert advertised_ends("Smallest damping ratio.  [0<x<1]  [default: 0.001]") == [(0.0, True, -1),
                                                                                    (1.0, True, 1)]
    assert advertised_ends("Pass.  [x>=0.0]") == [(0.0, False, -1)]
    assert advertised_ends("Units.  [default: 2000]") == []
