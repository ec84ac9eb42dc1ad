"""The creep assessment of operating points: every quantity of Sec. II-IV and a verdict.

:func:`assess_points` chains the model functions (:mod:`geometry`, :mod:`dynamics`, :mod:`creep`)
over arrays of operating points in one vectorised pass and classifies each point:

- ``stable``: the rotor runs without creep (``Z >= Z0(zeta)``, or ``zeta >= 1`` where creep
  is impossible and the margin is infinite);
- ``creeps``: ``Z < Z0(zeta)``, the first speed trough reaches zero (Eq. 23-33); this
  includes ``zeta = 0`` (no leakage and no viscous friction), where ``Z0`` is infinite and the
  rotor stick-slips for ever like the undamped spring-block, with margin 0;
- ``no-breakaway``: the supply torque ``a P_A / 2pi`` cannot overcome ``T_s``, so the rotor
  never starts (the start state of Eq. 14 would need ``P_B0 <= 0``);
- ``unstable``: ``zeta < 0``, no stable running at all (Sec. IV.A); with the non-negative
  loss coefficients a spec allows, Eq. 16 cannot give it, but the solver accepts any input;
- ``invalid-friction``: ``T_c >= T_s`` at the start state; the friction data contradict
  each other (Eq. 14 would start the rotor with zero or negative acceleration).

The checks are made in that order; a point takes the first that applies.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from dataclasses import dataclass, fields
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrocreep.model import back_pressure, creep, dynamics, geometry
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer, field_names

__all__ = ["QUANTITY_UNITS", "STARTING", "CreepAssessment", "GateReading", "Verdict", "assess_gate_reading", "assess_points",
           "startup_min_load_pressure"]

FloatArray = NDArray[np.float64]

#: The per-point quantities of a :class:`CreepAssessment` that the reports and data frames
#: give, in their order, with their SI units (``1``: dimensionless).
QUANTITY_UNITS: dict[str, str] = {
    "damping_ratio": "1",
    "natural_frequency": "rad/s",
    "steady_speed": "rad/s",
    "steady_load_pressure": "Pa",
    "creep_index": "1",
    "creep_threshold": "1",
    "margin": "1",
    "trough_ratio": "1",
    "lowest_stable_speed": "rad/s",
    "lowest_stable_flow": "m^3/s",
    "displacement_A": "m^3/rev",
    "displacement_B": "m^3/rev",
    "displacement_T": "m^3/rev",
    "breakaway_pressure_B": "Pa",
    "coulomb_torque": "N*m",
    "startup_min_load_pressure": "Pa",
}


class Verdict(str, enum.Enum):  # noqa: UP042 - StrEnum would change str(Verdict.X) in every report
    """Outcome of the creep test at one operating point."""

    STABLE = "stable"
    CREEPS = "creeps"
    NO_BREAKAWAY = "no-breakaway"
    UNSTABLE = "unstable"
    INVALID_FRICTION = "invalid-friction"

    def __str__(self) -> str:
        return self.value


#: The verdicts with a start-up to simulate (the others say there is none).
STARTING = (Verdict.STABLE, Verdict.CREEPS)

#: Verdicts in the order of their integer codes in :attr:`CreepAssessment.verdict_code`.
VERDICTS: tuple[Verdict, ...] = tuple(Verdict)
_CODE = {verdict: code for code, verdict in enumerate(VERDICTS)}

# Points per block when a large array is assessed in blocks along its first axis.
_CHUNK = 65_536


@dataclass(frozen=True)
class CreepAssessment:
    """Results for an array of operating points, SI units, all arrays of one shape.

    Quantities that a verdict makes meaningless are NaN there: the creep index, margin,
    trough ratio and lowest stable speed and flow of a point that never breaks away, whose
    friction data are invalid, or whose damping is not positive.

    Attributes
    ----------
    displacement_A, displacement_B, displacement_T
        signed V_A, V_B, V_T (Eq. 1), [m^3/rev]
    natural_frequency
        omega_n (Eq. 15), [rad/s]
    damping_ratio
        zeta (Eq. 16), [-]
    steady_speed
        omega_0 (Eq. 17), [rad/s]
    steady_load_pressure
        P_B at omega_0 (Eq. 12), [Pa]
    breakaway_pressure_B
        P_B0, load pressure at breakaway (Eq. 14), [Pa]; ``<= -P_T`` (the
        cavitation floor, :mod:`hydrocreep.model.back_pressure`) where it never breaks away
    (every load pressure here is relative to the tank pressure P_T, 0 unless the spec gives one)
    coulomb_torque
        T_c at the start state (Eq. 4, or as given), [N*m]
    creep_index
        Z (Eq. 25), [-]
    creep_threshold
        Z0(zeta) (Eq. 33), [-]; 0 for zeta >= 1
    margin
        Z / Z0, [-]; inf for zeta >= 1
    trough_ratio
        first-trough speed over steady speed, omega_min/omega_0, [-];
        NaN for zeta >= 1 (no trough)
    lowest_stable_speed
        omega_L (Eq. 35), [rad/s]; 0 for zeta >= 1
    lowest_stable_flow
        Q_BL (Eq. 36 corrected), [m^3/s]; negative when any flow is stable
    startup_min_load_pressure
        lowest load pressure of the closed-form start-up (first
        extremum of P_B(t) after breakaway), [Pa]; negative where the linear model of Eq. 10
        needs the oil to carry tension (cavitation: see ``hydrocreep simulate``)
    verdict_code
        index into :data:`VERDICTS`
    """

    displacement_A: FloatArray
    displacement_B: FloatArray
    displacement_T: FloatArray
    natural_frequency: FloatArray
    damping_ratio: FloatArray
    steady_speed: FloatArray
    steady_load_pressure: FloatArray
    breakaway_pressure_B: FloatArray
    coulomb_torque: FloatArray
    creep_index: FloatArray
    creep_threshold: FloatArray
    margin: FloatArray
    trough_ratio: FloatArray
    lowest_stable_speed: FloatArray
    lowest_stable_flow: FloatArray
    startup_min_load_pressure: FloatArray
    verdict_code: NDArray[np.int8]

    @property
    def shape(self) -> tuple[int, ...]:
        """The shape of the points' arrays."""
        return self.verdict_code.shape

    def verdict(self, index: int | tuple[int, ...] = ()) -> Verdict:
        """The verdict of one point (the only one for a scalar assessment).

        Parameters
        ----------
        index
            the point's index into the assessment's arrays; ``()`` for a scalar assessment

        Returns
        -------
        verdict : Verdict
            the point's verdict
        """
        return VERDICTS[int(self.verdict_code[index])]

    def verdicts(self) -> NDArray[np.object_]:
        """All verdicts as an object array of :class:`Verdict`.

        Returns
        -------
        verdicts : NDArray[np.object_]
            one :class:`Verdict` per point, of the assessment's shape
        """
        return np.asarray(VERDICTS, dtype=object)[self.verdict_code]

    def passed(self, min_margin: float | FloatArray = 1.0) -> NDArray[np.bool_]:
        """Whether each point passes a gate: verdict ``stable`` and ``margin >= min_margin``.

        Parameters
        ----------
        min_margin
            the least margin ``Z/Z0`` the gate accepts (a scalar or one per point), [-]

        Returns
        -------
        passed : NDArray[np.bool_]
            whether each point passes (bool), of the assessment's shape
        """
        with np.errstate(invalid="ignore"):
            return cast("NDArray[np.bool_]", (self.verdict_code == _CODE[Verdict.STABLE]) & (self.margin >= min_margin))

    def non_finite(self) -> NDArray[np.bool_]:
        """Points where an intermediate result of the model overflowed or is undefined (a value
        such as ``1e308`` where another was meant): they have no verdict, whatever the verdict
        code says. The quantities of Eq. 1-17 must be finite everywhere; the creep index also
        wherever a creep verdict was reached with ``zeta < 1``.

        Returns
        -------
        non_finite : NDArray[np.bool_]
            whether each point has a non-finite intermediate result (bool), of the assessment's shape
        """
        core = (self.displacement_A, self.displacement_B, self.displacement_T, self.natural_frequency,
                self.damping_ratio, self.steady_speed, self.steady_load_pressure, self.breakaway_pressure_B,
                self.coulomb_torque)
        bad = np.zeros(self.shape, dtype=bool)
        for values in core:
            bad |= ~np.isfinite(values)
        judged = (self.verdict_code == _CODE[Verdict.STABLE]) | (self.verdict_code == _CODE[Verdict.CREEPS])
        with np.errstate(invalid="ignore"):
            underdamped = judged & (self.damping_ratio < 1.0)
        bad |= underdamped & ~np.isfinite(self.creep_index)
        return bad

    def __getitem__(self, index: object) -> CreepAssessment:
        return CreepAssessment(**{name: getattr(self, name)[index] for name in field_names(CreepAssessment)})


