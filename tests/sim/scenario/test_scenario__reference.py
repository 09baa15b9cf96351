"""scenarios/README.md is generated from the spec classes; the committed page must match."""

from sim.commands.main import main
from sim.commands.scenario import reference_page
from sim.scenario.files import shipped_dir


def test_reference__committed_readme_matches_the_specs():
    committed = (shipped_dir() / "README.md").read_text(encoding="utf-8")
    assert committed == reference_page(), "scenarios/README.md is out of date: run `steer scenario reference`"


def test_reference__page_documents_every_kind_with_units():
    page = reference_page()
    for heading in ("## Tracks", "## Rigs", "## Race experiments", "## Caravan experiments"):
        assert heading in page
    assert "| `width` | number | m |" in page


def test_reference__check_option_and_output(capsys, tmp_path):
    target = tmp_path / "README.md"
    assert main(["scenario", "reference", "--check", "-o", str(target)]) == 2
    assert "out of date" in capsys.readouterr().err
    assert main(["scenario", "reference", "-o", str(target)]) == 0
    assert main(["scenario", "reference", "--check", "-o", str(target)]) == 0
    assert target.read_text(encoding="utf-8") == reference_page()
