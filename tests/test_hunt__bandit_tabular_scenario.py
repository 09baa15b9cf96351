"""Bug hunt: bandit, tabular, policy and scenario commands on edge input (one-line errors, exit 2)."""

import pytest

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


