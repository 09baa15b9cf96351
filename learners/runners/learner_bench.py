"""Time a run-time learner step in each language, inside the language's own process (``run --bench N``).

    steer learner trace race_thesis --rule ucb -o steps.txt
    steer learner export race_thesis --rule ucb --lang js -o /tmp/x   # any language: for its policy.json
    python -m learners.runners.learner_bench /tmp/x/policy.json steps.txt [--n N] [--lang c cs js gd]

Exports the learner for each language into a temporary folder and feeds ``run --bench N`` the
recorded lines: each example parses them first, then times N steps over them (over and over,
learning on: aggregate, select, update), and prints ns per step. The C figure is CPU time
(``clock``), the others wall-clock time (C#: after a warm-up pass). Python's
:class:`learners.live.StreamLearner` is timed here, on the same lines, for comparison.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import tempfile
import time
from pathlib import Path

from learners.errors import InputError
from learners.live import StreamLearner, parse_line
from learners.policy import Policy
from learners.runners.learner_export import LANGUAGES, export

DEFAULT_N = {"c": 10_000_000, "cs": 5_000_000, "js": 5_000_000, "gd": 100_000}
TARGET_NS = {"c": 1000.0, "cs": 2000.0, "js": 2000.0, "gd": 50_000.0}  # issue 29's targets per step


def bench(policy_path: Path, steps: Path, langs: list[str], n: dict[str, int]) -> dict[str, float]:
    """Nanoseconds per step for each language (each its own process, its own clock)."""
    policy = Policy.load(policy_path)
    text = steps.read_text(encoding="utf-8")
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for lang in langs:
            folder = Path(tmp) / lang
            export(policy, lang, folder)
            done = subprocess.run([str(folder / "run"), "--bench", str(n[lang])], input=text,
                                  capture_output=True, text=True, check=False, timeout=1200)
            found = re.search(r"([0-9.]+) ns/step", done.stdout)
            if done.returncode != 0 or not found:
                raise RuntimeError(f"{lang}: {done.stderr.strip() or done.stdout.strip()}")
            out[lang] = float(found.group(1))
    return out


def python_ns(policy_path: Path, steps: Path, n: int) -> float:
    """Nanoseconds per step of the Python learner over the recorded lines (parsed first), CPU time."""
    learner = StreamLearner.load(policy_path)
    parsed = [parse_line(line, learner.width) for line in steps.read_text(encoding="utf-8").splitlines()]
    step = learner.step
    t0 = time.process_time()
    for i in range(n):
        x, r, done = parsed[i % len(parsed)]
        step(x, r, done)
    return (time.process_time() - t0) / n * 1e9


def main(argv: list[str] | None = None) -> int:
    """Print a Markdown table of ns (and µs) per learner step for each language."""
    parser = argparse.ArgumentParser(prog="python -m learners.runners.learner_bench",
                                     description=(__doc__ or "").split("\n")[0])
    parser.add_argument("policy", type=Path, help="a learner's policy JSON (steer learner export)")
    parser.add_argument("steps", type=Path, help="recorded 'state… reward done' lines (steer learner trace)")
    parser.add_argument("--lang", nargs="+", choices=sorted(LANGUAGES), default=["c", "cs", "js", "gd"])
    parser.add_argument("--n", type=int, default=None, help="steps per language (default: by language)")
    args = parser.parse_args(argv)
    n = {lang: args.n or DEFAULT_N[lang] for lang in args.lang}
    try:
        figures = bench(args.policy, args.steps, args.lang, n)
    except (InputError, OSError) as exc:
        parser.exit(2, f"{parser.prog}: error: {exc}\n")
    print("| language | steps | ns/step | µs/step | target |")
    print("|---|---|---|---|---|")
    for lang, ns in figures.items():
        target = TARGET_NS[lang]
        print(f"| {LANGUAGES[lang][0]} | {n[lang]:,} | {ns:.1f} | {ns / 1000:.3f} | ≤ {target / 1000:g} µs "
              f"({'met' if ns <= target else 'missed'}) |")
    py = python_ns(args.policy, args.steps, 200_000)
    print(f"| Python 3 (learners/live.py) | 200,000 | {py:.1f} | {py / 1000:.3f} | informational |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
