"""Table 2.7.1 and Figure 2.7.1: each selection rule at its best parameters (thesis 2.7).

Also the shared pieces of the bandit reports: :class:`Settings`, the executor task that runs one
rule, and the notes printed under the tables.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from learners.bandits.catalog import RULES, make_rule, thesis_value
from learners.bandits.runner import BanditResult, run
from learners.seeding import DEFAULT_SEED
from sim.report import ComparisonTable
from sim.tasks.store import Runner

UCB_NOTE = ("UCB uses the bound √(c ln t / k) with c = 2 (UCB1), as the issue asks, +inf for unplayed "
            "arms; the thesis's (2.6.3) √(ln t / (2k)) would be c = 1/2.")
PURSUIT_NOTE = ("Pursuit moves π towards the greedy arm arg max Q (Sutton & Barto 2.9); (2.4.2) as printed "
                "moves it towards the arm just played, which learns nothing (stays near 10 %).")
RC_NOTE = ("RC reads (2.5.1) as printed: π = e^p / Σ e^p, with β the preference step and α the "
           "reference-reward step, p₀ = r̄₀ = 1/A. That reading reproduces Table 2.7.1 at T = 10000 but "
           "not Appendix 0 at T = 1000; read with the temperature of (2.3.3), π = e^{p/τ} with τ = 0.1, "
           "it reproduces Appendix 0 "
           "(steer bandit sweep) and falls short of Table 2.7.1 (about 92 % against 96 %).")
MEASURE_NOTE = ("ours: % optimal action averaged over the last {window} plays and all epochs; ± one standard "
                "error over epochs; non-greedy: % of those plays whose arm's value was below the maximum "
                "(exploratory choices).")
SINGLE_RUN_NOTE = ("Each thesis cell is one run of X = 1000 epochs, with a standard error of 1–2 points like "
                   "ours, so an odd cell a little outside ±3 points is expected by chance alone.")
SMALL_X_NOTE = (" With X below the thesis's 1000 epochs the standard errors grow (see ±), so verdicts are "
                "indicative only.")
RC_MISS = "outside: see the RC note below"


@dataclass
class Settings:
    """One bandit experiment: which rules, their parameters, and the run's size."""

    rules: list[str]
    params: dict[str, dict[str, float]] = field(default_factory=dict)
    epochs: int = 1000
    plays: int = 10000
    arms: int = 10
    window: int = 100
    tolerance: float = 3.0
    seed: int = DEFAULT_SEED
    round_robin: int = 0



def stderr_text(result: BanditResult) -> str:
    """``±1.2 SE``; with one epoch there is no standard error, and the note says so (not ``±nan``)."""
    return "no SE with X = 1" if result.epochs < 2 else f"±{result.final_stderr():.1f} SE"


def params_text(result: BanditResult) -> str:
    """The result's parameters as ``k=v, ...``."""
    return ", ".join(f"{k}={v:g}" for k, v in result.params.items())


def run_rule(name: str, params: dict[str, float], s: Settings) -> BanditResult:
    """Run one rule with the settings' run size and seed."""
    rule = make_rule(name, s.round_robin, **params)
    return run(rule, epochs=s.epochs, plays=s.plays, arms=s.arms, seed=s.seed, window=s.window)


def rule_task(task: tuple[str, dict[str, float], Settings], _seed: object) -> dict[str, object]:
    """Executor task: one (rule, parameters) run of X lockstep epochs, as plain arrays.

    Every rule runs with the settings' own seed (common random numbers: the same bandits and
    noise for every rule), so the task takes no seed of its own.
    """
    r = run_rule(*task)
    return {"label": r.label, "params": json.dumps(r.params), "size": [r.epochs, r.plays, r.arms, r.window],
            "optimal": r.optimal, "reward": r.reward, "nongreedy": r.nongreedy,
            "window_optimal": r.window_optimal}


def _result(d: dict) -> BanditResult:
    epochs, plays, arms, window = (int(v) for v in d["size"])
    return BanditResult(str(d["label"]), json.loads(str(d["params"])), epochs, plays, arms, window,
                        d["optimal"], d["reward"], d["nongreedy"], d["window_optimal"])


