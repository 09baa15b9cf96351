"""Episode loop, learning record, validation and determinism on the chain MDP (4.2, 5.6)."""

import numpy as np
import pytest
from tabular_mdp import Chain, chain_grid

from learners.aggregation import ActionSet
from learners.episodes import train, validate
from learners.errors import InputError
from learners.policy import Policy
from learners.sarsa import SarsaAgent
from learners.selection import make_rule


def _learn(seed, episodes=300, rule="egreedy", **kw):
    env, grid = Chain(n=6, left_reward=0.8), chain_grid(6)
    agent = SarsaAgent(grid.n_states, 2, rule=make_rule(rule), alpha=0.1)
    rec = train(env, agent, grid, episodes=episodes, max_steps=50, rng=np.random.default_rng(seed), **kw)
    return env, grid, agent, rec


def test_tabular__record_shapes_and_outcomes():
    seen = []
    env, grid, agent, rec = _learn(3, episodes=40, keep=lambda e: e in (0, 39),
                                   on_episode=lambda e, r: seen.append((e, r.length, r.outcome)))
    assert rec.lengths.shape == rec.returns.shape == rec.p21_bar.shape == rec.q_zero_share.shape == (40,)
    assert set(rec.outcomes) <= {"left", "right", "truncated"}
    assert rec.visits.sum() == rec.lengths.sum() and rec.visits[[0, 5]].sum() == 0
    assert agent.n.sum() == rec.lengths.sum()
    assert sorted(rec.trajectories) == [0, 39]
    assert len(rec.trajectories[0]) == rec.lengths[0] + 1
    assert [s[0] for s in seen] == list(range(40)) and [s[1] for s in seen] == rec.lengths.tolist()
    assert rec.q_zero_share[0] >= rec.q_zero_share[-1]
    assert rec.p21_states.shape == (6,) and rec.p21_states[[0, 5]].tolist() == [0.0, 0.0]
    assert rec.converged_at[[0, 5]].tolist() == [-1, -1]
    now = rec.p21_states > 0.95
    assert np.all(rec.converged_at[now] >= 0) and np.all(rec.converged_at <= 39)
    d = rec.to_dict()
    assert d["lengths"] == rec.lengths.tolist() and list(d["trajectories"]) == ["0", "39"]


def test_tabular__max_steps_counts_as_truncated():
    env, grid = Chain(n=40, slip=0.5, limit=10_000), chain_grid(40)
    agent = SarsaAgent(grid.n_states, 2, rule=make_rule("egreedy"))
    rec = train(env, agent, grid, episodes=5, max_steps=3, rng=np.random.default_rng(0),
                reset_options={"start": {"pos": 20}})
    assert rec.outcomes == ["truncated"] * 5 and rec.lengths.tolist() == [3] * 5
    assert agent.pending is None


def test_tabular__same_seed_same_record_and_policy_bytes(tmp_path):
    acts = ActionSet("step", "m", (-1.0, 1.0))
    files = []
    for k in range(2):
        _, grid, agent, rec = _learn(11, episodes=60, rule="ucb")
        files.append(Policy(grid, acts, agent.q, agent.n, {"seed": 11}).save(tmp_path / f"p{k}.json"))
        if k == 0:
            first = rec.to_dict()
        else:
            assert rec.to_dict() == first
    assert files[0].read_bytes() == files[1].read_bytes()
    _, _, _, other = _learn(12, episodes=60, rule="ucb")
    assert other.to_dict() != first


def test_tabular__validate_runs_greedy_from_starts():
    env, grid, agent, _ = _learn(5, episodes=400)
    pol = Policy(grid, ActionSet("step", "m", (-1.0, 1.0)), agent.q, agent.n)
    runs = validate(Chain(n=6, left_reward=0.8, slip=0.0), lambda obs: pol.greedy(grid.index(obs)),
                    starts=[{"pos": p} for p in (1, 2, 3, 4)], max_steps=20)
    assert [r.start["pos"] for r in runs] == [1, 2, 3, 4]
    assert all(r.outcome in ("left", "right") for r in runs)
    assert all(len(r.trajectory) == r.length + 1 for r in runs)
    assert runs[-1].outcome == "right" and runs[-1].length == 1 and runs[-1].reward == 1.0


def test_tabular__train_rejects_mismatched_grid():
    env, grid = Chain(n=6), chain_grid(6)
    agent = SarsaAgent(3, 2, rule=make_rule("greedy"))
    with pytest.raises(InputError, match="grid has 6 states"):
        train(env, agent, grid, episodes=1, max_steps=5, rng=np.random.default_rng(0))


def test_tabular__round_robin_first_action_cycles_the_start_state():
    # one decision per episode from pos 3 (no slip): the 5.6 listing's ι₀ = Σₐ n(s₀, a) mod A
    env, grid = Chain(n=7, slip=0.0), chain_grid(7)
    agent = SarsaAgent(grid.n_states, 2, rule=make_rule("greedy"))
    rec = train(env, agent, grid, episodes=7, max_steps=1, rng=np.random.default_rng(0),
                reset_options={"start": {"pos": 3}}, keep=lambda e: True, first_action="round-robin")
    after = [float(rec.trajectories[e][1][0]) for e in range(7)]
    assert after == [2.5, 4.5] * 3 + [2.5]  # action 0 steps left, action 1 right, in turn
    assert agent.n[grid.index(np.array([3.5]))].tolist() == [4, 3]
    with pytest.raises(InputError, match="first_action"):
        train(env, agent, grid, episodes=1, max_steps=1, rng=np.random.default_rng(0), first_action="first")
