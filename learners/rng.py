"""A specified random stream and logarithm, so a learning trace replays bit for bit in any language.

numpy's generators stay the default everywhere; a learner that must agree with its exported
copies (``learners/runners/learner.*``) draws from :class:`Pcg32` and takes UCB's logarithm
from :func:`log_int`, both defined by integer and IEEE-754 double arithmetic alone:

- **PCG32** (O'Neill 2014, PCG-XSH-RR 64/32; ``pcg32_srandom_r`` / ``pcg32_random_r`` of the
  reference pcg-c-basic): 64-bit LCG state, multiplier 6364136223846793005, increment
  2·stream + 1, output ``rotr32(((old ≫ 18) ⊕ old) ≫ 27, old ≫ 59)``. Reference vectors: seed
  42, stream 54 gives 0xa15c02b7 0x7b47f409 0xba1d3330 0x83d2f293 0xbfa4784b 0xcbed606e
  (``pcg32-demo.c``, round 1). A uniform draw is ``next() · 2⁻³²``, in [0, 1), exact in a double.
- **log_int(n)**, ln n for integers 1 ≤ n < 2⁵³ (UCB's ln(u + 1)): libm logarithms are not
  correctly rounded and differ between libraries (glibc, V8's fdlibm port, .NET), so this one
  is fdlibm's ``__ieee754_log`` kernel with the argument reduction done on the integer:
  n = 2ᵏ·m, m ∈ [√2/2, √2), f = m − 1, s = f/(2 + f), then the Remez polynomial of fdlibm, all
  in basic double operations (no fused multiply-add: compile C with ``-ffp-contract=off``).
  Within 1 ulp of ln n (tested against ``math.log``).
"""

from __future__ import annotations

import numpy as np

MASK64 = (1 << 64) - 1
MULTIPLIER = 6364136223846793005
TWO_M32 = 2.0 ** -32

REFERENCE_SEED, REFERENCE_STREAM = 42, 54
REFERENCE = (0xA15C02B7, 0x7B47F409, 0xBA1D3330, 0x83D2F293, 0xBFA4784B, 0xCBED606E)


class Pcg32:
    """PCG32 (PCG-XSH-RR 64/32): ``Pcg32(seed, stream)`` as ``pcg32_srandom_r(&rng, seed, stream)``.

    ``random(n)`` gives n uniform draws in [0, 1) as a float64 array (the call the selection
    rules make on a numpy ``Generator``), so a rule runs on either.
    """

    def __init__(self, seed: int, stream: int = 0) -> None:
        if not (0 <= seed <= MASK64 and 0 <= stream < 1 << 63):
            raise ValueError(f"pcg32: seed must be in [0, 2^64) and stream in [0, 2^63), got {seed}, "
                             f"{stream}")
        self.inc = ((stream << 1) | 1) & MASK64
        self.state = 0
        self.next()
        self.state = (self.state + seed) & MASK64
        self.next()
        self.drawn = 0  # outputs produced since seeding

    def next(self) -> int:
        """The next 32-bit output (``pcg32_random_r``)."""
        old = self.state
        self.state = (old * MULTIPLIER + self.inc) & MASK64
        xorshifted = (((old >> 18) ^ old) >> 27) & 0xFFFFFFFF
        rot = old >> 59
        return ((xorshifted >> rot) | (xorshifted << ((-rot) & 31))) & 0xFFFFFFFF

    def random(self, size: int) -> np.ndarray:
        """``size`` uniform draws ``next() · 2⁻³²`` in [0, 1)."""
        out = [self.next() * TWO_M32 for _ in range(int(size))]
        self.drawn += int(size)
        return np.array(out, dtype=np.float64)

    def state_after(self, back: int) -> int:
        """The state as it was ``back`` outputs ago (a buffer that holds ``back`` unused draws)."""
        return advance(self.state, self.inc, -back)


def advance(state: int, inc: int, delta: int) -> int:
    """The LCG state ``delta`` steps on (negative: back), in O(log |delta|) (``pcg32_advance_r``)."""
    delta &= MASK64
    acc_mult, acc_plus, cur_mult, cur_plus = 1, 0, MULTIPLIER, inc
    while delta:
        if delta & 1:
            acc_mult = (acc_mult * cur_mult) & MASK64
            acc_plus = (acc_plus * cur_mult + cur_plus) & MASK64
        cur_plus = ((cur_mult + 1) * cur_plus) & MASK64
        cur_mult = (cur_mult * cur_mult) & MASK64
        delta >>= 1
    return (acc_mult * state + acc_plus) & MASK64


LN2_HI = 6.93147180369123816490e-01  # fdlibm e_log.c constants
LN2_LO = 1.90821492927058770002e-10
LG1 = 6.666666666666735130e-01
LG2 = 3.999999999940941908e-01
LG3 = 2.857142874366239149e-01
LG4 = 2.222219843214978396e-01
LG5 = 1.818357216161805012e-01
LG6 = 1.531383769920937332e-01
LG7 = 1.479819860511658591e-01
SQRT2 = 1.4142135623730951


def log_int(n: int) -> float:
    """Ln n for an integer 1 ≤ n < 2⁵³, by the specified algorithm above (the same double everywhere)."""
    if not 1 <= n < 1 << 53:
        raise ValueError(f"log_int: n must be in [1, 2^53), got {n}")
    k = n.bit_length() - 1
    m = float(n) / float(1 << k)  # exact: n < 2^53, a power of two divides exactly
    if m >= SQRT2:
        m *= 0.5
        k += 1
    f = m - 1.0  # exact (Sterbenz)
    s = f / (2.0 + f)
    z = s * s
    w = z * z
    t1 = w * (LG2 + w * (LG4 + w * LG6))
    t2 = z * (LG1 + w * (LG3 + w * (LG5 + w * LG7)))
    r = t2 + t1
    hfsq = 0.5 * f * f
    dk = float(k)
    return dk * LN2_HI - ((hfsq - (s * (hfsq + r) + dk * LN2_LO)) - f)
