"""The load changes of a run as one schedule (hydrocreep/model/demand.py), for every engine and the spec."""

from __future__ import annotations

import itertools

import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app
from hydrocreep.errors import InputError
from hydrocreep.model.demand import ordered_changes


def test_the_changes_come_in_time_order_whatever_the_order_given() -> None:
    changes = [(0.5, 2e-4, 0.0), (0.1, 3e-4, 0.15), (0.3, 1e-4, 0.1)]
    for order in itertools.permutations(changes):
        assert ordered_changes(order) == sorted(changes)


def test_two_changes_at_one_instant_are_refused_whatever_their_flows() -> None:
    # before, the higher flow won at a tie whichever came first: the user's order was lost
    for first, second in [(5e-4, 1.7e-4), (1.7e-4, 5e-4)]:
        with pytest.raises(InputError, match=r"two load changes at 0\.5 s"):
            ordered_changes([(0.5, first, 0.0), (0.5, second, 0.0)])


@pytest.mark.parametrize("start, over, following", [(0.1, 0.2, 0.3), (0.2, 0.1, 0.3), (0.4, 0.2, 0.6), (1.1, 2.2, 3.3)])
def test_a_ramp_ending_at_the_next_change_up_to_rounding_ends_there(start: float, over: float, following: float) -> None:
    assert start + over > following   # each case is one where the decimal sum rounds past the next change
    (time, _, ramp), _ = ordered_changes([(start, 1e-4, over), (following, 2e-4, 0.0)])
    assert time == start and time + ramp <= following
    assert ramp == pytest.approx(over, rel=1e-12)


def test_a_ramp_that_overlaps_the_next_change_is_refused() -> None:
    with pytest.raises(InputError, match="ends after the next load change starts"):
        ordered_changes([(0.1, 1e-4, 0.2000001), (0.3, 2e-4, 0.0)])


def simulate(*arguments: str) -> tuple[int, str]:
    result = CliRunner().invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--point", "rated", "--from-steady",
                                      *arguments])
    return result.exit_code, result.output


@pytest.mark.parametrize("model", ["stick-slip", "piston"])
def test_both_engines_take_a_ramp_that_ends_where_the_next_change_starts(model: str) -> None:
    code, output = simulate("--model", model, "--duration", "0.5 s", "--step", "0.1 s: 19 L/min over 0.2 s",
                            "--step", "0.3 s: 40 L/min")
    assert code == 0, output


@pytest.mark.parametrize("step, why", [
    ("0.9 s: 19 L/min over 0.5 s", "the ramp from 0.9 s over 0.5 s ends at or after the end of the run (1 s)"),
    ("2 s: 19 L/min", "the load step at 2 s is at or after the end of the run (1 s)"),
])
def test_a_change_not_over_within_the_run_is_refused(step: str, why: str) -> None:
    # before, a change past the end was dropped and a ramp cut by it reported as if it had ended
    code, output = simulate("--duration", "1 s", "--step", step)
    assert code == 2 and why in output and "Traceback" not in output


def test_a_spec_with_two_changes_at_one_instant_is_refused_at_its_point(tmp_path) -> None:
    text = (CONFIGS / "prototype.yaml").read_text().replace(
        "load_flow: 40 L/min}", "load_flow: 40 L/min, load_steps: [{at: 0.5 s, load_flow: 30 L/min}, "
        "{at: 0.5 s, load_flow: 19 L/min, over: 20 ms}]}")
    spec = tmp_path / "tie.yaml"
    spec.write_text(text)
    result = CliRunner().invoke(app, ["simulate", str(spec), "--point", "rated", "--from-steady"])
    assert result.exit_code == 2
    assert f"{spec}:29: operating_points[1]: load_steps: two load changes at 0.5 s" in result.output


@pytest.mark.parametrize("text", ["0.5 s: 10 L/min over", "0.5 s: 10 L/min over ", "0.5 s: 10 L/min over  "])
def test_a_ramp_without_its_time_is_told_to_give_it(text: str) -> None:
    from hydrocreep.engines.load_changes import parse_load_step

    with pytest.raises(InputError, match="give the ramp time after 'over'"):
        parse_load_step(text)
