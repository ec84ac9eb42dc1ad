"""The severity of each rule in a run: its default (:data:`hydrocreep.gate.rules.REGISTRY`),
then the project config's ``[tool.hydrocreep.severity]``, then the command line's ``--select``
(error), ``--warn`` (warning) and ``--ignore`` (not reported), ``--strict-waivers``
(``unused-waiver`` an error).

An ``error`` fails the run; a ``warning`` and an ``info`` are reported and do not; an ignored
rule is not reported, and every report says which rules it ignored. A rule that is not
waivable (``invalid-spec``, ``not-checked``) cannot be set below its default severity: asking
for it is refused (exit 2), never applied silently. A rule named in two options of the command
line is refused too (which would win is not for the run to guess).
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from hydrocreep.errors import InputError
from hydrocreep.gate.rules import REGISTRY, SEVERITIES

__all__ = ["IGNORE", "LEVELS", "Severities", "level_problem", "resolve_severities", "rule_problem"]

IGNORE = "ignore"
#: What a rule may be set to, most severe first.
LEVELS = (*SEVERITIES, IGNORE)


def rule_problem(rule: str) -> str | None:
    """Why ``rule`` is no rule id (with the closest one), or None.

    Parameters
    ----------
    rule
        a rule id, as written

    Returns
    -------
    problem : str | None
        the message, or None
    """
    if rule in REGISTRY:
        return None
    close = difflib.get_close_matches(rule, REGISTRY, n=1)
    return f"no rule {rule!r}" + (f"; did you mean {close[0]!r}?" if close else f" (rules: {', '.join(REGISTRY)})")


def level_problem(rule: str, level: str) -> str | None:
    """Why ``rule`` cannot be set to ``level``, or None: an unknown level, or a rule that is not
    waivable set below its default severity.

    Parameters
    ----------
    rule
        a rule id
    level
        a severity, as written (``error``, ``warning``, ``info``, ``ignore``)

    Returns
    -------
    problem : str | None
        the message, or None
    """
    if level not in LEVELS:
        return f"expected one of {', '.join(LEVELS)}, not {level!r}"
    default = REGISTRY[rule].severity
    if not REGISTRY[rule].waivable and LEVELS.index(level) > LEVELS.index(default):
        return (f"{rule} is not waivable: its severity cannot be set below {default} (every report of it is part "
                "of the run's result)")
    return None


@dataclass(frozen=True)
class Severities:
    """Each rule's severity in a run (one of :data:`LEVELS`), and where each that differs from
    the default was set (``--warn``, ``pyproject.toml [tool.hydrocreep]``...)."""

    levels: dict[str, str] = field(default_factory=lambda: {rule.id: rule.severity for rule in REGISTRY.values()})
    origins: dict[str, str] = field(default_factory=dict)

    def of(self, rule: str) -> str:
        """The rule's severity, or ``ignore``.

        Parameters
        ----------
        rule
            a rule id

        Returns
        -------
        level : str
            ``error``, ``warning``, ``info`` or ``ignore``
        """
        return self.levels[rule]

    def blocks(self, rule: str) -> bool:
        """Whether a finding of the rule fails the run (its severity is ``error``).

        Parameters
        ----------
        rule
            a rule id

        Returns
        -------
        blocks : bool
            bool
        """
        return self.levels[rule] == "error"

    def ignored(self, rule: str) -> bool:
        """Whether the rule's findings are left out (its severity is ``ignore``).

        Parameters
        ----------
        rule
            a rule id

        Returns
        -------
        ignored : bool
            bool
        """
        return self.levels[rule] == IGNORE

    @property
    def ignored_rules(self) -> tuple[str, ...]:
        """The rules the run does not report, in registry order."""
        return tuple(rule for rule in REGISTRY if self.ignored(rule))

    @property
    def changed(self) -> list[tuple[str, str, str]]:
        """(rule, severity, where it was set) of each rule whose severity is not its default, in
        registry order."""
        return [(rule, self.levels[rule], self.origins[rule]) for rule in REGISTRY
                if self.levels[rule] != REGISTRY[rule].severity]


def _split(values: Iterable[str] | None) -> list[str]:
    """``--warn a,b --warn c``: the rule ids, in order (blanks around a comma dropped)."""
    return [part.strip() for value in values or () for part in value.split(",") if part.strip()]


def resolve_severities(config: Mapping[str, str] | None = None, config_origin: str = "the project config", *,
                       select: Sequence[str] | None = None, warn: Sequence[str] | None = None,
                       ignore: Sequence[str] | None = None, strict_waivers: bool = False) -> Severities:
    """The run's severities: defaults, the project ``config``'s table (already checked, see
    :func:`level_problem`), then the command line's options; an :class:`InputError` naming the
    option for an unknown rule, a rule in two options, or a rule that is not waivable set below
    its default.

    Parameters
    ----------
    config
        the config's ``severity`` table, rule -> level, or None
    config_origin
        the config, as a message names it
    select, warn, ignore
        the rule ids of ``--select``, ``--warn``, ``--ignore``, or None
    strict_waivers
        whether ``unused-waiver`` is an error (``--strict-waivers``)

    Returns
    -------
    severities : Severities
        Severities
    """
    found = Severities()
    for rule, level in (config or {}).items():
        found.levels[rule], found.origins[rule] = level, config_origin
    given: dict[str, tuple[str, str]] = {}
    asked = [("--select", "error", _split(select)), ("--warn", "warning", _split(warn)),
             ("--ignore", IGNORE, _split(ignore)), ("--strict-waivers", "error", ["unused-waiver"] if strict_waivers else [])]
    for option, level, rules in asked:
        for rule in rules:
            problem = rule_problem(rule) or level_problem(rule, level)
            if problem is not None:
                raise InputError(f"{option} {rule}: {problem}")
            other, other_level = given.get(rule, (option, level))
            if other_level != level:
                raise InputError(f"{option} {rule}: the rule is also given to {other}; give each rule one severity")
            given[rule] = (option, level)
            found.levels[rule], found.origins[rule] = level, option
    return found
