"""The caravan experiment: starts, symmetry, determinism, the LQR baseline, random steering."""

import math

import numpy as np
import pytest

from learners.aggregation import ActionSet
from learners.policy import Policy
from sim.caravan import experiment as X
from sim.caravan import tables
from sim.caravan.baseline import closed_loop_poles, lqr_policy
from sim.caravan.spec import ExperimentSpec, load_rig
from sim.scenario.files import resolve


@pytest.fixture(scope="module")
def rig():
    return load_rig(resolve("thesis_caravan", "rigs"))


@pytest.fixture(scope="module")
def exp():
    return ExperimentSpec()


def table_policy(exp, table) -> Policy:
    """A policy whose greedy action per cell is ``table`` (φ rows × Ψ columns of Δφ values)."""
    grid, acts = X.grid_of(exp), X.actions_of(exp)
    q = np.zeros((grid.n_states, len(acts)))
    for i, row in enumerate(table):
        for j, v in enumerate(row):
            q[i * grid.shape[1] + j, acts.values.index(float(v))] = 1.0
    return Policy(grid, acts, q, np.ones_like(q, dtype=np.int64))


def test_caravan__table_4_3_3_starts(exp):
    starts = X.starts_of(exp)
    assert len(starts) == 36
    assert sorted({s.phi for s in starts}) == [-10.5, -4, -1, 1, 4, 10.5]
    assert sorted({s.psi for s in starts}) == [-5, -2, -0.5, 0.5, 2, 5]
    by_thesis = {s.thesis: s for s in starts}
    assert (by_thesis[35].phi, by_thesis[35].psi) == (4, 2)  # Table 4.3.3 row 1
    assert (by_thesis[12].phi, by_thesis[12].psi) == (10.5, -5)
    assert by_thesis[36].phi == 10.5 and tables.distance(by_thesis[36], exp) == pytest.approx(7.5)
    assert tables.distance(by_thesis[29], exp) == pytest.approx(1.80, abs=0.005)


def test_caravan__symmetry_count(exp):
    grid_shape = X.grid_of(exp).shape
    assert grid_shape == (6, 8)
    sym = -tables.THESIS_POLICY[::-1, ::-1]
    symmetric = np.where(np.arange(6)[:, None] < 3, tables.THESIS_POLICY, sym)
    assert X.symmetry(table_policy(exp, symmetric))[:2] == (0, 24)
    broken = symmetric.copy()
    broken[0, 0] = 4
    assert X.symmetry(table_policy(exp, broken))[0] == 1
    assert X.symmetry(table_policy(exp, tables.THESIS_POLICY))[0] == tables.thesis_symmetry_breaks()


def test_caravan__same_seed_same_policy(rig, exp):
    a = X.learn(rig, exp, seed=7, epochs=2, episodes=8)
    b = X.learn(rig, exp, seed=7, epochs=2, episodes=8)
    c = X.learn(rig, exp, seed=8, epochs=2, episodes=8)
    assert [e.policy.dumps() for e in a.epochs] == [e.policy.dumps() for e in b.epochs]
    assert a.epochs[0].policy.dumps() != a.epochs[1].policy.dumps()  # epochs have their own seeds
    assert a.lengths().tolist() != c.lengths().tolist()
    again = X.replay(a, 1, {0, 7})
    assert again.policy.dumps() == a.epochs[1].policy.dumps() and sorted(again.record.trajectories) == [0, 7]
    assert again.record.trajectories[7][0].step == 0


def test_caravan__visit_table_counts_every_step(rig, exp):
    learned = X.learn(rig, exp, seed=3, epochs=1, episodes=10, model="kinematic")
    e = learned.epochs[0]
    jack = sum(o == "jack-knife" for o in e.record.outcomes)
    assert e.table().sum() == e.record.lengths.sum() + jack
    assert e.arrivals[np.array([X.grid_of(exp).cell(s)[1] in (0, 7) for s in range(48)])].sum() == jack


def test_caravan__random_steering_jack_knifes_early(rig, exp):
    lengths = X.random_lengths(rig, exp, seed=2026, episodes=150)
    assert 15 <= lengths.mean() <= 40  # thesis: about 25


def test_caravan__lqr_baseline_stabilises(rig, exp):
    act, gain = lqr_policy(rig, exp.actions)
    assert np.all(np.abs(closed_loop_poles(rig, gain)) < 1)
    runs = X.validate(rig, exp, act, model="kinematic")
    assert X.survivors(runs) == 36


def test_caravan__hopeless_probe(rig, exp):
    far = X.Start(0, 0, rig.lock, 6.5, 0, 0)  # steering hard the wrong way, near the limit
    near = X.Start(0, 0, 0.0, 0.5, 0, 0)
    assert X.hopeless(rig, exp, far) and not X.hopeless(rig, exp, near)


def test_caravan__greedy_breaks_ties_low(exp):
    grid, acts = X.grid_of(exp), ActionSet("Δφ", "°", exp.actions)
    pol = Policy(grid, acts, np.zeros((grid.n_states, 4)), np.zeros((grid.n_states, 4), dtype=np.int64))
    assert pol.controller()(np.array([0.0, 0.0])) == 0
    assert X.share_text(29, 36) == "29/36 (81 %)"
    assert math.isclose(tables.THESIS_VISITS[2, 3], 3228)


def test_caravan__exploring_starts_tour_the_validation_starts(rig, exp):
    import dataclasses

    tour = dataclasses.replace(exp, exploring_starts=True)
    learned = X.learn(rig, tour, seed=1, epochs=1, episodes=6, model="kinematic", keep=lambda e, ep: True)
    firsts = [learned.epochs[0].record.trajectories[ep][0] for ep in range(6)]
    starts = [tuple(v for _, v, _ in snap.state) for snap in firsts]
    tour_starts = [(s.phi, s.psi) for s in X.starts_of(exp)]
    assert np.allclose(starts[0::2], [(3.0, 2.0)] * 3)  # even episodes from the learning start
    assert np.allclose(starts[1::2], tour_starts[:3])
