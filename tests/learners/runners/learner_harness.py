"""Shared by the run-time learner tests: the golden traces, exported folders, running ``./run``.

A trace is an experiment's first 10 000 learning steps, recorded as (state, reward, done) lines
by the Python learner on PCG32 driving the experiment's env (``steer learner trace``): race and
caravan, each rule (egreedy, ucb, eta-ucb), seed 2026. ``learner_golden.json`` pins the SHA-256 of
each trace, of the Python learner's answers and of the policy it saves; every language must give
the same answers and save the same Q, n(s, a), ssd and stream state, value for value.
"""

from __future__ import annotations

import atexit
import functools
import hashlib
import io
import json
import shutil
import subprocess
import tempfile
from argparse import Namespace
from dataclasses import dataclass
from pathlib import Path

from learners.live import LearnerSettings, StreamLearner, run
from learners.policy import Policy
from learners.runners.learner_export import export

LANGS = ("c", "cs", "gd", "js")
TOOLS = {"c": ("cc",), "cs": ("mcs", "mono"), "gd": ("godot3-server",), "js": ("node",)}
DEBIAN = {"cc": "gcc", "mcs": "mono-mcs", "mono": "mono-runtime", "godot3-server": "godot3-server",
          "node": "nodejs"}
STEPS = 10_000
TRACES = {f"{vehicle}-{rule}": (f"{vehicle}_thesis", rule)
          for vehicle in ("race", "caravan") for rule in ("egreedy", "ucb", "eta-ucb")}
GOLDEN = Path(__file__).resolve().parent / "learner_golden.json"
TIMEOUT = 300  # [s] one run (Godot reports a script error by hanging)


def require(lang: str) -> None:
    """Fail (never skip) when the language's toolchain is missing, naming the Debian package."""
    for tool in TOOLS[lang]:
        assert shutil.which(tool), f"{tool} not found: apt-get install {DEBIAN[tool]} (--lang {lang})"


def options(rule: str | None = None, **kw: object) -> Namespace:
    """The ``steer learner`` options namespace (None: the experiment's own)."""
    base = {"rule": rule, "epsilon": None, "eta": None, "gamma": None, "seed": None, "stream": None}
    return Namespace(**{**base, **kw})


@dataclass(frozen=True)
class Trace:
    """One golden trace: the starting policy's text, the input lines and what Python answers and saves."""

    start: str
    lines: tuple[str, ...]
    answers: tuple[str, ...]
    learnt: str

    def digests(self) -> dict[str, str]:
        """SHA-256 of the input, the answers and the saved policy."""
        def sha(text: str) -> str:
            return hashlib.sha256(text.encode("utf-8")).hexdigest()
        return {"lines": sha("".join(x + "\n" for x in self.lines)),
                "answers": sha("".join(x + "\n" for x in self.answers)), "learnt": sha(self.learnt)}


@functools.cache
def trace(name: str) -> Trace:
    """Record the trace ``name`` (the env driven by the Python learner), once per session."""
    from sim.commands.learner import experiment_policy, trace_lines

    experiment, rule = TRACES[name]
    policy, make_env = experiment_policy(experiment, options(rule))
    learner = StreamLearner(policy, LearnerSettings.from_dict(policy.meta["learner"], "meta.learner"))
    pairs = list(trace_lines(learner, make_env, STEPS))
    return Trace(policy.dumps(), tuple(p[0] for p in pairs), tuple(p[1] for p in pairs),
                 learner.learnt().dumps())


def python_run(policy_text: str, lines: list[str] | tuple[str, ...]) -> tuple[list[str], Policy]:
    """The Python learner (``steer learner run``) on ``lines``: its answers and the policy it learnt."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "policy.json"
        path.write_text(policy_text, encoding="utf-8")
        learner = StreamLearner.load(path)
    out = io.StringIO()
    run(learner, lines, out)
    return out.getvalue().splitlines(), learner.learnt()


@functools.cache
def folder(lang: str) -> Path:
    """A folder exported for ``lang`` from the race experiment, built on its first run and reused."""
    require(lang)
    from sim.commands.learner import experiment_policy

    policy, _ = experiment_policy("race_thesis", options())
    top = tempfile.mkdtemp(prefix=f"steer-learner-{lang}-")
    atexit.register(shutil.rmtree, top, True)
    out = Path(top) / lang
    export(policy, lang, out)
    return out


def run_lang(lang: str, lines: list[str] | tuple[str, ...] | str, *args: str,
             policy: Path | None = None) -> subprocess.CompletedProcess:
    """``run [args] [--policy policy]`` of ``lang``'s folder with the lines on standard input."""
    text = lines if isinstance(lines, str) else "".join(line + "\n" for line in lines)
    extra = ["--policy", str(policy)] if policy else []
    return subprocess.run([str(folder(lang) / "run"), *args, *extra], input=text, capture_output=True,
                          text=True, timeout=TIMEOUT, check=False)


def table(text: str) -> dict[str, object]:
    """What must agree between languages: repr of every Q and ssd value, the counts, the stream state."""
    doc = json.loads(text)
    learner = doc["meta"]["learner"]
    return {"q": [[repr(x) for x in row] for row in doc["q"]], "counts": doc["counts"],
            "ssd": [[repr(x) for x in row] for row in learner["ssd"]], "rng": learner["rng"],
            "settings": {k: v for k, v in learner.items() if k not in ("ssd", "rng")},
            "meta": {k: v for k, v in doc["meta"].items() if k != "learner"},
            "grid": doc["grid"], "actions": doc["actions"]}
