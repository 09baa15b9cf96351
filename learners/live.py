"""Learning at run time: SARSA(0) fed one (state, reward, done) at a time, as a game feeds it.

The reference of the exported learners (``learners/runners/learner.*``): the same agent as
:mod:`learners.episodes` (:class:`~learners.sarsa.SarsaAgent` and :mod:`learners.selection`),
driven by the specified stream (:class:`learners.rng.Pcg32`, UCB's logarithm
:func:`learners.rng.log_int`), so every language makes the same choices and ends with the same
Q bit for bit. Thesis 4.2 and the 5.6 listing: α = 1/n(s, a), γ from the settings.

One step per decision: :meth:`StreamLearner.step` takes the raw state variables reached, the
reward of the step that reached them and ``done`` (0 going on, 1 terminated: jack-knife, off the
track, finish, no bootstrap; 2 truncated: the step limit, bootstrapped), and returns the action
index to play, or None when the line ended the episode. The line after an episode's end (and the
first line) starts an episode: its reward is ignored and its ``done`` must be 0.

The learner's settings and the statistics a policy file does not hold live in the policy's
``meta.learner``: rule, ε, η, UCB's c and clock, γ, the first action's rule, the stream's seed and
number, and, once it has learnt, ``ssd`` (each pair's sum of squared deviations of its TD targets,
what η-UCB reads) and ``rng`` (the stream's 64-bit state, 16 hex digits). Q(s, a) is the mean of
its targets (α = 1/n from Q = 0), so a policy learnt elsewhere continues with its Q, n(s, a) and,
without ``ssd``, variances from 0; the UCB clock u is Σ n(s, a).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import IO, Any

import numpy as np

from learners.aggregation import Grid
from learners.errors import InputError
from learners.policy import Policy
from learners.rng import Pcg32, log_int
from learners.sarsa import SarsaAgent
from learners.selection import make_rule, round_robin_first

GOING_ON, TERMINATED, TRUNCATED = 0, 1, 2
RULES = ("egreedy", "ucb", "eta-ucb")
CLOCKS = ("global", "state")
FIRST_ACTIONS = ("rule", "round-robin")
SEED_LIMIT = 2**53  # seeds and stream numbers are integers below 2^53 (exact in every language's numbers)
NUMBER = re.compile(r"[+-]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|inf|infinity|nan)\Z",
                    re.IGNORECASE)
HEX16 = re.compile(r"[0-9a-f]{16}\Z")


def _is_int(x: Any) -> bool:
    return isinstance(x, int) and not isinstance(x, bool)


def _is_number(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool)


@dataclass(frozen=True)
class LearnerSettings:
    """What a run-time learner needs beyond the table (``meta.learner`` of its policy file).

    Attributes:
        rule: "egreedy" (3.9.1), "ucb" (5.6 listing) or "eta-ucb" (2.20 per state).
        epsilon: ε of ε-greedy, in [0, 1].
        eta: η of η-UCB, an integer ≥ 1.
        c: UCB's c in Q + √(c·ln(u + 1)/n), ≥ 0.
        clock: UCB's u: "global" (all updates, the listing's) or "state" (the state's visits).
        gamma: discount γ, in [0, 1] (α is 1/n(s, a)).
        first_action: an episode's first action by the rule or by "round-robin" (5.6 listing).
        seed: the PCG32 seed, an integer in [0, 2⁵³).
        stream: the PCG32 stream number, an integer in [0, 2⁵³).
    """

    rule: str = "egreedy"
    epsilon: float = 0.2
    eta: int = 4
    c: float = 2.0
    clock: str = "global"
    gamma: float = 0.9
    first_action: str = "rule"
    seed: int = 2026
    stream: int = 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready settings (floats as floats, integers as integers)."""
        d = asdict(self)
        for key in ("epsilon", "c", "gamma"):
            d[key] = float(d[key])
        return d

    @classmethod
    def from_dict(cls, d: Any, where: str) -> LearnerSettings:
        """Check and read ``meta.learner``; the first problem raises a one-line :class:`InputError`.

        The messages are the exported learners' too, word for word.
        """
        if not isinstance(d, dict):
            raise InputError(f"{where}: must be an object")
        for key in ("rule", "epsilon", "eta", "c", "clock", "gamma", "first_action", "seed", "stream"):
            if key not in d:
                raise InputError(f"{where}: missing key '{key}'")
        for key, choices in (("rule", RULES), ("clock", CLOCKS), ("first_action", FIRST_ACTIONS)):
            if d[key] not in choices or not isinstance(d[key], str):
                raise InputError(f"{where}.{key}: must be one of {', '.join(choices)}")
        for key in ("epsilon", "gamma"):
            if not (_is_number(d[key]) and 0.0 <= d[key] <= 1.0):
                raise InputError(f"{where}.{key}: must be a number in [0, 1]")
        if not (_is_number(d["c"]) and 0.0 <= d["c"] <= 1e300):
            raise InputError(f"{where}.c: must be a number in [0, 1e300]")
        if not (_is_int(d["eta"]) and 1 <= d["eta"] < SEED_LIMIT):
            raise InputError(f"{where}.eta: must be an integer in [1, 2^53)")
        for key in ("seed", "stream"):
            if not (_is_int(d[key]) and 0 <= d[key] < SEED_LIMIT):
                raise InputError(f"{where}.{key}: must be an integer in [0, 2^53)")
        return cls(d["rule"], float(d["epsilon"]), d["eta"], float(d["c"]), d["clock"], float(d["gamma"]),
                   d["first_action"], d["seed"], d["stream"])


def _state_of(d: Mapping[str, Any], shape: tuple[int, int], where: str) -> tuple[np.ndarray, int | None]:
    """``meta.learner``'s optional ``ssd`` table and ``rng`` state (zeros and None when absent)."""
    ssd = np.zeros(shape, dtype=np.float64)
    if "ssd" in d:
        rows = d["ssd"]
        ok = isinstance(rows, list) and len(rows) == shape[0] and all(
            isinstance(r, list) and len(r) == shape[1]
            and all(_is_number(x) and 0.0 <= x <= 1.7976931348623157e308 for x in r) for r in rows)
        if not ok:
            raise InputError(f"{where}.ssd: expected {shape[0]} rows of {shape[1]} finite numbers ≥ 0")
        ssd[...] = rows
    state = None
    if "rng" in d:
        if not (isinstance(d["rng"], str) and HEX16.match(d["rng"])):
            raise InputError(f"{where}.rng: must be 16 lowercase hexadecimal digits")
        state = int(d["rng"], 16)
    return ssd, state


class StreamLearner:
    """SARSA(0) at run time over a policy's grid and actions (see the module docstring).

    Args:
        policy: the grid, the actions and the table to start from (zeros: an empty table).
        settings: the learner's settings.
        ssd: per-pair sums of squared deviations of the TD targets (None: zeros).
        rng_state: the PCG32 state to continue from (None: seeded from ``settings``).
    """

    def __init__(self, policy: Policy, settings: LearnerSettings, ssd: np.ndarray | None = None,
                 rng_state: int | None = None) -> None:
        self.policy, self.settings = policy, settings
        self.grid: Grid = policy.grid
        ucb: dict[str, Any] = {"c": settings.c, "clock": settings.clock}
        by_rule: dict[str, dict[str, Any]] = {"egreedy": {"epsilon": settings.epsilon}, "ucb": ucb,
                                              "eta-ucb": {"eta": settings.eta, **ucb}}
        params = by_rule[settings.rule]
        self.rule = make_rule(settings.rule, **params)
        if hasattr(self.rule, "log"):
            self.rule.log = log_int
        n_states, n_actions = policy.q.shape
        self.agent = SarsaAgent(n_states, n_actions, rule=self.rule, gamma=settings.gamma)
        ssd = np.zeros(policy.q.shape) if ssd is None else ssd
        if policy.q.any() or policy.counts.any() or ssd.any():
            self.agent.set_q(policy.q)
            self.agent.n[...] = policy.counts
            self.agent.targets.mean[...] = policy.q  # Q is the mean of its targets (α = 1/n from 0)
            self.agent.targets.ssd[...] = ssd
            self.agent.updates = int(policy.counts.sum())
        self.rng = Pcg32(settings.seed, settings.stream)
        if rng_state is not None:
            self.rng.state = rng_state
        self.s: int | None = None
        self.a = 0
        self.width = len(self.grid.axes) + 2

    @classmethod
    def load(cls, path: str | Path) -> StreamLearner:
        """A learner from a policy file with ``meta.learner`` (:class:`InputError` on any problem)."""
        policy = Policy.load(path)
        if "learner" not in policy.meta:
            raise InputError(f"{path}: meta.learner missing (a learner's policy comes from steer learner "
                             "export)")
        where = f"{path}.meta.learner"
        d = policy.meta["learner"]
        settings = LearnerSettings.from_dict(d, where)
        ssd, state = _state_of(d, policy.q.shape, where)
        return cls(policy, settings, ssd, state)

    def step(self, values: list[float], reward: float, done: int) -> int | None:
        """One decision: the action index for ``values``, or None when ``done`` ends the episode."""
        if any(v != v for v in values):
            raise ValueError("a state variable is NaN")
        s = self.grid.index(values)
        agent = self.agent
        if self.s is None:
            if done != GOING_ON:
                raise ValueError("an episode's first line must have done 0")
            if s < 0:
                raise ValueError("the state lies outside the grid")
            if self.settings.first_action == "round-robin":
                a = round_robin_first(agent, s)
                agent.pending = (s, a)
            else:
                a = agent.select_action(s, self.rng)  # type: ignore[arg-type]
            self.s, self.a = s, a
            return a
        if not math.isfinite(reward):
            raise ValueError("the reward is not finite")
        if done == TERMINATED:
            agent.update(self.s, self.a, reward, s if s >= 0 else 0, 0, True)
            self.s = None
            return None
        if s < 0:
            raise ValueError("the state lies outside the grid")
        a2 = agent.select_action(s, self.rng)  # type: ignore[arg-type]
        agent.update(self.s, self.a, reward, s, a2, False)
        if done == TRUNCATED:
            agent.end_episode()
            self.s = None
            return None
        self.s, self.a = s, a2
        return a2

    def rng_state(self) -> int:
        """The stream's state after the draws the rule has used (its buffer's unused draws given back)."""
        rule = getattr(self.rule, "inner", self.rule)
        return self.rng.state_after(len(rule.uniforms._buf))

    def ssd(self) -> np.ndarray:
        """Each pair's sum of squared deviations of its TD targets (2.12.3)."""
        return self.agent.targets.ssd.copy()

    def learnt(self) -> Policy:
        """The policy learnt so far, ``meta.learner`` holding the settings, ``ssd`` and ``rng``."""
        learner = {**self.settings.to_dict(), "ssd": self.ssd().tolist(), "rng": f"{self.rng_state():016x}"}
        meta = {**self.policy.meta, "learner": learner}
        return Policy(self.grid, self.policy.actions, self.agent.q, self.agent.n, meta)


def empty_policy(policy: Policy, settings: LearnerSettings, meta: Mapping[str, Any] | None = None) -> Policy:
    """``policy``'s grid and actions with an empty table and ``meta.learner`` = ``settings``."""
    q = np.zeros_like(policy.q)
    return Policy(policy.grid, policy.actions, q, np.zeros(q.shape, dtype=np.int64),
                  {**(meta if meta is not None else policy.meta), "learner": settings.to_dict()})


def with_settings(policy: Policy, settings: LearnerSettings) -> Policy:
    """``policy`` (its table kept) with ``meta.learner`` = ``settings`` (no ``ssd``/``rng``: afresh)."""
    return Policy(policy.grid, policy.actions, policy.q, policy.counts,
                  {**policy.meta, "learner": settings.to_dict()})


def parse_line(text: str, width: int) -> tuple[list[float], float, int]:
    """(state variables, reward, done) of one input line; ValueError with the reason when it is not one."""
    tokens = text.split()
    if len(tokens) != width:
        raise ValueError(f"expected {width} fields (the state variables, reward, done), got {len(tokens)}")
    numbers = []
    for token in tokens[:-1]:
        if not NUMBER.match(token):
            raise ValueError(f"not a number: '{token}'")
        numbers.append(float(token))
    if tokens[-1] not in ("0", "1", "2"):
        raise ValueError(f"done must be 0, 1 or 2, got '{tokens[-1]}'")
    return numbers[:-1], numbers[-1], int(tokens[-1])


def run(learner: StreamLearner, lines: Iterable[str], out: IO[str]) -> None:
    """The exported learners' ``run`` loop: one line in, the action value (``repr``) or ``end`` out, flushed.

    Raises:
        InputError: ``line N: <reason>`` for the first bad line (what was learnt up to it is kept).
    """
    values = learner.policy.actions.values
    for n, line in enumerate(lines, 1):
        try:
            state, reward, done = parse_line(line, learner.width)
            a = learner.step(state, reward, done)
        except ValueError as exc:
            raise InputError(f"line {n}: {exc}") from None
        out.write(("end" if a is None else repr(values[a])) + "\n")
        out.flush()
