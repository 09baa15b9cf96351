import numpy as np
from command_helpers import run

from learners.seeding import generators
from sim.commands.main import main


def test_steer__help_lists_commands(capsys):
    try:
        main(["--help"])
    except SystemExit as exc:
        assert exc.code == 0
    out = capsys.readouterr().out
    for name in ("bench", "demo", "reproduce"):
        assert name in out


def test_steer__unknown_command_is_one_line_exit_2(capsys):
    try:
        main(["no-such-command"])
    except SystemExit as exc:
        assert exc.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "error" in err


def test_steer__no_command_prints_help_and_returns_2(capsys):
    assert main([]) == 2
    assert "usage" in capsys.readouterr().out


def test_seeding__spawned_streams_are_reproducible_and_independent():
    a1, b1 = generators(7, 2)
    a2, b2 = generators(7, 2)
    x1, x2 = a1.random(5), a2.random(5)
    assert np.array_equal(x1, x2)
    assert not np.array_equal(x1, b1.random(5))


def _error_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    return err


def test_steer__out_naming_a_file_or_a_path_under_one_is_exit_2(tmp_path, capsys):
    import pytest

    afile = tmp_path / "afile"
    afile.write_text("kept")
    for out in (afile, afile / "sub"):
        with pytest.raises(SystemExit) as stop:
            main(["race", "handcrafted", "--out", str(out)])
        assert stop.value.code == 2
        assert _error_line(capsys).endswith(f"argument --out: {afile} is a file, not a folder")
    assert afile.read_text() == "kept"


def test_steer__negative_seed_is_exit_2(capsys):
    import pytest

    with pytest.raises(SystemExit) as stop:
        main(["race", "handcrafted", "--seed", "-1"])
    assert stop.value.code == 2 and "--seed" in _error_line(capsys)


def test_steer__negative_numbers_in_e_notation_are_values_not_options():
    from sim.commands.common import Parser

    p = Parser(prog="t")
    p.add_argument("--means", type=float, nargs="+")
    args = p.parse_args(["--means", "1", "-1e-3", "-2.5E+4", "-.5", "-3"])
    assert args.means == [1, -1e-3, -2.5e4, -0.5, -3]


def test_steer__help_shows_a_default_once_and_never_none(capsys):
    import pytest

    with pytest.raises(SystemExit):
        main(["caravan", "learn", "--help"])
    text = capsys.readouterr().out
    assert "(default: None)" not in text and "(default: False)" not in text
    assert "(default: 2026)" in text  # --seed keeps its default


def test_steer__file_system_errors_are_one_line_exit_2(monkeypatch, capsys):
    import sim.commands.race as race

    def refuse(args):
        raise PermissionError(13, "Permission denied", "media/race-handcrafted/validation.md")
    monkeypatch.setattr(race, "cmd_handcrafted", refuse)
    assert main(["race", "handcrafted"]) == 2
    assert _error_line(capsys) == "steer: error: media/race-handcrafted/validation.md: Permission denied"


def test_scenario_files__a_byte_order_mark_is_read_as_utf8(tmp_path):
    from pathlib import Path

    from sim.scenario.schema import read_toml

    shipped = Path(__file__).resolve().parents[3] / "scenarios" / "tracks" / "thesis.toml"
    bom = tmp_path / "bom.toml"
    bom.write_bytes(b"\xef\xbb\xbf" + shipped.read_bytes())
    assert read_toml(bom)[1] == read_toml(shipped)[1]


def test_scenario_files__a_file_of_another_kind_is_one_line_naming_kind(capsys):
    assert main(["caravan", "learn", "--experiment", "race_thesis", "--no-films"]) == 2
    err = _error_line(capsys)
    assert 'kind: must be one of "caravan-experiment", got "experiment"' in err


def test_steer__abbreviated_long_options_are_refused_not_guessed(tmp_path, capsys):
    # `--seed 3` once ran `caravan reliability --seeds 3`; `--episode` would have been `--episodes`
    for argv in (["caravan", "reliability", "--seed", "3"], ["race", "learn", "thesis", "--episode", "3"]):
        assert run([*argv, "--out", str(tmp_path / "out")]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "unrecognized arguments" in err[0] and argv[-2] in err[0]
    assert not (tmp_path / "out").exists()
