"""``steer bandit compare`` and ``steer bandit sweep``: the n-armed bandit workbench (thesis ch. 2).

``compare`` reproduces Table 2.7.1 and Figure 2.7.1 (each rule at its best parameters, T = 10000);
``sweep`` reproduces Appendix 0 (each rule over the thesis's parameter values, T = 1000).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from learners.bandits.catalog import RULES, TABLE_271_RULES, appendix0, make_rule, parse_rules, thesis_value
from learners.bandits.runner import BanditResult, run
from sim.commands import common
from sim.commands.common import (
    add_run_options,
    half_open_unit,
    nonnegative_int,
    positive_float,
    positive_int,
    say,
    subcommand,
    unit_interval,
    wrote,
)
from sim.executors import add_executor_options
from sim.registry import Benchmark, BenchRow, DemoStep, Reproduction, RunContext
from sim.report import ComparisonTable
from sim.task_store import Runner, command_runner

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
DEFAULT_JOBS = 2  # this machine's cores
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
    seed: int = common.DEFAULT_SEED
    round_robin: int = 0
    jobs: int = 1  # local worker processes when no runner is given (library callers)


def _params_text(result: BanditResult) -> str:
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
    """Run (rule, params) tasks on ``runner`` (default: ``s.jobs`` local processes, 1: in-process).

    Each run is seeded alone, so the results are the same whatever executor runs them.
    """
    from sim.executors import Processes

    if runner is None:
        runner = Runner(Processes(s.jobs) if min(s.jobs, len(tasks)) > 1 else None)
    return [_result(d) for d in runner.map(rule_task, [(n, p, s) for n, p in tasks], desc=desc)]


def row(table: ComparisonTable, name: str, params: dict[str, float], result: BanditResult,
        s: Settings, note: str = "") -> None:
    """Add a rule's result to ``table`` beside the thesis's number for it (if it has one)."""
    found = None if s.round_robin else thesis_value(name, params, s.plays, s.arms)
    thesis, source = found if found else (None, "")
    ours = result.final_percent()
    if name == "rc" and thesis is not None and abs(ours - thesis) > s.tolerance and not note:
        note = RC_MISS
    parts = [f"±{result.final_stderr():.1f} SE", f"non-greedy {result.final_nongreedy():.1f} %", source, note]
    table.add(RULES[name].title, _params_text(result), thesis, ours, s.tolerance,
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
    labelled = [(f"{RULES[n].title} {_params_text(r)}".strip(), r) for n, r in results]
    files = [table.write(out / "table.md"),
             curves_over_plays([(lab, 100 * r.optimal) for lab, r in labelled], out / "optimal.png",
                               ylabel="% optimal action [%]",
                               title=f"Figure 2.7.1: % optimal action, {s.arms} arms, X = {s.epochs}"),
             curves_over_plays([(lab, 100 * r.nongreedy) for lab, r in labelled], out / "exploration.png",
                               ylabel="non-greedy choices [%]",
                               title=f"Exploratory (non-greedy) choices per play, X = {s.epochs}")]
    return table, files


def settings_from(args: argparse.Namespace) -> Settings:
    """Settings from the options of ``steer bandit compare``."""
    return Settings(
        rules=parse_rules(args.rules), epochs=args.epochs, plays=args.plays, arms=args.arms,
        window=args.window, tolerance=args.tolerance, seed=args.seed, round_robin=args.round_robin,
        params={"ucb": {"c": args.ucb_c},
                "rc": {"alpha": args.rc_alpha, "beta": args.rc_beta, "tau": args.rc_tau},
                "pursuit": {"beta": args.pursuit_beta}, "egreedy": {"epsilon": args.epsilon},
                "constant-alpha": {"alpha": args.alpha, "epsilon": args.epsilon},
                "softmax": {"tau": args.tau}, "greedy": {}})


def cmd_compare(args: argparse.Namespace) -> int:
    """Run ``steer bandit compare``."""
    start = time.perf_counter()
    with command_runner(args, "bandit compare") as runner:
        table, files = compare(settings_from(args), Path(args.out), runner)
    say(table.markdown())
    wrote([*files, Path(args.out) / "run.json"])
    say(f"took {time.perf_counter() - start:.1f} s")
    return 0


def _size_options(p: argparse.ArgumentParser, epochs: int, plays: int) -> None:
    p.add_argument("--epochs", type=positive_int, default=epochs,
                   help="X, independent bandits averaged [epochs]")
    p.add_argument("--plays", type=positive_int, default=plays, help="T, plays per epoch [plays]")
    p.add_argument("--arms", type=positive_int, default=10, help="A, arms per bandit [arms] (≥ 2)")
    p.add_argument("--window", type=positive_int, default=100,
                   help="final plays averaged for the table's %% optimal [plays]")
    p.add_argument("--tolerance", type=positive_float, default=3.0,
                   help="allowed |ours − thesis| [percentage points]")
    add_executor_options(p)


def register_compare(sub: argparse._SubParsersAction) -> None:
    """Add ``steer bandit compare``."""
    p = subcommand(sub, "compare", "Table 2.7.1 / Figure 2.7.1: the selection rules side by side",
                   cmd_compare,
                   description="Run each selection rule on X fresh 10-armed bandits (Q*(a) ~ N(0,1), "
                               "r ~ N(Q*(a),1)) for T plays, all epochs in lockstep; write a PNG of "
                               "% optimal action against plays and the thesis-beside-ours table.")
    _size_options(p, 1000, 10000)
    p.add_argument("--rules", default=",".join(TABLE_271_RULES),
                   help=f"comma-separated rules, from: {', '.join(RULES)}")
    p.add_argument("--epsilon", type=unit_interval, default=0.1,
                   help="ε of egreedy and constant-alpha: probability of a uniform random arm [1]")
    p.add_argument("--alpha", type=unit_interval, default=0.1,
                   help="constant-alpha step size α of (2.7.2) [1]")
    p.add_argument("--tau", type=positive_float, default=0.1,
                   help="softmax temperature τ of (2.3.3) [reward]")
    p.add_argument("--pursuit-beta", type=unit_interval, default=0.01,
                   help="pursuit step β of (2.4.2): share of π moved to the greedy arm per play [1]")
    p.add_argument("--rc-alpha", type=half_open_unit, default=0.2,
                   help="reinforcement comparison reference-reward step α of (2.5.2) [1]")
    p.add_argument("--rc-beta", type=positive_float, default=0.01,
                   help="reinforcement comparison preference step β of (2.5.2) [1/reward]")
    p.add_argument("--rc-tau", type=positive_float, default=1.0,
                   help="reinforcement comparison softmax temperature (1: (2.5.1) as printed) [1]")
    p.add_argument("--ucb-c", type=positive_float, default=2.0,
                   help="UCB bound √(c ln t / k); c = 2 is UCB1 [reward²]")
    p.add_argument("--round-robin", type=nonnegative_int, default=0,
                   help="round-robin cycles (2.2.1) played before every rule [cycles of A plays]")
    add_run_options(p, "bandit-compare")


def _sweep_rows(s: Settings, rules: list[str], tau_rc: float | None, table: ComparisonTable,
                curves: dict[str, list[tuple[float, float, float]]], runner: Runner | None = None) -> None:
    """Run Appendix 0's cells for ``rules`` into ``table`` (``tau_rc``: RC's softmax temperature)."""
    points = [p for p in appendix0() if p.rule in rules and (tau_rc is None or p.rule == "rc")]
    runnable = [p for p in points if not (p.rule == "softmax" and p.params["tau"] <= 0)]
    tasks = [(p.rule, p.params if tau_rc is None else {**p.params, "tau": tau_rc}) for p in runnable]
    results = dict(zip(map(id, runnable), run_many(tasks, s, "bandit sweep", runner), strict=True))
    greedy = next((results[id(p)].final_percent() for p in runnable
                   if p.rule == "egreedy" and p.params["epsilon"] == 0), None)
    for p in points:
        thesis = p.thesis if s.plays == 1000 and s.arms == 10 else None
        if id(p) not in results:  # τ = 0
            limit = "" if greedy is None else f", ours {greedy:.1f} % (the ε = 0 row)"
            table.add(RULES[p.rule].title, "τ=0", thesis, "not run", s.tolerance,
                      note=f"τ = 0 is outside (2.3.3), which needs τ > 0; its limit τ → 0⁺ is greedy{limit}")
            continue
        result = results[id(p)]
        ours = result.final_percent()
        miss = tau_rc is None and p.rule == "rc" and thesis is not None and abs(ours - thesis) > s.tolerance
        parts = (f"±{result.final_stderr():.1f} SE", "thesis best (*)" if p.best else "",
                 RC_MISS if miss else "")
        table.add(RULES[p.rule].title, _params_text(result), thesis, ours, s.tolerance,
                  note="; ".join(x for x in parts if x))
        key, value = next(iter(p.params.items()))
        if p.rule != "rc" or p.params["beta"] == 0.01:
            label = RULES[p.rule].title + ("" if tau_rc is None else f" τ={tau_rc:g}")
            symbol = {"epsilon": "ε", "tau": "τ", "beta": "β", "alpha": "α", "c": "c"}[key]
            curves.setdefault(f"{label}|{symbol}", []).append((value, ours, p.thesis))


def sweep(s: Settings, out: Path, rules: list[str],
          runner: Runner | None = None) -> tuple[list[ComparisonTable], list[Path]]:
    """Appendix 0 for ``rules``: the table, RC read with τ = 0.1, and the parameter-study plot."""
    size = f"X = {s.epochs}, T = {s.plays}"
    main = ComparisonTable(f"Appendix 0: % optimal action over each rule's parameters ({size})", digits=1,
                           unit="%", columns=("rule", "parameters"))
    curves: dict[str, list[tuple[float, float, float]]] = {}
    _sweep_rows(s, rules, None, main, curves, runner)
    tables = [main]
    if "rc" in rules:
        alt = ComparisonTable(f"Appendix 0, reinforcement comparison read as π = e^(p/τ), τ = 0.1 ({size})",
                              digits=1, unit="%", columns=("rule", "parameters"))
        _sweep_rows(s, ["rc"], 0.1, alt, curves, runner)
        alt.notes = ["Evidence for the RC note: the same rule with the temperature of (2.3.3) set to the "
                     "softmax rule's best τ = 0.1."]
        tables.append(alt)
    main.notes = [MEASURE_NOTE.format(window=min(s.window, s.plays)).split("; non-greedy")[0] + ".", "",
                  f"{size}, A = {s.arms}, seed {s.seed}.",
                  "", SINGLE_RUN_NOTE, "", UCB_NOTE, "", PURSUIT_NOTE, "", RC_NOTE]
    from sim.figures.bandit import parameter_study

    series = [(k.split("|")[0], k.split("|")[1], *map(list, zip(*v, strict=True))) for k, v in curves.items()]
    files = [common_write(tables, out / "table.md"),
             parameter_study(series, out / "parameter-study.png",
                             title=f"Appendix 0: parameter study, % optimal at T = {s.plays} "
                                   "(after S&B Fig. 2.6)")]
    return tables, files


def common_write(tables: list[ComparisonTable], path: Path) -> Path:
    """Write several tables into one Markdown file atomically."""
    from sim.atomic import write_text

    return write_text(path, "\n".join(t.markdown() for t in tables))


def cmd_sweep(args: argparse.Namespace) -> int:
    """Run ``steer bandit sweep``."""
    s = Settings(rules=[], epochs=args.epochs, plays=args.plays, arms=args.arms, window=args.window,
                 tolerance=args.tolerance, seed=args.seed)
    start = time.perf_counter()
    with command_runner(args, "bandit sweep") as runner:
        tables, files = sweep(s, Path(args.out), parse_rules(args.rules), runner)
    for t in tables:
        say(t.markdown())
    wrote([*files, Path(args.out) / "run.json"])
    say(f"took {time.perf_counter() - start:.1f} s")
    return 0


def register_sweep(sub: argparse._SubParsersAction) -> None:
    """Add ``steer bandit sweep``."""
    p = subcommand(sub, "sweep", "Appendix 0: each rule over the thesis's parameter values", cmd_sweep,
                   description="Run every cell of the thesis's Appendix 0 (X = 1000, T = 1000) and write the "
                               "thesis-beside-ours table and a parameter-study plot (after Sutton & Barto "
                               "Figure 2.6).")
    _size_options(p, 1000, 1000)
    p.add_argument("--rules", default=",".join(TABLE_271_RULES),
                   help=f"comma-separated rules to sweep, from: {', '.join(TABLE_271_RULES)}")
    add_run_options(p, "bandit-sweep")


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``steer bandit`` commands."""
    group = common.group(sub, "bandit", "the n-armed bandit workbench (thesis chapter 2)")
    register_compare(group)
    register_sweep(group)


