"""The spec's ``operating_points:``: each start-up case, with the changes of its load flow during
``hydrocreep simulate``."""

from typing import TYPE_CHECKING, Annotated

from pydantic import Field, StrictStr, model_validator

from hydrocreep.specfile.fields import quantity
from hydrocreep.specfile.sections import QuantitySection
from hydrocreep.specfile.spec_model import SpecModel

__all__ = ["LoadStepSpec", "OperatingPointSpec"]


class LoadStepSpec(SpecModel):
    """A change of the load flow during ``hydrocreep simulate`` (:mod:`hydrocreep.engines.load_changes`)."""

    at: Annotated[float, quantity("time", "when the demand changes, from the start of the run", exclusive_minimum=False)]
    load_flow: Annotated[float, quantity("volume flow", "Q_B after the change", exclusive_minimum=False)]
    over: Annotated[float, quantity("time", "the change's ramp time: the demand goes linearly from its value at `at` to `load_flow` "
                   "over it; 0 for a step", exclusive_minimum=False)] = 0.0


class OperatingPointSpec(QuantitySection):
    """One start-up case: the swash angle and the steps of supply pressure and load flow."""

    section = "operating_points"
    name: Annotated[StrictStr, Field(min_length=1, description="name shown in reports")]
    if TYPE_CHECKING:  # the registry's fields, as a type checker reads them
        swash_angle: float
        supply_pressure: float
        load_flow: float | None = None
        temperature: float | None = None
        tank_pressure: float | None = None
    load_steps: list[LoadStepSpec] = Field(default_factory=list, description="changes of the load flow during "
                                           "hydrocreep simulate (the exact engine); a ramp ends before the next "
                                           "change starts")

    @model_validator(mode="after")
    def _ramps_end_in_turn(self) -> "OperatingPointSpec":
        from hydrocreep.errors import InputError
        from hydrocreep.model.demand import ordered_changes

        try:
            ordered_changes([(step.at, step.load_flow, step.over) for step in self.load_steps])
        except InputError as error:
            raise ValueError(f"load_steps: {error}") from None
        return self
