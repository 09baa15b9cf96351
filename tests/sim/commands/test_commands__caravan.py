"""`steer caravan learn|validate|transfer` end to end on tiny runs; bad input → one line, exit 2."""

import json
from pathlib import Path

import pytest
from command_helpers import copy_with, one_line_error_with, race_policy

from sim.commands.main import main

TINY = """kind = "caravan-experiment"
name = "tiny"
rig = "thesis_caravan"
epochs = 1
episodes = 4
max_steps = 12
validate_steps = 6
"""


@pytest.fixture()
def tiny(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.toml"
    path.write_text(TINY)
    return path


def test_caravan__learn_then_validate(tmp_path, tiny, capsys):
    out = tmp_path / "learn"
    assert main(["caravan", "learn", "--experiment", str(tiny), "--out", str(out), "--seed", "5"]) == 0
    text = capsys.readouterr().out
    assert "random steering: mean episode length" in text and "/36 (" in text
    for name in ("policy.json", "table_4_3_1_visits.md", "table_4_3_2_policy.md", "table_4_3_3_validation.md",
                 "fig_4_3_2_episode_length.png", "fig_4_3_3_q_zero.png", "fig_4_3_4_phase.png", "p21.md",
                 "p21_per_state.png", "learning.mp4", "learning.gif", "learning.record.json.gz",
                 "validation.mp4", "summary.md"):
        assert (out / name).stat().st_size > 0, name
    assert "Table 4.3.3" in (out / "table_4_3_3_validation.md").read_text()
    meta = json.loads((out / "policy.json").read_text())["meta"]
    assert meta["task"] == "caravan" and meta["epoch"] == 0
    val = tmp_path / "val"
    assert main(["caravan", "validate", str(out / "policy.json"), "--experiment", str(tiny), "--model",
                 "kinematic", "--no-films", "--out", str(val)]) == 0
    assert "LQR baseline" in capsys.readouterr().out
    assert (val / "table_4_3_3_validation.md").exists() and (val / "fig_4_3_4_phase.png").exists()


def test_caravan__same_seed_identical_policy_file(tmp_path, tiny):
    from sim.caravan import experiment as X
    from sim.caravan.pipeline import setup

    assert main(["caravan", "learn", "--experiment", str(tiny), "--protocol", "thesis", "--no-films",
                 "--seed", "11", "--out", str(tmp_path / "a")]) == 0
    rig, exp = setup(str(tiny))
    again = X.learn(rig, exp, seed=11).epochs[0].policy  # the same run, outside the command
    assert (tmp_path / "a" / "policy.json").read_text() == again.dumps()


def test_caravan__transfer_prints_both_models(tmp_path, tiny, capsys):
    assert main(["caravan", "transfer", "--experiment", str(tiny), "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "learnt on physics" in text and "validated on kinematic" in text


@pytest.mark.parametrize("line, key", [
    ("caravan_length = -3.5", "caravan_length"),
    ("substeps = 0", "substeps"),
    ("lock = 0.0", "lock"),
    ("jackknife = 180.0", "jackknife"),
    ("jackknife = 0.0", "jackknife"),
])
def test_caravan__bad_rig_is_one_line_exit_2(tmp_path, tiny, capsys, line, key):
    shipped = Path(__file__).resolve().parents[3] / "scenarios" / "rigs" / "thesis_caravan.toml"
    name = line.split(" = ")[0]
    text = "\n".join(line if row.startswith(name + " ") else row for row in shipped.read_text().splitlines())
    bad = tmp_path / "bad_rig.toml"
    bad.write_text(text + "\n")
    assert main(["caravan", "learn", "--experiment", str(tiny), "--rig", str(bad), "--no-films",
                 "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key in err[0] and "bad_rig.toml" in err[0]


def test_caravan__bad_options_exit_2(tmp_path, tiny, capsys):
    assert main(["caravan", "learn", "--experiment", str(tiny), "--epochs", "2", "--epoch", "5",
                 "--out", str(tmp_path)]) == 2
    assert "--epoch" in capsys.readouterr().err
    bad = tmp_path / "p.json"
    bad.write_text("{}")
    assert main(["caravan", "validate", str(bad), "--out", str(tmp_path)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_hunt__caravan_one_inner_psi_edge_exits_2(tmp_path, capsys):
    exp = copy_with(tmp_path, "experiments/caravan_thesis.toml", "psi_edges", "[0.0]")
    assert main(["caravan", "learn", "--experiment", str(exp), "--epochs", "1", "--episodes", "1",
                 "--no-films", "--out", str(tmp_path / "out")]) == 2
    one_line_error_with(capsys, "psi_edges")


@pytest.mark.parametrize(("key", "value"), [("speed", "-1e6"), ("dt", "5.0")])
def test_hunt__caravan_rig_moving_far_per_step_exits_2(key, value, tmp_path, capsys):
    rig = copy_with(tmp_path, "rigs/thesis_caravan.toml", key, value)
    assert main(["caravan", "learn", "--rig", str(rig), "--epochs", "1", "--episodes", "1",
                 "--no-films", "--out", str(tmp_path / "out")]) == 2
    one_line_error_with(capsys, str(rig), "speed")


def _caravan_policy(path: Path, **changes) -> Path:  # noqa: ANN003
    """A caravan_thesis-shaped policy (zeros) with grid edges / actions replaced."""
    import numpy as np

    from learners.aggregation import ActionSet, Axis, Grid
    from learners.policy import Policy

    phi = changes.get("phi", (-15.0, -6.0, -2.0, 0.0, 2.0, 6.0, 15.0))
    psi = (-float("inf"), -7.0, -3.0, -1.0, 0.0, 1.0, 3.0, 7.0, float("inf"))
    grid = Grid([Axis("φ", "°", phi), Axis("Ψ", "°", psi)])
    actions = ActionSet("Δφ", "°", changes.get("actions", (-4.0, -1.0, 1.0, 4.0)))
    shape = (grid.n_states, len(actions))
    Policy(grid, actions, np.zeros(shape), np.zeros(shape, dtype=np.int64), {"task": "caravan"}).save(path)
    return path


@pytest.mark.parametrize(("changes", "word"), [
    ({"phi": (-15.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0)}, "boundaries"),
    ({"actions": (-8.0, -2.0, 2.0, 8.0)}, "actions"),
])
def test_hunt__caravan_validate_refuses_a_policy_of_another_grid_or_actions(changes, word, tmp_path, capsys):
    policy = _caravan_policy(tmp_path / "policy.json", **changes)
    out = tmp_path / "val"
    assert main(["caravan", "validate", str(policy), "--steps", "2", "--no-films", "--out", str(out)]) == 2
    one_line_error_with(capsys, str(policy), word, "--experiment")
    assert not out.exists()
    good = _caravan_policy(tmp_path / "good.json")
    assert main(["caravan", "validate", str(good), "--steps", "2", "--no-films", "--out", str(out)]) == 0


def test_hunt__caravan_validate_phase_psi_alone_moves_the_phase_start(tmp_path):
    policy = _caravan_policy(tmp_path / "policy.json")
    figures = []
    for extra in ([], ["--phase-psi", "-5"], ["--phase-phi", "3", "--phase-psi", "-5"]):
        out = tmp_path / f"val{len(figures)}"
        assert main(["caravan", "validate", str(policy), "--steps", "3", "--no-films", "--out", str(out),
                     *extra]) == 0
        figures.append((out / "fig_4_3_4_phase.png").read_bytes())
    assert figures[1] != figures[0] and figures[1] == figures[2]


@pytest.mark.parametrize("phi", ["90", "-90"])
def test_hunt__caravan_validate_far_phase_phi_picks_the_nearest_start(phi, tmp_path, capsys):
    policy = _caravan_policy(tmp_path / "policy.json")
    out = tmp_path / "val"
    assert main(["caravan", "validate", str(policy), "--steps", "2", "--no-films", "--out", str(out),
                 f"--phase-phi={phi}"]) == 0
    assert (out / "fig_4_3_4_phase.png").stat().st_size > 0


@pytest.mark.parametrize("phi", ["1e300", "-1e308"])
def test_hunt__caravan_validate_huge_phase_phi_is_the_start_phi_bound(phi, tmp_path, capsys):
    """--phase-phi takes the experiment file's start_phi bound (issue 24.6), in one line."""
    policy = _caravan_policy(tmp_path / "policy.json")
    with pytest.raises(SystemExit) as stop:
        main(["caravan", "validate", str(policy), "--out", str(tmp_path / "val"), f"--phase-phi={phi}"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--phase-phi: must be a number in [-90, 90]" in err


def test_hunt__caravan_transfer_help_says_what_no_rule_or_epochs_means(capsys):
    with pytest.raises(SystemExit):
        main(["caravan", "transfer", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "action selection rule (default: the experiment's, egreedy)" in text
    assert "epochs per model (default: the experiment's, 15)" in text


def test_hunt__caravan_validate_names_a_race_policy(tmp_path, capsys):
    policy = race_policy(tmp_path / "race_policy.json", 0.5, 1.0)
    assert main(["caravan", "validate", str(policy), "--no-films", "--out", str(tmp_path / "v")]) == 2
    one_line_error_with(capsys, "not a caravan policy", "d, v")


@pytest.mark.parametrize(("key", "value", "word"), [("start_psi", "7.0", "jack-knife"),
                                                    ("start_phi", "30.0", "steering lock"),
                                                    ("psi_edges", "[-10.0, 0.0, 10.0]", "jack-knife"),
                                                    ("phi_edges", "[-30.0, 0.0, 30.0]", "steering lock")])
def test_hunt__caravan_experiment_beyond_the_rig_exits_2(key, value, word, tmp_path, capsys):
    exp = copy_with(tmp_path, "experiments/caravan_thesis.toml", key, value)
    out = tmp_path / "out"
    assert main(["caravan", "learn", "--experiment", str(exp), "--epochs", "1", "--episodes", "1",
                 "--no-films", "--out", str(out)]) == 2
    one_line_error_with(capsys, str(exp), key, word)
    assert not out.exists()
