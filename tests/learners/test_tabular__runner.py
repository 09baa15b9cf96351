"""The dependency-free policy runner and the ``steer policy`` commands."""

import ast
import json
import math
from pathlib import Path

import numpy as np
import pytest
from command_helpers import small_policy

import learners.policy_runner as runner_module
from learners.aggregation import ActionSet, Axis, Grid
from learners.policy import Policy
from learners.policy_runner import PolicyRunner
from sim.commands.main import main


def _saved(tmp_path):
    g = Grid([Axis("d", "m", (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)),
              Axis("v", "m/s", (-math.inf, -0.6, -0.2, 0.2, 0.6, math.inf))])
    q = np.random.default_rng(3).normal(size=(g.n_states, 3))
    q[7] = [0.5, 0.5, 0.1]
    pol = Policy(g, ActionSet("Δα", "°", (-21.0, 0.0, 21.0)), q, np.ones(q.shape, dtype=int), {"seed": 1})
    return pol, pol.save(tmp_path / "policy.json")


def test_tabular__runner_is_standard_library_only():
    tree = ast.parse(Path(runner_module.__file__).read_text())
    imported = {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    imported |= {n.module.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert imported <= {"json", "bisect"}


def test_tabular__runner_matches_policy(tmp_path):
    pol, path = _saved(tmp_path)
    greedy, expected = PolicyRunner(path), PolicyRunner(path, expected=True)
    rng = np.random.default_rng(0)
    points = np.column_stack([rng.uniform(-0.1, 0.6, 500), rng.uniform(-1.5, 1.5, 500)])
    clipped = Grid(pol.grid.axes, "clip")
    for p in points.tolist():
        s = clipped.index(p)
        assert greedy.state(p) == s
        assert greedy.decide(p) == pol.actions.values[pol.greedy(s)]
        assert expected.decide(p) == pytest.approx(pol.expected_action(s))
    tie_state = pol.grid.midpoint(7)
    assert greedy.decide(tie_state) == -21.0 and expected.decide(tie_state) == -10.5


def test_tabular__runner_rejects_other_versions(tmp_path):
    _, path = _saved(tmp_path)
    doc = json.loads(path.read_text())
    doc["version"] = 99
    path.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="version-1"):
        PolicyRunner(path)


def test_tabular__policy_commands(tmp_path, capsys):
    pol, path = _saved(tmp_path)
    assert main(["policy", "show", str(path)]) == 0
    out = capsys.readouterr().out
    assert "d ∈ [0 m, 0.1 m), v ∈ (-∞, -0.6 m/s)" in out and "ties 2" in out
    assert main(["policy", "decide", str(path), "0.05", "-0.9"]) == 0
    assert capsys.readouterr().out.strip().endswith(f"{pol.act([0.05, -0.9]):+g} °")
    assert main(["policy", "decide", str(path), "0.05"]) == 2
    assert "VALUE" in capsys.readouterr().err
    doc = json.loads(path.read_text())
    doc.pop("counts")
    path.write_text(json.dumps(doc))
    assert main(["policy", "show", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "missing key 'counts'" in err and "\n" not in err and "Traceback" not in err


def test_hunt__expected_action_matches_runner(tmp_path):
    """Policy.expected_action and the runner's expected value agree exactly (−10, 0, 10 tied → 0)."""
    pol = Policy.load(small_policy(tmp_path))
    runner = PolicyRunner(tmp_path / "policy.json", expected=True)
    for s, raw in enumerate(([0.1, -1.0], [0.1, 1.0], [0.3, -1.0], [0.3, 1.0])):
        assert pol.expected_action(s) == runner.decide(raw)
    assert pol.expected_action(0) == 0.0


@pytest.mark.parametrize("change", [
    lambda d: d.update(q=[]),                           # UnboundLocalError before
    lambda d: d["q"][0].append(5.0),                    # a long row: IndexError
    lambda d: d["q"][0].pop(),                          # a short first row passed unnoticed
    lambda d: d.pop("grid"),                            # KeyError
    lambda d: d["actions"].update(values=None),         # TypeError
    lambda d: d["grid"].update(axes=[]),                # no axes: IndexError
])
def test_hunt__runner_malformed_file_raises_value_error(change, tmp_path):
    """A game catches ValueError around PolicyRunner(path): every malformed file must raise just that."""
    import json

    path = small_policy(tmp_path)
    doc = json.loads(path.read_text())
    change(doc)
    path.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="policy.json"):
        PolicyRunner(path)


def test_hunt__runner_top_level_not_an_object(tmp_path):
    path = tmp_path / "list.json"
    path.write_text("[1, 2]")
    with pytest.raises(ValueError, match="not a version-1"):
        PolicyRunner(path)


def test_hunt__runner_and_policy_agree_on_random_tied_tables(tmp_path):
    """Property: greedy and expected actions of the runner equal Policy's bit for bit, ties included."""
    from hypothesis import given, settings
    from hypothesis import strategies as st

    grid = Grid([Axis("d", "m", (0.0, 0.5, 1.0)), Axis("v", "m/s", (-1.0, 0.0, 1.0))])
    values = st.lists(st.floats(-30, 30, allow_nan=False), min_size=3, max_size=3, unique=True)
    rows = st.lists(st.lists(st.sampled_from([0.0, 0.1, 0.1, 0.2]), min_size=3, max_size=3), min_size=4,
                    max_size=4)

    @settings(max_examples=40, deadline=None)
    @given(values, rows)
    def check(action_values, q):
        pol = Policy(grid, ActionSet("Δα", "°", tuple(action_values)), np.array(q), np.ones((4, 3), int))
        path = pol.save(tmp_path / "p.json")
        greedy, expected = PolicyRunner(path), PolicyRunner(path, expected=True)
        for s in range(4):
            raw = grid.midpoint(s)
            assert greedy.decide(raw) == pol.actions.values[pol.greedy(s)]
            assert expected.decide(raw) == pol.expected_action(s)

    check()
