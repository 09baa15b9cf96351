"""The policy's tie rule (format version 2) through the exported learners: read, kept, saved as Python does.

A race policy as ``steer race learn`` writes it (version 2, ``"ties": "smallest-nudge"``), exported
as a learner's start (``steer learner export learnt.json``), fed a few lines in every language: the
same answers as the Python learner and a saved file byte-identical to its ``Policy.save``. A
version-2 ``"lowest-index"`` file is saved as version 1, as Python saves it.
"""

from __future__ import annotations

import functools
import io
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from learner_harness import LANGS, folder, options, run_lang

from learners.live import StreamLearner, run
from learners.policy import Policy


@functools.cache
def _learnt_race() -> Policy:
    """A race policy as ``steer race learn`` saves it: 20 kinematic episodes, the race's tie rule."""
    from sim.race.experiment import TIES, learn, setup

    spec, track = setup("race_thesis", model="kinematic", episodes=20)
    return learn(spec, track, 2026).policy.with_ties(TIES)


def _start(tmp: Path, ties: str) -> Path:
    """The learner's start exported from the learnt race policy (``ties``: the rule written in it)."""
    from sim.commands.learner import starting_policy

    learnt = tmp / "learnt.json"
    _learnt_race().with_ties(ties).save(learnt)  # type: ignore[arg-type]
    path = tmp / "start.json"
    starting_policy(str(learnt), options()).save(path)
    return path


def _lines(n: int = 80) -> list[str]:
    """``n`` seeded steps across the grid: episodes ended by done 1 or 2, each started by done 0."""
    rng = np.random.default_rng(29)
    lines, first = [], True
    for _ in range(n):
        d, v, r = rng.uniform(0.0, 0.5), rng.uniform(-1.0, 1.0), float(rng.choice([-1.0, 0.0, 0.5]))
        done = 0 if first else int(rng.choice([0, 0, 0, 0, 0, 0, 1, 2]))
        lines.append(f"{d!r} {v!r} {r!r} {done}")
        first = done != 0
    return lines


def _python(start: Path, lines: list[str]) -> tuple[str, str]:
    """The Python learner's answers and the bytes of the policy it saves (``steer learner run --save``)."""
    learner = StreamLearner.load(start)
    out = io.StringIO()
    run(learner, lines, out)
    return out.getvalue(), learner.learnt().dumps()


def test_learner_ties__start_keeps_the_rule(tmp_path: Path) -> None:
    """The export keeps the learnt policy's rule; the race experiment's empty table has the race's rule."""
    from sim.commands.learner import experiment_policy

    text = _start(tmp_path, "smallest-nudge").read_text(encoding="utf-8")
    doc = json.loads(text)
    assert (doc["version"], doc["ties"]) == (2, "smallest-nudge") and "learner" in doc["meta"]
    assert np.count_nonzero(doc["counts"]) > 20  # learnt, not empty
    assert experiment_policy("race_thesis", options())[0].ties == "smallest-nudge"
    assert experiment_policy("caravan_thesis", options())[0].dumps().count('"ties"') == 0


@pytest.mark.parametrize("ties", ["smallest-nudge", "lowest-index"])
@pytest.mark.parametrize("lang", LANGS)
def test_learner_ties__round_trip(lang: str, ties: str, tmp_path: Path) -> None:
    """Python's answers, and the saved file byte for byte Python's (version 2 kept; lowest-index as 1)."""
    start = _start(tmp_path, ties)
    if ties == "lowest-index":  # a version-2 file naming the lowest index: read as such, saved as version 1
        doc = json.loads(start.read_text(encoding="utf-8"))
        doc["version"], doc["ties"] = 2, "lowest-index"
        start.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    lines = _lines()
    answers, saved = _python(start, lines)
    assert answers.count("end") >= 5
    out = tmp_path / f"{lang}.json"
    done = run_lang(lang, lines, "--save", str(out), policy=start)
    assert done.returncode == 0, done.stderr
    assert done.stdout == answers
    got = out.read_bytes().decode("utf-8")
    assert got == saved
    assert Policy.load(out).ties == ties
    assert ('"version": 2' in got) == (ties == "smallest-nudge")


GREEDY = """
import { readFileSync } from "node:fs";
import { Learner } from %s;
const learner = Learner.fromText(readFileSync(0, "utf8"), "policy.json");
const out = [];
for (let s = 0; s < learner.S; s++) out.push(learner.greedy(s));
process.stdout.write(JSON.stringify({ ties: learner.ties, greedy: out }));
"""


@pytest.mark.parametrize("ties", ["smallest-nudge", "lowest-index"])
def test_learner_ties__js_greedy_follows_the_file(ties: str, tmp_path: Path) -> None:
    """learner.js's greedy (the playground's play and validation) is Policy.greedy's action in every state."""
    start = _start(tmp_path, ties)
    policy = Policy.load(start)
    script = GREEDY % json.dumps(str(folder("js") / "learner.js"))
    done = subprocess.run(["node", "--input-type=module", "-e", script],
                          input=start.read_text(encoding="utf-8"), capture_output=True, text=True, timeout=60,
                          check=False)
    assert done.returncode == 0, done.stderr
    got = json.loads(done.stdout)
    want = [policy.greedy(s) for s in range(policy.grid.n_states)]
    assert got == {"ties": ties, "greedy": want}
    tied = [s for s in range(policy.grid.n_states) if (policy.q[s] == policy.q[s].max()).sum() > 1]
    assert tied and any(policy.greedy(s, "lowest-index") != policy.greedy(s, "smallest-nudge") for s in tied)
