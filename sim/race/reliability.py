"""Can an author trust learning on a track? Rules × seeds → feasible starts finished (issue 16, item 5).

``steer race reliability [TRACK...]`` learns with each selection rule from each of ``seeds``
consecutive root seeds (as ``steer race learn TRACK --rule R --seed S`` would, with the chosen
protocol) and validates the kept policy from every (D_i, V_j) start. One row per track and
rule: the feasible starts finished per seed, min / median, the seeds that finished every
feasible start, and the issue's acceptance (every feasible start on at least 9 of 10 seeds, no
seed under 80 % of the feasible starts). Every (track, rule, seed) is an executor task.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, cast

import numpy as np

from learners.selection import RuleName
from sim.race.experiment import TIES, learn, run_validation
from sim.race.rounds import BUDGET, learn_validated
from sim.race.spec import RaceExperimentSpec
from sim.report import POOLED, interval_text, table_lines
from sim.track.track import Track

SHIPPED = ("thesis", "hairpin", "chicane", "circuit", "oval", "s_bend", "mixed", "hairpin_chicane",
           "long_circuit")


def reliability_task(arg: tuple[RaceExperimentSpec, Track, str, int, str, int], _seed: Any) -> dict[str, Any]:
    """Task: learn with ``rule`` from root seed ``seed`` under ``protocol``; the kept policy's validation."""
    spec, track, rule, seed, protocol, budget = arg
    spec = replace(spec, rule=cast(RuleName, rule))  # sim.commands.common.rule_names checked it
    if protocol == "validated":  # the rounds validated the kept policy already
        run = learn_validated(spec, track, seed, budget=budget)
        learnt, val = run.learnt, run.validation
    else:
        learnt = learn(spec, track, seed)
        val = run_validation(spec, learnt.env, learnt.grid, learnt.policy.controller(TIES), keep=False)
    episodes = learnt.record.episodes
    feasible = val.n_feasible
    return {"finished": np.int64(val.feasible_finished), "feasible": np.int64(feasible),
            "all": np.int64(val.finished), "episodes": np.int64(episodes),
            "p21_bar": np.float64(learnt.summary.p21_bar)}


def passes(finished: list[int], feasible: int) -> bool:
    """The issue's acceptance: every feasible start on ≥ 9 of 10 seeds (90 %), no seed under 80 %."""
    full = sum(f == feasible for f in finished)
    return full >= 0.9 * len(finished) and min(finished) >= 0.8 * feasible


def rows(results: list[dict[str, Any]], keys: list[tuple[str, str, int]]) -> list[dict[str, Any]]:
    """Group task results by (track, rule) in task order."""
    grouped: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for (track, rule, _), res in zip(keys, results, strict=True):
        grouped.setdefault((track, rule), []).append(res)
    out = []
    for (track, rule), group in grouped.items():
        finished = [int(r["finished"]) for r in group]
        feasible = int(group[0]["feasible"])
        out.append({"track": track, "rule": rule, "finished": finished, "feasible": feasible,
                    "min": min(finished), "median": float(np.median(finished)),
                    "full": sum(f == feasible for f in finished), "seeds": len(finished),
                    "episodes": float(np.mean([int(r["episodes"]) for r in group])),
                    "p21": float(np.mean([float(r["p21_bar"]) for r in group])),
                    "ok": passes(finished, feasible), "pooled": (sum(finished), feasible * len(finished))})
    return out


def markdown(table: list[dict[str, Any]], *, protocol: str, seeds: list[int], budget: int) -> str:
    """The benchmark table: one row per track and rule."""
    how = (f"validation-aware learning (rounds of 50 episodes, budget {budget})" if protocol == "validated"
           else "the thesis protocol (200 ε-greedy / 300 UCB episodes)")
    head = ["track", "rule", "feasible", "finished per seed", "min", "median", "all feasible",
            "mean episodes", "mean P̄21", "9/10 and ≥ 80 %", "pooled (95 % Wilson interval)"]
    body = [[r["track"], r["rule"], str(r["feasible"]), " ".join(map(str, r["finished"])), str(r["min"]),
             f"{r['median']:g}", f"{r['full']}/{r['seeds']}", f"{r['episodes']:.0f}", f"{r['p21']:.3f}",
             "yes" if r["ok"] else "**no**", interval_text(*r["pooled"])] for r in table]
    passed = sum(r["ok"] for r in table)
    lines = ["# Race learning reliability: rules × seeds on each track", "",
             f"Protocol: {how}; root seeds {seeds[0]}–{seeds[-1]}; each seed is "
             "`steer race learn TRACK --rule R --seed S`. A cell counts the feasible starts "
             "(turning-radius test, 5.7.1–5.7.2) the kept greedy policy finished.", "",
             *table_lines(head, body), "",
             f"{passed} of {len(table)} rows meet the acceptance (every feasible start on at least 90 % of "
             "the seeds, no seed under 80 % of the feasible starts). " + POOLED, ""]
    return "\n".join(lines)


__all__ = ["BUDGET", "SHIPPED", "markdown", "passes", "reliability_task", "rows"]
