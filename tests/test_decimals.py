"""hydrocreep.report.decimals writes exactly Python's repr of each float (empty where not finite)."""

from __future__ import annotations

import numpy as np
import pytest

from hydrocreep.report.decimals import decimal_columns


def reference(columns: list[np.ndarray]) -> list[str]:
    return [",".join(repr(v) if np.isfinite(v) else "" for v in row) for row in np.column_stack(columns).tolist()]


def random_doubles(rng: np.random.Generator, count: int) -> np.ndarray:
    """Uniform random bit patterns: every exponent (subnormals included), both signs, and the
    patterns that are inf and NaN."""
    return rng.integers(0, 2**64, size=count, dtype=np.uint64).view(np.float64)


@pytest.mark.slow
def test_random_bit_patterns_are_written_as_repr_writes_them() -> None:
    rng = np.random.default_rng(20261214)
    columns = [random_doubles(rng, 200_000) for _ in range(4)]
    columns[2][::97] = np.nan
    columns[3][::89] = -np.inf
    assert decimal_columns(columns) == reference(columns)


@pytest.mark.parametrize("low, high", [(-12.0, -2.0), (-6.0, -3.0), (-10.0, -8.0), (14.0, 18.0)])
@pytest.mark.slow
def test_magnitudes_about_the_edges_of_the_repr_band(low: float, high: float) -> None:
    """Where orjson's text and repr's differ (below 1e-4, down to 1e-9) and where repr turns to
    exponents (1e16): log-uniform values of both signs, with the edges themselves."""
    rng = np.random.default_rng(int(abs(1000 * low + high)))
    values = np.sign(rng.standard_normal(100_000)) * 10.0 ** rng.uniform(low, high, 100_000)
    edges = np.array([1e-9, 1e-5, 1e-4, 1e16, 0.0, -0.0, 5e-324, np.finfo(float).max, 1.0, 100.0])
    with np.errstate(over="ignore"):   # the largest float's next is inf, written empty
        edges = np.concatenate([edges, np.nextafter(edges, 0.0), np.nextafter(edges, np.inf), -edges])
    column = np.concatenate([values, edges])
    plain = np.linspace(1.0, 2.0, column.size)
    columns = [plain, column, plain[::-1]]
    assert decimal_columns(columns) == reference(columns)


def test_columns_that_repeat_and_columns_in_the_band_keep_their_order() -> None:
    """A repeating column in the band (written once per distinct value), a distinct one in the
    band, plain ones between them and a single column alone."""
    n = 5_000
    rng = np.random.default_rng(7)
    repeating = np.resize(np.array([2.2963787038015865e-05, -4.592757407603173e-05, np.nan]), n)
    distinct = rng.uniform(1e-6, 9e-5, n)
    plain = rng.standard_normal(n) * 1e6
    columns = [plain, repeating, plain * 3, plain * 5, distinct, repeating[::-1], plain / 7]
    assert decimal_columns(columns) == reference(columns)
    assert decimal_columns([distinct]) == reference([distinct])
    assert decimal_columns([plain]) == reference([plain])
    assert decimal_columns([np.empty(0), np.empty(0)]) == []
