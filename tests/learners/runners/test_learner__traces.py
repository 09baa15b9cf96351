"""Golden learning traces: 10 000 recorded steps fed to Python and to each language's learner.

Six experiments (race and caravan, each rule) × four languages: identical answers (the action
value or ``end`` of every line) and an identical saved table (``repr`` of every Q and ssd value,
the counts and the stream's state). The Python side is pinned by ``learner_golden.json``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from learner_harness import GOLDEN, LANGS, TRACES, python_run, run_lang, table, trace

from learners.live import StreamLearner


def test_learner_traces__python_golden() -> None:
    """The Python learner's traces, answers and saved policies have the pinned digests."""
    golden = json.loads(GOLDEN.read_text(encoding="utf-8"))
    got = {name: trace(name).digests() for name in TRACES}
    assert got == golden


@pytest.mark.parametrize("name", sorted(TRACES))
def test_learner_traces__replay_python(name: str) -> None:
    """``steer learner run`` on the recorded lines answers as the learner that drove the env."""
    t = trace(name)
    answers, learnt = python_run(t.start, t.lines)
    assert tuple(answers) == t.answers
    assert learnt.dumps() == t.learnt
    assert answers.count("end") > 50  # many episodes, every kind of line


@pytest.mark.parametrize("lang", LANGS)
def test_learner_traces__languages(lang: str, tmp_path: Path) -> None:
    """Each language gives Python's answers and saves Python's table, on every trace."""
    for name in sorted(TRACES):
        t = trace(name)
        start, saved = tmp_path / f"{name}.json", tmp_path / f"{name}.learnt.json"
        start.write_text(t.start, encoding="utf-8")
        done = run_lang(lang, t.lines, "--save", str(saved), policy=start)
        assert done.returncode == 0, f"{name}: {done.stderr}"
        answers = done.stdout.splitlines()
        bad = [i for i, (a, b) in enumerate(zip(answers, t.answers, strict=False)) if a != b]
        assert len(answers) == len(t.answers) and not bad, f"{name}: {len(bad)} differ, first at {bad[:3]}"
        assert table(saved.read_text(encoding="utf-8")) == table(t.learnt), name
        assert StreamLearner.load(saved).learnt().dumps() == t.learnt, name  # what steer policy show reads


@pytest.mark.parametrize("lang", ("python", *LANGS))
def test_learner_traces__save_and_go_on(lang: str, tmp_path: Path) -> None:
    """Learning half a trace, saving, and going on from the saved file ends where the whole trace does.

    Split after an episode's end (an episode in progress is not saved); eta-ucb reads ssd, the
    stream state carries the draws on.
    """
    t = trace("caravan-eta-ucb")
    cut = t.answers.index("end", len(t.lines) // 2) + 1
    start = tmp_path / "start.json"
    start.write_text(t.start, encoding="utf-8")
    if lang == "python":
        first, halfway = python_run(t.start, t.lines[:cut])
        second, learnt = python_run(halfway.dumps(), t.lines[cut:])
        answers, text = first + second, learnt.dumps()
    else:
        half, whole = tmp_path / "half.json", tmp_path / "whole.json"
        a = run_lang(lang, t.lines[:cut], "--save", str(half), policy=start)
        b = run_lang(lang, t.lines[cut:], "--save", str(whole), policy=half)
        assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
        answers, text = (a.stdout + b.stdout).splitlines(), whole.read_text(encoding="utf-8")
    assert tuple(answers) == t.answers
    assert table(text) == table(t.learnt)
