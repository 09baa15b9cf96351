"""Resume identity covers every input file by content (issue 24.3): edit one between interrupt and --resume.

Each command that keeps tasks and takes a file is interrupted after its first task, one of its
files is edited (a comment, a trailing blank: the same meaning, other bytes), and ``--resume``
must be refused in one line naming that file, exit 2. Every option or argument naming a file
is made by ``sim.commands.common.input_file`` (checked over the whole parser), which is what
makes ``settings_of`` hash it: a new file option is covered by construction.
"""

import argparse
import shutil
from pathlib import Path

import pytest
from command_helpers import SCENARIOS, TINY_CARAVAN, race_policy, run
from executors_helpers import interrupt_second_task

from sim.commands.common import InputFile, input_file
from sim.commands.main import build_parser
from sim.commands.runs import RUN_ONLY, settings_of


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """Copies of every kind of file a command takes, in one folder (a caravan policy learnt once)."""
    root = tmp_path_factory.mktemp("inputs")
    for kind, name in (("tracks", "thesis"), ("rigs", "thesis_caravan"), ("surfaces", "wet"),
                       ("experiments", "race_thesis")):
        shutil.copy(SCENARIOS / kind / f"{name}.toml", root / f"{name}.toml")
    tiny = TINY_CARAVAN.replace('rig = "thesis_caravan"', 'rig = "thesis_caravan.toml"')
    (root / "tiny.toml").write_text(tiny)
    race_policy(root / "race.json", width=0.5, speed=1.0)
    assert run(["caravan", "learn", "--experiment", str(root / "tiny.toml"), "--protocol", "thesis",
                "--no-films", "--out", str(root / "learnt")]) == 0
    shutil.copy(root / "learnt" / "policy.json", root / "caravan.json")
    return root


TINY = ["--experiment", "{tiny.toml}"]
# (command with its cheapest settings, the file edited); {name} is a file of the fixture's folder
CASES = [
    (["race", "learn", "{thesis.toml}", "--episodes", "15", "--films", "none"], "thesis.toml"),
    (["race", "learn", "--experiment", "{race_thesis.toml}", "--episodes", "15", "--films", "none"],
     "race_thesis.toml"),
    (["race", "learn", "--surface", "{wet.toml}", "--episodes", "15", "--films", "none"], "wet.toml"),
    (["race", "robustness", "{race.json}", "--speeds", "1", "--grips", "0.9,0.5", "--no-films"], "race.json"),
    (["race", "transfer", "{thesis.toml}", "--episodes", "5", "--seeds", "1"], "thesis.toml"),
    (["race", "reliability", "{thesis.toml}", "--rules", "egreedy", "--seeds", "2", "--budget", "5"],
     "thesis.toml"),
    (["caravan", "learn", *TINY, "--no-films"], "tiny.toml"),
    (["caravan", "learn", *TINY, "--rig", "{thesis_caravan.toml}", "--no-films"], "thesis_caravan.toml"),
    (["caravan", "learn", *TINY, "--surface", "{wet.toml}", "--no-films"], "wet.toml"),
    (["caravan", "robustness", "{caravan.json}", *TINY, "--speeds", "1", "--grips", "0.9,0.5", "--no-films"],
     "caravan.json"),
    (["caravan", "transfer", *TINY, "--epochs", "1"], "thesis_caravan.toml"),  # named by tiny.toml
    (["caravan", "reliability", *TINY, "--rules", "egreedy", "--seeds", "1", "--protocol", "thesis"],
     "tiny.toml"),
    (["baselines", "race", "{thesis.toml}", "--learners", "sarsa", "--budget", "200", "--eval-every", "100",
      "--seeds", "2"], "thesis.toml"),
    (["baselines", "caravan", "{thesis_caravan.toml}", "--learners", "sarsa", "--budget", "200",
      "--eval-every", "100", "--seeds", "2"], "thesis_caravan.toml"),
]


@pytest.mark.parametrize(("argv", "edited"), CASES, ids=[f"{' '.join(a[:2])}:{e}" for a, e in CASES])
def test_store__input_file_edited_before_resume_is_refused(files, argv, edited, tmp_path, monkeypatch,
                                                          capsys):
    work = tmp_path / "in"
    shutil.copytree(files, work, ignore=shutil.ignore_patterns("learnt"))
    argv = [str(work / a[1:-1]) if a.startswith("{") else a for a in argv]
    argv = [*argv, "--out", str(tmp_path / "out")]
    undo = interrupt_second_task(monkeypatch)
    assert run(argv) == 130
    undo()
    capsys.readouterr()
    path = work / edited
    path.write_text(path.read_text() + ("\n" if path.suffix == ".json" else "\n# an edit\n"))
    assert run([*argv, "--resume"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert f"{path} changed since the tasks kept" in err, err
    assert len(list((tmp_path / "out").glob(".tasks/*/*.npz"))) == 1  # nothing ran before the refusal


def test_store__unedited_files_resume(files, tmp_path, monkeypatch, capsys):
    argv = ["caravan", "learn", "--experiment", str(files / "tiny.toml"), "--surface",
            str(files / "wet.toml"), "--no-films", "--out", str(tmp_path / "out")]
    undo = interrupt_second_task(monkeypatch)
    assert run(argv) == 130
    undo()
    assert run([*argv, "--resume"]) == 0


def _actions(parser: argparse.ArgumentParser, path=()):
    """(command words, action) of every option and argument of every command."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _actions(sub, (*path, name))
        else:
            yield path, action


FILE_WORDS = ("file", "toml", "json", "record", "policy")


def test_store__every_file_option_is_an_input_file():
    """An option naming a file to read is made by input_file (so resume hashes it); none is a bare Path.

    ``steer scenario`` (check, preview, reference) and ``steer evaluate`` keep no tasks, so have nothing
    to resume.
    """
    missed, found = [], 0
    for path, action in _actions(build_parser()):
        if hasattr(action.type, "input_kind"):
            found += 1
            continue
        text = f"{action.help or ''} {action.metavar or ''}".lower()
        named = action.choices is None and action.nargs != 0 and any(w in text for w in FILE_WORDS)
        no_tasks = bool(path) and path[0] in ("scenario", "evaluate")
        if action.dest not in ("out", "output", "help", "save") and not no_tasks and (
                action.type is Path or action.type in (None, str) and named):
            missed.append(f"{' '.join(path)} {action.dest}")
    assert missed == [] and found >= 30


def test_store__settings_hash_every_input_file_kind(tmp_path):
    """A value of any file kind (one a later command may add too) is hashed by content."""
    for kind in ("policy", "record", "cars", "tracks"):
        path = tmp_path / f"{kind}.x"
        path.write_text("a = 1\n")
        args = argparse.Namespace(thing=[input_file(kind)(str(path))], out=tmp_path, **{RUN_ONLY: ()})
        before = settings_of(args)
        assert isinstance(args.thing[0], InputFile) and list(before["files"]) == [str(path)]
        path.write_text("a = 1 \n")
        assert settings_of(args) != before


def test_store__a_cycle_of_references_is_hashed_once(tmp_path):
    (tmp_path / "a.toml").write_text('kind = "caravan-experiment"\nrig = "../x/b.toml"\n')
    (tmp_path.parent / "x").mkdir(exist_ok=True)
    (tmp_path.parent / "x" / "b.toml").write_text(f'kind = "rig"\nexperiment = "{tmp_path / "a.toml"}"\n')
    args = argparse.Namespace(experiment=input_file("experiments")(str(tmp_path / "a.toml")))
    assert len(settings_of(args)["files"]) == 2
