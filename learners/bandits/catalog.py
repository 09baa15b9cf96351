"""The rules by name, their parameters, and the thesis's numbers for them.

Table 2.7.1 (X = 1000, T = 10000, best parameters) and Appendix 0 (X = 1000, T = 1000, each
rule over a range of its parameter) are kept here as data, next to the rule that produces them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from learners.bandits.comparison import ReinforcementComparison
from learners.bandits.egreedy import ConstantAlpha, EpsilonGreedy, Greedy
from learners.bandits.pursuit import Pursuit
from learners.bandits.roundrobin import RoundRobin
from learners.bandits.rule import Rule
from learners.bandits.softmax import Softmax
from learners.bandits.testbed import check_count
from learners.bandits.ucb import UCB
from learners.errors import InputError


@dataclass(frozen=True)
class RuleInfo:
    """A selection rule known by name.

    Attributes:
        name: command-line name.
        title: as in the thesis's tables.
        make: constructor taking the rule's keyword parameters.
        best: the thesis's best parameters at T = 10000 (Table 2.7.1).
        table_271: % optimal of Table 2.7.1 (``None``: not in the table).
    """

    name: str
    title: str
    make: Callable[..., Rule]
    best: dict[str, float]
    table_271: float | None


RULES: dict[str, RuleInfo] = {r.name: r for r in (
    RuleInfo("ucb", "UCB", UCB, {"c": 2.0}, 98.0),
    RuleInfo("rc", "RC", ReinforcementComparison, {"alpha": 0.2, "beta": 0.01, "tau": 1.0}, 96.0),
    RuleInfo("pursuit", "Pursuit", Pursuit, {"beta": 0.01}, 92.0),
    RuleInfo("egreedy", "ε-greedy", EpsilonGreedy, {"epsilon": 0.1}, 87.0),
    RuleInfo("constant-alpha", "Constant α", ConstantAlpha, {"alpha": 0.1, "epsilon": 0.1}, 78.0),
    RuleInfo("softmax", "softmax", Softmax, {"tau": 0.1}, 64.0),
    RuleInfo("greedy", "greedy", Greedy, {}, None),
)}
TABLE_271_RULES = ("ucb", "rc", "pursuit", "egreedy", "constant-alpha", "softmax")


def parse_rules(text: str) -> list[str]:
    """Comma-separated rule names → list; unknown names raise InputError."""
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise InputError("--rules: give at least one rule")
    for n in names:
        if n not in RULES:
            raise InputError(f"--rules: unknown rule {n!r} (choose from {', '.join(RULES)})")
    return names


def make_rule(name: str, round_robin: int = 0, **params: float) -> Rule:
    """Build rule ``name`` with ``params`` (missing ones take Table 2.7.1's best values).

    ``round_robin`` > 0 puts that many round-robin cycles (2.2.1) in front of it.
    """
    if name not in RULES:
        raise InputError(f"unknown rule {name!r} (choose from {', '.join(RULES)})")
    info = RULES[name]
    unknown = set(params) - set(info.best)
    if unknown:
        raise InputError(f"rule {name}: unknown parameter(s) {', '.join(sorted(unknown))}")
    rule = info.make(**{**info.best, **params})
    if check_count("round-robin cycles", round_robin, 0):
        rule = RoundRobin(rule, round_robin)
    return rule


@dataclass(frozen=True)
class SweepPoint:
    """One Appendix 0 cell: a rule, its parameters, the thesis's % optimal at T = 1000."""

    rule: str
    params: dict[str, float]
    thesis: float
    best: bool = False


def _points(rule: str, key: str, values: tuple[float, ...], thesis: tuple[float, ...],
            best: float, **fixed: float) -> list[SweepPoint]:
    return [SweepPoint(rule, {key: v, **fixed}, p, v == best) for v, p in zip(values, thesis, strict=True)]


def appendix0() -> list[SweepPoint]:
    """Appendix 0's table, cell by cell (X = 1000, T = 1000; best values marked * there)."""
    points = _points("egreedy", "epsilon", (0.0, 0.1, 0.2, 0.4, 0.6, 1.0), (35, 81, 74, 59, 43, 10), 0.1)
    points += _points("softmax", "tau", (0.0, 0.1, 0.5, 1.0, 1.5, 4.0, 9.9),
                      (11, 57, 53, 31, 24, 14, 11), 0.1)
    rc = {0.01: (86, 83, 84), 0.05: (70, 70, 68), 0.30: (41, 35, 51)}
    for beta, row in rc.items():
        points += _points("rc", "alpha", (0.1, 0.2, 0.3), row, 0.1 if beta == 0.01 else -1, beta=beta)
    points += _points("pursuit", "beta", (0.0, 0.01, 0.1, 0.2, 0.4, 0.6, 0.8),
                      (10, 91, 58, 45, 38, 36, 36), 0.01)
    points.append(SweepPoint("ucb", {"c": 2.0}, 91, True))
    points += _points("constant-alpha", "alpha", (0.0, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0),
                      (10, 77, 72, 64, 59, 53, 46), 0.1, epsilon=0.1)
    return points


def full_params(name: str, **params: float) -> dict[str, float]:
    """``params`` completed with Table 2.7.1's best values for rule ``name``."""
    return {**RULES[name].best, **params}


def thesis_value(name: str, params: dict[str, float], plays: int,
                 arms: int = 10) -> tuple[float, str] | None:
    """The thesis's % optimal for this rule, parameters and T, with its source, if it has one.

    T = 10000 → Table 2.7.1 (its parameters only); T = 1000 → Appendix 0.
    """
    full = full_params(name, **params)
    if arms != 10:
        return None
    table_271 = RULES[name].table_271
    if plays == 10000 and full == RULES[name].best and table_271 is not None:
        return table_271, "Table 2.7.1"
    if plays == 1000:
        for p in appendix0():
            if p.rule == name and full_params(name, **p.params) == full:
                return p.thesis, "Appendix 0"
    return None
