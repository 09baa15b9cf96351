import numpy as np
import pytest

from learners.convergence.kpath import k_path, plays_to_reach
from learners.convergence.lockstep import BanditSetting
from learners.convergence.sampling import optimal_for_means
from learners.errors import InputError

FIG_2_20 = BanditSetting.of((1.0, 0.7), (1.0, 1.0))


def test_kpath__counts_add_up_and_reach_is_first_crossing():
    kp = k_path(FIG_2_20, eta=4, seed=1, horizon=600)
    assert np.all(kp.k.sum(axis=1) == np.arange(1, 601))
    assert kp.t_reach > 0
    assert kp.p21_population[kp.t_reach - 1] >= 0.95
    assert np.all(kp.p21_population[: kp.t_reach - 1] < 0.95)


def test_kpath__population_gradient_every_play_tracks_optimum():
    # η = 1 with population variances: the gradient rule alone keeps k2/k1 = √(V2/V1) (2.19.5)
    setting = BanditSetting.of((1.0, 0.0), (1.0, 2.0))
    kp = k_path(setting, eta=1, seed=0, horizon=300, variances="population", rr=1)
    k1, k2 = kp.k[-1]
    assert k2 / k1 == pytest.approx(2.0, abs=0.05)


def test_kpath__no_rule_beats_the_optimum_and_eta_helps():
    opt = optimal_for_means([1.0, 0.7], [1.0, 1.0]).k
    ucb = plays_to_reach(FIG_2_20, eta=0, epochs=100, seed=3, horizon=3000)
    eta2 = plays_to_reach(FIG_2_20, eta=2, epochs=100, seed=3, horizon=3000)
    assert np.all(eta2 > 0) and np.all(eta2 >= np.floor(opt))
    assert np.all(ucb[ucb > 0] >= np.floor(opt))
    assert eta2.mean() < np.where(ucb > 0, ucb, 3000).mean()


def test_kpath__deterministic():
    a = plays_to_reach(FIG_2_20, eta=4, epochs=20, seed=9, horizon=2000)
    b = plays_to_reach(FIG_2_20, eta=4, epochs=20, seed=9, horizon=2000)
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("kwargs", [dict(eta=-1), dict(eta=2, rr=0), dict(eta=2, delta=1.5)])
def test_kpath__bad_settings(kwargs):
    with pytest.raises(InputError):
        k_path(FIG_2_20, seed=0, **kwargs)
