"""``steer policy export``: a folder a game project can take, with a runner in its language.

The folder holds the runner (one source file, or a .c and a .h), a small example driver, a copy
of the policy JSON, ``README.md`` (this policy's state variables, actions and provenance),
``GUIDE.md`` (how a game computes the state and applies the action) with its figures, and
``run``: a POSIX shell script that builds the example with the stock toolchain on first use and
runs it, one state per line on standard input, one action value per line on standard output,
printed as Python's ``repr(float)`` and flushed line by line (a game can keep ``run`` open as a
co-process), and ``states.txt``: example states, one per line, for ``run < states.txt``.

Names and provenance from the policy file reach ``README.md`` and ``run`` only through
:mod:`learners.runners.quoting`; the runner sources are copied unchanged, and ``policy.json`` is
the policy's own bytes unless they hold a non-printable character (then its canonical JSON, all
ASCII). Standard library and :mod:`learners` only.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

from learners.atomic import copy_file, file_in_the_way, write_text
from learners.errors import InputError
from learners.policy import Policy
from learners.runners import LANGUAGES, source
from learners.runners.quoting import c_string, cs_string, gd_string, js_string, markdown, sh

GUIDE_FILES = ("GUIDE.md", "guide_race.svg", "guide_caravan.svg")  # the integration guide and its figures

# What both exported run scripts (the policy runner's and the learner's) begin with after their
# comment: the folder, --policy FILE taken out of the arguments, and need() for a missing toolchain
# (a str.format template: braces doubled).
RUN_ARGS = r"""here=$(CDPATH= cd -- "$(dirname -- "$0")" && pwd) || exit 2
policy=$here/policy.json
n=$#
while [ "$n" -gt 0 ]; do
    a=$1
    shift
    n=$((n - 1))
    if [ "$a" = --policy ] && [ "$n" -gt 0 ]; then
        policy=$1
        shift
        n=$((n - 1))
    else
        set -- "$@" "$a"
    fi
done
need() {{
    command -v "$1" >/dev/null 2>&1 || {{ echo "run: needs $1 ($2)" >&2; exit 127; }}
}}
"""

# How both gd run scripts find Godot 3 and a scratch folder (a plain shell fragment, not a template).
FIND_GODOT = r"""godot=${GODOT:-}
if [ -z "$godot" ]; then
    for g in godot3-server godot3; do
        if command -v "$g" >/dev/null 2>&1; then godot=$g; break; fi
    done
fi
if [ -z "$godot" ]; then
    echo "run: needs Godot 3 (Debian: apt-get install godot3-server; or GODOT=/path/to/godot3)" >&2
    exit 127
