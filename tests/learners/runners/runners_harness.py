"""Shared by the runner tests: test policies, generated inputs, the Python reference, running ``./run``.

``data/race_policy.json`` and ``data/caravan_policy.json`` come from real learning runs:
``steer race learn --episodes 200 --films none`` and ``steer caravan learn --epochs 2
--episodes 50 --no-films`` (seed 2026). The tie (one per tie rule) and ±inf policies are built here.
"""

from __future__ import annotations

import functools
import json
import math
import random
import shutil
import subprocess
from decimal import Decimal, localcontext
from pathlib import Path

import numpy as np

from learners.aggregation import ActionSet, Axis, Grid
from learners.policy import Policy
from learners.policy_runner import PolicyRunner

LANGS = ("c", "cs", "gd", "js")
# what each language's run script needs (a missing one fails the tests: they never skip)
TOOLS = {"c": ("cc",), "cs": ("mcs", "mono"), "gd": ("godot3-server",), "js": ("node",)}
DEBIAN = {"cc": "gcc", "mcs": "mono-mcs", "mono": "mono-runtime", "godot3-server": "godot3-server",
          "node": "nodejs"}
DATA = Path(__file__).resolve().parent / "data"
POLICIES = ("race", "caravan", "ties", "ties-nudge", "inf")
TIMEOUT = 300  # [s] one run of a runner (Godot reports a script error by hanging)


def require(lang: str) -> None:
    """Fail (never skip) when the language's toolchain is missing, naming the Debian package."""
    for tool in TOOLS[lang]:
        assert shutil.which(tool), f"{tool} not found: apt-get install {DEBIAN[tool]} (--lang {lang})"


def _ties() -> Policy:
    """Two variables, six actions and integer Q in [-2, 2]: ties of 2 to 6 actions, whole rows of 0."""
    g = Grid([Axis("x", "m", tuple(np.linspace(-1.0, 1.0, 9).tolist())),
              Axis("y", "m/s", (-math.inf, -0.5, 0.0, 0.5, math.inf))])
    q = np.random.default_rng(7).integers(-2, 3, size=(g.n_states, 6)).astype(float)
    q[::5] = 0.0
    # values whose tied sums are exact, so Python >= 3.12's compensated sum() gives the same
    values = (-20.0, -7.5, 0.0, 7.5, 20.0, 0.375)
    return Policy(g, ActionSet("Δα", "°", values), q, np.ones(q.shape, dtype=int), {"task": "ties"})


def _inf() -> Policy:
    """Three variables, every axis open at both ends (±inf edges), Q from a normal draw."""
    g = Grid([Axis("a", "°", (-math.inf, -7.0, -3.0, -1.0, 0.0, 1.0, 3.0, 7.0, math.inf)),
              Axis("b", "m", (-math.inf, 0.1, 0.2, 0.30000000000000004, math.inf)),
              Axis("c", "", (-math.inf, -1e-9, 0.0, 1e-9, 25000000000.0, math.inf))])
    q = np.random.default_rng(8).normal(size=(g.n_states, 4)) / 3.0
    return Policy(g, ActionSet("Δφ", "°", (-4.0, -1.0, 1.0, 4.0)), q, np.ones(q.shape, dtype=int),
                  {"task": "inf"})


def policy_files(folder: Path) -> dict[str, Path]:
    """The five test policies as files in ``folder``."""
    out = {}
    for name in ("race", "caravan"):
        out[name] = Path(shutil.copyfile(DATA / f"{name}_policy.json", folder / f"{name}.json"))
    out["ties"] = _ties().save(folder / "ties.json")
    out["ties-nudge"] = _ties().with_ties("smallest-nudge").save(folder / "ties-nudge.json")
    out["inf"] = _inf().save(folder / "inf.json")
    return out


def _halfway(a: float, b: float) -> str:
    """The exact decimal midpoint of two adjacent floats (float() rounds it to the even one)."""
    with localcontext() as ctx:
        ctx.prec = 2000
        return format((Decimal(a) + Decimal(b)) / 2, "f")


