"""Numbers read and printed as Python's float() and repr(float): correctly rounded both ways."""

import math
import random
import struct

import pytest
from runners_harness import LANGS, mismatches, run

# Godot's big-integer arithmetic is GDScript: fewer of the extreme values there
SIZES = {"c": 20_000, "cs": 8_000, "gd": 1_500, "js": 20_000}


def _numbers(n: int) -> list[str]:
    rng = random.Random(11)
    out = ["0", "-0", "-0.0", "1e16", "1e15", "9999999999999998", "0.0001", "0.00001", "1e22", "1e23",
           "123456789012345678901234567890", "5e-324", "2.4703282292062327e-324", "2.4703282292062328e-324",
           "1.7976931348623157e308", "1.7976931348623158e308", "1.7976931348623159e308", "1e400", "-1e-400",
           "2.2250738585072011e-308", "2.2250738585072014e-308", "0.1", "0.2", "0.30000000000000004",
           "INF", "-Infinity", "nan", "+.5", "7.", "1E-7", "4", "-20", "0.375", "1e0", "00012.5000e-0001"]
    out += [repr(math.ldexp(1.0, k)) for k in range(-1074, 1024, 7)]
    while len(out) < n:
        bits = rng.getrandbits(64)
        x = struct.unpack("<d", struct.pack("<Q", bits))[0]
        if not math.isfinite(x):
            continue
        if rng.random() < 0.5:  # game-sized values
            x = math.ldexp(math.frexp(x)[0], rng.randint(-12, 12))
        out.append(rng.choice((repr(x), f"{x:.17e}", f"{x:.25g}", f"{x:.6g}")))
    return out


@pytest.mark.parametrize("lang", LANGS)
def test_runners__numbers_read_and_printed_as_python(lang, exported):
    tokens = _numbers(SIZES[lang])
    lines = [" ".join(tokens[i:i + 3]) for i in range(0, len(tokens), 3)]
    got = run(exported(lang), lines, "--echo")
    assert got.returncode == 0 and got.stderr == "", got.stderr[-2000:]
    want = [" ".join(repr(float(t)) for t in line.split()) for line in lines]
    out = got.stdout.splitlines()
    assert out == want, mismatches(out, want, lines)
