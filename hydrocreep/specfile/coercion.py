"""What the library's entry points accept as a design: a spec file's path, a loaded or
validated spec, a mapping as a spec file holds it, or the SI design objects of
:mod:`hydrocreep.model.design`. Each becomes one validated :class:`~hydrocreep.specfile.models.DesignSpec`,
so every entry point checks its input the same way as ``hydrocreep judge`` does.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Union

import numpy as np

from hydrocreep.model.design import Fluid, OperatingConditions, Transformer

if TYPE_CHECKING:
    from hydrocreep.specfile.loader import LoadedSpec
    from hydrocreep.specfile.models import DesignSpec

__all__ = ["SpecLike", "as_design_spec", "as_loaded_spec", "spec_from_design"]

#: Anything an entry point takes as a design.
SpecLike = Union[str, "os.PathLike[str]", "LoadedSpec", "DesignSpec", Mapping[str, Any]]


def as_loaded_spec(design: Any, fluid: Fluid | None = None, conditions: OperatingConditions | None = None) -> LoadedSpec:
    """A :class:`~hydrocreep.specfile.loader.LoadedSpec` of ``design`` (see the module's docstring);
    with a :class:`Transformer`, ``fluid`` and ``conditions`` complete it. Anything else is an
    :class:`~hydrocreep.errors.ArgumentError` naming ``spec``, the entry points' argument.

    Parameters
    ----------
    design
        a spec file's path, a LoadedSpec, a DesignSpec or a Transformer (SI)
    fluid
        Fluid, the oil (SI), with a Transformer; else None
    conditions
        OperatingConditions, the operating points (SI), with a Transformer; else None

    Returns
    -------
    loaded : LoadedSpec
        the spec with where each of its fields was written
    """
    from hydrocreep.errors import ArgumentError
    from hydrocreep.specfile.loader import LoadedSpec, load_spec
    from hydrocreep.specfile.models import DesignSpec
    from hydrocreep.specfile.yaml_source import SourceMap

    if isinstance(design, LoadedSpec):
        return design
    if isinstance(design, DesignSpec):
        return LoadedSpec("<spec>", design, SourceMap())
    if isinstance(design, (str, os.PathLike)):
        return load_spec(design)
    if isinstance(design, Transformer):
        if not isinstance(fluid, Fluid) or not isinstance(conditions, OperatingConditions):
            name, value = ("fluid", fluid) if not isinstance(fluid, Fluid) else ("conditions", conditions)
            raise ArgumentError(name, f"a Transformer needs its Fluid and OperatingConditions beside it, got "
                                      f"{type(value).__name__} for {name}")
        return as_loaded_spec(spec_from_design(design, fluid, conditions))
    if isinstance(design, Mapping):
        return _validated_mapping(design)
    raise ArgumentError("spec", f"expected a spec path, a spec or design objects, got {type(design).__name__}")


def as_design_spec(design: Any, fluid: Fluid | None = None, conditions: OperatingConditions | None = None) -> DesignSpec:
    """The validated spec of ``design`` (as :func:`as_loaded_spec`).

    Parameters
    ----------
    design
        a spec file's path, a LoadedSpec, a DesignSpec or a Transformer (SI)
    fluid
        Fluid, the oil (SI), with a Transformer; else None
    conditions
        OperatingConditions, the operating points (SI), with a Transformer; else None

    Returns
    -------
    spec : DesignSpec
        the validated spec
    """
    return as_loaded_spec(design, fluid, conditions).spec


def _validated_mapping(data: Mapping[str, Any]) -> LoadedSpec:
    from pydantic import ValidationError

    from hydrocreep.specfile.loader import LoadedSpec, cross_check, validation_problems
    from hydrocreep.specfile.models import DesignSpec
    from hydrocreep.specfile.problems import SpecError, SpecProblem, format_field
    from hydrocreep.specfile.yaml_source import SourceMap

    source = SourceMap()
    try:
        spec = DesignSpec.model_validate(dict(data))
    except ValidationError as error:
        raise SpecError(validation_problems(error, "<mapping>", source)) from None
    problems = [SpecProblem("<mapping>", None, format_field(path), message) for path, message in cross_check(spec)]
    if problems:
        raise SpecError(problems)
    return LoadedSpec("<mapping>", spec, source)


def spec_from_design(
    transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, name: str = "design",
) -> DesignSpec:
    """The spec of SI design objects (scalars; the conditions may hold several points, named
    ``p0``, ``p1``, ...). Values are written as their shortest decimal in SI units, which the
    exact unit conversion reads back as the same floats.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI scalars)
    fluid
        Fluid, the oil (SI scalars)
    conditions
        OperatingConditions, the operating points (SI; scalars or arrays of the points)
    name
        the design's name in the spec

    Returns
    -------
    spec : DesignSpec
        the spec of the design, its values in SI units
    """
    from hydrocreep.errors import ArgumentError, InputError

    def scalar(value: Any, what: str) -> float:
        if isinstance(value, (str, bytes)) or np.asarray(value).dtype.kind not in "iuf":
            raise ArgumentError(what, f"expected a number (SI), got {value!r:.60} ({type(value).__name__})")
        array = np.asarray(value, dtype=float)
        if array.size != 1:
            raise InputError(f"{what}: a design object for one machine holds scalars, got {array.size} values")
        return float(array.reshape(()))

    def si(value: Any, unit: str, what: str) -> str:
        return f"{scalar(value, what)!r} {unit}"

    t = transformer
    machine: dict[str, Any] = {
        "pistons": int(scalar(t.piston_count, "piston_count")),
        "piston_diameter": si(t.piston_diameter, "m", "piston_diameter"),
        "pitch_radius": si(t.pitch_radius, "m", "pitch_radius"),
        "swash_inclination": si(t.swash_inclination, "rad", "swash_inclination"),
        "port_wrap_angles": {"A": si(t.wrap_angle_A, "rad", "wrap_angle_A"), "B": si(t.wrap_angle_B, "rad", "wrap_angle_B"),
                             "T": si(t.wrap_angle_T, "rad", "wrap_angle_T")},
        "rotor_inertia": si(t.rotor_inertia, "kg*m^2", "rotor_inertia"),
        "fluid_volume": si(t.fluid_volume, "m^3", "fluid_volume"),
        "static_friction_torque": si(t.static_friction_torque, "N*m", "static_friction_torque"),
        "loss_coefficients": {"viscous": scalar(t.viscous_loss, "viscous_loss"),
                              "mechanical": scalar(t.mechanical_loss, "mechanical_loss"),
                              "leakage": scalar(t.leakage_coefficient, "leakage_coefficient")},
    }
    if t.coulomb_friction_torque is not None and np.isfinite(scalar(t.coulomb_friction_torque, "coulomb_friction_torque")):
        machine["coulomb_friction_torque"] = si(t.coulomb_friction_torque, "N*m", "coulomb_friction_torque")
    deltas, pressures, flows, tanks = np.broadcast_arrays(*(np.atleast_1d(np.asarray(x, dtype=float)) for x in (
        conditions.swash_angle, conditions.supply_pressure, conditions.load_flow, conditions.tank_pressure)))
    points = [{"name": f"p{k}", "swash_angle": f"{float(d)!r} rad", "supply_pressure": f"{float(p)!r} Pa",
               "load_flow": f"{float(q)!r} m^3/s", **({"tank_pressure": f"{float(tank)!r} Pa"} if tank else {})}
              for k, (d, p, q, tank) in enumerate(zip(deltas, pressures, flows, tanks))]
    document = {
        "name": name, "transformer": machine,
        "fluid": {"viscosity": si(fluid.viscosity, "Pa*s", "viscosity"),
                  "compressibility": si(fluid.compressibility, "1/Pa", "compressibility")},
        "operating_points": points,
    }
    return _validated_mapping(document).spec