# --- steer reproduce, steer bench, steer demo ------------------------------------------------------


def _repro_compare(ctx: RunContext) -> list[ComparisonTable]:
    s = Settings(rules=list(TABLE_271_RULES), epochs=200 if ctx.quick else 1000, seed=ctx.seed,
                 jobs=DEFAULT_JOBS)
    return [compare(s, ctx.out / "bandit-compare")[0]]


def _repro_sweep(ctx: RunContext) -> list[ComparisonTable]:
    s = Settings(rules=[], epochs=200 if ctx.quick else 1000, plays=1000, seed=ctx.seed, jobs=DEFAULT_JOBS)
    return sweep(s, ctx.out / "bandit-sweep", list(TABLE_271_RULES))[0]


def sutton_barto_check(epochs: int, seed: int) -> ComparisonTable:
    """Sutton & Barto's Figure 2.2 levels at X = 2000, T = 1000: ε = 0.1 78–82 %, greedy 33–40 %."""
    s = Settings(rules=["egreedy", "greedy"], epochs=epochs, plays=1000, seed=seed)
    table = ComparisonTable(f"Sutton & Barto Figure 2.2 levels (X = {epochs}, T = 1000)", digits=1, unit="%",
                            columns=("rule", "parameters"))
    levels = (("egreedy", {"epsilon": 0.1}, (78.0, 82.0)), ("greedy", {}, (33.0, 40.0)))
    for name, params, (low, high) in levels:
        result = run_rule(name, params, s)
        table.add(RULES[name].title, _params_text(result) or "ε=0", (low + high) / 2, result.final_percent(),
                  (high - low) / 2, note=f"range {low:g}–{high:g} % (the issue's reading of S&B Fig. 2.2); "
                                         f"±{result.final_stderr():.1f} SE")
    measure = MEASURE_NOTE.format(window=min(s.window, s.plays)).split("; non-greedy")[0]
    table.notes = [measure + "; the thesis column holds the range's middle and the tolerance its half-width."]
    return table


