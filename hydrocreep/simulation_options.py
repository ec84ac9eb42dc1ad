"""The modes of the engines and studies as enums, in a module of their own so that the command
line can offer them without importing the engines. Each is a :class:`enum.StrEnum`: a member is
equal to its value, so a spec, a command-line option or JSON may give the value and the code
compares members; the tuples of values are what messages and ``--help`` list."""

from __future__ import annotations

import enum

__all__ = ["CAVITATION_MODES", "FIDELITIES", "MODELS", "SAMPLERS", "Cavitation", "Fidelity", "Model", "Sampler"]


class Model(enum.StrEnum):
    """The engine of ``simulate``."""

    STICK_SLIP = "stick-slip"  #: hybrid, static friction (the exact closed-form engine)
    LINEAR = "linear"          #: the paper's linear closed form
    PISTON = "piston"          #: discrete pistons (the numerical engine)


class Cavitation(enum.StrEnum):
    """What the engines do where Eq. 10 would take the load pressure below tank pressure
    (:mod:`hydrocreep.stick_slip`)."""

    CAVITY = "cavity"  #: P_B held at 0 until the void the load drew is refilled (mass-conserving)
    CLAMP = "clamp"    #: P_B held at 0 only until the rotor delivers the demand (a load that yields)
    IGNORE = "ignore"  #: the paper's linear model as written (P_B may go negative)


class Fidelity(enum.StrEnum):
    """What judges a point: the closed form, the exact engine, or the discrete pistons."""

    LINEAR = "linear"
    NONLINEAR = "nonlinear"
    PISTON = "piston"


class Sampler(enum.StrEnum):
    """How an uncertainty study draws its uniform numbers."""

    RANDOM = "random"
    SOBOL = "sobol"
    LHS = "lhs"


MODELS: tuple[str, ...] = tuple(m.value for m in Model)
CAVITATION_MODES: tuple[str, ...] = tuple(m.value for m in Cavitation)
FIDELITIES: tuple[str, ...] = tuple(m.value for m in Fidelity)
SAMPLERS: tuple[str, ...] = tuple(m.value for m in Sampler)
