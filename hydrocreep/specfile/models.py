"""The design spec (format v1) as pydantic models.

The whole spec, :class:`DesignSpec`, is here with its gate, rating, advice, tolerance and waiver
entries; its sections of their own are in modules named after them
(:mod:`~hydrocreep.specfile.transformer_spec`, :mod:`~hydrocreep.specfile.fluid_spec`,
:mod:`~hydrocreep.specfile.point_spec`, :mod:`~hydrocreep.specfile.load_spec`), each a
:class:`~hydrocreep.specfile.spec_model.SpecModel`.

Every dimensional field is stored in SI after validation (see :mod:`hydrocreep.specfile.fields`);
unknown keys are rejected. The models check each value on its own; checks that relate several
values (wrap angles against the circle, swash angle against port T) are in
:func:`hydrocreep.specfile.loader.cross_check`.
"""

import dataclasses
import datetime
import math
import re
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    BaseModel,
    BeforeValidator,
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
from hydrocreep.model.parameters import BY_PATH, QUANTITIES, TEMPERATURE, Quantity
from hydrocreep.specfile.fields import declared_bounds, fraction, number, quantity_range
from hydrocreep.specfile.fluid_spec import FluidSpec
from hydrocreep.specfile.load_spec import DeclaredLoadSpec, SimulationSpec, SupplySpec
from hydrocreep.specfile.point_spec import OperatingPointSpec
from hydrocreep.specfile.problems import FieldValueError
from hydrocreep.specfile.spec_model import SpecModel
from hydrocreep.specfile.transformer_spec import TransformerSpec

#: Each transformer quantity and the parts of its dotted path in a spec
#: (:mod:`hydrocreep.model.parameters`, target ``transformer``), split once.
_TRANSFORMER_PATHS = tuple((q, tuple(q.path.split("."))) for q in QUANTITIES if q.target == "transformer")
#: The quantities the solver's oil and operating points take (targets ``fluid`` and ``point``), in
#: the registry's order, each with its dotted path split once.
_INPUT_PATHS = {target: tuple((q, tuple(q.path.split("."))) for q in QUANTITIES if q.target == target)
                for target in ("fluid", "point")}
#: The defaults of the fields of the solver's oil and operating point (the tank pressure's 0):
#: what a point that gives none of a field's quantities has (NaN for a field without one).
_DEFAULTS = {target: {f.name: f.default for f in dataclasses.fields(cls) if f.default is not dataclasses.MISSING}
             for target, cls in (("fluid", Fluid), ("point", OperatingConditions))}

__all__ = [
    "DesignSpec",
    "GateSpec",
    "RatingSpec",
    "WaiverSpec",
    "field_adapter",
    "field_value",
    "nested_model",
    "path_validator",
]

_HALF_TURN = math.pi


def nested_model(annotation: Any) -> type[BaseModel] | None:
    """The spec model inside a field's annotation (``X``, ``X | None``, ``list[X]``), or None.

    Parameters
    ----------
    annotation
        a field's type annotation

    Returns
    -------
    model : type[BaseModel] | None
        the spec model inside it; None where there is none
    """
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for argument in getattr(annotation, "__args__", ()):
        found = nested_model(argument)
        if found is not None:
            return found
    return None


def field_adapter(model: type[BaseModel], name: str) -> TypeAdapter[Any]:
    """A validator for one field of a spec model, with its units and bounds (for values given
    on the command line).

    Parameters
    ----------
    model
        the spec model
    name
        the field's name

    Returns
    -------
    adapter : TypeAdapter[Any]
        TypeAdapter that validates a value of the field (its value SI)
    """
    info = model.model_fields[name]
    annotation: Any = Annotated[(info.annotation, *info.metadata)] if info.metadata else info.annotation
    return TypeAdapter(annotation)


class GateSpec(SpecModel):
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


class RatingSpec(SpecModel):
    """The range of operation a nameplate rating covers (Sec. IV.E)."""

    supply_pressure: Annotated[tuple[float, float], quantity_range("pressure", "P_A range of the rating")]
    swash_angle: Annotated[tuple[float, float], quantity_range("angle", "delta range of the rating", maximum=_HALF_TURN)]
    temperature: Annotated[tuple[float, float], quantity_range("temperature", "oil temperature range of the rating (with a "
                                "viscosity-temperature fluid); the plate is the worst case over it",
                                **declared_bounds("temperature"))] | None = None
    max_speed_ripple: Annotated[float, fraction(
        "running smoothly: the largest speed ripple (max - min)/mean over a revolution of the discrete "
        "pistons' steady running; the plate states the lowest steady flow where it stays within")] = 0.1


