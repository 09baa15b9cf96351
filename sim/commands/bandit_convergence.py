"""``steer bandit pmsmmpm|stop|trace|kpath``: the convergence statistics of thesis 2.8–2.20.

Each command prints thesis beside ours (the shared report form), writes the Markdown table and
PNG figures under ``--out``. The reports live in :mod:`sim.bandit_reports`; this module parses
options and registers. Heavy imports (scipy, matplotlib) happen inside functions.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from learners.errors import InputError
from sim.bandit_reports.kpath import contour_2_19_1, epochs_table, fig_2_20_report, kstar_table, path_table
from sim.bandit_reports.pmsmmpm import pmsmmpm_table, sharma_table, table_2_11_1, trace_report
from sim.bandit_reports.stop_tables import stop_report
from sim.bandit_reports.stopping import custom_stop
from sim.commands import common
from sim.commands.runs import add_executor_options, command_runner
from sim.registry import Benchmark, BenchRow, DemoStep, Reproduction, RunContext
from sim.report import ComparisonTable

MEAN = common.number_in(ge=-1e6, le=1e6)  # an action's mean reward [reward units]
DELTA = common.number_in(ge=1e-15, lt=1)  # δ: 1 − δ must differ from 1 (convergence.sampling.check_delta)

if TYPE_CHECKING:
    from learners.convergence.lockstep import BanditSetting


def _setting(args: argparse.Namespace) -> BanditSetting:
    from learners.convergence.lockstep import BanditSetting

    return BanditSetting.of(args.means, args.sds)


def cmd_pmsmmpm(args: argparse.Namespace) -> int:
    """PMSMMPM and P21 for given means (or Table 2.11.1)."""
    from sim.figures import convergence as figs

    out = Path(args.out)
    if args.table_2_11_1:
        table = table_2_11_1()
        common.say(table.markdown())
        common.wrote([table.write(out / "table_2_11_1.md"),
                      figs.components([4, 3, 3], [1, 1, 1], out / "fig_2_11_1_2.png")])
        return 0
    setting = _setting(args)
    table = pmsmmpm_table(setting.means, setting.sds)
    common.say(table.markdown())
    m, s = list(setting.means), list(setting.sds)
    common.wrote([table.write(out / "pmsmmpm.md"), figs.components(m, s, out / "fig_2_11_1_2.png")])
    return 0


def cmd_stop(args: argparse.Namespace) -> int:
    """Reproduce Tables 2.15.1–2.17.3 and Figure 2.15.1."""
    out = Path(args.out)
    if args.means is None and args.sds is not None:
        raise InputError("--sds: only with --means (the thesis tables use their own variances)")
    if args.means is not None and args.table != "all":
        raise InputError("--table: not with --means (--means replaces the thesis tables)")
    with command_runner(args, "bandit stop") as runner:
        if args.means is not None:
            tables = [custom_stop(args.means, args.sds, args.rr, args.epochs, args.seed, args.delta,
                                  args.horizon, args.min_samples, runner)]
            paths = list[Path]()
        else:
            keys = None if args.table == "all" else (args.table,)
            tables, paths = stop_report(args.seed, out, args.epochs, args.delta, args.horizon,
                                        args.min_samples, keys, args.rr, runner)
        files = []
        for i, table in enumerate(tables):
            common.say(table.markdown())
            files.append(table.write(out / f"stop_{i + 1}.md"))
    common.wrote(files + paths + [out / "run.json"])
    return 0


def cmd_trace(args: argparse.Namespace) -> int:
    """Draw Figures 2.14.1 and 2.14.2."""
    out = Path(args.out)
    table, paths = trace_report(_setting(args), args.seed, out, args.rr, args.delta, args.horizon)
    common.say(table.markdown())
    common.wrote([table.write(out / "trace.md"), *paths])
    return 0


def cmd_kpath(args: argparse.Namespace) -> int:
    """Figures 2.19.1, 2.20.1, 2.20.2 and (with --epochs) the many-epoch statistics."""
    from sim import atomic

    out = Path(args.out)
    setting = _setting(args)
    _check_kpath(args, len(setting.means))
    with command_runner(args, "bandit kpath") as runner:
        tables = [kstar_table(args.delta)]
        paths = [contour_2_19_1(tuple(args.contour_variances), args.contour_dq, args.delta, out)]
        table, more = path_table(setting, args.seed, args.rr, args.eta, args.delta, args.horizon, out)
        tables.append(table)
        paths += more
        texts = [t.markdown() for t in tables]
        if args.epochs:
            grid, verdicts, path = epochs_table(setting, args.seed, args.rr, args.etas, args.epochs,
                                                args.delta, args.stat_horizon, args.variances, out, runner)
            texts += [grid, verdicts.markdown()]
            paths.append(path)
        for text in texts:
            common.say(text)
        paths.insert(0, atomic.write_text(out / "kpath.md", "\n".join(texts)))
    common.wrote([*paths, out / "run.json"])
    return 0


def _check_kpath(args: argparse.Namespace, n_actions: int) -> None:
    """Every kpath option before anything is written (a late error left some figures behind)."""
    from learners.convergence.kpath import check_eta_options
    from learners.convergence.lockstep import check_epochs
    from learners.convergence.sampling import optimal_sample

    v1, v2 = args.contour_variances
    optimal_sample(args.contour_dq, v1, v2, args.delta)
    for eta in (0, args.eta):
        check_eta_options(eta, args.rr, args.delta, args.horizon, n_actions)
    if args.epochs:
        check_epochs(args.epochs)
        for eta in (0, *args.etas):
            check_eta_options(eta, args.rr, args.delta, args.stat_horizon, n_actions, "--stat-horizon")


# ---------------------------------------------------------------- registration


def _means_options(p: argparse.ArgumentParser, means: list[float], sds: list[float], what: str) -> None:
    p.add_argument("--means", nargs="+", type=MEAN, default=means,
                   help=f"{what} means, one per action [reward units]")
    p.add_argument("--sds", nargs="+", type=common.scale, default=sds,
                   help="standard deviations, one per action, > 0 [reward units]"
                   + (" (of the sample means)" if what == "sample" else " (of one reward, √V)"))


def _play_options(p: argparse.ArgumentParser, rr: int, horizon: int) -> None:
    p.add_argument("--rr", type=common.positive_int, default=rr,
                   help="round robin cycles before UCB [cycles]")
    p.add_argument("--delta", type=DELTA, default=0.05,
                   help="δ: stop when the probability exceeds 1 − δ [probability]")
    p.add_argument("--horizon", type=common.positive_int, default=horizon,
                   help="T, most plays per epoch [plays]")


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``steer bandit pmsmmpm|stop|trace|kpath``."""
    g = common.group(sub, "bandit", "the n-armed bandit workbench (thesis chapter 2)")
    p = common.subcommand(g, "pmsmmpm", "PMSMMPM (2.9.5) and P21 (2.10.2); Table 2.11.1", cmd_pmsmmpm)
    _means_options(p, [4.0, 3.0, 3.0], [1.0, 1.0, 1.0], "sample")
    p.add_argument("--table-2-11-1", action="store_true", help="reproduce Table 2.11.1 instead")
    common.add_run_options(p, "bandit-pmsmmpm", locked=False)
    _register_stop(g)
    p = common.subcommand(g, "trace", "PMSMMPM and |ΔQ*| on one epoch: Figures 2.14.1–2.14.2", cmd_trace)
    _means_options(p, [4.0, 3.0, 2.0], [1.0, 1.0, 1.0], "population")
    _play_options(p, 6, 200)
    common.add_run_options(p, "bandit-trace", locked=False)
    _register_kpath(g)


