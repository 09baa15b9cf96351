"""Names are data in every output (issue 24, item 10): Markdown rows, terminal lines, scenario names."""

import json
from pathlib import Path

from command_helpers import one_line_error_with, run

from sim.commands.common import wrote
from sim.report import ComparisonTable, markdown_grid, md_text, summary_list, table_lines, write_summary

ROOT = Path(__file__).resolve().parents[2]
FORGED = "hp\n| forged | row |\n# heading\r\x1b[31mred\u2028"


def test_names__markdown_escapes_control_characters_and_keeps_normal_text():
    for normal in ("egreedy on thesis: 9035 steps", "P̄21 ≥ 0.9, Δα = ±20°, μ = 0.1", "a | b", ""):
        assert md_text(normal) == normal
    assert md_text(FORGED) == "hp\\n| forged | row |\\n# heading\\r\\x1b[31mred\\u2028"
    assert summary_list(["one", "  nested", FORGED]).count("\n") == 2
    grid = markdown_grid(FORGED, [FORGED], [FORGED], [[FORGED]], corner=FORGED)
    assert grid.count("\n") == 5 and "\x1b" not in grid
    assert len(table_lines([FORGED], [[FORGED], ["x"]])) == 4
    table = ComparisonTable(FORGED)
    table.add(FORGED, FORGED, 1.0, 1.0, 0.1, note=FORGED)
    assert table.markdown().count("\n") == 5


def test_names__summary_md_keeps_one_item_per_report_line(tmp_path):
    text = write_summary(tmp_path, f"steer race validate {FORGED}", [f"policy {FORGED}", "done"]).read_text()
    assert text.splitlines()[0].startswith("# steer race validate hp\\n")
    assert [line[:2] for line in text.splitlines() if line] == ["# ", "- ", "- "]


def test_names__printed_paths_stay_one_line(capsys, tmp_path):
    wrote([tmp_path / "a\nwrote /etc/passwd", tmp_path / "b\x1b]0;title\x07"])
    out = capsys.readouterr().out
    assert out.count("\n") == 2 and "\x1b" not in out and "a\\nwrote /etc/passwd" in out


def test_names__a_track_name_with_a_line_break_is_refused_in_one_line(tmp_path, capsys):
    text = (ROOT / "scenarios" / "tracks" / "hairpin.toml").read_text(encoding="utf-8")
    evil = tmp_path / "evil.toml"
    evil.write_text(text.replace('name = "hairpin"', 'name = "hp\\n| forged | row |"'), encoding="utf-8")
    out = tmp_path / "out"
    assert run(["race", "learn", str(evil), "--episodes", "2", "--no-films", "--out", str(out)]) == 2
    one_line_error_with(capsys, str(evil), "name", "control characters")
    assert not out.exists()


def test_names__an_out_path_with_a_line_break_prints_one_line_per_file(tmp_path, capsys):
    out = tmp_path / "runs\nwrote /forged"
    assert run(["caravan", "learn", "--epochs", "1", "--episodes", "2", "--no-films", "--out", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert not any(line.startswith("wrote /forged") for line in lines)
    assert any(line.startswith("page: ") and "runs\\nwrote /forged" in line for line in lines)
    assert json.loads((out / "run.json").read_text())["status"] == "complete"
