"""`steer reproduce` (and `bench`, which shares its `--only`): options on edge input."""

import pytest
from command_helpers import one_line_error_with

from sim.commands.main import main


@pytest.mark.parametrize("command", ["reproduce", "bench"])
def test_hunt__only_matching_nothing_exits_2_and_keeps_the_report(command, tmp_path, capsys):
    name = "REPRODUCTION.md" if command == "reproduce" else "BENCH.md"
    (tmp_path / name).write_text("an earlier report\n")
    assert main([command, "--quick", "--only", "no-such-thing", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "--only", "no-such-thing")
    assert (tmp_path / name).read_text() == "an earlier report\n"
