"""The nameplate's data sheet: the low-speed block as a table (use | floor | at | conditions),
a unit on every value, the smooth-running flow on the plate, and no number split from its
unit at 60 or 80 columns."""

from __future__ import annotations

import functools
import io
import itertools
import re
from types import SimpleNamespace

import numpy as np
import pytest

from conftest import CONFIGS
from hydrocreep.specfile.loader import load_spec
from hydrocreep.studies.nameplate import Rating

#: The unit words a number on the sheets is followed by.
UNITS = re.compile(r"^(MPa|L/min|deg|rpm|mPa\*s|%|s|ms|N\*m|kg\*m\^2)\b")


@functools.cache
def rating() -> Rating:
    """One nameplate of the prototype (10-20 s), shared by the tests."""
    from hydrocreep.studies.nameplate import nameplate_rating

    return nameplate_rating(load_spec(CONFIGS / "prototype.yaml").spec, rows=3)


def shown(width: int) -> str:
    from rich.console import Console

    from hydrocreep.report.nameplate import rating_renderables

    console = Console(file=io.StringIO(), width=width, color_system=None, legacy_windows=False)
    for renderable in rating_renderables(rating(), "BIT swash-plate-rotating prototype", None):
        console.print(renderable)
    return console.file.getvalue()


def split_from_unit(text: str) -> list[tuple[str, str]]:
    """Each place where a cell (or a line) ends in a number and the same cell's next line
    begins with a unit: ``8.000`` on one line, ``MPa`` on the next."""
    found = []
    lines = [re.split(r"[│┃]", line) for line in text.splitlines()]
    for above, below in itertools.pairwise(lines):
        for cell, under in zip(above, below, strict=False):
            if re.search(r"\d$", cell.strip()) and UNITS.match(under.strip()):
                found.append((cell.strip(), under.strip()))
    return found


def test_the_checker_finds_a_number_split_from_its_unit() -> None:
    assert split_from_unit("│ 8.000 – 21.00 │\n│ MPa          │") == [("8.000 – 21.00", "MPa")]
    assert not split_from_unit("│ 8.000–21.00 MPa │\n│ 30 deg        │")


@pytest.mark.slow
@pytest.mark.parametrize("width", [60, 80])
def test_no_number_is_split_from_its_unit_on_the_plate(width: int) -> None:
    text = shown(width)
    assert max(len(line) for line in text.splitlines()) <= width
    assert not split_from_unit(text), split_from_unit(text)
    assert "8.000–21.00 MPa" in text  # the supply pressure range, one group with its unit


@pytest.mark.slow
def test_the_low_speed_block_is_a_table_with_a_unit_on_every_value() -> None:
    from hydrocreep.report.nameplate import LOW_SPEED_COLUMNS, low_speed_block, render_rating_markdown

    assert LOW_SPEED_COLUMNS == ("use", "floor", "at", "conditions")
    rows = {row[0]: row for row in low_speed_block(rating())}
    assert list(rows) == ["start from standstill", "step down from low-flow", "step down from rated",
                          "ramp down from low-flow", "ramp down from rated", "smooth running"]
    assert rows["ramp down from rated"][1] == "0 s"  # the ramp-down time 0 with its unit
    assert rows["step down from low-flow"][1] == "12.65 L/min at 279.9 rpm"
    assert rows["start from standstill"][2] == "11.31 deg, 21.00 MPa"
    for _, floor, _, _ in rows.values():
        assert floor == "not given" or UNITS.match(floor.split(" ", 1)[1]), floor
    sheet = render_rating_markdown(rating(), "prototype", None)
    assert "| use | floor | at | conditions |" in sheet
    assert "| ramp down from rated | 0 s | 30.00 deg, 10.00 MPa |" in sheet
    for width in (80, 140):
        text = shown(width)
        assert " use " in text and " floor " in text and " conditions " in text


@pytest.mark.slow
def test_the_smooth_running_flow_is_on_the_plate() -> None:
    from hydrocreep.report.nameplate import render_rating_markdown

    smooth = rating().smooth
    flow = f"{smooth.flow * 60_000:.4g} L/min"
    plate = shown(100).split("╰")[0]  # the panel, above the tables
    assert f"Lowest smooth flow   {flow}" in plate
    assert f"| **Lowest smooth flow** | **{flow}" in render_rating_markdown(rating(), "prototype", None)


def floor_of(flow: float, reason: str = "") -> SimpleNamespace:
    """A step-down floor of one point as the engine gives it (flow [m^3/s], speed [rad/s])."""
    return SimpleNamespace(flow=np.array([flow]), speed=np.array([10.0]), reason=np.array([reason]))


def test_a_zero_step_down_floor_says_that_any_step_keeps_it_turning() -> None:
    from hydrocreep.model.modes import Cavitation
    from hydrocreep.report.load_changes import NO_STEP_DOWN_FLOOR, step_down_floor_text, step_down_floor_value

    assert step_down_floor_value(floor_of(0.0), 0) == NO_STEP_DOWN_FLOOR == "none (any step keeps it turning)"
    text = step_down_floor_text(floor_of(0.0), 0, 26 / 60_000, Cavitation("cavity"))
    assert text.startswith("step-down floor none (") and "0 L/min" not in text and "below it" not in text
    assert step_down_floor_value(floor_of(12.65 / 60_000), 0) == "12.65 L/min at 95.49 rpm"  # 10 rad/s = 95.49 rpm
