"""Every "would pass" an error suggests names what a user can set: an option or a file's key (issue 27)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from command_helpers import run

from sim.commands.main import build_parser
from sim.scenario.kinds import spec_kinds
from sim.scenario.schema import fields_of

ROOT = Path(__file__).resolve().parents[3]
KEYS = {f.name for cls in spec_kinds().values() for f, _ in fields_of(cls)}  # every scenario file key


def test_suggestions__substeps_error_names_an_option_that_then_passes(tmp_path: Path, capsys) -> None:
    assert run(["race", "learn", "--speed", "3", "--films", "none", "--out", str(tmp_path / "a")]) == 2
    err = capsys.readouterr().err
    m = re.search(r"substeps = (\d+) \(the option --substeps (\d+)\) would pass", err)
    assert m and m.group(1) == m.group(2), err
    argv = ["race", "learn", "--speed", "3", "--substeps", m.group(2), "--budget", "1", "--films", "none",
            "--out", str(tmp_path / "b")]
    assert run(argv) == 0
    capsys.readouterr()
    assert run(["race", "validate", str(tmp_path / "b" / "policy.json"), "--speed", "3", "--substeps",
                m.group(2), "--films", "none", "--out", str(tmp_path / "c")]) == 0
    assert (tmp_path / "c" / "verdict.json").is_file()


def test_suggestions__every_would_pass_in_the_source_names_an_option_or_a_key() -> None:
    """Each message with "would pass" names a ``--option`` of some command (or the file's key beside it)."""
    options = set()
    parser = build_parser()
    stack = [parser]
    while stack:
        p = stack.pop()
        for action in p._actions:
            options.update(o for o in action.option_strings if o.startswith("--"))
            if hasattr(action, "choices") and isinstance(action.choices, dict):
                stack.extend(action.choices.values())
    found = 0
    for path in sorted((ROOT / "sim").rglob("*.py")):
        lines = path.read_text(encoding="utf-8").splitlines()
        for k, line in enumerate(lines):
            if not re.search(r'f"[^"]*would pass', line):  # a message, not a docstring
                continue
            found += 1
            text = " ".join(lines[max(0, k - 2): k + 1])
            named = re.findall(r"--[a-z][\w-]*", text)
            keys = re.findall(r"\b([a-z_]+) = \{", text)  # a scenario file's key, as "car_substeps = {n}"
            assert named or keys, f"{path}:{k + 1}: names no option or key: {line.strip()}"
            assert all(o in options for o in named), f"{path}:{k + 1}: {line.strip()}"
            assert all(key in KEYS for key in keys), f"{path}:{k + 1}: {line.strip()}"
    assert found >= 2


@pytest.mark.parametrize("text", ["(the option --speed)", "(the option --substeps"])
def test_suggestions__options_named_are_options_of_race_learn(text: str) -> None:
    option = re.search(r"--[a-z]+", text).group(0)
    args = build_parser().parse_args(["race", "learn", option, "2"])
    assert getattr(args, option[2:]) is not None
