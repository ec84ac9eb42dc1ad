"""Every quantity of a design, declared once.

Each entry names a field of the spec by its dotted path and says everything the tool needs to
know about it: the paper's symbol, the solver field it becomes (:class:`~hydrocreep.model.design.
Transformer`, :class:`~hydrocreep.model.design.Fluid` or :class:`~hydrocreep.model.design.
OperatingConditions`), its unit, the interval the model is valid in (the model's own limits:
a loss coefficient C_f < 1, a swash angle short of the port-T limit), its kind (``design``,
``operation``, ``fluid``), the roles it can take (``sweep``, ``tolerance``, ``advice``,
``fit``) and a typical physical range with its source, which advice stays inside.

The spec's fields (their section models' fields, :mod:`hydrocreep.specfile.sections`: whether a
spec must give one, the note its description adds, a count's whole number, its place among its
section's fields), the conversion of a spec to the solver's inputs
(:class:`~hydrocreep.specfile.models.DesignSpec`), the sweep, tolerance, advice and fit tables,
and the one validity check (:mod:`hydrocreep.model.validity`) derive from this table: adding a
field is one entry here plus its physics, the solver field it feeds (docs/quantities.md).

Intervals that depend on another field (the swash angle's limit pi - alpha_T/2 of Eq. 1, the
wrap angles' sum) are joint constraints, checked by :mod:`hydrocreep.model.validity` on the values
of every field together.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

if TYPE_CHECKING:
    from hydrocreep.model.design import Fluid, OperatingConditions, Transformer

    #: The solver's inputs: the machine, the oil, the operating points (SI).
    SolverInputs = tuple[Transformer, Fluid, OperatingConditions]

__all__ = [
    "BY_PATH",
    "CONDITIONS",
    "INPUTS",
    "MAX_OIL_TEMPERATURE",
    "MAX_STEADY_SPEED",
    "MIN_OIL_TEMPERATURE",
    "QUANTITIES",
    "SWEEPABLE",
    "TEMPERATURE",
    "Kind",
    "Quantity",
    "Role",
    "quantity_at",
    "with_role",
    "with_values",
]

Kind = Literal["design", "operation", "fluid"]

#: The solver's inputs in their order (:data:`SolverInputs`), by the name a quantity's ``target`` gives.
INPUTS = ("transformer", "fluid", "point")
Role = Literal["sweep", "tolerance", "advice", "fit"]

_DEG = math.pi / 180.0
_MM = 1e-3
_L_PER_MIN = 1e-3 / 60.0

#: Highest steady speed taken as physical, [rad/s] (20,000 rpm). Axial-piston machines of the
#: size the model describes run below about 10,000 rpm; a steady speed above this ceiling means
#: a port displacement near zero (a port wrap angle of a few thousandths of a degree, a swash
#: angle at its limit): a mistake in the spec, reported as such rather than judged.
MAX_STEADY_SPEED = 20_000.0 * 2.0 * math.pi / 60.0

#: The path of the oil temperature of every operating point.
TEMPERATURE = "temperature"
#: The fields of an operating point (its conditions, not the machine's design).
CONDITIONS = ("swash_angle", "supply_pressure", "load_flow", "tank_pressure", TEMPERATURE)


@dataclass(frozen=True)
class Quantity:
    """One quantity of a design (SI inside; ``display_unit`` and ``display_factor`` at the edges:
    SI value / display_factor - display_offset = the value shown).

    ``low`` and ``high`` bound the interval the model is valid in (``low_included``,
    ``high_included`` say whether the ends belong to it); ``typical`` is the range a machine of
    the kind the paper models has, with its ``typical_source``; advice does not leave it.
    """

    path: str
    symbol: str
    name: str
    target: Literal["transformer", "fluid", "point"]
    field: str
    dimension: str | None          # the spec's dimension name; None for a plain number
    display_unit: str
    display_factor: float
    kind: Kind
    roles: frozenset[str] = frozenset()
    low: float = 0.0
    high: float = math.inf
    low_included: bool = False
    high_included: bool = False
    typical: tuple[float, float] | None = None
    typical_source: str = ""
    equation: str = ""
    inverse: bool = False          # stored as its reciprocal (bulk modulus -> compressibility)
    display_offset: float = 0.0    # a temperature shown in degC
    #: the solver's field as a function of the quantity's values, for one that is not a field
    #: of the solver itself (the oil temperature: the viscosity of the spec's oil there)
    transform: Any = dataclasses.field(default=None, compare=False)
    #: a short name and the symbol as typeset, for an axis or a column (default: name, symbol)
    short: str = ""
    glyph: str = ""
    #: the spec's field: whether a spec must give it (else it may be left out, None), text added to
    #: its description, whether it is a whole number (a count), and the field of its section it
    #: is listed after in the schema and the messages (None: after the section's quantities
    #: listed so far; the section's first quantity, first)
    required: bool = False
    note: str = ""
    integer: bool = False
    listed_after: str | None = None

    @property
    def description(self) -> str:
        """``J, rotor moment of inertia (Eq. 12)``: the spec schema's description."""
        where = f" ({self.equation})" if self.equation else ""
        return f"{self.symbol}, {self.name}{where}"

    @property
    def section(self) -> str:
        """``transformer.loss_coefficients``: the spec section whose model holds the field (the
        path's parent; ``operating_points`` for an operating point's quantity)."""
        return self.path.rpartition(".")[0] or "operating_points"

    @property
    def key(self) -> str:
        """``mechanical``: the field's name in its section (the path's last part)."""
        return self.path.rpartition(".")[2]

    @property
    def label(self) -> str:
        """``rotor inertia J [kg*m^2]``: an axis label (the short name, the typeset symbol, the
        display unit)."""
        return f"{self.short or self.name} {self.glyph or self.symbol} [{self.display_unit or '-'}]"

    def shown(self, value: Any) -> Any:
        """SI ``value`` in the display unit.

        Parameters
        ----------
        value
            the quantity's value(s), SI

        Returns
        -------
        value : Any
            in the display unit (``display_unit``)
        """
        return np.asarray(value) / self.display_factor - self.display_offset

    @property
    def input_index(self) -> int:
        """Where the input holding this quantity stands among the solver's inputs (:data:`INPUTS`)."""
        return INPUTS.index(self.target)

    def solver_field(self, inputs: SolverInputs) -> Any:
        """The solver's field this quantity acts through, as the inputs hold it (SI; an inverse
        quantity's reciprocal, the compressibility for the bulk modulus; None where it is not given).

        Parameters
        ----------
        inputs
            Transformer, Fluid, OperatingConditions: the solver's inputs (SI)

        Returns
        -------
        value : Any
            the solver field's value(s), SI; None where not given
        """
        return getattr(inputs[self.input_index], self.field, None)

    def value_in(self, inputs: SolverInputs) -> Any:
        """The quantity's value(s) in the solver's inputs, SI as the spec writes it (the bulk
        modulus, not the compressibility); None where the inputs do not hold it (a field not
        given, or one the solver sees only through another, as the oil temperature).

        Parameters
        ----------
        inputs
            Transformer, Fluid, OperatingConditions: the solver's inputs (SI)

        Returns
        -------
        value : Any
            the quantity's value(s), SI (in ``si_unit``); None where the inputs do not hold it
        """
        field = None if self.transform is not None else self.solver_field(inputs)
        if field is None:
            return None
        return 1.0 / np.asarray(field, dtype=float) if self.inverse else field

    def stored(self, values: Any) -> Any:
        """The quantity's values (SI, as the spec writes them) as its solver field holds them:
        transformed (the oil temperature to a viscosity), inverted (a bulk modulus to the
        compressibility), or as they are.

        Parameters
        ----------
        values
            the quantity's value(s), SI (in ``si_unit``)

        Returns
        -------
        values : Any
            as the solver field holds them, SI
        """
        if self.transform is not None:
            return self.transform(np.asarray(values, dtype=float))
        if self.inverse:
            return 1.0 / np.asarray(values, dtype=float)
        return values

    def with_value(self, inputs: SolverInputs, values: Any) -> SolverInputs:
        """The solver's inputs with this quantity set to ``values`` (SI, as the spec writes it).

        Parameters
        ----------
        inputs
            Transformer, Fluid, OperatingConditions: the solver's inputs (SI)
        values
            the quantity's value(s), SI (in ``si_unit``), a scalar or one per point

        Returns
        -------
        inputs : SolverInputs
            Transformer, Fluid, OperatingConditions: the inputs with the quantity set (SI)
        """
        changed: list[Any] = list(inputs)
        changed[self.input_index] = dataclasses.replace(changed[self.input_index], **{self.field: self.stored(values)})
        transformer, fluid, conditions = changed
        return transformer, fluid, conditions

    def contains(self, value: Any) -> Any:
        """Whether SI ``value`` (array) lies in the valid interval (NaN does not).

        Parameters
        ----------
        value
            the quantity's value(s), SI (in ``si_unit``)

        Returns
        -------
        inside : Any
            whether each value lies in the valid interval (bool); of the shape of ``value``
        """
        v = np.asarray(value, dtype=float)
        with np.errstate(invalid="ignore"):
            above = v >= self.low if self.low_included else v > self.low
            below = v <= self.high if self.high_included else v < self.high
        return above & below

    def interval_text(self) -> str:
        """``0 < C_f < 1``: the valid interval for a message.

        Returns
        -------
        str : str
            the valid interval, in the paper's symbol
        """
        left = f"{self._show(self.low)} {'<=' if self.low_included else '<'} "
        right = f" {'<=' if self.high_included else '<'} {self._show(self.high)}" if math.isfinite(self.high) else ""
        return f"{left}{self.symbol}{right}"

    def _show(self, value: float) -> str:
        shown = float(self.shown(value))
        unit = f" {self.display_unit}" if self.display_unit else ""
        return f"{shown:.6g}{unit}"


