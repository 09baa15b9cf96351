"""``--model``/``--grip``/``--surface``/``--speed`` on the caravan and race commands (issue 14)."""

import json

import pytest

from sim.commands.main import main


@pytest.mark.parametrize("argv, words", [
    (["race", "handcrafted", "--grip", "0"], "argument --grip: must be a number in (0, 1000000], got 0"),
    (["race", "handcrafted", "--grip", "-0.5"], "argument --grip: must be a number in (0, 1000000]"),
    (["race", "handcrafted", "--grip", "nan"], "argument --grip: must be a number in (0, 1000000]"),
    (["race", "handcrafted", "--grip", "1e7"], "argument --grip: must be a number in (0, 1000000]"),
    (["race", "handcrafted", "--surface", "gravel"], "--surface: gravel: no such file, nor a shipped"),
    (["race", "handcrafted", "--grip", "0.5", "--model", "physics"], "needs --model tyre, not --model"),
    (["race", "handcrafted", "--grip", "0.5", "--surface", "ice"], "not allowed with argument"),
    (["race", "handcrafted", "--speed", "-1"], "argument --speed: must be a number in [0.01, 100]"),
    (["race", "handcrafted", "--speed", "5"], "substeps: the car travels"),
    (["caravan", "validate", "POLICY", "--speed", "0"], "argument --speed: must not be 0"),
    (["caravan", "learn", "--surface", "snow", "--model", "kinematic"], "needs --model tyre"),
    (["caravan", "learn", "--speed", "1e9"], "argument --speed: must be a number in [-50, 50]"),
    (["caravan", "learn", "--speed", "40"], "caravan_length"),
    (["caravan", "learn", "--speed", "-0.001"], "argument --speed: |speed| must be ≥ 0.01 m/s"),
])
def test_vehicle_options__bad_values_are_one_line_errors(argv, words, tmp_path, capsys):
    argv = [str(tmp_path / "p.json") if a == "POLICY" else a for a in argv]
    try:
        status = main([*argv, "--out", str(tmp_path / "out")])
    except SystemExit as stop:  # argparse's own refusals
        status = stop.code
    assert status == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_vehicle_options__surface_implies_tyre_and_sets_mu(tmp_path, capsys):
    assert main(["race", "handcrafted", "--surface", "ice", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "on thesis (tyre, μ = 0.1, V = 1 m/s): finished 2/25" in out  # acceptance: < 10 of 25 on ice


def test_vehicle_options__a_surface_file_works_like_a_preset(tmp_path, capsys):
    surface = tmp_path / "gravel.toml"
    surface.write_text('kind = "surface"\nname = "gravel"\nmu = 0.6\n')
    assert main(["race", "handcrafted", "--surface", str(surface), "--out", str(tmp_path / "o")]) == 0
    assert "(tyre, μ = 0.6, V = 1 m/s)" in capsys.readouterr().out


def test_vehicle_options__caravan_validate_on_tyre_at_speed(tmp_path, capsys):
    policy = tmp_path / "learn" / "policy.json"
    assert main(["caravan", "learn", "--model", "kinematic", "--epochs", "1", "--episodes", "20",
                 "--no-films", "--out", str(policy.parent)]) == 0
    assert json.loads(policy.read_text())["meta"]["epoch"] == 0
    capsys.readouterr()
    assert main(["caravan", "validate", str(policy), "--surface", "ice", "--speed", "-4", "--no-films",
                 "--out", str(tmp_path / "ice")]) == 0
    out = capsys.readouterr().out
    assert "validation of the policy on tyre:" in out
    summary = (tmp_path / "ice" / "summary.md").read_text()
    assert "on tyre" in summary
