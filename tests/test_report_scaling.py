"""The work of a report grows with the points it reports, not with their square: counted, not timed.

A judged point's notes are found once for that point (gate/notes.py). The JSON report once asked
each point for all of its design's notes and kept its own, so a spec of 10,000 points asked
10^8 times (minutes of a report that takes seconds). The count is asserted, for a spec of 60
points: each point's notes are looked up a bounded number of times, whatever the spec's size.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

import hydrocreep.gate.notes as notes
from hydrocreep.cli.app import app
from hydrocreep.report.registry import JUDGE_REPORTERS

REPO = Path(__file__).resolve().parent.parent


def spec_of(points: int, folder: Path) -> Path:
    """The prototype with ``points`` operating points at 10 to 40 L/min."""
    head = (REPO / "configs" / "prototype.yaml").read_text().split("operating_points:")[0]
    rows = "\n".join(f"  - {{name: p{k}, swash_angle: 30 deg, supply_pressure: 10 MPa, load_flow: {10 + k / 2} L/min}}"
                     for k in range(points))
    path = folder / "many.yaml"
    path.write_text(head + "operating_points:\n" + rows + "\n")
    return path


@pytest.mark.parametrize("report_format", sorted(name for name, r in JUDGE_REPORTERS.items() if r.document))
def test_each_points_notes_are_looked_up_a_bounded_number_of_times(tmp_path: Path, report_format: str,
                                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """60 points: at most 8 lookups of a point's notes per point and report (a quadratic report
    made 60 per point)."""
    spec = spec_of(60, tmp_path)
    calls = {"count": 0}
    original = notes._point_sites

    def counted(*arguments: object) -> object:
        calls["count"] += 1
        return original(*arguments)  # type: ignore[arg-type]

    monkeypatch.setattr(notes, "_point_sites", counted)
    result = CliRunner().invoke(app, ["judge", str(spec), "--fidelity", "linear", "--format", report_format])
    assert result.exit_code == 1, result.output   # the low flows creep
    assert 0 < calls["count"] <= 8 * 60