#: The oil temperatures the viscosity relation is taken to hold at, [K]: -60 to 200 degC. The
#: Walther relation of ASTM D341 is a fit of a liquid oil's viscosity; below the pour point of
#: the most fluid hydraulic oils (about -60 degC) the oil is no liquid, above about 200 degC a
#: mineral oil passes its flash point and cracks. A temperature outside is refused, never
#: extrapolated to (a viscosity at 1e300 K is no oil's).
MIN_OIL_TEMPERATURE, MAX_OIL_TEMPERATURE = 213.15, 473.15
_OIL_TEMPERATURES = ("between the pour point of the most fluid hydraulic oils (about -60 degC) and the flash "
                     "point of mineral oils (above 200 degC)")

_D: Kind = "design"
_O: Kind = "operation"
_F: Kind = "fluid"
_ALL = frozenset({"sweep", "tolerance", "advice"})
_FIT = frozenset({"sweep", "tolerance", "advice", "fit"})
_DATASHEETS = "axial-piston pumps and motors of 10 to 1,000 cm^3/rev (manufacturers' data sheets)"

QUANTITIES: tuple[Quantity, ...] = (
    Quantity("transformer.pistons", "N", "number of pistons", "transformer", "piston_count", None, "", 1.0, _D,
             frozenset({"sweep"}), low=1.0, high=100.0, low_included=True, high_included=True,
             typical=(5.0, 13.0), typical_source=_DATASHEETS,
             short="number of pistons", glyph="N", required=True, integer=True),
    Quantity("transformer.piston_diameter", "d", "piston diameter", "transformer", "piston_diameter", "length", "mm",
             _MM, _D, frozenset({"sweep", "tolerance"}), typical=(5e-3, 60e-3), typical_source=_DATASHEETS,
             short="piston diameter", glyph="d", required=True),
    Quantity("transformer.pitch_radius", "R", "radius of the piston pitch circle", "transformer", "pitch_radius",
             "length", "mm", _MM, _D, frozenset({"sweep", "tolerance"}), equation="Eq. 1",
             typical=(10e-3, 150e-3), typical_source=_DATASHEETS,
             short="pitch radius", glyph="R", required=True),
    Quantity("transformer.swash_inclination", "gamma", "inclination of the swash plate", "transformer",
             "swash_inclination", "angle", "deg", _DEG, _D, frozenset({"sweep", "tolerance"}), high=math.pi / 2,
             equation="Eq. 1", typical=(5 * _DEG, 21 * _DEG),
             typical_source="swash plates of axial-piston units tilt up to 15-21 deg (manufacturers' data sheets)",
             short="swash-plate inclination", glyph="γ", required=True),
    Quantity("transformer.port_wrap_angles.A", "alpha_A", "wrap angle of supply port A", "transformer",
             "wrap_angle_A", "angle", "deg", _DEG, _D, frozenset({"sweep", "tolerance"}), high=math.pi, equation="Eq. 1",
             short="wrap angle of port A", glyph="α_A", required=True),
    Quantity("transformer.port_wrap_angles.B", "alpha_B", "wrap angle of load port B", "transformer",
             "wrap_angle_B", "angle", "deg", _DEG, _D, frozenset({"sweep", "tolerance"}), high=math.pi, equation="Eq. 1",
             short="wrap angle of port B", glyph="α_B", required=True),
    Quantity("transformer.port_wrap_angles.T", "alpha_T", "wrap angle of tank port T", "transformer",
             "wrap_angle_T", "angle", "deg", _DEG, _D, frozenset({"sweep", "tolerance"}), high=math.pi, equation="Eq. 1",
             short="wrap angle of port T", glyph="α_T", required=True),
    Quantity("transformer.rotor_inertia", "J", "rotor moment of inertia", "transformer", "rotor_inertia",
             "moment of inertia", "kg*m^2", 1.0, _D, _FIT, equation="Eq. 12", typical=(1e-4, 1.0),
             typical_source="rotary groups of " + _DATASHEETS,
             short="rotor inertia", glyph="J", required=True),
    Quantity("transformer.fluid_volume", "V0", "oil volume between transformer and load", "transformer",
             "fluid_volume", "volume", "L", 1e-3, _D, _FIT, equation="Eq. 10", typical=(0.05e-3, 50e-3),
             typical_source="a transformer's chambers and the line to a load of 0.1 to 10 m (hydraulic circuits)",
             short="oil volume of port B", glyph="V₀", required=True),
    Quantity("transformer.static_friction_torque", "T_s", "static (breakaway) friction torque", "transformer",
             "static_friction_torque", "torque", "N*m", 1.0, _D, _FIT, equation="Eq. 14",
             typical=(0.1, 500.0), typical_source="breakaway torques of " + _DATASHEETS,
             short="static friction torque", glyph="T_s", required=True),
    Quantity("transformer.coulomb_friction_torque", "T_c", "Coulomb friction torque", "transformer",
             "coulomb_friction_torque", "torque", "N*m", 1.0, _D, _FIT, low_included=True, equation="Eq. 4",
             typical=(0.0, 500.0), typical_source="at most the breakaway torque (Eq. 14)",
             short="Coulomb friction torque", glyph="T_c",
             note="omit to use Eq. 4 at the start state"),
    Quantity("transformer.loss_coefficients.viscous", "C_d", "viscous friction torque loss coefficient",
             "transformer", "viscous_loss", None, "", 1.0, _D, _FIT, low_included=True, equation="Eq. 5",
             typical=(1e3, 1e6), typical_source="Wilson-type coefficients of oil axial-piston units "
                                               "(Pourmovahed et al. 1992: about 2e4 to 3e5)",
             short="viscous loss coefficient", glyph="C_d", required=True),
    Quantity("transformer.loss_coefficients.mechanical", "C_f", "mechanical friction torque loss coefficient",
             "transformer", "mechanical_loss", None, "", 1.0, _D, _FIT, low_included=True, high=1.0,
             equation="Eq. 4", typical=(0.0, 0.2),
             typical_source="Wilson-type coefficients of oil axial-piston units (Pourmovahed et al. 1992: 0.02 to 0.1)",
             short="mechanical loss coefficient", glyph="C_f", required=True),
    Quantity("transformer.loss_coefficients.leakage", "C_s", "laminar leakage coefficient", "transformer",
             "leakage_coefficient", None, "", 1.0, _D, _FIT, low_included=True, equation="Eq. 8",
             typical=(1e-10, 1e-7), typical_source="Wilson-type coefficients of oil axial-piston units "
                                                  "(Pourmovahed et al. 1992: about 1e-9 to 1e-8)",
             short="leakage coefficient", glyph="C_s", required=True),
    Quantity("fluid.viscosity", "mu", "dynamic viscosity", "fluid", "viscosity", "dynamic viscosity", "mPa*s",
             1e-3, _F, _ALL, equation="Eq. 5, 8", typical=(2e-3, 0.5),
             typical_source="hydraulic oils of ISO VG 10 to 100 between their cold start and 90 degC (ISO 3448)",
             short="oil viscosity", glyph="μ"),
    Quantity("fluid.compressibility", "beta", "oil compressibility", "fluid", "compressibility", "compressibility",
             "1/GPa", 1e-9, _F, frozenset({"sweep", "tolerance"}), equation="Eq. 10", typical=(0.5e-9, 3.3e-9),
             typical_source="the reciprocal of the bulk modulus's range",
             short="oil compressibility", glyph="β", listed_after="bulk_modulus"),
    Quantity("fluid.bulk_modulus", "1/beta", "bulk modulus", "fluid", "compressibility", "pressure", "GPa", 1e9, _F,
             _ALL, equation="Eq. 10", inverse=True, typical=(0.3e9, 2.0e9),
             typical_source="mineral hydraulic oils: 1.4 to 1.8 GPa free of air, less with entrained air and "
                            "hoses (the effective bulk modulus of a circuit)",
             short="oil bulk modulus", glyph="1/β", listed_after="thermal_expansion"),
    Quantity("swash_angle", "delta", "swash-plate rotation (control angle)", "point", "swash_angle", "angle", "deg",
             _DEG, _O, _ALL, high=math.pi, equation="Eq. 1",
             short="swash angle", glyph="δ",
             required=True, listed_after="name"),
    Quantity("supply_pressure", "P_A", "supply pressure at port A", "point", "supply_pressure", "pressure", "MPa",
             1e6, _O, _ALL, equation="Eq. 12", typical=(0.5e6, 45e6),
             typical_source="axial-piston units are rated for nominal pressures up to 35-45 MPa "
                            "(manufacturers' data sheets)",
             short="supply pressure", glyph="P_A", required=True),
    Quantity("load_flow", "Q_B", "flow taken by the load at port B", "point", "load_flow", "volume flow", "L/min",
             _L_PER_MIN, _O, _ALL, low_included=True, equation="Eq. 10",
             short="load flow", glyph="Q_B",
             note="a constant-flow load (a throttle sets its own)"),
    Quantity("tank_pressure", "P_T", "back (charge) pressure at tank port T", "point", "tank_pressure", "pressure",
             "MPa", 1e6, _O, frozenset({"sweep"}), low_included=True, equation="Eq. 2-4, 8", typical=(0.0, 3e6),
             typical_source="open circuits return at 0.1-0.5 MPa; charged circuits and vendors' ratings use back "
                            "pressures up to 1.5-3 MPa (manufacturers' data sheets)",
             short="tank pressure", glyph="P_T",
             note="on the scale of the other pressures, on which the oil cavitates at 0; the engines work "
                  "relative to it (docs/derivations.md section 24); 0 if not given"),
    Quantity(TEMPERATURE, "theta", "oil temperature", "fluid", "viscosity", "temperature", "degC", 1.0, _O,
             frozenset({"sweep", "tolerance"}), low=MIN_OIL_TEMPERATURE, high=MAX_OIL_TEMPERATURE,
             low_included=True, high_included=True, display_offset=273.15,
             typical=(MIN_OIL_TEMPERATURE, MAX_OIL_TEMPERATURE), typical_source=_OIL_TEMPERATURES,
             short="oil temperature", glyph="T",
             note="with a viscosity-temperature fluid", listed_after="load_flow"),
)

