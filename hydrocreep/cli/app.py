"""The ``hydrocreep`` command line: a thin layer over the library and the reporters.

Every subcommand follows one grammar: a spec path (``-`` reads standard input), ``--format``
with ``text`` and ``json`` at least, ``--output FILE`` (``-`` is standard output), ranges
written ``A..B UNIT`` or ``A UNIT..B UNIT``, and ``-h`` for help. Errors of any kind exit with
2 and one line on stderr (see :func:`_command`).

Exit codes of ``judge``: 0 every point passed, 1 a point failed the gate, 2 some input could
not be read or validated (the other files are still judged).
"""

import gc

from hydrocreep.cli import (
    breakaway,
    critical_line,
    fit,
    fit_map,
    init,
    judge,
    nameplate,
    schema,
    simulate,
    sweep,
    uncertainty,
    verify,
)
from hydrocreep.cli.base import app, register

# the commands, in the order the help lists them
for _command in (judge.judge, nameplate.nameplate, uncertainty.uncertainty, sweep.sweep, critical_line.critical_line,
                 simulate.simulate, fit.fit, fit_map.fit_map, breakaway.breakaway, verify.verify, schema.schema,
                 init.init):
    register(_command)

__all__ = ["app", "main"]


#: The collector's first-generation threshold for a command (Python's default is 700). A judge of
#: a folder keeps every spec it reads, tens of thousands of long-lived objects, and the default
#: collected them over and over: a fifth of judging 1,000 specs (benchmarks/run.py). The objects
#: are acyclic data, so collecting less often costs little memory.
GC_THRESHOLD = (50_000, 20, 20)


def main() -> None:
    """The console script ``hydrocreep``: the application, with the garbage collector's thresholds of :data:`GC_THRESHOLD`."""
    gc.set_threshold(*GC_THRESHOLD)
    app()