def _bound_example(path: str) -> str:
    """An example of a ``[low, high]`` pair of ``advise.bounds`` for the quantity at ``path``, in
    its own unit (the dimension's example value and twice it), or of plain numbers for one with none."""
    from hydrocreep.specfile.units import DIMENSIONS

    dimension = BY_PATH[path].dimension if path in BY_PATH else None
    if not dimension:
        return ", such as [0.5, 2]"
    number, unit = DIMENSIONS[dimension].example.split(" ", 1)
    return f" with units, such as ['{number} {unit}', '{2 * float(number):g} {unit}']"


class _BoundError(ValueError):
    """A bound of ``advise.bounds`` the field refuses (a ValueError: pydantic locates it)."""


class AdviseSpec(SpecModel):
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
        """The bounds in SI, each end checked as the field checks a value (units, dimension).

        Returns
        -------
        bounds : dict[str, tuple[float, float]]
            path -> ``(min, max)`` in the quantity's SI unit
        """
        found = {}
        for path, pair in self.bounds.items():
            if not isinstance(pair, list) or len(pair) != 2 or not all(isinstance(x, (str, int, float)) for x in pair):
                raise FieldValueError(("bounds", path), f"bounds are [low, high]{_bound_example(path)}")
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


class ToleranceSpec(SpecModel):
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
        """The :class:`~hydrocreep.specfile.tolerances.Tolerance` of this entry at ``path``.

        Parameters
        ----------
        path
            the field's dotted path

        Returns
        -------
        tolerance : Any
            Tolerance, the field's distribution, SI
        """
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


class WaiverSpec(SpecModel):
    """A known failure the gate accepts, with why and until when (:mod:`hydrocreep.gate.waivers`)."""

    point: Annotated[StrictStr, Field(min_length=1, description="the operating point's name")]
    rule: Annotated[StrictStr, Field(min_length=1, description="the rule id of the failure, as the reports give it "
                                     "(creep, low-margin, low-breakaway-margin, no-breakaway, cannot-start, unstable, invalid-friction, "
                                     "creep-probability, step-down)")]
    reason: Annotated[StrictStr, Field(min_length=1, description="why the failure is accepted")]
    owner: Annotated[StrictStr, Field(min_length=1, description="who answers for it")] | None = None
    expires: Annotated[_Date, Field(description="the last day the waiver applies (YYYY-MM-DD)")]


