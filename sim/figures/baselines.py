"""The baselines figure: validated share of the feasible starts against env steps, every run."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from sim.figures import new_figure, save

COLOURS = {"sarsa": "#4c72b0", "dqn": "#dd8452", "ppo": "#55a868"}
Run = tuple[str, Sequence[int], Sequence[float]]  # (learner, env steps, validated share in [0, 1])


def share_against_steps(runs: Sequence[Run], path: str | Path, *, title: str, budget: int,
                        names: dict[str, str], linear_to: int = 1000,
                        xlabel: str = "environment steps, learning") -> Path:
    """One step line per run (learner by colour); a dot where a run validated every feasible start.

    Args:
        runs: (learner key, env steps, validated share) per run, steps increasing.
        path: PNG to write.
        title: the figure title.
        budget: the env-step budget (the x range, unless every run stopped before it).
        names: learner key → legend name.
        linear_to: the x axis is linear up to this many steps, logarithmic beyond.
        xlabel: what the steps count.
    """
    fig, ax = new_figure()
    labelled: set[str] = set()
    for algo, steps, share in runs:
        x, y = np.asarray(steps, dtype=float), 100 * np.asarray(share, dtype=float)
        colour = COLOURS.get(algo, "#555555")
        label = None if algo in labelled else names.get(algo, algo)
        labelled.add(algo)
        ax.step(x, y, where="post", color=colour, linewidth=1.3, alpha=0.8, label=label)
        if y.size and y[-1] >= 100:
            ax.plot(x[-1], y[-1], "o", color=colour, markersize=5)
    ax.set_xscale("symlog", linthresh=linear_to, linscale=0.5)  # the early steps, where most runs end
    ax.set(title=title, xlabel=f"{xlabel} (linear to {linear_to:,}, logarithmic beyond)",
           ylabel="validated share of feasible starts [%]", ylim=(-3, 103),
           xlim=(0, min(budget, max((s[-1] for _, s, _ in runs if len(s)), default=budget)) * 1.1))
    ax.legend(loc="lower right", title="one line per seed; ● every feasible start validated")
    right = ax.get_xlim()[1]
    decades = [10.0 ** k for k in range(math.ceil(math.log10(linear_to)), math.floor(math.log10(right)) + 1)]
    ax.set_xticks(sorted({0.0, float(linear_to), *decades}))
    ax.xaxis.set_major_formatter(lambda x, _pos: f"{x:,.0f}")
    return save(fig, path)


LapRun = tuple[str, Sequence[int], Sequence[float], Sequence[int]]  # (learner, env steps, ratio, crashes)


def ratio_against_steps(runs: Sequence[LapRun], path: str | Path, *, title: str, starts: int,
                        names: dict[str, str], linear_to: int = 1000,
                        xlabel: str = "environment steps, learning + validation") -> Path:
    """The lap task's curves: lap-time ratio (top) and crashed validation starts (bottom) against env steps.

    The crash lines of SARSA, DQN and PPO are drawn 0.2 below, at and 0.2 above the count, so that
    learners with the same counts stay visible.

    Args:
        runs: (learner key, env steps, ratio = median flying lap / centre-line limit (NaN: no lap),
            crashed starts) per run, steps increasing.
        path: PNG to write.
        title: the figure title.
        starts: validation starts (the crash axis's top).
        names: learner key → legend name.
        linear_to: the x axis is linear up to this many steps, logarithmic beyond.
        xlabel: what the steps count.
    """
    fig, (top, bottom) = new_figure(nrows=2, sharex=True, figsize=(7.5, 6.5),
                                    gridspec_kw={"height_ratios": [3, 2]})
    labelled: set[str] = set()
    right = 1.0
    for algo, steps, ratio, crashes in runs:
        x = np.asarray(steps, dtype=float)
        colour = COLOURS.get(algo, "#555555")
        label = None if algo in labelled else names.get(algo, algo)
        labelled.add(algo)
        y = np.asarray(ratio, dtype=float)
        top.plot(x, y, "-o", color=colour, linewidth=1.2, markersize=3, alpha=0.8, label=label)
        clean = np.asarray(crashes) == 0
        top.plot(x[clean], y[clean], "o", color=colour, markersize=6, markerfacecolor="none")
        lift = 0.2 * (list(COLOURS).index(algo) - 1) if algo in COLOURS else 0.0  # overlapping learners apart
        bottom.step(x, np.asarray(crashes, dtype=float) + lift, where="post", color=colour, linewidth=1.2,
                    alpha=0.8)
        right = max(right, float(x[-1]) if x.size else right)
    top.axhline(1.0, color="#333333", linewidth=0.8, linestyle="--")
    top.set(title=title, ylabel="lap time / centre-line limit")
    top.legend(loc="best", title="one line per seed; ○ no crash at that validation")
    bottom.set(ylabel="crashed starts", ylim=(-0.5, starts + 0.5),
               xlabel=f"{xlabel} (linear to {linear_to:,}, logarithmic beyond)")
    bottom.set_xscale("symlog", linthresh=linear_to, linscale=0.5)
    bottom.set_xlim(0, right * 1.1)
    first, last = math.ceil(math.log10(linear_to)), math.floor(math.log10(right * 1.1))
    decades = [10.0 ** k for k in range(first, last + 1)]
    bottom.set_xticks(sorted({0.0, float(linear_to), *decades}))
    bottom.xaxis.set_major_formatter(lambda x, _pos: f"{x:,.0f}")
    fig.tight_layout()
    return save(fig, path)
