"""The errors hydrocreep raises for its users, under one base class.

Everything the command line reports as "bad input" (exit code 2, a message and no traceback)
is a :class:`HydrocreepError`. Any other exception is a fault in hydrocreep itself: the
command line reports it as an internal error, also with exit code 2, never 0 or 1.

The classes also derive from the built-in exception that describes them (``ValueError``,
``OSError``, ...), so code that caught those before keeps working.
"""

from __future__ import annotations

__all__ = [
    "ArgumentError",
    "HydrocreepError",
    "InputError",
    "LimitError",
    "ModelDomainError",
    "OutputError",
]


class HydrocreepError(Exception):
    """Base of every error hydrocreep reports to its user (exit code 2 on the command line)."""


class InputError(HydrocreepError, ValueError):
    """A value given by the user (an option, a range, a point name) that cannot be used."""


class ArgumentError(InputError, TypeError):
    """An argument of a library call of the wrong type or value (``min_margin="1.2"``,
    ``samples=1.5``); ``argument`` names it, as the message does. Also a ``TypeError``, which
    such a call raised before."""

    def __init__(self, argument: str, message: str) -> None:
        self.argument = argument
        super().__init__(f"{argument}: {message}")


class ModelDomainError(HydrocreepError, ArithmeticError):
    """The model cannot be evaluated for these inputs: an intermediate result is not finite
    (an overflow), or the inputs lie outside the range where the model holds."""


class LimitError(HydrocreepError, RuntimeError):
    """The work or memory a request needs exceeds a documented limit, or an internal limit
    was reached before the answer was complete. No result is reported after one."""


class OutputError(HydrocreepError, OSError):
    """An output file that cannot or must not be written."""
