"""The limits both exact engines keep (:mod:`hydrocreep.engines.exact` on scalars,
:mod:`hydrocreep.engines.exact_batch` on arrays), declared once, in a module of their own so
that the batched engine does not import the scalar one (a judgement runs only the batched).
"""

from __future__ import annotations

__all__ = ["MAX_PERIODS_EXACT", "MAX_PHASES", "START_GUARD"]

#: Crossings closer than this (relative to the phase's time scale) to the phase start are the
#: start itself, where the signal is zero by construction.
START_GUARD = 1e-12
#: Most phases one simulation may have (about three per creep cycle); reaching it is an
#: error (:class:`~hydrocreep.errors.LimitError`), never a result.
MAX_PHASES = 1_000_000
#: Longest exact simulation, in natural periods 2 pi/omega_n of the point (``simulate``'s
#: duration, the switch-on's window): the exact engine's work grows with the creep cycles (a
#: few phases each).
MAX_PERIODS_EXACT = 250_000
