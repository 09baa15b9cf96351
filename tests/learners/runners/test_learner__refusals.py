"""Bad policy files and lines given to the exported learners: the Python learner's message, exit 2."""

from __future__ import annotations

import copy
import io
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from learner_harness import LANGS, options, run_lang

from learners.errors import InputError
from learners.live import StreamLearner, run


def _start() -> dict[str, Any]:
    from sim.commands.learner import experiment_policy

    policy, _ = experiment_policy("race_thesis", options())
    return policy.to_dict()


def _set(path: tuple[Any, ...], value: Any) -> Callable[[dict], None]:
    def change(doc: dict) -> None:
        at = doc
        for key in path[:-1]:
            at = at[key]
        at[path[-1]] = value
    return change


def _drop(path: tuple[Any, ...]) -> Callable[[dict], None]:
    def change(doc: dict) -> None:
        at = doc
        for key in path[:-1]:
            at = at[key]
        del at[path[-1]]
    return change


# each case: a change to the exported race policy (a document, or the text itself)
CASES: dict[str, Callable[[dict], Any]] = {
    "not-object": lambda d: [1, 2],
    "no-format": _drop(("format",)),
    "no-q": _drop(("q",)),
    "format": _set(("format",), "steer-polcy"),
    "version": _set(("version",), 2),
    "edges-order": _set(("grid", "axes", 0, "edges"), [0.0, 0.2, 0.1, 0.3, 0.4, 0.5]),
    "edge-type": _set(("grid", "axes", 1, "edges", 2), "x"),
    "actions-empty": _set(("actions", "values"), []),
    "q-rows": _set(("q",), [[0.0, 0.0, 0.0]] * 3),
    "q-value": _set(("q", 4, 1), "high"),
    "counts-negative": _set(("counts", 24, 2), -1),
    "counts-float": _set(("counts", 0, 0), 1.5),
    "no-learner": _drop(("meta", "learner")),
    "rule": _set(("meta", "learner", "rule"), "sarsa"),
    "eta": _set(("meta", "learner", "eta"), 4.0),
    "seed": _set(("meta", "learner", "seed"), -1),
    "no-stream": _drop(("meta", "learner", "stream")),
    "ssd": _set(("meta", "learner", "ssd"), [[0.0, 0.0, 0.0]]),
    "rng": _set(("meta", "learner", "rng"), "0123"),
}


def _files(folder: Path) -> dict[str, tuple[Path, str]]:
    """Each case's file and the Python learner's message for it."""
    out = {}
    for name, change in CASES.items():
        doc = copy.deepcopy(_start())
        doc = change(doc) or doc
        path = folder / f"{name}.json"
        path.write_text(json.dumps(doc, indent=1), encoding="utf-8")
        with pytest.raises(InputError) as caught:
            StreamLearner.load(path)
        out[name] = (path, str(caught.value))
    path = folder / "syntax.json"
    path.write_text('{"format": "steer-policy", "version": 1,,}', encoding="utf-8")
    out["syntax"] = (path, f"{path}: not valid policy JSON (")
    out["missing"] = (folder / "nowhere.json", f"{folder / 'nowhere.json'}: no such policy file")
    return out


@pytest.mark.parametrize("lang", LANGS)
def test_learner_refusals__bad_files(lang: str, tmp_path: Path) -> None:
    """Every bad file: exit 2 and, on standard error, the Python learner's message (syntax: its start)."""
    for name, (path, message) in _files(tmp_path).items():
        done = run_lang(lang, ["0.25 0.5 0.0 0"], policy=path)
        got = done.stderr.strip()
        assert done.returncode == 2 and done.stdout == "", f"{name}: {done.returncode} {got}"
        same = got.startswith(message) if name == "syntax" else got == message
        assert same, f"{name}: {got!r} != {message!r}"


BAD_LINES = {
    "fields": ["0.25 0.5 0"],
    "number": ["0.25 abc 0.0 0"],
    "done": ["0.25 0.5 0.0 0", "0.3 0.5 0.0 3"],
    "first": ["0.25 0.5 0.0 1"],
    "reward": ["0.25 0.5 0.0 0", "0.3 0.5 inf 0"],
    "nan": ["0.25 nan 0.0 0"],
}


@pytest.mark.parametrize("lang", LANGS)
def test_learner_refusals__bad_lines(lang: str, tmp_path: Path) -> None:
    """A bad line: the lines before it answered, then ``line N: <reason>`` as Python says it, exit 2."""
    path = tmp_path / "policy.json"
    path.write_text(json.dumps(_start()), encoding="utf-8")
    for name, lines in BAD_LINES.items():
        out = io.StringIO()
        with pytest.raises(InputError) as caught:
            run(StreamLearner.load(path), lines, out)
        done = run_lang(lang, lines, policy=path)
        assert done.returncode == 2, name
        assert done.stderr.strip() == str(caught.value), name
        assert done.stdout == out.getvalue(), name
