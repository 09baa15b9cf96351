"""``steer policy`` (policy files) and ``steer tabular`` (self-transition tables), reproductions, benchmarks.

- ``steer policy show FILE``: a policy file's greedy action per state, in words.
- ``steer policy decide FILE VALUE...``: the action the dependency-free runner takes.
- ``steer policy export FILE --lang c|cs|gd|js -o OUT``: a runner in a game's language, in a folder.
- ``steer tabular self-transition``: P[S' = S | S, Δα] (5.4.7) for an aggregation.

Reproductions: Tables 5.4.1 and 5.5.3 (5.4.7). Benchmarks: the runner's decision and the
learner's share of a step against bare dictionary operations measured in the same run.
"""

from __future__ import annotations

import argparse
import shlex
import time
from pathlib import Path

from learners.runners import LANGUAGES
from learners.runners.quoting import visible
from sim.commands import common
from sim.registry import Benchmark, BenchRow, Reproduction, RunContext, best_time
from sim.report import ComparisonTable, markdown_grid

# Table 5.4.1: W = 0.5, Nd = 3, V = 1, Nv = 5, Δt = 0.1; rows V_i, columns Δα = -30, -10, 10, 30.
TABLE_5_4_1 = [[0.2264, 0.4221, 0.4221, 0.2264], [0.0, 0.4600, 0.4600, 0.0], [0.0, 0.4986, 0.4986, 0.0],
               [0.0, 0.4600, 0.4600, 0.0], [0.2264, 0.4221, 0.4221, 0.2264]]
# Table 5.5.3: W = 0.5, Nd = 5, V = 1, Nv = 5, Δt = 0.1; printed header Δα = -10, 0, 10.
TABLE_5_5_3 = [[0.1247, 0.2000, 0.1247], [0.1263, 0.6000, 0.1263], [0.1066, 0.8000, 0.1066],
               [0.1263, 0.6000, 0.1263], [0.1247, 0.2000, 0.1247]]


def cmd_show(args: argparse.Namespace) -> int:
    """Print a policy file's greedy and expected action per state."""
    from learners.policy import Policy

    pol = Policy.load(args.file)
    actions = f"{pol.actions.name} [{pol.actions.unit}]: {list(pol.actions.values)}"
    common.say(visible(f"{args.file}: {pol.grid.n_states} states × {len(pol.actions)} actions ({actions}); "
                       f"meta {pol.meta}"))
    for s in range(pol.grid.n_states):
        tied = int((pol.stochastic(s) > 0).sum())
        visits = int(pol.counts[s].sum())
        common.say(visible(f"{s:4d}  {pol.grid.describe(s)}  →  {pol.actions.label(pol.greedy(s))}"
                           f"  (expected {pol.expected_action(s):+.3g}, ties {tied}, visits {visits})"))
    return 0


def cmd_decide(args: argparse.Namespace) -> int:
    """Print the runner's action for raw state variables."""
    from learners.errors import InputError
    from learners.policy import Policy
    from learners.policy_runner import PolicyRunner

    pol = Policy.load(args.file)  # full validation with one-line errors
    if len(args.values) != len(pol.grid.axes):
        raise InputError(visible(f"VALUE: the policy has {len(pol.grid.axes)} state variables "
                                 f"({', '.join(a.name for a in pol.grid.axes)}), got {len(args.values)}"))
    runner = PolicyRunner(args.file, expected=args.expected)
    s = runner.state(args.values)
    common.say(visible(f"{pol.grid.describe(s)} → {runner.decide(args.values):+g} {pol.actions.unit}"))
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    """Write a policy runner in C, C#, GDScript or JavaScript, with the policy and ``run``, into a folder."""
    from learners.runners.export import export

    out = args.out if args.out is not None else common.MEDIA / f"policy-export-{args.lang}"
    common.wrote(export(args.file, args.lang, out))
    run, states = (shlex.quote(visible(str(out / name))) for name in ("run", "states.txt"))
    common.say(f"try: {run} < {states}   (one state per line, one action per line out)")
    return 0


