"""Bug hunt: caravan, race, render, watch, reproduce, bench on edge input (one line, exit 2, no traceback)."""

from pathlib import Path

import pytest

from sim.commands.main import main
from sim.record import save_record
from sim.render.synthetic import caravan_run, caravan_scene


def _one_line_error(capsys, *words: str) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for word in words:
        assert word in err, err
    return err


@pytest.fixture()
def learning_record(tmp_path: Path) -> Path:
    runs = [(f"episode {e}", caravan_run(6 + 2 * e, gain=0.5 * e)) for e in (0, 1)]
    return save_record(tmp_path / "learn.json", "learning", caravan_scene(), runs,
                       {"lengths": [6, 8], "title": "synthetic"})


@pytest.mark.parametrize("command", ["reproduce", "bench"])
def test_hunt__only_matching_nothing_exits_2_and_keeps_the_report(command, tmp_path, capsys):
    name = "REPRODUCTION.md" if command == "reproduce" else "BENCH.md"
    (tmp_path / name).write_text("an earlier report\n")
    assert main([command, "--quick", "--only", "no-such-thing", "--out", str(tmp_path)]) == 2
    _one_line_error(capsys, "--only", "no-such-thing")
    assert (tmp_path / name).read_text() == "an earlier report\n"


def test_hunt__render_output_under_a_file_exits_2(tmp_path, learning_record, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    assert main(["render", str(learning_record), "--max-frames", "2", "-o", str(blocker / "out.gif")]) == 2
    _one_line_error(capsys, str(blocker))
    folder = tmp_path / "folder.gif"
    folder.mkdir()
    assert main(["render", str(learning_record), "--max-frames", "2", "-o", str(folder)]) == 2
    _one_line_error(capsys, "is a folder")
