"""`steer caravan reliability`: rules × seeds, every epoch's kept share, the acceptance per row (issue 16)."""

from command_helpers import TINY_CARAVAN, one_line_error_with, run

from sim.caravan.reliability import passes
from sim.report import interval_text

TINY = TINY_CARAVAN


def test_acceptance_needs_every_epoch_at_32_and_the_mean_at_34_of_36():
    assert passes([32, 36, 36, 36], 36)  # mean 35
    assert not passes([31, 36, 36, 36], 36)  # one epoch under 32
    assert not passes([33, 33, 34, 35], 36)  # mean 33.75 < 34
    assert passes([30, 32], 32)  # scaled to the savable starts: 30 ≥ 32/36 · 32, mean 31 ≥ 34/36 · 32


def test_reliability_rows_and_table(capsys, tmp_path):
    (tmp_path / "tiny.toml").write_text(TINY, encoding="utf-8")
    out = tmp_path / "rel"
    assert run(["caravan", "reliability", "--experiment", str(tmp_path / "tiny.toml"), "--rules",
                "egreedy,ucb", "--seeds", "5", "--budget", "6", "--out", str(out)]) == 0
    lines = [x for x in capsys.readouterr().out.splitlines() if not x.startswith("wrote")]
    assert [line.split(":")[0].split() for line in lines] == [["egreedy", "seed", "5"], ["ucb", "seed", "5"]]
    assert all("of 36 savable starts" in line for line in lines)
    text = (out / "RELIABILITY.md").read_text()
    assert "budget 6 per epoch), exploring starts" in text and "| egreedy | 5 | 36 |" in text
    for rule in ("egreedy", "ucb"):
        row = next(line for line in text.splitlines() if line.startswith(f"| {rule} | 5 |"))
        saved = [int(x) for x in row.split(" | ")[3].split()]
        assert len(saved) == 2 and row.endswith(f"| {interval_text(sum(saved), 36 * 2)} |"), row  # 2 epochs
    assert "every epoch's savable starts together" in text


def test_reliability_bad_values_are_one_line_errors(capsys, tmp_path):
    assert run(["caravan", "reliability", "--rules", "egreedy,greedy", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "--rules", "greedy")
    assert run(["caravan", "reliability", "--seeds", "7,x", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "--seeds", "7,x")
    assert run(["caravan", "reliability", "--seeds", "7,-1", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "--seeds", "≥ 0")
    argv = ["caravan", "reliability", "--protocol", "thesis", "--budget", "5", "--out", str(tmp_path)]
    assert run(argv) == 2
    one_line_error_with(capsys, "--budget", "--protocol validated")
