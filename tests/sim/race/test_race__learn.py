import json
from dataclasses import replace

import numpy as np
import pytest

from sim.commands.main import main
from sim.race.experiment import learn, run_validation
from sim.race.spec import load_experiment
from sim.track.spec import load_track


@pytest.fixture(scope="module")
def thesis():
    spec = load_experiment("scenarios/experiments/race_thesis.toml")
    return replace(spec, episodes=40), load_track("scenarios/tracks/thesis.toml").build()


def test_race__same_seed_same_learning(thesis):
    spec, track = thesis
    a, b = learn(spec, track, 11), learn(spec, track, 11)
    assert np.array_equal(a.record.lengths, b.record.lengths)
    assert np.array_equal(a.agent.q, b.agent.q)
    assert a.policy.dumps() == b.policy.dumps()
    c = learn(spec, track, 12)
    assert not np.array_equal(a.agent.q, c.agent.q)


def test_race__learning_improves_on_the_thesis_track(thesis):
    spec, track = thesis
    learnt = learn(replace(spec, episodes=120), track, 2026)
    lengths = learnt.record.lengths
    assert lengths[-20:].mean() > 2 * lengths[:10].mean()
    assert learnt.record.outcomes.count("finish") > 10
    act = learnt.policy.controller("smallest-nudge")
    validation = run_validation(spec, learnt.env, learnt.grid, act, keep=False)
    assert validation.finished >= 15


def test_race__ucb_rule_and_stop_rule(thesis):
    spec, track = thesis
    learnt = learn(replace(spec, rule="ucb", episodes=300, stop_p21=0.5), track, 3)
    assert learnt.record.stopped_at is not None and learnt.record.episodes < 300
    assert learnt.record.p21_bar[-1] >= 0.5


def test_race__learn_and_validate_commands(tmp_path, capsys):
    out = tmp_path / "learn"
    assert main(["race", "learn", "thesis", "--episodes", "5", "--films", "none", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "validation: finished" in text and "/25 (" in text
    doc = json.loads((out / "policy.json").read_text())
    assert doc["meta"]["rule"] == "egreedy"
    for name in ("fig_5_7_1_learning_paths.png", "fig_5_7_2_episode_length.png", "table_5_7_1_p21.png",
                 "table_5_7_2_policy.png", "table_5_7_1_p21.md", "table_5_7_2_policy.md",
                 "table_5_8_3_convergence.md", "fig_5_7_3_validation.png", "fig_5_7_4_finish_length.png",
                 "validation.md"):
        assert (out / name).stat().st_size > 0
    spec = replace(load_experiment("scenarios/experiments/race_thesis.toml"), episodes=5)
    again = learn(spec, load_track("scenarios/tracks/thesis.toml").build(), 2026)  # --seed default
    assert again.policy.to_dict()["q"] == doc["q"]
    assert main(["race", "validate", str(out / "policy.json"), "thesis", "--films", "none",
                 "--out", str(tmp_path / "val")]) == 0
    assert "finished" in capsys.readouterr().out


BAD = {
    "radius": ('[[pieces]]\nkind = "bend"\nradius = 0.1\nangle = 90.0\nturn = "left"\n', "pieces[0].radius"),
    "length": ('[[pieces]]\nkind = "straight"\nlength = -1.0\n', "pieces[0].length"),
    "kind": ('[[pieces]]\nkind = "loop"\nlength = 1.0\n', "pieces[0].kind"),
    "crossing": ('[[pieces]]\nkind = "straight"\nlength = 3.0\n[[pieces]]\nkind = "bend"\nradius = 0.5\n'
                 'angle = 270.0\nturn = "left"\n[[pieces]]\nkind = "straight"\nlength = 3.0\n', "pieces[2]"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_race__bad_track_file_is_one_line_exit_2(tmp_path, capsys, case):
    body, key = BAD[case]
    path = tmp_path / "bad.toml"
    path.write_text('kind = "track"\nwidth = 0.5\n' + body)
    assert main(["race", "learn", str(path), "--episodes", "1", "--films", "none",
                 "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and key in err and "Traceback" not in err


def test_race__bad_width_is_exit_2(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text('kind = "track"\nwidth = 0.0\n[[pieces]]\nkind = "straight"\nlength = 1.0\n')
    assert main(["race", "handcrafted", str(path), "--out", str(tmp_path / "o")]) == 2
    assert "width" in capsys.readouterr().err


def test_race__handcrafted_command(tmp_path, capsys):
    assert main(["race", "handcrafted", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "finished 21/25 (84 %)" in text and "s = [1, 2, 24, 25]" in text
    for name in ("fig_5_5_1_linear_policy.png", "fig_5_5_2_reference_policy.png",
                 "fig_5_5_3_finish_length.png", "table_5_5_1_linear_policy.md",
                 "table_5_5_2_reference_policy.md", "validation.md"):
        assert (tmp_path / name).stat().st_size > 0


def test_race__experiment_spec_rejects_tunnelling_and_bad_rule(tmp_path, capsys):
    path = tmp_path / "exp.toml"
    path.write_text('kind = "experiment"\ntrack = "thesis"\nsubsteps = 2\nrule = "softmax"\n')
    assert main(["race", "learn", "thesis", "--experiment", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "rule" in err
    path.write_text('kind = "experiment"\ntrack = "thesis"\nsubsteps = 2\n')
    assert main(["race", "learn", "thesis", "--experiment", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "substeps" in err and len(err.strip().splitlines()) == 1


def test_race__validate_rejects_a_non_race_policy(tmp_path, capsys):
    from learners.aggregation import ActionSet, Axis, Grid
    from learners.policy import Policy

    grid = Grid([Axis("φ", "°", (-1.0, 0.0, 1.0)), Axis("Ψ", "°", (-1.0, 1.0))])
    path = Policy(grid, ActionSet("Δφ", "°", (-1.0, 1.0)), np.zeros((2, 2)), np.zeros((2, 2))).save(
        tmp_path / "caravan.json")
    assert main(["race", "validate", str(path), "thesis", "--films", "none", "--out", str(tmp_path)]) == 2
    assert "not a race policy" in capsys.readouterr().err


def test_race__first_action_option_is_used_and_recorded(thesis):
    spec, track = thesis
    assert spec.first_action == "rule"  # the thesis's learning-step counts reproduce with it (5.7)
    rr, rule = learn(replace(spec, first_action="round-robin"), track, 5), learn(spec, track, 5)
    assert json.loads(rr.policy.dumps())["meta"]["first_action"] == "round-robin"
    assert json.loads(rule.policy.dumps())["meta"]["first_action"] == "rule"
    assert not np.array_equal(rr.agent.n, rule.agent.n)
