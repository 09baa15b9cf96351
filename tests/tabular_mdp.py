"""A small slippery chain MDP with an exact model, for the tabular learner tests.

Positions 0..N-1 on a line; 0 and N-1 are terminal (rewards ``left_reward`` and ``right_reward``
on entering them), the others are decision states. Action 0 steps left, 1 right; with
probability ``slip`` the step goes the other way. Starts are uniform over the decision states.
The observation is the position plus 0.5 (a raw float the grid aggregates with integer edges).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from learners.aggregation import Axis, Grid


class Chain(gym.Env):
    """Slippery chain; ``info["outcome"]`` is "left" or "right" at termination."""

    def __init__(self, n: int = 7, slip: float = 0.1, left_reward: float = 0.7,
                 right_reward: float = 1.0, limit: int = 200) -> None:
        self.n, self.slip, self.limit = n, slip, limit
        self.rewards = (left_reward, right_reward)
        self.action_space = gym.spaces.Discrete(2)
        self.observation_space = gym.spaces.Box(0.0, float(n), shape=(1,), dtype=np.float64)
        self.pos, self.t = 1, 0

    def _obs(self) -> np.ndarray:
        return np.array([self.pos + 0.5])

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        start = (options or {}).get("start")
        if start is not None:
            self.pos = int(start["pos"])
        else:
            self.pos = int(self.np_random.integers(1, self.n - 1))
        self.t = 0
        return self._obs(), {}

    def step(self, action):
        step = 1 if action == 1 else -1
        if self.slip and self.np_random.random() < self.slip:
            step = -step
        self.pos += step
        self.t += 1
        info = {}
        terminated = self.pos in (0, self.n - 1)
        reward = 0.0
        if terminated:
            reward = self.rewards[0] if self.pos == 0 else self.rewards[1]
            info["outcome"] = "left" if self.pos == 0 else "right"
        truncated = not terminated and self.t >= self.limit
        return self._obs(), reward, terminated, truncated, info


def chain_grid(n: int = 7) -> Grid:
    """One cell per position: edges 0, 1, ..., n; decision states are cells 1..n-2."""
    return Grid([Axis("x", "m", tuple(float(i) for i in range(n + 1)))])


def model(env: Chain) -> tuple[np.ndarray, np.ndarray]:
    """P[s, a, s'] over all positions and expected reward R[s, a] (terminal rows absorb)."""
    n = env.n
    P = np.zeros((n, 2, n))
    R = np.zeros((n, 2))
    for s in range(1, n - 1):
        for a in (0, 1):
            go = 1 if a == 1 else -1
            for step, p in ((go, 1 - env.slip), (-go, env.slip)):
                s2 = s + step
                P[s, a, s2] += p
                if s2 == 0:
                    R[s, a] += p * env.rewards[0]
                elif s2 == n - 1:
                    R[s, a] += p * env.rewards[1]
    return P, R


def q_star(env: Chain, gamma: float = 0.9, sweeps: int = 2000) -> np.ndarray:
    """Q* by value iteration (terminal values 0)."""
    P, R = model(env)
    q = np.zeros((env.n, 2))
    for _ in range(sweeps):
        v = q.max(axis=1)
        v[[0, env.n - 1]] = 0.0
        q = R + gamma * P @ v
    return q


def stationary(env: Chain, pi: np.ndarray) -> np.ndarray:
    """d = d·P^π over all positions for the policy ``pi`` (n, 2), restarting uniformly after termination.

    Terminal positions get probability 0 (a termination jumps straight to a start state, as the
    learning loop's episodes do); d solves d = d P^π with Σ d = 1 (3.2.1).
    """
    P, _ = model(env)
    n = env.n
    start = np.zeros(n)
    start[1:n - 1] = 1.0 / (n - 2)
    T = np.einsum("sa,sat->st", pi, P)
    for s in range(1, n - 1):
        for t in (0, n - 1):
            T[s] += T[s, t] * start
            T[s, t] = 0.0
    inner = T[1:n - 1, 1:n - 1]
    m = n - 2
    A = np.vstack([inner.T - np.eye(m), np.ones(m)])
    b = np.zeros(m + 1)
    b[-1] = 1.0
    d_inner = np.linalg.lstsq(A, b, rcond=None)[0]
    d = np.zeros(n)
    d[1:n - 1] = d_inner
    return d


def replay_one_state(agent, rng: np.random.Generator, steps: int, state: int = 0) -> list[int]:
    """Choose in ``state``, then ``steps`` times choose again and learn the previous pair.

    Every learnt step has reward 0 and returns to ``state`` (a state that always comes back to itself).

    Returns the ``steps + 1`` actions chosen; the last is still pending (not learnt yet).
    """
    a = agent.select_action(state, rng)
    chosen = [a]
    for _ in range(steps):
        a2 = agent.select_action(state, rng)
        agent.update(state, a, 0.0, state, a2, False)
        chosen.append(a2)
        a = a2
    return chosen
