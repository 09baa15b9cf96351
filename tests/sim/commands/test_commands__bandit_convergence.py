import pytest

from sim.commands import bandit_convergence as convergence
from sim.commands.main import main
from sim.registry import RunContext


def run(argv):
    try:
        return main(argv)
    except SystemExit as exit_:
        return exit_.code


@pytest.mark.parametrize("argv", [
    ["bandit", "pmsmmpm", "--means", "4"],
    ["bandit", "pmsmmpm", "--means", "4", "3", "--sds", "1", "0"],
    ["bandit", "pmsmmpm", "--means", "4", "3", "--sds", "1", "-1"],
    ["bandit", "pmsmmpm", "--means", "4", "3", "--sds", "1", "1", "1"],
    ["bandit", "trace", "--means", "4", "3", "--sds", "1"],
    ["bandit", "stop", "--delta", "1.5"],
    ["bandit", "stop", "--means", "1"],
    ["bandit", "stop", "--means", "1", "2", "--sds", "1"],
    ["bandit", "kpath", "--means", "1"],
    ["bandit", "stop", "--delta", "0"],
    ["bandit", "kpath", "--delta", "1"],
    ["bandit", "kpath", "--contour-variances", "1", "-4"],
])
def test_cli__bad_input_one_line_exit_2(argv, capsys, tmp_path):
    assert run([*argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err and len(err.splitlines()) == 1
    assert "Traceback" not in err


def test_cli__pmsmmpm_prints_both_probabilities(capsys, tmp_path):
    argv = ["bandit", "pmsmmpm", "--means", "4", "3", "3", "--sds", "1", "1", "1"]
    assert run([*argv, "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "0.63370205" in out and "0.76024994" in out
    assert (tmp_path / "fig_2_11_1_2.png").stat().st_size > 1000


def test_cli__table_2_11_1(capsys, tmp_path):
    assert run(["bandit", "pmsmmpm", "--table-2-11-1", "--out", str(tmp_path)]) == 0
    text = (tmp_path / "table_2_11_1.md").read_text()
    assert "**no**" not in text and "[-8, 8]" in text


def test_cli__stop_small_run_is_deterministic(tmp_path):
    argv = ["bandit", "stop", "--table", "2.17.3", "--epochs", "20", "--horizon", "500"]
    assert run([*argv, "--out", str(tmp_path / "a")]) == 0
    assert run([*argv, "--out", str(tmp_path / "b")]) == 0
    for name in ("stop_1.md", "stop_3.md", "fig_2_15_1.png"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    assert "Table 2.17.3" in (tmp_path / "a" / "stop_1.md").read_text()


def test_cli__trace_and_kpath(tmp_path, capsys):
    assert run(["bandit", "trace", "--horizon", "60", "--out", str(tmp_path)]) == 0
    assert run(["bandit", "kpath", "--horizon", "400", "--epochs", "20", "--stat-horizon", "1500",
                "--out", str(tmp_path)]) == 0
    for name in ("fig_2_14_1.png", "fig_2_14_2.png", "fig_2_19_1.png", "fig_2_20_1.png", "fig_2_20_2.png",
                 "fig_2_20_epochs.png", "kpath.md", "trace.md"):
        assert (tmp_path / name).stat().st_size > 200
    assert "η-UCB need fewer plays" in (tmp_path / "kpath.md").read_text()


def test_cli__demo_step_and_bench_rows(tmp_path):
    (step,) = convergence.DEMO
    paths = step.run(RunContext(seed=1, out=tmp_path, quick=True))
    assert all(p.exists() for p in paths)
    rows = convergence.BENCHMARKS[0].run(True)
    assert [r.unit for r in rows] == ["ms", "ms/call"]
    assert all(r.value > 0 and r.baseline_value > 0 for r in rows)


def test_cli__stop_custom_setting(tmp_path, capsys):
    argv = ["bandit", "stop", "--means", "1", "0", "--epochs", "30", "--out", str(tmp_path)]
    assert run(argv) == 0
    assert "optx" in (tmp_path / "stop_1.md").read_text()