#: Each quantity by its dotted path; an operating point's fields also under
#: ``operating_points.<name>``.
BY_PATH: dict[str, Quantity] = {q.path: q for q in QUANTITIES}
for _name in CONDITIONS:
    BY_PATH[f"operating_points.{_name}"] = BY_PATH[_name]


def quantity_at(path: str) -> Quantity:
    """The quantity declared at ``path`` (KeyError if none is).

    Parameters
    ----------
    path
        the spec field's dotted path (``transformer.loss_coefficients.mechanical``)

    Returns
    -------
    quantity : Quantity
        the quantity declared there
    """
    return BY_PATH[path]


def with_role(role: Role) -> tuple[Quantity, ...]:
    """The quantities that can take ``role``, in declaration order.

    Parameters
    ----------
    role
        ``sweep``, ``tolerance``, ``advice`` or ``fit``

    Returns
    -------
    quantities : tuple[Quantity, ...]
        tuple of Quantity, those that can take the role
    """
    return tuple(q for q in QUANTITIES if role in q.roles)


#: Every sweepable quantity (and so every one a tolerance, the advice or a fit may move), by its
#: dotted path in the spec.
SWEEPABLE: dict[str, Quantity] = {path: q for path, q in BY_PATH.items() if "sweep" in q.roles}


def with_values(inputs: SolverInputs, settings: Sequence[tuple[Quantity, Any]]) -> SolverInputs:
    """The solver's inputs with each quantity set to its values (:meth:`Quantity.with_value`).

    Parameters
    ----------
    inputs
        Transformer, Fluid, OperatingConditions: the solver's inputs (SI)
    settings
        each quantity with its value(s), SI (in its ``si_unit``)

    Returns
    -------
    inputs : SolverInputs
        Transformer, Fluid, OperatingConditions: the inputs with every quantity set (SI)
    """
    for quantity, values in settings:
        inputs = quantity.with_value(inputs, values)
    return inputs
