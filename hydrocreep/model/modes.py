"""The modes of the engines and studies as enums, in a module of their own so that the command
line can offer them without importing the engines. Each is a :class:`enum.StrEnum`: a member is
equal to its value, so a spec, a command-line option or JSON may give the value and the code
compares members; the tuples of values are what messages and ``--help`` list."""

from __future__ import annotations

import enum
from typing import TypeVar

from hydrocreep.errors import InputError

__all__ = ["CAVITATION_MODES", "FIDELITIES", "MODELS", "SAMPLERS", "UNIT_SYSTEMS", "Cavitation", "Fidelity", "FrictionLaw",
           "LoadModel", "Model", "Sampler", "mode"]

_Mode = TypeVar("_Mode", bound=enum.StrEnum)


class Model(enum.StrEnum):
    """The engine of ``simulate``."""

    STICK_SLIP = "stick-slip"  #: static friction (the exact engine)
    LINEAR = "linear"          #: the paper's linear closed form
    PISTON = "piston"          #: discrete pistons (the numerical engine)


class Cavitation(enum.StrEnum):
    """What the engines do where Eq. 10 would take the load pressure below tank pressure
    (:mod:`hydrocreep.engines.exact`)."""

    CAVITY = "cavity"  #: P_B held at 0 until the void the load drew is refilled (mass-conserving)
    CLAMP = "clamp"    #: P_B held at 0 only until the rotor delivers the demand (a load that yields)
    IGNORE = "ignore"  #: the paper's linear model as written (P_B may go negative)


class Fidelity(enum.StrEnum):
    """What judges a point: the closed form, the exact engine, or the discrete pistons."""

    LINEAR = "linear"
    NONLINEAR = "nonlinear"
    PISTON = "piston"


#: The fidelity a judgement uses unless told otherwise: the exact engine of the declared load
#: (docs/derivations.md section 12), the best physics a gate over a folder can afford; the
#: paper's closed form (``linear``) is reported beside it and gates on request.
DEFAULT_FIDELITY = Fidelity.NONLINEAR


class Sampler(enum.StrEnum):
    """How an uncertainty study draws its uniform numbers."""

    RANDOM = "random"
    SOBOL = "sobol"
    LHS = "lhs"


class FrictionLaw(enum.StrEnum):
    """The sliding friction of the numerical engine (:class:`hydrocreep.engines.numerical.Friction`)."""

    COULOMB = "coulomb"    #: Eq. 4 + 5, as Eq. 12
    STRIBECK = "stribeck"  #: T_s at rest falling to the Coulomb level over a Stribeck speed


class LoadModel(enum.StrEnum):
    """The load at port B in the numerical engine (:class:`hydrocreep.engines.numerical.Load`)."""

    FLOW = "flow"          #: the operating point's flow demand Q_B
    THROTTLE = "throttle"  #: a throttle valve, Q_B = K sqrt(P_B)


def mode(kind: type[_Mode], value: str, what: str, separator: str = ", not") -> _Mode:
    """The member of ``kind`` that a user's ``value`` names (a member passes through), for the
    edges that take plain strings; an unknown value is an :class:`InputError` naming ``what``
    and the allowed values, ``separator`` joining them to the value given.

    Parameters
    ----------
    kind
        the enumeration
    value
        the user's string, or a member of ``kind``
    what
        what the value chooses, for the message
    separator
        the words between the allowed values and the value given, in the message

    Returns
    -------
    member : _Mode
        of ``kind``
    """
    try:
        return kind(value)
    except ValueError:
        allowed = ", ".join(member.value for member in kind)
        raise InputError(f"{what} is one of {allowed}{separator} {value!r}") from None


MODELS: tuple[str, ...] = tuple(m.value for m in Model)
CAVITATION_MODES: tuple[str, ...] = tuple(m.value for m in Cavitation)
FIDELITIES: tuple[str, ...] = tuple(m.value for m in Fidelity)
SAMPLERS: tuple[str, ...] = tuple(m.value for m in Sampler)
#: The unit systems a report can give its numbers in (:mod:`hydrocreep.report.unit_systems`).
UNIT_SYSTEMS: tuple[str, ...] = ("si", "engineering", "imperial")
