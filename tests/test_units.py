"""Unit parsing: the table of common units is pint's own, and both paths give identical floats."""

from __future__ import annotations

from fractions import Fraction

import pytest

from hydrocreep.specfile.unit_table import COMMON_UNITS
from hydrocreep.specfile.units import DIMENSIONS, UnitError, parse_quantity, parse_with_pint, registry


@pytest.mark.parametrize("unit", sorted(COMMON_UNITS))
def test_table_factor_is_pints(unit: str) -> None:
    dimension_name, factor = COMMON_UNITS[unit]
    dimension = DIMENSIONS[dimension_name]
    quantity = registry().Quantity(1, unit)
    assert quantity.check(dimension.pint_dimension) if dimension.pint_dimension else quantity.dimensionless
    assert Fraction(quantity.m_as(dimension.si_unit)) == Fraction(factor)  # exact, rational


NUMBERS = ["1", "20", "0.5", "1.7", "5.9e-10", "-35", "26", "1e5", "2.35E4", "3.14159", ".25", "7."]


@pytest.mark.parametrize("unit", sorted(COMMON_UNITS))
def test_table_and_pint_give_identical_values(unit: str) -> None:
    dimension = DIMENSIONS[COMMON_UNITS[unit][0]]
    for number in NUMBERS:
        for text in (f"{number} {unit}", f"  {number}   {unit} ", f"{number}\t{unit}"):
            assert parse_quantity(text, dimension) == parse_with_pint(text, dimension), text


def test_table_unit_of_the_wrong_dimension_gets_pints_message() -> None:
    with pytest.raises(UnitError, match="is not a volume flow"):
        parse_quantity("26 L", DIMENSIONS["volume flow"])
    with pytest.raises(UnitError, match="not a finite"):
        parse_quantity("1e400 mm", DIMENSIONS["length"])
