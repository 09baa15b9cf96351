"""Every runner returns what the Python runner returns, as the same text, for ≥ 10 000 states per policy."""

import pytest
from runners_harness import LANGS, POLICIES, inputs, mismatches, reference, run


@pytest.mark.parametrize("name", POLICIES)
@pytest.mark.parametrize("lang", LANGS)
def test_runners__golden_same_as_python(lang, name, policies, exported):
    path = policies[name]
    lines = inputs(path)
    assert len(lines) >= 10_000
    for mode in ((), ("--expected",)):
        want = reference(path, lines, expected=bool(mode))
        got = run(exported(lang), lines, *mode, policy=path)
        assert got.returncode == 0 and got.stderr == "", got.stderr[-2000:]
        out = got.stdout.splitlines()
        assert out == want, mismatches(out, want, lines)
