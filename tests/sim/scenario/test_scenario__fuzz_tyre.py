"""Fuzzing the tyre model's scenario keys (issue 14): the ``[tyre]`` tables and surface files.

Rig files and race experiments with a ``[tyre]`` table of random keys and values (right and
wrong names, every TOML scalar, huge, tiny, negative, NaN and infinite numbers) and random
surface files: the loader raises nothing but ScenarioError, each problem one line naming the
file, its line and the key, and whatever loads builds its tyre model without an exception.
Budget: 400 + 400 + 200 = 1000 documents.
"""

import dataclasses
import json
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sim.caravan.spec import RigSpec
from sim.dynamics.tyre import RaceTyres, RigTyres, SurfaceSpec
from sim.race.spec import RaceExperimentSpec
from sim.scenario.schema import ScenarioError, loads

FAST = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])
TYRE_KEYS = sorted({f.name for cls in (RigTyres, RaceTyres) for f in dataclasses.fields(cls)}
                   | {"mu ", "grip"})
numbers = st.one_of(st.integers(min_value=-(2**63), max_value=2**63 - 1),
                    st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from([0, -1, 1, 0.0, -0.0, 5e-324, 1e-300, 1e300, 0.1, 0.9, 2, 3, 89.9, 90]))
scalars = st.one_of(numbers, st.booleans(), st.text(max_size=6), st.lists(numbers, max_size=2))
tables = st.dictionaries(st.sampled_from(TYRE_KEYS), scalars, max_size=6)


def literal(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(value)
    if isinstance(value, list):
        return "[" + ", ".join(literal(v) for v in value) + "]"
    return json.dumps(value) if isinstance(value, str) else str(value)


def document(head: str, table: dict) -> str:
    return head + "\n[tyre]\n" + "".join(f"{json.dumps(k)} = {literal(v)}\n" for k, v in table.items())


def loads_or_one_line_errors(cls, text: str):
    try:
        return loads(cls, text, source="fuzz.toml")
    except ScenarioError as error:
        lines = str(error).splitlines()
        assert lines and len(lines) == len(error.problems)
        for problem in error.problems:
            assert str(problem).startswith("fuzz.toml")
            top = problem.key.split(".")[0].split("[")[0]
            assert top in ("", "tyre", "grip", *(f.name for f in dataclasses.fields(cls)))
        return None


@settings(FAST, max_examples=400)
@given(tables)
def test_fuzz_tyre__rig_tables_load_or_fail_in_one_line_each(table):
    rig = loads_or_one_line_errors(RigSpec, document('kind = "rig"', table))
    if rig is not None:
        from sim.caravan.tyre_physics import TyreCaravanRig

        assert rig.tyre.mu > 0 and rig.tyre.car_cog < rig.wheelbase
        TyreCaravanRig(rig, rig.tyre)  # whatever the loader accepts builds


@settings(FAST, max_examples=400)
@given(tables)
def test_fuzz_tyre__race_tables_load_or_fail_in_one_line_each(table):
    spec = loads_or_one_line_errors(RaceExperimentSpec,
                                    document('kind = "experiment"\ntrack = "thesis"\nmodel = "tyre"', table))
    if spec is not None:
        spec.tyre.check()  # everything the physics checks, the loader checked
        assert spec.substeps % spec.tyre.substeps == 0


@settings(FAST, max_examples=200)
@given(st.dictionaries(st.sampled_from(["kind", "name", "mu", "about", "grip"]), scalars, max_size=4))
def test_fuzz_tyre__surface_files_load_or_fail_in_one_line_each(doc):
    text = 'kind = "surface"\n' + "".join(f"{json.dumps(k)} = {literal(v)}\n" for k, v in doc.items()
                                           if k != "kind")
    surface = loads_or_one_line_errors(SurfaceSpec, text)
    if surface is not None:
        assert surface.mu > 0 and math.isfinite(surface.mu)
