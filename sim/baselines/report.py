"""``baselines.md``, ``baselines.json`` and ``baselines.png`` from the runs of every learner and seed."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sim.atomic import write_text
from sim.baselines import hyperparams as H
from sim.baselines.stats import RESAMPLES, iqm, iqm_interval
from sim.baselines.training import DECISIONS, Job
from sim.report import table_lines

NAMES = {"sarsa": "SARSA(0), tabular", "dqn": "DQN (SB3)", "ppo": "PPO (SB3)"}


def _median(values: Sequence[float], fmt: str = "{:.0f}") -> str:
    """``median [min–max]`` of the finite values, or ``—``."""
    v = [x for x in values if not math.isnan(x)]
    if not v:
        return "—"
    med = fmt.format(float(np.median(v)))
    return med if len(v) == 1 else f"{med} [{fmt.format(min(v))}–{fmt.format(max(v))}]"


def _shares(result: dict[str, Any]) -> list[float]:
    """Validated share of the feasible starts at every validation."""
    return (np.asarray(result["validated"], dtype=float) / max(int(result["feasible"]), 1)).tolist()


def _iqm_text(values: Sequence[float], seed: int) -> str:
    """``IQM [low–high] %`` of shares in [0, 1]."""
    lo, hi = iqm_interval(values, seed)
    return f"{100 * iqm(values):.0f} [{100 * lo:.0f}–{100 * hi:.0f}] %"


def summary_rows(jobs: Sequence[Job], results: Sequence[dict[str, Any]]) -> list[list[str]]:
    """One row per learner: final and best-so-far shares (IQM, 95 % CI), solved runs, steps, decision cost."""
    rows = []
    for k, algo in enumerate(dict.fromkeys(j.algo for j in jobs)):
        mine = [r for j, r in zip(jobs, results, strict=True) if j.algo == algo]
        feasible = max(int(mine[0]["feasible"]), 1)
        final = [int(r["final"]) / feasible for r in mine]
        best = [int(r["best"]) / feasible for r in mine]
        solved = [r for r in mine if int(r["first_solved_total"]) >= 0]
        rows.append([NAMES.get(algo, algo), str(len(mine)), _iqm_text(final, 2 * k),
                     _iqm_text(best, 2 * k + 1),
                     f"{sum(int(r['final']) == feasible for r in mine)}/{len(mine)}",
                     f"{len(solved)}/{len(mine)}",
                     _median([float(r["first_solved_total"]) for r in solved]),
                     _median([float(r["decision_us"]) for r in mine], "{:.1f}"),
                     _median([float(r["predict_us"]) for r in mine], "{:.1f}"),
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


HEAD = ["learner", "seeds", "final share, IQM [95 % CI]", "best-so-far share, IQM [95 % CI]",
        "runs validating every feasible start at the end", "runs that ever did",
        "env steps until first (learning + validation)", "decision cost, plain forward pass [µs]",
        "decision cost, SB3 predict [µs]", "policy size [bytes]"]


def markdown(jobs: Sequence[Job], results: Sequence[dict[str, Any]], *, command: str, title: str,
             sarsa_settings: dict[str, Any], seconds: float, model: str) -> str:
    """The report: the summary table, every run, the settings and their sources, the definitions."""
    job, first = jobs[0], results[0]
    lines = [f"# {title}", "", f"`{command}` (whole run: {seconds:.0f} s wall time)", "",
             f"Fixed budget of {job.budget:,} learning env steps per run; the greedy policy validated every "
             f"{job.eval_every:,} learning steps from the {int(first['starts'])} starts of the tabular "
             f"validation, of which {int(first['feasible'])} are feasible on the {model} model. No run "
             "stops early: the final share is the policy after the whole budget; best-so-far is the best "
             "checkpoint (chosen on the starts it is scored on, so an optimistic number).", ""]
    lines += _table(HEAD, summary_rows(jobs, results))
    lines += ["", f"IQM: interquartile mean over the seeds; 95 % CI: percentile bootstrap over the seeds "
              f"({RESAMPLES} resamples). Steps, costs: median [min–max] over the runs (steps: over the runs "
              "that got there).", "", "## Every run", ""]
    rows: list[list[str]] = []
    for j, r in zip(jobs, results, strict=True):
        first_total = int(r["first_solved_total"])
        rows.append([NAMES.get(j.algo, j.algo), str(j.index), f"{int(r['final'])}/{int(r['feasible'])}",
                     f"{int(r['best'])}/{int(r['feasible'])}",
                     f"{first_total:,}" if first_total >= 0 else "not within budget",
                     f"{int(r['spent_steps']):,}", f"{int(r['validation_steps'][-1]):,}",
                     f"{float(r['decision_us']):.1f}", f"{int(r['forward_agrees'])}/{int(r['starts'])}"])
    lines += _table(["learner", "seed index", "validated at the end", "best checkpoint",
                     "env steps until every feasible start validated", "learning env steps",
                     "validation env steps", "decision cost [µs]", "forward pass = predict (starts)"], rows)
    lines += ["", "## Settings and their sources", ""]
    lines += _table(["learner", "settings", "source"], H.table_rows(sarsa_settings))
    lines += ["", "## What the numbers are", "",
              "- **env steps**: decision steps. Learning steps count PPO's 8 envs; validation steps are env "
              "steps too, and the curve's x-axis (`baselines.png`) is learning + validation steps so far.",
              "- **seeds**: run i of a learner has the seed `SeedSequence(--seed, spawn_key=(learner, i))` "
              "(SARSA 0, DQN 1, PPO 2): the same run whatever `--seeds` and `--learners` say.",
              f"- **decision cost**: mean wall time of one greedy decision from a raw observation "
              f"({DECISIONS[0]}–{DECISIONS[1]} calls, at most {DECISIONS[2]:g} s, over the start states). "
              "Plain forward pass: SARSA, the grid lookup and argmax of the Q row; DQN and PPO, numpy "
              "matrix products of the acting network's float32 weights and argmax (what a game embeds; "
              "`sim/baselines/forward.py`), checked against SB3's `model.predict(obs, deterministic=True)` "
              "(CPU, one thread), which is also timed.",
              "- **policy size**: what acting needs: SARSA the Q table (float64, states × actions); "
              "DQN its Q network, PPO its actor (features, policy layers and action head), float32 "
              "parameters.",
              "- **feasible**: race, the feasibility test of the model the env runs on (the turning-radius "
              "test, 5.7.1–5.7.2; on the tyre model's game car, its action search); caravan, not hopeless "
              "(`sim.caravan.experiment.hopeless`). Validated: race, crossed the finish; caravan, neither "
              "jack-knife nor diverged physics in `validate_steps` steps (Table 4.3.3).",
              "- Every learner learns on the same env from the same learning start; the deep learners see "
              "the raw state, SARSA the thesis's grid cell. Same budget for all; nothing tuned on "
              "these envs.",
              ""]
    return "\n".join(lines)


def write(out: Path, jobs: Sequence[Job], results: Sequence[dict[str, Any]], *, command: str, title: str,
          sarsa_settings: dict[str, Any], seconds: float, model: str) -> list[Path]:
    """Write ``baselines.md``, ``baselines.json`` (every run's curve and numbers) and ``baselines.png``."""
    import json

    from sim.figures.baselines import share_against_steps

    text = markdown(jobs, results, command=command, title=title, sarsa_settings=sarsa_settings,
                    seconds=seconds, model=model)
    md = write_text(out / "baselines.md", text)
    runs = [(j.algo, np.asarray(r["total_steps"]).tolist(), _shares(r))
            for j, r in zip(jobs, results, strict=True)]
    data = {"command": command, "budget": jobs[0].budget, "eval_every": jobs[0].eval_every,
            "runs": [{"learner": j.algo, "seed_index": j.index, **{k: _json(v) for k, v in r.items()}}
                     for j, r in zip(jobs, results, strict=True)]}
    js = write_text(out / "baselines.json", json.dumps(data, allow_nan=False) + "\n")
    png = share_against_steps(runs, out / "baselines.png", title=title,
                              budget=max(int(np.asarray(r["total_steps"])[-1]) for r in results), names=NAMES,
                              linear_to=jobs[0].eval_every,
                              xlabel="environment steps, learning + validation")
    return [md, js, png]
