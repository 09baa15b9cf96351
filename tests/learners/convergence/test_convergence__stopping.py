import numpy as np
import pytest

from learners.convergence.lockstep import BanditSetting, EpochBandits
from learners.convergence.pmsmmpm import pmsmmpm
from learners.convergence.stopping import run_stopping, summarise, trace_epoch
from learners.errors import InputError

EASY = BanditSetting.of((4.0, 3.0, 2.0), (1.0, 1.0, 1.0))


def test_stopping__same_seed_same_result_and_epochs_independent_of_x():
    a = run_stopping(EASY, epochs=40, seed=7, rr=3)
    b = run_stopping(EASY, epochs=40, seed=7, rr=3)
    c = run_stopping(EASY, epochs=10, seed=7, rr=3)
    np.testing.assert_array_equal(a.t_x, b.t_x)
    np.testing.assert_array_equal(a.t_x[:10], c.t_x)
    np.testing.assert_array_equal(a.action_x[:10], c.action_x)


def test_stopping__trace_is_epoch_zero_and_stops_first_above_threshold():
    run = run_stopping(EASY, epochs=3, seed=11, rr=5)
    tr = trace_epoch(EASY, seed=11, rr=5, horizon=400)
    assert tr.t_x == run.t_x[0] > 0
    assert np.all(np.isnan(tr.pmsmmpm[: 5 * 3 - 1]))
    assert tr.pmsmmpm[tr.t_x - 1] > 0.95
    assert np.all(tr.pmsmmpm[5 * 3 - 1: tr.t_x - 1] <= 0.95)
    # PMSMMPM never exceeds P21 of the top two (a product of cdfs is at most one of them)
    ok = ~np.isnan(tr.pmsmmpm)
    assert np.all(tr.pmsmmpm[ok] <= tr.p21[ok] + 1e-9)


def test_stopping__round_robin_then_stop_not_before_rr_cycles():
    run = run_stopping(EASY, epochs=50, seed=3, rr=4)
    assert np.all(run.t_x[run.converged] >= 12)
    assert np.all(run.t_break <= np.where(run.converged, run.t_x, run.horizon))


def test_stopping__easy_problem_mostly_right_and_summary_consistent():
    run = run_stopping(EASY, epochs=200, seed=5, rr=5)
    s = summarise(run, seed=1)
    assert s.optx > 90
    assert s.censored == int(np.sum(~run.converged))
    tx = run.t_x[run.converged]
    assert s.mean_tx == pytest.approx(tx.mean())
    assert s.sdm_tx == pytest.approx(tx.std(ddof=1) / np.sqrt(tx.size))
    assert s.median_tx == np.median(tx)


def test_stopping__pmsmmpm_at_stop_exceeds_threshold():
    two = BanditSetting.of((1.0, 0.2), (1.0, 1.0))
    tr = trace_epoch(two, seed=2, rr=5, horizon=300, delta=0.1)
    assert tr.t_x > 0 and tr.pmsmmpm[tr.t_x - 1] > 0.9


def test_stopping__engine_round_robin_and_rewards():
    game = EpochBandits(EASY, 2, seed=0)
    rows = np.arange(2)
    played = []
    for _ in range(6):
        a = game.select(rows, rr=2)
        played.append(a[0])
        game.play(rows, a)
    assert played == [0, 1, 2, 0, 1, 2]
    assert game.stats.count.tolist() == [[2, 2, 2], [2, 2, 2]]
    assert pmsmmpm(game.stats.mean[0].tolist(), [1.0, 1.0, 1.0]) <= 1.0


@pytest.mark.parametrize("kwargs", [dict(rr=0), dict(delta=0.0), dict(delta=1.0), dict(horizon=2),
                                    dict(min_samples=1)])
def test_stopping__bad_settings(kwargs):
    with pytest.raises(InputError):
        run_stopping(EASY, epochs=2, seed=0, **kwargs)


@pytest.mark.parametrize("means, sds", [((1.0,), (1.0,)), ((1.0, 2.0), (1.0,)), ((1.0, 2.0), (1.0, 0.0)),
                                        ((1.0, 2.0), (1.0, -2.0))])
def test_stopping__bad_bandit(means, sds):
    with pytest.raises(InputError):
        BanditSetting.of(means, sds)
