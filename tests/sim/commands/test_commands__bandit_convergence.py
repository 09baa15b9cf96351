import pytest
from command_helpers import one_line_error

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


@pytest.mark.parametrize("argv", [
    ["bandit", "pmsmmpm", "--means", "1e300", "1e-300", "--sds", "1e-300", "1e300"],
    ["bandit", "pmsmmpm", "--means", "1e308", "1e308", "--sds", "1e308", "1e308"],
    ["bandit", "kpath", "--contour-dq", "1e-300", "--horizon", "10"],
])
def test_hunt__extreme_numbers_one_line_exit_2(argv, capsys, tmp_path):
    assert run([*argv, "--out", str(tmp_path)]) == 2
    one_line_error(capsys)


def test_hunt__trace_when_no_epoch_stops(capsys, tmp_path):
    """δ so small that no epoch of the 200-epoch spread stops: the table says so, no IndexError."""
    argv = ["bandit", "trace", "--means", "1", "0.99", "--sds", "1", "1", "--delta", "1e-9",
            "--horizon", "20"]
    assert run([*argv, "--out", str(tmp_path)]) == 0
    text = (tmp_path / "trace.md").read_text()
    assert "no epoch stopped" in text
    # the one path did not stop either: its rows say so (they read t_x = 0 and nan before)
    assert text.count("no stop by T = 20") == 3 and "nan" not in text


def test_hunt__kpath_unreached_is_not_zero_plays(capsys, tmp_path):
    """With T too short to reach P21 ≥ 1 − δ, the one-path table must not report 0 plays."""
    assert run(["bandit", "kpath", "--horizon", "10", "--out", str(tmp_path)]) == 0
    rows = [line for line in (tmp_path / "kpath.md").read_text().splitlines() if "one seeded path" in line]
    assert len(rows) == 4
    for row in rows:
        cells = [c.strip() for c in row.split("|")]
        assert cells[4] == "not reached by T = 10", row


@pytest.mark.parametrize("argv", [
    ["bandit", "stop", "--sds", "1", "1", "--epochs", "2", "--horizon", "30"],
    ["bandit", "stop", "--means", "1", "0", "--table", "2.16.1", "--epochs", "2", "--horizon", "30"],
])
def test_hunt__stop_ignored_options_are_errors(argv, capsys, tmp_path):
    """--sds without --means, and --table with --means, were silently ignored."""
    assert run([*argv, "--out", str(tmp_path / "out")]) == 2
    one_line_error(capsys)
    assert not (tmp_path / "out").exists()


def test_hunt__kpath_epochs_none_reached_no_report_warnings(tmp_path):
    """No epoch reaches P21 ≥ 1 − δ by T: the grid says so without numpy 'Mean of empty slice' warnings."""
    import warnings

    argv = ["bandit", "kpath", "--horizon", "10", "--epochs", "1", "--stat-horizon", "10"]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert run([*argv, "--out", str(tmp_path)]) == 0
    assert not [w for w in caught if w.filename.endswith("bandit_reports/kpath.py")]
    assert "| UCB | — | — | — | — | 1 | 10 | nan % | nan |" in (tmp_path / "kpath.md").read_text()


def test_hunt__kpath_help_units(capsys):
    assert run(["bandit", "kpath", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "η values compared with UCB in the --epochs statistics [plays]" in text


def test_hunt__trace_spread_row_states_its_own_horizon(tmp_path):
    """The 200-epoch spread always plays to T = 2000, whatever --horizon: the row must say so."""
    assert run(["bandit", "trace", "--horizon", "30", "--out", str(tmp_path)]) == 0
    assert "2.14.1, 200 epochs, T = 2000" in (tmp_path / "trace.md").read_text()


@pytest.mark.parametrize(("argv", "option"), [
    (["--horizon", "20", "--epochs", "3", "--stat-horizon", "3"], "--stat-horizon"),
    (["--horizon", "2"], "--horizon"),
])
def test_hunt__kpath_checks_options_before_writing(argv, option, capsys, tmp_path):
    """A short T failed after Figures 2.19.1–2.20.2 were written, naming --horizon for --stat-horizon."""
    assert run(["bandit", "kpath", *argv, "--out", str(tmp_path / "out")]) == 2
    assert one_line_error(capsys).startswith(f"steer: error: {option}:")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("command", [
    ["bandit", "stop", "--means", "1", "0", "--epochs", "2", "--horizon", "30"],
    ["bandit", "kpath", "--horizon", "30"],
])
def test_hunt__delta_below_double_precision(command, capsys, tmp_path):
    """δ = 1e-300: 1 − δ == 1, and the error blamed ΔQ."""
    assert run([*command, "--delta", "1e-300", "--out", str(tmp_path)]) == 2
    assert "error: argument --delta: must be a number in [1e-15, 1), got 1e-300" in one_line_error(capsys)
