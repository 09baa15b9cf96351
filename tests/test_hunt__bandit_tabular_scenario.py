"""Bug hunt: bandit, tabular, policy and scenario commands on edge input (one-line errors, exit 2)."""

import numpy as np
import pytest

from learners.aggregation import ActionSet, Axis, Grid
from learners.policy import Policy
from learners.policy_runner import PolicyRunner
from sim.commands.main import main


def run(argv):
    try:
        return main(argv)
    except SystemExit as exit_:
        return exit_.code


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert err and len(err.splitlines()) == 1, err
    assert "Traceback" not in err
    return err




@pytest.mark.parametrize("argv", [
    ["bandit", "pmsmmpm", "--means", "1e300", "1e-300", "--sds", "1e-300", "1e300"],
    ["bandit", "pmsmmpm", "--means", "1e308", "1e308", "--sds", "1e308", "1e308"],
    ["bandit", "kpath", "--contour-dq", "1e-300", "--horizon", "10"],
])
def test_hunt__extreme_numbers_one_line_exit_2(argv, capsys, tmp_path):
    assert run([*argv, "--out", str(tmp_path)]) == 2
    one_line_error(capsys)



@pytest.mark.parametrize("sd", [1e-4, 1e-8, 1e-50])
def test_hunt__pmsmmpm_thesis_range_narrow_sample_means(sd):
    """[-8, 8] holds all the mass of N(0.5σ, σ) and N(0, σ): the thesis-range value equals the whole line."""
    from learners.convergence.pmsmmpm import pmsmmpm

    whole = pmsmmpm([0.5 * sd, 0.0], [sd, sd])
    assert pmsmmpm([0.5 * sd, 0.0], [sd, sd], bounds=(-8.0, 8.0)) == pytest.approx(whole, abs=1e-9)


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


def _policy(tmp_path, actions=(-10.0, 0.0, 10.0)):
    grid = Grid([Axis("d", "m", (0.0, 0.25, 0.5)), Axis("v", "m/s", (float("-inf"), 0.0, float("inf")))])
    q = np.zeros((4, len(actions)))
    q[1, -1] = 1.0
    return Policy(grid, ActionSet("Δα", "°", actions), q, np.ones(q.shape, dtype=np.int64)).save(
        tmp_path / "policy.json")


@pytest.mark.parametrize("command", [["policy", "show"], ["policy", "decide"]])
def test_hunt__policy_file_not_utf8(command, capsys, tmp_path):
    path = tmp_path / "policy.json.gz"
    path.write_bytes(b"\x1f\x8b\x08\x00 not text")
    values = ["0.1", "1"] if command[1] == "decide" else []
    assert run([*command, str(path), *values]) == 2
    assert "policy.json.gz" in one_line_error(capsys)


def test_hunt__expected_action_matches_runner(tmp_path):
    """Policy.expected_action and the runner's expected value agree exactly (−10, 0, 10 tied → 0)."""
    pol = Policy.load(_policy(tmp_path))
    runner = PolicyRunner(tmp_path / "policy.json", expected=True)
    for s, raw in enumerate(([0.1, -1.0], [0.1, 1.0], [0.3, -1.0], [0.3, 1.0])):
        assert pol.expected_action(s) == runner.decide(raw)
    assert pol.expected_action(0) == 0.0


@pytest.mark.parametrize("command", [["scenario", "preview", "thesis"], ["scenario", "reference"]])
@pytest.mark.parametrize("where", ["folder", "under_a_file"])
def test_hunt__scenario_output_not_writable(command, where, capsys, tmp_path):
    """-o naming a folder, or a path under a plain file: one-line error, exit 2, nothing written."""
    (tmp_path / "file").write_text("keep")
    (tmp_path / "out.png").mkdir()
    target = tmp_path / "out.png" if where == "folder" else tmp_path / "file" / "out.png"
    assert run([*command, "-o", str(target)]) == 2
    assert "--output" in one_line_error(capsys)
    assert (tmp_path / "file").read_text() == "keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "out.png"]
    assert not any((tmp_path / "out.png").iterdir())


@pytest.mark.parametrize("argv", [
    ["bandit", "stop", "--sds", "1", "1", "--epochs", "2", "--horizon", "30"],
    ["bandit", "stop", "--means", "1", "0", "--table", "2.16.1", "--epochs", "2", "--horizon", "30"],
])
def test_hunt__stop_ignored_options_are_errors(argv, capsys, tmp_path):
    """--sds without --means, and --table with --means, were silently ignored."""
    assert run([*argv, "--out", str(tmp_path / "out")]) == 2
    one_line_error(capsys)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("option", [
    ["--speed", "1e308"], ["--dt", "1e-300", "--width", "1e300", "--model", "exact"],
    ["--nd", "1" + "0" * 400],
    ["--nv", "100000000000"],
])
def test_hunt__self_transition_extreme_scales(option, capsys):
    """NaN cells, ZeroDivisionError, OverflowError or a 745 GiB allocation before: now exit 2, one line."""
    assert run(["tabular", "self-transition", *option]) == 2
    one_line_error(capsys)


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