def cmd_self_transition(args: argparse.Namespace) -> int:
    """Print (5.4.7) for the given aggregation."""
    from learners.self_transition import table, velocity_edges

    cells = table(args.dt, args.speed, args.width, args.nd, args.nv, args.delta_alpha, args.model)
    v = velocity_edges(args.speed, args.nv)
    rows = [f"V{j + 1} [{v[j]:+.2f}, {v[j + 1]:+.2f})" for j in range(args.nv)]
    text = markdown_grid(f"P[S' = S | S, Δα] (5.4.7), Δt = {args.dt} s, W = {args.width} m, Nd = {args.nd}, "
                         f"V = {args.speed} m/s, Nv = {args.nv}, model {args.model}", rows,
                         [f"Δα = {a:g}°" for a in args.delta_alpha],
                         [[f"{x:.4f}" for x in row] for row in cells], "v cell")
    common.say(text)
    return 0


# (5.4.5)-(5.4.6) overflow or divide by zero for extreme scales (e.g. V = 1e308): keep them physical
_scale = common.scale
_cells = common.int_in(1, 10_000)


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``steer policy show|decide|export`` and ``steer tabular self-transition``."""
    g = common.group(sub, "policy", "learnt policy files (versioned JSON)")
    p = common.subcommand(g, "show", "print a policy file's action per state", cmd_show)
    p.add_argument("file", type=common.input_file("policy"), help="policy JSON written by a learning run")
    p = common.subcommand(g, "decide", "the action the dependency-free runner takes for raw state "
                          "variables", cmd_decide)
    p.add_argument("file", type=common.input_file("policy"), help="policy JSON written by a learning run")
    p.add_argument("values", type=common.number_in(ge=-1e9, le=1e9), nargs="+",
                   help="raw state variables in the policy's display units, in grid order")
    p.add_argument("--expected", action="store_true",
                   help="return Σ π*(s, a)·value(a) instead of the greedy action value")
    p = common.subcommand(g, "export", "write the policy runner in a game's language, with the policy and an "
                          "executable run script, into a folder", cmd_export)
    p.add_argument("file", type=common.input_file("policy"), help="policy JSON written by a learning run")
    p.add_argument("--lang", required=True, choices=sorted(LANGUAGES),
                   help="C (C99), C# (Unity, Godot 4 .NET), GDScript (Godot 3) or JavaScript (ES module)")
    p.add_argument("-o", "--out", type=common.out_folder, default=None,
                   help="a new or empty folder to write (default: media/policy-export-LANG)")
    g = common.group(sub, "tabular", "tabular learner tools (thesis 3–5)")
    p = common.subcommand(g, "self-transition", "P[S' = S | S, Δα] of the racing aggregation (5.4.7)",
                          cmd_self_transition)
    p.add_argument("--dt", type=_scale, default=0.1, help="decision step Δt, in [1e-6, 1e6] [s]")
    p.add_argument("--speed", type=_scale, default=1.0, help="car speed V, in [1e-6, 1e6] [m/s]")
    p.add_argument("--width", type=_scale, default=0.5, help="track width W, in [1e-6, 1e6] [m]")
    p.add_argument("--nd", type=_cells, default=3, help="cells of d across the track Nd, 1 to 10000 [cells]")
    p.add_argument("--nv", type=_cells, default=5, help="cells of v over [-V, V] Nv, 1 to 10000 [cells]")
    p.add_argument("--delta-alpha", type=common.number_in(ge=-180, le=180), nargs="+",
                   default=[-30.0, -10.0, 10.0, 30.0], help="heading changes Δα per step, in [-180, 180] [°]")
    p.add_argument("--model", choices=("thesis", "exact"), default="thesis",
                   help="(5.4.5) as printed, or the exact mean over the cell (differs where v straddles 0)")


def _table_rows(title: str, thesis: list[list[float]], ours, alphas: list[float],  # noqa: ANN001
                header: list[float] | None = None) -> ComparisonTable:
    table = ComparisonTable(title, digits=4, columns=("cell", "Δα"))
    for j, row in enumerate(thesis):
        for k, value in enumerate(row):
            shown = header[k] if header else alphas[k]
            params = f"{alphas[k]:+g}°" + (f" (printed {shown:+g}°)" if shown != alphas[k] else "")
            table.add(f"V{j + 1}", params, value, float(round(ours[j, k], 4)), tolerance=0.0)
    return table


def _rep_5_4_1(ctx: RunContext) -> list[ComparisonTable]:
    from learners.self_transition import table

    alphas = [-30.0, -10.0, 10.0, 30.0]
    ours = table(0.1, 1.0, 0.5, 3, 5, alphas)
    exact = table(0.1, 1.0, 0.5, 3, 5, alphas, "exact")
    t = _table_rows("Table 5.4.1: P[Si' = Si | Si, Δα] (5.4.7), Δt = 0.1, W = 0.5, Nd = 3, V = 1, Nv = 5",
                    TABLE_5_4_1, ours, alphas)
    t.notes.append("(5.4.5) as printed, 0.5·Δt·(|Vval(j)| + |Vval(j+1)|)/(W/Nd), reproduces every cell. "
                   "For V3 (v ∈ [-0.2, 0.2)) the exact mean leaving probability over the cell is half "
                   f"the printed one: the Δα = ±10° cell becomes {exact[2, 1]:.4f} instead of 0.4986.")
    return [t]


def _rep_5_5_3(ctx: RunContext) -> list[ComparisonTable]:
    from learners.self_transition import implied_delta_alpha, table

    alphas = [-20.0, 0.0, 20.0]
    ours = table(0.1, 1.0, 0.5, 5, 5, alphas)
    printed = table(0.1, 1.0, 0.5, 5, 5, [-10.0, 0.0, 10.0])
    implied = [implied_delta_alpha(TABLE_5_5_3[j][0], 0.1, 1.0, 0.5, 5, 5, j) for j in range(3)]
    t = _table_rows("Table 5.5.3: P[Si' = Si | Si, Δα] (5.4.7), Δt = 0.1, W = 0.5, Nd = 5, V = 1, Nv = 5",
                    TABLE_5_5_3, ours, alphas, header=[-10.0, 0.0, 10.0])
    t.notes.append("The header prints Δα = ±10°, but the values follow from Δα = ±20°: inverting (5.4.6) on "
                   f"the printed V1–V3 cells gives |Δα| = {', '.join(f'{a:.2f}' for a in implied)}°. "
                   f"With ±10° the V1 cell would be {printed[0, 0]:.4f} and V3 {printed[2, 0]:.4f}.")
    return [t]


REPRODUCTIONS = [
    Reproduction("Table 5.4.1 self-transition probability", _rep_5_4_1, 504),
    Reproduction("Table 5.5.3 self-transition probability, coarse aggregation", _rep_5_5_3, 505),
]


def _per_call(loop, n: int, repeats: int) -> float:  # noqa: ANN001
    """Best of ``repeats`` runs of ``loop()`` (which does ``n`` operations), in CPU µs per operation.

    CPU time of this process (``time.process_time``), so other jobs sharing the cores do not
    inflate the figure; the in-run baseline is measured the same way.
    """
    return best_time(loop, repeats, time.process_time) / n * 1e6


def _workload(n: int):  # noqa: ANN202
    """A 10 × 10 (d, v) grid, 4 actions, and n raw float64 observations as an env returns them."""
    import numpy as np

    from learners.aggregation import Axis, Grid

    grid = Grid([Axis("d", "m", tuple(np.linspace(0.0, 0.5, 11).tolist())),
                 Axis("v", "m/s", tuple(np.linspace(-1.0, 1.0, 11).tolist()))])
    rng = np.random.default_rng(0)
    raw = np.column_stack([rng.uniform(0.0, 0.5, n), rng.uniform(-1.0, 1.0, n)])
    obs = [row.copy() for row in raw]
    rewards = rng.choice([0.0, 0.0, 0.0, -1.0], n).tolist()
    return grid, obs, rewards, rng


def _learner_loop(grid, obs, rewards, rng, rule: str):  # noqa: ANN001, ANN202
    from learners.sarsa import SarsaAgent
    from learners.selection import make_rule

    def loop() -> None:
        agent = SarsaAgent(grid.n_states, 4, rule=make_rule(rule))
        index, select, update = grid.index, agent.select_action, agent.update
        s = index(obs[0])
        a = select(s, rng)
        for i in range(1, len(obs)):
            s2 = index(obs[i])
            a2 = select(s2, rng)
            update(s, a, rewards[i], s2, a2, False)
            s, a = s2, a2
    return loop


def _empty_loop(obs, rewards):  # noqa: ANN001, ANN202
    """The learner loop's shape with no learner: reading the observation and reward, the swap."""
    def loop() -> None:
        pair = None
        for i in range(1, len(obs)):
            s2, a2 = obs[i], rewards[i]
            pair = s2, a2
        del pair
    return loop


