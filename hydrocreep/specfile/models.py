"""The design spec (format v1) as pydantic models.

Every dimensional field is stored in SI after validation (see :mod:`hydrocreep.specfile.fields`);
unknown keys are rejected. The models check each value on its own; checks that relate several
values (wrap angles against the circle, swash angle against port T) are in
:func:`hydrocreep.specfile.loader.cross_check`.
"""

import datetime
import functools
import math
import re
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    StrictBool,
    StrictInt,
    StrictStr,
    TypeAdapter,
    WithJsonSchema,
    model_validator,
)

from hydrocreep.errors import InputError
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer
from hydrocreep.model.modes import Cavitation
from hydrocreep.model.parameters import BY_PATH, QUANTITIES
from hydrocreep.specfile.fields import declared, declared_bounds, fraction, number, quantity, quantity_range
from hydrocreep.specfile.problems import FieldValueError

#: Each transformer quantity's solver field and the parts of its dotted path in a spec
#: (:mod:`hydrocreep.model.parameters`, target ``transformer``), split once.
_TRANSFORMER_PATHS = tuple((q.field, tuple(q.path.split("."))) for q in QUANTITIES if q.target == "transformer")

__all__ = [
    "DesignSpec",
    "FluidSpec",
    "GateSpec",
    "LossCoefficients",
    "OperatingPointSpec",
    "PortWrapAngles",
    "RatingSpec",
    "TransformerSpec",
    "WaiverSpec",
    "field_adapter",
    "field_value",
    "nested_model",
    "path_validator",
]

_HALF_TURN = math.pi
#: Most pistons a spec may give (:mod:`hydrocreep.model.parameters`): axial-piston machines have 5 to
#: 13; the bound keeps a typo (a number of hundreds of digits) from reaching the solver.
MAX_PISTONS = int(BY_PATH["transformer.pistons"].high)


