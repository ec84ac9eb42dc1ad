"""Dormand and Prince's explicit Runge-Kutta method of order 8(5,3), DOP853: its dense output of
order 7 and terminal events, as ``scipy.integrate.solve_ivp(method="DOP853")`` computes them.

Written out here for one measured reason: ``import scipy.integrate`` costs 0.30 s (it loads
scipy.special, scipy.sparse and scipy.linalg for its other solvers), three times the whole
integration of a second of the piston model and more than the 0.25 s that
``hydrocreep simulate --model piston`` may add to the exact engine, which imports no scipy.
For the two or three states of the stick-slip model (:mod:`hydrocreep.engines.numerical`), float arithmetic
is also cheaper a step than numpy's on three-element arrays.

The iteration is scipy's step for step: the tableau of Hairer's ``dop853.f`` (the values of
scipy's ``dop853_coefficients``), the same starting step (Hairer, Norsett and Wanner, *Solving
Ordinary Differential Equations I*, Sec. II.4), the same error norm (the 5th- and 3rd-order
estimates combined, Sec. II.10), the same step factors (safety 0.9, between 0.2 and 10, none
above 1 right after a rejection), the same interpolant, and the same event location (Brent's
method on the interpolant, to 4 eps, :func:`hydrocreep.engines.roots.brentq`). ``tests/test_dop853.py``
compares the two step by step.
"""

from __future__ import annotations

import bisect
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from hydrocreep.engines.roots import brentq

__all__ = ["Event", "Interpolant", "Solution", "solve"]

Vector = list[float]
RightHandSide = Callable[[float, Vector], Sequence[float]]
#: A terminal event ``(g, direction)``: the integration stops where ``g(t, y)`` crosses zero
#: rising (+1), falling (-1) or either way (0).
Event = tuple[Callable[[float, Vector], float], int]

EPS = sys.float_info.epsilon
SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
ERROR_EXPONENT = -1.0 / 8.0   # the error estimate is of order 7
TOO_SMALL_STEP = "Required step size is less than spacing between numbers."
#: The message of a solve that took the most steps it was allowed (``max_steps``).
TOO_MANY_STEPS = "The integration took the most steps it was allowed."

# Butcher tableau: node c_s, the stages' rows of A as (column, coefficient) pairs (the zeros
# left out), the weights B, the error weights E3 and E5 (on the 12 stages and f at the step's
# end) and the interpolant's D; stages 13-15 serve the dense output only.
_C = (0.0, 0.05260015195876773, 0.0789002279381516, 0.1183503419072274, 0.2816496580927726, 0.3333333333333333, 0.25,
     0.3076923076923077, 0.6512820512820513, 0.6, 0.8571428571428571, 1.0, 1.0, 0.1, 0.2, 0.7777777777777778)
_A = (
    (),
    ((0, 0.05260015195876773),),
    ((0, 0.0197250569845379), (1, 0.0591751709536137)),
    ((0, 0.02958758547680685), (2, 0.08876275643042054)),
    ((0, 0.2413651341592667), (2, -0.8845494793282861), (3, 0.924834003261792)),
    ((0, 0.037037037037037035), (3, 0.17082860872947386), (4, 0.12546768756682242)),
    ((0, 0.037109375), (3, 0.17025221101954405), (4, 0.06021653898045596), (5, -0.017578125)),
    ((0, 0.03709200011850479), (3, 0.17038392571223998), (4, 0.10726203044637328), (5, -0.015319437748624402),
     (6, 0.008273789163814023)),
    ((0, 0.6241109587160757), (3, -3.3608926294469414), (4, -0.868219346841726), (5, 27.59209969944671),
     (6, 20.154067550477894), (7, -43.48988418106996)),
    ((0, 0.47766253643826434), (3, -2.4881146199716677), (4, -0.590290826836843), (5, 21.230051448181193),
     (6, 15.279233632882423), (7, -33.28821096898486), (8, -0.020331201708508627)),
    ((0, -0.9371424300859873), (3, 5.186372428844064), (4, 1.0914373489967295), (5, -8.149787010746927),
     (6, -18.52006565999696), (7, 22.739487099350505), (8, 2.4936055526796523), (9, -3.0467644718982196)),
    ((0, 2.273310147516538), (3, -10.53449546673725), (4, -2.0008720582248625), (5, -17.9589318631188),
     (6, 27.94888452941996), (7, -2.8589982771350235), (8, -8.87285693353063), (9, 12.360567175794303),
     (10, 0.6433927460157636)),
    ((0, 0.054293734116568765), (5, 4.450312892752409), (6, 1.8915178993145003), (7, -5.801203960010585),
     (8, 0.3111643669578199), (9, -0.1521609496625161), (10, 0.20136540080403034), (11, 0.04471061572777259)),
    ((0, 0.056167502283047954), (6, 0.25350021021662483), (7, -0.2462390374708025), (8, -0.12419142326381637),
     (9, 0.15329179827876568), (10, 0.00820105229563469), (11, 0.007567897660545699), (12, -0.008298)),
    ((0, 0.03183464816350214), (5, 0.028300909672366776), (6, 0.053541988307438566), (7, -0.05492374857139099),
     (10, -0.00010834732869724932), (11, 0.0003825710908356584), (12, -0.00034046500868740456),
     (13, 0.1413124436746325)),
    ((0, -0.42889630158379194), (5, -4.697621415361164), (6, 7.683421196062599), (7, 4.06898981839711),
     (8, 0.3567271874552811), (12, -0.0013990241651590145), (13, 2.9475147891527724), (14, -9.15095847217987)),
)
_B = ((0, 0.054293734116568765), (5, 4.450312892752409), (6, 1.8915178993145003), (7, -5.801203960010585),
      (8, 0.3111643669578199), (9, -0.1521609496625161), (10, 0.20136540080403034), (11, 0.04471061572777259))
