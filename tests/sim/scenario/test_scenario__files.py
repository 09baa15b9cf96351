import pytest
from command_helpers import SCENARIOS, copy_with

from learners.errors import InputError
from sim.commands.main import main
from sim.scenario.files import resolve, shipped_dir


def test_resolve__missing_name_lists_choices():
    with pytest.raises(InputError, match="no such file"):
        resolve("surely-not-a-track", "tracks")


def test_resolve__path_passes_through(tmp_path):
    f = tmp_path / "t.toml"
    f.write_text("kind = 'track'\n")
    assert resolve(f, "tracks") == f


def test_shipped_dir__exists():
    assert shipped_dir("tracks").is_dir()


def test_hunt__experiment_finds_its_rig_and_track_beside_it(tmp_path, capsys):
    (tmp_path / "my_rig.toml").write_text((SCENARIOS / "rigs/thesis_caravan.toml").read_text())
    (tmp_path / "my_track.toml").write_text((SCENARIOS / "tracks/s_bend.toml").read_text())
    caravan = copy_with(tmp_path, "experiments/caravan_thesis.toml", "rig", '"my_rig.toml"')
    race = copy_with(tmp_path, "experiments/race_thesis.toml", "track", '"my_track.toml"')
    assert main(["scenario", "check", str(caravan), str(race)]) == 0  # the checker finds them beside
    assert main(["caravan", "learn", "--experiment", str(caravan), "--epochs", "1", "--episodes", "1",
                 "--no-films", "--out", str(tmp_path / "c")]) == 0
    assert main(["race", "handcrafted", "--experiment", str(race), "--out", str(tmp_path / "r")]) == 0
    assert "Table 5.5.2) on s_bend" in capsys.readouterr().out