def nested_model(annotation: Any) -> type[BaseModel] | None:
    """The spec model inside a field's annotation (``X``, ``X | None``, ``list[X]``), or None."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for argument in getattr(annotation, "__args__", ()):
        found = nested_model(argument)
        if found is not None:
            return found
    return None


def field_adapter(model: type[BaseModel], name: str) -> TypeAdapter[Any]:
    """A validator for one field of a spec model, with its units and bounds (for values given
    on the command line)."""
    info = model.model_fields[name]
    annotation: Any = Annotated[(info.annotation, *info.metadata)] if info.metadata else info.annotation
    return TypeAdapter(annotation)


class _SpecModel(BaseModel):
    # Schemas are built on first use, once for the whole spec rather than per class at import.
    model_config = ConfigDict(extra="forbid", frozen=True, defer_build=True)


class PortWrapAngles(_SpecModel):
    """Effective wrap angles of the valve-plate ports, alpha_A, alpha_B, alpha_T (Eq. 1)."""

    A: Annotated[float, declared("transformer.port_wrap_angles.A")]
    B: Annotated[float, declared("transformer.port_wrap_angles.B")]
    T: Annotated[float, declared("transformer.port_wrap_angles.T")]


class LossCoefficients(_SpecModel):
    """Loss coefficients of the friction and leakage models (Eq. 4, 5, 8), dimensionless."""

    viscous: Annotated[float, declared("transformer.loss_coefficients.viscous")]
    mechanical: Annotated[float, declared("transformer.loss_coefficients.mechanical")]
    leakage: Annotated[float, declared("transformer.loss_coefficients.leakage")]


class TransformerSpec(_SpecModel):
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


class FluidSpec(_SpecModel):
    """The oil: its viscosity, and either its bulk modulus or its compressibility.

    The viscosity is one dynamic ``viscosity``, or follows the oil's temperature: two
    ``kinematic_viscosity`` points (``{40 degC: 46 mm^2/s, 100 degC: 6.8 mm^2/s}``) or an
    ``iso_vg`` grade and ``viscosity_index``, with the ``density``, through the Walther relation
    of ASTM D341 (:mod:`hydrocreep.model.viscosity`); each operating point then gives its
    ``temperature``. The density is as given at every temperature unless ``thermal_expansion``
    is given (then it is the density at ``density_temperature``, 15 degC unless said).
    """

    viscosity: Annotated[float, declared("fluid.viscosity")] | None = None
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
    bulk_modulus: Annotated[float, declared("fluid.bulk_modulus")] | None = None
    compressibility: Annotated[float, declared("fluid.compressibility")] | None = None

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
        """The :class:`~hydrocreep.model.viscosity.WaltherOil` of a viscosity-temperature fluid, else None."""
        if self.viscosity is not None:
            return None
        return _walther_oil(self.kinematic_viscosity_points(), self.iso_vg, self.viscosity_index, self.density,
                            self.density_temperature, self.thermal_expansion)

    def kinematic_viscosity_points(self) -> tuple[tuple[float, float], ...] | None:
        """The two datasheet points in SI, ``((T [K], nu [m^2/s]), ...)``, checked."""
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
        return self.viscosity is None

    def viscosity_at(self, temperature: Any) -> Any:
        """mu [Pa*s] at ``temperature`` [K] (an array broadcasts); the given viscosity for a
        fluid of one viscosity."""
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


class LoadStepSpec(_SpecModel):
    """A change of the load flow during ``hydrocreep simulate`` (:mod:`hydrocreep.engines.load_changes`)."""

    at: Annotated[float, quantity("time", "when the demand changes, from the start of the run", exclusive_minimum=False)]
    load_flow: Annotated[float, quantity("volume flow", "Q_B after the change", exclusive_minimum=False)]
    over: Annotated[float, quantity("time", "the change's ramp time: the demand goes linearly from its value at `at` to `load_flow` "
                   "over it; 0 for a step", exclusive_minimum=False)] = 0.0


class OperatingPointSpec(_SpecModel):
    """One start-up case: the swash angle and the steps of supply pressure and load flow."""

    name: Annotated[StrictStr, Field(min_length=1, description="name shown in reports")]
    swash_angle: Annotated[float, declared("swash_angle")]
    supply_pressure: Annotated[float, declared("supply_pressure")]
    load_flow: Annotated[float, declared("load_flow", "a constant-flow load (a throttle sets its own)")] | None = None
    temperature: Annotated[float, declared("temperature", "with a viscosity-temperature fluid")] | None = None
    tank_pressure: Annotated[float, declared(
        "tank_pressure", "on the scale of the other pressures, on which the oil cavitates at 0; the engines work "
        "relative to it (docs/derivations.md section 24); 0 if not given")] | None = None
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


class GateSpec(_SpecModel):
    """Pass criterion used by ``hydrocreep judge``."""

    min_margin: Annotated[float, number(
        "creep index must be at least this multiple of the threshold at every point",
        exclusive_minimum=True,
    )] = 1.0
    min_breakaway_margin: Annotated[float, number(
        "where no impulse the supply can break the rotor away with makes the start-up stop, the margin is the "
        "breakaway limit (the factor by which T_s - T_c may grow before the rotor cannot start at all): it must be "
        "at least this (docs/derivations.md section 12); 1 asks only that the rotor breaks away",
        exclusive_minimum=True,
    )] = 1.0
    max_creep_probability: Annotated[float, number(
        "with tolerances: at most this fraction of the units built may creep at a point (judged on the upper "
        "end of the 95 % interval of the estimate)", maximum=1.0)] | None = None
    min_step_down: Annotated[float, number(
        "a running rotor must survive a step of the demand from each point's load flow down to this fraction of it "
        "without stopping (the step-down floor, docs/derivations.md section 13)", maximum=1.0,
        exclusive_maximum=True)] | None = None
    samples: Annotated[StrictInt, Field(ge=100, le=10_000_000, description="units drawn for the creep probability")] = 20_000
    seed: Annotated[StrictInt, Field(ge=0, description="seed of the draws")] = 0


class RatingSpec(_SpecModel):
    """The range of operation a nameplate rating covers (Sec. IV.E)."""

    supply_pressure: Annotated[tuple[float, float], quantity_range("pressure", "P_A range of the rating")]
    swash_angle: Annotated[tuple[float, float], quantity_range("angle", "delta range of the rating", maximum=_HALF_TURN)]
    temperature: Annotated[tuple[float, float], quantity_range("temperature", "oil temperature range of the rating (with a "
                                "viscosity-temperature fluid); the plate is the worst case over it",
                                **declared_bounds("temperature"))] | None = None
    max_speed_ripple: Annotated[float, fraction(
        "running smoothly: the largest speed ripple (max - min)/mean over a revolution of the discrete "
        "pistons' steady running; the plate states the lowest steady flow where it stays within")] = 0.1


class FrictionSpec(_SpecModel):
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


class _ThrottleSize(_SpecModel):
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


class SimulationSpec(_SpecModel):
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


class _BoundError(ValueError):
    """A bound of ``advise.bounds`` the field refuses (a ValueError: pydantic locates it)."""


class AdviseSpec(_SpecModel):
    """What ``judge`` may suggest changing: ``parameters`` (dotted spec paths; default: every
    design and operating parameter) and ``bounds``, a ``[low, high]`` range with units for any
    of them (values outside it are never suggested)."""

    parameters: list[StrictStr] | None = None
    bounds: dict[StrictStr, Any] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _known_parameters(self) -> "AdviseSpec":
        import difflib

        from hydrocreep.model.parameters import QUANTITIES

        advisable = [q.path for q in QUANTITIES if "advice" in q.roles]
        for path in [*(self.parameters or []), *self.bounds]:
            if path not in advisable:
                hint = difflib.get_close_matches(path, advisable, n=1, cutoff=0.5)
                suggestion = f"; did you mean {hint[0]!r}?" if hint else f" (one of: {', '.join(advisable)})"
                raise ValueError(f"cannot advise on {path!r}{suggestion}")
        self.bounds_si()
        return self

    def bounds_si(self) -> dict[str, tuple[float, float]]:
        """The bounds in SI, each end checked as the field checks a value (units, dimension)."""
        found = {}
        for path, pair in self.bounds.items():
            if not isinstance(pair, list) or len(pair) != 2 or not all(isinstance(x, (str, int, float)) for x in pair):
                raise ValueError(f"{path}: bounds are [low, high] with units, such as ['0.005 kg*m^2', '0.05 kg*m^2']")
            low, high = (field_value(path, str(x), _BoundError) for x in pair)
            if not low < high:
                raise ValueError(f"{path}: the bounds [{pair[0]}, {pair[1]}] run backwards or are equal")
            found[path] = (low, high)
        return found


def _not_a_boolean(raw: Any) -> Any:
    """A width is a value, a percentage or a number: ``true`` is none of them (pydantic's float
    would take it for 1.0)."""
    if isinstance(raw, bool):
        raise ValueError(f"expected a value with the field's unit (a number if it has none) or a percentage "
                         f"such as '10 %', got the boolean {str(raw).lower()}")
    return raw


#: The width of a tolerance as written: a value with a unit, a percentage, or a plain number.
_Width = Annotated[StrictStr | float | None, BeforeValidator(_not_a_boolean)]


class ToleranceSpec(_SpecModel):
    """The distribution of one spec field about its nominal value (see
    :mod:`hydrocreep.specfile.tolerances`): ``normal`` with ``sigma``, ``uniform`` with ``half_width``
    (each a value with the field's unit, or a percentage), ``lognormal`` with ``factor``."""

    distribution: Literal["normal", "uniform", "lognormal"]
    sigma: _Width = Field(None, description="normal: standard deviation ('0.001 kg*m^2' or '10 %')")
    half_width: _Width = Field(None, description="uniform: half width ('3 N*m' or '10 %')")
    factor: Annotated[float, number("lognormal: ln X has standard deviation ln(factor), a number above 1",
                   minimum=1.0, exclusive_minimum=True)] | None = None
    truncate: StrictBool = Field(True, description="truncate to the field's valid range")

    def tolerance(self, path: str) -> Any:
        """The :class:`~hydrocreep.specfile.tolerances.Tolerance` of this entry at ``path``."""
        from hydrocreep.specfile.tolerances import tolerance_from_spec

        return tolerance_from_spec(path, self.model_dump(exclude_none=True, exclude_defaults=False))


def _iso_date(raw: Any) -> datetime.date:
    """A date written ``YYYY-MM-DD`` (YAML 1.2 reads it as text); nothing else, not a number of
    seconds, is taken for one."""
    if isinstance(raw, datetime.date) and not isinstance(raw, datetime.datetime):
        return raw
    if isinstance(raw, str) and re.fullmatch(r"\d{4}-\d{2}-\d{2}", raw.strip()):
        try:
            return datetime.date.fromisoformat(raw.strip())
        except ValueError:
            pass
    raise ValueError(f"expected a date written YYYY-MM-DD, such as 2027-06-30, not {raw!r}")


_Date = Annotated[datetime.date, BeforeValidator(_iso_date),
                  WithJsonSchema({"type": "string", "format": "date", "description": "a date, YYYY-MM-DD"})]


class WaiverSpec(_SpecModel):
    """A known failure the gate accepts, with why and until when (:mod:`hydrocreep.gate.waivers`)."""

    point: Annotated[StrictStr, Field(min_length=1, description="the operating point's name")]
    rule: Annotated[StrictStr, Field(min_length=1, description="the rule id of the failure, as the reports give it "
                                     "(creep, low-margin, low-breakaway-margin, no-breakaway, cannot-start, unstable, invalid-friction, "
                                     "creep-probability, step-down)")]
    reason: Annotated[StrictStr, Field(min_length=1, description="why the failure is accepted")]
    owner: Annotated[StrictStr, Field(min_length=1, description="who answers for it")] | None = None
    expires: Annotated[_Date, Field(description="the last day the waiver applies (YYYY-MM-DD)")]


class DesignSpec(_SpecModel):
    """A hydraulic transformer design and the operating points to judge it at.

    A spec file may also hold ``extends: base.yaml`` (a path relative to it): the base spec is
    read first and this file deep-merged over it, this file winning. The key is resolved
    before validation and does not appear in the model.
    """

    name: Annotated[StrictStr, Field(min_length=1, description="design name")]
    description: StrictStr = ""
    partial: bool = Field(False, description="true: a base meant only to be extended; judge skips it")
    transformer: TransformerSpec
    fluid: FluidSpec
    operating_points: Annotated[list[OperatingPointSpec], Field(min_length=1)]
    gate: GateSpec = Field(default_factory=GateSpec)
    rating: RatingSpec | None = None
    simulation: SimulationSpec = Field(default_factory=SimulationSpec)
    advise: AdviseSpec = Field(default_factory=AdviseSpec)
    load: DeclaredLoadSpec = Field(default_factory=DeclaredLoadSpec)
    tolerances: dict[StrictStr, ToleranceSpec] = Field(
        default_factory=dict, description="distributions of uncertain fields, by dotted path")
    waivers: list[WaiverSpec] = Field(default_factory=list, description="known failures the gate accepts, "
                                      "each with its reason and expiry date")

    @model_validator(mode="after")
    def _no_throttle_under_back_pressure(self) -> "DesignSpec":
        """A throttle discharges to tank, ``K sqrt(P_B - P_T)``: the throttle models take the tank
        at 0, so a tank pressure with a throttle load is refused, not judged wrongly."""
        throttled = self.load.type == "throttle" or self.simulation.load.model == "throttle"
        for index, point in enumerate(self.operating_points):
            if throttled and point.tank_pressure:
                raise FieldValueError(("operating_points", index, "tank_pressure"), "a throttle load (load.type or "
                                      "simulation.load.model) takes the tank at 0; its law with a back pressure is "
                                      "not modelled yet")
        return self

    def tolerance_list(self) -> list[Any]:
        """The tolerances, checked (an InputError names the first that is wrong)."""
        from hydrocreep.errors import InputError

        found = []
        for path, entry in self.tolerances.items():
            try:
                found.append(entry.tolerance(path))
            except InputError as error:
                raise InputError(f"tolerances.{path}: {error}") from None
        return found

    def temperatures(self) -> np.ndarray | None:
        """Each point's oil temperature [K] with a viscosity-temperature fluid, else None."""
        if not self.fluid.temperature_dependent:
            return None
        return np.array([p.temperature for p in self.operating_points], dtype=float)

    def transformer_design(self) -> Transformer:
        """The machine in SI, as the solver takes it: each of its quantities
        (:mod:`hydrocreep.model.parameters`, target ``transformer``) read at its dotted path."""
        values: dict[str, Any] = {}
        for name, parts in _TRANSFORMER_PATHS:
            holder: Any = self
            for part in parts:
                holder = getattr(holder, part)
            values[name] = holder
        return Transformer(**values)

    def point_inputs(self, index: int) -> tuple[Transformer, Fluid, OperatingConditions]:
        """The solver's SI inputs at operating point ``index`` (a throttle at its operating flow)."""
        point = self.operating_points[index]
        return (self.transformer_design(), self.fluid_properties(index),
                OperatingConditions(point.swash_angle, point.supply_pressure, self.load_flow(index),
                                    point.tank_pressure or 0.0))

    def fluid_properties(self, index: int | None = None) -> Fluid:
        """The oil in SI: at every operating point's temperature (one viscosity per point) or,
        with ``index``, at that point's."""
        if not self.fluid.temperature_dependent:
            assert self.fluid.viscosity is not None  # a fluid without temperatures gives it (validated)
            return Fluid(viscosity=self.fluid.viscosity, compressibility=self.fluid.beta)
        if index is not None:  # one point's: without the temperatures of all the others
            return Fluid(viscosity=float(self.fluid.viscosity_at(self.operating_points[index].temperature)),
                         compressibility=self.fluid.beta)
        return Fluid(viscosity=self.fluid.viscosity_at(self.temperatures()), compressibility=self.fluid.beta)

    def throttle_points(self) -> list[Any]:
        """With a throttle load, each point's :class:`~hydrocreep.model.loads.ThrottlePoint`; else []."""
        if self.load.type != "throttle":
            return []
        from hydrocreep.model.loads import ThrottlePoint, machine_throttle_points

        t, count = self.transformer_design(), len(self.operating_points)
        swash = np.array([p.swash_angle for p in self.operating_points])
        viscosity = np.broadcast_to(np.asarray(self.fluid_properties().viscosity, dtype=float), (count,))
        found = machine_throttle_points(t, viscosity, swash, np.array([p.supply_pressure for p in self.operating_points]),
                                        self.load.throttle_coefficient)
        names = ("speed", "pressure", "flow", "leakage_coefficient", "demand")
        return [ThrottlePoint(*(float(getattr(found, name)[k]) for name in names)) for k in range(count)]

    def load_flow(self, index: int) -> float:
        """Point ``index``'s load flow [m^3/s] (:meth:`load_flows`; a given flow read alone)."""
        given = self.operating_points[index].load_flow
        if self.load.type != "throttle" and given is not None:
            return float(given)
        return float(self.load_flows()[index])

    def load_flows(self) -> np.ndarray:
        """Each point's load flow [m^3/s]: as given, or a throttle's operating flow."""
        throttles = self.throttle_points()
        if throttles:
            return np.array([point.flow for point in throttles])
        return np.array([float(p.load_flow) if p.load_flow is not None else math.nan for p in self.operating_points])

    def operating_conditions(self) -> OperatingConditions:
        """All operating points as arrays, in the order of the spec (a throttle at its operating
        flow, as a constant demand)."""
        points = self.operating_points
        return OperatingConditions(
            swash_angle=np.array([p.swash_angle for p in points]),
            supply_pressure=np.array([p.supply_pressure for p in points]),
            load_flow=self.load_flows(),
            tank_pressure=self.tank_pressures(),
        )

    def tank_pressures(self) -> np.ndarray | float:
        """Each point's tank pressure P_T [Pa] (0 where not given); the number 0.0 where no point
        gives one, so that a spec without back pressure gives the solver the inputs it always did."""
        given = [p.tank_pressure for p in self.operating_points]
        if all(value is None for value in given):
            return 0.0
        return np.array([value or 0.0 for value in given], dtype=float)

    def judge_inputs(self) -> tuple[Transformer, Fluid, OperatingConditions]:
        """What the closed form judges, per point: the design and its points, with a throttle
        linearised at its operating point (:mod:`hydrocreep.model.loads`)."""
        transformer, fluid, conditions = self.transformer_design(), self.fluid_properties(), self.operating_conditions()
        throttles = self.throttle_points()
        if throttles:
            import dataclasses

            transformer = dataclasses.replace(
                transformer, leakage_coefficient=np.array([p.leakage_coefficient for p in throttles]))
            conditions = dataclasses.replace(conditions, load_flow=np.array([p.demand for p in throttles]))
        return transformer, fluid, conditions


def path_validator(path: str) -> Any:
    """The spec's validator of the field at dotted ``path`` (an operating point's field also
    under ``operating_points.``)."""
    parts = path.split(".")
    if parts[0] == "operating_points":
        parts = parts[1:]
    model: Any = OperatingPointSpec if len(parts) == 1 else DesignSpec
    for part in parts[:-1]:
        model = nested_model(model.model_fields[part].annotation)
    return field_adapter(model, parts[-1])


def field_value(path: str, text: str, error: type[Exception] = InputError) -> float:
    """The SI value of ``text`` for the field at ``path``, or ``error`` naming the field."""
    from pydantic import ValidationError

    raw: Any = text.strip()
    if BY_PATH[path].dimension is None:  # a plain number, read as the spec reads one
        from hydrocreep.specfile.numbers import NumberError, read_number

        try:
            raw = int(raw) if raw.lstrip("-+").isascii() and raw.lstrip("-+").isdigit() else read_number(raw)
        except NumberError as problem:
            raise error(f"{path}: {problem}") from None
        except OverflowError:
            raise error(f"{path}: {text[:40]!r} is not a finite number") from None
    try:
        value = path_validator(path).validate_python(raw)
    except ValidationError as problem:
        raise error(f"{path}: {problem.errors()[0]['msg']}") from None
    if value is None:
        raise error(f"{path}: expected a value, got {text!r}")
    return float(value)
