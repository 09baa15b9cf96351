import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from learners.convergence.p21 import p21
from learners.convergence.pmsmmpm import pmsmmpm, pmsmmpm_from_stats, sort_descending
from learners.errors import InputError

EXACT = {3.0: 0.63370205, 2.0: 0.72875102, 1.0: 0.75562698, -5.0: 0.76024994}
THESIS = {3.0: 0.63367, 2.0: 0.72872, 1.0: 0.75560, -5.0: 0.76022}

means = st.floats(-5, 5, allow_nan=False)
sds = st.floats(0.05, 3, allow_nan=False)


@pytest.mark.parametrize("m3", sorted(EXACT))
def test_pmsmmpm__table_2_11_1_whole_line(m3):
    value = pmsmmpm([4.0, 3.0, m3], [1.0, 1.0, 1.0])
    assert value == pytest.approx(EXACT[m3], abs=1e-7)
    assert value == pytest.approx(THESIS[m3], abs=1e-4)


@pytest.mark.parametrize("m3", sorted(EXACT))
def test_pmsmmpm__thesis_range_minus8_8_reproduces_print(m3):
    assert pmsmmpm([4.0, 3.0, m3], [1.0, 1.0, 1.0], bounds=(-8, 8)) == pytest.approx(THESIS[m3], abs=5e-6)


def test_pmsmmpm__absent_third_is_phi_one_over_root_two():
    assert pmsmmpm([4.0, 3.0], [1.0, 1.0]) == pytest.approx(0.76024994, abs=1e-7)


def test_pmsmmpm__order_of_actions_does_not_matter():
    shuffled = pmsmmpm([3.0, 2.0, 4.0], [1.0, 0.5, 2.0])
    assert shuffled == pytest.approx(pmsmmpm([4.0, 3.0, 2.0], [2.0, 1.0, 0.5]))
    assert sort_descending([3.0, 2.0, 4.0]) == [2, 0, 1]


def test_pmsmmpm__zero_sd_cases():
    # point top mean: product of the others' cdfs at Q(1)
    assert pmsmmpm([1.0, 0.0], [0.0, 1.0]) == pytest.approx(0.8413447, abs=1e-6)
    # point second mean below every plausible top value
    assert pmsmmpm([1.0, -50.0], [1.0, 0.0]) == pytest.approx(1.0)
    assert pmsmmpm([1.0, 1.0], [0.0, 0.0]) == 0.5
    assert math.isnan(pmsmmpm([1.0, float("nan")], [1.0, 1.0]))


def test_pmsmmpm__from_stats_uses_variance_of_mean():
    assert pmsmmpm_from_stats([4.0, 3.0, 3.0], [1.0, 1.0, 1.0]) == pytest.approx(EXACT[3.0], abs=1e-7)


@pytest.mark.parametrize("m, s", [([1.0], [1.0]), ([1.0, 2.0], [1.0]), ([1.0, 2.0], [1.0, -1.0])])
def test_pmsmmpm__bad_input(m, s):
    with pytest.raises(InputError):
        pmsmmpm(m, s)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(means, sds), min_size=2, max_size=5))
def test_pmsmmpm__is_a_probability(actions):
    value = pmsmmpm([a for a, _ in actions], [b for _, b in actions])
    assert 0.0 <= value <= 1.0


@settings(max_examples=60, deadline=None)
@given(means, sds, means, sds)
def test_pmsmmpm__two_actions_equals_p21(m1, s1, m2, s2):
    top, low = (m1, s1), (m2, s2)
    if m2 > m1:
        top, low = low, top
    expected = float(p21(top[0], top[1] ** 2, low[0], low[1] ** 2))
    assert pmsmmpm([m1, m2], [s1, s2]) == pytest.approx(expected, abs=1e-8)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.1, 3), sds, sds)
def test_pmsmmpm__third_action_tying_second_lowers_it(gap, s1, s2):
    two = pmsmmpm([gap, 0.0], [s1, s2])
    three = pmsmmpm([gap, 0.0, 0.0], [s1, s2, s2])
    assert three <= two + 1e-12
    if two < 0.999:
        assert three < two


@settings(max_examples=40, deadline=None)
@given(st.floats(0.05, 2), st.floats(0.2, 3), st.integers(2, 50), st.integers(2, 50))
def test_pmsmmpm__rises_with_sample_size(gap, sd, k, extra):
    def at(n):
        s = sd / math.sqrt(n)
        return pmsmmpm([gap, 0.0, -gap], [s, s, s])

    assert at(k + extra) >= at(k) - 1e-12


def test_pmsmmpm__many_rows_match_scalar_calls():
    import numpy as np

    from learners.convergence.pmsmmpm import pmsmmpm_many

    rng = np.random.default_rng(0)
    for a in (2, 3):
        m, s = rng.normal(0, 1, (20, a)), rng.uniform(0.1, 1, (20, a))
        want = [pmsmmpm(mi.tolist(), si.tolist()) for mi, si in zip(m, s, strict=True)]
        np.testing.assert_allclose(pmsmmpm_many(m, s), want, atol=1e-9)
    with pytest.raises(InputError):
        pmsmmpm_many(np.zeros((2, 3)), np.ones((2, 2)))


def test_p21__unknown_variance_gives_nan_not_certainty():
    import math

    from learners.convergence.p21 import p21
    assert math.isnan(float(p21(1.0, float("nan"), 0.0, 1.0)))
    assert math.isnan(float(p21(1.0, 0.5, 0.0, float("nan"))))
    assert float(p21(1.0, 0.0, 0.0, 0.0)) == 1.0


def test_stopping__one_round_robin_cycle_does_not_stop_at_t_equals_a():
    import numpy as np

    from learners.convergence.stopping import BanditSetting, run_stopping
    runs = run_stopping(BanditSetting.of([1, .5, 0], [1, 1, 1]), epochs=50, seed=1, rr=1)
    assert np.mean(np.asarray(runs.t_break) == 3) < 0.5


@pytest.mark.parametrize("sd", [1e-4, 1e-8, 1e-50])
def test_hunt__pmsmmpm_thesis_range_narrow_sample_means(sd):
    """[-8, 8] holds all the mass of N(0.5σ, σ) and N(0, σ): the thesis-range value equals the whole line."""
    from learners.convergence.pmsmmpm import pmsmmpm

    whole = pmsmmpm([0.5 * sd, 0.0], [sd, sd])
    assert pmsmmpm([0.5 * sd, 0.0], [sd, sd], bounds=(-8.0, 8.0)) == pytest.approx(whole, abs=1e-9)
