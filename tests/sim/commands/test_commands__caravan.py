"""`steer caravan learn|validate|transfer` end to end on tiny runs; bad input → one line, exit 2."""

import json
from pathlib import Path

import pytest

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

    assert main(["caravan", "learn", "--experiment", str(tiny), "--no-films", "--seed", "11",
                 "--out", str(tmp_path / "a")]) == 0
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
