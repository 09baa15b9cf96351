import math

from sim.report import Comparison, ComparisonTable, markdown_grid


def test_comparison__difference_and_verdict():
    row = Comparison("UCB", "c=2", 98.0, 96.5, tolerance=3.0)
    assert row.difference == -1.5
    assert row.within is True
    assert Comparison("x", "", 98.0, 94.0, tolerance=3.0).within is False


def test_comparison__qualitative_rows_need_an_explicit_verdict():
    assert Comparison("shape", "", "rises", "rises").within is None
    assert Comparison("shape", "", "rises", "falls", verdict=False).within is False
    assert math.isnan(Comparison("x", "", 1.0, float("nan"), tolerance=1.0).difference)
    assert Comparison("x", "", 1.0, float("nan"), tolerance=1.0).within is None


def test_table__markdown_has_thesis_ours_tolerance_columns(tmp_path):
    table = ComparisonTable("Table 2.7.1", unit="%", columns=("rule", "parameters"))
    table.add("UCB", "", 98.0, 97.25, 3.0)
    table.add("softmax", "τ=0.1", 64.0, 50.0, 3.0, note="explained")
    text = table.markdown()
    assert "| rule | parameters | thesis [%] | ours [%] | difference | tolerance | within tolerance |" in text
    assert "| UCB | — | 98.00 | 97.25 | -0.75 | ±3.00 | yes |" in text
    assert "**no**" in text and "explained" in text
    assert (table.passed, table.failed) == (1, 1)
    path = table.write(tmp_path / "t.md")
    assert path.read_text(encoding="utf-8") == text


def test_markdown_grid__shape():
    text = markdown_grid("Visits", ["a", "b"], ["x", "y"], [["1", "2"], ["3", "4"]], corner="φ\\Ψ")
    assert "| φ\\Ψ | x | y |" in text and "| b | 3 | 4 |" in text
