"""The spec's ``fluid:`` section: the oil's viscosity (one value, or its viscosity-temperature
line, :mod:`hydrocreep.model.viscosity`) and its elasticity."""

import functools
from typing import TYPE_CHECKING, Annotated, Any

from pydantic import Field, StrictStr, model_validator

from hydrocreep.specfile.fields import number, quantity
from hydrocreep.specfile.sections import QuantitySection

__all__ = ["FluidSpec"]


class FluidSpec(QuantitySection):
    """The oil: its viscosity, and either its bulk modulus or its compressibility.

    The viscosity is one dynamic ``viscosity``, or follows the oil's temperature: two
    ``kinematic_viscosity`` points (``{40 degC: 46 mm^2/s, 100 degC: 6.8 mm^2/s}``) or an
    ``iso_vg`` grade and ``viscosity_index``, with the ``density``, through the Walther relation
    of ASTM D341 (:mod:`hydrocreep.model.viscosity`); each operating point then gives its
    ``temperature``. The density is as given at every temperature unless ``thermal_expansion``
    is given (then it is the density at ``density_temperature``, 15 degC unless said).
    """

    section = "fluid"
    if TYPE_CHECKING:  # the registry's fields, as a type checker reads them
        viscosity: float | None = None
        bulk_modulus: float | None = None
        compressibility: float | None = None
    kinematic_viscosity: dict[StrictStr, StrictStr] | None = Field(
        None, description="two datasheet points, {temperature: kinematic viscosity}, such as "
                          "{40 degC: 46 mm^2/s, 100 degC: 6.8 mm^2/s}")
    iso_vg: Annotated[float, number("ISO 3448 viscosity grade: the kinematic viscosity at 40 degC in mm^2/s",
                   exclusive_minimum=True)] | None = None
    viscosity_index: Annotated[float, number("ASTM D2270 viscosity index (with iso_vg)", minimum=None)] | None = None
    density: Annotated[float, quantity("density", "rho, the oil's density (with a viscosity-temperature oil)")] | None = None
    density_temperature: Annotated[float, quantity("temperature", "the temperature the density is given at",
                                  minimum=None)] | None = None
    thermal_expansion: Annotated[float, quantity("thermal expansion", "alpha, volumetric thermal expansion coefficient",
                                exclusive_minimum=False)] | None = None

    @model_validator(mode="after")
    def _exactly_one_elasticity(self) -> "FluidSpec":
        if (self.bulk_modulus is None) == (self.compressibility is None):
            given = "both" if self.bulk_modulus is not None else "neither"
            raise ValueError(f"give exactly one of 'bulk_modulus' and 'compressibility' ({given} given)")
        ways = [name for name in ("viscosity", "kinematic_viscosity", "iso_vg") if getattr(self, name) is not None]
        if len(ways) != 1:
            given = " and ".join(map(repr, ways)) if ways else "none"
            raise ValueError("give the viscosity one way: 'viscosity', 'kinematic_viscosity' (two points) or "
                             f"'iso_vg' with 'viscosity_index' ({given} given)")
        if (self.iso_vg is None) != (self.viscosity_index is None):
            raise ValueError("'iso_vg' and 'viscosity_index' go together")
        by_temperature = ("density", "density_temperature", "thermal_expansion")
        if self.viscosity is not None:
            extra = [name for name in by_temperature if getattr(self, name) is not None]
            if extra:
                raise ValueError(f"{extra[0]!r} is for an oil whose viscosity follows temperature; this fluid "
                                 "gives one 'viscosity'")
        elif self.density is None:
            raise ValueError("an oil given by its kinematic viscosity needs its 'density' (such as '870 kg/m^3')")
        if self.density_temperature is not None and self.thermal_expansion is None:
            raise ValueError("'density_temperature' is used with 'thermal_expansion' only (without it the "
                             "density is the same at every temperature)")
        self.oil()  # the datasheet points are checked here, with the spec
        return self

    def oil(self) -> Any:
        """The :class:`~hydrocreep.model.viscosity.WaltherOil` of a viscosity-temperature fluid, else None.

        Returns
        -------
        oil : Any
            WaltherOil, the viscosity-temperature line; None for a fluid of one viscosity
        """
        if self.viscosity is not None:
            return None
        return _walther_oil(self.kinematic_viscosity_points(), self.iso_vg, self.viscosity_index, self.density,
                            self.density_temperature, self.thermal_expansion)

    def kinematic_viscosity_points(self) -> tuple[tuple[float, float], ...] | None:
        """The two datasheet points in SI, ``((T [K], nu [m^2/s]), ...)``, checked.

        Returns
        -------
        points : tuple[tuple[float, float], ...] | None
            ``((T [K], nu [m^2/s]), (T [K], nu [m^2/s]))``; None for a fluid of one viscosity
        """
        if self.kinematic_viscosity is None:
            return None
        from hydrocreep.specfile.units import DIMENSIONS, UnitError, parse_quantity

        if len(self.kinematic_viscosity) != 2:
            raise ValueError(f"'kinematic_viscosity' takes two datasheet points, {len(self.kinematic_viscosity)} given")
        points = []
        for temperature, nu in self.kinematic_viscosity.items():
            try:
                points.append((parse_quantity(temperature, DIMENSIONS["temperature"]),
                               parse_quantity(nu, DIMENSIONS["kinematic viscosity"])))
            except UnitError as error:
                raise ValueError(f"kinematic_viscosity: {error}") from None
        (t1, nu1), (t2, nu2) = sorted(points)
        if t1 == t2:
            raise ValueError("the two kinematic viscosity points are at the same temperature")
        if not nu1 > nu2:
            raise ValueError("the kinematic viscosity must fall as the temperature rises")
        return ((t1, nu1), (t2, nu2))

    @property
    def temperature_dependent(self) -> bool:
        """Whether the viscosity follows the oil temperature (no single viscosity given)."""
        return self.viscosity is None

    def viscosity_at(self, temperature: Any) -> Any:
        """mu [Pa*s] at ``temperature`` [K] (an array broadcasts); the given viscosity for a
        fluid of one viscosity.

        Parameters
        ----------
        temperature
            T, [K]

        Returns
        -------
        mu : Any
            dynamic viscosity, [Pa*s]; of the shape of ``temperature``
        """
        oil = self.oil()
        if oil is None:
            return self.viscosity
        return oil.dynamic_viscosity(temperature)

    @property
    def beta(self) -> float:
        """Compressibility beta, [1/Pa]."""
        if self.compressibility is not None:
            return self.compressibility
        assert self.bulk_modulus is not None  # the fluid's validator asks for one of the two
        return 1.0 / self.bulk_modulus


@functools.lru_cache(maxsize=64)
def _walther_oil(points: tuple[tuple[float, float], ...] | None, iso_vg: float | None, index: float | None,
                 density: float, density_temperature: float | None, expansion: float | None) -> Any:
    """The oil of a fluid spec, built once per set of values (the ISO VG path solves for the
    viscosity at 100 degC)."""
    from hydrocreep.model import viscosity

    if points is None:
        assert iso_vg is not None and index is not None  # the fluid's validator asks for both
        try:
            nu_100 = viscosity.kinematic_viscosity_100(iso_vg, index)
        except ModuleNotFoundError:
            raise ValueError("an ISO VG grade with a viscosity index needs the ASTM D2270 tables of the "
                             "'chemicals' library: pip install 'hydrocreep[oil]', or give two "
                             "kinematic_viscosity points") from None
        points = ((313.15, iso_vg * 1e-6), (373.15, nu_100))
    return viscosity.walther_oil(dict(points), density,
                                 viscosity.STANDARD_DENSITY_TEMPERATURE if density_temperature is None
                                 else density_temperature, expansion or 0.0)
