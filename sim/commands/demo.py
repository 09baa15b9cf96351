"""``steer demo``: the main job — run what exists with shipped defaults, write media/."""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path

from sim.commands import command_modules
from sim.commands.common import MEDIA, add_run_options, say, subcommand
from sim.registry import DemoStep, RunContext
from sim.tasks.progress import bar


def all_steps() -> list[DemoStep]:
    """Demo steps of every command module, in their order."""
    return sorted((s for m in command_modules() for s in getattr(m, "DEMO", [])),
                  key=lambda s: (s.order, s.title))


def run(args: argparse.Namespace) -> int:
    """Run every demo step with a progress bar, then summarise what was written where."""
    from learners.atomic import watching
    from sim.tasks.progress import path_text
    from sim.tasks.run_files import Recorder

    ctx = RunContext(seed=args.seed, out=Path(args.out), quick=not args.full)
    steps = all_steps()
    written: list[tuple[str, list[Path], float]] = []
    progress = bar(len(steps), "steer demo")
    recorder = Recorder()  # every file the steps write: the only files the pages read
    with watching(recorder):
        for step in steps:
            progress.set_description(step.title)
            start = time.perf_counter()
            files = step.run(replace(ctx, written=tuple(f for _, done, _ in written for f in done)))
            written.append((step.title, files, time.perf_counter() - start))
            progress.update(1)
    progress.close()
    runs = run_folders(ctx.out, [(title, files) for title, files, _ in written])
    from sim.pages import verdict_line, write_demo_index

    index, headlines = write_demo_index(ctx.out, runs, files={f: recorder.under(f) for _, f in runs})
    say(f"\nsteer demo: what was learnt. Open {path_text(index)} in a browser: every run with its films, "
        f"tables, figures and a glossary.")
    learnt = [(t, f, h, verdict_line(f)) for (t, f), h in zip(runs, headlines, strict=True)]
    for title, folder, figures, verdict in sorted(learnt, key=lambda r: (not r[3], not r[2])):  # judged first
        say(f"\n{title}")
        if verdict:
            say(f"  {verdict}")
        for label, value in figures.items():
            say(f"  {label}: {value}")
        if (folder / "index.html").is_file():
            say(f"  page: {path_text(folder / 'index.html')}")
    say("\nfiles written:")
    for title, files, seconds in written:
        say(f"\n{title} ({seconds:.1f} s)")
        for f in files:
            say(f"  {path_text(f)}")
    return 0


def run_folders(out: Path, steps: list[tuple[str, list[Path]]]) -> list[tuple[str, Path]]:
    """(title, folder) per run folder the steps wrote into (the first folder under ``out``), in order.

    A folder two steps wrote into gets both titles.
    """
    titles: dict[Path, list[str]] = {}
    for title, files in steps:
        for f in files:
            try:
                parts = Path(f).resolve().relative_to(out.resolve()).parts
            except ValueError:
                continue
            folder = out / parts[0] if len(parts) > 1 else out
            if folder != out and title not in titles.setdefault(folder, []):
                titles[folder].append(title)
    return [(" + ".join(t), folder) for folder, t in titles.items()]


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``steer demo``."""
    p = subcommand(sub, "demo", "the main job: learn, validate, render; write media/", run,
                   description="Run every demo step on the shipped scenarios (short runs by "
                               "default) and write pictures, tables and animations to --out.")
    add_run_options(p, "demo", locked=False)
    p.set_defaults(out=MEDIA)
    p.add_argument("--full", action="store_true",
                   help="the thesis-sized runs instead of the short demo runs")