REPRODUCTIONS = [
    Reproduction("Table 2.7.1 and Figure 2.7.1: selection rules at their best parameters", _repro_compare,
                 207),
    Reproduction("Sutton & Barto Figure 2.2 check: ε-greedy and greedy at T = 1000",
                 lambda ctx: [sutton_barto_check(500 if ctx.quick else 2000, ctx.seed)], 201),
    Reproduction("Appendix 0: each rule over its parameter values at T = 1000", _repro_sweep, 1000),
]


def _best_time(func, repeats: int) -> float:  # noqa: ANN001
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times)


def _bench(quick: bool) -> list[BenchRow]:
    from learners.bandits.egreedy import EpsilonGreedy
    from learners.bandits.loop import epsilon_greedy_loop
    from learners.bandits.runner import random_floor

    x, t, sub = (2000, 200, 10) if quick else (2000, 1000, 100)
    floor = _best_time(lambda: random_floor(EpsilonGreedy(0.1), epochs=x, plays=t, seed=1), 3)
    vec = _best_time(lambda: run(EpsilonGreedy(0.1), epochs=x, plays=t, seed=1), 3)
    loop = _best_time(lambda: epsilon_greedy_loop(0.1, epochs=sub, plays=t, seed=1), 1) * x / sub
    rows = [BenchRow(f"bandit ε-greedy {x}×{t}, vectorised over epochs", vec, "s",
                     "drawing the same random numbers alone (floor)", floor, "ratio ≤ 3", vec <= 3 * floor),
            BenchRow(f"bandit ε-greedy {x}×{t}, per-epoch Python loop (timed on {sub} of {x} epochs, "
                     f"×{x // sub})", loop, "s", "vectorised", vec, "ratio ≥ 20", loop >= 20 * vec)]
    if not quick:
        floor_long = _best_time(lambda: random_floor(EpsilonGreedy(0.1), epochs=1000, plays=10000, seed=1), 1)
        vec_long = _best_time(lambda: run(EpsilonGreedy(0.1), epochs=1000, plays=10000, seed=1), 1)
        rows.append(BenchRow("bandit ε-greedy 1000×10000 (Table 2.7.1 size), vectorised", vec_long, "s",
                             "random-number floor", floor_long))
        with tempfile.TemporaryDirectory() as tmp:
            before = os.times()
            defaults = Settings(rules=list(TABLE_271_RULES), jobs=DEFAULT_JOBS)
            took = _best_time(lambda: compare(defaults, Path(tmp)), 1)
            after = os.times()
            cpu = sum(after[:4]) - sum(before[:4])  # this process and its workers
        rows.append(BenchRow(f"steer bandit compare, defaults (6 rules, 1000×10000, table + PNGs; "
                             f"CPU {cpu:.1f} s, {DEFAULT_JOBS} workers)", took, "s",
                             target="≤ 20 s wall", ok=took <= 20.0))
    return rows


BENCHMARKS = [Benchmark("bandit testbed (thesis 2.1)", _bench)]


def _demo(ctx: RunContext) -> list[Path]:
    s = Settings(rules=list(TABLE_271_RULES), epochs=100 if ctx.quick else 1000, seed=ctx.seed,
                 jobs=DEFAULT_JOBS)
    return compare(s, ctx.out / "bandit-compare")[1]


DEMO = [DemoStep(10, "bandit comparison (Table 2.7.1, Figure 2.7.1)", _demo)]
