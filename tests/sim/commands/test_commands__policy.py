"""`steer policy show|decide` and `steer tabular self-transition`: bad files and extreme options."""

import pytest
from command_helpers import one_line_error, run, small_policy


@pytest.mark.parametrize("command", [["policy", "show"], ["policy", "decide"]])
def test_hunt__policy_file_not_utf8(command, capsys, tmp_path):
    path = tmp_path / "policy.json.gz"
    path.write_bytes(b"\x1f\x8b\x08\x00 not text")
    values = ["0.1", "1"] if command[1] == "decide" else []
    assert run([*command, str(path), *values]) == 2
    assert "policy.json.gz" in one_line_error(capsys)


@pytest.mark.parametrize("option", [
    ["--speed", "1e308"], ["--dt", "1e-300", "--width", "1e300", "--model", "exact"],
    ["--nd", "1" + "0" * 400],
    ["--nv", "100000000000"],
])
def test_hunt__self_transition_extreme_scales(option, capsys):
    """NaN cells, ZeroDivisionError, OverflowError or a 745 GiB allocation before: now exit 2, one line."""
    assert run(["tabular", "self-transition", *option]) == 2
    one_line_error(capsys)


@pytest.mark.parametrize("command", [["policy", "show"], ["policy", "decide"]])
def test_hunt__policy_count_beyond_int64(command, capsys, tmp_path):
    """A visit count of 10³⁰ raised OverflowError (numpy int64) with a traceback."""
    import json

    path = small_policy(tmp_path)
    doc = json.loads(path.read_text())
    doc["counts"][0][0] = 10**30
    path.write_text(json.dumps(doc))
    values = ["0.1", "1"] if command[1] == "decide" else []
    assert run([*command, str(path), *values]) == 2
    assert "counts[0]" in one_line_error(capsys)


def test_hunt__policy_show_on_another_commands_json(capsys, tmp_path):
    """run.json of a bandit run given as a policy: say it is not a policy file (not just 'missing key')."""
    argv = ["bandit", "compare", "--epochs", "2", "--plays", "5", "--rules", "ucb"]
    assert run([*argv, "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    assert run(["policy", "show", str(tmp_path / "run.json")]) == 2
    assert "not a steer-policy file" in one_line_error(capsys)
