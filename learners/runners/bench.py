"""Time a decision in each language, inside the language's own process (its example's ``--bench N``).

    python -m learners.runners.bench POLICY.json [--n 10000000] [--lang c cs js gd]

Exports the policy for each language into a temporary folder, feeds ``run --bench N`` a fixed set
of 4096 states spread over the grid (and a little outside it), and prints ns per decision as each
example measures it: the loop over the states read, one ``decide`` per state, the results summed.
The C figure is CPU time (``clock``), the others wall-clock time, after a warm-up pass in C#.
"""

from __future__ import annotations

import argparse
import math
import random
import re
import subprocess
import tempfile
from pathlib import Path

from learners.policy import Policy
from learners.runners import LANGUAGES
from learners.runners.export import export

# Godot's decide is interpreted GDScript: fewer decisions there, the figure is still stable
DEFAULT_N = {"c": 20_000_000, "cs": 20_000_000, "js": 20_000_000, "gd": 200_000}


def states(policy_path: Path, n: int = 4096, seed: int = 0) -> list[str]:
    """``n`` state lines spread over the policy's grid, 10 % of each axis's span beyond its ends."""
    rng = random.Random(seed)
    spans = []
    for axis in Policy.load(policy_path).grid.axes:
        finite = [e for e in axis.edges if math.isfinite(e)] or [-1.0, 1.0]
        lo, hi = min(finite), max(finite)
        pad = 0.1 * (hi - lo or 1.0)
        spans.append((lo - pad, hi + pad))
    return [" ".join(repr(rng.uniform(lo, hi)) for lo, hi in spans) for _ in range(n)]


def bench(policy_path: str | Path, langs: list[str], n: dict[str, int]) -> dict[str, float]:
    """Nanoseconds per decision for each language (each its own process, its own clock)."""
    lines = "".join(s + "\n" for s in states(Path(policy_path)))
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for lang in langs:
            folder = Path(tmp) / lang
            export(policy_path, lang, folder)
            done = subprocess.run([str(folder / "run"), "--bench", str(n[lang])], input=lines,
                                  capture_output=True, text=True, check=False, timeout=1200)
            found = re.search(r"([0-9.]+) ns/decision", done.stdout)
            if done.returncode != 0 or not found:
                raise RuntimeError(f"{lang}: {done.stderr.strip() or done.stdout.strip()}")
            out[lang] = float(found.group(1))
    return out


def main(argv: list[str] | None = None) -> int:
    """Print a Markdown table of ns (and µs) per decision for each language."""
    parser = argparse.ArgumentParser(prog="python -m learners.runners.bench",
                                     description=(__doc__ or "").split("\n")[0])
    parser.add_argument("policy", type=Path)
    parser.add_argument("--lang", nargs="+", choices=sorted(LANGUAGES), default=["c", "cs", "js", "gd"])
    parser.add_argument("--n", type=int, default=None, help="decisions per language (default: by language)")
    args = parser.parse_args(argv)
    n = {lang: args.n or DEFAULT_N[lang] for lang in args.lang}
    figures = bench(args.policy, args.lang, n)
    print("| language | decisions | ns/decision | µs/decision | target |")
    print("|---|---|---|---|---|")
    for lang, ns in figures.items():
        target = "< 1 µs" if lang != "gd" else "informational"
        print(f"| {LANGUAGES[lang][0]} | {n[lang]:,} | {ns:.1f} | {ns / 1000:.3f} | {target} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