fi
case $policy in /*) ;; *) policy=$PWD/$policy ;; esac
tmp=$(mktemp -d) || exit 2
"""

_PRELUDE = r"""#!/bin/sh
# Steer policy runner, {language}: one state per line on standard input ({count} numbers,
# whitespace-separated), one action value per line on standard output, each flushed as soon as
# its line is read. Builds the example on first use. The state variables, in order:
# {names}
#     ./run [--expected] [--policy FILE] < states.txt
# --expected: the expected action (sum of the tied values / their number) instead of the greedy
# one (ties by the policy's rule); --policy FILE: another policy file than policy.json beside this.
""" + RUN_ARGS

_BUILD = {
    "c": r"""cc=${CC:-cc}
need "$cc" "a C99 compiler; Debian: apt-get install gcc"
bin=$here/.build/example
if [ ! -x "$bin" ] || [ "$here/example.c" -nt "$bin" ] || [ "$here/policy_runner.c" -nt "$bin" ] \
        || [ "$here/policy_runner.h" -nt "$bin" ]; then
    mkdir -p "$here/.build" && "$cc" -O2 -std=c99 -o "$bin.$$" "$here/example.c" "$here/policy_runner.c" -lm \
        && mv -f "$bin.$$" "$bin" || exit 2
fi
exec "$bin" "$policy" "$@"
""",
    "cs": r"""need mcs "the Mono C# compiler; Debian: apt-get install mono-mcs"
need mono "the Mono runtime; Debian: apt-get install mono-runtime"
exe=$here/.build/example.exe
if [ ! -f "$exe" ] || [ "$here/example.cs" -nt "$exe" ] || [ "$here/policy_runner.cs" -nt "$exe" ]; then
    mkdir -p "$here/.build" && mcs -nologo -optimize+ -r:System.Numerics.dll -out:"$exe.$$.exe" \
        "$here/example.cs" "$here/policy_runner.cs" >&2 && mv -f "$exe.$$.exe" "$exe" || exit 2
fi
exec mono "$exe" "$policy" "$@"
""",
    "js": r"""need node "Node.js 18 or later; Debian: apt-get install nodejs"
exec node "$here/example.js" "$policy" "$@"
""",
    "gd": FIND_GODOT + r"""copy=
trap 'if [ -n "$copy" ] && [ ! -f "$tmp/end" ]; then kill "$copy" 2>/dev/null; fi; rm -rf "$tmp"' EXIT
trap 'exit 130' INT TERM
# Godot 3 scripts read no standard input and open no pipe: the input is copied into a file as it
# arrives, the example follows that file (answering each line as it comes) until "$tmp/end"
# appears, and prints its answers after a marker line (Godot prints its banner first)
: > "$tmp/in" || exit 2
exec 3<&0
cat <&3 >> "$tmp/in" &
copy=$!
exec 3<&-
# (from the temporary folder, where Godot leaves its logs/)
(cd "$tmp" && LANG=en "$godot" --no-window -s "$here/example.gd" -- "$policy" "$tmp/in" --follow "$tmp/end" \
    "$@" </dev/null; echo $? > "$tmp/status"; [ -f "$tmp/end" ] || kill "$copy" 2>/dev/null) | {
    while IFS= read -r line; do [ "$line" = @steer-answers ] && break; done
    cat
} &
show=$!
wait "$copy"
: > "$tmp/end"
wait "$show"
status=$(cat "$tmp/status" 2>/dev/null) || status=3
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


def number(x: float) -> str:
    """``x`` as the shortest text that reads back as it (``repr``), ±∞ as ``-∞``/``+∞``.

    Where that text is long because ``x`` sits next to a short decimal (0.30000000000000004), the
    short one follows as a reading aid: ``0.30000000000000004 (≈ 0.3)``.
    """
    if math.isinf(x):
        return "-∞" if x < 0 else "+∞"
    text = repr(x)
    short = f"{x:.12g}"
    return text if len(text) <= len(short) + 2 or float(short) == x else f"{text} (≈ {short})"


_RULE = {"lowest-index": "the one of lowest index",
         "smallest-nudge": "the one of smallest magnitude, then of lowest index"}

_LITERAL = {  # the state variables' names as a string array in each language
    "c": ("c", "static const char *const steer_variables[] = {{{}}};  /* in steer_policy_decide's order */",
          c_string),
    "cs": ("csharp", "static readonly string[] SteerVariables = {{ {} }};  // in Decide's order", cs_string),
    "gd": ("gdscript", "const STEER_VARIABLES = [{}]  # in decide()'s order", gd_string),
    "js": ("js", "const STEER_VARIABLES = [{}]; // in decide()'s order", js_string),
}


def readme(policy: Policy, language: str, meta_text: str) -> str:
    """The exported folder's README: this policy's state variables, actions, provenance and usage.

    Every name and provenance value goes through :func:`~learners.runners.quoting.markdown` (or a
    string literal of the language), so a name is shown as text and never makes Markdown or HTML.
    """
    name, files, example = LANGUAGES[language]
    axes = policy.grid.axes
    rows = "\n".join(f"| {k + 1} | {markdown(a.name)} | {markdown(a.unit)} | {a.cells} | "
                     + ", ".join(number(e) for e in a.edges) + " |" for k, a in enumerate(axes))
    values = ", ".join(number(v) for v in policy.actions.values)
    line = ", ".join(markdown(a.name) for a in axes)
    fence, template, literal = _LITERAL[language]
    names = template.format(", ".join(literal(a.name) for a in axes))
    return f"""# A learnt steering policy, with its runner in {name}

| file | what |
|---|---|
| `policy.json` | the policy: aggregation grid, action values, Q, visit counts, provenance |
| {", ".join(f"`{f}`" for f in files)} | the runner: load the policy, map raw state variables to an action |
| `{example}` | an example: one state per line in, one action per line out |
| `run` | builds the example with the stock toolchain if needed and runs it |
| `states.txt` | example states (the middle of some cells), one per line |
| `GUIDE.md` | how a game computes the state variables and applies the action |

```sh
./run < states.txt                # the greedy action (ties: see GUIDE.md), one line per state
./run --expected < states.txt     # the expected action (mean of the tied values)
```

Each input line holds the {len(axes)} state variables in this order, whitespace-separated: {line}.
Each output line is the action value, printed as Python's `repr(float)` (e.g. `-20.0`): the
same text in every language, the value `steer policy decide` prints. Each answer is written as
soon as its line is read, so a game can keep `run` open and write a line, read a line.

```{fence}
{names}
```

## State variables

| # | variable | unit | cells | cell edges (cells are [edge, next edge); values outside go to the end cells) |
|---|---|---|---|---|
{rows}

{_VEHICLE.get(str(policy.meta.get("task")), "")}## Action

{markdown(policy.actions.name)} [{markdown(policy.actions.unit)}], one of: {values}. Where actions tie at the
largest Q, the greedy action is {_RULE[policy.ties]} (the policy file's tie rule).

## Provenance

{meta_text}
"""


