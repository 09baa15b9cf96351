"""``steer learner export``: the run-time learner in a game's language, in a folder.

The folder holds the learner (one source file; C: a .c and its .h; C# and GDScript also take the
policy runner beside it, whose exact number reading and printing they use), an example driver,
``policy.json`` (the starting table with ``meta.learner``), ``LEARNING.md`` and ``run``: a POSIX
shell script that builds the example with the stock toolchain on first use and runs it, one
"state… reward done" line in, one action value (``repr``) or ``end`` out, flushed per line (Godot 3
reads no standard input: its ``run`` passes the lines through files, so its answers come at the end).
Standard library and :mod:`learners` only.
"""

from __future__ import annotations

import os
from pathlib import Path

from learners.atomic import copy_file, file_in_the_way, write_text
from learners.errors import InputError
from learners.policy import Policy
from learners.runners import source
from learners.runners.export import FIND_GODOT, RUN_ARGS
from learners.runners.quoting import sh

# language -> (name, the learner's files, the example driver)
LANGUAGES: dict[str, tuple[str, tuple[str, ...], str]] = {
    "c": ("C (C99)", ("learner.c", "learner.h"), "learner_example.c"),
    "cs": ("C#", ("learner.cs", "policy_runner.cs"), "learner_example.cs"),
    "gd": ("GDScript (Godot 3)", ("learner.gd", "policy_runner.gd"), "learner_example.gd"),
    "js": ("JavaScript (ES module)", ("learner.js",), "learner_example.js"),
}

_PRELUDE = r"""#!/bin/sh
# Steer run-time learner, {language}: one "state... reward done" line per step on standard input
# ({names}, the reward of the step that reached the state, done 0 going on / 1 terminated /
# 2 truncated), one action value (or "end") per line on standard output. Builds on first use.
#     ./run [--policy FILE] [--save FILE] [--bench N] < steps.txt
# --policy FILE: start from another policy than policy.json beside this; --save FILE: write the
# learnt policy there at the end; --bench N: time N steps over the lines read.
""" + RUN_ARGS

_BUILD = {
    "c": r"""cc=${CC:-cc}
need "$cc" "a C99 compiler; Debian: apt-get install gcc"
bin=$here/.build/learner_example
if [ ! -x "$bin" ] || [ "$here/learner_example.c" -nt "$bin" ] || [ "$here/learner.c" -nt "$bin" ] \
        || [ "$here/learner.h" -nt "$bin" ]; then
    mkdir -p "$here/.build" && "$cc" -O2 -std=c99 -ffp-contract=off -o "$bin.$$" "$here/learner_example.c" \
        "$here/learner.c" -lm && mv -f "$bin.$$" "$bin" || exit 2
fi
exec "$bin" "$policy" "$@"
""",
    "cs": r"""need mcs "the Mono C# compiler; Debian: apt-get install mono-mcs"
need mono "the Mono runtime; Debian: apt-get install mono-runtime"
exe=$here/.build/learner_example.exe
if [ ! -f "$exe" ] || [ "$here/learner_example.cs" -nt "$exe" ] || [ "$here/learner.cs" -nt "$exe" ] \
        || [ "$here/policy_runner.cs" -nt "$exe" ]; then
    mkdir -p "$here/.build" && mcs -nologo -optimize+ -r:System.Numerics.dll -out:"$exe.$$.exe" \
        "$here/learner_example.cs" "$here/learner.cs" "$here/policy_runner.cs" >&2 \
        && mv -f "$exe.$$.exe" "$exe" || exit 2
fi
exec mono "$exe" "$policy" "$@"
""",
    "js": r"""need node "Node.js 18 or later; Debian: apt-get install nodejs"
exec node "$here/learner_example.js" "$policy" "$@"
""",
    "gd": FIND_GODOT + r"""trap 'rm -rf "$tmp"' EXIT
trap 'exit 130' INT TERM
# Godot 3 scripts read no standard input and --quiet silences print(): pass both through files
cat > "$tmp/in" || exit 2
dir=$PWD
(cd "$tmp" && LANG=en "$godot" --no-window --quiet -s "$here/learner_example.gd" -- "$policy" "$tmp/in" \
    "$tmp/out" "$dir" "$@")
status=$?
if [ -f "$tmp/out" ]; then cat "$tmp/out"; fi
exit $status
""",
}

_EXTRA = {"js": {"package.json": '{\n  "type": "module"\n}\n'}}


def _folder(out_dir: Path) -> None:
    """Refuse an existing file or non-empty folder at ``out_dir`` (an export never overwrites)."""
    blocker = file_in_the_way(out_dir)
    if blocker is not None:
        raise InputError(f"{out_dir}: {blocker} is a file, not a folder")
    if out_dir.is_dir() and any(out_dir.iterdir()):
        raise InputError(f"{out_dir}: the folder exists and is not empty (an export writes into a new or "
                         "empty folder)")


def export(policy: Policy, lang: str, out_dir: str | os.PathLike[str]) -> list[Path]:
    """Write the learner for ``lang`` (c, cs, gd, js), its example, ``policy`` and ``run`` into ``out_dir``.

    ``policy`` must hold ``meta.learner`` (:func:`learners.live.empty_policy`, ``with_settings``).
    Returns the files written; an unknown language or an existing file or non-empty folder at
    ``out_dir`` raise a one-line :class:`~learners.errors.InputError`, and nothing is written.
    """
    if lang not in LANGUAGES:
        raise InputError(f"--lang: expected one of {', '.join(sorted(LANGUAGES))}, got {lang!r}")
    if "learner" not in policy.meta:
        raise InputError("learner export: the policy has no meta.learner settings")
    out = Path(out_dir)
    _folder(out)
    name, files, example = LANGUAGES[lang]
    out.mkdir(parents=True, exist_ok=True)
    written = [copy_file(source(f), out / f) for f in (*files, example, "LEARNING.md")]
    written.append(policy.save(out / "policy.json"))
    written += [write_text(out / f, text) for f, text in _EXTRA.get(lang, {}).items()]
    names = " ".join(sh(a.name) for a in policy.grid.axes)  # names are data: quoted, never shell text
    run = write_text(out / "run", _PRELUDE.format(language=name, names=names) + _BUILD[lang])
    run.chmod(0o755)
    written.append(run)
    return written
