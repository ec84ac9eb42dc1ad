"""What the study's quantile sentence claims: which model its numbers are from where the verdicts
are another's, and over how many units (red team: at ``--fidelity piston`` the table said 100 %
creep and the sentence, from the closed form, that 99 % of units run without creep above 42.1 L/min)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from test_uncertainty_causes import study_outputs

from conftest import CONFIGS
from hydrocreep.studies.uncertainty import uncertainty

TOLERANCED = CONFIGS / "prototype-tolerances.yaml"
L_PER_MIN = 1e-3 / 60.0


def test_at_piston_fidelity_the_closed_forms_numbers_are_named_as_such() -> None:
    """At ``piston`` every unit of the prototype's tolerances creeps at its worst angle (P(creep)
    100 %), while the margin and flow quantiles are the closed form's: those of the linear study
    of the same seed, which judges the same draws (hydrocreep.studies.uncertainty.uncertainty),
    compared here. The sentence and the table must then say the closed form, never state a
    lowest stable flow above which units run without creep as if it were the verdicts'."""
    document, text = study_outputs(TOLERANCED, "--samples", "20", "--fidelity", "piston")
    linear = uncertainty(TOLERANCED, samples=20, fidelity="linear")
    assert "Z/Z₀ and Q_BL by the paper's closed form" in text
    assert "Q_BL 99 % ┃" in text and "closed form ┃" in text   # the column's header, a line below its name
    for entry, closed in zip(document["points"], linear.points):
        assert entry["creep_probability"] == 1.0 and entry["quantiles_fidelity"] == "linear"
        assert entry["lowest_stable_flow_samples"] == 20
        assert [entry["lowest_stable_flow_quantiles"][k] for k in ("0.01", "0.5", "0.99")] == pytest.approx(
            [float(closed.lowest_stable_flow_quantiles[k]) for k in (0, 2, 4)], rel=1e-12)
        flow = f"{entry['lowest_stable_flow_quantiles']['0.99'] / L_PER_MIN:.3g} L/min"
        assert re.search(rf"{entry['point']}: too few units for a 99 % quantile \(20 have a lowest stable flow\); "
                         rf"the highest is {re.escape(flow)} \([0-9.]+ rpm\) in the paper's closed form "
                         r"\(Eq\. 36; the verdicts are the discrete pistons'\)", text), text
    assert "run without creep above" not in text


@pytest.mark.parametrize(("fidelity", "model"), [("linear", "linear"), ("nonlinear", "nonlinear")])
def test_where_the_quantiles_are_the_verdicts_model_nothing_is_added(fidelity: str, model: str) -> None:
    """At ``linear`` (the closed form's verdicts and quantiles) and the default ``nonlinear`` (the
    engine's, each draw's lowest stable flow bisected on it) the verdicts and the quantiles are of
    one model: the sentence is the plain one, and the JSON says which model the quantiles are of."""
    document, text = study_outputs(TOLERANCED, "--samples", "150", "--fidelity", fidelity)
    for entry in document["points"]:
        assert entry["quantiles_fidelity"] == model and entry["lowest_stable_flow_samples"] == 150
        flow = f"{entry['lowest_stable_flow_quantiles']['0.99'] / L_PER_MIN:.3g} L/min"
        assert f"{entry['point']}: 99 % of units run without creep above {flow}" in text
    assert "closed form (Eq. 36" not in text and "closed form ┃" not in text and "too few" not in text


def test_the_99_percent_line_needs_100_units_with_a_flow() -> None:
    """The empirical 99 % quantile (numpy's inverted_cdf, the study's) of fewer than 100 values is
    their largest (the ceil(0.99 n)-th of n is the n-th for n <= 99), which says nothing of 99 %
    of units: checked on numbers of numpy's own, then the study of 99 units says the highest of
    them, the one of 100 the quantile."""
    rng = np.random.default_rng(7)
    few, enough = rng.random(99), rng.random(100)
    assert np.quantile(few, 0.99, method="inverted_cdf") == few.max()
    assert np.quantile(enough, 0.99, method="inverted_cdf") < enough.max()
    for samples, said in ((99, "too few units for a 99 % quantile (99 have a lowest stable flow); the highest is"),
                          (100, "99 % of units run without creep above")):
        document, text = study_outputs(TOLERANCED, "--samples", str(samples), "--fidelity", "linear")
        for entry in document["points"]:
            flow = f"{entry['lowest_stable_flow_quantiles']['0.99'] / L_PER_MIN:.3g} L/min"
            assert f"{entry['point']}: {said} {flow}" in text, text


def test_the_line_counts_the_units_it_is_over(tmp_path: Path) -> None:
    """T_s = 2.5 N*m with T_c uniform on 2 +- 1 N*m: the units whose friction data contradict each
    other (T_c >= T_s) have no start-up, so no lowest stable flow: the quantiles are over the
    others, samples less the invalid-friction count, and the sentence says so."""
    (tmp_path / "prototype.yaml").write_text((CONFIGS / "prototype.yaml").read_text())
    path = tmp_path / "contradicting.yaml"
    path.write_text("extends: prototype.yaml\ntransformer:\n  static_friction_torque: 2.5 N*m\ntolerances:\n"
                    "  transformer.coulomb_friction_torque: {distribution: uniform, half_width: 1 N*m}\n")
    document, text = study_outputs(path, "--samples", "400", "--fidelity", "linear")
    for entry in document["points"]:
        units = 400 - entry["not_starting_causes"]["invalid-friction"]
        assert 100 <= units < 400 and entry["lowest_stable_flow_samples"] == units
        assert f"{entry['point']}: 99 % of the {units:,} units that have a lowest stable flow run without creep" in text
