"""The specified stream and logarithm (learners/rng.py): reference vectors, and every language matches."""

from __future__ import annotations

import math
import random

import pytest
from learner_harness import LANGS, run_lang

from learners.rng import REFERENCE, REFERENCE_SEED, REFERENCE_STREAM, Pcg32, advance, log_int
from learners.selection import make_rule

SEEDS = ((42, 54), (2026, 0), (2**53 - 1, 2**53 - 1))  # the examples' --vectors, in this order
LOGS = (1, 2, 3, 10, 1000, 10001, 2**31 - 1, 2**32 + 1, 2**52 + 12345, 2**53 - 1)


def test_pcg32__reference_vectors() -> None:
    """pcg32_srandom_r(42, 54) then pcg32_random_r: pcg32-demo.c's first outputs, and its seeded state."""
    rng = Pcg32(REFERENCE_SEED, REFERENCE_STREAM)
    assert rng.state == 1753877967969059832 and rng.inc == 109
    assert tuple(rng.next() for _ in range(6)) == REFERENCE


def test_pcg32__uniforms_and_advance() -> None:
    """random(n) is next()·2⁻³² in [0, 1); advance() steps the LCG back and forth exactly."""
    a, b = Pcg32(7, 3), Pcg32(7, 3)
    draws = a.random(1000)
    assert draws.tolist() == [b.next() / 2**32 for _ in range(1000)]
    assert 0.0 <= draws.min() and draws.max() < 1.0
    assert a.state_after(1000) == Pcg32(7, 3).state
    assert advance(Pcg32(7, 3).state, a.inc, 1000) == a.state


def test_log_int__within_one_ulp() -> None:
    """log_int(n) is within 1 ulp of ln n (math.log) for small and large integers; exact at 1."""
    rng = random.Random(5)
    ns = [*range(1, 20_000), *(rng.randrange(1, 2**53) for _ in range(20_000))]
    worst = max(abs(log_int(n) - math.log(n)) / math.ulp(math.log(n)) for n in ns if n > 1)
    assert log_int(1) == 0.0 and worst <= 1.0
    with pytest.raises(ValueError):
        log_int(0)


def test_ucb__default_log_is_math_log() -> None:
    """The seam leaves numpy-stream learning as it was: UCB's logarithm is math.log unless set."""
    assert make_rule("ucb").log is math.log and make_rule("eta-ucb").log is math.log


def _python_vectors() -> list[str]:
    lines = []
    for seed, stream in SEEDS:
        rng = Pcg32(seed, stream)
        lines.append(" ".join(str(rng.next()) for _ in range(6)))
    lines.append(" ".join(repr(log_int(n)) for n in LOGS))
    return lines


@pytest.mark.parametrize("lang", LANGS)
def test_learner_vectors__every_language(lang: str) -> None:
    """Each language's PCG32 outputs and log_int values are Python's, digit for digit."""
    done = run_lang(lang, "", "--vectors")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == _python_vectors()
    assert done.stdout.split("\n")[0].split() == [str(x) for x in REFERENCE]
