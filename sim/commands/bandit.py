"""``steer bandit compare`` and ``steer bandit sweep``: the n-armed bandit workbench (thesis ch. 2).

``compare`` reproduces Table 2.7.1 and Figure 2.7.1 (each rule at its best parameters, T = 10000);
``sweep`` reproduces Appendix 0 (each rule over the thesis's parameter values, T = 1000). The runs
and reports live in :mod:`sim.bandit_reports`; this module parses options and registers.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from learners.bandits.catalog import RULES, TABLE_271_RULES, parse_rules
from sim.bandit_reports.compare import Settings, compare, sutton_barto_check
from sim.bandit_reports.sweep import sweep
from sim.commands import common
from sim.commands.common import (
    add_run_options,
    half_open_unit,
    nonnegative_int,
    number_in,
    positive_int,
    say,
    scale,
    subcommand,
    unit_interval,
    wrote,
)
from sim.commands.runs import add_executor_options, command_runner
from sim.registry import Benchmark, BenchRow, DemoStep, Reproduction, RunContext
from sim.report import ComparisonTable
from sim.tasks.executors import Processes
from sim.tasks.store import Runner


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
    p.add_argument("--tolerance", type=number_in(ge=0, le=100), default=3.0,
                   help="allowed |ours − thesis| [percentage points]")
    add_executor_options(p)


def register_compare(sub: argparse._SubParsersAction) -> None:
    """Add ``steer bandit compare``."""
    p = subcommand(sub, "compare", "Table 2.7.1 / Figure 2.7.1: the selection rules side by side",
                   cmd_compare,
                   description="Run each selection rule on X fresh A-armed bandits (--arms; the thesis's "
                               "A = 10; Q*(a) ~ N(0,1), "
                               "r ~ N(Q*(a),1)) for T plays, all epochs in lockstep; write a PNG of "
                               "% optimal action against plays and the thesis-beside-ours table.")
    _size_options(p, 1000, 10000)
    p.add_argument("--rules", default=",".join(TABLE_271_RULES),
                   help=f"comma-separated rules, from: {', '.join(RULES)}")
    p.add_argument("--epsilon", type=unit_interval, default=0.1,
                   help="ε of egreedy and constant-alpha: probability of a uniform random arm [1]")
    p.add_argument("--alpha", type=unit_interval, default=0.1,
                   help="constant-alpha step size α of (2.7.2) [1]")
    p.add_argument("--tau", type=scale, default=0.1,
                   help="softmax temperature τ of (2.3.3) [reward]")
    p.add_argument("--pursuit-beta", type=unit_interval, default=0.01,
                   help="pursuit step β of (2.4.2): share of π moved to the greedy arm per play [1]")
    p.add_argument("--rc-alpha", type=half_open_unit, default=0.2,
                   help="reinforcement comparison reference-reward step α of (2.5.2) [1]")
    p.add_argument("--rc-beta", type=scale, default=0.01,
                   help="reinforcement comparison preference step β of (2.5.2) [1/reward]")
    p.add_argument("--rc-tau", type=scale, default=1.0,
                   help="reinforcement comparison softmax temperature (1: (2.5.1) as printed) [1]")
    p.add_argument("--ucb-c", type=scale, default=2.0,
                   help="UCB bound √(c ln t / k); c = 2 is UCB1 [reward²]")
    p.add_argument("--round-robin", type=nonnegative_int, default=0,
                   help="round-robin cycles (2.2.1) played before every rule [cycles of A plays]")
    add_run_options(p, "bandit-compare")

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


def _local_runner() -> Runner:
    """Reproductions, benchmarks and the demo: local worker processes (they take no --executor)."""
    return Runner(Processes())


def _repro_compare(ctx: RunContext) -> list[ComparisonTable]:
    s = Settings(rules=list(TABLE_271_RULES), epochs=200 if ctx.quick else 1000, seed=ctx.seed)
    return [compare(s, ctx.out / "bandit-compare", _local_runner())[0]]


def _repro_sweep(ctx: RunContext) -> list[ComparisonTable]:
    s = Settings(rules=[], epochs=200 if ctx.quick else 1000, plays=1000, seed=ctx.seed)
    return sweep(s, ctx.out / "bandit-sweep", list(TABLE_271_RULES), _local_runner())[0]

REPRODUCTIONS = [
    Reproduction("Table 2.7.1 and Figure 2.7.1: selection rules at their best parameters", _repro_compare,
                 207),
    Reproduction("Sutton & Barto Figure 2.2 check: ε-greedy and greedy at T = 1000",
                 lambda ctx: [sutton_barto_check(500 if ctx.quick else 2000, ctx.seed)], 201),
    Reproduction("Appendix 0: each rule over its parameter values at T = 1000", _repro_sweep, 1000),
]


def _bench(quick: bool) -> list[BenchRow]:
    from sim.bandit_reports.bench import bandit_rows

    return bandit_rows(quick)


BENCHMARKS = [Benchmark("bandit testbed (thesis 2.1)", _bench)]


def _demo(ctx: RunContext) -> list[Path]:
    s = Settings(rules=list(TABLE_271_RULES), epochs=100 if ctx.quick else 1000, seed=ctx.seed)
    return compare(s, ctx.out / "bandit-compare", _local_runner())[1]


DEMO = [DemoStep(10, "bandit comparison (Table 2.7.1, Figure 2.7.1)", _demo)]
