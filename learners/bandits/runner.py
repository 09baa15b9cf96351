"""The lockstep runner: all X epochs advance together, one numpy step per play (thesis 2.1).

Seeding: the root seed splits into a problem stream (Q*, a* and the reward noise) and a rule
stream (the rule's uniform deviates). Two rules run with the same seed therefore face the same
bandits and the same noise: their difference is the rules' alone.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from learners.bandits.rule import Rule
from learners.bandits.testbed import Testbed, check_count
from learners.errors import InputError
from learners.seeding import SeedLike, generators

CHUNK = 100  # plays per block of random draws
MAX_PLAYS = 10_000_000  # T: three (T,) float arrays
MAX_CELLS = 10_000_000  # X·A: each (A, X) array of the lockstep run is 80 MB at this size


@dataclass(frozen=True)
class BanditResult:
    """Per-play outputs of one rule over X epochs of T plays.

    Attributes:
        label: the rule and its parameters.
        params: the rule's parameters.
        epochs, plays, arms, window: X, T, A and the final window (plays).
        optimal: (T,) fraction of epochs whose play t chose an optimal arm.
        reward: (T,) mean reward of play t over epochs.
        nongreedy: (T,) fraction of epochs whose play t was not greedy (its value below the max).
        window_optimal: (X,) each epoch's fraction of optimal choices over the last ``window`` plays.
    """

    label: str
    params: dict[str, float]
    epochs: int
    plays: int
    arms: int
    window: int
    optimal: np.ndarray = field(repr=False)
    reward: np.ndarray = field(repr=False)
    nongreedy: np.ndarray = field(repr=False)
    window_optimal: np.ndarray = field(repr=False)

    def final_percent(self) -> float:
        """% optimal action averaged over the last ``window`` plays and all epochs."""
        return 100.0 * float(self.window_optimal.mean())

    def final_stderr(self) -> float:
        """Standard error over epochs of :meth:`final_percent` [% points]."""
        if self.epochs < 2:
            return float("nan")
        return 100.0 * float(self.window_optimal.std(ddof=1)) / np.sqrt(self.epochs)

    def final_nongreedy(self) -> float:
        """% of non-greedy (exploratory) choices over the last ``window`` plays."""
        return 100.0 * float(self.nongreedy[-self.window:].mean())


def _blocks(bed: Testbed, rng: np.random.Generator, uniforms: int,
            plays: int) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """Yield (noise (c, X), deviates (c, uniforms, X)) blocks covering ``plays`` plays."""
    for start in range(0, plays, CHUNK):
        c = min(CHUNK, plays - start)
        yield bed.noise(c), rng.random((c, uniforms, bed.epochs))


def _setup(rule: Rule, epochs: int, plays: int, arms: int, seed: SeedLike, window: int):
    check_count("epochs", epochs)
    check_count("plays", plays)
    check_count("window", window)
    if plays > MAX_PLAYS:
        raise InputError(f"--plays: at most {MAX_PLAYS} (the run keeps per-play arrays), got {plays}")
    if epochs * max(int(arms), 1) > MAX_CELLS:
        raise InputError(f"--epochs × --arms: at most {MAX_CELLS} (X × A arrays in memory), "
                         f"got {epochs} × {arms}")
    problem, strategy = generators(seed, 2)
    bed = Testbed(arms, epochs, problem)
    return bed, _blocks(bed, strategy, rule.uniforms, plays), min(window, plays)


def run(rule: Rule, *, epochs: int, plays: int, arms: int = 10, seed: SeedLike = 0,
        window: int = 100) -> BanditResult:
    """Run ``rule`` on X = ``epochs`` fresh bandits for T = ``plays`` plays, all epochs in lockstep."""
    bed, blocks, window = _setup(rule, epochs, plays, arms, seed, window)
    rule.start(bed.arms, epochs)
    optimal, reward, nongreedy = np.empty(plays), np.empty(plays), np.empty(plays)
    hits = np.zeros(epochs)
    t = 0
    best = bed.best
    for noise, deviates in blocks:
        c = noise.shape[0]
        good, greedy, r = (np.empty((c, epochs), dtype=bool), np.empty((c, epochs), dtype=bool),
                           np.empty((c, epochs)))
        rows = rule.prepare(deviates)
        for i in range(c):
            t += 1
            actions = rule.select(t, rows[i])
            index = bed.flat_index(actions)
            greedy[i] = rule.greedy(index)
            bed.rewards(index, noise[i], out=r[i])
            rule.update(t, index, r[i])
            np.equal(actions, best, out=good[i])
        done = slice(t - c, t)
        optimal[done] = np.count_nonzero(good, axis=1)
        nongreedy[done] = epochs - np.count_nonzero(greedy, axis=1)
        reward[done] = r.sum(axis=1)
        last = max(0, (plays - window) - (t - c))  # first row of this block inside the window
        if last < c:
            hits += np.count_nonzero(good[last:], axis=0)
    return BanditResult(rule.label(), rule.params(), epochs, plays, bed.arms, window,
                        optimal / epochs, reward / epochs, nongreedy / epochs, hits / window)


def random_floor(rule: Rule, *, epochs: int, plays: int, arms: int = 10, seed: SeedLike = 0) -> float:
    """Draw exactly the random numbers :func:`run` draws for ``rule``, and nothing else.

    Returns a checksum so the work cannot be skipped; time this call for the benchmark floor.
    """
    bed, blocks, _ = _setup(rule, epochs, plays, arms, seed, 1)
    total = float(bed.qstar[0, 0])
    for noise, deviates in blocks:
        total += float(noise[-1, 0]) + float(deviates[-1, 0, 0]) if deviates.size else 0.0
    return total
