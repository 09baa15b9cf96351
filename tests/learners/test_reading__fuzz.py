"""Fuzzing policy and record files (issue 19: ≥ 2000 generated documents, only one-line errors).

Random JSON documents, mutations of a real policy and of a real record (a key dropped, a value
replaced by any JSON value, huge and tiny numbers, deep nesting, long digit strings) and random
bytes: ``Policy.load`` and ``load_record`` raise nothing but a one-line InputError (or load).
Budget: 600 + 600 + 300 + 300 + 300 = 2100 documents, read from one temporary file each.
"""

import json
import tempfile
from pathlib import Path

import pytest
from command_helpers import small_policy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from learners.errors import InputError
from learners.policy import Policy
from sim.record import load_record, save_record
from sim.render.synthetic import caravan_run, caravan_scene

FAST = settings(deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
FOLDER = Path(tempfile.mkdtemp(prefix="steer-fuzz-"))
POLICY = json.loads(small_policy(FOLDER).read_text())
RECORD = json.loads(save_record(FOLDER / "r.json", "learning", caravan_scene(),
                                [("episode 0", caravan_run(4, gain=0.5))], {"lengths": [4]}).read_text())

numbers = st.one_of(st.integers(min_value=-(2**70), max_value=2**70), st.floats(allow_nan=False),
                    st.sampled_from([0, -1, 1, 0.5, 5e-324, 1e-300, 1e300, -1e308, 2**63, 10**30]))
scalars = st.one_of(numbers, st.booleans(), st.none(), st.text(max_size=8))
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=4)
                      | st.dictionaries(st.text(max_size=6), inner, max_size=4), max_leaves=8)
raw_tricks = st.sampled_from(["NaN", "Infinity", "-Infinity", "1" + "0" * 400, "1" + "0" * 400 + ".0",
                              "1e400", "[" * 3000 + "]" * 3000, '"\\ud800"', "9" * 5000])


def _paths(doc):
    """Every (container, key) path inside a JSON document."""
    out = []
    todo = [doc]
    while todo:
        node = todo.pop()
        items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else []
        for key, child in items:
            out.append((node, key))
            todo.append(child)
    return out


def _mutate(doc, choices, replacement, drop):
    doc = json.loads(json.dumps(doc))
    spots = _paths(doc)
    node, key = spots[choices % len(spots)]
    if drop and isinstance(node, dict):
        del node[key]
    else:
        node[key] = replacement
    return doc


def _text(doc, trick, where):
    text = json.dumps(doc)
    if trick is None:
        return text
    marker = json.dumps("__trick__")
    return text.replace(marker, trick, 1) if marker in text else text[:where] + trick + text[where:]


def _one_line(load, text: str | bytes, suffix=".json"):
    path = FOLDER / f"doc{suffix}"
    path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass"))
    try:
        load(path)
    except InputError as error:
        message = str(error)
        assert message and "\n" not in message and "Traceback" not in message, message


flat = st.one_of(scalars, st.lists(scalars, max_size=3),
                 st.dictionaries(st.text(max_size=4), scalars, max_size=2))
mutation = st.tuples(st.integers(0, 10**6), st.one_of(flat, st.just("__trick__")), st.booleans(),
                     st.one_of(st.none(), raw_tricks), st.integers(0, 400))


@settings(FAST, max_examples=600)
@given(mutation)
def test_fuzz__mutated_policies_are_one_line_errors(m):
    choices, replacement, drop, trick, where = m
    _one_line(Policy.load, _text(_mutate(POLICY, choices, replacement, drop), trick, where))


@settings(FAST, max_examples=600)
@given(mutation)
def test_fuzz__mutated_records_are_one_line_errors(m):
    choices, replacement, drop, trick, where = m
    _one_line(load_record, _text(_mutate(RECORD, choices, replacement, drop), trick, where))


@settings(FAST, max_examples=300)
@given(values)
def test_fuzz__random_documents_are_one_line_errors(doc):
    text = json.dumps(doc)
    _one_line(Policy.load, text)
    _one_line(load_record, text)


@settings(FAST, max_examples=300)
@given(st.fixed_dictionaries({"format": st.sampled_from(["steer-policy", "steer-record"]),
                              "version": numbers},
                             optional={"kind": scalars, "grid": values, "scene": values, "runs": values}))
def test_fuzz__documents_that_look_like_ours_are_one_line_errors(doc):
    text = json.dumps(doc)
    _one_line(Policy.load, text)
    _one_line(load_record, text)


@settings(FAST, max_examples=300)
@given(st.binary(max_size=200), st.booleans())
def test_fuzz__random_bytes_are_one_line_errors(data, gz):
    import gzip

    body = gzip.compress(data) if gz else data
    _one_line(Policy.load, body)
    _one_line(load_record, body, ".json.gz" if gz else ".json")


@pytest.mark.parametrize("trick", ["1" + "0" * 400, "[" * 100_000 + "]" * 100_000])
def test_fuzz__known_tricks_in_every_policy_value(trick):
    for i in range(len(_paths(POLICY))):
        _one_line(Policy.load, _text(_mutate(POLICY, i, "__trick__", False), trick, 0))
