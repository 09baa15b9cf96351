"""The malformed-policy contract (GUIDE.md, "What every runner refuses") on a corpus of hostile files.

All five runners (learners/policy_runner.py and the C, C#, GDScript and JavaScript ones) give the
same answer for every file: the same refusal message, or the same actions for the same probe
states, greedy and expected. The four languages read the whole corpus in one process each
(``run --each``). The Python runner raises only ``ValueError``; ``Policy.load`` (what ``steer
policy export`` reads with) refuses every file the runners refuse; an export of every file
``Policy.load`` accepts runs no command and holds no control character.
"""

import subprocess

import pytest
from hostile_names import CANARY
from hostile_policies import corpus
from runners_harness import LANGS, run
from test_runners__export_hostile import _control_characters, _sh_tools

from learners.errors import InputError
from learners.policy import Policy
from learners.policy_runner import PolicyRunner
from learners.runners.export import export

PROBES = (0.0, -1e300, 1e300, 0.5, -0.5)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hostile")
    canary = folder / "canary"
    paths = []
    for i, (name, data) in enumerate(corpus()):
        path = folder / f"p{i:03d}.json"
        path.write_bytes(data.replace(CANARY.encode(), str(canary).encode()))
        paths.append((name, path))
    (folder / "folder.json").mkdir()
    paths += [("a folder", folder / "folder.json"), ("no such file", folder / "missing.json")]
    return canary, paths


def _python(path, expected: bool) -> str:
    try:
        runner = PolicyRunner(path, expected=expected)
    except ValueError as error:
        return f"refused {error}"
    return "ok " + " ".join(repr(runner.decide([x] * len(runner.edges))) for x in PROBES)


def test_runners__corpus_is_hostile_enough(files):
    _, paths = files
    answers = [_python(p, False) for _, p in paths]
    refused = [a for a in answers if a.startswith("refused")]
    assert len(paths) >= 50 and len(refused) >= 50 and len(answers) - len(refused) >= 25
    kinds = {a.split(": ", 1)[1] if ": " in a else a for a in refused}
    assert len(kinds) >= 15, kinds  # many different refusals, not one message many times


def test_runners__python_runner_raises_only_value_error(files):
    _, paths = files
    for name, path in paths:
        for expected in (False, True):
            try:
                PolicyRunner(path, expected=expected)
            except ValueError as error:
                text = str(error)
                assert text.startswith(f"{path}: ") and "\n" not in text, (name, text)
                assert all(ch.isprintable() for ch in text), (name, text)


@pytest.mark.parametrize("lang", LANGS)
def test_runners__every_language_agrees_with_python_on_the_corpus(lang, files, exported):
    canary, paths = files
    folder = exported(lang)
    for mode in ((), ("--expected",)):
        want = [_python(p, bool(mode)) for _, p in paths]
        got = run(folder, [str(p) for _, p in paths], "--each", *mode)
        assert got.returncode == 0 and got.stderr == "", got.stderr[-2000:]
        lines = got.stdout.splitlines()
        bad = [f"{name}: got {g!r}, want {w!r}" for (name, _), g, w in zip(paths, lines, want, strict=False)
               if g != w]
        assert len(lines) == len(want) and not bad, f"{len(bad)} differ: " + "\n".join(bad[:8])
    assert not canary.exists()


def test_runners__policy_load_refuses_what_the_runners_refuse(files):
    _, paths = files
    for _, path in paths:
        if _python(path, False).startswith("refused"):
            with pytest.raises(InputError):
                Policy.load(path)


def test_runners__corpus_exports_run_nothing_and_hold_no_control_character(files, tmp_path):
    canary, paths = files
    bin_ = _sh_tools(tmp_path)
    exported = 0
    for i, (name, path) in enumerate(paths):
        try:
            Policy.load(path)
        except InputError:
            continue
        for lang in LANGS:
            out = tmp_path / f"e{i}{lang}"
            for f in export(path, lang, out):
                assert _control_characters(f.read_bytes()) == [], (name, f.name)
            n = len(Policy.load(path).grid.axes)
            done = subprocess.run(["sh", str(out / "run")], input=" ".join(["0"] * n) + "\n", text=True,
                                  capture_output=True, timeout=60, env={"PATH": str(bin_)}, cwd=tmp_path,
                                  check=False)
            assert done.returncode == 127, (name, done.stderr)
        exported += 1
    assert exported >= 20 and not canary.exists()
