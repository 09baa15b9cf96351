"""`steer race reliability`: rules × seeds per track, the acceptance per row (issue 16, item 5)."""

from command_helpers import one_line_error_with, run

from sim.race.reliability import passes
from sim.report import interval_text


def test_acceptance_needs_nine_of_ten_full_seeds_and_no_seed_under_80_percent():
    assert passes([21] * 9 + [17], 21)
    assert not passes([21] * 9 + [16], 21)  # 16 < 0.8 · 21
    assert not passes([21] * 8 + [20, 20], 21)


def test_reliability_rows_and_table(capsys, tmp_path):
    out = tmp_path / "rob"
    assert run(["race", "reliability", "thesis", "--rules", "egreedy", "--seeds", "2", "--budget", "10",
                "--out", str(out)]) == 0
    lines = [x for x in capsys.readouterr().out.splitlines() if not x.startswith("wrote")]
    assert len(lines) == 1 and lines[0].split(":")[0].split() == ["thesis", "egreedy"]
    assert "of 21 feasible starts" in lines[0]
    text = (out / "RELIABILITY.md").read_text()
    assert "root seeds 1000–1001" in text and "| thesis | egreedy | 21 |" in text
    row = next(line for line in text.splitlines() if line.startswith("| thesis | egreedy |"))
    per_seed = [int(x) for x in row.split(" | ")[3].split()]
    assert row.endswith(f"| {interval_text(sum(per_seed), 21 * 2)} |"), row  # pooled over the 2 seeds
    assert "95 % Wilson interval" in text


def test_reliability_bad_rule_is_a_one_line_error(capsys, tmp_path):
    assert run(["race", "reliability", "thesis", "--rules", "egreedy,greedy", "--out", str(tmp_path)]) == 2
    one_line_error_with(capsys, "--rules", "greedy")
