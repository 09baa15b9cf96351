"""Bounds on counts given as options, and one-line messages (issue 19, cases 6, 7, 8 and 9)."""

import json

import pytest
from command_helpers import one_line_error_with, race_policy, run, run_bounded


@pytest.mark.parametrize("argv", [
    ["race", "learn", "--episodes", "1000000000000000000"],
    ["caravan", "learn", "--episodes", "1000000000000"],
    ["caravan", "learn", "--epochs", "1e12"],
    ["caravan", "transfer", "--epochs", "1e12"],
    ["caravan", "validate", "policy.json", "--steps", "1e12"],
    ["render", "record.json", "--max-frames", "1e26"],
    ["bandit", "compare", "--epochs", "1e12"],
])
def test_commands__huge_counts_are_one_line(capsys, argv):
    assert run(argv) == 2
    one_line_error_with(capsys, "must be an integer in")


def test_commands__whole_numbers_in_e_notation_are_taken(capsys):
    from sim.commands.common import positive_int

    assert positive_int("1e3") == 1000
    with pytest.raises(Exception, match="expected"):
        positive_int("1.5")


def test_commands__race_validate_checks_the_policys_actions(tmp_path, capsys):
    path = race_policy(tmp_path / "policy.json", 0.5, 1.0)
    doc = json.loads(path.read_text())
    doc["actions"]["values"] = [-1e300, 0.0, 1e300]
    path.write_text(json.dumps(doc))
    assert run(["race", "validate", str(path), "--out", str(tmp_path / "o")]) == 2
    one_line_error_with(capsys, "actions", "--experiment")


def test_commands__empty_track_name_is_an_error(tmp_path, capsys):
    assert run(["race", "learn", "", "--episodes", "1", "--out", str(tmp_path / "o")]) == 2
    one_line_error_with(capsys, "track")


def test_commands__policy_show_escapes_control_characters(tmp_path, capsys):
    from command_helpers import small_policy

    path = small_policy(tmp_path)
    doc = json.loads(path.read_text())
    doc["actions"]["name"] = "\x1b[2J\x1b]0;pwned\x07Δα"
    doc["meta"] = {"scenario": "a\rb\x00c"}
    path.write_text(json.dumps(doc))
    assert run(["policy", "show", str(path)]) == 0
    out = capsys.readouterr().out
    assert "\x1b" not in out and "\x07" not in out and "\r" not in out and "\x00" not in out
    assert "\\x1b" in out and "Δα" in out


def test_commands__ascii_output_does_not_crash(tmp_path):
    from command_helpers import small_policy

    path = small_policy(tmp_path)
    status, err = run_bounded(["policy", "show", path], env={"PYTHONIOENCODING": "ascii"})
    assert status == 0 and "Traceback" not in err, err
    missing = tmp_path / "missing-é.json"
    status, err = run_bounded(["policy", "show", missing], env={"PYTHONIOENCODING": "ascii"})
    assert status == 2 and err.count("\n") == 1 and "Traceback" not in err, err


def test_commands__full_disk_names_the_path(tmp_path, monkeypatch):
    import errno
    from pathlib import Path

    from learners import atomic

    def full(self, data):
        raise OSError(errno.ENOSPC, "No space left on device")
    monkeypatch.setattr(Path, "write_bytes", full)
    with pytest.raises(OSError) as info:
        atomic.write_bytes(tmp_path / "policy.json", b"{}")
    assert info.value.filename == str(tmp_path / "policy.json") and info.value.errno == errno.ENOSPC
    assert list(tmp_path.iterdir()) == []
