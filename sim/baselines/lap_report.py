"""``baselines.md``, ``baselines.json`` and ``baselines.png`` of the lap task: lap-time ratio, crashes."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sim.atomic import write_text
from sim.baselines import hyperparams as H
from sim.baselines.lap_training import LapJob
from sim.baselines.report import NAMES, _json, _median, _table
from sim.baselines.stats import RESAMPLES, iqm, iqm_interval
from sim.baselines.training import DECISIONS


def _ratio_text(values: Sequence[float], seed: int) -> str:
    """``IQM [low–high]`` of the ratios that are numbers (runs with a lap), ``—`` if none."""
    v = [x for x in values if not math.isnan(x)]
    if not v:
        return "—"
    lo, hi = iqm_interval(v, seed)
    return f"{iqm(v):.3f} [{lo:.3f}–{hi:.3f}]"


def _ratio(x: float) -> str:
    return "no lap" if math.isnan(x) else f"{x:.3f}"


HEAD = ["learner", "seeds", "final ratio, IQM [95 % CI]", "runs with a lap at the end",
        "final crashes (of the starts)", "runs with no crash at the end",
        "best checkpoint ratio, IQM [95 % CI]",
        "runs that ever had no crash", "env steps until the first (learning + validation)",
        "env steps, learning + validation", "decision cost, plain forward pass [µs]", "policy size [bytes]"]


def summary_rows(jobs: Sequence[LapJob], results: Sequence[dict[str, Any]]) -> list[list[str]]:
    """One row per learner: final and best ratios (IQM, 95 % CI), crashes, clean runs, steps, cost, size."""
    rows = []
    for k, algo in enumerate(dict.fromkeys(j.algo for j in jobs)):
        mine = [r for j, r in zip(jobs, results, strict=True) if j.algo == algo]
        final = [float(r["final_ratio"]) for r in mine]
        clean = [r for r in mine if int(r["first_clean_total"]) >= 0]
        starts = int(mine[0]["starts"])
        rows.append([NAMES.get(algo, algo), str(len(mine)), _ratio_text(final, 2 * k),
                     f"{sum(not math.isnan(x) for x in final)}/{len(mine)}",
                     f"{_median([float(r['final_crashes']) for r in mine])} of {starts}",
                     f"{sum(int(r['final_crashes']) == 0 for r in mine)}/{len(mine)}",
                     _ratio_text([float(r["best_ratio"]) for r in mine], 2 * k + 1),
                     f"{len(clean)}/{len(mine)}",
                     _median([float(r["first_clean_total"]) for r in clean], "{:,.0f}"),
                     _median([float(r["total_steps"][-1]) for r in mine], "{:,.0f}"),
                     _median([float(r["decision_us"]) for r in mine], "{:.1f}"),
                     f"{int(mine[0]['policy_bytes']):,}"])
    return rows


def markdown(jobs: Sequence[LapJob], results: Sequence[dict[str, Any]], *, command: str, title: str,
             sarsa_settings: dict[str, Any], seconds: float) -> str:
    """The report: the summary table, every run, the settings and their sources, the definitions."""
    job, first = jobs[0], results[0]
    lines = [f"# {title}", "", f"`{command}` (whole run: {seconds:.0f} s wall time)", "",
             f"Fixed budget of {job.budget:,} learning env steps per run; the greedy policy drives a flying "
             f"lap from each of the {int(first['starts'])} validation starts at step 0, every "
             f"{job.eval_every:,} learning steps and at the end. Ratio: the median flying lap of the starts "
             f"that finished over the centre line's QSS limit lap, {float(first['centre_limit']):.4g} s "
             f"(racing line {float(first['racing_limit']):.4g} s); crashes: the starts that did not finish. "
             "No run stops early: the final numbers are the policy after the whole budget; the best "
             "checkpoint (fewest crashes, then the lowest ratio) is chosen on the starts it is scored on, "
             "so it is an optimistic number.", ""]
    lines += _table(HEAD, summary_rows(jobs, results))
    lines += ["", "IQM: interquartile mean over the runs with a lap; 95 % CI: percentile bootstrap over "
              f"them ({RESAMPLES} resamples). Crashes, steps, costs: median [min–max] over the runs (the "
              "first validation with no crash: over the runs that got there).", "", "## Every run", ""]
    rows: list[list[str]] = []
    for j, r in zip(jobs, results, strict=True):
        first_clean = int(r["first_clean_total"])
        rows.append([NAMES.get(j.algo, j.algo), str(j.index), _ratio(float(r["final_ratio"])),
                     f"{int(r['final_crashes'])}/{int(r['starts'])}", _ratio(float(r["best_ratio"])),
                     f"{int(r['best_crashes'])}/{int(r['starts'])}",
                     f"{first_clean:,}" if first_clean >= 0 else "not within budget",
                     f"{int(r['spent_steps']):,}", f"{int(r['validation_steps'][-1]):,}",
                     f"{float(r['decision_us']):.1f}", f"{int(r['forward_agrees'])}/{int(r['starts'])}"])
    lines += _table(["learner", "seed index", "final ratio", "final crashes", "best checkpoint ratio",
                     "its crashes", "env steps until a validation with no crash", "learning env steps",
                     "validation env steps", "decision cost [µs]", "forward pass = predict (starts)"], rows)
    lines += ["", "## Settings and their sources", ""]
    settings = H.table_rows(sarsa_settings)
    settings[0] = (settings[0][0], settings[0][1], "the lap experiment file (issue 26; sim/race/lap/spec.py)")
    lines += _table(["learner", "settings", "source"], settings)
    lines += ["", "## What the numbers are", "",
              "- **env steps**: decision steps of Δt. Learning steps count PPO's 8 envs; validation steps "
              "are env steps too, and the curve's x-axis (`baselines.png`) is learning + validation steps "
              "so far.",
              "- **learning**: every learner on `steer/RaceLap-v0` from the lap task's learning starts (a "
              "station uniform round the lap, small offsets of position, heading and speed; "
              "`sim/baselines/lap.py`), one lap an episode; the deep learners see the raw observation, "
              "SARSA the experiment's grid cell. Same budget for all; nothing tuned on this env.",
              "- **validation**: a flying lap (timed from the first crossing of the line to the second) "
              "from each start of the experiment's grid (offsets × headings × speeds before the line), "
              "greedy: SARSA's table, SB3's `predict(obs, deterministic=True)`.",
              "- **seeds**: run i of a learner has the seed `SeedSequence(--seed, spawn_key=(learner, i))` "
              "(SARSA 0, DQN 1, PPO 2): the same run whatever `--seeds` and `--learners` say.",
              f"- **decision cost**: mean wall time of one greedy decision from a raw observation "
              f"({DECISIONS[0]}–{DECISIONS[1]} calls, at most {DECISIONS[2]:g} s, over the start states): "
              "SARSA the grid lookup, DQN and PPO a numpy forward pass of the acting network "
              "(`sim/baselines/forward.py`), checked against SB3's `predict`.",
              ""]
    return "\n".join(lines)


def write(out: Path, jobs: Sequence[LapJob], results: Sequence[dict[str, Any]], *, command: str, title: str,
          sarsa_settings: dict[str, Any], seconds: float) -> list[Path]:
    """Write ``baselines.md``, ``baselines.json`` (every run's curve and numbers) and ``baselines.png``."""
    from sim.figures.baselines import ratio_against_steps

    md = write_text(out / "baselines.md", markdown(jobs, results, command=command, title=title,
                                                   sarsa_settings=sarsa_settings, seconds=seconds))
    data = {"command": command, "task": "lap", "budget": jobs[0].budget, "eval_every": jobs[0].eval_every,
            "runs": [{"learner": j.algo, "seed_index": j.index, **{k: _json(v) for k, v in r.items()}}
                     for j, r in zip(jobs, results, strict=True)]}
    js = write_text(out / "baselines.json", json.dumps(_finite(data), allow_nan=False) + "\n")
    runs = [(j.algo, np.asarray(r["total_steps"]).tolist(), list(r["ratio"]), list(r["crashes"]))
            for j, r in zip(jobs, results, strict=True)]
    png = ratio_against_steps(runs, out / "baselines.png", title=title, starts=int(results[0]["starts"]),
                              names=NAMES, linear_to=jobs[0].eval_every)
    return [md, js, png]


def _finite(value: Any) -> Any:
    """NaN (no lap) as null, everywhere in lists and dicts."""
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    if isinstance(value, float) and math.isnan(value):
        return None
    return value