def run_many(tasks: list[tuple[str, dict[str, float]]], s: Settings, desc: str,
             runner: Runner | None = None) -> list[BanditResult]:
    """Run (rule, params) tasks on ``runner`` (default: in-process).

    Each run is seeded alone, so the results are the same whatever executor runs them.
    """
    return [_result(d) for d in (runner or Runner()).map(rule_task, [(n, p, s) for n, p in tasks], desc=desc)]


def row(table: ComparisonTable, name: str, params: dict[str, float], result: BanditResult,
        s: Settings, note: str = "") -> None:
    """Add a rule's result to ``table`` beside the thesis's number for it (if it has one)."""
    found = None if s.round_robin else thesis_value(name, params, s.plays, s.arms)
    thesis, source = found if found else (None, "")
    ours = result.final_percent()
    if name == "rc" and thesis is not None and abs(ours - thesis) > s.tolerance and not note:
        note = RC_MISS
    parts = [stderr_text(result), f"non-greedy {result.final_nongreedy():.1f} %", source, note]
    table.add(RULES[name].title, params_text(result), thesis, ours, s.tolerance,
              note="; ".join(x for x in parts if x))


def compare(s: Settings, out: Path, runner: Runner | None = None) -> tuple[ComparisonTable, list[Path]]:
    """Table 2.7.1 and Figure 2.7.1 for ``s``; write table.md, optimal.png, exploration.png."""
    tasks = [(n, s.params.get(n, {})) for n in s.rules]
    results = list(zip(s.rules, run_many(tasks, s, "bandit compare", runner), strict=True))
    from sim.figures.bandit import curves_over_plays

    table = ComparisonTable(f"Table 2.7.1: % optimal action (X = {s.epochs}, T = {s.plays})", digits=1,
                            unit="%", columns=("rule", "parameters"))
    for name, result in results:
        row(table, name, s.params.get(name, {}), result, s)
    table.notes = [MEASURE_NOTE.format(window=min(s.window, s.plays)), "",
                   f"X = {s.epochs} epochs, T = {s.plays} plays, A = {s.arms} arms, seed {s.seed}, "
                   f"round-robin cycles {s.round_robin}.{SMALL_X_NOTE if s.epochs < 1000 else ''}", "",
                   UCB_NOTE, "", PURSUIT_NOTE, "", RC_NOTE]
    labelled = [(f"{RULES[n].title} {params_text(r)}".strip(), r) for n, r in results]
    files = [table.write(out / "table.md"),
             curves_over_plays([(lab, 100 * r.optimal) for lab, r in labelled], out / "optimal.png",
                               ylabel="% optimal action [%]",
                               title=f"Figure 2.7.1: % optimal action, {s.arms} arms, X = {s.epochs}"),
             curves_over_plays([(lab, 100 * r.nongreedy) for lab, r in labelled], out / "exploration.png",
                               ylabel="non-greedy choices [%]",
                               title=f"Exploratory (non-greedy) choices per play, X = {s.epochs}")]
    return table, files


def sutton_barto_check(epochs: int, seed: int) -> ComparisonTable:
    """Sutton & Barto's Figure 2.2 levels at X = 2000, T = 1000: ε = 0.1 78–82 %, greedy 33–40 %."""
    s = Settings(rules=["egreedy", "greedy"], epochs=epochs, plays=1000, seed=seed)
    table = ComparisonTable(f"Sutton & Barto Figure 2.2 levels (X = {epochs}, T = 1000)", digits=1, unit="%",
                            columns=("rule", "parameters"))
    levels: tuple[tuple[str, dict[str, float], tuple[float, float]], ...] = (
        ("egreedy", {"epsilon": 0.1}, (78.0, 82.0)), ("greedy", {}, (33.0, 40.0)))
    for name, params, (low, high) in levels:
        result = run_rule(name, params, s)
        table.add(RULES[name].title, params_text(result) or "ε=0", (low + high) / 2, result.final_percent(),
                  (high - low) / 2, note=f"range {low:g}–{high:g} % (the issue's reading of S&B Fig. 2.2); "
                                         f"{stderr_text(result)}")
    measure = MEASURE_NOTE.format(window=min(s.window, s.plays)).split("; non-greedy")[0]
    table.notes = [measure + "; the thesis column holds the range's middle and the tolerance its half-width."]
    return table