_E3 = ((0, -0.18980075407240762), (5, 4.450312892752409), (6, 1.8915178993145003), (7, -5.801203960010585),
       (8, -0.4226823213237919), (9, -0.1521609496625161), (10, 0.20136540080403034), (11, 0.02265179219836082))
_E5 = ((0, 0.01312004499419488), (5, -1.2251564463762044), (6, -0.4957589496572502), (7, 1.6643771824549864),
       (8, -0.35032884874997366), (9, 0.3341791187130175), (10, 0.08192320648511571), (11, -0.022355307863886294))
_D = (
    ((0, -8.428938276109013), (5, 0.5667149535193777), (6, -3.0689499459498917), (7, 2.38466765651207),
     (8, 2.117034582445028), (9, -0.871391583777973), (10, 2.2404374302607883), (11, 0.6315787787694688),
     (12, -0.08899033645133331), (13, 18.148505520854727), (14, -9.194632392478356), (15, -4.436036387594894)),
    ((0, 10.427508642579134), (5, 242.28349177525817), (6, 165.20045171727028), (7, -374.5467547226902),
     (8, -22.113666853125306), (9, 7.733432668472264), (10, -30.674084731089398), (11, -9.332130526430229),
     (12, 15.697238121770845), (13, -31.139403219565178), (14, -9.35292435884448), (15, 35.81684148639408)),
    ((0, 19.985053242002433), (5, -387.0373087493518), (6, -189.17813819516758), (7, 527.8081592054236),
     (8, -11.57390253995963), (9, 6.8812326946963), (10, -1.0006050966910838), (11, 0.7777137798053443),
     (12, -2.778205752353508), (13, -60.19669523126412), (14, 84.32040550667716), (15, 11.99229113618279)),
    ((0, -25.69393346270375), (5, -154.18974869023643), (6, -231.5293791760455), (7, 357.6391179106141),
     (8, 93.40532418362432), (9, -37.45832313645163), (10, 104.0996495089623), (11, 29.8402934266605),
     (12, -43.53345659001114), (13, 96.32455395918828), (14, -39.17726167561544), (15, -149.72683625798564)),
)

_STAGES = 12
_EXTRA = (13, 14, 15)


def _rms(values: Sequence[float]) -> float:
    return math.sqrt(sum(v * v for v in values) / len(values))


def _initial_step(fun: RightHandSide, t0: float, y0: Vector, t_end: float, max_step: float, f0: Sequence[float],
                  rtol: float, atol: Vector) -> float:
    """The starting step of Hairer et al., Sec. II.4 (scipy's ``select_initial_step``), [s]."""
    interval = abs(t_end - t0)
    if interval == 0.0:
        return 0.0
    scale = [a + abs(v) * rtol for a, v in zip(atol, y0)]
    d0 = _rms([v / s for v, s in zip(y0, scale)])
    d1 = _rms([v / s for v, s in zip(f0, scale)])
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, interval)
    if not h0 > 0:   # a derivative too large (or not a number) for any step: fails at the first
        return 0.0
    y1 = [v + h0 * d for v, d in zip(y0, f0)]
    f1 = fun(t0 + h0, y1)
    d2 = _rms([(b - a) / s for a, b, s in zip(f0, f1, scale)]) / h0
    h1 = max(1e-6, h0 * 1e-3) if d1 <= 1e-15 and d2 <= 1e-15 else (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100 * h0, h1, interval, max_step)


