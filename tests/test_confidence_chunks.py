"""``nameplate --confidence`` rates its units in chunks (hydrocreep.studies.nameplate._UNIT_CHUNK)
so that its memory does not grow with ``--samples``: each unit's worst is its own whatever
the chunk it is rated in."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import CONFIGS


@pytest.mark.parametrize("fidelity", ["linear", "nonlinear"])
def test_each_units_plate_is_the_same_in_any_chunk(fidelity: str) -> None:
    """Twelve units of the shipped tolerance spec (at 10 MPa, 30 deg and 40 degC, a one-point
    range, to be cheap), rated all together and in chunks of 5, 5 and 2: every unit's worst
    lowest stable speed and flow equal to the bit, at both fidelities (the engine's searches
    run per unit)."""
    from hydrocreep.model.modes import Sampler
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.draws import uniform_chunk
    from hydrocreep.studies.nameplate import _drawn_settings, _unit_plates, nameplate_rating, rating_ranges

    spec = load_spec(CONFIGS / "prototype-tolerances.yaml").spec
    ranges = rating_ranges(spec, (10e6, 10e6), (math.radians(30), math.radians(30)), (313.15, 313.15))
    nominal = nameplate_rating(spec, supply_pressure_range=ranges.supply_pressure, swash_angle_range=ranges.swash_angle,
                               temperature_range=ranges.temperature, rows=2, fidelity=fidelity)
    design = [t for t in spec.tolerance_list() if not t.condition]
    drawn = _drawn_settings(spec, design, uniform_chunk(Sampler.RANDOM, 0, 0, 12, len(design)))
    whole = _unit_plates(spec, nominal, ranges, drawn)
    parts = [_unit_plates(spec, nominal, ranges, [(q, values[a:b]) for q, values in drawn])
             for a, b in ((0, 5), (5, 10), (10, 12))]
    for k in (0, 1):
        assert np.array_equal(whole[k], np.concatenate([part[k] for part in parts]))
        assert np.unique(whole[k]).size > 1   # the units differ: the comparison is of twelve values
