"""The spec's ``transformer:`` section: the machine's geometry, inertia, oil volume, friction and
losses (each field, its units and bounds from :mod:`hydrocreep.model.parameters`, through
:mod:`hydrocreep.specfile.sections`)."""

from typing import TYPE_CHECKING

from hydrocreep.model.parameters import BY_PATH
from hydrocreep.specfile.sections import QuantitySection

__all__ = ["MAX_PISTONS", "LossCoefficients", "PortWrapAngles", "TransformerSpec"]


#: Most pistons a spec may give (:mod:`hydrocreep.model.parameters`): axial-piston machines have 5 to
#: 13; the bound keeps a typo (a number of hundreds of digits) from reaching the solver.
MAX_PISTONS = int(BY_PATH["transformer.pistons"].high)


class PortWrapAngles(QuantitySection):
    """Effective wrap angles of the valve-plate ports, alpha_A, alpha_B, alpha_T (Eq. 1)."""

    section = "transformer.port_wrap_angles"
    if TYPE_CHECKING:  # the registry's fields, as a type checker reads them
        A: float
        B: float
        T: float


class LossCoefficients(QuantitySection):
    """Loss coefficients of the friction and leakage models (Eq. 4, 5, 8), dimensionless."""

    section = "transformer.loss_coefficients"
    if TYPE_CHECKING:  # the registry's fields, as a type checker reads them
        viscous: float
        mechanical: float
        leakage: float


class TransformerSpec(QuantitySection):
    """The machine: geometry, inertia, oil volume, friction and losses."""

    section = "transformer"
    if TYPE_CHECKING:  # the registry's fields, as a type checker reads them
        pistons: int
        piston_diameter: float
        pitch_radius: float
        swash_inclination: float
        port_wrap_angles: PortWrapAngles
        rotor_inertia: float
        fluid_volume: float
        static_friction_torque: float
        coulomb_friction_torque: float | None = None
        loss_coefficients: LossCoefficients