def _combine(K: list[Sequence[float]], row: tuple[tuple[int, float], ...], i: int) -> float:
    return sum([a * K[j][i] for j, a in row])


class Interpolant:
    """The order-7 dense output of one accepted step, from ``t_old`` to ``t_old + h``."""

    __slots__ = ("F", "h", "t_old", "y_old")

    def __init__(self, fun: RightHandSide, t_old: float, h: float, y_old: Vector, y: Vector, f: Sequence[float],
                 K: list[Sequence[float]]) -> None:
        n = len(y)
        for s in _EXTRA:
            row = _A[s]
            K.append(fun(t_old + _C[s] * h, [y_old[i] + _combine(K, row, i) * h for i in range(n)]))
        f_old = K[0]
        F = []
        for i in range(n):
            delta = y[i] - y_old[i]
            column = [delta, h * f_old[i] - delta, 2 * delta - h * (f[i] + f_old[i])]
            column += [h * _combine(K, row, i) for row in _D]
            F.append(column[::-1])   # highest power first, as evaluated
        self.t_old, self.h, self.y_old, self.F = t_old, h, y_old, F

    def __call__(self, t: float) -> Vector:
        x = (t - self.t_old) / self.h
        factors = (x, 1.0 - x) * 3 + (x,)
        values = []
        for y0, column in zip(self.y_old, self.F):
            value = 0.0
            for coefficient, factor in zip(column, factors):
                value = (value + coefficient) * factor
            values.append(value + y0)
        return values


@dataclass
class Solution:
    """One integration: where it went, and why it stopped."""

    times: list[float]        # t0, the end of every accepted step, and where it stopped [s]
    states: list[Vector]      # the state at each of ``times``
    sample_times: list[float]  # the requested samples between t0 and the stop [s]
    samples: list[Vector]     # the state at each of them, from the interpolants
    status: int               # 0: reached t_end; 1: stopped by an event; -1: failed
    message: str
    event: int | None         # which event stopped it

    @property
    def t_final(self) -> float:
        """Where the integration stopped, [s]."""
        return self.times[-1]

    @property
    def y_final(self) -> Vector:
        """The state where the integration stopped, in the states' units."""
        return self.states[-1]


def _crosses(before: float, after: float, direction: int) -> bool:
    up = before <= 0.0 <= after
    down = before >= 0.0 >= after
    return (up and direction > 0) or (down and direction < 0) or ((up or down) and direction == 0)


