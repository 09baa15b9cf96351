"""``steer bench``: every benchmark row the command modules register, as ratios."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from learners.errors import InputError
from sim import atomic
from sim.commands import command_modules
from sim.commands.common import MEDIA, say, subcommand
from sim.registry import Benchmark, BenchRow
from sim.report import table_lines


def all_benchmarks() -> list[Benchmark]:
    """Benchmarks of every command module, in module order."""
    return [b for m in command_modules() for b in getattr(m, "BENCHMARKS", [])]


def _num(value: float) -> str:
    if math.isnan(value):
        return "—"
    return f"{value:.3g}"


def bench_markdown(rows: list[BenchRow]) -> str:
    """Rows as a Markdown table."""
    verdict = {True: "yes", False: "**no**", None: "—"}
    head = ["benchmark", "measured", "unit", "baseline", "baseline value", "ratio", "target", "met"]
    cells = [[r.name, _num(r.value), r.unit, r.baseline or "—", _num(r.baseline_value), _num(r.ratio),
              r.target or "—", verdict[r.ok]] for r in rows]
    return "\n".join(table_lines(head, cells)) + "\n"


def run(args: argparse.Namespace) -> int:
    """Run the selected benchmarks, print and save the table."""
    rows: list[BenchRow] = []
    blocker = atomic.file_in_the_way(args.out)
    if blocker is not None:  # refuse before minutes of measuring, not after
        raise InputError(f"--out {args.out}: {blocker} is a file, not a folder")
    benches = [b for b in all_benchmarks() if not args.only or args.only in b.name]
    if not benches:  # an empty table must not replace the last BENCH.md
        names = "; ".join(b.name for b in all_benchmarks())
        raise InputError(f"--only {args.only!r}: no benchmark name contains it (names: {names})")
    for bench in benches:
        say(f"… {bench.name}")
        rows.extend(bench.run(args.quick))
    text = "## steer bench\n\n" + bench_markdown(rows)
    say(text)
    path = atomic.write_text(Path(args.out) / "BENCH.md", text)
    say(f"wrote {path}")
    return 1 if any(r.ok is False for r in rows) else 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``steer bench``."""
    p = subcommand(sub, "bench", "measure speed as ratios against in-process baselines", run,
                   description="Run every registered benchmark. Each row is measured against a "
                               "baseline run in the same process; the ratio is what counts. "
                               "Exit status 1 if a target is missed.")
    p.add_argument("--only", default="", help="run only benchmarks whose name contains this")
    p.add_argument("--quick", action="store_true", help="smaller workloads (for a smoke test)")
    p.add_argument("--out", type=Path, default=MEDIA / "bench", help="folder for BENCH.md")
