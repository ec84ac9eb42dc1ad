"""Progress of a long judgement or study on a person's terminal: what is done, of how many, and
the time left (rich.progress, on stderr).

The core reports its progress through a callback it is given, ``progress(done, total)``, and
imports nothing of the display; this module turns the calls into a bar. The bar appears only
once the work has run :data:`DELAY` seconds (work done sooner shows nothing), and is cleared
when the work ends (``transient``), so that what stays on the screen is the report alone. The
command line decides whether there is a bar at all: on a terminal only, never in a pipe, a CI
log or captured output, nor with ``--quiet`` or a JSON document on standard output.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from rich.console import Console

__all__ = ["DELAY", "Progress", "progress_display"]

#: Seconds of work before the bar appears [s].
DELAY = 2.0

class Progress(Protocol):
    """``progress(done, total)``: ``done`` of ``total`` (points, units, conditions) finished;
    ``what``, where the work goes in stages, the stage's (description, unit)."""

    def __call__(self, done: float, total: float, what: tuple[str, str] | None = None) -> None: ...


def _counts_column(unit: str, at_most: bool = False) -> Any:
    """The column ``12 of 40 points`` (``12 of at most 40 evaluations`` where the total is a
    bound the work may end below): whole counts with thousands separators."""
    from rich.progress import ProgressColumn
    from rich.text import Text

    class Counts(ProgressColumn):
        def render(self, task: Any) -> Text:
            total = "?" if task.total is None else f"{task.total:,.0f}"
            bound = "at most " if at_most else ""
            return Text(f"{task.completed:,.0f} of {bound}{total} {task.fields.get('unit', unit)}")

    return Counts()


#: The bar's widest and narrowest [columns]; narrower than this beside the description, the
#: description goes on a line of its own above the bar.
BAR_WIDTH, NARROWEST_BAR = 40, 10


def _fitted_bar(counts: Any, left: str, console: Console) -> Any:
    """A rich progress whose line fits ``console``'s width without cutting a count from its
    unit or a time from ``left``: the description, the bar, ``counts`` and the time left on
    one line where the bar keeps :data:`NARROWEST_BAR` columns there, else the description
    above the rest (a narrow terminal), the bar taking what the words leave."""
    from rich.console import Group
    from rich.progress import BarColumn, TimeRemainingColumn
    from rich.progress import Progress as Bar
    from rich.table import Column, Table
    from rich.text import Text

    remaining = TimeRemainingColumn()

    class Fitted(Bar):
        def get_renderables(self) -> Any:
            for task in self.tasks:
                told, when = counts.render(task), Text(f"{left} ") + remaining.render(task)
                words = [told, when]
                space = self.console.width - sum(piece.cell_len for piece in words) - len(words)
                described = Text(task.description, no_wrap=True, overflow="ellipsis")
                alone = space - described.cell_len - 1 < NARROWEST_BAR
                width = min(BAR_WIDTH, space if alone else space - described.cell_len - 1)
                cells = ([] if alone else [described]) + ([BarColumn(bar_width=width).render(task)] if width > 0 else [])
                line = Table.grid(*(Column(no_wrap=True, overflow="ellipsis") for _ in [*cells, *words]), padding=(0, 1))
                line.add_row(*cells, *words)
                yield Group(described, line) if alone else line

    return Fitted(console=console, transient=True)


@contextlib.contextmanager
def progress_display(description: str, unit: str, console: Console | None, delay: float | None = None,
                     clock: Callable[[], float] = time.monotonic,
                     replaces: Callable[[], object] | None = None, at_most: bool = False) -> Iterator[Progress | None]:
    """A ``progress(done, total)`` callback that draws a bar on ``console`` (None: no bar, and
    the callback is None, so the core does no reporting at all): ``description``, the bar,
    ``done of total unit`` and the time left, shown once ``delay`` seconds (default
    :data:`DELAY`) have passed, as ``clock`` counts them. ``replaces`` stops what the console
    shows meanwhile (a spinner's ``stop``: a console draws one live display at a time).
    ``at_most``: the total is the most the work can take (a fit's evaluations), so the count
    says ``of at most`` and the time is the most left.

    Parameters
    ----------
    description
        what the bar counts
    unit
        the unit counted (``draws``, ``points``)
    console
        the rich Console to draw on, or None (no bar)
    delay
        the time before the bar shows, [s]; None: :data:`DELAY`
    clock
        the clock the delay is counted on, [s]
    replaces
        what to stop when the bar shows (a spinner's ``stop``), or None
    at_most
        whether the total is the most the work can take

    Yields
    ------
    progress : Progress | None
        ``progress(done, total)``, or None without a console
    """
    delay = DELAY if delay is None else delay
    if console is None:
        yield None
        return
    bar = _fitted_bar(_counts_column(unit, at_most), "left at most" if at_most else "left", console)
    task = bar.add_task(description, total=None, unit=unit)
    started = clock()
    shown = False
    stage: tuple[str, str] | None = None

    def progress(done: float, total: float, what: tuple[str, str] | None = None) -> None:
        """``done`` of ``total``; ``what``, a stage's own (description, unit) where the work
        is in stages (a new one starts its count and its time left afresh; None: the first)."""
        nonlocal shown, stage
        changed = what != stage
        if changed:
            stage = what
            named, counted = what if what is not None else (description, unit)
            bar.reset(task, total=total, description=named, unit=counted)
        bar.update(task, completed=done, total=total)
        if changed and shown:
            bar.refresh()   # a new stage is named at once, not at the next tick
        if not shown and clock() - started >= delay:
            if replaces is not None:
                replaces()
            bar.start()
            shown = True

    try:
        yield progress
    finally:
        if shown:
            bar.stop()