class DesignSpec(SpecModel):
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
    supply: SupplySpec | None = Field(None, description="how P_A rises when the machine is switched on "
                                      "(simulate starts at rest under it); none: a step to the set value")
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

    @model_validator(mode="after")
    def _supply_above_tank(self) -> "DesignSpec":
        """Only the pressure differences to the tank drive the rotor (docs/derivations.md section
        24): a supply at or below the tank pressure does no work at port A, so such a point is no
        operating point of a transformer and is refused at its ``tank_pressure``, not judged."""
        for index, point in enumerate(self.operating_points):
            tank = point.tank_pressure
            if tank is not None and not point.supply_pressure > tank:
                raise FieldValueError(("operating_points", index, "tank_pressure"),
                                      f"{tank / 1e6:.6g} MPa is not below the supply pressure "
                                      f"{point.supply_pressure / 1e6:.6g} MPa: port A does work only where "
                                      "P_A > P_T (the rotor is driven by P_A - P_T)")
        return self

    @model_validator(mode="after")
    def _first_order_supply_on_the_exact_engine(self) -> "DesignSpec":
        """The first-order supply is solved by the exact engine, whose load is a constant demand:
        a throttle load, or a simulation load of its own, is refused with the field named."""
        if self.supply is not None and (self.load.type == "throttle" or self.simulation.load.model == "throttle"):
            raise FieldValueError(("supply", "time_constant"), "a first-order supply is simulated by the exact engine, "
                                  "for a load of constant demand; with a throttle load it is not modelled yet")
        return self

    def tolerance_list(self) -> list[Any]:
        """The tolerances, checked (an InputError names the first that is wrong).

        Returns
        -------
        tolerances : list[Any]
            list of Tolerance, SI
        """
        from hydrocreep.errors import InputError

        found = []
        for path, entry in self.tolerances.items():
            try:
                found.append(entry.tolerance(path))
            except InputError as error:
                raise InputError(f"tolerances.{path}: {error}") from None
        return found

    def temperatures(self) -> np.ndarray | None:
        """Each point's oil temperature [K] with a viscosity-temperature fluid, else None.

        Returns
        -------
        temperatures : np.ndarray | None
            each point's oil temperature, [K], shape (points,); None as above
        """
        if not self.fluid.temperature_dependent:
            return None
        return np.array([p.temperature for p in self.operating_points], dtype=float)

    def transformer_design(self) -> Transformer:
        """The machine in SI, as the solver takes it: each of its quantities
        (:mod:`hydrocreep.model.parameters`, target ``transformer``) read at its dotted path and
        stored as its solver field holds it (:meth:`~hydrocreep.model.parameters.Quantity.stored`).
        Where two quantities give one solver field (as the bulk modulus and the compressibility
        give the fluid's), the one the spec leaves out (None) does not take the other's value away.

        Returns
        -------
        transformer : Transformer
            the machine (SI)
        """
        values: dict[str, Any] = {}
        for quantity, parts in _TRANSFORMER_PATHS:
            holder: Any = self
            for part in parts:
                holder = getattr(holder, part)
            if holder is not None:
                values[quantity.field] = quantity.stored(holder)
            else:
                values.setdefault(quantity.field, None)
        return Transformer(**values)

    def point_inputs(self, index: int) -> tuple[Transformer, Fluid, OperatingConditions]:
        """The solver's SI inputs at operating point ``index`` (a throttle at its operating flow).

        Parameters
        ----------
        index
            the operating point, numbered from 0

        Returns
        -------
        transformer : Transformer
            the machine (SI)
        fluid : Fluid
            the oil at the point (SI)
        conditions : OperatingConditions
            the point (SI)
        """
        return self.transformer_design(), self.fluid_properties(index), self._conditions(index)

    def fluid_properties(self, index: int | None = None) -> Fluid:
        """The oil in SI: at every operating point's temperature (one viscosity per point) or,
        with ``index``, at that point's.

        Parameters
        ----------
        index
            the operating point, numbered from 0; None for every point

        Returns
        -------
        fluid : Fluid
            the oil (SI): one viscosity a point, or the point's
        """
        return Fluid(**self._input_fields("fluid", index))

    def _conditions(self, index: int | None) -> OperatingConditions:
        """The solver's operating point ``index`` (every point's, as arrays, for None) from the
        registry's quantities of target ``point``; the load flow a throttle's where the load is
        one (:meth:`load_flow`); a field no quantity gives takes the solver's default (the tank
        pressure P_T of Eq. 2-4, 8: 0.0, the number, where no point gives one)."""
        fields = self._input_fields("point", index)
        fields["load_flow"] = self.load_flows() if index is None else self.load_flow(index)
        return OperatingConditions(**fields)

    def _input_fields(self, target: str, index: int | None) -> dict[str, Any]:
        """The fields of the solver's input ``target`` (``fluid``, ``point``) from the quantities
        of that target (:mod:`hydrocreep.model.parameters`), at point ``index`` (None: every
        point's, as arrays), each stored as its solver field holds it
        (:meth:`~hydrocreep.model.parameters.Quantity.stored`; the oil temperature as the oil's
        viscosity there, with a viscosity-temperature oil alone). Where two quantities give one
        field, each point takes the one it gives: the one it leaves out does not take the
        other's value away; a field none gives is left out."""
        fields: dict[str, Any] = {}
        for q, parts in _INPUT_PATHS[target]:
            if q.path == TEMPERATURE and not self.fluid.temperature_dependent:
                continue  # an oil of one viscosity: the temperature does not change it
            values, given = self._spec_values(q, parts, index)
            if given is None:
                continue
            stored = self.fluid.viscosity_at(values) if q.path == TEMPERATURE else q.stored(values)
            if np.ndim(stored) == 0:
                stored = float(stored)  # one value, a float as the spec gives it
            elif given is not True:  # some points leave it out: theirs stays the other quantity's, or the default
                stored = np.where(given, stored, fields.get(q.field, _DEFAULTS[target].get(q.field, math.nan)))
            fields[q.field] = stored
        return fields

    def _spec_values(self, q: Quantity, parts: tuple[str, ...], index: int | None) -> tuple[Any, Any]:
        """Quantity ``q``'s value(s) as the spec gives them (SI), and where: ``(value, True)``;
        an operating point's at every point for ``index`` None, ``(array, mask)`` where some
        points leave it out (theirs NaN) or ``(array, True)``; ``(None, None)`` where none gives it."""
        if q.section != "operating_points":
            holder: Any = self
            for part in parts:
                holder = getattr(holder, part)
            return (None, None) if holder is None else (holder, True)
        if index is not None:
            value = getattr(self.operating_points[index], q.key)
            return (None, None) if value is None else (value, True)
        given = [getattr(point, q.key) for point in self.operating_points]
        mask = np.array([value is not None for value in given])
        if not mask.any():
            return None, None
        values = np.array([math.nan if value is None else value for value in given], dtype=float)
        return values, True if mask.all() else mask

    def throttle_points(self) -> list[Any]:
        """With a throttle load, each point's :class:`~hydrocreep.model.loads.ThrottlePoint`; else [].

        Returns
        -------
        points : list[Any]
            list of ThrottlePoint, one a point (SI); empty without a throttle
        """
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
        """Point ``index``'s load flow [m^3/s] (:meth:`load_flows`; a given flow read alone).

        Parameters
        ----------
        index
            the operating point, numbered from 0

        Returns
        -------
        Q_B : float
            the point's load flow, [m^3/s]
        """
        given = self.operating_points[index].load_flow
        if self.load.type != "throttle" and given is not None:
            return float(given)
        return float(self.load_flows()[index])

    def load_flows(self) -> np.ndarray:
        """Each point's load flow [m^3/s]: as given, or a throttle's operating flow.

        Returns
        -------
        Q_B : np.ndarray
            each point's load flow, [m^3/s], shape (points,)
        """
        throttles = self.throttle_points()
        if throttles:
            return np.array([point.flow for point in throttles])
        return np.array([float(p.load_flow) if p.load_flow is not None else math.nan for p in self.operating_points])

    def operating_conditions(self) -> OperatingConditions:
        """All operating points as arrays, in the order of the spec (a throttle at its operating
        flow, as a constant demand), from the registry's quantities of target ``point``.

        Returns
        -------
        conditions : OperatingConditions
            every point (SI), arrays of shape (points,)
        """
        return self._conditions(None)

    def judge_inputs(self) -> tuple[Transformer, Fluid, OperatingConditions]:
        """What the closed form judges, per point: the design and its points, with a throttle
        linearised at its operating point (:mod:`hydrocreep.model.loads`).

        Returns
        -------
        transformer : Transformer
            the machine (SI; with a throttle its leakage coefficient linearised, one a point)
        fluid : Fluid
            the oil (SI)
        conditions : OperatingConditions
            every point (SI; a throttle's as its constant demand)
        """
        transformer, fluid, conditions = self.transformer_design(), self.fluid_properties(), self.operating_conditions()
        throttles = self.throttle_points()
        if throttles:
            from hydrocreep.model.loads import linearised_inputs

            transformer, conditions = linearised_inputs(transformer, conditions,
                                                        np.array([p.leakage_coefficient for p in throttles]),
                                                        np.array([p.demand for p in throttles]))
        return transformer, fluid, conditions


def path_validator(path: str) -> Any:
    """The spec's validator of the field at dotted ``path`` (an operating point's field also
    under ``operating_points.``).

    Parameters
    ----------
    path
        the field's dotted path

    Returns
    -------
    validator : Any
        TypeAdapter that validates a value of the field (its value SI)
    """
    parts = path.split(".")
    if parts[0] == "operating_points":
        parts = parts[1:]
    model: Any = OperatingPointSpec if len(parts) == 1 else DesignSpec
    for part in parts[:-1]:
        model = nested_model(model.model_fields[part].annotation)
    return field_adapter(model, parts[-1])


def field_value(path: str, text: str, error: type[Exception] = InputError) -> float:
    """The SI value of ``text`` for the field at ``path``, or ``error`` naming the field.

    Parameters
    ----------
    path
        the field's dotted path
    text
        the value as written, with its unit
    error
        the exception raised for a value the field refuses

    Returns
    -------
    value : float
        in the field's SI unit
    """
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
