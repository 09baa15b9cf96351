"""``steer bandit compare`` / ``sweep``: tiny end-to-end runs, same bytes, bad options exit 2."""

import pytest
from command_helpers import one_line_error, run

from learners.bandits.catalog import thesis_value
from sim.commands import bandit
from sim.commands.main import main


def cli(args):
    try:
        return main(args)
    except SystemExit as stop:  # argparse's own errors
        return stop.code


@pytest.mark.parametrize("args", [["--epochs", "-5"], ["--epochs", "0"], ["--rules", "ucb,bogus"],
                                  ["--epsilon", "1.5"], ["--epsilon", "-0.1"], ["--tau", "0"],
                                  ["--tau", "-1"], ["--plays", "x"], ["--round-robin", "-1"]])
def test_bandit__compare_bad_options_exit_2(args, capsys, tmp_path):
    assert cli(["bandit", "compare", *args, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "error" in err


def test_bandit__sweep_bad_rule_exit_2(capsys, tmp_path):
    assert cli(["bandit", "sweep", "--rules", "greedy,zzz", "--out", str(tmp_path)]) == 2
    assert "unknown rule 'zzz'" in capsys.readouterr().err


def test_bandit__compare_tiny_run_same_bytes(tmp_path, capsys):
    outs = [tmp_path / "a", tmp_path / "b"]
    executors = (["--executor", "inprocess"], ["--executor", "process", "--workers", "2"])
    for out, options in zip(outs, executors, strict=True):  # here, then in two workers: same bytes
        assert cli(["bandit", "compare", "--epochs", "12", "--plays", "40", "--window", "10",
                    "--rules", "ucb,rc,pursuit,egreedy,constant-alpha,softmax,greedy",
                    "--round-robin", "1", *options, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "| UCB |" in printed and "| greedy |" in printed
    for name in ("table.md", "optimal.png", "exploration.png"):
        assert (outs[0] / name).read_bytes() == (outs[1] / name).read_bytes()


def test_bandit__thesis_values_by_plays():
    assert thesis_value("rc", {}, 10000) == (96.0, "Table 2.7.1")
    assert thesis_value("softmax", {"tau": 0.1}, 10000) == (64.0, "Table 2.7.1")
    assert thesis_value("softmax", {"tau": 0.5}, 10000) is None  # not the table's parameters
    assert thesis_value("rc", {"alpha": 0.1, "beta": 0.05}, 1000) == (70, "Appendix 0")
    assert thesis_value("egreedy", {}, 5000) is None


def test_bandit__compare_table_rows(tmp_path):
    s = bandit.Settings(rules=["egreedy", "greedy"], epochs=5, plays=1000, window=100)
    table, files = bandit.compare(s, tmp_path)
    assert [r.thesis for r in table.rows] == [81, None]  # Appendix 0 has ε = 0.1 at T = 1000
    assert table.rows[0].tolerance == 3.0 and table.rows[0].within is not None
    assert all(f.exists() for f in files)


def test_bandit__sweep_tiny_run(tmp_path, capsys):
    assert cli(["bandit", "sweep", "--epochs", "10", "--plays", "200", "--window", "20",
                "--rules", "softmax,rc", "--out", str(tmp_path)]) == 0
    text = (tmp_path / "table.md").read_text()
    assert "not run" in text  # τ = 0
    assert "τ = 0.1" in text  # the RC reading evidence table
    assert (tmp_path / "parameter-study.png").stat().st_size > 1000


def test_bandit__registered_for_reproduce_bench_demo():
    assert {r.order for r in bandit.REPRODUCTIONS} == {201, 207, 1000}
    assert bandit.BENCHMARKS and bandit.DEMO[0].order == 10


@pytest.mark.parametrize("argv", [
    ["bandit", "compare", "--rules", "greedy", "--plays", "10", "--epochs", "1000000000000"],
    ["bandit", "compare", "--rules", "greedy", "--epochs", "2", "--plays", "1000000000000"],
    ["bandit", "compare", "--rules", "greedy", "--epochs", "2", "--plays", "10", "--arms", "1000000000000"],
    ["bandit", "sweep", "--rules", "ucb", "--plays", "10", "--epochs", "1000000000000"],
    ["bandit", "stop", "--means", "1", "0", "--epochs", "1000000000000", "--horizon", "30"],
    ["bandit", "stop", "--means", "1", "0", "--epochs", "2", "--horizon", "1000000000000"],
    ["bandit", "trace", "--horizon", "1000000000000"],
    ["bandit", "kpath", "--horizon", "1000000000000"],
    ["bandit", "kpath", "--horizon", "20", "--epochs", "1000000000000"],
])
def test_hunt__huge_run_sizes_one_line_exit_2(argv, capsys, tmp_path):
    """MemoryError tracebacks (or a spawn of 10¹² seed sequences) before: now a one-line error."""
    assert run([*argv, "--out", str(tmp_path)]) == 2
    one_line_error(capsys)


@pytest.mark.parametrize("command", ["compare", "sweep"])
def test_hunt__one_arm_names_the_option(command, capsys, tmp_path):
    argv = ["bandit", command, "--arms", "1", "--epochs", "2", "--plays", "5"]
    assert run([*argv, "--out", str(tmp_path)]) == 2
    assert "--arms" in one_line_error(capsys)


@pytest.mark.parametrize("rule", ["greedy", "ucb,greedy"])
def test_hunt__sweep_rule_without_appendix0_cells(rule, capsys, tmp_path):
    """sweep --rules greedy wrote an empty table and plot with exit 0; now a one-line error."""
    argv = ["bandit", "sweep", "--rules", rule, "--epochs", "2", "--plays", "5"]
    assert run([*argv, "--out", str(tmp_path / "out")]) == 2
    assert "--rules" in one_line_error(capsys)
    assert not (tmp_path / "out" / "table.md").exists()


def test_hunt__compare_description_follows_arms(capsys):
    """The description said '10-armed' while --arms sets A."""
    assert run(["bandit", "compare", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "10-armed" not in text and "A-armed bandits (--arms" in text


@pytest.mark.parametrize("command", ["compare", "sweep"])
def test_hunt__one_epoch_tables_have_no_nan(command, tmp_path):
    """With --epochs 1 every note read '±nan SE'."""
    argv = ["bandit", command, "--epochs", "1", "--plays", "5", "--rules", "ucb,egreedy"]
    assert run([*argv, "--out", str(tmp_path)]) == 0
    text = (tmp_path / "table.md").read_text()
    assert "nan" not in text and "no SE with X = 1" in text
