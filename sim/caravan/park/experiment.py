"""Learning to back into a pitch: an outer SARSA table choosing the hitch angle, a holder steering to it.

The decomposition (in the spirit of Jenkins and Yuhas 1993), three levels:

1. geometric: the desired heading e* = atan(y/ℓ) points the reversing axle at the target line
   ℓ ahead ("steer the trailer towards the dock");
2. learnt: every ``hold`` decision steps the outer SARSA table reads (ε = e − e*, Ψ) and
   chooses a hitch angle Ψ* from ``setpoints``;
3. :class:`~sim.caravan.park.control.HitchHolder` nudges the steering to hold Ψ* (the thesis's
   LQR about Ψ*'s steady steering).

The table's reward per outer step is the change of a potential Φ = −min(|ε + τ·ε'|, 30°)/10°
(ε' ≈ (|q|/M)·sin Ψ, τ = 1.5 s: the heading error τ ahead, which a hitch angle changes at
once, where ε itself answers only after the holder's 2 s lag), minus a cost 0.02·(−Φ), plus
+1 on parking, −1 on a crash or a jack-knife, −min(1, |y|/1 m) on a miss (nothing at the time
limit, which truncates). With γ = 0 (the default) the table learns the one outer step's
shaped reward; the README gives what the other choices reached.

Validation-aware rounds, as ``caravan learn`` does: each round runs ``episodes`` learning
episodes from uniform random starts in the pitch's start region, then validates the greedy
table from the start grid; the round parking the most feasible starts (ties: the smaller median
position error, then the earlier round) is kept.

Feasibility (a bounded search): a start is feasible if some member of the geometric
controller family parks it, pure pursuit with look-ahead ℓ ∈ {2, 3, 4, 6} m and |Ψ*| ≤
{25°, 35°} (8 runs at most); the others are named and left out of the shares.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from learners.aggregation import ActionSet, Axis, Grid
from learners.policy import Policy
from learners.sarsa import SarsaAgent
from learners.selection import rule_for
from sim.caravan.park.control import HitchHolder, pursuit_setpoint
from sim.caravan.park.env import CRASH, MISSED, PARKED, ParkEnv, Start
from sim.caravan.park.spec import ParkExperimentSpec

Chooser = Callable[[np.ndarray], float]  # observation → Ψ* [°]
FAMILY = tuple((look, top) for top in (35.0, 25.0) for look in (4.0, 3.0, 6.0, 2.0))  # (ℓ [m], Ψ*max [°])
STEP_COST = 0.02
SHAPING = 1.0  # weight of the shaping potential −|ε + τ·ε'|/10°
TAU = 1.5  # [s] τ: how far ahead the shaped heading error looks


def grid_of(spec: ParkExperimentSpec) -> Grid:
    """The outer table's aggregation: heading error ε = e − e* [°] × hitch angle Ψ [°], open ends."""
    return Grid([Axis("ε", "°", (-math.inf, *spec.error_edges, math.inf)),
                 Axis("Ψ", "°", (-math.inf, *spec.psi_edges, math.inf))])


def desired_heading(lateral: float, lookahead: float) -> float:
    """e* [°]: the caravan heading error that points its reversing axle at the target line ℓ ahead.

    Reversing, the axle travels along −e(ψ): with e = atan(y/ℓ) it heads for the point ℓ
    further along the line (Jenkins and Yuhas's first level: "steer the trailer towards the dock").
    """
    return math.degrees(math.atan2(lateral, lookahead))


def heading_error(obs: np.ndarray, lookahead: float) -> float:
    """ε = e − e* [°] of an observation (φ, Ψ, y, e, along)."""
    return float(obs[3]) - desired_heading(float(obs[2]), lookahead)


def actions_of(spec: ParkExperimentSpec) -> ActionSet:
    """The outer table's actions: hitch-angle set points Ψ* [°]."""
    return ActionSet("Ψ*", "°", spec.setpoints)


def predicted_error(obs: np.ndarray, lookahead: float, rate: float) -> float:
    """ε + τ·ε' [°]: the heading error τ ahead, ε' ≈ ψ' = (|q|/M)·sin Ψ (``rate`` = τ·|q|/M [-])."""
    return heading_error(obs, lookahead) + rate * math.degrees(math.sin(math.radians(float(obs[1]))))


def potential(obs: np.ndarray, lookahead: float, rate: float) -> float:
    """The shaping potential Φ = −SHAPING·min(|ε + τ·ε'|, 30°)/10° of an observation."""
    return -SHAPING * min(abs(predicted_error(obs, lookahead, rate)), 30.0) / 10.0


def step_cost(obs: np.ndarray, lookahead: float, rate: float) -> float:
    """The outer table's cost of a pose: 0.02·min(|ε + τ·ε'|, 30°)/10° per outer step."""
    return STEP_COST * min(abs(predicted_error(obs, lookahead, rate)), 30.0) / 10.0


def cell_of(grid: Grid, obs: np.ndarray, lookahead: float) -> int:
    """The outer table's state of an observation (φ, Ψ, y, e, along)."""
    return grid.index((heading_error(obs, lookahead), float(obs[1])))


@dataclass
class Run:
    """One episode from one start: how it ended and where."""

    start: Start
    outcome: str
    steps: int
    lateral: float = math.nan  # [m] final lateral offset (at the target's depth)
    heading: float = math.nan  # [°] final heading error
    psi: float = math.nan  # [°] final Ψ
    contacts: tuple[str, ...] = ()
    trace: list = field(default_factory=list)  # (car, caravan) poses per step, when recorded

    @property
    def parked(self) -> bool:
        """Whether it parked within the tolerances."""
        return self.outcome == PARKED