def _register_stop(g: argparse._SubParsersAction) -> None:
    p = common.subcommand(g, "stop", "PMSMMPM stopping rule: Tables 2.15.1–2.17.3, Figure 2.15.1", cmd_stop)
    p.add_argument("--table", choices=["all", "2.15.1", "2.16.1", "2.17.1", "2.17.2", "2.17.3"],
                   default="all", help="which thesis table")
    p.add_argument("--epochs", type=common.positive_int, default=500,
                   help="X, epochs per row (Table 2.15.1 scales its X = 100..500 by X/500) [epochs]")
    p.add_argument("--min-samples", type=common.positive_int, default=2,
                   help="2.13 safeguard: plays of every action before a stop may fire [plays]")
    p.add_argument("--rr", type=common.positive_int, default=None,
                   help="round robin cycles before UCB, for every row but Table 2.16.1's (default: the "
                   "thesis's RR; 5 for --means) [cycles]")
    p.add_argument("--means", nargs="+", type=MEAN, default=None,
                   help="instead of the thesis tables, one setting of your own: population means "
                   "[reward units]")
    p.add_argument("--sds", nargs="+", type=common.scale, default=None,
                   help="with --means: reward standard deviations √V, > 0 (default all 1) [reward units]")
    p.add_argument("--delta", type=DELTA, default=0.05,
                   help="δ: stop when PMSMMPM exceeds 1 − δ [probability]")
    p.add_argument("--horizon", type=common.positive_int, default=2000,
                   help="T, most plays per epoch [plays]")
    common.add_run_options(p, "bandit-stop")
    add_executor_options(p)


