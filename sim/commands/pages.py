"""``steer pages [DIR]``: (re)write the run pages of a folder of runs and its index of every run.

Every command that writes a run already writes its page, and refreshes ``media/index.html`` when
its ``--out`` is under ``media/`` (:mod:`sim.pages`); this command does the same for run folders
kept elsewhere, or after copying runs into a folder.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sim.commands.common import MEDIA, input_file, say, subcommand


def cmd_pages(args: argparse.Namespace) -> int:
    """Write each run folder's ``index.html`` and the index listing them."""
    from sim.pages import write_pages

    say(f"page: {write_pages(Path(args.dir))} (open it in a browser)")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``steer pages``."""
    p = subcommand(sub, "pages", "write the pages of a folder of runs (or of one run) and its index of runs",
                   cmd_pages, description="Write index.html in DIR's run folders (each folder with a "
                   "summary.md, verdict.json, run.json or index.html) and DIR/index.html listing them by "
                   "kind, newest first, with a frame of each film and its verdict; a run folder itself "
                   "gets its own page.")
    p.add_argument("dir", nargs="?", type=input_file("folder"), default=Path(MEDIA), metavar="DIR",
                   help=f"a folder of run folders, or one run folder (default: {MEDIA})")