_VEHICLE = {
    "race": "d: distance to the left kerb, v: velocity away from it (V·cos of the heading's angle to the "
            "kerb's inward normal); decide every Δt = meta.dt, apply the nudge to the heading after driving "
            "Δt: see GUIDE.md, the racing car.\n\n",
    "caravan": "φ: steering angle (left positive), Ψ: caravan heading − car heading; decide every "
               "Δt = 0.1 s, add the nudge to φ (clamped to the lock) before reversing Δt: see GUIDE.md, "
               "the reversing caravan.\n\n",
}


def _meta_text(meta: dict[str, Any]) -> str:
    if not meta:
        return "(the policy file records none)"
    return "\n".join(f"- {markdown(k)}: {markdown(json.dumps(v, ensure_ascii=False))}"
                     for k, v in sorted(meta.items()))


def states(policy: Policy, most: int = 24) -> str:
    """Example input for ``run``: states in the middle of cells, at most ``most`` lines.

    An open end cell gives a value one unit beyond its edge; states are spread over the grid's
    row-major order.
    """
    def middles(edges: tuple[float, ...]) -> list[float]:
        out = []
        for lo, hi in zip(edges, edges[1:], strict=False):
            if math.isinf(lo) and math.isinf(hi):
                out.append(0.0)
            elif math.isinf(lo) or math.isinf(hi):
                out.append(hi - 1.0 if math.isinf(lo) else lo + 1.0)
            else:
                out.append(_round_middle(lo, hi))
        return out

    per_axis = [middles(a.edges) for a in policy.grid.axes]
    lines = []
    for s in range(min(most, policy.grid.n_states)):
        index, row = s * max(1, policy.grid.n_states // most), []
        for values in reversed(per_axis):
            index, i = divmod(index, len(values))
            row.append(repr(values[i]))
        lines.append(" ".join(reversed(row)))
    return "".join(line + "\n" for line in lines)


def _round_middle(lo: float, hi: float) -> float:
    """The value with the fewest decimals in the middle half of the cell [lo, hi) (its middle if none)."""
    middle = lo + (hi - lo) / 2
    for k in range(18):
        x = round(middle, k)
        if lo <= x < hi and abs(x - middle) <= (hi - lo) / 4:
            return x + 0.0  # no -0.0
    return middle


def _printable(text: str) -> bool:
    return all(ch in "\t\n\r" or ch == " " or ch.isprintable() for ch in text)


def export(policy_path: str | os.PathLike[str], lang: str, out_dir: str | os.PathLike[str]) -> list[Path]:
    """Write the runner for ``lang`` (c, cs, gd, js), its example, the policy and ``run`` into ``out_dir``.

    Returns the files written. A bad policy (as :meth:`learners.policy.Policy.load` finds it), an
    unknown language, or an existing file or non-empty folder at ``out_dir`` raise a one-line
    :class:`~learners.errors.InputError`; nothing is written then.
    """
    if lang not in LANGUAGES:
        raise InputError(f"--lang: expected one of {', '.join(sorted(LANGUAGES))}, got {lang!r}")
    policy_path, out = Path(policy_path), Path(out_dir)
    policy = Policy.load(policy_path)
    _folder(out)
    name, files, example = LANGUAGES[lang]
    out.mkdir(parents=True, exist_ok=True)
    written = [copy_file(source(f), out / f) for f in (*files, example, *GUIDE_FILES)]
    text = policy_path.read_bytes().decode("utf-8")  # Policy.load read it as UTF-8 JSON
    written.append(copy_file(policy_path, out / "policy.json") if _printable(text)
                   else write_text(out / "policy.json", policy.dumps()))
    written += [write_text(out / f, text) for f, text in _EXTRA.get(lang, {}).items()]
    written.append(write_text(out / "README.md", readme(policy, lang, _meta_text(policy.meta))))
    written.append(write_text(out / "states.txt", states(policy)))
    names = " ".join(sh(a.name) for a in policy.grid.axes)
    run = write_text(out / "run", _PRELUDE.format(language=name, count=len(policy.grid.axes), names=names)
                     + _BUILD[lang])
    run.chmod(0o755)
    written.append(run)
    return written