def test_hunt__kpath_epochs_none_reached_no_report_warnings(tmp_path):
    """No epoch reaches P21 ≥ 1 − δ by T: the grid says so without numpy 'Mean of empty slice' warnings."""
    import warnings

    argv = ["bandit", "kpath", "--horizon", "10", "--epochs", "1", "--stat-horizon", "10"]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert run([*argv, "--out", str(tmp_path)]) == 0
    assert not [w for w in caught if w.filename.endswith("bandit_reports/kpath.py")]
    assert "| UCB | — | — | — | — | 1 | 10 | nan % | nan |" in (tmp_path / "kpath.md").read_text()


@pytest.mark.parametrize("rule", ["greedy", "ucb,greedy"])
def test_hunt__sweep_rule_without_appendix0_cells(rule, capsys, tmp_path):
    """sweep --rules greedy wrote an empty table and plot with exit 0; now a one-line error."""
    argv = ["bandit", "sweep", "--rules", rule, "--epochs", "2", "--plays", "5"]
    assert run([*argv, "--out", str(tmp_path / "out")]) == 2
    assert "--rules" in one_line_error(capsys)
    assert not (tmp_path / "out" / "table.md").exists()


def test_hunt__kpath_help_units(capsys):
    assert run(["bandit", "kpath", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "η values compared with UCB in the --epochs statistics [plays]" in text


def test_hunt__trace_spread_row_states_its_own_horizon(tmp_path):
    """The 200-epoch spread always plays to T = 2000, whatever --horizon: the row must say so."""
    assert run(["bandit", "trace", "--horizon", "30", "--out", str(tmp_path)]) == 0
    assert "2.14.1, 200 epochs, T = 2000" in (tmp_path / "trace.md").read_text()


def test_hunt__compare_description_follows_arms(capsys):
    """The description said '10-armed' while --arms sets A."""
    assert run(["bandit", "compare", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "10-armed" not in text and "A-armed bandits (--arms" in text


@pytest.mark.parametrize(("argv", "option"), [
    (["--horizon", "20", "--epochs", "3", "--stat-horizon", "3"], "--stat-horizon"),
    (["--horizon", "2"], "--horizon"),
])
def test_hunt__kpath_checks_options_before_writing(argv, option, capsys, tmp_path):
    """A short T failed after Figures 2.19.1–2.20.2 were written, naming --horizon for --stat-horizon."""
    assert run(["bandit", "kpath", *argv, "--out", str(tmp_path / "out")]) == 2
    assert one_line_error(capsys).startswith(f"steer: error: {option}:")
    assert not (tmp_path / "out").exists()


def test_hunt__gibbs_weights_tiny_temperature_no_overflow_warning():
    """--rc-tau 1e-300 printed 'RuntimeWarning: overflow encountered in divide' on every run."""
    import warnings

    from learners.bandits.softmax import gibbs_weights

    values = np.array([[1.0, 0.0], [0.5, 0.0], [0.0, 0.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w = gibbs_weights(values, 1e-300)
    assert w.tolist() == [[1.0, 1.0], [0.0, 1.0], [0.0, 1.0]]


@pytest.mark.parametrize("change", [
    lambda d: d.update(q=[]),                           # UnboundLocalError before
    lambda d: d["q"][0].append(5.0),                    # a long row: IndexError
    lambda d: d["q"][0].pop(),                          # a short first row passed unnoticed
    lambda d: d.pop("grid"),                            # KeyError
    lambda d: d["actions"].update(values=None),         # TypeError
    lambda d: d["grid"].update(axes=[]),                # no axes: IndexError
])
def test_hunt__runner_malformed_file_raises_value_error(change, tmp_path):
    """A game catches ValueError around PolicyRunner(path): every malformed file must raise just that."""
    import json

    path = _policy(tmp_path)
    doc = json.loads(path.read_text())
    change(doc)
    path.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="policy.json"):
        PolicyRunner(path)


def test_hunt__runner_top_level_not_an_object(tmp_path):
    path = tmp_path / "list.json"
    path.write_text("[1, 2]")
    with pytest.raises(ValueError, match="not a version-1"):
        PolicyRunner(path)


@pytest.mark.parametrize("command", [["policy", "show"], ["policy", "decide"]])
def test_hunt__policy_count_beyond_int64(command, capsys, tmp_path):
    """A visit count of 10³⁰ raised OverflowError (numpy int64) with a traceback."""
    import json

    path = _policy(tmp_path)
    doc = json.loads(path.read_text())
    doc["counts"][0][0] = 10**30
    path.write_text(json.dumps(doc))
    values = ["0.1", "1"] if command[1] == "decide" else []
    assert run([*command, str(path), *values]) == 2
    assert "counts[0]" in one_line_error(capsys)


@pytest.mark.parametrize("command", ["compare", "sweep"])
def test_hunt__one_epoch_tables_have_no_nan(command, tmp_path):
    """With --epochs 1 every note read '±nan SE'."""
    argv = ["bandit", command, "--epochs", "1", "--plays", "5", "--rules", "ucb,egreedy"]
    assert run([*argv, "--out", str(tmp_path)]) == 0
    text = (tmp_path / "table.md").read_text()
    assert "nan" not in text and "no SE with X = 1" in text


def test_hunt__preview_caravan_experiment_draws_its_rig(capsys, tmp_path):
    """A race experiment previews its track; a caravan experiment said 'no preview' instead of its rig."""
    out = tmp_path / "exp.png"
    assert run(["scenario", "preview", "caravan_thesis", "-o", str(out)]) == 0
    assert run(["scenario", "preview", "thesis_caravan", "-o", str(tmp_path / "rig.png")]) == 0
    assert out.read_bytes() == (tmp_path / "rig.png").read_bytes()


def test_hunt__policy_show_on_another_commands_json(capsys, tmp_path):
    """run.json of a bandit run given as a policy: say it is not a policy file (not just 'missing key')."""
    argv = ["bandit", "compare", "--epochs", "2", "--plays", "5", "--rules", "ucb"]
    assert run([*argv, "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    assert run(["policy", "show", str(tmp_path / "run.json")]) == 2
    assert "not a steer-policy file" in one_line_error(capsys)


def test_hunt__runner_and_policy_agree_on_random_tied_tables(tmp_path):
    """Property: greedy and expected actions of the runner equal Policy's bit for bit, ties included."""
    from hypothesis import given, settings
    from hypothesis import strategies as st

    grid = Grid([Axis("d", "m", (0.0, 0.5, 1.0)), Axis("v", "m/s", (-1.0, 0.0, 1.0))])
    values = st.lists(st.floats(-30, 30, allow_nan=False), min_size=3, max_size=3, unique=True)
    rows = st.lists(st.lists(st.sampled_from([0.0, 0.1, 0.1, 0.2]), min_size=3, max_size=3), min_size=4,
                    max_size=4)

    @settings(max_examples=40, deadline=None)
    @given(values, rows)
    def check(action_values, q):
        pol = Policy(grid, ActionSet("Δα", "°", tuple(action_values)), np.array(q), np.ones((4, 3), int))
        path = pol.save(tmp_path / "p.json")
        greedy, expected = PolicyRunner(path), PolicyRunner(path, expected=True)
        for s in range(4):
            raw = grid.midpoint(s)
            assert greedy.decide(raw) == pol.actions.values[pol.greedy(s)]
            assert expected.decide(raw) == pol.expected_action(s)

    check()


@pytest.mark.parametrize("command", [["scenario", "check"], ["scenario", "preview"]])
def test_hunt__scenario_empty_name(command, capsys, tmp_path, monkeypatch):
    """'' became Path('.') : check walked the whole current folder instead of saying the name is empty."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "x.toml").write_text('kind = "track"\n')
    assert run([*command, ""]) == 2
    assert "empty name" in one_line_error(capsys)


def test_hunt__scenario_check_folder_skips_subfolder_named_toml(capsys, tmp_path):
    """A subfolder called old.toml made 'check FOLDER' fail with 'cannot read: Is a directory'."""
    import shutil

    from sim.scenario.files import shipped_dir

    shutil.copy(shipped_dir("tracks") / "thesis.toml", tmp_path / "thesis.toml")
    (tmp_path / "old.toml").mkdir()
    assert run(["scenario", "check", str(tmp_path)]) == 0
    assert "ok (track)" in capsys.readouterr().out


def test_hunt__reference_check_on_binary_file(capsys, tmp_path):
    """--check against a non-UTF-8 file raised UnicodeDecodeError; it is simply out of date."""
    target = tmp_path / "README.md"
    target.write_bytes(b"\xff\xfe binary")
    assert run(["scenario", "reference", "--check", "-o", str(target)]) == 2
    assert "out of date" in one_line_error(capsys)
    assert target.read_bytes() == b"\xff\xfe binary"


def test_hunt__kstar_for_delta_at_least_half_is_zero():
    """δ ≥ ½: P21 > ½ ≥ 1 − δ for any counts when ΔQ > 0, so k* = 0 (the squared z gave k* = 162 at δ ≈ 1)."""
    from learners.convergence.sampling import optimal_sample

    for delta in (0.5, 0.9, 0.9999999999):
        assert optimal_sample(1.0, 1.0, 1.0, delta).k == 0.0
    assert optimal_sample(1.0, 1.0, 1.0, 0.4).k > 0


@pytest.mark.parametrize("command", [
    ["bandit", "stop", "--means", "1", "0", "--epochs", "2", "--horizon", "30"],
    ["bandit", "kpath", "--horizon", "30"],
])
def test_hunt__delta_below_double_precision(command, capsys, tmp_path):
    """δ = 1e-300: 1 − δ == 1, and the error blamed ΔQ."""
    assert run([*command, "--delta", "1e-300", "--out", str(tmp_path)]) == 2
    assert one_line_error(capsys).startswith("steer: error: --delta:")
