import dataclasses

import pytest
from scenario_specs import Bend, Crashing, Experiment, Start, Straight, Track

from learners.errors import InputError
from sim.scenario.lines import key_lines
from sim.scenario.reference import markdown as reference_markdown
from sim.scenario.schema import Problem, ScenarioError, from_mapping, load

GOOD = """\
name = "toy"
width = 0.5

[start]
heading = 90

[[pieces]]
kind = "straight"
length = 2

[[pieces]]
kind = "bend"
radius = 1.5
angle = 90
turn = "right"
"""


def errors(cls, text, tmp_path, name="t.toml"):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(ScenarioError) as caught:
        load(cls, path)
    return str(caught.value).replace(str(path), name).splitlines()


def test_spec__good_file_loads_into_frozen_typed_instance(tmp_path):
    (tmp_path / "t.toml").write_text(GOOD)
    track = load(Track, tmp_path / "t.toml")
    assert track.pieces == (Straight(kind="straight", length=2.0),
                            Bend(kind="bend", radius=1.5, angle=90.0, turn="right"))
    assert isinstance(track.pieces[0].length, float)
    assert track.start == Start(x=0.0, y=0.0, heading=90.0)
    assert track.speeds == (1.0,) and track.points is None and track.laps == 1
    with pytest.raises(dataclasses.FrozenInstanceError):
        track.width = 1.0  # type: ignore[misc]


def test_spec__error_is_an_input_error_with_problem_list(tmp_path):
    (tmp_path / "t.toml").write_text(GOOD.replace("length = 2", "length = 0"))
    with pytest.raises(InputError) as caught:
        load(Track, tmp_path / "t.toml")
    assert isinstance(caught.value, ScenarioError)
    assert caught.value.problems == [Problem(str(tmp_path / "t.toml"), 9, "pieces[0].length",
                                             "must be > 0, got 0.0")]


def test_spec__every_problem_is_reported_with_its_line(tmp_path):
    text = GOOD.replace('name = "toy"', 'name = 3\nwidht = 1').replace("heading = 90", "heading = nan")
    text = text.replace("length = 2", "length = -inf").replace('turn = "right"', 'turn = "up"')
    text += '\n[[pieces]]\nkind = "loop"\n'
    assert errors(Track, text, tmp_path) == [
        't.toml:1: name: expected a string, got 3',
        't.toml:2: widht: unknown key (did you mean "width"?)',
        't.toml:6: start.heading: must be a finite number, got nan',
        't.toml:10: pieces[0].length: must be a finite number, got -inf',
        't.toml:16: pieces[1].turn: must be one of "left", "right", got "up"',
        't.toml:19: pieces[2].kind: must be one of "straight", "bend", got "loop"',
    ]


@pytest.mark.parametrize(("old", "new", "message"), [
    ("width = 0.5", "width = true", "t.toml:2: width: expected a number, got true"),
    ("width = 0.5", 'width = "wide"', 't.toml:2: width: expected a number, got "wide"'),
    ("width = 0.5", "width = 0", "t.toml:2: width: must be > 0, got 0.0"),
    ("width = 0.5", "width = 0.5\nlaps = 1.5", "t.toml:3: laps: expected an integer, got 1.5"),
    ("width = 0.5", "width = 0.5\nlaps = 0", "t.toml:3: laps: must be ≥ 1, got 0"),
    ("width = 0.5", "width = 0.5\nclosed = 1", "t.toml:3: closed: expected true or false, got 1"),
    ("[start]\nheading = 90", "start = 3", "t.toml:4: start: expected a table, got 3"),
    ("width = 0.5", "width = 0.5\nlaps = {a = 1}", "t.toml:3: laps: expected an integer, got a table"),
    ("width = 0.5", "width = 0.5\nspeeds = 2", "t.toml:3: speeds: expected an array, got 2"),
    ("width = 0.5", "width = 0.5\nspeeds = [1, -2]", "t.toml:3: speeds[1]: must be > 0, got -2.0"),
    ("width = 0.5", "width = 0.5\npoints = [[0, 0], [1, 2, 3]]",
     "t.toml:3: points[1]: expected 2 items, got 3"),
    ("width = 0.5", "width = 0.5\npoints = [\n  [0, 0],\n  [1, 'a'],\n]",
     't.toml:5: points[1][1]: expected a number, got "a"'),
    ("width = 0.5\n", "", "t.toml:1: width: required key missing"),
    ("heading = 90", "heading = 400", "t.toml:5: start.heading: must be in [-360, 360], got 400.0"),
    ("angle = 90", "angle = 1e400", "t.toml:14: pieces[1].angle: must be a finite number, got inf"),
    ('kind = "bend"\n', "",
     't.toml:11: pieces[1].kind: required key missing (one of "straight", "bend")'),
    ("radius = 1.5", "radius = 0.1", "t.toml:13: pieces[1].radius: must be at least W/2 = 0.25 m, got 0.1"),
    ("radius = 1.5", "radius = 1.5\nradius = 2", "t.toml:14: TOML syntax: Cannot overwrite a value"),
    ("radius = 1.5", "radius = 1.5\nangel = 3",
     't.toml:14: pieces[1].angel: unknown key (did you mean "angle"?)'),
    ("radius = 1.5", "radius = 1.5\nzzz = 3",
     "t.toml:14: pieces[1].zzz: unknown key (allowed: kind, radius, angle, turn)"),
])
def test_spec__each_bad_input_has_its_exact_message(tmp_path, old, new, message):
    assert old in GOOD
    assert errors(Track, GOOD.replace(old, new, 1), tmp_path) == [message]