def solve(fun: RightHandSide, t0: float, y0: Sequence[float], t_end: float, *, rtol: float,
          atol: float | Sequence[float], max_step: float = math.inf, first_step: float | None = None,
          events: Sequence[Event] = (), samples: Sequence[float] | None = None,
          max_steps: int | None = None) -> Solution:
    """Integrate ``y' = fun(t, y)`` from ``(t0, y0)`` towards ``t_end > t0``.

    ``rtol`` and ``atol`` (one or one per state) bound each step's error as in scipy;
    ``events`` are terminal: the first crossing of any stops the integration there;
    ``samples`` (ascending) asks for the state at those of them between t0 and the stop,
    exclusive, from the dense output; ``max_steps`` bounds the accepted steps (the solve then
    fails, status -1, with :data:`TOO_MANY_STEPS`).

    Parameters
    ----------
    fun
        the right-hand side ``fun(t, y)``, in the states' units per second
    t0
        start time, [s]
    y0
        start state, in the states' units
    t_end
        end time, [s]
    rtol
        relative tolerance of a step, [-]
    atol
        absolute tolerance of a step, in the states' units (one, or one a state)
    max_step
        the longest step, [s]
    first_step
        the first step's length, [s]; None to choose it as scipy does
    events
        terminal events ``(g, direction)``
    samples
        times at which the state is wanted, ascending, [s]; None for none
    max_steps
        most accepted steps, [-]; None for no bound

    Returns
    -------
    solution : Solution
        the accepted steps, the samples and why it stopped
    """
    if not t_end > t0:
        raise ValueError("t_end must be after t0")
    if not max_step > 0:
        raise ValueError("max_step must be positive")
    y = [float(v) for v in y0]
    n = len(y)
    atol = [float(atol)] * n if isinstance(atol, (int, float)) else [float(a) for a in atol]
    if not (rtol > 0 and len(atol) == n and all(a > 0 for a in atol)):
        raise ValueError("rtol and atol must be positive, atol one or one per state")
    f = list(fun(t0, y))
    if first_step is None:
        h_abs = _initial_step(fun, t0, y, t_end, max_step, f, rtol, atol)
    else:
        if not 0 < first_step <= t_end - t0:
            raise ValueError("first_step must be positive and not beyond t_end")
        h_abs = float(first_step)
    g = [event(t0, y) for event, _ in events]
    times, states = [t0], [y]
    sample_times: list[float] = []
    sampled: list[Vector] = []
    next_sample = bisect.bisect_right(samples, t0) if samples is not None else 0
    t = t0
    while True:
        if max_steps is not None and len(times) > max_steps:
            return Solution(times, states, sample_times, sampled, -1, TOO_MANY_STEPS, None)
        min_step = 10 * abs(math.nextafter(t, math.inf) - t)
        h_abs = min(h_abs, max_step) if h_abs >= min_step else min_step
        rejected = False
        while True:
            if h_abs < min_step:
                return Solution(times, states, sample_times, sampled, -1, TOO_SMALL_STEP, None)
            t_new = t + h_abs
            if t_new - t_end > 0:
                t_new = t_end
            h = t_new - t
            h_abs = abs(h)
            K: list[Sequence[float]] = [f]
            for s in range(1, _STAGES):
                row = _A[s]
                K.append(fun(t + _C[s] * h, [y[i] + _combine(K, row, i) * h for i in range(n)]))
            y_new = [y[i] + h * _combine(K, _B, i) for i in range(n)]
            f_new = list(fun(t + h, y_new))
            K.append(f_new)
            scale = [atol[i] + max(abs(y[i]), abs(y_new[i])) * rtol for i in range(n)]
            # squares as products: a float's ** raises OverflowError where * gives inf
            err5 = sum(e * e for e in (_combine(K, _E5, i) / scale[i] for i in range(n)))
            err3 = sum(e * e for e in (_combine(K, _E3, i) / scale[i] for i in range(n)))
            error_norm = 0.0 if err5 == 0 and err3 == 0 else abs(h) * err5 / math.sqrt((err5 + 0.01 * err3) * n)
            if error_norm < 1:
                factor = MAX_FACTOR if error_norm == 0 else min(MAX_FACTOR, SAFETY * error_norm ** ERROR_EXPONENT)
                h_abs *= min(1.0, factor) if rejected else factor
                break
            h_abs *= max(MIN_FACTOR, SAFETY * error_norm ** ERROR_EXPONENT)
            rejected = True
        t_old, y_old = t, y
        t, y, f = t_new, y_new, f_new
        interpolant: Interpolant | None = None
        stop: tuple[float, int] | None = None
        if events:
            g_new = [event(t, y) for event, _ in events]
            active = [k for k, (_, direction) in enumerate(events) if _crosses(g[k], g_new[k], direction)]
            if active:
                interpolant = Interpolant(fun, t_old, h, y_old, y, f, K)
                stop = min((brentq(lambda s, k=k, dense=interpolant: events[k][0](s, dense(s)), t_old, t,  # type: ignore[misc]
                                   xtol=4 * EPS, rtol=4 * EPS), k) for k in active)
            g = g_new
        finished = stop is not None or t - t_end >= 0
        if samples is not None:
            end = stop[0] if stop is not None else t
            last = bisect.bisect_left(samples, end) if finished else bisect.bisect_right(samples, end)
            if last > next_sample:
                if interpolant is None:
                    interpolant = Interpolant(fun, t_old, h, y_old, y, f, K)
                for sample in samples[next_sample:last]:
                    sample_times.append(sample)
                    sampled.append(interpolant(sample))
                next_sample = last
        if stop is not None:
            assert interpolant is not None
            times.append(stop[0])
            states.append(interpolant(stop[0]))
            return Solution(times, states, sample_times, sampled, 1, "A termination event occurred.", stop[1])
        times.append(t)
        states.append(y)
        if finished:
            return Solution(times, states, sample_times, sampled, 0, "The solver successfully reached the end of the "
                            "integration interval.", None)
