"""Fuzzing the scenario loader and `steer scenario check` (issue 8: ≥ 2000 generated documents).

Random TOML documents (right and wrong keys, every TOML value type, huge and tiny numbers,
NaN and infinities), mutations of the shipped files and random bytes: the loader raises
nothing but ScenarioError, every problem is one well-formed line, and the command never
prints a traceback. Budget: 1200 + 500 + 300 + 100 = 2100 documents; the 1200 random documents
go to the small stand-in specs (fast), the rest to every spec class and to the command.
"""

import contextlib
import datetime
import io
import json
import math
import tempfile
from pathlib import Path

import pytest
import scenario_specs
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from sim.commands.main import main
from sim.scenario.files import shipped
from sim.scenario.kinds import spec_kinds
from sim.scenario.schema import ScenarioError, fields_of, load, loads

REAL = spec_kinds()
FAST_CLASSES = [scenario_specs.Track, scenario_specs.Experiment]
CLASSES = [*FAST_CLASSES, *REAL.values()]
NAMES = sorted({f.name for cls in CLASSES for f, _ in fields_of(cls)}
               | {"kind", "length", "radius", "angle", "turn", "x", "y", "heading", "pieces", "start"})
WORDS = ["straight", "bend", "centreline", "points", "left", "right", "track", "rig", "experiment",
         "thesis", "egreedy", ""]
PIECE_WORDS = ["straight", "bend", "centreline", "left", "right"]
SHIPPED = [p for kind in ("tracks", "rigs", "experiments") for p in shipped(kind)]
FAST = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

numbers = st.one_of(
    st.integers(min_value=-(2**63), max_value=2**63 - 1),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, -1, 1, 0.0, -0.0, 5e-324, 1e-300, 1e300, -1e308, 0.25, 0.5, 1.5, 90, 180, 360, 400]),
)
scalars = st.one_of(numbers, st.booleans(), st.sampled_from(WORDS), st.text(max_size=12),
                    st.dates(), st.datetimes(), st.times())
keys = st.one_of(st.sampled_from(NAMES), st.text(min_size=1, max_size=8))
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=4)
                      | st.dictionaries(keys, inner, max_size=4), max_leaves=6)
pieces = st.lists(st.dictionaries(st.sampled_from(["kind", "length", "radius", "angle", "turn", "extra"]),
                                  st.one_of(scalars, st.sampled_from(PIECE_WORDS)),
                                  max_size=5), max_size=4)
documents = st.one_of(
    st.dictionaries(keys, values, max_size=8),
    st.fixed_dictionaries({"kind": st.sampled_from(["track", "rig", "experiment"]), "pieces": pieces},
                          optional={"width": numbers, "closed": st.booleans(), "name": scalars,
                                    "start": st.dictionaries(st.sampled_from(["x", "y", "heading", "z"]),
                                                             scalars, max_size=3)}),
)


def literal(value):
    """A value written as TOML (inline tables for nested tables)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(value)
    if isinstance(value, int | datetime.date | datetime.time):
        return value.isoformat() if not isinstance(value, int) else str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(literal(v) for v in value) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {literal(v)}" for k, v in value.items()) + "}"


def to_toml(doc: dict) -> str:
    """Key/values first, then [tables] and [[arrays of tables]] so the line scanner sees headers."""
    head, tail = [], []
    for key, value in doc.items():
        name = json.dumps(key)
        if isinstance(value, dict) and value:
            tail += [f"[{name}]"] + [f"{json.dumps(k)} = {literal(v)}" for k, v in value.items()]
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for item in value:
                tail += [f"[[{name}]]"] + [f"{json.dumps(k)} = {literal(v)}" for k, v in item.items()]
        else:
            head.append(f"{name} = {literal(value)}")
    return "\n".join(head + tail) + "\n"


def affordable(data) -> bool:
    """Whether the track's self-crossing check (n² in centre samples) fits in memory and time."""
    if not isinstance(data, dict):
        return True
    width = data.get("width", 0.5)
    width = width if isinstance(width, int | float) and not isinstance(width, bool) else 0.5
    total = 0.0
    for piece in data.get("pieces", []) if isinstance(data.get("pieces"), list) else []:
        if isinstance(piece, dict):
            for key in ("length", "radius"):
                v = piece.get(key, 0)
                if isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v):
                    total += abs(v) * (2 * math.pi if key == "radius" else 1)
    return not (width > 0 and math.isfinite(width)) or total * 8 < 600 * width


def assert_only_scenario_errors(cls, text: str) -> None:
    try:
        loads(cls, text, source="fuzz.toml")
    except ScenarioError as error:
        lines = str(error).splitlines()
        assert lines and len(lines) == len(error.problems)
        for problem, line in zip(error.problems, lines, strict=True):
            assert line.startswith("fuzz.toml") and str(problem) == line
            assert isinstance(problem.line, int) and 0 <= problem.line <= text.count("\n") + 2


def check_all_classes(text: str, classes=tuple(CLASSES)) -> None:
    try:
        data = __import__("tomllib").loads(text)
    except ValueError:
        data = None
    assume(affordable(data))
    for cls in classes:
        assert_only_scenario_errors(cls, text)


@settings(FAST, max_examples=1200)
@given(documents)
def test_fuzz__random_documents_raise_only_scenario_errors(doc):
    check_all_classes(to_toml(doc), FAST_CLASSES)


@st.composite
def mutated(draw):
    text = draw(st.sampled_from(SHIPPED)).read_text(encoding="utf-8")
    lines = text.splitlines()
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, max(0, len(lines) - 1)))
        op = draw(st.sampled_from(["value", "delete", "duplicate", "insert", "truncate"]))
        if not lines:
            op = "insert"
        if op == "value" and "=" in lines[i]:
            lines[i] = lines[i].split("=")[0] + "= " + literal(draw(values))
        elif op == "delete":
            del lines[i]
        elif op == "duplicate":
            lines.insert(i, lines[i])
        elif op == "insert":
            lines.insert(i, draw(st.sampled_from(["[start]", "[[pieces]]", "[x]", "k = 1", "= 3", "[", '"'])))
        elif op == "truncate":
            lines = lines[:i]
    return "\n".join(lines) + "\n"


@settings(FAST, max_examples=500)
@given(mutated())
def test_fuzz__mutated_shipped_files_raise_only_scenario_errors(text):
    check_all_classes(text)


@pytest.fixture(scope="module")
def folder():
    with tempfile.TemporaryDirectory() as name:
        yield Path(name)


@settings(FAST, max_examples=300, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.binary(max_size=200))
def test_fuzz__random_bytes_raise_only_scenario_errors(folder, raw):
    path = folder / "bytes.toml"
    path.write_bytes(raw)
    try:
        data = __import__("tomllib").loads(raw.decode("utf-8"))
    except ValueError:
        data = None
    assume(affordable(data))
    for cls in CLASSES:
        with contextlib.suppress(ScenarioError):
            load(cls, path)


@settings(FAST, max_examples=100, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.one_of(documents.map(to_toml), mutated()))
def test_fuzz__scenario_check_never_prints_a_traceback(folder, text):
    try:
        data = __import__("tomllib").loads(text)
    except ValueError:
        data = None
    assume(affordable(data))
    path = folder / "tracks" / "doc.toml"
    path.parent.mkdir(exist_ok=True)
    path.write_text(text, encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(["scenario", "check", str(path)])
    assert status in (0, 2)
    assert "Traceback" not in out.getvalue() + err.getvalue()
    assert (status == 0) == (err.getvalue() == "")