def _floor_loop(grid, obs, rewards):  # noqa: ANN001, ANN202
    """The same loop shape with a bare dictionary update per step (precomputed states and actions)."""
    states = [grid.index(o) for o in obs]
    actions = [i & 3 for i in range(len(obs))]

    def loop() -> None:
        table: dict[tuple[int, int], float] = {}
        get = table.get
        for i in range(1, len(states)):
            key = (states[i], actions[i])
            table[key] = get(key, 0.0) + rewards[i]
    return loop


def _bench(quick: bool) -> list[BenchRow]:
    import tempfile

    import numpy as np

    from learners.aggregation import ActionSet
    from learners.policy import Policy
    from learners.policy_runner import PolicyRunner

    n, repeats = (20_000, 3) if quick else (100_000, 5)
    grid, obs, rewards, rng = _workload(n)
    empty = _per_call(_empty_loop(obs, rewards), n, repeats)
    floor = _per_call(_floor_loop(grid, obs, rewards), n, repeats) - empty
    rows = [BenchRow("loop overhead per step (read observation and reward), subtracted below", empty,
                     "µs/step", target="informational")]
    for rule in ("egreedy", "ucb"):
        value = _per_call(_learner_loop(grid, obs, rewards, rng, rule), n, repeats) - empty
        target = rule == "egreedy"
        rows.append(BenchRow(f"learner share of a step, {rule}, 100 × 4 table (aggregate + select + update)",
                             value, "µs/step", "bare dict update per step", floor,
                             "< 3 µs/step" if target else "informational", value < 3.0 if target else None))
    q = np.random.default_rng(1).normal(size=(grid.n_states, 4))
    with tempfile.TemporaryDirectory() as tmp:
        path = Policy(grid, ActionSet("Δα", "°", (-21.0, -7.0, 7.0, 21.0)), q,
                      np.ones(q.shape, dtype=np.int64)).save(Path(tmp) / "policy.json")
        runner = PolicyRunner(path)
    values = [o.tolist() for o in obs]
    decide = runner.decide
    table = {i: 0.0 for i in range(grid.n_states)}
    keys = [i % grid.n_states for i in range(n)]
    t_run = _per_call(lambda: [decide(v) for v in values], n, repeats)
    t_dict = _per_call(lambda: [table[k] for k in keys], n, repeats)
    rows.append(BenchRow("policy runner decide (stdlib only, 2 variables)", t_run, "µs/call",
                         "bare dict lookup per call", t_dict, "< 2 µs/call", t_run < 2.0))
    return rows


BENCHMARKS = [Benchmark("tabular learner and policy runner (4.2, 5.6)", _bench)]