def episode(env: ParkEnv, holder: HitchHolder, choose: Chooser, start: Start, hold: int,
            record: bool = False) -> Run:
    """Run one episode: ``choose`` sets Ψ* every ``hold`` steps, the holder steers to it."""
    obs, _ = env.reset(options={"start": start, "record": record})
    target, info, k = 0.0, {}, 0
    while True:
        if k % hold == 0:
            target = choose(obs)
        obs, _, terminated, truncated, info = env.step(holder.nudge(obs[0], obs[1], target))
        k += 1
        if terminated or truncated:
            break
    f = env.final
    return Run(start, info["outcome"], env.steps, f["lateral"], f["heading"], f["psi"],
               tuple(info.get("contacts", ())), env.trace if record else [])


def pursuit(length: float, lookahead: float, psi_max: float) -> Chooser:
    """The geometric baseline's Ψ* (pure pursuit on the caravan's axle, :func:`pursuit_setpoint`)."""
    return lambda obs: pursuit_setpoint(float(obs[2]), float(obs[3]), length, lookahead, psi_max)


def table_chooser(policy: Policy, lookahead: float) -> Chooser:
    """Ψ* of a learnt outer table's greedy action in the observation's (ε, Ψ) cell."""
    grid, values = policy.grid, policy.actions.values
    return lambda obs: values[policy.greedy(cell_of(grid, obs, lookahead))]


def feasible(env: ParkEnv, holder: HitchHolder, start: Start, hold: int) -> bool:
    """Whether some member of the pursuit family (:data:`FAMILY`) parks from ``start`` (bounded search)."""
    m = env.rig_spec.caravan_length
    return any(episode(env, holder, pursuit(m, look, top), start, hold).parked for look, top in FAMILY)


def learn_round(env: ParkEnv, holder: HitchHolder, agent: SarsaAgent, grid: Grid, spec: ParkExperimentSpec,
                rng: np.random.Generator, episodes: int) -> list[str]:
    """SARSA(0) on the outer table for ``episodes`` episodes from random starts; their outcomes."""
    region = env.pitch.start
    values = spec.setpoints
    rate = TAU * abs(env.rig_spec.speed) / env.rig_spec.caravan_length
    outcomes = []
    for _ in range(episodes):
        start = tuple(float(rng.uniform(*r)) for r in (region.x, region.y, region.heading, region.psi))
        obs, _ = env.reset(options={"start": start})
        s = cell_of(grid, obs, spec.lookahead)
        before = potential(obs, spec.lookahead, rate)
        a = agent.select_action(s, rng)
        while True:
            reward, done, truncated = 0.0, False, False
            for _ in range(spec.hold):
                obs, r, done, truncated, info = env.step(holder.nudge(obs[0], obs[1], values[a]))
                if done or truncated:
                    missed = info["outcome"] == MISSED
                    reward += -min(1.0, abs(env.final["lateral"])) if missed else r
                    break
            if not done:
                reward -= step_cost(obs, spec.lookahead, rate)
            after = potential(obs, spec.lookahead, rate)
            reward += (0.0 if done else after) - before
            before = after
            s2 = cell_of(grid, obs, spec.lookahead)
            if done:
                agent.update(s, a, reward, s2, 0, True)
                break
            a2 = agent.select_action(s2, rng)
            agent.update(s, a, reward, s2, a2, False)
            s, a = s2, a2
            if truncated:
                break
        agent.end_episode()
        outcomes.append(info["outcome"])
    return outcomes


@dataclass
class Learnt:
    """The kept outer table and what each round reached."""

    policy: Policy
    runs: list[Run]
    kept: int  # round kept (0-based)
    rounds: list[tuple[int, float]]  # per round: feasible starts parked, median position error [m]
    episodes: int


def score(runs: Sequence[Run], ok: Sequence[bool]) -> tuple[int, float]:
    """(feasible starts parked, median |lateral| [m] of the parked ones; inf if none)."""
    errors = sorted(abs(r.lateral) for r, f in zip(runs, ok, strict=True) if f and r.parked)
    return len(errors), (errors[len(errors) // 2] if errors else math.inf)


def learn(env: ParkEnv, holder: HitchHolder, spec: ParkExperimentSpec, starts: Sequence[Start],
          ok: Sequence[bool], seed: np.random.SeedSequence) -> Learnt:
    """Validation-aware rounds of SARSA on the outer table; the best round's greedy table kept."""
    grid, acts = grid_of(spec), actions_of(spec)
    rng = np.random.default_rng(seed)
    agent = SarsaAgent(grid.n_states, len(acts), rule=rule_for(spec.rule, epsilon=spec.epsilon, eta=spec.eta),
                       gamma=spec.gamma, alpha=spec.alpha or None)
    best: tuple[tuple[int, float], int, Policy, list[Run]] | None = None
    history = []
    for k in range(spec.rounds):
        learn_round(env, holder, agent, grid, spec, rng, spec.episodes)
        policy = Policy(grid, acts, agent.q.copy(), agent.n.copy(), {"round": k + 1})
        runs = [episode(env, holder, table_chooser(policy, spec.lookahead), s, spec.hold) for s in starts]
        got = score(runs, ok)
        history.append(got)
        if best is None or (got[0], -got[1]) > (best[0][0], -best[0][1]):
            best = (got, k, policy, runs)
        if got[0] == sum(ok):
            break
    assert best is not None
    return Learnt(best[2], best[3], best[1], history, (len(history)) * spec.episodes)


def crashes(runs: Sequence[Run]) -> list[Run]:
    """The runs that ended in a crash."""
    return [r for r in runs if r.outcome == CRASH]
