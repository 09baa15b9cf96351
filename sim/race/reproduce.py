"""``steer reproduce`` and ``steer demo`` for the racing car: thesis 5.5 and 5.7–5.8 beside ours."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from sim.race.experiment import TIES, LearningRun, Validation, learn, make_env, run_validation, setup
from sim.race.handcrafted import linear_table, race_grid
from sim.race.reference import reference_runs, run_handcrafted, write_handcrafted
from sim.race.spec import RaceExperimentSpec, RuleName
from sim.race.tables import (
    THESIS_5_5_1,
    THESIS_5_8_3,
    THESIS_CONVERGED,
    THESIS_DIFFERING,
    THESIS_MEAN_LENGTH,
    THESIS_PLATEAU,
    THESIS_RARE_PAIRS,
    THESIS_STEPS,
    learnt_cells,
    plateau_episode,
)
from sim.registry import RunContext
from sim.report import ComparisonTable
from sim.track.track import Track

RULES: tuple[RuleName, ...] = ("egreedy", "ucb")
NAMES = {"egreedy": "ε-greedy", "ucb": "UCB"}
WIDE_SEEDS = 50  # the S-bend share again over this many seeds (the 10-seed mean is noisy near 0.80)


def _inputs(track: str = "") -> tuple[RaceExperimentSpec, Track]:
    return setup("race_thesis", track or None)


def reproduce_handcrafted(ctx: RunContext) -> list[ComparisonTable]:
    """Tables 5.5.1–5.5.2 and Figures 5.5.1–5.5.3."""
    spec, track = _inputs()
    result = run_handcrafted(spec, track)
    write_handcrafted(ctx.out / "race-5.5", result)
    ours = linear_table(race_grid(3.0, 6.0, 9, 6), max_nudge=9.0)
    t1 = ComparisonTable("Table 5.5.1 — linear policy (5.5.1), Δα* = 9°, d ∈ [0, 3], v ∈ [−6, 6]", digits=2,
                         unit="°")
    diff = np.abs(ours - np.array(THESIS_5_5_1))
    t1.add("largest |ours − thesis| over the 54 cells", "", 0.0, float(diff.max()), tolerance=0.051,
           note="the thesis prints one decimal")
    t1.add("cell (D = 1.15, V = −3)", "the thesis's worked example", -3.3, float(ours[3, 1]), tolerance=0.051)
    v = result.validation
    t2 = ComparisonTable("Table 5.5.2 — reference policy on the thesis track, Figs 5.5.1–5.5.3", digits=1)
    t2.add("starts finishing (Fig. 5.5.3)", "25 midpoints, V = 1, Δt = 0.1", 21, v.finished, tolerance=0)
    t2.add("starts that fail", "thesis s numbering", "1, 2, 24, 25", _numbers(v.failed),
           verdict=v.failed == [1, 2, 24, 25])
    t2.add("failures = infeasible by the turning-radius test", "R = 0.288 m (5.7.1)", "yes",
           "yes" if v.failed == v.infeasible else f"no: infeasible {_numbers(v.infeasible)}",
           verdict=v.failed == v.infeasible)
    shortest = min(r.length for r in v.runs if r.outcome == "finish")
    t2.add("shortest finishing trajectory", "steps", "> 66", shortest,
           note="the thesis does not print its track's lengths; ours: 5 m straight + 90° bend of 1 m")
    early = [r for n, r in result.linear if r.trajectory[-1].extra["s"] < 1.0]
    t2.add("Fig. 5.5.1: Δα* that fail before the first kerb encounter", "Δα* ∈ {6, 9, 12, 15, 18}°, V = 0.7",
           "6", _numbers([n for n, r in result.linear if r in early]),
           verdict=[n for n, r in result.linear if r in early] == [6.0])
    for radius, substeps in ((0.005, 12), (0.02, 4)):
        big = replace(spec, car_radius=radius, substeps=substeps)
        bv = reference_runs(big, track)[1]
        t2.add(f"car of radius {radius * 1000:g} mm: starts finishing", f"{substeps} substeps", None,
               bv.finished, verdict=bv.failed == bv.infeasible,
               note=f"fails at s = {_numbers(bv.failed)}; "
                    f"infeasible with the radius: {_numbers(bv.infeasible)}")
    t2.notes.append("The thesis's Table 5.5.2 prints ±21°; the nudges of the learning experiments (±20°) are "
                    "used, as R = 0.288 m is quoted for 20°.")
    return [t1, t2]


def _numbers(values: list) -> str:
    return ", ".join(f"{x:g}" for x in values) or "none"


@dataclass
class RuleRuns:
    """One rule's runs over several seeds on one track."""

    first: LearningRun
    first_validation: Validation
    finished: list[int]
    feasible_total: int
    all_feasible: int
    converged: list[int]
    steps: list[int]


