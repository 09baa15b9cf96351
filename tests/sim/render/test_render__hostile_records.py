"""Records whose values would hang or crash the renderer (issue 19, case 7): sim.record checks."""

import copy
import json
import time

import pytest
from command_helpers import one_line_error_with, run

from sim.record import save_record
from sim.render.synthetic import caravan_run, caravan_scene


@pytest.fixture()
def record_doc(tmp_path):
    path = save_record(tmp_path / "good.json", "learning", caravan_scene(),
                       [("episode 0", caravan_run(6, gain=0.5))], {"lengths": [6]})
    return json.loads(path.read_text())


def _bounds(doc, value):
    doc["scene"]["bounds"] = value


def _radius(doc, value):
    doc["scene"]["bodies"][0]["radius"] = value


def _pose(doc, value):
    doc["runs"][0]["snapshots"][0]["poses"][0]["x"] = value


CASES = [(_bounds, [-1e308, -1e308, 1e308, 1e308]), (_bounds, [0, 0, 0, 0]), (_bounds, [1, 0, 1, 5]),
         (_radius, 1e308), (_radius, 1e5), (_pose, 1e300)]


@pytest.mark.parametrize(("change", "value"), CASES)
def test_render__hostile_record_values_are_one_line(tmp_path, capsys, record_doc, change, value):
    doc = copy.deepcopy(record_doc)
    change(doc, value)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    started = time.monotonic()
    assert run(["render", str(path), "--out", str(tmp_path / "o.gif")]) == 2
    assert time.monotonic() - started < 10
    one_line_error_with(capsys, str(path))