def _forms(x: float, rng: random.Random) -> str:
    """x as text in one of the forms a game or a person writes (all read back as x by Python)."""
    r = rng.random()
    if r < 0.6 or not math.isfinite(x):
        return repr(x)
    if r < 0.75:
        return f"{x:.17g}"
    if r < 0.85:
        return f"{x:.25e}"
    if r < 0.92:
        return f"{x:.4f}"
    return f"{x:+.3E}"


def specials(edges: list[float]) -> list[str]:
    """Every edge exactly, its neighbours one unit in the last place away, the halfway points
    between them (as exact decimals) and a little either side, and the awkward values."""
    out = ["0", "-0.0", "0.0", "inf", "-inf", "nan", "1e300", "-1e300", "5e-324", "-5e-324", "1e-400",
           "+7", ".5", "-.5", "3.", "1E2"]
    for e in edges:
        if not math.isfinite(e):
            continue
        lo, hi = math.nextafter(e, -math.inf), math.nextafter(e, math.inf)
        out += [repr(e), f"{e:.17g}", f"{e:.30e}", repr(lo), repr(hi), _halfway(lo, e), _halfway(e, hi)]
        for h in (_halfway(lo, e), _halfway(e, hi)):  # they end in 5
            out += [h + "0000000001", h[:-1] + "49999999"]
    return out


@functools.cache
def inputs(path: Path, n: int = 10_000, seed: int = 0) -> tuple[str, ...]:
    """At least ``n`` input lines for the policy at ``path``: every special value on every axis,
    then random states inside and around the grid, in mixed textual forms."""
    doc = json.loads(Path(path).read_text())
    axes = [[float(e) for e in a["edges"]] for a in doc["grid"]["axes"]]
    rng = random.Random(seed)
    ranges = []
    for edges in axes:
        finite = [e for e in edges if math.isfinite(e)] or [-1.0, 1.0]
        lo, hi = min(finite), max(finite)
        span = hi - lo or 1.0
        ranges.append((lo - 0.25 * span, hi + 0.25 * span))
    special = [specials(edges) for edges in axes]
    # the exact halfway points next to an edge at 0 have ~1100 digits: each once, on the first lines
    short = [[s for s in values if len(s) <= 60] for values in special]

    def value(k: int) -> str:
        if rng.random() < 0.3:
            return rng.choice(short[k])
        return _forms(rng.uniform(*ranges[k]), rng)

    lines = []
    for k, values in enumerate(special):
        for s in values:
            lines.append(" ".join(s if j == k else value(j) for j in range(len(axes))))
    while len(lines) < n:
        lines.append(" ".join(value(j) for j in range(len(axes))))
    return tuple(lines)


def reference(path: Path, lines: tuple[str, ...], expected: bool) -> list[str]:
    """What the Python runner decides for each line, as repr(float)."""
    runner = PolicyRunner(path, expected=expected)
    return [repr(runner.decide([float(t) for t in line.split()])) for line in lines]


def run(folder: Path, lines: list[str] | tuple[str, ...] | str, *args: str,
        policy: Path | None = None) -> subprocess.CompletedProcess:
    """``folder/run [args] [--policy policy]`` with the lines on standard input."""
    text = lines if isinstance(lines, str) else "".join(line + "\n" for line in lines)
    extra = ["--policy", str(policy)] if policy else []
    return subprocess.run([str(folder / "run"), *args, *extra], input=text, capture_output=True, text=True,
                          timeout=TIMEOUT, check=False)


def mismatches(got: list[str], want: list[str], lines: tuple[str, ...] | list[str]) -> str:
    """The first few differing lines, for an assertion message."""
    bad = [f"{lines[i]!r}: got {g!r}, want {w!r}" for i, (g, w) in enumerate(zip(got, want, strict=False))
           if g != w]
    return f"{len(bad)} of {len(want)} differ (lengths {len(got)}, {len(want)}); " + "; ".join(bad[:5])