def seed_runs(spec: RaceExperimentSpec, track: Track, seeds: list[int]) -> RuleRuns:
    """Learn and validate once per seed (one env, built once)."""
    env = make_env(spec, track)
    first: LearningRun | None = None
    first_val: Validation | None = None
    finished, converged, steps, complete = [], [], [], 0
    feasible_total = 0
    for seed in seeds:
        learnt = learn(spec, track, seed, keep=(lambda ep: True) if first is None else None, env=env)
        act = learnt.policy.controller(TIES)
        validation = run_validation(spec, env, learnt.grid, act, keep=first is None)
        feasible_total = len(validation.runs) - len(validation.infeasible)
        complete += validation.feasible_finished == feasible_total
        finished.append(validation.finished)
        converged.append(learnt.summary.converged)
        steps.append(int(learnt.record.lengths.sum()))
        if first is None:
            first, first_val = learnt, validation
    if first is None or first_val is None:
        raise ValueError("seed_runs: no seeds given")
    return RuleRuns(first, first_val, finished, feasible_total, complete, converged, steps)


def reproduce_learning(ctx: RunContext) -> list[ComparisonTable]:
    """Tables 5.7.1–5.7.2, 5.8.3 and Figures 5.7.1–5.7.4, with the 10-seed and S-bend checks."""
    from sim.race.outputs import write_learning

    spec, track = _inputs()
    n = 3 if ctx.quick else 10
    seeds = [ctx.seed + i for i in range(n)]
    table = ComparisonTable("Tables 5.7.1–5.7.2, 5.8.3 — learning on the thesis track", digits=3)
    also = "" if ctx.quick else f"; the S-bend also over {WIDE_SEEDS}"
    checks = ComparisonTable(f"Learnt policies over {n} seeds (thesis track and S-bend{also})", digits=2)
    for rule in RULES:
        rs = replace(spec, rule=rule)
        runs = seed_runs(rs, track, seeds)
        write_learning(ctx.out / "race-5.7" / rule, runs.first, runs.first_validation, video="none")
        _learning_rows(table, rule, runs)
        if not ctx.quick:
            rr = seed_runs(replace(rs, first_action="round-robin"), track, seeds)
            table.add(f"{NAMES[rule]}: learning steps, each episode's first action by round robin",
                      f"{rs.episode_count} episodes", THESIS_STEPS[rule], float(np.mean(rr.steps)),
                      tolerance=0.25 * THESIS_STEPS[rule],
                      note=f"a line of the 5.6 listing; not our default (first_action = \"rule\"), since the "
                           f"thesis's steps reproduce without it; finishing {np.mean(rr.finished):.1f}/25")
        _seed_rows(checks, rule, runs, n)
        s_track = _inputs("s_bend")[1]
        s_runs = seed_runs(rs, s_track, seeds)
        starts = len(s_runs.first_validation.runs)
        share = float(np.mean(s_runs.finished)) / starts
        checks.add(f"{NAMES[rule]} on the S-bend: mean share finishing", f"{n} seeds, no code change",
                   "≥ 0.80", share, verdict=share >= 0.8,
                   note=f"all-feasible in {s_runs.all_feasible}/{n} seeds")
        if not ctx.quick:
            more = seed_runs(rs, s_track, [ctx.seed + i for i in range(n, WIDE_SEEDS)]).finished
            wide = np.array(s_runs.finished + more, dtype=float) / starts
            half = 1.96 * wide.std(ddof=1) / np.sqrt(wide.size)
            ten = 1.96 * wide.std(ddof=1) / np.sqrt(n)
            checks.add(f"{NAMES[rule]} on the S-bend: mean share finishing, wider sample",
                       f"{wide.size} seeds (the {n} above and {wide.size - n} more)", "≥ 0.80",
                       float(wide.mean()), verdict=bool(wide.mean() >= 0.8),
                       note=f"95 % interval {wide.mean() - half:.3f}–{wide.mean() + half:.3f}; a {n}-seed "
                            f"mean is only good to about ±{ten:.3f}")
    table.notes.append("The thesis's numbers are single runs; ours are seed "
                       f"{ctx.seed}. Figures: race-5.7/<rule>/fig_5_7_*.png, tables in table_5_*.md.")
    return [table, checks]


