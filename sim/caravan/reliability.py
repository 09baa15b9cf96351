"""Can an author trust caravan learning? Rules × seeds → each epoch's kept share (issue 16).

``steer caravan reliability`` learns with each selection rule from each root seed (as ``steer
caravan learn --rule R --seed S`` would, with the chosen protocol) and validates every epoch's
kept policy from the 36 starts of Table 4.3.3 on physics. One row per rule and seed: every
epoch's savable starts saved, min and mean, and the issue's acceptance (every epoch's policy at
least 32 of 36, the mean at least 34 of 36; hopeless starts not held against the learner:
both scaled to the savable starts). Every (rule, seed, epoch) is an executor task.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from learners.seeding import child_seeds
from sim.caravan import experiment as X
from sim.caravan.rounds import BUDGET, EXPLORING_STARTS, ROUND, rounds_task
from sim.caravan.spec import ExperimentSpec, RigSpec
from sim.caravan.tasks import EpochResult, epoch_task
from sim.report import POOLED, interval_text, table_lines

SEEDS = (2026, 11, 7)
EACH, MEAN, OF = 32, 34, 36  # the acceptance: every epoch ≥ 32 of 36, mean ≥ 34 of 36


def tasks(rig: RigSpec, exp: ExperimentSpec, rules: list[str], seeds: list[int], *, protocol: str,
          budget: int, exploring: bool | None = None
          ) -> tuple[list[Any], list[Any], list[tuple[str, int]], Any]:
    """(task functions' args, seeds, (rule, seed) per task, task function): one task per epoch.

    ``exploring``: exploring starts (default: as ``steer caravan learn``, on with the validated
    protocol, the experiment's with the thesis protocol).
    """
    if exploring is None and protocol == "validated":
        exploring = EXPLORING_STARTS
    if exploring is not None:
        exp = replace(exp, exploring_starts=exploring)
    args, task_seeds, keys = [], [], []
    for rule in rules:
        for seed in seeds:
            for child in child_seeds(seed, exp.epochs):
                validated = protocol == "validated"
                args.append((rig, exp, "physics", rule, budget, ROUND, ("physics",), None) if validated
                            else (rig, exp, "physics", rule, exp.episodes, ("physics",), None))
                task_seeds.append(child)
                keys.append((rule, seed))
    return args, task_seeds, keys, rounds_task if protocol == "validated" else epoch_task


def passes(saved: list[int], savable: int) -> bool:
    """Every epoch ≥ 32/36 of the savable starts and the mean ≥ 34/36 of them."""
    return min(saved) >= EACH / OF * savable and float(np.mean(saved)) >= MEAN / OF * savable


def rows(results: list[EpochResult], keys: list[tuple[str, int]],
         savable: np.ndarray) -> list[dict[str, Any]]:
    """Group task results by (rule, seed) in task order: each epoch's savable starts saved."""
    grouped: dict[tuple[str, int], list[EpochResult]] = {}
    for key, res in zip(keys, results, strict=True):
        grouped.setdefault(key, []).append(res)
    out = []
    n = int(savable.sum())
    for (rule, seed), group in grouped.items():
        saved = [int(sum(r.outcome not in X.FAILURES and ok
                         for r, ok in zip(res.runs["physics"], savable, strict=True)))
                 for res in group]
        episodes = [int(res.rounds["learnt"]) if res.rounds else int(res.epoch.record.lengths.size)
                    for res in group]
        out.append({"rule": rule, "seed": seed, "saved": saved, "savable": n, "min": min(saved),
                    "mean": float(np.mean(saved)), "full": sum(s == n for s in saved),
                    "episodes": float(np.mean(episodes)), "ok": passes(saved, n),
                    "pooled": (sum(saved), n * len(saved))})
    return out


def markdown(table: list[dict[str, Any]], *, protocol: str, budget: int, total: int, exploring: bool) -> str:
    """The benchmark table: one row per rule and seed."""
    how = (f"validation-aware learning (rounds of {ROUND} episodes, budget {budget} per epoch)"
           if protocol == "validated" else "the thesis protocol (100 episodes per epoch)")
    how += ", exploring starts" if exploring else ", every episode from (3°, 2°)"
    head = ["rule", "seed", "savable", "saved per epoch", "min", "mean", "every savable start",
            "mean episodes per epoch", "≥ 32 each, mean ≥ 34", "pooled (95 % Wilson interval)"]
    body = [[r["rule"], str(r["seed"]), str(r["savable"]), " ".join(map(str, r["saved"])), str(r["min"]),
             f"{r['mean']:.1f}", f"{r['full']}/{len(r['saved'])}", f"{r['episodes']:.0f}",
             "yes" if r["ok"] else "**no**", interval_text(*r["pooled"])] for r in table]
    passed = sum(r["ok"] for r in table)
    lines = ["# Caravan learning reliability: rules × seeds, every epoch's kept policy", "",
             f"Protocol: {how}; each row is `steer caravan learn --rule R --seed S`. A cell counts the "
             f"savable starts (of {total}; a start is hopeless when the strongest correcting steering "
             "jack-knifes too) the epoch's kept greedy policy keeps from jack-knifing for 100 steps on "
             "physics.", "", *table_lines(head, body), "",
             f"{passed} of {len(table)} rows meet the acceptance (every epoch's policy at least {EACH} of "
             f"{OF}, the mean at least {MEAN} of {OF}, of the savable starts). " + POOLED.replace(
                 "seed's feasible", "epoch's savable"), ""]
    return "\n".join(lines)


__all__ = ["BUDGET", "SEEDS", "markdown", "passes", "rows", "tasks"]