def test_spec__empty_piece_list_and_missing_file(tmp_path):
    text = GOOD.split("[[pieces]]")[0].replace("[start]", "pieces = []\n[start]")
    assert errors(Track, text, tmp_path) == ["t.toml:4: pieces: expected at least 1 item, got 0"]
    with pytest.raises(ScenarioError, match=r"nope.toml: no such file$"):
        load(Track, tmp_path / "nope.toml")


def test_spec__bytes_and_syntax_errors_are_scenario_errors(tmp_path):
    (tmp_path / "b.toml").write_bytes(b"width = 1\n\xff\xfe = 2\n")
    with pytest.raises(ScenarioError) as caught:
        load(Track, tmp_path / "b.toml")
    assert str(caught.value).endswith("b.toml:2: not UTF-8 text")
    assert errors(Track, "width = = 1\n", tmp_path)[0].startswith("t.toml:1: TOML syntax: ")


def test_spec__cross_checks_that_crash_become_problems(tmp_path):
    assert errors(Crashing, "x = 0\n", tmp_path) == [
        "t.toml:1: check failed: ZeroDivisionError: float division by zero"]


def test_spec__missing_referenced_file(tmp_path):
    (tmp_path / "mine.toml").write_text("")
    assert errors(Experiment, 'track = "nowhere-track"\n', tmp_path, "e.toml")[0].startswith(
        "e.toml:1: track: no such file, nor a shipped track (shipped: ")
    (tmp_path / "e.toml").write_text('track = "mine.toml"\n')
    assert load(Experiment, tmp_path / "e.toml").track == "mine.toml"


def test_spec__from_mapping_without_text_has_no_lines():
    with pytest.raises(ScenarioError) as caught:
        from_mapping(Experiment, {"episodes": 0, "rule": "ucb", "track": 3}, source="<x>")
    assert str(caught.value).splitlines() == [
        "<x>: track: expected a string, got 3", "<x>: episodes: must be ≥ 1, got 0"]
    with pytest.raises(ScenarioError, match=r"^<dict>: expected a table, got 3$"):
        from_mapping(Experiment, 3)


def test_spec_lines__headers_arrays_and_dotted_keys():
    text = ('a = 1\nb.c = [\n  1, # one\n  "x,]",\n  [2, 3],\n]\n[t]\nk = {x = 1}\n'
            '[[p]]\nq = 1\n[[p]]\n[p.sub]\nr = 2\ns = """\nz = 9\n"""\nafter = 1\n')
    lines = key_lines(text)
    assert lines["a"] == 1 and lines["b"] == 2 and lines["b.c"] == 2
    assert (lines["b.c[0]"], lines["b.c[1]"], lines["b.c[2]"], lines["b.c[2][1]"]) == (3, 4, 5, 5)
    assert lines["t.k"] == 8 and lines["p[0]"] == 9 and lines["p[0].q"] == 10 and lines["p[1]"] == 11
    assert lines["p[1].sub"] == 12 and lines["p[1].sub.r"] == 13 and "p[1].sub.z" not in lines
    assert lines["p[1].sub.after"] == 17


def test_spec__reference_page_lists_every_field_with_unit_and_range():
    page = reference_markdown(Track, "Tracks")
    assert page.startswith("## Tracks\n")
    assert "| `width` | number | m | required | > 0 | track width W |" in page
    assert "| `heading` | number | ° | `0.0` | in [-360, 360] | heading |" in page
    assert '### `[[pieces]]` with `kind = "bend"` (Bend)' in page
    assert "| `turn` | \"left\" \\| \"right\" |  | required |  | direction of the turn |" in page
    assert "| `pieces` | array of tables Straight or Bend |  | required | at least 1 item |" in page
    assert reference_markdown(Track, "Tracks") == page


def test_spec__unusable_file_names_are_problems(tmp_path):
    lines = errors(Experiment, 'track = "a\\u0000b"\n', tmp_path, "e.toml")
    assert len(lines) == 1 and lines[0].startswith("e.toml:1: track: no such file, nor a shipped track")
