"""``baselines.md`` and ``baselines.png`` from the runs of every learner and seed."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sim.atomic import write_text
from sim.baselines import hyperparams as H
from sim.baselines.training import DECISIONS, Job
from sim.report import table_lines

NAMES = {"sarsa": "SARSA(0), tabular", "dqn": "DQN (SB3)", "ppo": "PPO (SB3)"}


def _spread(values: Sequence[float], fmt: str = "{:.0f}") -> str:
    """``median [min–max]`` of the finite values, or ``—``."""
    v = [x for x in values if not math.isnan(x)]
    if not v:
        return "—"
    med = fmt.format(float(np.median(v)))
    return med if len(v) == 1 else f"{med} [{fmt.format(min(v))}–{fmt.format(max(v))}]"


def _shares(result: dict[str, Any]) -> list[float]:
    """Validated share of the feasible starts at every validation."""
    return (np.asarray(result["validated"], dtype=float) / max(int(result["feasible"]), 1)).tolist()


def _share(result: dict[str, Any]) -> float:
    feasible = int(result["feasible"])
    return float(np.asarray(result["validated"])[-1]) / feasible if feasible else math.nan


def summary_rows(jobs: Sequence[Job], results: Sequence[dict[str, Any]]) -> list[list[str]]:
    """One row per learner: solved runs, steps and time to solve, final share, decision cost, size."""
    rows = []
    for algo in dict.fromkeys(j.algo for j in jobs):
        mine = [r for j, r in zip(jobs, results, strict=True) if j.algo == algo]
        solved = [r for r in mine if int(r["solved_steps"]) >= 0]
        rows.append([NAMES.get(algo, algo), f"{len(solved)}/{len(mine)}",
                     _spread([float(r["solved_steps"]) for r in solved]),
                     _spread([float(r["solved_seconds"]) for r in solved], "{:.2f}"),
                     _spread([100 * _share(r) for r in mine], "{:.0f} %"),
                     _spread([float(r["decision_us"]) for r in mine], "{:.1f}"),
                     f"{int(mine[0]['policy_bytes']):,}"])
    return rows


def _json(value: Any) -> Any:
    """A result value as JSON: lists and numbers, NaN (never reached) as null."""
    plain = np.asarray(value).tolist()
    if isinstance(plain, float) and math.isnan(plain):
        return None
    return plain


def _table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    return table_lines(list(head), (list(r) for r in rows))


def markdown(jobs: Sequence[Job], results: Sequence[dict[str, Any]], *, command: str, title: str,
             sarsa_settings: dict[str, Any], seconds: float) -> str:
    """The report: the summary table, every run, the settings and their sources, the definitions."""
    job, first = jobs[0], results[0]
    lines = [f"# {title}", "", f"`{command}` (whole run: {seconds:.0f} s wall time)", "",
             f"Budget {job.budget:,} env steps per run, the greedy policy validated every {job.eval_every:,} "
             f"steps from the {int(first['starts'])} starts of the tabular validation, of which "
             f"{int(first['feasible'])} are feasible. A run stops when every feasible start validates.", ""]
    head = ["learner", "runs that validated every feasible start", "env steps until then",
            "learning wall time until then [s]", "validated share at the end", "decision cost [µs]",
            "policy size [bytes]"]
    lines += _table(head, summary_rows(jobs, results))
    lines += ["", "Median [min–max] over the runs (steps and time: over the runs that got there).", "",
              "## Every run", ""]
    rows: list[list[str]] = []
    seen: dict[str, int] = {}
    for j, r in zip(jobs, results, strict=True):
        solved = int(r["solved_steps"])
        seen[j.algo] = seen.get(j.algo, 0) + 1
        last = f"{int(np.asarray(r['validated'])[-1])}/{int(r['feasible'])}"
        rows.append([NAMES.get(j.algo, j.algo), str(seen[j.algo]),
                     f"{solved:,}" if solved >= 0 else "not within budget",
                     f"{float(r['solved_seconds']):.2f}" if solved >= 0 else "—", last,
                     f"{int(r['spent_steps']):,}", f"{float(r['decision_us']):.1f}"])
    lines += _table(["learner", "seed", "env steps to validate all", "learning time [s]",
                     "validated at the end", "env steps spent", "decision cost [µs]"], rows)
    lines += ["", "## Settings and their sources", ""]
    lines += _table(["learner", "settings", "source"], H.table_rows(sarsa_settings))
    lines += ["", "## What the numbers are", "",
              "- **env steps**: decision steps taken in learning (PPO counts all of its 8 envs).",
              "- **learning wall time**: from the first step to the validation that passed, validation "
              "itself left out; imports and model set-up left out. Runs may share a machine.",
              f"- **decision cost**: mean wall time of one greedy decision from a raw observation "
              f"({DECISIONS[0]}–{DECISIONS[1]} calls, at most {DECISIONS[2]:g} s, over the start states; "
              "SARSA: grid lookup and argmax of the Q row; DQN and PPO: SB3's "
              "`model.predict(obs, deterministic=True)` on the CPU, one thread).",
              "- **policy size**: what acting needs: SARSA the Q table (float64, states × actions); "
              "DQN its Q network, PPO its actor (features, policy layers and action head), float32 "
              "parameters.",
              "- **feasible**: race, the turning-radius test (5.7.1–5.7.2); caravan, not hopeless "
              "(`sim.caravan.experiment.hopeless`). Validated: race, crossed the finish; caravan, no "
              "jack-knife in `validate_steps` steps (Table 4.3.3).",
              "- Every learner learns on the same env from the same learning start; the deep learners see "
              "the raw state, SARSA the thesis's grid cell. Same budget for all; nothing tuned on "
              "these envs.",
              ""]
    return "\n".join(lines)


def write(out: Path, jobs: Sequence[Job], results: Sequence[dict[str, Any]], *, command: str, title: str,
          sarsa_settings: dict[str, Any], seconds: float) -> list[Path]:
    """Write ``baselines.md``, ``baselines.json`` (every run's curve and numbers) and ``baselines.png``."""
    import json

    from sim.figures.baselines import share_against_steps

    md = write_text(out / "baselines.md", markdown(jobs, results, command=command, title=title,
                                                   sarsa_settings=sarsa_settings, seconds=seconds))
    runs = [(j.algo, np.asarray(r["steps"]).tolist(), _shares(r))
            for j, r in zip(jobs, results, strict=True)]
    data = {"command": command, "budget": jobs[0].budget, "eval_every": jobs[0].eval_every,
            "runs": [{"learner": j.algo, **{k: _json(v) for k, v in r.items()}}
                     for j, r in zip(jobs, results, strict=True)]}
    js = write_text(out / "baselines.json", json.dumps(data, allow_nan=False) + "\n")
    png = share_against_steps(runs, out / "baselines.png", title=title, budget=jobs[0].budget, names=NAMES,
                              linear_to=jobs[0].eval_every)
    return [md, js, png]