def _learning_rows(table: ComparisonTable, rule: str, runs: RuleRuns) -> None:
    name, learnt, val = NAMES[rule], runs.first, runs.first_validation
    s = learnt.summary
    th = THESIS_5_8_3[rule]
    table.add(f"{name}: states with P21 > 0.95 (Table 5.7.1)", "seed run", THESIS_CONVERGED[rule],
              s.converged, verdict=s.converged > learnt.grid.n_states / 2, note="a majority is the target")
    table.add(f"{name}: mean over seeds of states with P21 > 0.95", f"{len(runs.converged)} seeds",
              THESIS_CONVERGED[rule], float(np.mean(runs.converged)))
    table.add(f"{name}: cells differing from Table 5.5.2 (Table 5.7.2)", "R marks", THESIS_DIFFERING[rule],
              learnt_cells(learnt.policy)[1])
    table.add(f"{name}: proportion > 0.95 (Table 5.8.3)", "", th["share_above"], s.share_above, tolerance=0.2)
    table.add(f"{name}: P̄21 = Σ d(s)·P21(s) (5.8.3)", "", th["p21_bar"], s.p21_bar, tolerance=0.1)
    table.add(f"{name}: Σ P21 / 25 (Table 5.8.3)", "", th["mean_p21"], s.mean_p21, tolerance=0.1)
    table.add(f"{name}: learning steps", f"{learnt.record.episodes} episodes", THESIS_STEPS[rule],
              float(np.mean(runs.steps)), tolerance=0.25 * THESIS_STEPS[rule], note="mean over seeds")
    plateau = plateau_episode(learnt.record.lengths)
    table.add(f"{name}: trajectory length plateaus (Fig. 5.7.2)", "episode", THESIS_PLATEAU[rule],
              plateau if plateau is not None else "never", verdict=plateau is not None)
    table.add(f"{name}: validation finishing (Figs 5.7.3–5.7.4)", "25 midpoints", "21/25 (84 %)", val.share,
              verdict=val.finished >= 20)
    table.add(f"{name}: validation mean finishing length", "steps", THESIS_MEAN_LENGTH[rule],
              round(val.mean_length, 1) if val.finished else "none finished",
              note="depends on the track length, which the thesis does not print")
    rare = float(np.mean(learnt.agent.n < 6))
    table.add(f"{name}: (s, a) pairs visited fewer than 6 times", "share of 75", THESIS_RARE_PAIRS[rule],
              rare, tolerance=0.1)


def _seed_rows(table: ComparisonTable, rule: str, runs: RuleRuns, n: int) -> None:
    name = NAMES[rule]
    mean = float(np.mean(runs.finished))
    table.add(f"{name}: mean starts finishing", f"{n} seeds, thesis track", "≥ 20 (thesis 21)", mean,
              verdict=mean >= 20, note=f"per seed: {', '.join(map(str, runs.finished))}")
    table.add(f"{name}: seeds finishing from every feasible start", f"{runs.feasible_total} feasible", "—",
              f"{runs.all_feasible}/{n}")


def demo(ctx: RunContext) -> list[Path]:
    """Learn (ε-greedy, 200 episodes), validate on the thesis track; films (MP4, GIF), figures, summary.md."""
    from sim.race.outputs import write_learning
    from sim.race.pipeline import learn_verdict, learning_report
    from sim.report import write_summary

    spec, track = _inputs()
    learnt = learn(spec, track, ctx.seed, keep=lambda ep: True)
    validation = run_validation(spec, learnt.env, learnt.grid, learnt.policy.controller(TIES))
    out = ctx.out / "race"
    written = write_learning(out, learnt, validation, video="mp4+gif")
    verdict = learn_verdict(learnt, validation, out, None)
    report = [verdict.headline(), *learning_report(learnt, validation)]
    return [*written, verdict.write(out), write_summary(out, f"racing car demo (seed {ctx.seed})", report)]
