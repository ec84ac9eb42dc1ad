"""A point's suggestions kept as a row of its block's columns (hydrocreep.studies.suggestions):
made into the same Suggestion objects when read, in the row's order, the suggestions not kept
left out, equal to the list of them, pickled as them."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from hydrocreep.studies.suggestions import PointAdvice, Suggestion, SuggestionTable

PARAMETERS = ("transformer.rotor_inertia", "load_flow", "fluid.viscosity")
UNITS = ("kg*m^2", "m^3/s", "Pa*s")


def _table() -> SuggestionTable:
    """Two points of three parameters, each row in its own order, one suggestion of the second
    point not kept; the values chosen by hand (one with a float that a float32 would round)."""
    return SuggestionTable(
        PARAMETERS, UNITS,
        order=np.array([[2, 0, 1], [1, 2, 0]]),
        value=np.array([[0.05, 0.1 + 0.2, 1e-4], [3e-4, 0.02, 7.0]]),
        relative_change=np.array([[0.25, -0.5, 3.0], [0.1, -0.2, np.inf]]),
        reaches_gate=np.array([[True, True, False], [True, False, False]]),
        best_margin=np.array([[1.1, 1.1, 0.9], [1.1, 0.95, -np.inf]]),
        kept=np.array([[True, True, True], [True, True, False]]))


def _by_hand() -> list[list[Suggestion]]:
    return [[Suggestion("fluid.viscosity", 0.05, "Pa*s", 0.25, True, 1.1),
             Suggestion("transformer.rotor_inertia", 0.30000000000000004, "kg*m^2", -0.5, True, 1.1),
             Suggestion("load_flow", 1e-4, "m^3/s", 3.0, False, 0.9)],
            [Suggestion("load_flow", 3e-4, "m^3/s", 0.1, True, 1.1),
             Suggestion("fluid.viscosity", 0.02, "Pa*s", -0.2, False, 0.95)]]


def test_a_row_reads_as_the_suggestions_written_by_hand() -> None:
    table = _table()
    for point, expected in enumerate(_by_hand()):
        advice = PointAdvice(table, point)
        assert advice == expected and expected == advice   # either side of ==
        assert list(advice) == expected and len(advice) == len(expected)
        assert advice[0] == expected[0] and advice[-1] == expected[-1] and advice[:2] == expected[:2]
        assert all(type(s.value) is float and type(s.reaches_gate) is bool for s in advice)   # plain, as tolist gives
        assert [s.value for s in advice] == [s.value for s in expected]   # to the bit


def test_advice_differs_from_other_suggestions_and_is_unhashable_as_a_list() -> None:
    table = _table()
    assert PointAdvice(table, 0) != PointAdvice(table, 1)
    assert PointAdvice(table, 0) != _by_hand()[0][:2]
    assert PointAdvice(table, 0) != "not a sequence of suggestions"
    with pytest.raises(TypeError):
        hash(PointAdvice(table, 0))


def test_a_copy_is_another_sequence_of_the_same_suggestions() -> None:
    advice = PointAdvice(_table(), 1)
    unread = advice.copy()
    list(advice)   # read: made
    read = advice.copy()
    assert unread is not advice and read is not advice
    assert unread == read == advice == _by_hand()[1]


def test_advice_pickles_as_its_suggestions() -> None:
    advice = PointAdvice(_table(), 0)
    again = pickle.loads(pickle.dumps(advice))
    assert isinstance(again, PointAdvice) and again == _by_hand()[0]
    assert again._table is None   # the block's columns are not carried along


def test_advice_made_already_and_empty() -> None:
    assert PointAdvice.of(_by_hand()[1]) == _by_hand()[1]
    assert PointAdvice.of(()) == [] and len(PointAdvice.of(())) == 0
