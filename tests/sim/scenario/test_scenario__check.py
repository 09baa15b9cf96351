"""`steer scenario check`: kinds, summaries and the exact message of each bad-input case of issue 8."""

import pytest

from sim.commands.main import main
from sim.scenario.files import shipped
from sim.scenario.kinds import spec_kinds
from sim.track.generated import zigzag_track

TRACK = 'kind = "track"\nwidth = 0.5\n'


def piece(kind, **values):
    body = "".join(f"{k} = {v!r}\n".replace("'", '"') for k, v in values.items())
    return f'\n[[pieces]]\nkind = "{kind}"\n{body}'


def check(capsys, tmp_path, text, name="t.toml", extra=()):
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    status = main(["scenario", "check", *extra, str(path)])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return status, out, err.replace(str(path), name).splitlines()


@pytest.mark.parametrize("path", [p for kind in ("tracks", "rigs", "experiments") for p in shipped(kind)],
                         ids=lambda p: p.name)
def test_check__every_shipped_scenario_passes(capsys, path):
    assert main(["scenario", "check", str(path)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"{path}: ok (")


def test_check__track_summary(capsys):
    assert main(["scenario", "check", "circuit"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1] == '  track "circuit": 12 pieces (4 straight, 6 left bends, 2 right bends)'
    assert out[2] == "  length 36.03 m, width W = 0.5 m, min radius 1.5 m"
    assert out[3].startswith("  closed: the end meets the start (gap ")


def test_check__bend_radius_under_half_width(capsys, tmp_path):
    text = TRACK + piece("straight", length=1.0) + piece("bend", radius=0.2, angle=90.0, turn="right")
    assert check(capsys, tmp_path, text)[::2] == (2, [
        "t.toml:10: pieces[1].radius: bend radius 0.2 m is under W/2 = 0.25 m "
        "(the inner kerb would fold over)"])


def test_check__zero_length_piece_and_all_problems_at_once(capsys, tmp_path):
    text = TRACK.replace("0.5", "nan") + piece("straight", length=0) + piece("bend", radius=-1.0, angle=400.0,
                                                                           turn="up")
    assert check(capsys, tmp_path, text)[::2] == (2, [
        "t.toml:2: width: must be a finite number, got nan",
        "t.toml:6: pieces[0].length: must be in [0.001, 1000], got 0.0",
        "t.toml:10: pieces[1].radius: must be in (0, 1000], got -1.0",
        "t.toml:11: pieces[1].angle: must be in (0, 360), got 400.0",
        't.toml:12: pieces[1].turn: must be one of "left", "right", got "up"',
    ])


def test_check__track_that_crosses_itself(capsys, tmp_path):
    text = TRACK + piece("straight", length=3.0) + piece("bend", radius=0.5, angle=270.0, turn="left") \
        + piece("straight", length=3.0)
    assert check(capsys, tmp_path, text)[::2] == (2, [
        "t.toml:14: pieces[2]: the track crosses itself or its kerbs touch "
        "(centre line within 0.00794 m < W of pieces[0])"])


def test_check__track_within_w_of_a_non_adjacent_part(capsys, tmp_path):
    text = TRACK + piece("straight", length=4.0) + piece("bend", radius=1.0, angle=180.0, turn="left") \
        + piece("straight", length=3.0) + piece("bend", radius=0.8, angle=180.0, turn="left") \
        + piece("straight", length=2.0)
    assert check(capsys, tmp_path, text)[::2] == (2, [
        "t.toml:24: pieces[4]: the track crosses itself or its kerbs touch "
        "(centre line within 0.4 m < W of pieces[0])"])


def test_check__closed_track_that_does_not_meet_its_start(capsys, tmp_path):
    text = TRACK + "closed = true\n" + piece("straight", length=3.0) \
        + piece("bend", radius=1.0, angle=180.0, turn="left")
    assert check(capsys, tmp_path, text)[::2] == (2, [
        "t.toml:9: pieces[1]: a closed track must end at its start: its turns add up to 180°, not 360°: "
        "change the bends by +180° in all (ends 3.61 m away)"])


def test_check__unknown_piece_kind_and_key(capsys, tmp_path):
    text = TRACK + "widht = 1\n" + piece("loop", length=1.0)
    assert check(capsys, tmp_path, text)[::2] == (2, [
        't.toml:3: widht: unknown key (did you mean "width"?)',
        't.toml:6: pieces[0].kind: must be one of "straight", "bend", "centreline", got "loop"'])


def test_check__experiment_naming_a_missing_file(capsys, tmp_path):
    status, _, err = check(capsys, tmp_path, 'kind = "experiment"\ntrack = "no_such_track"\nnd = 1.5\n')
    assert status == 2
    assert err[0].startswith("t.toml:2: track: no such file, nor a shipped track (shipped: ")
    assert err[1] == "t.toml:3: nd: expected an integer, got 1.5"


def test_check__experiment_names_a_broken_rig(capsys, tmp_path):
    (tmp_path / "rig.toml").write_text('kind = "rig"\nlock = 0\n')
    status, _, err = check(capsys, tmp_path, 'kind = "caravan-experiment"\nrig = "rig.toml"\n')
    assert status == 2
    # the rig is named by the experiment, not the user: its values stay out of the message (issue 24.12)
    assert err == [f"{tmp_path / 'rig.toml'}:2: lock: must be in (0, 90), got a number"]


def test_check__race_experiment_summary_has_feasibility(capsys):
    assert main(["scenario", "check", "race_thesis"]) == 0
    out = capsys.readouterr().out
    assert "start feasibility: 21/25 of the 5 × 5 validation starts (infeasible s = 1, 2, 24, 25)" in out
    assert "(V = 1 m/s, Δt = 0.1 s, Δα = 20°: R = 0.288 m)" in out


def test_check__race_experiment_summary_reads_a_track_beside_it(capsys, tmp_path):
    (tmp_path / "mine.toml").write_text(shipped("tracks")[0].read_text().replace("name =", "name = 'mine' #"))
    status, out, err = check(capsys, tmp_path, 'kind = "experiment"\ntrack = "mine.toml"\n')
    assert (status, err) == (0, [])
    assert 'on track "mine"' in out and "start feasibility:" in out


def test_check__kind_from_key_folder_or_option(capsys, tmp_path):
    names = ", ".join(f'"{k}"' for k in sorted(spec_kinds()))
    bare = "width = 0.5\n" + piece("straight", length=1.0)
    status, _, err = check(capsys, tmp_path, bare)
    assert status == 2 and err == [
        f"t.toml:1: kind: cannot tell the kind of scenario: add kind = one of {names} at the top, "
        "put the file under tracks/, rigs/ or experiments/, or pass --kind"]
    assert check(capsys, tmp_path, bare, extra=["--kind", "track"])[2] == [
        't.toml:1: kind: required key missing']
    assert check(capsys, tmp_path, 'kind = "boat"\n')[2] == [
        f't.toml:1: kind: must be one of {names}, got "boat"']
    assert check(capsys, tmp_path, "lock = 0\n", name="rigs/r.toml")[2] == [
        "rigs/r.toml:1: lock: must be in (0, 90), got 0.0"]


def test_check__several_files_report_each(capsys, tmp_path):
    (tmp_path / "bad.toml").write_text("x = \n")
    status = main(["scenario", "check", "thesis", str(tmp_path / "bad.toml"), str(tmp_path / "none.toml")])
    out, err = capsys.readouterr()
    assert status == 2
    assert out.splitlines()[-1] == "1 of 3 files ok"
    assert err.splitlines() == [f"{tmp_path / 'bad.toml'}:1: TOML syntax: Invalid value",
                                f"{tmp_path / 'none.toml'}: no such file"]


def test_check__test_spec_classes_found_by_kind(monkeypatch):
    kinds = spec_kinds(("scenario_specs",))
    assert sorted(kinds) == ["experiment", "track"]  # pieces and start poses are tables, not files


def test_check__long_generated_track_is_valid(capsys, tmp_path):
    status, out, err = check(capsys, tmp_path, zigzag_track(40))
    assert (status, err) == (0, [])
    assert "40 pieces (20 straight, 10 left bends, 10 right bends)" in out


def test_check__a_folder_checks_every_file_under_it(capsys, tmp_path):
    from sim.scenario.files import shipped_dir

    assert main(["scenario", "check", str(shipped_dir())]) == 0
    out = capsys.readouterr().out.splitlines()
    total = len(list(shipped_dir().rglob("*.toml")))
    assert out[-1] == f"{total} of {total} files ok"
    assert main(["scenario", "check", str(tmp_path)]) == 2
    assert capsys.readouterr().err == f"steer: error: {tmp_path}: no .toml files in this folder\n"


def test_check__shipped_hairpin_and_circuit_geometry_in_closed_form():
    import math

    from sim.scenario.files import resolve
    from sim.scenario.schema import load
    from sim.track.spec import TrackSpec

    hairpin = load(TrackSpec, resolve("hairpin", "tracks")).build()
    assert math.isclose(hairpin.length, 6 + 0.75 * math.pi, rel_tol=1e-12)
    assert math.isclose(hairpin.end.x, 1.5, abs_tol=1e-12) and math.isclose(hairpin.end.y, 0, abs_tol=1e-12)
    circuit = load(TrackSpec, resolve("circuit", "tracks")).build()
    straights, bends = 10 + 2 * math.sqrt(3) + 3 * math.sqrt(2), 35 * math.pi / 6
    assert math.isclose(circuit.length, straights + bends, rel_tol=1e-12)
    gap, turn = circuit.closure_gap()
    assert gap < 1e-12 and turn < 1e-12


def test_check__huge_integer_is_named_by_its_digits_not_inf(capsys, tmp_path):
    huge = TRACK.replace("0.5", "1" + "0" * 399) + piece("straight", length=1.0)
    status, _, err = check(capsys, tmp_path, huge)
    assert status == 2
    assert err == ["t.toml:2: width: must be a finite number, got an integer of 400 digits "
                   "(beyond any float)"]


def test_check__every_kind_summarises_itself():
    """Each spec class of a file kind has its own ``summary`` (``sim.scenario.summary`` only calls it)."""
    for kind, cls in spec_kinds().items():
        assert "summary" in vars(cls), f"{kind}: {cls.__name__} has no summary()"
