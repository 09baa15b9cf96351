"""`steer race handcrafted|learn|validate` on edge input: one-line errors, the experiment's track, help."""

import pytest
from command_helpers import copy_with, one_line_error_with, race_policy

from sim.commands.main import main


@pytest.mark.parametrize("command", [["race", "handcrafted", "thesis"],
                                     ["race", "learn", "thesis", "--episodes", "1", "--films", "none"]])
def test_hunt__race_car_wider_than_the_track_exits_2(command, tmp_path, capsys):
    exp = copy_with(tmp_path, "experiments/race_thesis.toml", "car_radius", "0.3")
    assert main([*command, "--experiment", str(exp), "--out", str(tmp_path / "out")]) == 2
    one_line_error_with(capsys, "car_radius", "does not fit")
    assert not (tmp_path / "out").exists()


def test_hunt__race_learn_one_episode_prints_no_nan_or_none(tmp_path, capsys):
    out = tmp_path / "learn"
    assert main(["race", "learn", "thesis", "--episodes", "1", "--films", "none", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "no start finished" in text and "no length plateau yet" in text
    for words in (text, *(p.read_text() for p in sorted(out.glob("*.md")))):
        assert "nan" not in words and "None" not in words
    assert main(["race", "validate", str(out / "policy.json"), "thesis", "--films", "none",
                 "--out", str(tmp_path / "val")]) == 0
    assert "nan" not in capsys.readouterr().out + (tmp_path / "val" / "validation.md").read_text()


@pytest.mark.parametrize(("width", "speed"), [(0.5, 2.0), (1.0, 1.0)])
def test_race_validate__cells_of_another_width_or_speed_scale_to_d_over_w_and_v_over_v(width, speed, tmp_path,
                                                                                     capsys):
    # Issue 15 item 0 (this replaces the refusal the earlier hunt asked for): the cells are
    # equispaced in d/W and v/V, so the policy carries over to this track and speed.
    policy = race_policy(tmp_path / "policy.json", width, speed)
    out = tmp_path / "val"
    assert main(["race", "validate", str(policy), "thesis", "--films", "none", "--out", str(out)]) == 0
    said = capsys.readouterr().out
    assert f"(cells scaled from W = {width:g} m, V = {speed:g} m/s: the same d/W and v/V)" in said
    good = race_policy(tmp_path / "good.json", 0.5, 1.0)
    assert main(["race", "validate", str(good), "s_bend", "--films", "none", "--out", str(out)]) == 0
    assert "cells scaled" not in capsys.readouterr().out


def test_hunt__race_commands_use_the_experiment_track_when_none_is_given(tmp_path, capsys):
    exp = copy_with(tmp_path, "experiments/race_thesis.toml", "track", '"s_bend"')
    assert main(["race", "handcrafted", "--experiment", str(exp), "--out", str(tmp_path / "hand")]) == 0
    assert "Table 5.5.2) on s_bend" in capsys.readouterr().out
    assert main(["race", "learn", "--experiment", str(exp), "--episodes", "1", "--films", "none",
                 "--out", str(tmp_path / "learn")]) == 0
    assert "egreedy on s_bend" in capsys.readouterr().out
    assert main(["race", "validate", str(tmp_path / "learn" / "policy.json"), "--experiment", str(exp),
                 "--films", "none", "--out", str(tmp_path / "val")]) == 0
    assert "on s_bend: finished" in capsys.readouterr().out


def test_hunt__race_handcrafted_help_is_a_whole_sentence(capsys):
    with pytest.raises(SystemExit):
        main(["race", "handcrafted", "--help"])
    assert "Table 5.5.2's reference policy" in " ".join(capsys.readouterr().out.split())


@pytest.mark.parametrize("command", ["validate", "robustness"])
def test_race__policy_with_other_nudges_is_refused_by_validate_and_robustness(command, tmp_path, capsys):
    import json

    path = race_policy(tmp_path / "policy.json", 0.5, 1.0)
    doc = json.loads(path.read_text())
    doc["actions"]["values"] = [-10.0, 0.0, 10.0]  # not the thesis experiment's ±20°
    path.write_text(json.dumps(doc))
    assert main(["race", command, str(path), "thesis", "--no-films", "--out", str(tmp_path / "out")]) == 2
    one_line_error_with(capsys, "its actions [-10.0, 0.0, 10.0]", "race_thesis")
    assert not (tmp_path / "out").exists()
