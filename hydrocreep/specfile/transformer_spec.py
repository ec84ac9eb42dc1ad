"""The spec's ``transformer:`` section: the machine's geometry, inertia, oil volume, friction and
losses (each field's units and bounds from :mod:`hydrocreep.model.parameters`)."""

from typing import Annotated

from pydantic import Field, StrictInt

from hydrocreep.model.parameters import BY_PATH
from hydrocreep.specfile.fields import declared
from hydrocreep.specfile.spec_model import SpecModel

__all__ = ["MAX_PISTONS", "LossCoefficients", "PortWrapAngles", "TransformerSpec"]


#: Most pistons a spec may give (:mod:`hydrocreep.model.parameters`): axial-piston machines have 5 to
#: 13; the bound keeps a typo (a number of hundreds of digits) from reaching the solver.
MAX_PISTONS = int(BY_PATH["transformer.pistons"].high)


class PortWrapAngles(SpecModel):
    """Effective wrap angles of the valve-plate ports, alpha_A, alpha_B, alpha_T (Eq. 1)."""

    A: Annotated[float, declared("transformer.port_wrap_angles.A")]
    B: Annotated[float, declared("transformer.port_wrap_angles.B")]
    T: Annotated[float, declared("transformer.port_wrap_angles.T")]


class LossCoefficients(SpecModel):
    """Loss coefficients of the friction and leakage models (Eq. 4, 5, 8), dimensionless."""

    viscous: Annotated[float, declared("transformer.loss_coefficients.viscous")]
    mechanical: Annotated[float, declared("transformer.loss_coefficients.mechanical")]
    leakage: Annotated[float, declared("transformer.loss_coefficients.leakage")]


class TransformerSpec(SpecModel):
    """The machine: geometry, inertia, oil volume, friction and losses."""

    pistons: Annotated[StrictInt, Field(ge=1, le=MAX_PISTONS, description="N, number of pistons")]
    piston_diameter: Annotated[float, declared("transformer.piston_diameter")]
    pitch_radius: Annotated[float, declared("transformer.pitch_radius")]
    swash_inclination: Annotated[float, declared("transformer.swash_inclination")]
    port_wrap_angles: PortWrapAngles
    rotor_inertia: Annotated[float, declared("transformer.rotor_inertia")]
    fluid_volume: Annotated[float, declared("transformer.fluid_volume")]
    static_friction_torque: Annotated[float, declared("transformer.static_friction_torque")]
    coulomb_friction_torque: Annotated[float, declared(
        "transformer.coulomb_friction_torque", "omit to use Eq. 4 at the start state")] | None = None
    loss_coefficients: LossCoefficients
