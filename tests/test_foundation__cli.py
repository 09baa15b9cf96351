import numpy as np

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