def _register_kpath(g: argparse._SubParsersAction) -> None:
    p = common.subcommand(g, "kpath", "k* and the k paths of UCB and η-UCB: Figures 2.19.1, 2.20.1–2.20.2",
                          cmd_kpath)
    _means_options(p, [1.0, 0.7], [1.0, 1.0], "population")
    _play_options(p, 2, 1000)
    p.add_argument("--eta", type=common.positive_int, default=4, help="η of the η-UCB path [plays]")
    p.add_argument("--epochs", type=common.nonnegative_int, default=0,
                   help="also run this many epochs per rule for plays-to-P21 statistics (0: off) [epochs]")
    p.add_argument("--etas", nargs="+", type=common.positive_int, default=[2, 4, 8],
                   help="η values compared with UCB in the --epochs statistics [plays]")
    p.add_argument("--variances", choices=["sample", "population"], default="sample",
                   help="variances in the gradient rule of the statistics: 2.20.4 or 2.20.3")
    p.add_argument("--stat-horizon", type=common.positive_int, default=10000,
                   help="T for the --epochs statistics [plays]")
    p.add_argument("--contour-variances", nargs=2, type=common.scale, default=[1.0, 4.0],
                   help="V(1) V(2) of Figure 2.19.1 [reward units²]")
    p.add_argument("--contour-dq", type=common.scale, default=1.0,
                   help="ΔQ of Figure 2.19.1 [reward units]")
    common.add_run_options(p, "bandit-kpath")
    add_executor_options(p)


# ---------------------------------------------------------------- reproduce, bench, demo


def _rep_2_11(ctx: RunContext) -> list[ComparisonTable]:
    from sim.figures import convergence as figs

    figs.components([4, 3, 3], [1, 1, 1], ctx.out / "bandit" / "fig_2_11_1_2.png")
    return [table_2_11_1()]


def _rep_2_14(ctx: RunContext) -> list[ComparisonTable]:
    from learners.convergence.lockstep import BanditSetting

    setting = BanditSetting.of((4, 3, 2), (1, 1, 1))
    table, _ = trace_report(setting, ctx.seed, ctx.out / "bandit", 6, 0.05, 200)
    return [table]


def _rep_2_15(ctx: RunContext) -> list[ComparisonTable]:
    return stop_report(ctx.seed, ctx.out / "bandit", 100 if ctx.quick else 500)[0]


def _rep_2_19(ctx: RunContext) -> list[ComparisonTable]:
    contour_2_19_1((1.0, 4.0), 1.0, 0.05, ctx.out / "bandit")
    return [kstar_table(0.05)]


REPRODUCTIONS = [
    Reproduction("Table 2.11.1 PMSMMPM with a third action", _rep_2_11, 211),
    Reproduction("Figures 2.14.1-2.14.2 PMSMMPM trace", _rep_2_14, 214),
    Reproduction("Tables 2.15.1-2.17.3 and Figure 2.15.1 stopping rule", _rep_2_15, 215),
    Reproduction("Figure 2.19.1 optimal sample k*", _rep_2_19, 219),
    Reproduction("Figures 2.20.1-2.20.2 eta-UCB k paths",
                 lambda ctx: fig_2_20_report(ctx.seed, 100 if ctx.quick else 1000, ctx.out / "bandit"), 220),
    Reproduction("Appendix 1 Sharma variance bound",
                 lambda ctx: [sharma_table(ctx.seed, 200 if ctx.quick else 1000, ctx.out / "bandit")], 2195),
]


def _bench(quick: bool) -> list[BenchRow]:
    from sim.bandit_reports.bench import convergence_rows

    return convergence_rows(quick)


BENCHMARKS = [Benchmark("convergence statistics (2.10, 2.9.5)", _bench)]


def _demo(ctx: RunContext) -> list[Path]:
    from learners.convergence.lockstep import BanditSetting

    out = ctx.out / "bandit"
    table = table_2_11_1()  # the tables go to files and the demo's page, not the console
    trace, paths = trace_report(BanditSetting.of((4, 3.5, 2), (1, 1, 1)), ctx.seed, out, 5, 0.05, 200)
    return [table.write(out / "table_2_11_1.md"), *paths]


DEMO = [DemoStep(20, "Bandit convergence: Table 2.11.1 and a PMSMMPM trace (Figures 2.14.1-2.14.2)", _demo)]
