"""`steer bench`: options on edge input."""

from sim.commands.main import main


def test_hunt__bench_out_a_file_exits_2_before_measuring(tmp_path, capsys):
    blocker = tmp_path / "BENCH.md"
    blocker.write_text("x")
    assert main(["bench", "--quick", "--only", "render", "--out", str(blocker)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""  # no "… render" line: nothing was measured
    assert captured.err.count("\n") == 1 and "is a file, not a folder" in captured.err
