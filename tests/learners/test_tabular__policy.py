"""Policy JSON: exact round trip, tampered files give a one-line InputError (thesis 3.7, 5.6)."""

import json
import math

import numpy as np
import pytest

from learners.aggregation import ActionSet, Axis, Grid
from learners.errors import InputError
from learners.policy import Policy


def _policy():
    g = Grid([Axis("d", "m", (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)),
              Axis("v", "m/s", (-math.inf, -0.6, 0.0, 0.6, math.inf))])
    rng = np.random.default_rng(4)
    q = rng.normal(size=(g.n_states, 3)) / 3.0
    q[0] = [0.1, 0.1, -0.2]
    return Policy(g, ActionSet("Δα", "°", (-10.0, 0.0, 10.0)), q, rng.integers(0, 9, size=q.shape),
                  {"scenario": "oval", "seed": 2026, "scenario_sha256": "ab" * 32})


def test_tabular__policy_round_trip_exact(tmp_path):
    pol = _policy()
    path = pol.save(tmp_path / "sub" / "policy.json")
    back = Policy.load(path)
    assert np.array_equal(back.q, pol.q) and np.array_equal(back.counts, pol.counts)
    assert back.grid == pol.grid and back.actions == pol.actions and back.meta == pol.meta
    assert back.dumps() == pol.dumps() == path.read_text()
    assert [p.name for p in path.parent.iterdir()] == ["policy.json"]  # no temporary file left


def _tampered(tmp_path, change):
    doc = json.loads(_policy().dumps())
    change(doc)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc) if not isinstance(doc, str) else doc)
    return path


@pytest.mark.parametrize(("change", "words"), [
    (lambda d: d.update(version=3), "version 3 not supported"),
    (lambda d: d.update(version=2), "ties: expected one of lowest-index, smallest-nudge"),
    (lambda d: d.update(format="other"), "format"),
    (lambda d: d.pop("q"), "missing key 'q'"),
    (lambda d: d.pop("grid"), "missing key 'grid'"),
    (lambda d: d["q"].pop(), "expected 20 rows"),
    (lambda d: d["q"][3].append(0.0), "q[3]: expected 3 values"),
    (lambda d: d["counts"][2].__setitem__(1, -1), "counts[2]"),
    (lambda d: d["q"][1].__setitem__(0, "x"), "q[1]: bad value"),
    (lambda d: d["actions"].update(values=[1, 2]), "q[0]: expected 2 values"),
    (lambda d: d["grid"]["axes"][0].update(edges=[0, 0.1, 0.05]), "strictly increasing"),
    (lambda d: d["grid"]["axes"][1].pop("unit"), "malformed grid"),
])
def test_tabular__policy_tampered_gives_one_line_error(tmp_path, change, words):
    with pytest.raises(InputError) as info:
        Policy.load(_tampered(tmp_path, change))
    msg = str(info.value)
    assert words in msg and "\n" not in msg and "bad.json" in msg


def test_tabular__policy_nan_and_garbage(tmp_path):
    text = _policy().dumps().replace('"q": [\n  [\n   0.1,', '"q": [\n  [\n   NaN,', 1)
    assert "NaN" in text
    path = tmp_path / "nan.json"
    path.write_text(text)
    for bad in (text, "{not json", "[1, 2]", ""):
        path.write_text(bad)
        with pytest.raises(InputError) as info:
            Policy.load(path)
        assert "\n" not in str(info.value)
    with pytest.raises(InputError, match="no such policy file"):
        Policy.load(tmp_path / "missing.json")
    with pytest.raises(InputError, match="NaN"):
        Policy(_policy().grid, _policy().actions, np.full((20, 3), np.nan), np.zeros((20, 3), dtype=int))
