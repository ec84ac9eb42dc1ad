"""The table of every declared quantity (:mod:`hydrocreep.model.parameters`) for docs/quantities.md."""

from __future__ import annotations

import math

from hydrocreep.model.parameters import QUANTITIES, Quantity

__all__ = ["quantities_markdown"]


def _interval(q: Quantity) -> str:
    low = f"{float(q.shown(q.low)):.6g}" if math.isfinite(q.low) else "-inf"
    high = f"{float(q.shown(q.high)):.6g}" if math.isfinite(q.high) else "inf"
    return f"{'[' if q.low_included else '('}{low}, {high}{']' if q.high_included else ')'}"


def _typical(q: Quantity) -> str:
    if q.typical is None:
        return "-"
    low, high = (float(q.shown(v)) for v in q.typical)
    return f"{low:.3g} to {high:.3g}: {q.typical_source}"


def quantities_markdown() -> str:
    """Markdown: one row per quantity, its path, symbol, unit, valid interval (in the display
    unit), kind, roles and typical range with its source.

    Returns
    -------
    text : str
        the Markdown table
    """
    rows = ["| path | symbol | name | unit | valid interval | kind | roles | typical range (advice stays inside) |",
            "|---|---|---|---|---|---|---|---|"]
    for q in QUANTITIES:
        roles = ", ".join(sorted(q.roles)) or "-"
        rows.append(f"| `{q.path}` | {q.symbol} | {q.name}{' (' + q.equation + ')' if q.equation else ''} | "
                    f"{q.display_unit or '-'} | {_interval(q)} | {q.kind} | {roles} | {_typical(q)} |")
    return "\n".join(rows) + "\n"