def _expanded(values: FloatArray, shape: tuple[int, ...]) -> FloatArray:
    values = np.asarray(values, dtype=float)
    return values if values.shape == shape else np.array(np.broadcast_to(values, shape))


def startup_min_load_pressure(
    a: FloatArray, b: FloatArray, P_A: FloatArray, Q_B: ArrayLike, J: FloatArray, beta: ArrayLike, V0: ArrayLike,
    mu: ArrayLike, C_f: ArrayLike, C_d: ArrayLike, C_s: ArrayLike, impulse: FloatArray, omega_n: FloatArray, zeta: FloatArray,
    P_B_steady: FloatArray,
) -> FloatArray:
    """Lowest P_B of the closed-form start-up: ``P_B - P_B(steady)`` is a free response of
    Eq. 18 (P_B is affine in omega and omega', Eq. 12), starting from the start pressure and
    falling (the resting rotor delivers nothing while the load draws Q_B).

    Parameters
    ----------
    a, b
        port displacement magnitudes ``|V_A|``, ``|V_B|`` (Eq. 1), [m^3/rev]
    P_A
        supply pressure, [Pa]
    Q_B
        load flow, [m^3/s]
    J
        rotor inertia, [kg*m^2]
    beta
        oil compressibility, [1/Pa]
    V0
        oil volume between the transformer and the load, [m^3]
    mu
        dynamic viscosity, [Pa*s]
    C_f, C_d, C_s
        mechanical, viscous and leakage loss coefficients, [-]
    impulse
        breakaway impulse ``T_s - T_c`` (Eq. 14), [N*m]
    omega_n
        natural frequency (Eq. 15), [rad/s]
    zeta
        damping ratio (Eq. 16), [-]
    P_B_steady
        load pressure at the steady speed (Eq. 12), [Pa]

    Returns
    -------
    P_B_min : FloatArray
        lowest load pressure of the start-up, [Pa]
    """
    start = dynamics.load_pressure_from_motion(a, b, P_A, 0.0, impulse / J, J, mu, C_f, C_d)
    rate = (-np.asarray(C_s) * b * start / (2 * np.pi * np.asarray(mu)) - np.asarray(Q_B)) / (
        np.asarray(beta) * np.asarray(V0))
    t_min, deviation = dynamics.first_extremum(start - P_B_steady, rate, omega_n, zeta)
    return np.where(np.isfinite(t_min), np.minimum(P_B_steady + deviation, start), np.minimum(start, P_B_steady))


