"""A file that a scenario names by path never has its values echoed (issue 24.12: a mistyped path's secret).

The messages about such a file name the file and the key and say what the value is (a string
of 14 characters, a number), never the value; the user's own file (named on the command line)
is still quoted, short and control-character free.
"""

import gymnasium as gym
import pytest
from command_helpers import SCENARIOS, run

import sim.gym  # noqa: F401 - registers the envs
from sim.scenario.schema import ScenarioError, described, loads

SECRET = "sk-SECRET-0123456789"
SECRETS = (f'name = "{SECRET}"\nkind = "{SECRET}"\npieces = "{SECRET}"\nwidth = "{SECRET}"\n'
           f'wheelbase = "{SECRET}"\nspeed = ["{SECRET}"]\n[tyre]\nmu = "{SECRET}"\n')


def _experiment(tmp_path, shipped: str, key: str, target: str):
    """A copy of a shipped experiment whose ``key`` names ``target``."""
    lines = (SCENARIOS / "experiments" / shipped).read_text().splitlines()
    lines = [f'{key} = "{target}"' if line.split("=")[0].strip() == key else line for line in lines]
    path = tmp_path / "exp.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize(("argv", "shipped", "key"), [
    (["race", "learn", "--episodes", "1"], "race_thesis.toml", "track"),
    (["race", "handcrafted"], "race_thesis.toml", "track"),
    (["caravan", "learn", "--epochs", "1", "--episodes", "1", "--no-films"], "caravan_thesis.toml", "rig"),
    (["scenario", "check"], "race_thesis.toml", "track"),
    (["scenario", "check"], "caravan_thesis.toml", "rig"),
])
def test_referenced__a_named_files_values_never_reach_the_terminal(argv, shipped, key, tmp_path, capsys):
    (tmp_path / "mistyped.toml").write_text(SECRETS)
    exp = _experiment(tmp_path, shipped, key, "mistyped.toml")
    where = [str(exp)] if argv[0] == "scenario" else ["--experiment", str(exp), "--out", str(tmp_path / "o")]
    assert run([*argv, *where]) == 2
    captured = capsys.readouterr()
    assert "SECRET" not in captured.err + captured.out
    assert "mistyped.toml" in captured.err and "got a string of 20 characters" in captured.err
    assert "Traceback" not in captured.err


def test_referenced__the_users_own_file_is_quoted_short_and_escaped(tmp_path, capsys):
    track = tmp_path / "own.toml"
    track.write_text(SECRETS.replace(SECRET, "\\u001b[2J" + "x" * 60))  # TOML's escape of ESC
    assert run(["race", "learn", str(track), "--episodes", "1", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "\x1b" not in err and '"\\x1b[2Jxxxx' in err and "x" * 50 not in err  # cut to 40 characters


def test_referenced__gym_make_with_the_experiments_rig(tmp_path):
    rig = SECRETS.replace(f'kind = "{SECRET}"\n', 'kind = "rig"\n')
    (tmp_path / "mistyped.toml").write_text(rig)
    exp = _experiment(tmp_path, "caravan_thesis.toml", "rig", "mistyped.toml")
    with pytest.raises(ScenarioError) as caught:
        gym.make("steer/Caravan-v0", experiment=str(exp))
    assert "SECRET" not in str(caught.value)
    assert "wheelbase: expected a number, got a string" in str(caught.value)


def test_referenced__described_says_what_not_which():
    assert [described(v) for v in ("ab", "a", 3, 2.5, True, [1, 2], {"a": 1})] == [
        "a string of 2 characters", "a string of 1 character", "an integer", "a number", "a boolean",
        "an array of 2 items", "a table"]
    from sim.track.spec import TrackSpec

    with pytest.raises(ScenarioError) as caught:
        loads(TrackSpec, f'kind = "track"\nwidth = "{SECRET}"\n', source="t.toml")
    assert SECRET in str(caught.value)  # loads without quote=False: the user's own text
