"""The spec's ``load:`` section (the load every command judges against), ``simulation:``
(the options of ``hydrocreep simulate``: its friction and its load) and ``supply:`` (how P_A
rises when the machine is switched on); a throttle's size is read here, its law is
:mod:`hydrocreep.model.loads`'s."""

from typing import Annotated, Literal

from pydantic import Field, model_validator

from hydrocreep.model.modes import Cavitation
from hydrocreep.specfile.fields import number, quantity
from hydrocreep.specfile.spec_model import SpecModel

__all__ = ["DeclaredLoadSpec", "FrictionSpec", "LoadSpec", "SimulationSpec", "SupplySpec"]


class FrictionSpec(SpecModel):
    """Sliding friction for ``hydrocreep simulate``: ``coulomb`` (the paper's Eq. 4 + 5) or
    ``stribeck`` (T_s at rest falling to the Coulomb level over ``stribeck_speed``)."""

    model: Literal["coulomb", "stribeck"] = "coulomb"
    stribeck_speed: Annotated[float, quantity("angular speed", "speed over which the friction falls from T_s")] | None = None
    exponent: Annotated[float, number("shape exponent of the Stribeck curve", exclusive_minimum=True)] = 2.0

    @model_validator(mode="after")
    def _speed_for_stribeck(self) -> "FrictionSpec":
        if self.model == "stribeck" and self.stribeck_speed is None:
            raise ValueError("a stribeck friction needs 'stribeck_speed' (such as '20 rpm')")
        return self


class _ThrottleSize(SpecModel):
    """The size of a throttle valve Q_B = K sqrt(P_B): K given (``coefficient``) or sized by one
    rated (flow, pressure) pair; shared by the simulated and the declared load."""

    coefficient: Annotated[float, quantity("throttle coefficient", "throttle: K in Q_B = K sqrt(P_B)")] | None = None
    rated_flow: Annotated[float, quantity("volume flow", "throttle: flow at the rated pressure")] | None = None
    rated_pressure: Annotated[float, quantity("pressure", "throttle: pressure drop at the rated flow")] | None = None

    def _check_throttle(self, throttle: bool) -> None:
        """A throttle is sized by its coefficient or by one rated (flow, pressure) pair."""
        pair = self.rated_flow is not None or self.rated_pressure is not None
        if throttle:
            if self.coefficient is not None and pair:
                raise ValueError("give the throttle either 'coefficient' or 'rated_flow' and 'rated_pressure', "
                                 "not both")
            if self.coefficient is None and (self.rated_flow is None or self.rated_pressure is None):
                raise ValueError("a throttle load needs 'coefficient', or 'rated_flow' and 'rated_pressure'")

    @property
    def throttle_coefficient(self) -> float:
        """K [m^3/s/Pa^0.5]: as given, or Q_rated / sqrt(P_rated)."""
        if self.coefficient is not None:
            return self.coefficient
        assert self.rated_flow is not None and self.rated_pressure is not None  # _check_throttle's pair
        from hydrocreep.model.loads import rated_throttle_coefficient

        return rated_throttle_coefficient(self.rated_flow, self.rated_pressure)


class LoadSpec(_ThrottleSize):
    """The load at port B for ``hydrocreep simulate``: the operating point's ``flow`` demand, or
    a ``throttle`` valve Q_B = K sqrt(P_B), with K given (``coefficient``) or sized by one rated
    (flow, pressure) pair."""

    model: Literal["flow", "throttle"] = "flow"

    @model_validator(mode="after")
    def _one_way_to_size_the_throttle(self) -> "LoadSpec":
        self._check_throttle(self.model == "throttle")
        return self


class SimulationSpec(SpecModel):
    """Options of ``hydrocreep simulate`` (the command line overrides the duration)."""

    duration: Annotated[float, quantity("time", "simulated time after breakaway")] = 0.5
    friction: FrictionSpec = Field(default_factory=FrictionSpec)
    load: LoadSpec = Field(default_factory=LoadSpec)


class DeclaredLoadSpec(_ThrottleSize):
    """The load at port B that ``judge`` and every command judge against: ``constant-flow`` (the
    paper's: each operating point's ``load_flow``) or ``throttle`` (the test rig's: Q_B = K
    sqrt(P_B), K given as ``coefficient`` or sized by a rated flow and pressure)."""

    type: Literal["constant-flow", "throttle"] = "constant-flow"
    cavitation: Literal["cavity", "clamp"] | None = Field(
        None, description="constant-flow load: what happens while the load pressure is at tank pressure: "
                          "'cavity' (default) the load keeps drawing its flow and the void must refill "
                          "(mass-conserving); 'clamp' the load takes only what the rotor delivers")

    @model_validator(mode="after")
    def _sized(self) -> "DeclaredLoadSpec":
        self._check_throttle(self.type == "throttle")
        if self.type == "constant-flow" and (self.coefficient is not None or self.rated_flow is not None
                                             or self.rated_pressure is not None):
            raise ValueError("a constant-flow load takes no throttle size; write type: throttle")
        if self.type == "throttle" and self.cavitation is not None:
            raise ValueError("a throttle load takes no cavitation model: its orifice passes no flow at zero "
                             "load pressure, so the load pressure never falls below it")
        return self

    @property
    def cavitation_model(self) -> Cavitation:
        """How the engines hold a load pressure at 0 (:data:`hydrocreep.model.modes.CAVITATION_MODES`):
        the declared model, ``cavity`` by default; a throttle needs none (``cavity``: the engines
        never reach it)."""
        return Cavitation(self.cavitation or "cavity")


class SupplySpec(SpecModel):
    """The spec's ``supply:`` section: how P_A reaches the points' supply pressure when the
    machine is switched on. ``time_constant``: a first-order rise from the tank's pressure,
    ``P_A(t) = P_set (1 - exp(-t/tau))`` (a pump or valve that cannot reach its set value at once,
    the paper's Sec. III.C.2, conclusion 4); ``simulate`` starts the rotor at rest under it on the
    exact engine (docs/derivations.md, section 25)."""

    time_constant: Annotated[float, quantity("time", "first-order rise of the supply pressure from the tank's")]