def assess_points(
    transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, *, verdicts_only: bool = False,
) -> CreepAssessment:
    """Evaluate the creep model at every operating point.

    ``verdicts_only`` computes what the verdict and the margin need and leaves the trough
    ratio, the lowest stable speed and flow and the start-up's lowest load pressure NaN (half
    the work; for searches that ask only whether a point passes, such as the advice).

    All fields of the three inputs broadcast together; the result has the broadcast shape.
    The Coulomb torque is taken from Eq. 4 at the start state where the transformer gives
    none (``None``, or NaN entries of an array).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    verdicts_only
        whether to compute only what the verdict and the margin need

    Returns
    -------
    assessment : CreepAssessment
        the results of every point, of the inputs' broadcast shape

    Raises
    ------
    ValueError
        If a swash angle lies outside ``0 < delta < pi - alpha_T/2``, where port B pumps and
        the model of Eq. 2-17 holds (:func:`hydrocreep.model.geometry.max_swash_angle`).
    """
    inputs = (transformer, fluid, conditions)
    shape = np.broadcast_shapes(*(np.shape(value) for item in inputs for value in _values(item)))
    _check_swash_angles(transformer, conditions)
    size = math.prod(shape)
    rows = max(1, _CHUNK // math.prod(shape[1:])) if shape else 1
    if size <= _CHUNK or rows >= shape[0]:
        return _assess(transformer, fluid, conditions, verdicts_only)
    # In blocks that keep the temporaries in cache (~1.5x faster for 10^6 points than whole),
    # each written into its rows of the result: the peak is the result and one block, not the
    # blocks and their concatenation.
    result: CreepAssessment | None = None
    for start in range(0, shape[0], rows):
        part = _assess(_block(transformer, shape, start, start + rows), _block(fluid, shape, start, start + rows),
                       _block(conditions, shape, start, start + rows), verdicts_only)
        if result is None:
            result = CreepAssessment(**{
                f.name: np.empty(shape, dtype=getattr(part, f.name).dtype) for f in fields(CreepAssessment)})
        for f in fields(CreepAssessment):
            getattr(result, f.name)[start:start + rows] = getattr(part, f.name)
    assert result is not None
    return result


@dataclass(frozen=True)
class GateReading:
    """What a gate reads of each point, SI, arrays of one shape: the verdict code (an index into
    :data:`VERDICTS`), the margin Z/Z0 (Eq. 25, 33; NaN where the verdict makes it meaningless,
    inf for zeta >= 1) and the steady speed omega_0 (Eq. 17) [rad/s], each to the bit as
    :func:`assess_points` gives it."""

    verdict_code: NDArray[np.int8]
    margin: FloatArray
    steady_speed: FloatArray


def assess_gate_reading(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions) -> GateReading:
    """:func:`assess_points`'s verdict, margin and steady speed alone, for searches that evaluate
    the gate at many points (the advice's grids). Nothing else is computed, and an intermediate
    quantity is not expanded along an axis its inputs do not vary on: where only the load flow
    varies along the last axis, the damping ratio and its critical line Z0 (Eq. 33, the costliest
    part) are solved once for the axis. Blocks and checks as :func:`assess_points`.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)

    Returns
    -------
    reading : GateReading
        the verdict codes, margins [-] and steady speeds [rad/s], of the inputs' broadcast shape
    """
    inputs = (transformer, fluid, conditions)
    shape = np.broadcast_shapes(*(np.shape(value) for item in inputs for value in _values(item)))
    _check_swash_angles(transformer, conditions)
    rows = max(1, _CHUNK // math.prod(shape[1:])) if shape else 1
    if math.prod(shape) <= _CHUNK or rows >= shape[0]:
        return _gate_reading(transformer, fluid, conditions)
    parts = [_gate_reading(_block(transformer, shape, start, start + rows), _block(fluid, shape, start, start + rows),
                           _block(conditions, shape, start, start + rows)) for start in range(0, shape[0], rows)]
    return GateReading(*(np.concatenate([getattr(part, f.name) for part in parts]) for f in fields(GateReading)))


def _gate_reading(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions) -> GateReading:
    """:func:`assess_gate_reading` of one block of points."""
    m = _sliding_model(transformer, fluid, conditions, expand=False)
    code, meaningful = _verdict_codes(m)
    _, _, margin, creeps = _margin(m, meaningful, rows_repeat=True)
    code[np.broadcast_to(creeps, m.shape)] = _CODE[Verdict.CREEPS]
    return GateReading(code, _expanded(margin, m.shape), _expanded(m.omega_0, m.shape))


def _values(item: Transformer | Fluid | OperatingConditions) -> list[ArrayLike]:
    return [getattr(item, f.name) for f in fields(item) if getattr(item, f.name) is not None]


def _block(item: Any, shape: tuple[int, ...], start: int, stop: int) -> Any:
    """The rows start:stop (first axis) of an input: fields that vary along the first axis are
    sliced (views), the others (scalars, or arrays broadcast along it) broadcast as they are."""
    def rows(value: Any) -> Any:
        array = np.asarray(value)
        if array.ndim == len(shape) and array.shape[0] == shape[0]:
            return array[start:stop]
        return value

    return dataclasses.replace(item, **{
        f.name: rows(getattr(item, f.name)) for f in fields(item) if getattr(item, f.name) is not None
    })


def _check_swash_angles(transformer: Transformer, conditions: OperatingConditions) -> None:
    delta = np.asarray(conditions.swash_angle, dtype=float)
    limit = geometry.max_swash_angle(transformer.wrap_angle_T)
    outside = ~((delta > 0.0) & (delta < limit))
    if np.any(outside):
        raise ValueError(
            "swash angle outside 0 < delta < 180 deg - alpha_T/2, where port B pumps: "
            f"{np.count_nonzero(outside)} point(s)"
        )


def _assess(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
            verdicts_only: bool = False) -> CreepAssessment:
    """:func:`assess_points` of one block of points: the linear model, the verdicts, the creep numbers."""
    m = _sliding_model(transformer, fluid, conditions)
    code, meaningful = _verdict_codes(m)
    Z, Z0, margin, creeps, trough, omega_L, Q_BL, P_B_min = _creep_numbers(
        m, transformer, fluid, conditions, meaningful, verdicts_only)
    code[creeps] = _CODE[Verdict.CREEPS]

    return CreepAssessment(
        displacement_A=m.V_A,
        displacement_B=m.V_B,
        displacement_T=m.V_T,
        natural_frequency=m.omega_n,
        damping_ratio=m.zeta,
        steady_speed=m.omega_0,
        steady_load_pressure=m.P_B_steady,
        breakaway_pressure_B=m.P_B0,
        coulomb_torque=m.T_c,
        creep_index=Z,
        creep_threshold=Z0,
        margin=margin,
        trough_ratio=trough,
        lowest_stable_speed=omega_L,
        lowest_stable_flow=Q_BL,
        startup_min_load_pressure=_expanded(P_B_min, m.shape),
        verdict_code=code,
    )


@dataclass(frozen=True)
class _SlidingModel:
    """The sliding rotor's linear model at every point, each array of one ``shape`` (SI): the
    port displacements V_A, V_B, V_T [m^3/rev] and their magnitudes a, b (Eq. 1), the supply
    P_A relative to the tank and the cavitation floor [Pa], J [kg*m^2], T_s and T_c [N*m] (T_c
    of Eq. 4 where the transformer gives none), omega_n (Eq. 15) [rad/s], zeta (Eq. 16) [-],
    omega_0 (Eq. 17) [rad/s], the steady load pressure and the breakaway one (the start state
    of Eq. 14) [Pa], and the loss coefficients C_f, C_d, C_s as the dynamics take them."""

    shape: tuple[int, ...]
    V_A: FloatArray
    V_B: FloatArray
    V_T: FloatArray
    a: FloatArray
    b: FloatArray
    P_A: FloatArray
    floor: FloatArray
    J: FloatArray
    T_s: FloatArray
    T_c: FloatArray
    omega_n: FloatArray
    zeta: FloatArray
    omega_0: FloatArray
    P_B_steady: FloatArray
    P_B0: FloatArray
    losses: dict[str, Any]


def _sliding_model(t: Transformer, f: Fluid, c: OperatingConditions, expand: bool = True) -> _SlidingModel:
    """:class:`_SlidingModel` of the points: every result field a new array of the full shape, or
    with ``expand=False`` of the shape its own inputs broadcast to."""
    delta = np.asarray(c.swash_angle, dtype=float)

    V_A, V_B, V_T = geometry.machine_port_displacements(t, delta)
    a, b = np.abs(V_A), np.abs(V_B)
    P_A = back_pressure.gauge_supply(c)     # the engines' pressures are relative to the tank
    floor = back_pressure.cavitation_floor(c)
    J, T_s = np.asarray(t.rotor_inertia, dtype=float), np.asarray(t.static_friction_torque, dtype=float)
    losses = {
        "mechanical_loss": t.mechanical_loss,
        "viscous_loss": t.viscous_loss,
        "leakage_coefficient": t.leakage_coefficient,
    }

    omega_n = dynamics.natural_frequency(a, b, J, f.compressibility, t.fluid_volume, **losses)
    zeta = dynamics.damping_ratio(
        a, b, J, f.compressibility, t.fluid_volume, f.viscosity, **losses
    )
    omega_0 = dynamics.steady_speed(a, b, P_A, c.load_flow, f.viscosity, **losses)
    P_B_steady = dynamics.steady_load_pressure(
        a, b, P_A, omega_0, f.viscosity, t.mechanical_loss, t.viscous_loss
    )
    P_B0 = dynamics.breakaway_load_pressure(a, b, P_A, T_s)
    T_c = dynamics.coulomb_friction_torque(a, b, P_A, P_B0, t.mechanical_loss)
    if t.coulomb_friction_torque is not None:
        given = np.asarray(t.coulomb_friction_torque, dtype=float)
        T_c = np.where(np.isnan(given), T_c, given)

    shape = np.broadcast_shapes(
        *(np.shape(x) for x in (V_A, V_B, V_T, omega_n, zeta, omega_0, P_B0, T_c, J, T_s, floor))
    )
    if expand:
        # Every result field is computed here (never the caller's array), so one that already
        # has the full shape is returned as it is; the others are expanded into new arrays.
        V_A, V_B, V_T, omega_n, zeta, omega_0, P_B_steady, P_B0, T_c = (
            _expanded(x, shape) for x in (V_A, V_B, V_T, omega_n, zeta, omega_0, P_B_steady, P_B0, T_c)
        )
        J, T_s, a, b, P_A = (np.broadcast_to(x, shape) for x in (J, T_s, a, b, P_A))
    return _SlidingModel(shape, V_A, V_B, V_T, a, b, P_A, floor, J, T_s, T_c, omega_n, zeta, omega_0, P_B_steady,
                         P_B0, losses)


def _verdict_codes(m: _SlidingModel) -> tuple[NDArray[np.int8], NDArray[np.bool_]]:
    """Each point's verdict code before creep is known (stable, unstable, invalid friction, no
    breakaway: the module's list) and whether its creep numbers mean something."""
    code = np.full(m.shape, _CODE[Verdict.STABLE], dtype=np.int8)
    no_breakaway = m.floor >= m.P_B0
    invalid_friction = ~no_breakaway & (m.T_c >= m.T_s)
    unstable = ~no_breakaway & ~invalid_friction & (m.zeta < 0.0)
    code[np.broadcast_to(unstable, m.shape)] = _CODE[Verdict.UNSTABLE]
    code[np.broadcast_to(invalid_friction, m.shape)] = _CODE[Verdict.INVALID_FRICTION]
    code[np.broadcast_to(no_breakaway, m.shape)] = _CODE[Verdict.NO_BREAKAWAY]
    return code, ~(no_breakaway | invalid_friction | unstable)


def _creep_numbers(m: _SlidingModel, t: Transformer, f: Fluid, c: OperatingConditions, meaningful: NDArray[np.bool_],
                   verdicts_only: bool) -> tuple[NDArray[Any], ...]:
    """``(Z, Z0, margin Z/Z0, creeps, trough ratio, omega_L [rad/s], Q_BL [m^3/s], P_B_min [Pa])``:
    the creep index and threshold (Eq. 23-33), whether the first trough reaches zero, the
    lowest stable speed and flow (Eq. 34-36) and the start-up's lowest load pressure, NaN where
    not ``meaningful`` (the last four NaN everywhere with ``verdicts_only``)."""
    every = bool(meaningful.all())
    J, T_s, T_c, omega_n, zeta, a, b, P_A = m.J, m.T_s, m.T_c, m.omega_n, m.zeta, m.a, m.b, m.P_A

    def only_meaningful(values: FloatArray) -> FloatArray:
        return values if every else np.where(meaningful, values, np.nan)

    Z, log_Z0, margin, creeps = _margin(m, meaningful)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore", under="ignore"):
        Z0 = np.exp(log_Z0)
        if verdicts_only:
            trough = omega_L = Q_BL = P_B_min = np.full(m.shape, np.nan)
        else:
            trough = only_meaningful(creep.trough_speed_ratio(Z, zeta))
            omega_L = only_meaningful(creep.lowest_stable_speed(Z0, T_s, T_c, J, omega_n))
            Q_BL = only_meaningful(creep.lowest_stable_flow(omega_L, a, b, P_A, f.viscosity, **m.losses))
            P_B_min = only_meaningful(startup_min_load_pressure(
                a, b, P_A, c.load_flow, J, f.compressibility, t.fluid_volume, f.viscosity, t.mechanical_loss,
                t.viscous_loss, t.leakage_coefficient, T_s - T_c, omega_n, zeta, m.P_B_steady))
    return Z, Z0, margin, creeps, trough, omega_L, Q_BL, P_B_min


def _margin(m: _SlidingModel, meaningful: NDArray[np.bool_], rows_repeat: bool = False) -> tuple[
        FloatArray, FloatArray, FloatArray, NDArray[np.bool_]]:
    """``(Z, ln Z0, margin Z/Z0, creeps)``: the creep index (Eq. 25), the logarithm of its threshold
    (Eq. 33), their ratio and whether the first trough reaches zero, Z and the margin NaN where
    not ``meaningful``; with ``rows_repeat``, ln Z0 of each distinct row of the damping ratios
    once (:func:`_log_threshold_by_rows`)."""
    every = bool(meaningful.all())

    def only_meaningful(values: FloatArray) -> FloatArray:
        return values if every else np.where(meaningful, values, np.nan)

    with np.errstate(divide="ignore", invalid="ignore", over="ignore", under="ignore"):
        Z = only_meaningful(creep.creep_index(m.J, m.omega_n, m.omega_0, m.T_s, m.T_c))
        log_Z0 = _log_threshold_by_rows(m.zeta) if rows_repeat else creep.log_creep_threshold(m.zeta)
        # Z/Z0 through logarithms: Z0 underflows for zeta within ~1e-5 of 1.
        log_Z = np.log(Z)
        margin = only_meaningful(np.where(m.zeta >= 1.0, np.inf, np.exp(log_Z - log_Z0)))
        creeps = meaningful & (m.zeta < 1.0) & (log_Z < log_Z0)
    return Z, log_Z0, margin, creeps


def _log_threshold_by_rows(zeta: FloatArray) -> FloatArray:
    """``ln Z0`` (Eq. 33, :func:`~hydrocreep.model.creep.log_creep_threshold`) of damping ratios
    (rows, n), each row that repeats another to the bit solved once. The damping ratio (Eq. 16)
    depends on the machine, the oil and the swash angle, not on the load flow or the supply
    pressure: along a search's row of a design parameter, points of one spec that differ only in
    how they are run have the same row of ratios, and one row's threshold is theirs (each element's
    solution depends on its own ratio alone: the same bits however the rows are batched)."""
    if zeta.ndim != 2 or zeta.shape[0] < 2 or zeta.shape[1] < 2:
        return creep.log_creep_threshold(zeta)
    rows = np.ascontiguousarray(zeta)
    keys = rows.view(np.dtype((np.void, rows.itemsize * rows.shape[1])))[:, 0]   # the bits of each row
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    if first.size == rows.shape[0]:
        return creep.log_creep_threshold(zeta)
    solved: FloatArray = creep.log_creep_threshold(rows[first])[inverse.ravel()]
    return solved
